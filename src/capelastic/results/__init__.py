"""Results: attrs result objects with HDF5 round trips and plots."""

from ._hdf5 import open_result, provenance, read_material, write_dataset, write_header

__all__ = ["open_result", "provenance", "read_material", "write_dataset", "write_header"]

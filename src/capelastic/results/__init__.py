"""Results: the Result family (attrs classes with parameters, provenance, validated HDF5 round trips)
and the HDF5 helpers shared by every file capelastic writes."""

from ._hdf5 import open_result, provenance, read_material, write_dataset, write_header
from .base import Result, read_result

__all__ = ["Result", "read_result", "open_result", "provenance", "read_material", "write_dataset", "write_header"]

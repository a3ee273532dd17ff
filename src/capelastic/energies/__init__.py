"""Energies: surface + elastic terms of the paper's eq:energy."""

from ._energy import ElasticEnergy, Energy, SurfaceEnergy, TotalEnergy, as_energy

__all__ = ["Energy", "SurfaceEnergy", "ElasticEnergy", "TotalEnergy", "as_energy"]

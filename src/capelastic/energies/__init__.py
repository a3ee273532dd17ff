"""Energies: surface + elastic terms of the paper's eq:energy."""

from ._energy import ElasticEnergy, Energy, SurfaceEnergy, TotalEnergy

__all__ = ["Energy", "SurfaceEnergy", "ElasticEnergy", "TotalEnergy"]

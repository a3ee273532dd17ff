"""capelastic: soft elastic threads shaped by surface tension.

The elastic Rayleigh-Plateau instability, cylinders-on-a-string (COAS) and beads-on-a-string (BOAS)
states after Pandey, Kansal, Herrada, Eggers & Snoeijer.  ``import capelastic as ce``.
"""

__version__ = "0.1.0"

from .errors import (AdmissibilityError, CapelasticError, CheckpointError, ConvergenceError, MaterialError,
                     NoSolutionError)
from .materials import Gent, Material, MooneyRivlin, NeoHookean
from .energies import ElasticEnergy, Energy, SurfaceEnergy, TotalEnergy
from .models import SlenderModel

__all__ = [
    "__version__", "Material", "NeoHookean", "Gent", "MooneyRivlin", "Energy", "SurfaceEnergy",
    "ElasticEnergy", "TotalEnergy", "SlenderModel", "CapelasticError", "MaterialError", "AdmissibilityError",
    "NoSolutionError", "ConvergenceError", "CheckpointError",
]

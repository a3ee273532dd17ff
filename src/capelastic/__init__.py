"""capelastic: soft elastic threads shaped by surface tension.

The elastic Rayleigh-Plateau instability, its cylinders-on-a-string (COAS) and beads-on-a-string
(BOAS) states, and their dynamical selection (Pandey, Kansal, Herrada, Eggers & Snoeijer).

>>> import capelastic as ce
>>> model = ce.SlenderModel(ce.NeoHookean(), alpha=102.0)
>>> round(model.coexistence().h1, 6)
0.176543
"""

__version__ = "0.1.0"

from .errors import (AdmissibilityError, CapelasticError, CheckpointError, ConvergenceError, MaterialError,
                     NoSolutionError)
from .materials import Gent, Material, MooneyRivlin, NeoHookean, stresses
from .energies import ElasticEnergy, Energy, SurfaceEnergy, TotalEnergy
from .models import SlenderModel
from .results.profile import Profile
from .results.uniform import CoexistenceResult, CriticalPoint
from .solvers.coexistence import coexistence, critical_point, spinodal_radii
from .solvers.dispersion import onset
from .solvers.selection import SelectedState, bead_asymptote, selection_radius

__all__ = [
    "__version__",
    # materials and energies
    "Material", "NeoHookean", "Gent", "MooneyRivlin", "stresses",
    "Energy", "SurfaceEnergy", "ElasticEnergy", "TotalEnergy",
    # models
    "SlenderModel",
    # solvers and results
    "coexistence", "critical_point", "spinodal_radii", "onset", "bead_asymptote", "selection_radius",
    "CoexistenceResult", "CriticalPoint", "Profile", "SelectedState",
    # errors
    "CapelasticError", "MaterialError", "AdmissibilityError", "NoSolutionError", "ConvergenceError",
    "CheckpointError",
]

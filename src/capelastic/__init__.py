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

# Heavier parts load on first use (PEP 562): a statics run or `capelastic coexistence` does not pay
# for the dynamics, eigen or sweep modules at start-up.
_LAZY = {
    "onset": "solvers.dispersion", "growth_rate": "solvers.dispersion", "fastest_mode": "solvers.dispersion",
    "linear_spectrum": "solvers.dispersion", "FastestMode": "solvers.dispersion",
    "evolve": "solvers.timestepping", "read_evolution": "solvers.timestepping",
    "EvolutionResult": "results.evolution",
    "SelectedState": "solvers.selection", "bead_asymptote": "solvers.selection",
    "selection_radius": "solvers.selection",
    "AxisymmetricModel": "models._axisymmetric",
    "exact_growth_rate": "solvers.exact_dispersion", "exact_fastest_mode": "solvers.exact_dispersion",
    "exact_cutoff": "solvers.exact_dispersion", "marginal_alpha_exact": "solvers.exact_dispersion",
    "rayleigh_growth_rate": "solvers.exact_dispersion", "stokes_growth_rate": "solvers.exact_dispersion",
    "slender_growth_rate": "solvers.exact_dispersion",
    "sweep": "sweeps", "SweepResult": "sweeps",
    "phase_map": "phase_map", "PhaseMap": "phase_map",
}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'capelastic' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "__version__",
    # materials and energies
    "Material", "NeoHookean", "Gent", "MooneyRivlin", "stresses",
    "Energy", "SurfaceEnergy", "ElasticEnergy", "TotalEnergy",
    # models
    "SlenderModel",
    # solvers and results
    "coexistence", "critical_point", "spinodal_radii", "onset", "bead_asymptote", "selection_radius",
    "growth_rate", "fastest_mode", "linear_spectrum", "FastestMode", "evolve", "read_evolution", "EvolutionResult",
    "CoexistenceResult", "CriticalPoint", "Profile", "SelectedState",
    # full axisymmetric linear stability
    "AxisymmetricModel", "exact_growth_rate", "exact_fastest_mode", "exact_cutoff", "marginal_alpha_exact",
    "rayleigh_growth_rate", "stokes_growth_rate", "slender_growth_rate",
    # sweeps and the phase map
    "sweep", "SweepResult", "phase_map", "PhaseMap",
    # errors
    "CapelasticError", "MaterialError", "AdmissibilityError", "NoSolutionError", "ConvergenceError",
    "CheckpointError",
]

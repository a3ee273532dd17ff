"""capelastic: soft elastic threads shaped by surface tension.

The elastic Rayleigh-Plateau instability, its cylinders-on-a-string (COAS) and beads-on-a-string
(BOAS) states, and their dynamical selection (Pandey, Kansal, Herrada, Eggers & Snoeijer).

>>> import capelastic as ce
>>> model = ce.SlenderModel(ce.NeoHookean(), alpha=102.0)
>>> round(model.coexistence().h1, 6)
0.176543

Architecture (data flow one way): :mod:`~capelastic.materials` -> :mod:`~capelastic.energies` ->
:mod:`~capelastic.models` -> :mod:`~capelastic.solvers` -> :mod:`~capelastic.results`, with
:mod:`~capelastic.codegen` (sympy -> compiled kernels) and :mod:`~capelastic.numerics` (generic
compiled numerics) beside them, :mod:`~capelastic.studies` (sweeps, the phase map) and
:mod:`~capelastic.cli` on top.
"""

__version__ = "0.2.0.dev0"

from .errors import (AdmissibilityError, CapelasticError, CheckpointError, ConvergenceError, KernelContractError,
                     MaterialError, NoSolutionError)
from .materials import Gent, Material, MooneyRivlin, NeoHookean, load_material, stresses
from .energies import ElasticEnergy, Energy, SurfaceEnergy, TotalEnergy
from .models import AxisymmetricModel, Model, SlenderModel
from . import api as _api  # noqa: F401  (attaches the solver shorthands to the models)

# Everything else loads on first use (PEP 562): a statics run or `capelastic coexistence` does not
# pay for the dynamics, eigen or sweep modules at start-up.
_S = "solvers.slender"
_A = "solvers.axisymmetric"
_LAZY = {
    "coexistence": f"{_S}.coexistence", "critical_point": f"{_S}.coexistence", "spinodal_radii": f"{_S}.coexistence",
    "onset": f"{_S}.dispersion", "growth_rate": f"{_S}.dispersion", "fastest_mode": f"{_S}.dispersion",
    "linear_spectrum": f"{_S}.dispersion",
    "evolve": f"{_S}.timestepping", "read_evolution": f"{_S}.timestepping",
    "selected_state": f"{_S}.selection", "periodic_state": f"{_S}.selection",
    "bead_asymptote": f"{_S}.selection", "selection_radius": f"{_S}.selection",
    "exact_growth_rate": f"{_A}.exact_dispersion", "exact_fastest_mode": f"{_A}.exact_dispersion",
    "exact_cutoff": f"{_A}.exact_dispersion", "marginal_alpha_exact": f"{_A}.exact_dispersion",
    "rayleigh_growth_rate": f"{_A}.exact_dispersion", "stokes_growth_rate": f"{_A}.exact_dispersion",
    "slender_growth_rate": f"{_A}.exact_dispersion",
    "Result": "results.base", "read_result": "results.base",
    "Profile": "results.profile", "CoexistenceResult": "results.uniform", "CriticalPoint": "results.uniform",
    "FastestMode": "results.modes", "SelectedState": "results.selection", "EvolutionResult": "results.evolution",
    "AxisymmetricState": "results.axisymmetric", "AxisymmetricSelectedState": "results.axisymmetric",
    "AxisymmetricEvolution": "results.axisymmetric_evolution",
    "sweep": "studies.sweeps", "SweepResult": "studies.sweeps",
    "phase_map": "studies.phase_map", "PhaseMap": "studies.phase_map",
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
    "Material", "NeoHookean", "Gent", "MooneyRivlin", "stresses", "load_material",
    "Energy", "SurfaceEnergy", "ElasticEnergy", "TotalEnergy",
    # models
    "Model", "SlenderModel", "AxisymmetricModel",
    # slender solvers
    "coexistence", "critical_point", "spinodal_radii", "onset", "bead_asymptote", "selection_radius",
    "growth_rate", "fastest_mode", "linear_spectrum", "evolve", "read_evolution", "selected_state", "periodic_state",
    # full axisymmetric closed forms
    "exact_growth_rate", "exact_fastest_mode", "exact_cutoff", "marginal_alpha_exact",
    "rayleigh_growth_rate", "stokes_growth_rate", "slender_growth_rate",
    # results
    "Result", "read_result", "CoexistenceResult", "CriticalPoint", "Profile", "FastestMode", "SelectedState",
    "EvolutionResult", "AxisymmetricState", "AxisymmetricSelectedState", "AxisymmetricEvolution",
    # sweeps and the phase map
    "sweep", "SweepResult", "phase_map", "PhaseMap",
    # errors
    "CapelasticError", "MaterialError", "AdmissibilityError", "NoSolutionError", "ConvergenceError",
    "CheckpointError", "KernelContractError",
]

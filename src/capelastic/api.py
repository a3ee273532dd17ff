"""The convenience API: solver shorthands on the models (``model.coexistence()``, ...).

Models are physics only and never import a solver; this module, part of the top-level package,
attaches to each model class a method per solver that imports the solver on first call.  The
dependency therefore points one way (solvers -> models), and a statics run still loads only the
statics solvers.
"""

from __future__ import annotations

import functools
import importlib

from .models import AxisymmetricModel, SlenderModel

_SLENDER = "capelastic.solvers.slender"
_AXI = "capelastic.solvers.axisymmetric"

#: (model class, method name, solver module, solver function)
SHORTHANDS = [
    (SlenderModel, "coexistence", f"{_SLENDER}.coexistence", "coexistence"),
    (SlenderModel, "spinodal_radii", f"{_SLENDER}.coexistence", "spinodal_radii"),
    (SlenderModel, "critical_point", f"{_SLENDER}.coexistence", "critical_point"),
    (SlenderModel, "coexistence_profile", f"{_SLENDER}.profiles", "coexistence_profile"),
    (SlenderModel, "profile", f"{_SLENDER}.profiles", "profile"),
    (SlenderModel, "bead", f"{_SLENDER}.profiles", "bead"),
    (SlenderModel, "growth_rate", f"{_SLENDER}.dispersion", "growth_rate"),
    (SlenderModel, "fastest_mode", f"{_SLENDER}.dispersion", "fastest_mode"),
    (SlenderModel, "linear_spectrum", f"{_SLENDER}.dispersion", "linear_spectrum"),
    (SlenderModel, "evolve", f"{_SLENDER}.timestepping", "evolve"),
    (SlenderModel, "selected_state", f"{_SLENDER}.selection", "selected_state"),
    (SlenderModel, "periodic_state", f"{_SLENDER}.selection", "periodic_state"),
    (AxisymmetricModel, "growth_rate", f"{_AXI}.stability", "growth_rate"),
    (AxisymmetricModel, "spectrum", f"{_AXI}.stability", "spectrum"),
    (AxisymmetricModel, "eigenmode", f"{_AXI}.stability", "eigenmode"),
    (AxisymmetricModel, "fastest_mode", f"{_AXI}.stability", "fastest_mode"),
    (AxisymmetricModel, "marginal_alpha", f"{_AXI}.stability", "marginal_alpha"),
    (AxisymmetricModel, "cutoff", f"{_AXI}.stability", "cutoff"),
    (AxisymmetricModel, "periodic_state", f"{_AXI}.equilibrium", "periodic_state"),
    (AxisymmetricModel, "selected_state", f"{_AXI}.equilibrium", "selected_state"),
    (AxisymmetricModel, "evolve", f"{_AXI}.dynamics", "evolve"),
]


def _make(module: str, func: str):
    def method(self, *args, **kwargs):
        return getattr(importlib.import_module(module), func)(self, *args, **kwargs)

    method.__name__ = func
    method.__qualname__ = func
    method.__doc__ = f"Shorthand for :func:`{module}.{func}` (first argument: this model)."
    method._shorthand_of = (module, func)
    return method


def attach() -> None:
    for cls, name, module, func in SHORTHANDS:
        if name not in cls.__dict__:
            setattr(cls, name, _make(module, func))


@functools.lru_cache(maxsize=None)
def resolve(module: str, func: str):
    """The solver function behind a shorthand (imports it)."""
    return getattr(importlib.import_module(module), func)


attach()

r"""The model protocol: what every model (slender, full axisymmetric) offers the solvers.

A model is *physics only*: from the total energy (surface + elastic, :mod:`capelastic.energies`)
it derives with sympy the equations of each problem it poses, and asks :mod:`capelastic.codegen`
for compiled kernels.  It never imports a solver; solvers talk to it through

* :attr:`Model.parameters` -- every run-time parameter by name (``alpha``, the energy's and the
  material's parameters, model-specific ones such as ``prestretch``), and :attr:`Model.par`, the
  same values as the float64 array the kernels read (layout :attr:`Model.parameter_names`);
* :meth:`Model.with_parameters` -- the same model at other parameter values, sharing the symbolic
  derivations and the compiled kernels (a new value never recompiles);
* :meth:`Model.kernels` -- the compiled kernel module of one kind, derived and compiled on first
  request (only the kinds a run uses are ever built);
* :attr:`Model.key` and :attr:`Model.structure_key` -- hashable identities (with and without the
  parameter values) under which solvers memoise results in their own caches (solvers never write
  into a model);
* model-specific problem methods (residuals, Jacobians, mass operators, linearisations).
"""

from __future__ import annotations

from typing import Callable

import attrs
import numpy as np

from ..energies import TotalEnergy, as_energy
from ..materials import Material


class Physics:
    """Symbolic derivations shared by every model of the same energy *structure* (classes and
    densities, not parameter values).  Subclasses add cached sympy properties."""

    _INSTANCES: dict = {}

    def __init__(self, energy: TotalEnergy):
        self.energy = energy
        #: Names of the symbolic derivations performed so far (lazy: only what was asked for).
        self.derived: set[str] = set()
        #: kind -> KernelSet, for this structure
        self.kernel_sets: dict = {}

    @classmethod
    def for_energy(cls, energy: TotalEnergy):
        key = (cls, energy.cache_key, type(energy.elastic.material))
        inst = cls._INSTANCES.get(key)
        if inst is None:
            inst = cls._INSTANCES[key] = cls(energy)
        return inst

    def note(self, what: str) -> None:
        self.derived.add(what)


class Model:
    """Base class of the models (see the module docstring)."""

    #: Model-specific parameters beyond alpha, the energy's and the material's (name -> default).
    EXTRA_PARAMETERS: dict = {}
    #: Kernel kinds: kind -> builder(physics) -> list of codegen.Kernel (filled by subclasses).
    KERNEL_KINDS: dict[str, Callable] = {}
    #: Modules whose code shapes the generated kernels (their syntax trees enter the cache key).
    SHAPED_BY: tuple[str, ...] = ()
    PHYSICS = Physics
    NAME = "model"
    #: alpha = inf (a liquid) allowed?
    ALLOW_INF_ALPHA = False

    def __init__(self, material: Material | TotalEnergy, alpha: float, **extra):
        from ..validation import check_alpha

        self.energy = as_energy(material)
        self.material = self.energy.elastic.material
        self.alpha = check_alpha(alpha, allow_inf=self.ALLOW_INF_ALPHA)
        unknown = sorted(set(extra) - set(self.EXTRA_PARAMETERS))
        if unknown:
            raise TypeError(f"{type(self).__name__} has no parameter(s) {unknown}; it has alpha, "
                            f"{list(self.EXTRA_PARAMETERS)} and the energy's and material's {self.parameter_names[1:]}")
        for k, default in self.EXTRA_PARAMETERS.items():
            setattr(self, k, extra.get(k, default))
        self.physics = self.PHYSICS.for_energy(self.energy)
        self.par = np.ascontiguousarray(list(self._par_values()), dtype=np.float64)

    # ------------------------------------------------------------------ parameters
    def _alpha_value(self) -> float:
        return self.alpha

    def _par_values(self):
        yield self._alpha_value()
        yield from self.energy.parameters.values()
        yield from self.material.parameters.values()

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """Layout of :attr:`par`: alpha, the energy terms' parameters, the material's."""
        return ("alpha", *self.energy.parameters, *self.material.parameters)

    @property
    def parameters(self) -> dict[str, float]:
        """Every parameter of the model by name (alpha, model-specific, energy, material)."""
        out = {"alpha": float(self.alpha)}
        out.update({k: float(getattr(self, k)) for k in self.EXTRA_PARAMETERS})
        out.update(self.energy.parameters)
        out.update(self.material.parameters)
        return out

    def with_parameters(self, **changes) -> "Model":
        """The same model with some parameters changed (by name), sharing the symbolic derivations
        and compiled kernels; e.g. ``m.with_parameters(alpha=50.0, Jm=20.0)``."""
        known = set(self.parameters) | set(self.energy.field_names)
        unknown = sorted(set(changes) - known)
        if unknown:
            raise ValueError(f"{type(self).__name__} has no parameter(s) {unknown}; its parameters are {sorted(known)}")
        mat_changes = {k: v for k, v in changes.items() if k in self.material.parameters}
        en_changes = {k: v for k, v in changes.items() if k in self.energy.field_names}
        extra = {k: changes.get(k, getattr(self, k)) for k in self.EXTRA_PARAMETERS}
        energy = self.energy
        if mat_changes:
            from ..energies import ElasticEnergy

            mat = attrs.evolve(self.material, **mat_changes)
            energy = TotalEnergy(tuple(ElasticEnergy(mat) if isinstance(t, ElasticEnergy) else t for t in energy.terms))
        if en_changes:
            energy = energy.with_parameters(**en_changes)
        return type(self)(energy, changes.get("alpha", self.alpha), **extra)

    @property
    def structure_key(self) -> tuple:
        """Identity of the model's equations without parameter values (shared kernels)."""
        k = self.__dict__.get("_structure_key")
        if k is None:
            k = self.__dict__["_structure_key"] = (type(self).__name__, self.energy.cache_key)
        return k

    @property
    def key(self) -> tuple:
        """Hashable identity including every parameter value (for solver-side memoisation)."""
        k = self.__dict__.get("_key")
        if k is None:
            k = self.__dict__["_key"] = (*self.structure_key, tuple(sorted(self.parameters.items())))
        return k

    @property
    def derived(self) -> set[str]:
        """Names of the symbolic derivations performed so far for this model's structure."""
        return self.physics.derived

    @property
    def par_symbols(self) -> tuple:
        import sympy as sp

        return (sp.Symbol("alpha", positive=True), *self.energy.parameter_symbols, *self.material.parameter_symbols)

    # ------------------------------------------------------------------ kernels
    def kernels(self, kind: str):
        """The compiled kernel module of ``kind`` (derived and compiled on first request only).

        Raises ValueError for an unknown kind (the message lists the known ones).
        """
        from .. import codegen

        try:
            builder = self.KERNEL_KINDS[kind]
        except KeyError:
            raise ValueError(f"unknown kernel kind {kind!r}; known: {sorted(self.KERNEL_KINDS)}") from None
        ph = self.physics
        ks = ph.kernel_sets.get(kind)
        if ks is None:
            key = [self.energy.cache_key, self.material.cache_key, repr(self.parameter_names), kind]

            def build():
                out = builder(ph)
                # a kind may append run-time parameters of its own (e.g. the grid spacing)
                kernels, extra = out if isinstance(out, tuple) else (out, ())
                return kernels, (*self.par_symbols, *extra)

            ks = codegen.kernel_module(f"{self.NAME}-{kind}", key, build, shaped_by=self.SHAPED_BY)
            ph.kernel_sets[kind] = ks
        return ks

    def kernel_table(self, layout, kind: str) -> np.ndarray:
        """Addresses of the kernels of ``kind`` in the order of ``layout``, contract checked."""
        cache = self.physics.__dict__.setdefault("_tables", {})
        k = (kind, layout.name)
        if k not in cache:
            cache[k] = layout.bind(self.kernels(kind))
        return cache[k]

    def __repr__(self):
        extra = "".join(f", {k}={getattr(self, k)!r}" for k in self.EXTRA_PARAMETERS)
        return f"{type(self).__name__}({self.material!r}, alpha={self.alpha!r}{extra})"


def finite(name: str, value, lo=None, hi=None, *, lo_open=True, hi_open=True) -> float:
    """Alias of :func:`capelastic.validation.check_range`."""
    from ..validation import check_range

    return check_range(name, value, lo, hi, lo_open=lo_open, hi_open=hi_open)

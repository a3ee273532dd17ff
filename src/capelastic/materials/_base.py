"""The abstract incompressible isotropic hyperelastic material.

A material is its strain-energy density ``W`` per unit reference volume, in units of the
initial shear modulus ``mu``, written as a sympy expression of the first two invariants of the
right Cauchy-Green tensor (``I3 = 1`` by incompressibility).  Everything else -- the slender
line energy, stresses, Jacobians -- is derived from it symbolically.
"""

from __future__ import annotations

import hashlib
import math
from typing import ClassVar

import attrs
import sympy as sp

from ..errors import MaterialError

#: Invariant symbols handed to :meth:`Material.strain_energy`.
I1, I2 = sp.symbols("I1 I2", positive=True)

_REGISTRY: dict[str, type["Material"]] = {}


def _norm(name: str) -> str:
    return name.lower().replace("-", "").replace("_", "")


def registered_materials() -> dict[str, type["Material"]]:
    """Name -> class of every material class defined so far (built-in and user subclasses).

    One registry serves the command line, sweeps, the phase map and every file reader: a class is
    registered under its ``name`` (if it sets one), its class name and ``module:qualname``.
    """
    return dict(_REGISTRY)


@attrs.define(frozen=True)
class Material:
    r"""Base class of incompressible isotropic hyperelastic materials.

    A subclass declares its dimensionless parameters as attrs fields and defines
    :meth:`strain_energy`.  That is all: stresses, the slender energy and every kernel are
    derived from it.  Template of a user material::

        import attrs, sympy as sp
        import capelastic as ce

        @attrs.define(frozen=True)
        class Fung(ce.Material):
            b: float = 1.0          # stiffening parameter (dimensionless)

            def strain_energy(self, I1, I2, b):
                # W / mu; initial shear modulus 1, W = 0 at I1 = I2 = 3
                return (sp.exp(b * (I1 - 3)) - 1) / (2 * b)

    The framework checks that :math:`W(3, 3) = 0` and that the initial shear modulus
    :math:`\mu_0 = 2 (W_{,I_1} + W_{,I_2})|_{I_1=I_2=3}` equals 1, and raises
    :class:`~capelastic.MaterialError` otherwise.

    Parameter values never enter compiled code: kernels take them as run-time arguments, so a new
    value of a parameter compiles nothing.
    """

    #: Short name used on the command line and in HDF5 files; defaults to the class name.
    name: ClassVar[str] = ""

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        key = cls.__dict__.get("name") or cls.__name__
        _REGISTRY[key] = cls
        _REGISTRY[cls.__name__] = cls
        _REGISTRY[f"{cls.__module__}:{cls.__qualname__}"] = cls

    # ------------------------------------------------------------------ user interface
    def strain_energy(self, I1, I2, **params):  # pragma: no cover - abstract
        """Return W(I1, I2) / mu as a sympy expression (parameters arrive as symbols)."""
        raise NotImplementedError

    def domain(self, I1, I2, **params):
        """Admissibility constraint: a sympy expression that is > 0 where W is defined.

        ``None`` (the default) means admissible everywhere.  Gent returns ``Jm - (I1 - 3)``.
        """
        return None

    def check_parameters(self) -> None:
        """Raise ValueError for inadmissible parameter values (override in subclasses)."""
        for name, value in self.parameters.items():
            if not math.isfinite(value):
                raise ValueError(f"{type(self).__name__}: parameter {name}={value!r} must be finite")

    # ------------------------------------------------------------------ derived, cached
    @property
    def parameter_names(self) -> tuple[str, ...]:
        return tuple(f.name for f in attrs.fields(type(self)))

    @property
    def parameters(self) -> dict[str, float]:
        """Parameter name -> value, in declaration order."""
        return {n: float(getattr(self, n)) for n in self.parameter_names}

    @property
    def parameter_symbols(self) -> tuple[sp.Symbol, ...]:
        return tuple(sp.Symbol(n, real=True) for n in self.parameter_names)

    def energy_expr(self) -> sp.Expr:
        """W(I1, I2) with the parameters as symbols (cached per class)."""
        return _energy_expr(self)

    def domain_expr(self):
        return _domain_expr(self)

    @property
    def cache_key(self) -> str:
        """Hash of everything of the material that shapes generated code (not parameter values)."""
        key = (type(self), "cache_key")
        if key not in _EXPR_CACHE:
            _EXPR_CACHE[key] = self._cache_key()
        return _EXPR_CACHE[key]

    def _cache_key(self) -> str:
        W = self.energy_expr()
        g = self.domain_expr()
        text = "|".join(
            [type(self).__module__, type(self).__qualname__, sp.srepr(W), sp.srepr(g), repr(self.parameter_names)]
        )
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def W(self, I1_value: float, I2_value: float) -> float:
        """Numerical W at given invariants and this material's parameters (slow; for checks)."""
        W = self.energy_expr().subs(self._subs())
        val = complex(W.subs({I1: I1_value, I2: I2_value}).evalf(30))
        return val.real

    def _subs(self) -> dict:
        return dict(zip(self.parameter_symbols, self.parameters.values()))

    def initial_shear_modulus(self) -> float:
        W = self.energy_expr()
        mu0 = 2 * (sp.diff(W, I1) + sp.diff(W, I2))
        return float(mu0.subs({I1: 3, I2: 3}).subs(self._subs()).evalf(30))

    def validate(self) -> None:
        """Check normalisation: W(3, 3) = 0 and initial shear modulus 1 (to 1e-12)."""
        import numbers

        for n in self.parameter_names:  # a real number, before any law-specific check reads it
            v = getattr(self, n)
            if isinstance(v, bool) or not isinstance(v, numbers.Real):
                raise ValueError(f"{type(self).__name__}: {n}={v!r} must be a real number")
        self.check_parameters()
        W0 = self.W(3.0, 3.0)
        if not abs(W0) < 1e-12:
            raise MaterialError(
                f"{type(self).__name__}: strain energy must vanish in the reference state, "
                f"got W(I1=3, I2=3) = {W0!r} (parameters {self.parameters})"
            )
        mu0 = self.initial_shear_modulus()
        if not abs(mu0 - 1.0) < 1e-12:
            raise MaterialError(
                f"{type(self).__name__}: W must be written in units of the initial shear modulus, "
                f"got mu0 = 2 (dW/dI1 + dW/dI2) at I1 = I2 = 3 equal to {mu0!r}, expected 1 "
                f"(parameters {self.parameters})"
            )

    def __attrs_post_init__(self):
        self.validate()

    def to_dict(self) -> dict:
        """``{"type": name, "class": "module:qualname", **parameters}`` (numbers and strings only)."""
        # the class's own name only: a user subclass of Gent must not be written as "gent"
        cls = type(self)
        return {"type": cls.__dict__.get("name") or cls.__name__, "class": f"{cls.__module__}:{cls.__qualname__}",
                **self.parameters}


_EXPR_CACHE: dict = {}


def _energy_expr(material: Material) -> sp.Expr:
    key = (type(material), "W")
    if key not in _EXPR_CACHE:
        syms = material.parameter_symbols
        W = material.strain_energy(I1, I2, **dict(zip(material.parameter_names, syms)))
        W = sp.sympify(W) if isinstance(W, (int, float)) else W
        if not isinstance(W, sp.Basic):
            raise MaterialError(
                f"{type(material).__name__}.strain_energy must return a sympy expression, got {type(W).__name__}"
            )
        _EXPR_CACHE[key] = W
    return _EXPR_CACHE[key]


def _domain_expr(material: Material):
    key = (type(material), "domain")
    if key not in _EXPR_CACHE:
        syms = material.parameter_symbols
        _EXPR_CACHE[key] = material.domain(I1, I2, **dict(zip(material.parameter_names, syms)))
    return _EXPR_CACHE[key]


def material_class(spec: str, *, allow_import: bool = True) -> type[Material]:
    """The material class named by ``spec``.

    ``spec`` is a registered name (``"neo-hookean"``, ``"gent"``, ``"mooney-rivlin"``, a class name;
    case, ``-`` and ``_`` do not matter) or ``"package.module:Class"``, which imports the module
    (with :mod:`importlib`; nothing is evaluated) if it is not imported yet and ``allow_import``.
    """
    import importlib
    import sys

    if not isinstance(spec, str) or not spec:
        raise MaterialError(f"material={spec!r} must be a name or 'module:Class'")
    if spec in _REGISTRY:
        return _REGISTRY[spec]
    if ":" in spec:
        mod_name, _, qual = spec.partition(":")
        if not (all(p.isidentifier() for p in mod_name.split(".")) and all(p.isidentifier() for p in qual.split("."))):
            raise MaterialError(f"material={spec!r}: 'module:Class' must be dotted identifiers")
        if mod_name not in sys.modules and not allow_import:
            raise MaterialError(f"material class {spec!r} is not defined in this process: import {mod_name} first")
        try:
            obj = importlib.import_module(mod_name)
        except ImportError as exc:
            raise MaterialError(f"material={spec!r}: cannot import module {mod_name!r} ({exc})") from None
        for part in qual.split("."):
            obj = getattr(obj, part, None)
            if obj is None:
                raise MaterialError(f"material={spec!r}: module {mod_name!r} has no {qual!r}")
        if not (isinstance(obj, type) and issubclass(obj, Material)):
            raise MaterialError(f"material={spec!r} is not a capelastic Material subclass")
        return obj
    by_norm = {_norm(k): v for k, v in _REGISTRY.items() if ":" not in k}
    by_norm.update({"nh": by_norm.get("neohookean"), "mr": by_norm.get("mooneyrivlin")})
    cls = by_norm.get(_norm(spec))
    if cls is None:
        known = sorted(k for k in _REGISTRY if ":" not in k)
        raise MaterialError(f"unknown material {spec!r}; known: {known}, or give 'package.module:Class'")
    return cls


def load_material(spec, **params) -> Material:
    """A material from a name or ``module:Class`` and its parameters (others are an error).

    >>> load_material("gent", Jm=20.0)
    Gent(Jm=20.0)
    """
    if isinstance(spec, Material):
        return attrs.evolve(spec, **params) if params else spec
    cls = material_class(spec)
    names = [f.name for f in attrs.fields(cls)]
    unknown = sorted(set(params) - set(names))
    if unknown:
        raise ValueError(f"material {spec!r} ({cls.__name__}) has no parameter(s) {unknown}; its parameters are {names}")
    try:
        return cls(**{k: float(v) for k, v in params.items()})
    except (TypeError, ValueError) as exc:
        if isinstance(exc, MaterialError):
            raise
        raise ValueError(f"material {spec!r}: {exc}") from None


def material_from_dict(d: dict, *, allow_import: bool = False) -> Material:
    """Rebuild a material from :meth:`Material.to_dict` output (registry lookup, never eval).

    A class that is not registered in this process is imported from its ``"class"`` record only with
    ``allow_import=True`` (a file names the module; importing runs its code).
    """
    d = dict(d)
    if "type" not in d:
        raise MaterialError(f"material record {d!r} has no 'type' key")
    name = d.pop("type")
    qual = d.pop("class", None)
    cls = None
    if qual is not None and qual in _REGISTRY:
        cls = _REGISTRY[qual]
    elif qual is not None and allow_import:
        cls = material_class(str(qual))
    elif name in _REGISTRY:
        cls = _REGISTRY[name]
    if cls is None:
        raise MaterialError(
            f"unknown material type {name!r}; known: {sorted(k for k in _REGISTRY if ':' not in k)} (define or import "
            f"the class {qual or name!r} first)")
    names = [f.name for f in attrs.fields(cls)]
    unknown = sorted(set(d) - set(names))
    if unknown:
        raise MaterialError(f"material type {name!r} has parameters {names}, not {unknown}")
    return cls(**{k: float(v) for k, v in d.items()})

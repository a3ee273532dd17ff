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


def registered_materials() -> dict[str, type["Material"]]:
    """Name -> class of every material class defined so far (built-in and user subclasses)."""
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
        # the class's own name only: a user subclass of Gent must not be written as "gent"
        return {"type": type(self).__dict__.get("name") or type(self).__name__, **self.parameters}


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


def material_from_dict(d: dict) -> Material:
    """Rebuild a material from :meth:`Material.to_dict` output (registry lookup, no eval)."""
    d = dict(d)
    if "type" not in d:
        raise MaterialError(f"material record {d!r} has no 'type' key")
    name = d.pop("type")
    try:
        cls = _REGISTRY[name]
    except KeyError:
        raise MaterialError(
            f"unknown material type {name!r}; known: {sorted(_REGISTRY)} (define or import the class first)"
        ) from None
    names = [f.name for f in attrs.fields(cls)]
    unknown = sorted(set(d) - set(names))
    if unknown:
        raise MaterialError(f"material type {name!r} has parameters {names}, not {unknown}")
    return cls(**{k: float(v) for k, v in d.items()})

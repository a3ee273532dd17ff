r"""Energy functionals of the paper's ``eq:energy``, composable with ``+``.

The total energy is surface + elastic.  Each term supplies what the models derive everything
from:

* its slender line density (per unit current length, units :math:`\gamma h_0`, the common factor
  :math:`\pi` omitted as in the paper),

  .. math:: \mathcal F[h] = \pi \int \mathrm dz \left( a(h)\sqrt{1 + h'^2} + w(h)/\alpha - p h^2 \right),
            \qquad a(h) = 2\gamma h \ \text{(constant surface tension)};

* for the full axisymmetric model, the surface energy per unit *current* area (units of the
  reference surface tension) and the strain energy density of the material.

Term parameters (the surface tension ``gamma`` of :class:`SurfaceEnergy`, a user term's fields) are
run-time parameters like the material's: a new value compiles nothing.

Lengths are in units of :math:`h_0`; :math:`\alpha = \gamma_0/(\mu h_0)` with the reference surface
tension :math:`\gamma_0` (so ``SurfaceEnergy(gamma=1)`` is the paper's case).
"""

from __future__ import annotations

import hashlib

import attrs
import sympy as sp

from ..materials import I1, I2, Material


class Energy:
    """Base class of energy terms; ``a + b`` builds a :class:`TotalEnergy`.

    A term is an attrs class; its float fields are its run-time parameters.
    """

    def __add__(self, other: "Energy") -> "TotalEnergy":
        if not isinstance(other, Energy):
            return NotImplemented
        return TotalEnergy(tuple(_terms(self)) + tuple(_terms(other)))

    # ------------------------------------------------------------------ parameters
    @property
    def parameters(self) -> dict[str, float]:
        """Run-time parameters of this term (float attrs fields), name -> value."""
        if not attrs.has(type(self)):
            return {}
        return {f.name: float(getattr(self, f.name)) for f in attrs.fields(type(self))
                if f.type in (float, "float") or isinstance(getattr(self, f.name), float)}

    @property
    def parameter_symbols(self) -> tuple:
        return tuple(sp.Symbol(n, real=True) for n in self.parameters)

    def _symbols(self) -> dict:
        return dict(zip(self.parameters, self.parameter_symbols))

    @property
    def cache_key(self) -> str:
        """What of the term shapes generated code: its class and its density (not the values)."""
        k = (type(self), tuple(self.parameters))
        if k not in _KEYS:
            h, hp, a = sp.symbols("h hp alpha", real=True)
            text = "|".join([type(self).__module__, type(self).__qualname__, repr(tuple(self.parameters)),
                             sp.srepr(self.slender_density(h, hp, a))])
            _KEYS[k] = hashlib.sha256(text.encode()).hexdigest()[:16]
        return _KEYS[k]

    def slender_density(self, h, hp, alpha):  # pragma: no cover - abstract
        """Line density of the term in the slender model (sympy expression in h, h', alpha, with the
        term's parameters as symbols)."""
        raise NotImplementedError


_KEYS: dict = {}


def _terms(e):
    return e.terms if isinstance(e, TotalEnergy) else (e,)


@attrs.frozen
class SurfaceEnergy(Energy):
    r"""Capillary energy with a surface energy :math:`\gamma` per unit current area.

    ``gamma`` is in units of the reference surface tension :math:`\gamma_0` (1 is the paper's case;
    the unit of stress is :math:`\gamma_0/h_0`).  Slender line density
    :math:`a(h)\sqrt{1 + h'^2}` with :math:`a = 2\gamma h` (``eq:energy``).

    A subclass may override :meth:`area_density` (e.g. a surface tension depending on the radius)
    or :meth:`slender_density`; the profile solvers need a density of the form
    :math:`a(h)\sqrt{1+h'^2}` (checked symbolically, a clear error otherwise).

    ``gamma = 1`` is the unit of stress and is built into the derived expressions (they are then the
    paper's ``nd_P``, ``nd_T``); another value is a run-time parameter ``gamma`` of the model (its
    own kernel structure, compiled once for all such values).
    """

    gamma: float = 1.0

    @property
    def parameters(self) -> dict[str, float]:
        # gamma = 1 is the unit of stress (the paper's case): built into the expressions, so that they
        # read as the paper's nd_P / nd_T; any other value is a run-time parameter "gamma"
        return {} if self.gamma == 1.0 else {"gamma": float(self.gamma)}

    def __attrs_post_init__(self):
        import math

        g = float(self.gamma)
        if not (math.isfinite(g) and g > 0):
            raise ValueError(f"SurfaceEnergy: gamma={self.gamma!r} is outside the admissible range 0 < gamma < inf")

    def area_density(self, gamma=1):
        """Surface energy per unit current area (sympy, units :math:`\\gamma_0`); ``gamma`` arrives
        as a symbol (or 1, the unit)."""
        return gamma

    def slender_density(self, h, hp, alpha):
        g = self.area_density(**self._symbols())
        return 2 * g * h * sp.sqrt(1 + hp**2)


@attrs.frozen
class ElasticEnergy(Energy):
    r"""Slender elastic energy :math:`w(h)/\alpha`, :math:`w(h) = h^2 W(\lambda, \lambda^{-1/2},
    \lambda^{-1/2})` with axial stretch :math:`\lambda = 1/h^2` (``eq:wh`` for neo-Hookean).

    Its parameters are the material's (kept on the material).
    """

    material: Material

    @property
    def parameters(self) -> dict[str, float]:
        return {}

    @property
    def cache_key(self) -> str:
        return "elastic:" + self.material.cache_key

    def line_energy(self, h) -> sp.Expr:
        """w(h) in units of mu h0^2 (sympy), built from the material's W(I1, I2)."""
        lam = 1 / h**2
        W = self.material.energy_expr()
        return h**2 * W.subs({I1: lam**2 + 2 / lam, I2: 2 * lam + 1 / lam**2})

    def slender_density(self, h, hp, alpha):
        return self.line_energy(h) / alpha


@attrs.frozen
class TotalEnergy(Energy):
    """Sum of energy terms."""

    terms: tuple

    def slender_density(self, h, hp, alpha):
        return sum((t.slender_density(h, hp, alpha) for t in self.terms), sp.S.Zero)

    @property
    def parameters(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for t in self.terms:
            for k, v in t.parameters.items():
                if k in out:
                    raise ValueError(f"two energy terms both have a parameter named {k!r}")
                out[k] = v
        return out

    @property
    def cache_key(self) -> str:
        parts = tuple(t.cache_key for t in self.terms)
        k = _KEYS.get(parts)
        if k is None:
            k = _KEYS[parts] = hashlib.sha256("+".join(parts).encode()).hexdigest()[:16]
        return k

    @property
    def elastic(self) -> ElasticEnergy:
        el = [t for t in self.terms if isinstance(t, ElasticEnergy)]
        if len(el) != 1:
            raise ValueError(f"a model needs exactly one ElasticEnergy term, got {len(el)}")
        return el[0]

    @property
    def surface(self) -> SurfaceEnergy:
        s = [t for t in self.terms if isinstance(t, SurfaceEnergy)]
        if len(s) != 1:
            raise ValueError(f"a model needs exactly one SurfaceEnergy term, got {len(s)}")
        return s[0]

    @property
    def field_names(self) -> tuple[str, ...]:
        """Every float field of the terms (material excluded), run-time parameter or built in."""
        out = []
        for t in self.terms:
            if attrs.has(type(t)) and not hasattr(t, "material"):
                out += [f.name for f in attrs.fields(type(t))]
        return tuple(out)

    def with_parameters(self, **values) -> "TotalEnergy":
        """The same terms with some term fields replaced (material parameters excluded)."""
        terms = []
        left = dict(values)
        for t in self.terms:
            names = [f.name for f in attrs.fields(type(t))] if attrs.has(type(t)) and not hasattr(t, "material") else []
            mine = {k: left.pop(k) for k in list(left) if k in names}
            terms.append(attrs.evolve(t, **mine) if mine else t)
        if left:
            raise ValueError(f"no energy term has parameter(s) {sorted(left)}")
        return TotalEnergy(tuple(terms))


def as_energy(material_or_energy) -> TotalEnergy:
    """A :class:`TotalEnergy` from a material (surface + elastic, the paper's ``eq:energy``) or an
    energy."""
    if isinstance(material_or_energy, Material):
        return SurfaceEnergy() + ElasticEnergy(material_or_energy)
    if isinstance(material_or_energy, TotalEnergy):
        return material_or_energy
    if isinstance(material_or_energy, Energy):
        return TotalEnergy((material_or_energy,))
    raise TypeError(f"material must be a capelastic Material or Energy, got {type(material_or_energy).__name__}")

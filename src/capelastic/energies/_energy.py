r"""Energy functionals of the paper's ``eq:energy``, composable with ``+``.

Each term supplies its slender line density (per unit current length, in units of
:math:`\gamma h_0`, the common factor :math:`\pi` omitted as in the paper):

.. math:: \mathcal F[h] = \pi \int \mathrm dz \left( 2 h \sqrt{1 + h'^2} + w(h)/\alpha - p h^2 \right).

Lengths are in units of :math:`h_0`; :math:`\alpha = \gamma/(\mu h_0)`.
"""

from __future__ import annotations

import attrs
import sympy as sp

from ..materials import I1, I2, Material


class Energy:
    """Base class of energy terms; ``a + b`` builds a :class:`TotalEnergy`."""

    def __add__(self, other: "Energy") -> "TotalEnergy":
        return TotalEnergy(tuple(_terms(self)) + tuple(_terms(other)))

    def slender_density(self, h, hp, alpha):  # pragma: no cover - abstract
        """Line density of the term in the slender model (sympy expression in h, h', alpha)."""
        raise NotImplementedError


def _terms(e):
    return e.terms if isinstance(e, TotalEnergy) else (e,)


@attrs.frozen
class SurfaceEnergy(Energy):
    r"""Capillary energy :math:`2\gamma h\sqrt{1 + h'^2}` with constant surface tension.

    ``gamma`` is in units of the reference surface tension (1 is the paper's case; the unit of
    stress is :math:`\gamma/h_0`).  A strain-dependent surface energy subclasses this and returns a
    density that depends on the surface stretch.
    """

    gamma: float = 1.0

    def slender_density(self, h, hp, alpha):
        return 2 * sp.Float(self.gamma) * h * sp.sqrt(1 + hp**2) if self.gamma != 1.0 else 2 * h * sp.sqrt(1 + hp**2)


@attrs.frozen
class ElasticEnergy(Energy):
    r"""Slender elastic energy :math:`w(h)/\alpha`, :math:`w(h) = h^2 W(\lambda, \lambda^{-1/2},
    \lambda^{-1/2})` with axial stretch :math:`\lambda = 1/h^2` (``eq:wh`` for neo-Hookean)."""

    material: Material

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

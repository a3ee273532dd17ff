"""Results about uniform cylinders: the coexisting (COAS) pair and the critical point."""

from __future__ import annotations

import math

import attrs

from .base import Result


@attrs.define(eq=False, kw_only=True, frozen=True)
class CoexistenceResult(Result):
    r"""Coexisting uniform cylinders h1 < h2 (``eq_P``, ``eq_T``).

    Attributes
    ----------
    h1, h2 : float
        Thread and cylinder radii (units h0).
    pbar : float
        Common pressure, paper's convention :math:`\bar p = p h_0/\gamma + 3/(2\alpha)` (``nd_P``).
    Tbar : float
        Common tension :math:`T/(\pi\gamma h_0)` (``nd_T``).
    alpha : float
    spinodal : tuple
        (h_s1, h_s2), the radii where alpha_s(h) = alpha.
    error_estimate : float
        Forward-error estimate of h1 and h2 (relative): the kernels' measured rounding noise through
        the conditioning of the equations solved; at most ``tolerance``.
    tolerance : float
        The relative accuracy the pair was asked for (``coexistence(tol=...)``).
    """

    KIND = "coexistence"
    UNITS = {"h1": "h0", "h2": "h0", "pbar": "gamma/h0", "Tbar": "pi gamma h0"}

    h1: float
    h2: float
    pbar: float
    Tbar: float
    alpha: float
    spinodal: tuple = (math.nan, math.nan)
    error_estimate: float = math.nan
    tolerance: float = math.nan

    def to_dict(self) -> dict:
        return {"alpha": self.alpha, "h1": self.h1, "h2": self.h2, "pbar": self.pbar, "Tbar": self.Tbar,
                "spinodal": list(self.spinodal), "error_estimate": self.error_estimate, "tolerance": self.tolerance,
                "material": self.material.to_dict()}


@attrs.define(eq=False, kw_only=True, frozen=True)
class CriticalPoint(Result):
    r"""Critical point of coexistence: :math:`\alpha_c = \min_h\alpha_s(h)` at radius :math:`h_c`."""

    KIND = "critical-point"
    UNITS = {"h_c": "h0", "pbar": "gamma/h0", "Tbar": "pi gamma h0"}

    alpha_c: float
    h_c: float
    pbar: float
    Tbar: float

    def to_dict(self) -> dict:
        return {"alpha_c": self.alpha_c, "h_c": self.h_c, "pbar": self.pbar, "Tbar": self.Tbar,
                "material": self.material.to_dict()}

r"""Coexistence of uniform cylinders (COAS) and the critical point.

Two uniform cylinders of radii :math:`h_1 < h_2` coexist when they share the pressure and the
tension (``eq_P``, ``eq_T``; exact beyond the slender limit, section "conservation laws"):

.. math:: P(h_1) = P(h_2), \qquad T_u(h_1) = T_u(h_2).

Along uniform states :math:`\mathrm dT_u = -h^2\,\mathrm dP` and
:math:`P'(h) = -h^{-2}(1 - \alpha_s(h)/\alpha)`, so P rises on the stable branches
(:math:`\alpha < \alpha_s`) and falls on the spinodal interval :math:`(h_{s1}, h_{s2})`.  The solver
therefore never works on the ill-conditioned 2x2 system near its trivial root :math:`h_1 = h_2`:
for a cylinder radius :math:`h_2 > h_{s2}` it finds the unique thread :math:`h_1(h_2) < h_{s1}` with
equal pressure (a bracketed monotone root), then the root of
:math:`G(h_2) = T_u(h_2) - T_u(h_1(h_2))`, which the equal-area (Maxwell) construction brackets.
Both are bracketed roots (Brent) to full double precision.

The critical point is the minimum of the spinodal function, :math:`\alpha_c = \min_h \alpha_s(h)`
(:math:`\sqrt{32}` at :math:`h_c = 2^{-1/6}` for neo-Hookean).
"""

from __future__ import annotations

import math

import attrs
import numpy as np
from scipy.optimize import brentq

from ..errors import NoSolutionError
from ..models._slender import H_MAX, H_MIN, SlenderModel
from ..results.uniform import CoexistenceResult, CriticalPoint

_XTOL = 1e-15


def _root(f, a, b):
    return brentq(f, a, b, xtol=_XTOL * max(abs(a), abs(b), 1e-300), rtol=8.9e-16, maxiter=200)


def _scan_range(model: SlenderModel) -> tuple[float, float]:
    """Radii where the uniform-state kernels are finite: inside the material's domain (1e-10 in
    from a locking radius, where W is infinite) and where W does not overflow (exponential laws)."""
    cache = model.__dict__.setdefault("_scan", {})
    if "range" not in cache:
        lo, hi = model.admissible_range() if model.material.domain_expr() is not None else (H_MIN, H_MAX)
        lo, hi = max(lo * (1 + 1e-10), H_MIN), min(hi * (1 - 1e-10), H_MAX)
        k = model.kernels("uniform")
        ok = lambda x: all(math.isfinite(f(x, model.par)) for f in (k.alpha_s, k.P, k.Tu))  # noqa: E731
        if not ok(lo):
            grid = np.geomspace(lo, 1.0, 200)
            lo = grid[np.argmax([ok(x) for x in grid])] * 1.05
        if not ok(hi):
            grid = np.geomspace(hi, 1.0, 200)
            hi = grid[np.argmax([ok(x) for x in grid])] / 1.05
        cache["range"] = (lo, hi)
    return cache["range"]


def critical_point(material_or_model, **kw) -> CriticalPoint:
    r"""Critical point of coexistence: :math:`\alpha_c = \min_h \alpha_s(h)` and :math:`h_c`.

    Parameters
    ----------
    material_or_model : Material or SlenderModel

    Returns
    -------
    CriticalPoint
        ``alpha_c``, ``h_c`` and the pressure ``pbar`` and tension ``Tbar`` of the cylinder there.
    """
    model = material_or_model if isinstance(material_or_model, SlenderModel) else SlenderModel(material_or_model, alpha=10.0)
    cache = model.__dict__.setdefault("_scan", {})
    if "critical_point" in cache:  # alpha-independent: one scan per model
        return cache["critical_point"]
    cache["critical_point"] = _critical_point(model)
    return cache["critical_point"]


def _critical_point(model: SlenderModel) -> CriticalPoint:
    k = model.kernels("uniform")
    par = model.par
    lo, hi = _scan_range(model)
    # Log-spaced scan finds the global minimum of alpha_s; the polish is a bracketed root of alpha_s'.
    hs = np.geomspace(lo, hi, 801)[1:-1]
    a = np.array([k.alpha_s(x, par) for x in hs])
    i = int(np.nanargmin(a))
    if i == 0 or i == len(hs) - 1:
        raise NoSolutionError(
            f"{model.material!r}: the spinodal function alpha_s(h) has no interior minimum in {lo:.3g} < h < {hi:.3g}; "
            "no critical point of coexistence"
        )
    hc = _root(lambda x: k.dalpha_s(x, par), hs[i - 1], hs[i + 1])
    ac = k.alpha_s(hc, par)
    mc = SlenderModel(model.material, alpha=ac)
    return CriticalPoint(alpha_c=ac, h_c=hc, pbar=mc.uniform_pressure(hc), Tbar=mc.uniform_tension(hc), material=model.material)


def spinodal_radii(model: SlenderModel) -> tuple[float, float]:
    """Radii h_s1 < h_c < h_s2 where alpha_s(h) = alpha (limits of linear instability)."""
    cp = critical_point(model)
    k = model.kernels("uniform")
    par, alpha = model.par, model.alpha
    if not alpha > cp.alpha_c:
        raise NoSolutionError(
            f"alpha={alpha!r} is below the critical point: coexistence needs alpha > alpha_c = {cp.alpha_c:.12g} "
            f"for {model.material!r}"
        )
    lo, hi = _scan_range(model)
    f = lambda x: k.alpha_s(x, par) - alpha  # noqa: E731
    if not (f(lo) > 0 and f(hi) > 0):
        raise NoSolutionError(
            f"alpha={alpha!r}: the spinodal interval of {model.material!r} reaches the edge of the admissible radii "
            f"({lo:.3g}, {hi:.3g}); no coexistence inside the material's domain"
        )
    return _root(f, lo, cp.h_c), _root(f, cp.h_c, hi)


def coexistence(model: SlenderModel) -> CoexistenceResult:
    r"""The COAS pair :math:`(h_1, h_2)` of ``eq_P``/``eq_T`` with its :math:`\bar p` and :math:`\bar T`.

    Raises
    ------
    NoSolutionError
        If alpha is at or below the critical point alpha_c (message gives alpha_c).
    """
    cache = model.__dict__.setdefault("_scan", {})
    if "coexistence" not in cache:  # solvers built on it (profiles, selection) ask repeatedly
        cache["coexistence"] = _coexistence(model)
    return cache["coexistence"]


def _coexistence(model: SlenderModel) -> CoexistenceResult:
    k = model.kernels("uniform")
    par = model.par
    hs1, hs2 = spinodal_radii(model)
    lo, hi = _scan_range(model)
    P = lambda x: k.P(x, par)  # noqa: E731
    Tu = lambda x: k.Tu(x, par)  # noqa: E731
    Ps1 = P(hs1)

    # The outer unknown is the cylinder radius h2: the thread's pressure is steep (P'(h1) ~ 1/h1^2)
    # and the cylinder's flat, so h1(h2) is well conditioned while h2(h1) amplifies rounding by
    # (h2/h1)^2 (3e5 at alpha = 1e4).
    def h1_of(h2):
        p2 = P(h2)
        if P(hs1) <= p2:  # end of the bracket: the spinodal point itself
            return hs1
        if P(lo) >= p2:
            return lo
        return _root(lambda x: P(x) - p2, lo, hs1)

    if not P(hi) > Ps1:
        raise NoSolutionError(f"alpha={model.alpha!r}: no cylinder branch with the thread's pressure inside h < {hi:.3g}")
    hB = _root(lambda x: P(x) - Ps1, hs2, hi)
    G = lambda h2: Tu(h2) - Tu(h1_of(h2))  # noqa: E731
    gA, gB = G(hs2), G(hB)
    if not gA * gB < 0:
        # Near the critical point G ~ (h2 - h1)^3 sinks below rounding: say so rather than guess.
        raise NoSolutionError(
            f"alpha={model.alpha!r}: equal-area construction not bracketed (G={gA:.3g}, {gB:.3g}) for "
            f"{model.material!r}; alpha - alpha_c = {model.alpha - critical_point(model).alpha_c:.3g} is below the "
            "conditioning limit of the tension difference (~1e-8 alpha_c) if it is that small"
        )
    h2 = _root(G, hs2, hB)
    h1 = h1_of(h2)
    return CoexistenceResult(h1=h1, h2=h2, pbar=P(h1), Tbar=Tu(h1), alpha=model.alpha, material=model.material,
                             spinodal=(hs1, hs2))

r"""Coexistence of uniform cylinders (COAS), the spinodal radii and the critical point.

Two uniform cylinders of radii :math:`h_1 < h_2` coexist when they share the pressure and the
tension (``eq_P``, ``eq_T``; exact beyond the slender limit, section "conservation laws"):

.. math:: P(h_1) = P(h_2), \qquad T_u(h_1) = T_u(h_2).

Along uniform states :math:`\mathrm dT_u = -h^2\,\mathrm dP`, and P falls on the spinodal interval
:math:`(h_{s1}, h_{s2})` where :math:`\alpha > \alpha_s(h)`.  The solver therefore never works on
the ill-conditioned 2x2 system near its trivial root :math:`h_1 = h_2`: for a cylinder radius
:math:`h_2 > h_{s2}` it finds the unique thread :math:`h_1(h_2) < h_{s1}` of equal pressure (a
bracketed monotone root), then the root of :math:`G(h_2) = T_u(h_2) - T_u(h_1(h_2))`, which the
equal-area (Maxwell) construction brackets.  The outer unknown is the cylinder radius because the
thread's pressure is steep (:math:`P'(h_1) \sim 1/h_1^2`) and the cylinder's flat: :math:`h_1(h_2)`
is well conditioned while :math:`h_2(h_1)` would amplify rounding by :math:`(h_2/h_1)^2`.

Both roots are Brent's method in compiled code (:func:`capelastic.numerics.roots.brent`) on the
model's generated kernels: about 20 us per alpha.  The residuals of the returned pair are checked.

The critical point is the minimum of the spinodal function, :math:`\alpha_c = \min_h \alpha_s(h)`
(:math:`\sqrt{32}` at :math:`h_c = 2^{-1/6}` for neo-Hookean); it does not depend on alpha and is
computed once per material.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ...codegen.abi import OBJECTIVE_SIGNATURE, call_scalar
from ...codegen.contract import Layout
from ...errors import ConvergenceError, NoSolutionError
from ...numerics.roots import STATUS_OK, brent
from ...results.uniform import CoexistenceResult, CriticalPoint
from ..memo import Memo

#: Kernels of the uniform states the compiled routines call.
LAYOUT = Layout("the coexistence solver (capelastic.solvers.slender.coexistence)", [
    ("P", "scalar", 1, 1), ("dP", "scalar", 1, 1), ("Tu", "scalar", 1, 1), ("alpha_s", "scalar", 1, 1),
    ("dalpha_s", "scalar", 1, 1)])
K_P, K_DP, K_TU, K_AS, K_DAS = range(5)

_XTOL = 1e-300  # absolute tolerance: none; the relative one decides
_RTOL = 4.0 * 2.220446049250313e-16
_MAXITER = 200

_CRITICAL = Memo(128)
_COEX = Memo(1024)
_SPINODAL = Memo(1024)


def _table(model):
    return model.kernel_table(LAYOUT, "uniform")


# --------------------------------------------------------------------------- compiled routines
@nb.njit(cache=True)
def _h1_of(h2, kP, par, lo, hs1, dummy_f, dummy_i):
    # the thread of the cylinder's pressure: P(h1) = P(h2), lo < h1 < hs1 (P rises there)
    p2 = call_scalar(kP, h2, par.ctypes)
    if call_scalar(kP, hs1, par.ctypes) <= p2:
        return hs1
    if call_scalar(kP, lo, par.ctypes) >= p2:
        return lo
    x, fx, it, st = brent(0, kP, p2, lo, hs1, par, dummy_f, dummy_i, _XTOL, _RTOL, _MAXITER)
    return x


@nb.cfunc(OBJECTIVE_SIGNATURE, cache=True)
def _maxwell(h2, fctx, ictx):
    # G(h2) = T_u(h2) - T_u(h1(h2)); fctx = [lo, hs1, par...], ictx = [addr P, addr T_u, len(par)]
    f = nb.carray(fctx, (ictx[2] + 2,))
    par = f[2:].copy()
    dummy_f = np.zeros(1)
    dummy_i = np.zeros(1, dtype=np.int64)
    h1 = _h1_of(h2, ictx[0], par, f[0], f[1], dummy_f, dummy_i)
    return call_scalar(ictx[1], h2, par.ctypes) - call_scalar(ictx[1], h1, par.ctypes)


@nb.njit(cache=True)
def _coexistence(kt, par, lo, hi, hs1, hs2, g_addr):
    """(status, h1, h2, [P(h1), P(h2), T_u(h1), T_u(h2)]): status 0 ok, 1 no cylinder branch, 2 not
    bracketed, 3 failed."""
    nan4 = np.full(4, math.nan)
    dummy_f = np.zeros(1)
    dummy_i = np.zeros(1, dtype=np.int64)
    kP = kt[K_P]
    Ps1 = call_scalar(kP, hs1, par.ctypes)
    if not call_scalar(kP, hi, par.ctypes) > Ps1:
        return 1, math.nan, math.nan, nan4
    hB, _, _, st = brent(0, kP, Ps1, hs2, hi, par, dummy_f, dummy_i, _XTOL, _RTOL, _MAXITER)
    if st != STATUS_OK:
        return 3, math.nan, math.nan, nan4
    fctx = np.empty(par.size + 2)
    fctx[0] = lo
    fctx[1] = hs1
    fctx[2:] = par
    ictx = np.array([kP, kt[K_TU], par.size], dtype=np.int64)
    h2, g, _, st = brent(1, g_addr, 0.0, hs2, hB, par, fctx, ictx, _XTOL, _RTOL, _MAXITER)
    if st != STATUS_OK:
        return 2 if st == 1 else 3, math.nan, math.nan, nan4
    h1 = _h1_of(h2, kP, par, lo, hs1, dummy_f, dummy_i)
    kT = kt[K_TU]
    pp = par.ctypes
    res = np.array([call_scalar(kP, h1, pp), call_scalar(kP, h2, pp), call_scalar(kT, h1, pp),
                    call_scalar(kT, h2, pp)])
    return 0, h1, h2, res


@nb.njit(cache=True)
def _spinodal_radii(kt, par, alpha, lo, hc, hi):
    dummy_f = np.zeros(1)
    dummy_i = np.zeros(1, dtype=np.int64)
    a = kt[K_AS]
    x1, _, _, s1 = brent(0, a, alpha, lo, hc, par, dummy_f, dummy_i, _XTOL, _RTOL, _MAXITER)
    x2, _, _, s2 = brent(0, a, alpha, hc, hi, par, dummy_f, dummy_i, _XTOL, _RTOL, _MAXITER)
    return x1, x2, s1, s2


def pressure_root(model, pbar: float, a: float, b: float) -> float:
    """The uniform state of pressure ``pbar`` on a monotone branch ``[a, b]`` of P (compiled Brent;
    its residual is checked).  Raises NoSolutionError if ``pbar`` is outside ``P([a, b])``."""
    kP = int(_table(model)[K_P])
    x, fx, _, st = brent(0, kP, float(pbar), float(a), float(b), model.par, _DF, _DI, _XTOL, _RTOL, _MAXITER)
    if st != STATUS_OK:
        raise NoSolutionError(f"pbar={pbar!r}: no uniform state of that pressure in [{a:.6g}, {b:.6g}] at "
                              f"alpha={model.alpha!r}")
    return float(x)


_DF = np.zeros(1)
_DI = np.zeros(1, dtype=np.int64)


# --------------------------------------------------------------------------- public API
def _model_of(material_or_model):
    from ...models import SlenderModel

    if isinstance(material_or_model, SlenderModel):
        return material_or_model
    return SlenderModel(material_or_model, alpha=10.0)  # alpha drops out of alpha_s


def critical_point(material_or_model, **kw) -> CriticalPoint:
    r"""Critical point of coexistence: :math:`\alpha_c = \min_h \alpha_s(h)` and :math:`h_c`.

    Parameters
    ----------
    material_or_model : Material or SlenderModel

    Returns
    -------
    CriticalPoint
        ``alpha_c``, ``h_c`` and the pressure ``pbar`` and tension ``Tbar`` of the cylinder there.

    Raises
    ------
    NoSolutionError
        If alpha_s has no interior minimum inside the admissible radii (no coexistence at all).
    """
    model = _model_of(material_or_model)
    # alpha-independent: one scan per material and energy (parameters other than alpha)
    key = (model.structure_key, tuple(model.par[1:]))
    return _CRITICAL.get(key, lambda: _critical_point(model))


def _critical_point(model) -> CriticalPoint:
    kt = _table(model)
    par = model.par
    lo, hi = model.scan_range()
    # Log-spaced scan finds the global minimum of alpha_s; the polish is a bracketed root of alpha_s'.
    k = model.kernels("uniform")
    hs = np.geomspace(lo, hi, 801)[1:-1]
    a = k.alpha_s(hs, par)
    i = int(np.nanargmin(a))
    if i == 0 or i == len(hs) - 1:
        raise NoSolutionError(
            f"{model.material!r}: the spinodal function alpha_s(h) has no interior minimum in {lo:.3g} < h < {hi:.3g}; "
            "no critical point of coexistence")
    d = np.zeros(1)
    di = np.zeros(1, dtype=np.int64)
    hc, r, _, st = brent(0, int(kt[K_DAS]), 0.0, hs[i - 1], hs[i + 1], par, d, di, _XTOL, _RTOL, _MAXITER)
    if st != STATUS_OK:
        raise ConvergenceError(f"{model.material!r}: the minimum of alpha_s was not located (status {st})",
                               {"bracket": (hs[i - 1], hs[i + 1])})
    ac = float(k.alpha_s(hc, par))
    mc = model.with_parameters(alpha=ac)
    return CriticalPoint(alpha_c=ac, h_c=float(hc), pbar=float(mc.uniform_pressure(hc)),
                         Tbar=float(mc.uniform_tension(hc)), material=model.material)


def spinodal_radii(model) -> tuple[float, float]:
    """Radii h_s1 < h_c < h_s2 where alpha_s(h) = alpha (limits of linear instability).

    Raises
    ------
    NoSolutionError
        At or below the critical point, or where the spinodal interval reaches the edge of the
        material's admissible radii.
    """
    return _SPINODAL.get(model.key, lambda: _spinodal(model))


def _spinodal(model):
    cp = critical_point(model)
    alpha = model.alpha
    if not alpha > cp.alpha_c:
        raise NoSolutionError(
            f"alpha={alpha!r} is below the critical point: coexistence needs alpha > alpha_c = {cp.alpha_c:.12g} "
            f"for {model.material!r}")
    lo, hi = model.scan_range()
    x1, x2, s1, s2 = _spinodal_radii(_table(model), model.par, alpha, lo, cp.h_c, hi)
    if s1 == 1 or s2 == 1:  # alpha_s(edge) <= alpha: the interval reaches an edge of the radii
        raise NoSolutionError(
            f"alpha={alpha!r}: the spinodal interval of {model.material!r} reaches the edge of the admissible radii "
            f"({lo:.3g}, {hi:.3g}); no coexistence inside the material's domain")
    if s1 != STATUS_OK or s2 != STATUS_OK:
        raise ConvergenceError(f"alpha={alpha!r}: spinodal radii not found (status {s1}, {s2})", {})
    return float(x1), float(x2)


def coexistence(model) -> CoexistenceResult:
    r"""The COAS pair :math:`(h_1, h_2)` of ``eq_P``/``eq_T`` with its :math:`\bar p` and :math:`\bar T`.

    Raises
    ------
    NoSolutionError
        If alpha is at or below the critical point alpha_c (the message gives alpha_c), or the pair
        leaves the material's domain.
    """
    return _COEX.get(model.key, lambda: _coexistence_of(model))


def _coexistence_of(model) -> CoexistenceResult:
    hs1, hs2 = spinodal_radii(model)
    lo, hi = model.scan_range()
    st, h1, h2, res = _coexistence(_table(model), model.par, lo, hi, hs1, hs2, _maxwell.address)
    if st == 1:
        raise NoSolutionError(f"alpha={model.alpha!r}: no cylinder branch with the thread's pressure inside h < {hi:.3g}")
    if st == 2:
        # Near the critical point G ~ (h2 - h1)^3 sinks below rounding: say so rather than guess.
        raise NoSolutionError(
            f"alpha={model.alpha!r}: equal-area construction not bracketed for {model.material!r}; alpha - alpha_c = "
            f"{model.alpha - critical_point(model).alpha_c:.3g} is below the conditioning limit of the tension "
            "difference (~1e-8 alpha_c) if it is that small")
    if st != 0:
        raise ConvergenceError(f"alpha={model.alpha!r}: the coexistence roots did not converge", {"status": st})
    P1, P2, T1, T2 = res
    # residual check of the returned pair, against the size of the terms that cancel in P and T_u
    if not (abs(P1 - P2) <= 1e-10 * (1.0 / h1 + abs(P1)) and abs(T1 - T2) <= 1e-10 * (h2 + abs(T1))):
        raise ConvergenceError(f"alpha={model.alpha!r}: the COAS pair fails its residual check "
                               f"(P1 - P2 = {P1 - P2:.3g}, T1 - T2 = {T1 - T2:.3g})",
                               {"h1": h1, "h2": h2})
    return CoexistenceResult(h1=float(h1), h2=float(h2), pbar=float(P1), Tbar=float(T1), alpha=model.alpha,
                             material=model.material, spinodal=(hs1, hs2))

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

The spinodal radii are the first crossings of alpha_s = alpha walking out from h_c (a table of
alpha_s per material, graded toward the edges of the radii, brackets them), and P must rise on
both branches of the pair (alpha_s > alpha from h_s1 down to h1 and from h_s2 up to h2), or the
pair is refused.  Close to the critical point (alpha < 1.01 alpha_c) G vanishes like
(h2 - h1)^3 and its rounding would swamp the pair (2e-8 relative at alpha/alpha_c - 1 = 1e-6,
a quarter of the gap at 1e-8): there the conditions are divided by their trivial factors, written
as integrals of P' over [h1, h2] (Gauss-Legendre, no cancellation), and solved by Newton for the
mean and half-gap (:func:`coexistence`).  Both routes estimate the forward error of (h1, h2) from
the kernels' rounding noise, measured at the roots, and the conditioning of the equations; a pair
whose estimate exceeds the tolerance is refused with the achievable accuracy.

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
from ...validation import check_range
from ..memo import Memo

#: Kernels of the uniform states the compiled routines call.
LAYOUT = Layout("the coexistence solver (capelastic.solvers.slender.coexistence)", [
    ("P", "scalar", 1, 1), ("dP", "scalar", 1, 1), ("Tu", "scalar", 1, 1), ("alpha_s", "scalar", 1, 1),
    ("dalpha_s", "scalar", 1, 1)])
K_P, K_DP, K_TU, K_AS, K_DAS = range(5)

_XTOL = 1e-300  # absolute tolerance: none; the relative one decides
_EPS = 2.220446049250313e-16
_RTOL = 4.0 * _EPS
_MAXITER = 200

_CRITICAL = Memo(128)
_COEX = Memo(1024)
_SPINODAL = Memo(1024)
_MATERIAL = Memo(128)

#: Below this alpha/alpha_c - 1 the pair comes from the divided-difference conditions (near-critical).
_NEAR = 1e-2
#: Grid ratio of the alpha_s tables from h_c outward (first crossings, monotonicity of the branches).
_GRID_STEP = 1.01
#: Gauss-Legendre rules of the divided differences (the finer one measures the coarse one's error).
_GLX, _GLW = (np.ascontiguousarray(a) for a in np.polynomial.legendre.leggauss(12))
_GLX2, _GLW2 = (np.ascontiguousarray(a) for a in np.polynomial.legendre.leggauss(16))


def _table(model):
    return model.kernel_table(LAYOUT, "uniform")


# --------------------------------------------------------------------------- compiled routines
@nb.njit(cache=True)
def _h1_of(h2, kP, par, lo, hs1, dummy_f, dummy_i):
    # the thread of the cylinder's pressure: P(h1) = P(h2), lo < h1 < hs1 (P rises there); pinned at
    # hs1 (h2 = hB) or at lo (no thread inside the radii: the caller refuses a pair with h1 == lo)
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
def _noise(k, x, pp):
    """Rounding noise of kernel k at x: half the spread of k over 17 radii x (1 + j eps), |j| <= 8 (where
    k is steep, next to a locking radius, the spread also holds k' x 16 eps: an overestimate there)."""
    vmin = math.inf
    vmax = -math.inf
    for j in range(-8, 9):
        v = call_scalar(k, x * (1.0 + j * _EPS), pp)
        vmin = min(vmin, v)
        vmax = max(vmax, v)
    return 0.5 * (vmax - vmin)


@nb.njit(cache=True)
def _coexistence(kt, par, lo, hi, hs1, hs2, g_addr):
    """(status, h1, h2, [P(h1), P(h2), T_u(h1), T_u(h2)], relative error estimates of h1 and h2, the
    rounding bounds of P(h1) - P(h2) and of T_u(h1) - T_u(h2)): status 0 ok, 1 no cylinder branch,
    2 not bracketed, 3 failed, 4 the thread lies below the edge lo."""
    nan4 = np.full(4, math.nan)
    nan = math.nan
    dummy_f = np.zeros(1)
    dummy_i = np.zeros(1, dtype=np.int64)
    kP = kt[K_P]
    Ps1 = call_scalar(kP, hs1, par.ctypes)
    if not call_scalar(kP, hi, par.ctypes) > Ps1:
        return 1, nan, nan, nan4, nan, nan, nan, nan
    hB, _, _, st = brent(0, kP, Ps1, hs2, hi, par, dummy_f, dummy_i, _XTOL, _RTOL, _MAXITER)
    if st != STATUS_OK:
        return 3, nan, nan, nan4, nan, nan, nan, nan
    fctx = np.empty(par.size + 2)
    fctx[0] = lo
    fctx[1] = hs1
    fctx[2:] = par
    ictx = np.array([kP, kt[K_TU], par.size], dtype=np.int64)
    h2, g, _, st = brent(1, g_addr, 0.0, hs2, hB, par, fctx, ictx, _XTOL, _RTOL, _MAXITER)
    if st != STATUS_OK:
        return 2 if st == 1 else 3, nan, nan, nan4, nan, nan, nan, nan
    h1 = _h1_of(h2, kP, par, lo, hs1, dummy_f, dummy_i)
    kT = kt[K_TU]
    pp = par.ctypes
    vals = np.array([call_scalar(kP, h1, pp), call_scalar(kP, h2, pp), call_scalar(kT, h1, pp),
                     call_scalar(kT, h2, pp)])
    if h1 == lo:
        return 4, h1, h2, vals, nan, nan, nan, nan
    # forward error from the conditioning: the inner root h1 has error eta_P / P'(h1); the outer
    # G(h2) = T_u(h2) - T_u(h1(h2)) has noise eta_T2 + eta_T1 + h1^2 eta_P and slope P'(h2) (h1^2 - h2^2)
    kd = kt[K_DP]
    d1 = abs(call_scalar(kd, h1, pp))
    d2 = abs(call_scalar(kd, h2, pp))
    eP = 2.0 * max(_noise(kP, h1, pp), _noise(kP, h2, pp)) + _EPS * abs(vals[0])
    eT = 2.0 * (_noise(kT, h1, pp) + _noise(kT, h2, pp)) + _EPS * (abs(vals[2]) + abs(vals[3]))
    e1 = eP / d1
    e2 = (eT + h1 * h1 * eP) / (d2 * (h2 * h2 - h1 * h1))
    e1 = e1 + d2 / d1 * e2
    # residual bounds: the kernels' noise plus what rounding the roots to doubles moves P and T_u by
    s1 = _EPS * h1 * d1
    s2 = _EPS * h2 * d2
    return 0, h1, h2, vals, e1 / h1, e2 / h2, eP + s1 + s2, eT + h1 * h1 * s1 + h2 * h2 * s2


@nb.njit(cache=True)
def _crossing(kAS, par, alpha, X, M):
    # first radius from h_c outward (grid X from h_c, M the running maximum of alpha_s on it) where
    # alpha_s = alpha; (radius, status): status 1 if alpha_s stays below alpha out to the edge
    n = X.size
    i = np.searchsorted(M, alpha, side="right")
    if i >= n:
        return math.nan, 1
    if i == 0:
        return math.nan, 3
    dummy_f = np.zeros(1)
    dummy_i = np.zeros(1, dtype=np.int64)
    x, _, _, st = brent(0, kAS, alpha, X[i - 1], X[i], par, dummy_f, dummy_i, _XTOL, _RTOL, _MAXITER)
    return x, st


@nb.njit(cache=True)
def _crossings(kAS, par, alpha, Xl, Ml, Xh, Mh):
    """The spinodal radii: first crossings of alpha_s = alpha below and above h_c, with statuses."""
    x1, s1 = _crossing(kAS, par, alpha, Xl, Ml)
    x2, s2 = _crossing(kAS, par, alpha, Xh, Mh)
    return x1, s1, x2, s2


@nb.njit(cache=True)
def _first_not_rising(X, A, alpha, hs, h):
    # first grid radius strictly between the spinodal radius hs and h (X from h_c outward) where
    # alpha_s <= alpha, i.e. where P is not monotone on the branch from hs to h; NaN if none
    up = h > hs
    for j in range(X.size):
        x = X[j]
        if (up and x <= hs) or ((not up) and x >= hs):
            continue
        if (up and x >= h) or ((not up) and x <= h):
            break
        if not A[j] > alpha:
            return x
    return math.nan


@nb.njit(cache=True)
def _not_rising(Xl, Al, Xh, Ah, alpha, hs1, h1, hs2, h2):
    """(0, nan) if alpha_s > alpha on the grid between h1 and hs1 and between hs2 and h2 (P rises on both
    branches of the pair); else (1 thread / 2 cylinder, the first grid radius where it does not)."""
    b = _first_not_rising(Xl, Al, alpha, hs1, h1)
    if math.isfinite(b):
        return 1, b
    b = _first_not_rising(Xh, Ah, alpha, hs2, h2)
    if math.isfinite(b):
        return 2, b
    return 0, math.nan


@nb.njit(cache=True)
def _pair(kt, par, lo, hi, hs1, hs2, g_addr, Xl, Al, Xh, Ah):
    """_coexistence and the monotonicity of the branches (_not_rising) in one compiled call."""
    st, h1, h2, vals, e1, e2, bP, bT = _coexistence(kt, par, lo, hi, hs1, hs2, g_addr)
    side, bad = 0, math.nan
    if st == 0:
        side, bad = _not_rising(Xl, Al, Xh, Ah, par[0], hs1, h1, hs2, h2)
    return st, h1, h2, vals, e1, e2, bP, bT, side, bad


@nb.njit(cache=True)
def _dd_residual(kdP, pp, m, d, x, w):
    # R0 = [P(h2) - P(h1)] / (h2 - h1) = (1/2) int_-1^1 P'(m + d t) dt
    # R1 = [T_u(h1) - T_u(h2)] / (2 d^3) - m^2 R0 / d^2 = (1/2) int t (2m + d t) P'(m + d t) dt / d
    # (dT_u = -h^2 dP; h^2 - m^2 = d t (2m + d t)); both O(1) in their unknowns as d -> 0
    r0 = 0.0
    r1 = 0.0
    for i in range(x.size):
        t = x[i]
        v = call_scalar(kdP, m + d * t, pp)
        r0 += w[i] * v
        r1 += w[i] * t * (2.0 * m + d * t) * v
    return 0.5 * r0, 0.5 * r1 / d


@nb.njit(cache=True)
def _near_critical(kt, par, m, d, x, w, x2, w2):
    """Newton on the mean m and half-gap d of the pair for the divided differences R0 = R1 = 0, which
    have no trivial root at d = 0.  Returns (status, m, d, error estimates of m and d, |r0|/eta0,
    |r1|/eta1 (residuals over their noise bounds), iterations, P(h1), T_u(h1)); status 0 ok, 3 failed.
    The error estimates are |J^-1| (eta0, eta1): eta the measured noise of P' bounded through the
    weighted sums, plus the difference from a finer Gauss-Legendre rule."""
    pp = par.ctypes
    kd = kt[K_DP]
    step_prev = math.inf
    it = 0
    for it in range(60):
        r0, r1 = _dd_residual(kd, pp, m, d, x, w)
        p1 = call_scalar(kd, m - d, pp)
        p2 = call_scalar(kd, m + d, pp)
        # Jacobian from the end values (exact for the integrals): d/dm, d/dd of int_{m-d}^{m+d}
        j00 = (p2 - p1) / (2.0 * d)
        j01 = (p2 + p1) / (2.0 * d) - r0 / d
        dBm = d * (2.0 * m + d) * p2 + d * (2.0 * m - d) * p1 - 4.0 * m * d * r0
        dBd = d * (2.0 * m + d) * p2 - d * (2.0 * m - d) * p1
        j10 = dBm / (2.0 * d**3)
        j11 = dBd / (2.0 * d**3) - 3.0 * r1 / d
        det = j00 * j11 - j01 * j10
        if not (math.isfinite(det) and det != 0.0 and math.isfinite(r0) and math.isfinite(r1)):
            return 3, m, d, math.nan, math.nan, math.nan, math.nan, it, math.nan, math.nan
        dm = -(r0 * j11 - r1 * j01) / det
        dd = -(j00 * r1 - j10 * r0) / det
        if d + dd <= 0.25 * d:
            dd = -0.75 * d
        if abs(dm) > 0.5 * d:
            dm = math.copysign(0.5 * d, dm)
        m += dm
        d += dd
        step = abs(dm) + abs(dd)
        if step <= 2.0 * _EPS * m:
            break
        if it >= 3 and step > 0.5 * step_prev:  # at the noise floor: the steps no longer shrink
            break
        step_prev = step
    # residuals, Jacobian and noise at the final point
    r0, r1 = _dd_residual(kd, pp, m, d, x, w)
    q0, q1 = _dd_residual(kd, pp, m, d, x2, w2)  # a finer rule: the quadrature error of the coarse one
    p1 = call_scalar(kd, m - d, pp)
    p2 = call_scalar(kd, m + d, pp)
    j00 = (p2 - p1) / (2.0 * d)
    j01 = (p2 + p1) / (2.0 * d) - r0 / d
    j10 = (d * (2.0 * m + d) * p2 + d * (2.0 * m - d) * p1 - 4.0 * m * d * r0) / (2.0 * d**3)
    j11 = (d * (2.0 * m + d) * p2 - d * (2.0 * m - d) * p1) / (2.0 * d**3) - 3.0 * r1 / d
    det = j00 * j11 - j01 * j10
    # rounding noise of P' (measured at both ends and the middle), bounded in the weighted sums
    eta = 2.0 * max(_noise(kd, m, pp), max(_noise(kd, m - d, pp), _noise(kd, m + d, pp)))
    eta = max(eta, _EPS * abs(call_scalar(kt[K_P], m, pp)) / m)
    s1 = 0.0
    for i in range(x.size):
        s1 += w[i] * abs(x[i] * (2.0 * m + d * x[i]))
    eta0 = eta + abs(q0 - r0)
    eta1 = 0.5 * s1 * eta / d + abs(q1 - r1)
    em = (abs(j11) * eta0 + abs(j01) * eta1) / abs(det)
    ed = (abs(j10) * eta0 + abs(j00) * eta1) / abs(det)
    if not (math.isfinite(em) and math.isfinite(ed) and d > 0.0):
        return 3, m, d, math.nan, math.nan, math.nan, math.nan, it, math.nan, math.nan
    return (0, m, d, em, ed, abs(r0) / eta0, abs(r1) / eta1, it, call_scalar(kt[K_P], m - d, pp),
            call_scalar(kt[K_TU], m - d, pp))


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
        If alpha_s has no interior minimum inside the admissible radii (no coexistence at all), or
        its minimum is not positive (the law is unstable there at every alpha).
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
    if not ac > 0:
        raise NoSolutionError(
            f"{model.material!r}: the spinodal function has its minimum alpha_s({float(hc):.6g}) = {ac:.6g} <= 0: "
            "cylinders of radii near it are unstable at every alpha (the law itself loses stability in uniaxial "
            "stretch there); no critical point of coexistence")
    mc = model.with_parameters(alpha=ac)
    return CriticalPoint(alpha_c=ac, h_c=float(hc), pbar=float(mc.uniform_pressure(hc)),
                         Tbar=float(mc.uniform_tension(hc)), material=model.material)


class _Material:
    """What coexistence needs of a material, alpha-independent, computed once: the critical point, the
    scan range, the kernel table, alpha_s on geometric grids (ratio 1.01) from h_c out to each edge
    with its running maximum (first crossings, monotonicity of the branches) and alpha_s''(h_c)."""

    __slots__ = ("cp", "lo", "hi", "kt", "Xl", "Al", "Ml", "Xh", "Ah", "Mh", "a2")

    def __init__(self, model):
        self.cp = cp = critical_point(model)
        hc = cp.h_c
        self.lo, self.hi = model.scan_range()
        self.kt = _table(model)
        k = model.kernels("uniform")
        par = model.par
        arrs = []
        for end in (self.lo, self.hi):
            n = int(math.ceil(abs(math.log(end / hc)) / math.log(_GRID_STEP))) + 2
            # geometric from h_c, plus points graded toward the edge (relative distances 1e-2 ... 1e-15,
            # four a decade), where a locking law's alpha_s rises steeply to infinity
            edge = end * (1.0 - np.sign(end - hc) * np.geomspace(1e-2, 1e-15, 53))
            X = np.concatenate([np.geomspace(hc, end, n), edge])
            X = np.unique(X[(X - hc) * (end - hc) >= 0])
            X = X if end > hc else X[::-1]
            with np.errstate(all="ignore"):
                A = np.asarray(k.alpha_s(X, par), dtype=float)
            M = np.fmax.accumulate(A)  # a NaN (not inside the scan range) never counts as a crossing
            arrs += [np.ascontiguousarray(v) for v in (X, A, M)]
        self.Xl, self.Al, self.Ml, self.Xh, self.Ah, self.Mh = arrs
        s = 1e-4 * hc
        self.a2 = (float(k.dalpha_s(hc + s, par)) - float(k.dalpha_s(hc - s, par))) / (2 * s)  # alpha_s''(h_c)


def _material(model) -> _Material:
    return _MATERIAL.get((model.structure_key, model.par[1:].tobytes()), lambda: _Material(model))


def spinodal_radii(model) -> tuple[float, float]:
    """Radii h_s1 < h_c < h_s2 where alpha_s(h) = alpha (limits of linear instability): the first
    crossings of alpha_s = alpha walking out from h_c on either side.

    Raises
    ------
    NoSolutionError
        At or below the critical point, or where the spinodal interval reaches the edge of the
        material's admissible radii.
    """
    return _SPINODAL.get(model.key, lambda: _spinodal(model, _material(model)))


def _spinodal(model, mat):
    cp = mat.cp
    alpha = model.alpha
    if not alpha > cp.alpha_c:
        raise NoSolutionError(
            f"alpha={alpha!r} is below the critical point: coexistence needs alpha > alpha_c = {cp.alpha_c:.12g} "
            f"for {model.material!r}")
    x1, s1, x2, s2 = _crossings(int(mat.kt[K_AS]), model.par, alpha, mat.Xl, mat.Ml, mat.Xh, mat.Mh)
    if s1 == 1 or s2 == 1:  # alpha_s < alpha out to an edge: the interval reaches an edge of the radii
        raise NoSolutionError(
            f"alpha={alpha!r}: the spinodal interval of {model.material!r} reaches the edge of the admissible radii "
            f"({mat.lo:.6g}, {mat.hi:.6g}): alpha_s(h) < alpha from h_c = {cp.h_c:.6g} out to the "
            f"{'lower' if s1 == 1 else 'upper'} edge; no coexistence inside the material's domain")
    if s1 != STATUS_OK or s2 != STATUS_OK:
        raise ConvergenceError(f"alpha={alpha!r}: spinodal radii not found (status {s1}, {s2})", {})
    return float(x1), float(x2)


def coexistence(model, *, tol: float = 1e-10) -> CoexistenceResult:
    r"""The COAS pair :math:`(h_1, h_2)` of ``eq_P``/``eq_T`` with its :math:`\bar p` and :math:`\bar T`.

    Away from the critical point (alpha > 1.01 alpha_c) the cylinder radius h2 is the outer bracketed
    root of T_u(h2) - T_u(h1(h2)) (module docstring).  Closer, where those differences of O(1)
    quantities vanish like (h2 - h1)^3 and lose every digit, the conditions are divided by their
    trivial factors: with the mean m and half-gap d of the pair,

    .. math:: R_0 = \frac{P(h_2) - P(h_1)}{h_2 - h_1} = \tfrac12\int_{-1}^1 P'(m + d t)\,dt = 0,

    .. math:: R_1 = \frac{T_u(h_1) - T_u(h_2)}{2 d^3} - \frac{m^2}{d^2} R_0
              = \frac{1}{2d}\int_{-1}^1 t\,(2m + d t)\,P'(m + d t)\,dt = 0

    (:math:`dT_u = -h^2 dP`), by Gauss-Legendre quadrature of the compiled P' kernel and Newton on
    (m, d) from the critical-point asymptotes :math:`m = h_c`,
    :math:`d = \sqrt{6(\alpha - \alpha_c)/\alpha_s''(h_c)}`.  Either way the forward error of
    (h1, h2) is estimated from the measured rounding noise of the kernels and the conditioning of the
    equations (:func:`coexistence_error_estimate`) and must not exceed ``tol``.

    Parameters
    ----------
    tol : float
        Relative accuracy required of h1 and h2 (their forward-error estimate), 0 < tol < 1; 1e-10.

    Raises
    ------
    NoSolutionError
        If alpha is at or below the critical point alpha_c (the message gives alpha_c), or the pair
        leaves the material's domain, or P is not monotone on a branch of the pair.
    ConvergenceError
        If the pair cannot be resolved to ``tol`` in double precision (extremely close to alpha_c:
        the message gives alpha/alpha_c - 1 and the achievable accuracy).
    """
    if tol != 1e-10:
        tol = check_range("tol", tol, 0.0, 1.0)
    return _COEX.get((model.key, tol), lambda: _coexistence_of(model, tol))[0]


def coexistence_error_estimate(model, *, tol: float = 1e-10) -> float:
    """Forward-error estimate of :func:`coexistence` (relative, the larger for h1 and h2): the
    kernels' measured rounding noise propagated through the conditioning of the equations solved
    (the result's ``error_estimate``)."""
    return coexistence(model, tol=tol).error_estimate


def _coexistence_of(model, tol):
    mat = _material(model)
    hs1, hs2 = _SPINODAL.get(model.key, lambda: _spinodal(model, mat))
    alpha = model.alpha
    lo, hi = mat.lo, mat.hi
    dist = alpha / mat.cp.alpha_c - 1.0
    if dist < _NEAR:
        h1, h2, P1, T1, est = _near_critical_pair(model, mat, dist, hs1, hs2, tol)
        side, bad = _not_rising(mat.Xl, mat.Al, mat.Xh, mat.Ah, alpha, hs1, h1, hs2, h2)
    else:
        st, h1, h2, res, e1, e2, bP, bT, side, bad = _pair(mat.kt, model.par, lo, hi, hs1, hs2, _maxwell.address,
                                                   mat.Xl, mat.Al, mat.Xh, mat.Ah)
        if st == 1:
            raise NoSolutionError(f"alpha={alpha!r}: no cylinder branch with the thread's pressure inside "
                                  f"h < {hi:.6g} (the upper edge of the admissible radii)")
        if st == 4:
            raise NoSolutionError(
                f"alpha={alpha!r}: the thread of the COAS pair of {model.material!r} would be thinner than the "
                f"lower edge of the admissible radii h = {lo:.6g} (P(h) > P(h2) there, h2 = {h2:.6g})")
        if st == 2:
            raise NoSolutionError(
                f"alpha={alpha!r}: equal-area construction not bracketed for {model.material!r} between the "
                f"spinodal radius {hs2:.6g} and the upper edge {hi:.6g}")
        if st != 0:
            raise ConvergenceError(f"alpha={alpha!r}: the coexistence roots did not converge", {"status": st})
        P1, P2, T1, T2 = res
        est = max(e1, e2)
        if not est <= tol:
            near = min(abs(h1 / lo - 1.0), abs(h2 / hi - 1.0))
            raise ConvergenceError(
                f"alpha={alpha!r}: the COAS pair ({h1:.12g}, {h2:.12g}) of {model.material!r} is resolvable only to a "
                f"relative {est:.2g} in double precision (forward-error estimate from the kernels' rounding), above "
                f"tol={tol:g}" + (f"; the pair lies within a relative {near:.2g} of the edge of the admissible radii "
                                  f"({lo:.12g}, {hi:.12g}), where P and T_u are steep" if near < 1e-3 else ""),
                {"h1": h1, "h2": h2, "error_estimate": est})
        # residual check of the returned pair, against the size of the terms that cancel in P and T_u, or
        # (where P is steep, next to a locking radius) what rounding h1 and h2 to doubles does to P and T_u
        if not (abs(P1 - P2) <= max(1e-10 * (1.0 / h1 + abs(P1)), 8.0 * bP)
                and abs(T1 - T2) <= max(1e-10 * (h2 + abs(T1)), 8.0 * bT)):
            raise ConvergenceError(f"alpha={alpha!r}: the COAS pair fails its residual check "
                                   f"(P1 - P2 = {P1 - P2:.3g}, T1 - T2 = {T1 - T2:.3g})",
                                   {"h1": h1, "h2": h2})
    if side:  # P must rise on both branches: alpha_s > alpha from the spinodal radii out to h1 and h2
        name, hs, hx = ("thread", hs1, h1) if side == 1 else ("cylinder", hs2, h2)
        raise NoSolutionError(
            f"alpha={alpha!r}: P(h) is not monotone on the {name} branch of {model.material!r} between the spinodal "
            f"radius {hs:.6g} and h = {hx:.6g} (alpha_s({bad:.6g}) = {float(model.spinodal(bad)):.6g} <= alpha): the "
            f"equal-area pair ({h1:.6g}, {h2:.6g}) would not be the coexistence of two stable cylinders")
    r = CoexistenceResult(h1=float(h1), h2=float(h2), pbar=float(P1), Tbar=float(T1), alpha=alpha,
                          material=model.material, spinodal=(hs1, hs2), error_estimate=float(est), tolerance=float(tol))
    return r, float(est)


def _near_critical_pair(model, mat, dist, hs1, hs2, tol):
    """(h1, h2, P(h1), T_u(h1), error estimate) from the divided-difference conditions (see coexistence)."""
    alpha = model.alpha
    par = model.par
    cp = mat.cp
    if not mat.a2 > 0:
        raise ConvergenceError(f"alpha={alpha!r}: alpha_s''(h_c) = {mat.a2!r} is not positive for {model.material!r}; "
                               "the near-critical expansion has no start", {})
    m0, d0 = cp.h_c, math.sqrt(6.0 * (alpha - cp.alpha_c) / mat.a2)
    st, m, d, em, ed, q0, q1, it, P1, T1 = _near_critical(mat.kt, par, m0, d0, _GLX, _GLW, _GLX2, _GLW2)
    h1, h2 = m - d, m + d
    diag = {"alpha": alpha, "d": dist, "h1": h1, "h2": h2, "iterations": it}
    if st != 0 or not (0.0 < h1 < hs1 < hs2 < h2):
        raise ConvergenceError(
            f"alpha={alpha!r} (alpha/alpha_c - 1 = {dist:.3g}): the near-critical Newton iteration for the COAS pair "
            f"did not converge (status {st}, h1 = {h1:.12g}, h2 = {h2:.12g}, spinodal ({hs1:.12g}, {hs2:.12g}))", diag)
    est = max((em + ed) / h1, (em + ed) / h2)
    diag["error_estimate"] = est
    if not est <= tol:
        raise ConvergenceError(
            f"alpha={alpha!r} is too close to the critical point alpha_c = {cp.alpha_c:.15g} of {model.material!r} "
            f"(alpha/alpha_c - 1 = {dist:.3g}): in double precision the COAS pair (h1 ~ {h1:.10g}, h2 ~ {h2:.10g}, "
            f"gap {h2 - h1:.3g}) is resolvable only to a relative {est:.2g} (the divided differences of P and T_u "
            f"are rounding noise below that), above tol={tol:g}", diag)
    # the residuals of the divided differences must be at the rounding noise of their sums
    if not (q0 <= 8.0 and q1 <= 8.0):
        raise ConvergenceError(
            f"alpha={alpha!r} (alpha/alpha_c - 1 = {dist:.3g}): the near-critical COAS pair fails its residual check "
            f"(divided differences {q0:.3g} and {q1:.3g} times their noise level)", diag)
    return h1, h2, P1, T1, est

r"""Bracketed roots in compiled code (Brent's method), on generated kernels or compiled callbacks.

:func:`brent` finds a root of :math:`f(x) = k(x) - c` for a kernel ``k`` of the scalar ABI
(``mode = 0``, ``addr`` its address) or of a compiled callback of the objective ABI
(``mode = 1``, :data:`capelastic.codegen.abi.OBJECTIVE_SIGNATURE`), bracketed by ``[a, b]``.  It
returns the root with its residual and a status, so that every caller checks what it returns:

* ``STATUS_OK`` (0): converged, ``|b - a| <= xtol + rtol |x|`` or ``f(x) == 0``;
* ``STATUS_NOT_BRACKETED`` (1): ``f(a)`` and ``f(b)`` have the same sign (or one is not finite);
* ``STATUS_MAXITER`` (2): no convergence within ``maxiter`` iterations.

Brent (1973), as in scipy's ``brentq``: inverse quadratic interpolation and secant steps with
bisection safeguards; superlinear, never worse than bisection.
"""

import math

import numba as nb

from ..codegen.abi import call_objective, call_scalar

STATUS_OK, STATUS_NOT_BRACKETED, STATUS_MAXITER = 0, 1, 2


@nb.njit(cache=True, inline="always")
def _f(mode, addr, c, x, par, fctx, ictx):
    if mode == 0:
        return call_scalar(addr, x, par.ctypes) - c
    return call_objective(addr, x, fctx.ctypes, ictx.ctypes) - c


@nb.njit(cache=True)
def brent(mode, addr, c, a, b, par, fctx, ictx, xtol, rtol, maxiter):
    """Root of f on [a, b]; returns ``(x, f(x), iterations, status)`` (see the module docstring)."""
    fa = _f(mode, addr, c, a, par, fctx, ictx)
    fb = _f(mode, addr, c, b, par, fctx, ictx)
    if not (math.isfinite(fa) and math.isfinite(fb)) or fa * fb > 0.0:
        return math.nan, math.nan, 0, STATUS_NOT_BRACKETED
    if fa == 0.0:
        return a, 0.0, 0, STATUS_OK
    if fb == 0.0:
        return b, 0.0, 0, STATUS_OK
    xpre, xcur = a, b
    fpre, fcur = fa, fb
    xblk = 0.0
    fblk = 0.0
    spre = 0.0
    scur = 0.0
    for it in range(maxiter):
        if fpre != 0.0 and fcur != 0.0 and (fpre > 0.0) != (fcur > 0.0):
            xblk = xpre
            fblk = fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre = xcur
            xcur = xblk
            xblk = xpre
            fpre = fcur
            fcur = fblk
            fblk = fpre
        delta = (xtol + rtol * abs(xcur)) / 2.0
        sbis = (xblk - xcur) / 2.0
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur, fcur, it, STATUS_OK
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)  # secant
            else:
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))  # inverse quadratic
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre = scur
                scur = stry
            else:
                spre = sbis
                scur = sbis
        else:
            spre = sbis
            scur = sbis
        xpre = xcur
        fpre = fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0.0 else -delta
        fcur = _f(mode, addr, c, xcur, par, fctx, ictx)
        if not math.isfinite(fcur):
            return xcur, fcur, it, STATUS_MAXITER
    return xcur, fcur, maxiter, STATUS_MAXITER

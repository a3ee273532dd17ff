r"""Variable-step BDF2 for :math:`M\dot y = f(y)` with a diagonal, possibly singular M (one
controller for every model).

Scheme.  Variable-step BDF2 (L-stable, second order), BDF1 for the first step:

.. math:: M\,\frac{a_0 y_{n+1} + a_1 y_n + a_2 y_{n-1}}{h} = f(y_{n+1}),\qquad
          a_0 = \frac{1+2w}{1+w},\ a_1 = -(1+w),\ a_2 = \frac{w^2}{1+w},\ w = h/h_{n-1}.

Rows with :math:`M_{kk} = 0` are algebraic (constraints and boundary conditions of a DAE, e.g. the
incompressibility of the full axisymmetric problem); they are excluded from the error estimate.

Error control.  Milne's device: the difference between the corrector and a Hermite predictor
through :math:`y_{n-1}, y_n` with slope :math:`\dot y_n = f_n/M` (differential components; linear
extrapolation for algebraic ones), scaled by the ratio of the error constants, in the weighted
RMS norm :math:`\|e_k/(\mathrm{atol} + \mathrm{rtol}\max(|y_k|, |y_{n,k}|))\|`.

Newton.  Simplified Newton with the matrix :math:`cM - J(y_J)`, :math:`c = a_0/h`, reused over
iterations and steps while :math:`c` stays within 30 % of the factored :math:`c_J` and Newton
converges fast; rebuilt otherwise, at the predictor of the step (at the last accepted state
where the matrix cannot be factored at a predictor inside the equations' domain; a predictor
outside it rejects the step, as Newton starts there).  :math:`(y_J, c_J)` are part of the
checkpointed state, so a restart rebuilds the same matrix and continues bit for bit.

One controller, two modes.  :func:`advance` is written once.  ``advance_compiled`` is the same
function compiled by numba, for problems whose callbacks are compiled (``cfunc`` addresses of the
problem ABI, :data:`capelastic.codegen.abi.PROBLEM_SIGNATURE`): the whole step loop then runs in
compiled code, with no Python per step (the slender model).  Called directly, :func:`advance` runs
interpreted with Python callables -- for problems whose linear solver is Python (scipy's sparse LU
for the full axisymmetric model), where a step costs far more than the interpreter.  The vector
arithmetic is in compiled helpers in both modes.

Problem callbacks (``f(y, out, w, iw) -> int``; ``w``, ``iw`` the problem's own workspace):

* ``rhs``: ``out = f(y)``; returns 1, or 0 if ``y`` is outside the domain of the equations;
* ``factor``: factor :math:`cM - J(y)` with :math:`c` = ``out[0]``; returns 1, or 0 on failure;
* ``solve``: solve with that factorisation in place (``y`` is ``out``); returns 1;
* ``diagnostics``: ``out`` = one row of the problem's diagnostics (energies, volume, ...);
* ``project``: called on each accepted step (after its error estimate) with ``y`` the new state
  and ``out`` the last accepted one (read only): restores in ``y``, in place, the invariants that the continuous problem
  conserves and the semi-discrete scheme does not exactly (the total momentum of a periodic
  slender thread).  Returns 1 if it changed ``y`` (f is then evaluated again), 0 if not (a
  problem without such invariants, or a domain where they do not hold).  This is manifold projection (Hairer,
  Lubich & Wanner, *Geometric Numerical Integration*, IV.4): it keeps the order of the scheme.

State (updated in place, all numbers so it checkpoints exactly): ``yn``, ``ym1``, ``yJ``;
``tinfo = [t_n, t_{n-1}, next h, c_J (0: none)]``;
``iinfo = [history (1: only yn valid), accepted, rejected, Newton iterations, factorisations]``.
"""

import math

import numba as nb
import numpy as np
from numba import types
from numba.extending import overload

from ..codegen.abi import call_problem

STATUS = {0: "max_steps", 1: "t_end", 2: "steady", 3: "snapshot", -1: "step_underflow"}
EPS = 2.220446049250313e-16


def pcall(fn, y, out, w, iw):
    """Call a problem callback: a Python callable here, a cfunc address in compiled code."""
    return fn(y, out, w, iw)


@overload(pcall)
def _pcall_compiled(fn, y, out, w, iw):
    if isinstance(fn, types.Integer):
        def impl(fn, y, out, w, iw):
            return call_problem(fn, y.ctypes, out.ctypes, w.ctypes, iw.ctypes)

        return impl


# ------------------------------------------------------------------ vector helpers (compiled)
@nb.njit(cache=True)
def wnorm(x, y1, y2, md, rtol, atol):
    """Weighted RMS norm over the differential components (md != 0)."""
    s = 0.0
    m = 0
    for k in range(x.shape[0]):
        if md[k] != 0.0:
            sc = atol + rtol * max(abs(y1[k]), abs(y2[k]))
            e = x[k] / sc
            s += e * e
            m += 1
    return math.sqrt(s / max(m, 1))


@nb.njit(cache=True)
def predict(yn, ym1, fn, md, h, h1, first, yp):
    """Hermite predictor (slope f/M for differential, secant for algebraic components)."""
    for k in range(yn.shape[0]):
        if md[k] != 0.0:
            s = fn[k] / md[k]
            if first:
                yp[k] = yn[k] + h * s
            else:
                cc = (ym1[k] - yn[k] + h1 * s) / (h1 * h1)
                yp[k] = yn[k] + h * s + h * h * cc
        else:
            yp[k] = yn[k] if first else yn[k] + h * (yn[k] - ym1[k]) / h1


@nb.njit(cache=True)
def newton_rhs(y, yn, ym1, fy, md, a0, a1, a2, h, b):
    """b = -(M (a0 y + a1 yn + a2 ym1)/h - f(y))."""
    for k in range(y.shape[0]):
        b[k] = -(md[k] * (a0 * y[k] + a1 * yn[k] + a2 * ym1[k]) / h - fy[k])


@nb.njit(cache=True)
def newton_update(y, d):
    """y += d; returns (max|d|, max|y|)."""
    dmax = 0.0
    ymax = 0.0
    for k in range(y.shape[0]):
        y[k] += d[k]
        dmax = max(dmax, abs(d[k]))
        ymax = max(ymax, abs(y[k]))
    return dmax, ymax


@nb.njit(cache=True)
def lte_first(fy, fn, md, h, out):
    for k in range(fy.shape[0]):
        out[k] = 0.5 * h * (fy[k] - fn[k]) / md[k] if md[k] != 0.0 else 0.0


@nb.njit(cache=True)
def lte_milne(y, yp, cfac, out):
    for k in range(y.shape[0]):
        out[k] = cfac * (y[k] - yp[k])


@nb.njit(cache=True)
def steady_measure(y, f, md, smask):
    """(max |y_k|, max |f_k/M_kk|) over the components with smask != 0 (e.g. the velocities)."""
    a = 0.0
    r = 0.0
    for k in range(y.shape[0]):
        if smask[k] != 0:
            a = max(a, abs(y[k]))
            if md[k] != 0.0:
                r = max(r, abs(f[k] / md[k]))
    return a, r


@nb.njit(cache=True)
def copy_into(src, dst):
    for k in range(src.shape[0]):
        dst[k] = src[k]


# ------------------------------------------------------------------ the controller
def advance(rhs, factor, solve, diagnostics, project, w, iw, md, smask, emask, corr_mask, yn, ym1, yJ, tinfo, iinfo,
            t_end, t_snap, max_steps, rtol, atol, dt_fixed, steady_tol, newton_tol, diag_out):
    """Advance by accepted steps (see the module docstring).

    ``emask`` marks the components of the error and Newton norms (nonzero: included): the
    differential ones of a first-order system; the positions only of a constrained mechanical
    system written in first order (:mod:`capelastic.numerics.mechanics`), whose velocities are BDF
    differences of positions and carry their rounding times 1/h.

    ``corr_mask`` marks components whose sum the scheme conserves exactly (the volume of the
    slender thread): the round-off of the linear solves in that sum is removed after each step.
    ``diag_out[k] = (t, h, diagnostics..., error norm)``.

    Returns ``(status, rows written)``: 0 buffer/step limit, 1 t_end, 2 steady, 3 snapshot time
    passed, -1 step size underflow (or an invalid state the step could not avoid).
    """
    n = yn.shape[0]
    fn = np.zeros(n)
    fy = np.zeros(n)
    y = np.zeros(n)
    yp = np.zeros(n)
    bp = np.zeros(n)
    lte = np.zeros(n)
    cbuf = np.zeros(1)
    nd = diag_out.shape[1] - 3
    dg = np.zeros(max(nd, 1))
    ncorr = 0
    for k in range(n):
        if corr_mask[k] != 0:
            ncorr += 1
    if pcall(rhs, yn, fn, w, iw) == 0:
        return -1, 0
    if tinfo[3] > 0.0:
        cbuf[0] = tinfo[3]
        if pcall(factor, yJ, cbuf, w, iw) == 0:
            tinfo[3] = 0.0
    written = 0
    it = 0
    while True:
        tn = tinfo[0]
        if tn >= t_end * (1.0 - 4.0 * EPS) - 1e-300:
            return 1, written
        if written >= max_steps or written >= diag_out.shape[0]:
            return 0, written
        h = tinfo[2]
        if dt_fixed > 0.0:
            h = dt_fixed
        if tn + h > t_end or tn + 1.05 * h >= t_end:
            h = t_end - tn
        if h < 1e-14 * max(1.0, abs(tn)):
            return -1, written
        first = iinfo[0] < 2
        h1 = tn - tinfo[1]
        if first:
            a0 = 1.0
            a1 = -1.0
            a2 = 0.0
            cfac = 0.0
        else:
            wr = h / h1
            a0 = (1.0 + 2.0 * wr) / (1.0 + wr)
            a1 = -(1.0 + wr)
            a2 = wr * wr / (1.0 + wr)
            # the predictor's error is h^2 (h + h1)/6 y''', the corrector's r3/a0 y'''
            cp = h * h * (h + h1) / 6.0
            r3 = (a1 * (-h) ** 3 + a2 * (-(h + h1)) ** 3) / 6.0
            cb = r3 / a0
            cfac = cb / (cp - cb)
        predict(yn, ym1, fn, md, h, h1, first, yp)
        c = a0 / h
        fresh = False
        gJ = tinfo[3]
        if gJ <= 0.0 or abs(c / gJ - 1.0) > 0.3:
            # the matrix at the predictor, not at y_n: it is closer to the solution (measured on the
            # full dynamics' slow phase, h = 7: at y_n the second correction exceeded the first and
            # the step failed; at the predictor Newton contracted 200x per iteration)
            copy_into(yp, yJ)
            tinfo[3] = c
            iinfo[4] += 1
            fresh = True
            cbuf[0] = c
            ok = pcall(factor, yJ, cbuf, w, iw)
            if ok == 0:
                copy_into(yn, yJ)
                # Newton starts at the predictor: one outside the equations' domain fails the
                # step whatever the matrix; one inside it with a matrix that cannot be factored
                # there gets the matrix at the last state
                if pcall(rhs, yp, fy, w, iw) != 0:
                    ok = pcall(factor, yJ, cbuf, w, iw)
            if ok == 0:
                tinfo[3] = 0.0
                iinfo[2] += 1
                if dt_fixed > 0.0:
                    return -1, written
                tinfo[2] = 0.25 * h
                continue
        copy_into(yp, y)
        converged = False
        dprev = 0.0
        for it in range(10):
            iinfo[3] += 1
            if pcall(rhs, y, fy, w, iw) == 0:
                break
            newton_rhs(y, yn, ym1, fy, md, a0, a1, a2, h, bp)
            pcall(solve, bp, bp, w, iw)
            dmax, ymax = newton_update(y, bp)
            dn = wnorm(bp, y, yn, emask, rtol, atol)
            if not math.isfinite(dn):
                break
            if dmax <= 8.0 * EPS * ymax:
                converged = True
                break
            if it == 0:
                if dn <= 0.1 * newton_tol:
                    converged = True
                    break
            else:
                rate = dn / dprev
                if rate >= 0.8:
                    break
                if rate / (1.0 - rate) * dn <= newton_tol:
                    converged = True
                    break
            dprev = dn
        if converged:
            if ncorr > 0:
                # the scheme conserves sum(y[corr]) exactly; the solves (with a reused LU) only to
                # their round-off, which would accumulate over 1e4+ steps: remove it uniformly
                s1 = 0.0
                s0 = 0.0
                for k in range(n):
                    if corr_mask[k] != 0:
                        s1 += y[k]
                        s0 += yn[k]
                corr = (s1 - s0) / ncorr
                for k in range(n):
                    if corr_mask[k] != 0:
                        y[k] -= corr
            converged = pcall(rhs, y, fy, w, iw) != 0
        if not converged:
            if not fresh:
                tinfo[3] = 0.0  # stale Jacobian: rebuild it and retry the same step
                continue
            iinfo[2] += 1
            if dt_fixed > 0.0:
                return -1, written
            tinfo[2] = 0.25 * h
            tinfo[3] = 0.0
            continue
        if first:
            lte_first(fy, fn, md, h, lte)
            order = 1.0
        else:
            lte_milne(y, yp, cfac, lte)
            order = 2.0
        err = wnorm(lte, y, yn, emask, rtol, atol)
        if dt_fixed <= 0.0 and not (err <= 1.0):
            iinfo[2] += 1
            fac = 0.2 if not math.isfinite(err) else max(0.2, 0.9 * err ** (-1.0 / (order + 1.0)))
            tinfo[2] = h * min(fac, 0.9)
            continue
        # accept; then restore the invariants (after the error estimate: the projection moves y by
        # about the scheme's O(dt dz^2) defect, which is not a time-discretisation error and would
        # otherwise throttle the step size -- measured: 20x more steps)
        if pcall(project, y, yn, w, iw) != 0 and pcall(rhs, y, fy, w, iw) == 0:
            tinfo[2] = 0.25 * h
            tinfo[3] = 0.0
            iinfo[2] += 1
            continue
        copy_into(yn, ym1)
        copy_into(y, yn)
        copy_into(fy, fn)
        tinfo[1] = tn
        tinfo[0] = tn + h
        if tn + h >= t_end * (1.0 - 4.0 * EPS) and tn + h > t_end - 1e-12 * h:
            tinfo[0] = t_end
        iinfo[0] = 2
        iinfo[1] += 1
        if it >= 3:
            tinfo[3] = 0.0  # slow Newton convergence: refresh the Jacobian at the next step
        if dt_fixed <= 0.0:
            fac = 5.0 if err == 0.0 else min(2.0, max(0.2, 0.9 * err ** (-1.0 / (order + 1.0))))
            if 1.0 < fac < 1.2:
                fac = 1.0  # keep the factorisation: small step changes gain little
            tinfo[2] = h * fac
        else:
            tinfo[2] = dt_fixed
        pcall(diagnostics, yn, dg, w, iw)
        diag_out[written, 0] = tinfo[0]
        diag_out[written, 1] = h
        for q in range(nd):
            diag_out[written, 2 + q] = dg[q]
        diag_out[written, 2 + nd] = err
        written += 1
        vmax, amax = steady_measure(yn, fn, md, smask)
        if vmax < steady_tol and amax < steady_tol:
            return 2, written
        if tinfo[0] >= t_snap:
            return 3, written


advance_compiled = nb.njit(cache=True)(advance)

r"""Damped Newton with a stretch limiter, or pseudo-transient continuation that turns into Newton.

For large nonlinear systems whose Jacobian is factorised densely (the full axisymmetric cell) and
whose unknowns have a physical admissible set (positive stretches, a material's domain).  The
problem object supplies

* ``residual(x)`` and ``residual_and_jacobian(x)``; either may raise ``FloatingPointError``,
  ``ValueError`` or :class:`~capelastic.errors.AdmissibilityError` outside the admissible set,
  which counts as a rejected step;
* ``merit(R)`` (a scalar residual measure) and ``residual_norms(R)`` (a dict, for the history);
* ``step_scale()`` (scale of the unknowns for step norms) and ``constraint_slice()`` (rows of
  constraints, which carry no pseudo-time derivative);
* ``relative_change(x, dx)``: the largest relative change of a stretch under the step;
* for pseudo-transient steps, ``mass_matrix(x)`` and ``sobolev_matrix(x)``.

Newton (``pseudo_transient=False``): backtracking on the merit, a step limiter (no stretch may
change by more than ``max_change`` relatively in one step), chord steps that reuse the last LU
while they contract 10x; converged when the scaled step is below ``xtol``, or at the rounding floor
(a tiny step that no longer reduces the merit).

Pseudo-transient continuation: each step solves the linearised implicit-Euler step of the gradient
flow :math:`M\dot x = -\mathcal R(x)`,

.. math:: \Big(\frac{M}{\tau} + \mathcal J(x)\Big)\,\delta x = -\mathcal R(x),

in the kinetic-energy metric (``"mass"``), an :math:`H^1` metric ``("sobolev", l)`` (``M + l^2 K``)
or the Jacobian diagonal (``"jacobian"``); tau grows by switched evolution relaxation
:math:`\tau_{k+1} = \tau_k\min(g, \max(\|\mathcal R_{k-1}\|/\|\mathcal R_k\|, 1/4))` and is cut so that
the step respects the limiter; above ``tau_newton`` the iteration is Newton.  A step that leaves
the admissible set or increases the merit more than ``max_growth`` times is retried with tau/4.

Failure raises :class:`~capelastic.errors.ConvergenceError` with the full history.
"""

from __future__ import annotations

import math
import time

import warnings

import numpy as np
import scipy.linalg as sla

from ..errors import AdmissibilityError, ConvergenceError

__all__ = ["solve"]

_REJECT = (FloatingPointError, AdmissibilityError, ValueError, np.linalg.LinAlgError)


class _Factor:
    """Dense LU (LAPACK getrf).  A zero pivot raises numpy.linalg.LinAlgError (LAPACK only warns,
    and its solve would return inf or NaN)."""

    def __init__(self, A):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sla.LinAlgWarning)
            self.lu = sla.lu_factor(A, check_finite=False)
        d = np.diag(self.lu[0])
        if not np.all(np.isfinite(d)) or np.min(np.abs(d)) == 0.0:
            raise np.linalg.LinAlgError("singular matrix (a zero pivot in the LU)")

    def solve(self, b):
        return sla.lu_solve(self.lu, b, check_finite=False)


def _try_residual(problem, x):
    try:
        R = problem.residual(x)
    except _REJECT:
        return None
    return R if np.all(np.isfinite(R)) else None


def _metric(problem, x, J, metric):
    if metric == "mass":
        return problem.mass_matrix(x)
    if isinstance(metric, tuple) and metric[0] == "sobolev":
        return problem.mass_matrix(x) + metric[1] ** 2 * problem.sobolev_matrix(x)
    if metric == "jacobian":
        d = np.abs(np.diag(J)).copy()
        d[problem.constraint_slice()] = 0.0
        return np.diag(d)
    raise ValueError(f"metric={metric!r} must be 'mass', ('sobolev', length) or 'jacobian'")


def solve(problem, x0, *, pseudo_transient: bool = False, metric="mass", tau0: float | None = None,
          relaxation_time: float = 1.0, tau_growth: float = 4.0, tau_newton: float = 1e6, xtol: float = 1e-12,
          max_iter: int = 60, chord: bool = True, max_growth: float = 10.0, stall_step: float = 1e-9,
          max_change: float = 0.5, switch_merit: float = 1e-6, what: str = "Newton"):
    r"""Solve ``problem.residual(x) = 0`` from ``x0`` (see the module docstring).

    Parameters
    ----------
    problem : object
        The protocol of the module docstring.
    x0 : ndarray
    pseudo_transient : bool
        Start in pseudo time (True) or with damped Newton (False).
    metric : "mass", ("sobolev", l) or "jacobian"
        Pseudo-time metric.
    tau0 : float, optional
        First pseudo time step (default ``10 * relaxation_time`` for the mass metric,
        ``100 * relaxation_time`` for the Sobolev one, 1 for the Jacobian diagonal).
    relaxation_time : float
        The problem's relaxation time scale in its units (capillary: ~1/alpha in units of mu).
    xtol : float
        Converged when the max-norm of the scaled correction is below ``xtol``.
    stall_step : float
        Also converged when a step below this size no longer reduces the merit by a factor 4: the
        residual has reached its rounding floor.
    max_change : float
        Step limiter: the largest relative change of a stretch in one step.
    max_iter, chord, max_growth, tau_growth, tau_newton, switch_merit :
        See the module docstring.
    what : str
        Name used in error messages.

    Returns
    -------
    x : ndarray
    info : dict
        ``history`` (per step: kind, tau, damping, merit, residual norms, step, time),
        ``iterations``, ``factorizations``, ``time``, ``merit`` and the final residual norms.
    """
    t_start = time.perf_counter()
    if tau0 is None:
        tau0 = 1.0 if metric == "jacobian" else (100.0 if isinstance(metric, tuple) else 10.0) * relaxation_time
    tau = float(tau0) if pseudo_transient else math.inf
    tau_first = tau
    x = np.array(x0, dtype=float)
    scale = problem.step_scale()
    hist: list = []
    nfact = 0
    R = _try_residual(problem, x)
    if R is None:
        raise ConvergenceError(f"{what}: the initial state is not admissible", {"history": hist})
    m = problem.merit(R)
    lu = None
    Mm = None
    lu_is_newton = False
    converged = False

    def record(kind, it, mn, step, Rn, lam=1.0):
        hist.append(dict(it=it, kind=kind, tau=tau, lam=lam, merit=mn, step=step, t=time.perf_counter() - t_start,
                         **(problem.residual_norms(Rn) if Rn is not None else {})))

    def factor(A):
        try:
            return _Factor(A)
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ConvergenceError(f"{what}: singular Jacobian at iteration {it}: {exc}", {"history": hist}) from None

    for it in range(max_iter):
        newton = tau >= tau_newton
        # ---- chord step with the previous Newton factorisation
        if chord and newton and lu is not None and lu_is_newton:
            dx = lu.solve(-R)
            xn = x + dx
            Rn = _try_residual(problem, xn)
            if Rn is not None:
                mn = problem.merit(Rn)
                step = float(np.max(np.abs(dx * scale)))
                if mn < 0.1 * m or step < xtol or (step < stall_step and mn < 4 * m):
                    record("chord", it, mn, step, Rn)
                    stalled = step < stall_step and mn > 0.25 * m
                    x, R, m = xn, Rn, mn
                    if step < xtol or stalled:
                        converged = True
                        break
                    continue
        # ---- fresh Jacobian
        try:
            R, J = problem.residual_and_jacobian(x)
        except _REJECT as exc:  # pragma: no cover - x was accepted by residual()
            raise ConvergenceError(f"{what}: Jacobian failed at iteration {it}: {exc}", {"history": hist}) from None
        if not newton and Mm is None:
            Mm = _metric(problem, x, J, metric)  # frozen at the first state: a metric need not follow
        lu = factor(J if newton else J + Mm / tau)
        nfact += 1
        lu_is_newton = newton
        dx = lu.solve(-R)
        if not newton:  # pseudo time small enough that no stretch changes by more than max_change
            for _ in range(30):
                ratio = problem.relative_change(x, dx)
                if ratio <= max_change:
                    break
                tau /= 4 * ratio / max_change
                lu = factor(J + Mm / tau)
                nfact += 1
                dx = lu.solve(-R)
        lam = min(1.0, max_change / max(problem.relative_change(x, dx), 1e-300)) if newton else 1.0
        accepted = False
        mn = math.nan
        Rn = None
        for _ in range(12):
            xn = x + lam * dx
            Rn = _try_residual(problem, xn)
            if Rn is not None:
                mn = problem.merit(Rn)
                small = lam * np.max(np.abs(dx * scale)) < 100 * xtol
                if (not newton and mn < max_growth * m) or (newton and (mn < (1 - 1e-4 * lam) * m or small)):
                    accepted = True
                    break
            if newton:
                lam *= 0.5
            else:
                tau /= 4
                lu = factor(J + Mm / tau)
                nfact += 1
                dx = lu.solve(-R)
        step = float(lam * np.max(np.abs(dx * scale)))
        record("newton" if newton else "ptc", it, mn if accepted else math.nan, step, Rn if accepted else None, lam)
        if not accepted:
            raise ConvergenceError(f"{what}: no acceptable step at iteration {it} (tau={tau:.3g}, merit {m:.3e})",
                                   {"history": hist, "iterations": len(hist), "merit": m})
        m_prev = m
        x, R, m = xn, Rn, mn
        settled = newton or tau > 1e3 * tau_first
        if settled and (step < xtol or (step < stall_step and m > 0.25 * m_prev)):
            converged = True
            break
        if not newton:
            ratio = m_prev / max(m, 1e-300)
            growth = tau_growth if m < switch_merit else min(tau_growth, max(ratio, 0.25))
            tau = tau * growth
            if tau >= tau_newton:
                tau = math.inf
    info = dict(history=hist, iterations=len(hist), factorizations=nfact, time=time.perf_counter() - t_start,
                merit=m, **problem.residual_norms(R))
    if not converged:
        raise ConvergenceError(f"{what}: not converged in {max_iter} iterations (merit {m:.3e}, last step "
                               f"{hist[-1]['step'] if hist else math.nan:.3e})", info)
    return x, info

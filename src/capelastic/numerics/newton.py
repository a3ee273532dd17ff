r"""Damped Newton's method with a backtracking line search, for any model's residual.

:func:`newton` solves :math:`F(x) = 0` for real or complex vectors (a scalar is a vector of one).
Its steps can be swapped (felupe's ``newtonraphson`` pattern): the Jacobian is a callable, or
finite differences (``jacobian=None``, step ``fd_step`` per component); the linear solve is
``solve(J, b)`` (default :func:`numpy.linalg.solve`; pass a sparse LU for large problems).  It
returns a :class:`NewtonResult` with the iteration history and the reason it stopped, and raises
:class:`~capelastic.errors.ConvergenceError` (with that history) when it does not converge --
never a silent NaN: a residual that is not finite ends the iteration with reason ``"nan"``.

Line search: the full step is tried first and halved (up to ``max_backtracks`` times) until the
residual norm decreases (``"decrease"``) -- Armijo with a zero slope fraction, which is what the
smooth but strongly nonlinear residuals here need; ``line_search=False`` takes full steps.
"""

from __future__ import annotations

import math
from typing import Callable

import attrs
import numpy as np

from ..errors import ConvergenceError


@attrs.define(eq=False)
class NewtonResult:
    """Outcome of :func:`newton`.

    Attributes
    ----------
    x : ndarray
        The last iterate (the root if converged).
    converged : bool
    reason : str
        ``"tol"`` (residual below ``tol``), ``"step"`` (step below ``xtol``), ``"maxiter"``,
        ``"nan"`` (non-finite residual), ``"line_search"`` (no decrease along the step), or
        ``"singular"`` (the linear solve failed).
    iterations : int
    residual_norm : float
        Max-norm of the residual at ``x``.
    history : list of dict
        Per iteration: residual norm, step norm, line-search factor.
    """

    x: np.ndarray
    converged: bool
    reason: str
    iterations: int
    residual_norm: float
    history: list
    extra: object = None

    def diagnostics(self) -> dict:
        return {"reason": self.reason, "iterations": self.iterations, "residual_norm": self.residual_norm,
                "history": self.history}


def _norm(r) -> float:
    r = np.asarray(r)
    return float(np.max(np.abs(r))) if r.size else 0.0


def fd_jacobian(residual: Callable, x: np.ndarray, r0: np.ndarray, step) -> np.ndarray:
    """Forward-difference Jacobian (``step``: a float or one per component)."""
    x = np.asarray(x)
    steps = np.broadcast_to(np.asarray(step, dtype=float), x.shape)
    J = np.empty((np.size(r0), x.size), dtype=np.result_type(x, r0, float))
    for j in range(x.size):
        xp = x.copy()
        xp.flat[j] += steps.flat[j]
        J[:, j] = (np.asarray(residual(xp)).ravel() - r0.ravel()) / steps.flat[j]
    return J


def newton(residual: Callable, x0, *, jacobian: Callable | None = None, solve: Callable | None = None,
           tol: float = 1e-12, xtol: float = 0.0, relative_xtol: bool = False, floor: float = 0.0,
           max_step: Callable | None = None, step_norm: Callable | None = None, x_norm: Callable | None = None,
           maxiter: int = 50, line_search: bool = True,
           max_backtracks: int = 30, fd_step=1e-7, raise_on_failure: bool = True, what: str = "Newton",
           callback: Callable | None = None) -> NewtonResult:
    r"""Solve ``residual(x) = 0`` from ``x0`` (see the module docstring).

    Parameters
    ----------
    residual : callable
        ``x -> F(x)`` (array-like, same size as x); may raise ValueError or a capelastic error for
        an inadmissible x, which the line search treats as "no decrease".
    x0 : array-like
    jacobian : callable, optional
        ``x -> J(x)``; default: forward differences with step ``fd_step``.
    solve : callable, optional
        ``(J, b) -> J^{-1} b``; default :func:`numpy.linalg.solve`.
    tol : float
        Converged when ``max|F| <= tol``.
    xtol : float
        Also converged when the accepted step's max-norm is at most ``xtol * max(1, max|x|)``
        (``xtol * max|x|`` with ``relative_xtol``).
    floor : float
        Rounding floor: also converged when the step stopped shrinking (more than 0.3 times the
        previous one) while already below ``floor * max|x|`` -- quadratic convergence has ended in
        rounding.
    max_step : callable, optional
        ``x -> s``: a step longer than s (max-norm) is shortened to s (keeps a branch).
    step_norm, x_norm : callable, optional
        Norms of the step and of the iterate used by ``xtol`` and ``floor`` (default: max-norm), e.g.
        the eigenvalue component alone for a bordered eigenproblem.
    what : str
        Name used in error messages.

    Raises
    ------
    ConvergenceError
        If not converged and ``raise_on_failure`` (diagnostics: reason, iterations, history).
    """
    x = np.array(x0, dtype=np.result_type(np.asarray(x0), float), copy=True)
    scalar = x.ndim == 0
    x = np.atleast_1d(x)

    def F(v):
        r = residual(v[0] if scalar else v)
        return np.atleast_1d(np.asarray(r))

    lin = solve or (lambda J, b: np.linalg.solve(J, b))
    hist = []
    try:
        r = F(x)
    except (ValueError, ArithmeticError) as exc:
        return _fail(x[0] if scalar else x, "nan", 0, math.inf, hist, raise_on_failure,
                     f"{what}: residual fails at the start ({exc})")
    rn = _norm(r)
    reason = "maxiter"
    it = 0
    for it in range(1, maxiter + 1):
        if not math.isfinite(rn):
            reason = "nan"
            break
        if rn <= tol:
            reason = "tol"
            it -= 1
            break
        J = jacobian(x[0] if scalar else x) if jacobian is not None else fd_jacobian(F, x, r, fd_step)
        J = np.atleast_2d(J) if not hasattr(J, "tocsc") else J
        try:
            dx = np.asarray(lin(J, -r)).reshape(x.shape)
        except (np.linalg.LinAlgError, RuntimeError, ValueError):
            reason = "singular"
            break
        if not np.all(np.isfinite(dx)):
            reason = "singular"
            break
        if max_step is not None and dx.size:
            smax = float(max_step(x[0] if scalar else x))
            a = float(np.max(np.abs(dx)))
            if a > smax > 0:
                dx = dx * (smax / a)
        t = 1.0
        accepted = False
        for _ in range(max_backtracks + 1 if line_search else 1):
            xn = x + t * dx
            try:
                rnew = F(xn)
                rnn = _norm(rnew)
            except (ValueError, ArithmeticError):
                rnn = math.inf
            if not line_search or (math.isfinite(rnn) and rnn < rn):
                accepted = True
                break
            t *= 0.5
        hist.append({"residual": rn, "step": float(np.max(np.abs(dx))) if dx.size else 0.0, "t": t})
        if callback is not None:
            callback(it, x, rn)
        if not accepted:
            reason = "line_search"
            break
        x, r, rn = xn, rnew, rnn
        if not math.isfinite(rn):
            reason = "nan"
            break
        if rn <= tol:
            reason = "tol"
            break
        step = t * (float(step_norm(dx)) if step_norm is not None else float(np.max(np.abs(dx))) if dx.size else 0.0)
        xs = float(x_norm(x)) if x_norm is not None else float(np.max(np.abs(x))) if x.size else 0.0
        hist[-1]["step"] = step
        if xtol > 0 and step <= xtol * (xs if relative_xtol else max(1.0, xs)):
            reason = "step"
            break
        if floor > 0 and len(hist) >= 2 and step > 0.3 * hist[-2]["step"] and step < floor * xs:
            reason = "step"
            break
    conv = reason in ("tol", "step")
    res = NewtonResult(x=x[0] if scalar else x, converged=conv, reason=reason, iterations=it, residual_norm=rn,
                       history=hist)
    if not conv and raise_on_failure:
        raise ConvergenceError(f"{what} did not converge: {reason} after {it} iterations (residual {rn:.3g}, "
                               f"tolerance {tol:.3g})", res.diagnostics())
    return res


def _fail(x, reason, it, rn, hist, raise_on_failure, msg):
    res = NewtonResult(x=x, converged=False, reason=reason, iterations=it, residual_norm=rn, history=hist)
    if raise_on_failure:
        raise ConvergenceError(msg, res.diagnostics())
    return res

r"""Continuation of solutions of :math:`F(x; p) = 0` in a named parameter.

* :func:`natural` -- natural-parameter continuation: steps in ``p`` with a secant predictor for
  ``x`` and a Newton corrector (:func:`capelastic.numerics.newton.newton`), halving the step on
  failure and growing it after easy corrections;
* :func:`arclength` -- pseudo-arclength continuation (Keller): predictor along the tangent of the
  solution curve in :math:`(x, p)`, corrector on the bordered system
  :math:`F(x, p) = 0,\ \dot x\cdot(x - x_0) + \dot p(p - p_0) = \Delta s`, which passes folds.

Both take the parameter by name and a ``residual(x, **{name: p})`` callable, so that any model
parameter (alpha, a material parameter, a pseudo-time, the period) can be continued.  Each returns
a :class:`ContinuationResult` with the path; a failure raises
:class:`~capelastic.errors.ConvergenceError` with the path so far.
"""

from __future__ import annotations

from typing import Callable

import attrs
import numpy as np

from ..errors import ConvergenceError
from .newton import fd_jacobian, newton


@attrs.define(eq=False)
class ContinuationResult:
    """Path of a continuation: parameter values, solutions, Newton iterations per point."""

    name: str
    p: list
    x: list
    iterations: list

    @property
    def final(self):
        return self.x[-1]


def natural(residual: Callable, x0, name: str, p0: float, p1: float, *, steps: int = 10, jacobian=None,
            solve=None, tol: float = 1e-10, maxiter: int = 20, min_step: float = 1e-6, max_halvings: int = 12,
            newton_kw: dict | None = None) -> ContinuationResult:
    """Continue ``residual(x, **{name: p}) = 0`` from ``(x0, p0)`` (a solution) to ``p1``.

    Parameters
    ----------
    steps : int
        Initial number of equal steps in p (adapted: halved on failure, grown by 1.5 after a
        correction in at most 3 iterations).
    jacobian : callable, optional
        ``(x, p) -> J``.
    """
    newton_kw = dict(newton_kw or {})
    xs, ps, its = [np.asarray(x0, dtype=float)], [float(p0)], [0]
    total = float(p1) - float(p0)
    if total == 0:
        return ContinuationResult(name, ps, xs, its)
    dp = total / max(int(steps), 1)
    halvings = 0
    while (ps[-1] - p1) * np.sign(total) < 0:
        p = ps[-1] + dp
        if (p - p1) * np.sign(total) > 0:
            p = float(p1)
        # secant predictor
        if len(xs) >= 2 and ps[-1] != ps[-2]:
            xg = xs[-1] + (xs[-1] - xs[-2]) * (p - ps[-1]) / (ps[-1] - ps[-2])
        else:
            xg = xs[-1]
        jac = None if jacobian is None else (lambda x, _p=p: jacobian(x, _p))
        res = newton(lambda x, _p=p: residual(x, **{name: _p}), xg, jacobian=jac, solve=solve, tol=tol,
                     maxiter=maxiter, raise_on_failure=False, what=f"continuation in {name}", **newton_kw)
        if not res.converged:
            halvings += 1
            dp *= 0.5
            if halvings > max_halvings or abs(dp) < min_step * max(1.0, abs(ps[-1])):
                raise ConvergenceError(f"continuation in {name} failed at {name}={p!r} (from {ps[-1]!r}): "
                                       f"{res.reason}", {"p": ps, "last": res.diagnostics()})
            continue
        xs.append(res.x)
        ps.append(p)
        its.append(res.iterations)
        if res.iterations <= 3:
            dp *= 1.5
    return ContinuationResult(name, ps, xs, its)


def arclength(residual: Callable, x0, name: str, p0: float, *, ds: float, n_steps: int, jacobian=None,
              dp_dx=None, tol: float = 1e-10, maxiter: int = 20, stop: Callable | None = None,
              ds_min: float = 1e-8, ds_max: float | None = None) -> ContinuationResult:
    r"""Pseudo-arclength continuation from the solution ``(x0, p0)`` for ``n_steps`` steps of ``ds``.

    Parameters
    ----------
    jacobian : callable, optional
        ``(x, p) -> dF/dx``; default finite differences.
    dp_dx : callable, optional
        ``(x, p) -> dF/dp``; default a central difference in p.
    stop : callable, optional
        ``(x, p) -> bool``: stop when true (e.g. a target parameter value has been passed).
    """
    def Fx(x, p):
        return np.asarray(residual(x, **{name: p}), dtype=float)

    def Jx(x, p):
        if jacobian is not None:
            J = jacobian(x, p)
            return J.toarray() if hasattr(J, "toarray") else np.asarray(J)
        return fd_jacobian(lambda v: Fx(v, p), x, Fx(x, p), 1e-7 * max(1.0, float(np.max(np.abs(x)))))

    def Fp(x, p):
        if dp_dx is not None:
            return np.asarray(dp_dx(x, p), dtype=float)
        e = 1e-6 * max(1.0, abs(p))
        return (Fx(x, p + e) - Fx(x, p - e)) / (2 * e)

    x = np.asarray(x0, dtype=float)
    p = float(p0)
    n = x.size
    # initial tangent: null vector of [J, F_p]
    J = Jx(x, p)
    tx = np.linalg.solve(J, -Fp(x, p)) if n else np.zeros(0)
    t = np.r_[tx, 1.0]
    t /= np.linalg.norm(t)
    xs, ps, its = [x], [p], [0]
    ds_max = ds_max or 10 * ds
    for _ in range(int(n_steps)):
        while True:
            xg = x + ds * t[:n]
            pg = p + ds * t[n]
            y = np.r_[xg, pg]

            def G(v, _x=x, _p=p, _t=t, _ds=ds):
                return np.r_[Fx(v[:n], v[n]), _t[:n] @ (v[:n] - _x) + _t[n] * (v[n] - _p) - _ds]

            def JG(v, _t=t):
                M = np.zeros((n + 1, n + 1))
                M[:n, :n] = Jx(v[:n], v[n])
                M[:n, n] = Fp(v[:n], v[n])
                M[n] = _t
                return M

            res = newton(G, y, jacobian=JG, tol=tol, maxiter=maxiter, raise_on_failure=False,
                         what=f"arclength continuation in {name}")
            if res.converged:
                break
            ds *= 0.5
            if ds < ds_min:
                raise ConvergenceError(f"arclength continuation in {name} failed near {name}={p!r}",
                                       {"p": ps, "last": res.diagnostics()})
        y = res.x
        xn, pn = y[:n], y[n]
        tn = np.r_[xn - x, pn - p]
        tn /= np.linalg.norm(tn)
        x, p, t = xn, float(pn), tn
        xs.append(x)
        ps.append(p)
        its.append(res.iterations)
        if res.iterations <= 3:
            ds = min(1.5 * ds, ds_max)
        if stop is not None and stop(x, p):
            break
    return ContinuationResult(name, ps, xs, its)

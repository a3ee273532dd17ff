r"""Generalised eigenproblems :math:`A x = \omega B x` (any model's linearisation and mass operator).

* :func:`balance` -- row/column equilibration (QZ's backward error is normwise; the collocation
  rows differ by many orders of magnitude);
* :func:`finite_eigenpairs` -- dense QZ (``scipy.linalg.eig``), infinite eigenvalues (zero rows
  of ``B``: constraints and boundary conditions) filtered from the homogeneous pairs;
* :func:`refine` -- Newton on the bordered system :math:`(A - \omega B)x = 0`, :math:`c^H x = 1`
  (quadratic convergence; one LU of size N+1 per step);
* :func:`track` -- follow one eigenvalue along a parameter (predictor + :func:`refine`, with a full
  QZ fallback);
* :class:`QuadraticInQ` -- a pencil polynomial in a parameter, :math:`A(q) = A_0 + qA_1 + q^2A_2`,
  assembled once from three evaluations;
* :func:`shift_invert` -- a few eigenvalues nearest a shift of a large sparse pencil (ARPACK).
"""

from __future__ import annotations

import contextlib
import functools
import math

import numpy as np
import scipy.linalg as sl

from ..errors import ConvergenceError
from .newton import newton

__all__ = ["balance", "finite_eigenpairs", "refine", "track", "continuation_path", "QuadraticInQ", "shift_invert",
           "single_threaded_blas", "blas1"]

#: Bound on physical capillary growth rates used to discard spurious, unresolved eigenvalues.
PHYSICAL_RATE_MAX = 10.0
def single_threaded_blas():
    """Context limiting BLAS/LAPACK to one thread (threadpoolctl, if installed).

    The pencils are small (a few hundred rows): OpenBLAS threading costs more than it gains, and
    on a loaded 2-core machine it was measured 30x slower.
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - optional dependency
        return contextlib.nullcontext()
    return threadpool_limits(1, user_api="blas")


def blas1(fn):
    @functools.wraps(fn)
    def wrapper(*a, **k):
        with single_threaded_blas():
            return fn(*a, **k)

    return wrapper


def balance(A, B, iters: int = 4):
    """Equilibrate rows and columns of the pencil: returns ``(A', B', dc)`` with
    ``A' = Dr A Dc``, ``B' = Dr B Dc``; eigenvalues unchanged, eigenvectors ``x = dc * y``."""
    A = np.array(A, dtype=float, copy=True)
    B = np.array(B, dtype=float, copy=True)
    dc = np.ones(A.shape[1])
    for _ in range(iters):
        r = np.maximum(np.abs(A).max(axis=1), np.abs(B).max(axis=1))
        r[r == 0] = 1.0
        A /= r[:, None]
        B /= r[:, None]
        c = np.maximum(np.abs(A).max(axis=0), np.abs(B).max(axis=0))
        c[c == 0] = 1.0
        A /= c[None, :]
        B /= c[None, :]
        dc /= c
    return A, B, dc


def finite_eigenpairs(A, B, *, vectors: bool = False, omega_max: float = 1e8, balanced: bool = True):
    r"""Finite eigenvalues (and right eigenvectors) of :math:`A x = \omega B x` by QZ.

    Infinite eigenvalues (:math:`\beta = 0` in the homogeneous pair :math:`(\alpha, \beta)`) and
    spurious ones beyond ``omega_max`` are dropped.  Sorted by decreasing real part.
    """
    if balanced:
        Ab, Bb, dc = balance(A, B)
    else:
        Ab, Bb, dc = np.asarray(A), np.asarray(B), np.ones(np.shape(A)[1])
    if vectors:
        ab, V = sl.eig(Ab, Bb, right=True, homogeneous_eigvals=True, check_finite=False)
    else:
        ab = sl.eig(Ab, Bb, right=False, homogeneous_eigvals=True, check_finite=False)
    a, b = ab
    keep = np.abs(b) * omega_max > np.abs(a)
    w = a[keep] / b[keep]
    order = np.argsort(-w.real, kind="stable")
    w = w[order]
    if not vectors:
        return w
    V = (dc[:, None] * V)[:, keep][:, order]
    return w, V


def refine(A, B, omega, x=None, *, tol: float = 1e-14, maxit: int = 12, raise_on_fail: bool = True):
    r"""Newton (:func:`capelastic.numerics.newton.newton`) on the bordered system for one eigenpair
    of :math:`A x = \omega B x`:

    .. math:: G(x, \omega) = \begin{pmatrix}(A - \omega B)x \\ c^H x - 1\end{pmatrix} = 0,\qquad
              \partial G = \begin{pmatrix} A - \omega B & -Bx \\ c^H & 0\end{pmatrix},

    ``c`` fixed from the initial vector (quadratic convergence; one LU of size N+1 per step).  If
    ``x`` is None it is taken from one inverse-iteration step at ``omega``.  Converged when the
    eigenvalue step is below ``tol |omega|``, or at the rounding floor (steps stop shrinking below
    1e-10 |omega|).  Returns ``(omega, x, iterations)``.
    """
    A = np.asarray(A)
    B = np.asarray(B)
    N = A.shape[0]
    omega = complex(omega)
    if x is None:
        # one inverse-iteration step from a fixed pseudo-random vector (omega must not be an
        # eigenvalue to rounding: shift it off by a relative 1e-10)
        rng = np.random.default_rng(12345)
        M = A - omega * (1 + 1e-10) * B
        x = np.linalg.solve(M, B @ (rng.standard_normal(N) + 0j))
    x = np.asarray(x, dtype=complex)
    c = np.conj(x) / np.vdot(x, x)
    J = np.zeros((N + 1, N + 1), dtype=complex)
    J[N, :N] = c

    def G(y):
        xx, w = y[:N], y[N]
        return np.concatenate([(A - w * B) @ xx, [c @ xx - 1.0]])

    def dG(y):
        J[:N, :N] = A - y[N] * B
        J[:N, N] = -(B @ y[:N])
        return J

    # the eigenvalue's step decides, relative to |omega| (the vector's scale is set by c)
    res = newton(G, np.r_[x, omega], jacobian=dG, tol=0.0, xtol=tol, relative_xtol=True, floor=1e-10,
                 step_norm=lambda d: abs(d[N]), x_norm=lambda y: max(abs(y[N]), 1e-6), maxiter=maxit,
                 line_search=False, raise_on_failure=False, what="eigenpair refinement")
    w = complex(res.x[N])
    if res.converged and np.isfinite(w):
        return w, res.x[:N], res.iterations
    if raise_on_fail:
        raise ConvergenceError(f"eigenpair refinement did not converge (omega={w})", res.diagnostics())
    return None, None, maxit


def continuation_path(qs, q_start: float, dq_max: float, rel_max: float = 0.05):
    """Sorted parameters from ``min(q_start, qs[0])`` through every ``qs``, with steps at most
    ``max(dq_max, rel_max q)``: uniform steps at small q, geometric ones at large q (a branch at
    q = 1e6 is reached in a few hundred steps, not 2e7)."""
    path = []
    last = min(q_start, qs[0])
    path.append(last)
    for x in qs:
        if x <= last:
            if x != last:
                path.append(x)
            continue
        while last < x:
            step = max(dq_max, rel_max * last)
            nxt = min(x, last + step)
            if x - nxt < 1e-12 * x:
                nxt = x
            path.append(nxt)
            last = nxt
    return path


def _overlap(x, y) -> float:
    return abs(np.vdot(x, y)) / (np.linalg.norm(x) * np.linalg.norm(y))


def track(pencil, path, omega0, *, exclude=None, square: bool = False, tol: float = 1e-14,
          nudge: float = 1e-7, min_overlap: float = 0.9):
    r"""Follow one eigenvalue of ``pencil(p) -> (A, B)`` along the parameters ``path``.

    The first point is solved by QZ and the eigenvalue nearest ``omega0`` taken; later points start
    from a predictor (linear extrapolation of :math:`\omega`, or of :math:`\omega^2` when
    ``square`` -- smooth through the double root :math:`\omega = 0` of a conservative problem) and
    are refined by Newton.  A Newton result is accepted only if its eigenvector overlaps the
    previous one (``>= min_overlap``) and it is not the degenerate eigenvalue ``exclude``;
    otherwise a full QZ picks the eigenvector of largest overlap.  A small positive imaginary
    ``nudge`` lets a real start leave the real axis where a real pair turns complex; the member with
    Im >= 0 is kept.  Returns lists (omega, x).
    """
    def excluded(w):
        if exclude is None:
            return np.zeros(np.shape(w), dtype=bool)
        return np.abs(np.asarray(w) - exclude) <= 1e-8 * max(1.0, abs(exclude))

    out_w, out_x = [], []
    for i, p in enumerate(path):
        A, B = pencil(p)
        if i == 0:
            w, V = finite_eigenpairs(A, B, vectors=True)
            d = np.where(excluded(w), np.inf, np.abs(w - omega0))
            j = int(np.argmin(d))
            om, x, _ = refine(A, B, w[j], V[:, j], tol=tol)
        else:
            if i >= 2:
                t = (p - path[i - 1]) / (path[i - 1] - path[i - 2])
                if square:
                    lam = out_w[-1] ** 2 + t * (out_w[-1] ** 2 - out_w[-2] ** 2)
                    wp = np.sqrt(complex(lam))
                else:
                    wp = out_w[-1] + t * (out_w[-1] - out_w[-2])
                xp = out_x[-1] + t * (out_x[-1] - out_x[-2])
            else:
                wp, xp = out_w[-1], out_x[-1]
            if abs(wp.imag) < 1e-3 * max(abs(wp), 1e-8):
                wp = wp + 1j * nudge * max(abs(wp), 1e-6)
            om, x, _ = refine(A, B, wp, xp, tol=tol, raise_on_fail=False)
            if om is None or excluded(om) or _overlap(x, out_x[-1]) < min_overlap:
                w, V = finite_eigenpairs(A, B, vectors=True)
                ov = np.array([_overlap(V[:, k], out_x[-1]) for k in range(V.shape[1])])
                ov[excluded(w)] = -1.0
                ov[np.abs(w) > PHYSICAL_RATE_MAX * (1 + abs(wp))] = -1.0
                j = int(np.argmax(ov - 1e-3 * np.abs(w - wp) / max(abs(wp), 1e-3)))
                om, x, _ = refine(A, B, w[j], V[:, j], tol=tol)
        if abs(om.imag) <= 1e-13 * abs(om):
            om = complex(om.real, 0.0)
            x = x.real + 0j
        if om.imag < 0:
            om, x = om.conjugate(), x.conjugate()
        # keep the eigenvector continuous: fixed normalisation on its largest component
        if i == 0:
            x = x / x[int(np.argmax(np.abs(x)))]
        else:
            x = x / (np.vdot(out_x[-1], x) / np.vdot(out_x[-1], out_x[-1]))
        out_w.append(om)
        out_x.append(x)
    return out_w, out_x


class QuadraticInQ:
    """``A(q) = A0 + q A1 + q^2 A2`` (and B likewise) from three evaluations of ``build(q)``.

    With ``balanced=True`` the pencil is equilibrated once (scalings from ``build(1)``) and kept
    so for every q: eigenvalues are unchanged, eigenvectors of the original pencil are
    ``dc * y``.
    """

    def __init__(self, build, balanced: bool = True):
        Am, Bm = build(-1.0)
        A0, B0 = build(0.0)
        Ap, Bp = build(1.0)
        if balanced:
            _, _, dc = balance(Ap, Bp)
            Ab, Bb = Ap * dc[None, :], Bp * dc[None, :]
            dr = np.maximum(np.abs(Ab).max(axis=1), np.abs(Bb).max(axis=1))
            dr[dr == 0] = 1.0
            dr = 1.0 / dr
        else:
            dc = np.ones(Ap.shape[1])
            dr = np.ones(Ap.shape[0])
        S = lambda M: (dr[:, None] * M) * dc[None, :]  # noqa: E731
        self.dc = dc
        self.A = tuple(S(M) for M in (A0, (Ap - Am) / 2, (Ap + Am) / 2 - A0))
        self.B = tuple(S(M) for M in (B0, (Bp - Bm) / 2, (Bp + Bm) / 2 - B0))

    def __call__(self, q):
        q = float(q)
        A0, A1, A2 = self.A
        B0, B1, B2 = self.B
        return A0 + q * A1 + (q * q) * A2, B0 + q * B1 + (q * q) * B2




def shift_invert(A, B, sigma: complex, k: int = 6, *, tol: float = 1e-12):
    r"""The ``k`` eigenvalues of the sparse pencil :math:`A x = \omega B x` nearest ``sigma``
    (ARPACK in shift-invert mode on :math:`(A - \sigma B)^{-1} B`), sorted by distance to sigma,
    with their eigenvectors.  For pencils too large for dense QZ."""
    import scipy.sparse as sps
    import scipy.sparse.linalg as spl

    A = sps.csc_matrix(A, dtype=complex)
    B = sps.csc_matrix(B, dtype=complex)
    lu = spl.splu((A - sigma * B).tocsc())
    op = spl.LinearOperator(A.shape, matvec=lambda v: lu.solve(B @ v), dtype=complex)
    mu, V = spl.eigs(op, k=k, tol=tol)
    w = sigma + 1.0 / mu
    order = np.argsort(np.abs(w - sigma))
    return w[order], V[:, order]

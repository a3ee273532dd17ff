r"""Chebyshev collocation: points, differentiation matrices, parity about the axis, interpolation.

The radial direction of the axisymmetric problem, :math:`0 \le r \le 1`, is discretised as in the
paper's appendix ``app:mapping`` (Chebyshev collocation in :math:`\chi`).  Regularity on the axis is
built in by *parity*: a smooth axisymmetric field is an even (``p``, ``u_z``, ``v_z``) or odd
(``u_r``, ``v_r``) function of :math:`r \in [-1, 1]`.  We take the ``2n`` Chebyshev-Gauss-Lobatto
points of :math:`[-1, 1]` (an even number, so none lies on the axis), keep the ``n`` positive ones
(``r[0] = 1`` is the free surface) and fold the differentiation matrix with the parity
(Trefethen, *Spectral Methods in MATLAB*, ch. 11; Fornberg 1996).  The axis conditions ``axis``
(:math:`v_r = 0`, :math:`\partial_r v_z = 0`, ...) then hold exactly, no row is spent on them, and
no :math:`1/r` is ever evaluated at :math:`r = 0`.

Everything here is plain numpy, reusable by the equilibria and time stepping of later issues.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["cheb", "cheb_interval", "RadialGrid", "radial_grid", "barycentric_interpolate"]


def _check_n(n, minimum: int, name: str = "n") -> int:
    try:
        ni = int(n)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={n!r} must be an integer >= {minimum}") from None
    if ni != n or ni < minimum:
        raise ValueError(f"{name}={n!r} is outside the admissible range: an integer >= {minimum}")
    return ni


@lru_cache(maxsize=64)
def _cheb(n: int):
    # Trefethen's cheb.m with the negative-sum trick for the diagonal (accurate to rounding).
    if n == 0:
        return np.zeros((1, 1)), np.ones(1)
    x = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.ones(n + 1)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** np.arange(n + 1)
    X = np.tile(x, (n + 1, 1)).T
    dX = X - X.T
    D = np.outer(c, 1.0 / c) / (dX + np.eye(n + 1))
    D -= np.diag(D.sum(axis=1))
    D.setflags(write=False)
    x.setflags(write=False)
    return D, x


def cheb(n: int):
    r"""Chebyshev-Gauss-Lobatto points :math:`x_j = \cos(\pi j/n)` and the differentiation matrix.

    Parameters
    ----------
    n : int
        Polynomial degree (``n + 1`` points), ``n >= 1``.

    Returns
    -------
    D : ndarray, shape (n+1, n+1)
        :math:`(Df)_i = f'(x_i)` exactly for polynomials of degree ``<= n``.
    x : ndarray, shape (n+1,)
        Points, descending from 1 to -1.
    """
    n = _check_n(n, 1)
    D, x = _cheb(n)
    return D.copy(), x.copy()


def cheb_interval(n: int, a: float, b: float):
    """Chebyshev points and differentiation matrix mapped affinely to ``[a, b]`` (``x[0] = b``)."""
    D, x = cheb(n)
    if not (np.isfinite(a) and np.isfinite(b) and b > a):
        raise ValueError(f"interval [a, b] = [{a!r}, {b!r}] must be finite with b > a")
    s = 2.0 / (b - a)
    return D * s, a + (x + 1.0) / s


class RadialGrid:
    r"""Parity-folded Chebyshev grid on :math:`0 < r \le 1` (free surface at ``r[0] = 1``).

    Attributes
    ----------
    n : int
        Number of points (unknowns per field).
    r : ndarray (n,)
        Positive half of the ``2n`` Chebyshev points of [-1, 1], descending; ``r[0] = 1``.
    De, Do : ndarray (n, n)
        First derivative of an even (``De``) or odd (``Do``) function, from its values on ``r``.
        ``De @ f`` is the (odd) derivative of the even ``f``, and vice versa.
    D2e, D2o : ndarray (n, n)
        Second derivatives of even / odd functions.
    Te, DeT : ndarray (n, n)
        *Offset basis* of an even field, ``f = Te @ c`` with ``c[0] = f(1)`` and
        ``c[j] = f(r_j) - f(1)``, and its derivative ``De @ Te`` with an exactly zero first column.
        A nearly uniform field (a long-wave plug flow, :math:`W = W_0 + O(q^2)` with
        :math:`W_0 \sim 1/q`) then has its small derivative computed from the small deviations,
        not as the difference of large nodal values (which would lose ``1/q^2`` digits).
    """

    def __init__(self, n: int):
        self.n = n = _check_n(n, 2, "n")
        D, x = _cheb(2 * n - 1)
        D2 = D @ D
        self.r = x[:n].copy()
        # f(-r_j) = +-f(r_j): the mirror of point j is point 2n-1-j.
        flip = slice(2 * n - 1, n - 1, -1)
        self.De = D[:n, :n] + D[:n, flip]
        self.Do = D[:n, :n] - D[:n, flip]
        self.D2e = D2[:n, :n] + D2[:n, flip]
        self.D2o = D2[:n, :n] - D2[:n, flip]
        self.Te = np.eye(n)
        self.Te[:, 0] = 1.0
        self.DeT = self.De.copy()
        self.DeT[:, 0] = 0.0  # derivative of a constant, exactly
        self._x = x
        for a in (self.r, self.De, self.Do, self.D2e, self.D2o, self.Te, self.DeT):
            a.setflags(write=False)  # shared through radial_grid's cache

    def __repr__(self):
        return f"RadialGrid(n={self.n})"

    def full(self, f, parity: str):
        """Values on all ``2n`` points of [-1, 1] from the half-grid values of an even/odd field."""
        f = np.asarray(f)
        sign = _parity_sign(parity)
        return np.concatenate([f, sign * f[::-1]])

    def interpolate(self, f, parity: str, r_new):
        """Evaluate the even/odd interpolant of ``f`` (values on ``r``) at ``r_new`` (any |r| <= 1)."""
        return barycentric_interpolate(self._x, self.full(f, parity), np.asarray(r_new, dtype=float))


def _parity_sign(parity: str) -> float:
    if parity not in ("even", "odd"):
        raise ValueError(f"parity={parity!r} must be 'even' or 'odd'")
    return 1.0 if parity == "even" else -1.0


@lru_cache(maxsize=64)
def radial_grid(n: int) -> RadialGrid:
    """Cached :class:`RadialGrid` (the matrices are read-only in use)."""
    return RadialGrid(n)


def barycentric_interpolate(x, f, x_new):
    r"""Barycentric Lagrange interpolation through Chebyshev-Lobatto points ``x`` (Berrut & Trefethen
    2004), weights :math:`w_j = (-1)^j \delta_j` with :math:`\delta_{0,n} = 1/2`."""
    x = np.asarray(x, dtype=float)
    f = np.asarray(f)
    n = len(x) - 1
    w = (-1.0) ** np.arange(n + 1)
    w[0] *= 0.5
    w[-1] *= 0.5
    x_new = np.atleast_1d(x_new)
    d = x_new[:, None] - x[None, :]
    exact = d == 0
    d[exact] = 1.0
    c = w / d
    out = (c @ f) / c.sum(axis=1)
    rows, cols = np.nonzero(exact)
    out[rows] = f[cols]
    return out

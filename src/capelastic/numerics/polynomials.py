r"""Polynomial tools on [0, 1] and Chebyshev series of smooth functions.

* :func:`gauss_legendre01`, :func:`gauss_radau01` -- quadrature rules on [0, 1] (Radau with the end
  point ``t = 1``);
* :func:`lagrange_matrices` -- values and first derivatives of the Lagrange basis of arbitrary
  nodes at arbitrary points (barycentric form, stable for the few dozen nodes used here);
* :func:`chebfun` -- Chebyshev coefficients of a smooth vectorised function on an interval, the
  degree doubled until the tail is at rounding level;
* :class:`MonotoneSeries` -- an increasing function given by its Chebyshev series, with its
  inverse by safeguarded Newton (used for the axial maps of the full axisymmetric model); its
  evaluations are the compiled Clenshaw recurrence of
  :func:`~capelastic.numerics.series_kernels.chebyshev_values`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.polynomial import chebyshev as C

from .series_kernels import chebyshev_values

__all__ = ["gauss_legendre01", "gauss_radau01", "lagrange_matrices", "chebfun", "MonotoneSeries"]


@lru_cache(maxsize=64)
def gauss_legendre01(n: int):
    """Gauss-Legendre points and weights on [0, 1] (ascending, weights sum to 1); exact for
    polynomials of degree ``2n - 1``."""
    if n < 1:
        raise ValueError(f"n={n!r} is outside the admissible range n >= 1")
    x, w = np.polynomial.legendre.leggauss(n)
    return (x + 1) / 2, w / 2


@lru_cache(maxsize=64)
def gauss_radau01(n: int):
    """Gauss-Radau points on [0, 1] with the end point ``t = 1`` included (ascending) and weights.

    The ``n - 1`` free points are the zeros of the Jacobi polynomial :math:`P^{(1,0)}_{n-1}`; the
    rule is exact for polynomials of degree ``2n - 2``.
    """
    import scipy.special as sps

    if n < 1:
        raise ValueError(f"n={n!r} is outside the admissible range n >= 1")
    if n == 1:
        return np.array([1.0]), np.array([1.0])
    x, _ = sps.roots_jacobi(n - 1, 1.0, 0.0)
    t = (np.append(np.sort(x), 1.0) + 1) / 2
    # weights from the moments (n is a few dozen at most: the Vandermonde system is harmless)
    V = np.vander(t, n, increasing=True).T
    w = np.linalg.solve(V, 1.0 / np.arange(1, n + 1))
    return t, w


def lagrange_matrices(nodes, x):
    """Values and first derivatives at ``x`` of the Lagrange basis on ``nodes`` (barycentric form).

    Returns
    -------
    V, D : ndarray, shape (len(x), len(nodes))
        ``f(x) = V @ f_nodes`` and ``f'(x) = D @ f_nodes`` for polynomials of degree < len(nodes).
    """
    nodes = np.asarray(nodes, dtype=float)
    x = np.atleast_1d(np.asarray(x, dtype=float))
    diff = nodes[:, None] - nodes[None, :]
    np.fill_diagonal(diff, 1.0)
    lam = 1.0 / np.prod(diff, axis=1)  # barycentric weights
    Dn = (lam[None, :] / lam[:, None]) / diff  # derivative matrix at the nodes
    np.fill_diagonal(Dn, 0.0)
    np.fill_diagonal(Dn, -Dn.sum(axis=1))  # negative-sum trick: exact for constants
    V = np.empty((len(x), len(nodes)))
    D = np.empty((len(x), len(nodes)))
    for i, xi in enumerate(x):
        d = xi - nodes
        hit = np.nonzero(np.abs(d) < 1e-14 * max(1.0, abs(xi)))[0]
        if hit.size:
            V[i] = 0.0
            V[i, hit[0]] = 1.0
            D[i] = Dn[hit[0]]
            continue
        c = lam / d
        V[i] = c / c.sum()
        # l_j'(x) = l_j(x) (sum_k c_k/(x - x_k) / sum_k c_k - 1/(x - x_j))
        D[i] = V[i] * ((c / d).sum() / c.sum() - 1.0 / d)
    return V, D


def chebfun(f, a: float, b: float, tol: float = 1e-14, n0: int = 257, nmax: int = 32769):
    """Chebyshev coefficients on [a, b] of a smooth vectorised ``f`` (several functions stacked along
    axis 0), doubling the degree until the relative tail is below ``tol``.

    Returns
    -------
    coefficients : ndarray (m, n)
    tail : float
        The largest relative coefficient of the last ``max(8, n/32)`` (the truncation indicator).
    """
    from scipy.fft import dct

    n = n0
    while True:
        x = np.cos(np.pi * np.arange(n) / (n - 1))
        vals = np.atleast_2d(f(a + (b - a) * (x + 1) / 2))
        c = dct(vals, type=1, axis=-1) / (n - 1)
        c[:, 0] /= 2
        c[:, -1] /= 2
        scale = np.max(np.abs(c), axis=-1, keepdims=True)
        tail = float(np.max(np.abs(c[:, -max(8, n // 32):]) / scale))
        if tail < tol or n >= nmax:
            return c, tail
        n = 2 * n - 1


class MonotoneSeries:
    r"""An increasing function on [a, b] given by Chebyshev coefficients, and its inverse.

    Parameters
    ----------
    coefficients : array_like
        Chebyshev coefficients in :math:`x = 2(u - a)/(b - a) - 1`.
    a, b : float
        The interval of the argument.

    Notes
    -----
    :meth:`inverse` is Newton from a tabulated linear interpolant (1025 points), stopped at 1e-14
    or when the correction stops decreasing (the rounding floor of a long series).  The caller
    guarantees monotonicity (checked on the table: a ValueError otherwise).
    """

    def __init__(self, coefficients, a: float, b: float):
        self.c = np.asarray(coefficients, dtype=float)
        self.a, self.b = float(a), float(b)
        self.dc = C.chebder(self.c) * (2 / (self.b - self.a))
        self._xs = np.linspace(-1, 1, 1025)
        self._ys = chebyshev_values(self._xs, self.c)
        if not np.all(np.diff(self._ys) > 0):
            raise ValueError("MonotoneSeries: the series is not increasing on its interval")

    def _x(self, u):
        return 2 * (np.asarray(u, dtype=float) - self.a) / (self.b - self.a) - 1

    def __call__(self, u):
        return chebyshev_values(self._x(u), self.c)

    def derivative(self, u):
        return chebyshev_values(self._x(u), self.dc)

    def inverse(self, y, tol: float = 1e-14):
        """u in [a, b] with f(u) = y (clipped to the interval)."""
        y = np.asarray(y, dtype=float)
        x = np.interp(y, self._ys, self._xs)
        h = (self.b - self.a) / 2
        last = np.inf
        for _ in range(40):
            dx = (chebyshev_values(x, self.c) - y) / (chebyshev_values(x, self.dc) * h)
            x = np.clip(x - dx, -1, 1)
            big = float(np.max(np.abs(dx), initial=0.0))
            if big < tol or big > 0.5 * last:
                break
            last = big
        return self.a + h * (x + 1)

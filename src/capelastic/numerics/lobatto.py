r"""Legendre-Gauss-Lobatto grid on :math:`s \in [0, \pi]`: a polynomial axial basis with ends of either kind.

The mirror-folded Fourier grid (:mod:`capelastic.numerics.fourier`) can only carry fields that are
even or odd about *both* ends.  The paper's Fig. 1 domain has a symmetry plane at z = 0 and a
clamped end at z = L (``1Dbasic``: no slip, h = h0), where a field has no parity.  This grid
carries it with the same spectral accuracy: polynomials of degree N in
:math:`x = 2s/\pi - 1`, nodal at the N + 1 Gauss-Lobatto points (the ends included), with the
Lobatto rule as quadrature (exact for degree ``2N - 1``).

Fields of the full axisymmetric cell on it (the same roles as the cosine and sine series of the
Fourier grid):

* ``b`` ("even" unknowns): free at s = 0 (the mirror condition :math:`r_Z = 0` is natural: it is
  the stationarity of the energy, no row imposes it) and, at s = pi, free (``right="mirror"``) or
  fixed (``right="clamp"``: ``b = 1/2``, i.e. r = R, the end value is not an unknown);
* ``w = z - Z`` ("odd" unknowns): zero at both ends (a mirror plane and the clamp both fix z);
* ``p``: the Legendre polynomials :math:`P_0 .. P_{N-2}` (the :math:`P_N - P_{N-2}` pair of
  spectral methods for incompressible problems, as in R).

The volume stays exact: :math:`\int 2 q z_s\,\mathrm ds` has degree ``2N - 1``, so the Lobatto rule
integrates it, and its integration by parts, exactly.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.polynomial import legendre as Lg

from .axial_basis import VandermondeBasis

__all__ = ["LobattoGrid", "lobatto_nodes"]

RIGHT_ENDS = ("mirror", "clamp")


@lru_cache(maxsize=32)
def lobatto_nodes(N: int):
    r"""Gauss-Lobatto points and weights on [-1, 1] (ascending, N + 1 of them) and the first-derivative
    matrix of the Lagrange basis on them.

    The interior points are the zeros of :math:`P_N'`, i.e. of the Jacobi polynomial
    :math:`P^{(1,1)}_{N-1}` (eigenvalues, well conditioned); :math:`w_k = 2/(N(N+1)P_N(x_k)^2)`;
    :math:`D_{jk} = P_N(x_j)/(P_N(x_k)(x_j - x_k))` off the diagonal and the diagonal by the
    negative-sum rule (a constant has a zero derivative to rounding)."""
    import scipy.special as sps

    N = int(N)
    x = np.concatenate([[-1.0], np.sort(sps.roots_jacobi(N - 1, 1.0, 1.0)[0]), [1.0]])
    PN = Lg.legval(x, np.eye(N + 1)[N])
    w = 2.0 / (N * (N + 1) * PN**2)
    dx = x[:, None] - x[None, :]
    np.fill_diagonal(dx, 1.0)
    D = (PN[:, None] / PN[None, :]) / dx
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(axis=1))
    return x, w, D


class LobattoGrid(VandermondeBasis):
    r"""Legendre-Gauss-Lobatto grid in :math:`s \in [0, \pi]` (see the module docstring).

    Parameters
    ----------
    N : int
        Polynomial degree: nodes ``k = 0..N`` with ``s_0 = 0`` and ``s_N = pi`` (``N >= 4``).
    right : {"clamp", "mirror"}
        The end s = pi: a clamped end (b fixed to 1/2, w = 0) or a mirror plane (w = 0, b free).

    Attributes
    ----------
    s, weights : ndarray (N+1,)
        Nodes and Lobatto weights (:math:`\sum_k w_k = \pi`).
    even_nodes, odd_nodes : ndarray of int
        Nodes that carry the b and the w unknowns.
    Ie, De, Eo, Do : ndarray
        Values and s-derivatives at the nodes of the b unknowns (``Ie``, ``De``) and of the w
        unknowns (``Eo``, ``Do``).
    clamped : tuple of ndarray or None
        (values, derivatives) at the nodes of the basis function of the fixed b node
        (``right="clamp"``), else None.
    """

    kind = "lobatto"
    #: the computational interval [0, span] (half a period of the cell)
    span = np.pi

    def __init__(self, N: int, right: str = "clamp"):
        N = int(N)
        if N < 4:
            raise ValueError(f"N={N!r} is outside the admissible range N >= 4 (Lobatto grid)")
        if right not in RIGHT_ENDS:
            raise ValueError(f"right={right!r}: the end s = pi is one of {RIGHT_ENDS}")
        self.N, self.right = N, right
        x, w, D = lobatto_nodes(N)
        self.x = x.copy()  # the cached nodes stay untouched
        self.s = np.pi * (x + 1) / 2
        self.s[0], self.s[-1] = 0.0, np.pi
        self.weights = w * (np.pi / 2)
        self.D = D * (2 / np.pi)
        I = np.eye(N + 1)
        self.even_nodes = np.arange(N if right == "clamp" else N + 1)
        self.odd_nodes = np.arange(1, N)
        self.Ie, self.De = I[:, self.even_nodes], self.D[:, self.even_nodes]
        self.Eo, self.Do = I[:, self.odd_nodes], self.D[:, self.odd_nodes]
        self.clamped = (I[:, N].copy(), self.D[:, N].copy()) if right == "clamp" else None
        self._V = Lg.legvander(x, N)
        self._Vinv = np.linalg.inv(self._V)

    def __repr__(self):
        return f"LobattoGrid(N={self.N}, right={self.right!r})"

    # ------------------------------------------------------------------ nodal <-> series
    def full_even(self, rows, end=0.0):
        """b values at every node from those at ``even_nodes`` (last axis): the clamped end's value
        ``end`` appended (1/2 for positions, 0 for rates)."""
        rows = np.asarray(rows, dtype=float)
        if self.clamped is None:
            return rows
        return np.concatenate([rows, np.full(rows.shape[:-1] + (1,), float(end))], axis=-1)

    def full_odd(self, rows):
        """w values at every node from those at ``odd_nodes`` (last axis): zeros at both ends."""
        rows = np.asarray(rows, dtype=float)
        z = np.zeros(rows.shape[:-1] + (1,))
        return np.concatenate([z, rows, z], axis=-1)

    def evaluate(self, coefficients, s, derivative: int = 0):
        r""":math:`\sum_m c_m P_m(x)` (or its ``derivative``-th s-derivative) at ``s`` (any shape),
        coefficients along the *last* axis, broadcast against ``s`` (Clenshaw's recurrence)."""
        c = np.moveaxis(np.asarray(coefficients, dtype=float), -1, 0)
        if derivative:
            c = Lg.legder(c, int(derivative), axis=0) * (2 / np.pi) ** int(derivative)
            if c.shape[0] == 0:
                c = np.zeros((1,) + c.shape[1:])
        x = 2 * np.asarray(s, dtype=float) / np.pi - 1
        return Lg.legval(x, c, tensor=False)

    eval_even = evaluate
    eval_odd = evaluate

    # ------------------------------------------------------------------ the discrete map
    def map_Z(self, coefficients, s):
        r""":math:`\int_0^s` of the metric series (exact: the Lobatto rule of a degree-N polynomial)."""
        ci = Lg.legint(np.asarray(coefficients, float), lbnd=-1) * (np.pi / 2)
        return Lg.legval(2 * np.asarray(s, dtype=float) / np.pi - 1, ci)

    def filter_factors(self, cutoff: float, strength: float = 36.0, order: int = 36):
        r""":math:`e^{-a (m/(c N))^p}` for the series of even and of odd fields (m = 0..N)."""
        m = np.arange(self.N + 1) / (cutoff * self.N)
        sig = np.exp(-strength * m**order)
        return sig, sig

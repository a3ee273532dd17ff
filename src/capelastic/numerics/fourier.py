r"""Mirror-folded Fourier grid: fields on a period that are even or odd about two mirror planes.

The computational coordinate :math:`s \in [0, \pi]` spans the half period between two mirror
planes, ``s = 0`` and ``s = pi``, of a :math:`2\pi`-periodic problem.  A field even about both
planes is a cosine series, a field odd about both a sine series.  The grid has the ``M = 2N + 1``
equispaced points :math:`s_k = 2\pi k/M` of the full period and keeps ``k = 0..N``
(``s = pi`` lies half-way between ``s_N`` and its mirror image).

An odd number of points is deliberate: the first-derivative matrix of an even number of periodic
points annihilates the Nyquist mode :math:`(-1)^k`, which becomes a spurious (checkerboard)
pressure mode of an incompressible problem; with ``M`` odd the only null vector is the constant.
Quadrature is the trapezoidal rule of the full period, exact for trigonometric polynomials of
degree ``<= 2N``.

:class:`PeriodicGrid` keeps all ``M`` points of the period (no mirror plane, no parity): the basis
of a thread that need not be symmetric.
"""

from __future__ import annotations

import numpy as np

from .axial_basis import VandermondeBasis
from .series_kernels import horner_unit_circle

__all__ = ["MirrorGrid", "PeriodicGrid", "periodic_derivative"]


def periodic_derivative(M: int) -> np.ndarray:
    r"""Fourier differentiation matrix of M (odd) equispaced points of a 2 pi period (Trefethen,
    Spectral Methods in MATLAB, ch. 3): :math:`D_{jk} = (-1)^{j-k}/(2\sin(\pi(j-k)/M))`, zero diagonal."""
    k = np.arange(M)
    dd = k[:, None] - k[None, :]
    with np.errstate(divide="ignore"):
        return np.where(dd == 0, 0.0, 0.5 * (-1.0) ** np.abs(dd) / np.sin(np.pi * dd / M))


class MirrorGrid:
    r"""Mirror-folded periodic grid in :math:`s \in [0, \pi]` with Fourier differentiation.

    Parameters
    ----------
    N : int
        Nodes ``s_k = 2 pi k / (2N + 1)``, ``k = 0..N`` (``N >= 2``).

    Attributes
    ----------
    s : ndarray (N+1,)
    weights : ndarray (N+1,)
        :math:`\int_0^\pi f\,\mathrm ds \approx \sum_k w_k f(s_k)` for even ``f``
        (``pi/M`` at ``s = 0``, ``2 pi/M`` elsewhere).
    De : ndarray (N+1, N+1)
        Derivative of an even field (values at ``k = 0..N``) at ``k = 0..N``.
    Do : ndarray (N+1, N)
        Derivative of an odd field (values at ``k = 1..N``) at ``k = 0..N``.
    Eo : ndarray (N+1, N)
        Embedding of odd nodal values into ``k = 0..N`` (zero at ``s = 0``).
    Ie : ndarray (N+1, N+1)
        Identity (the value operator of even fields).
    """

    def __init__(self, N: int):
        N = int(N)
        if N < 2:
            raise ValueError(f"N={N!r} is outside the admissible range N >= 2")
        self.N = N
        self.M = M = 2 * N + 1
        self.s = 2 * np.pi / M * np.arange(N + 1)
        self.weights = np.full(N + 1, 2 * np.pi / M)
        self.weights[0] = np.pi / M
        Df = periodic_derivative(M)
        # folding: even f_full[j] = f[min(j, M-j)]; odd f_full[j] = +-f[...], f_full[0] = 0
        Fe = np.zeros((M, N + 1))
        Fo = np.zeros((M, N))
        for j in range(M):
            m = min(j, M - j)
            Fe[j, m] = 1.0
            if m > 0:
                Fo[j, m - 1] = 1.0 if j <= N else -1.0
        self.De = Df[: N + 1] @ Fe
        self.Do = Df[: N + 1] @ Fo
        self.De[0] = 0.0  # the derivative of an even field vanishes on the mirror plane exactly
        self.Ie = np.eye(N + 1)
        self.Eo = np.zeros((N + 1, N))
        self.Eo[1:] = np.eye(N)
        mm = np.arange(N + 1)
        self._cos_inv = np.linalg.inv(np.cos(np.outer(self.s, mm)))
        self._sin_inv = np.linalg.inv(np.sin(np.outer(self.s[1:], mm[1:])))

    def __repr__(self):
        return f"MirrorGrid(N={self.N})"

    # ------------------------------------------------------------------ the axial-basis interface
    # (shared with capelastic.numerics.lobatto.LobattoGrid: the cell and its fields use only these)
    kind = "mirror"
    #: no end is clamped: both ends are mirror planes
    clamped = None
    #: the computational interval [0, span] is half a period
    span = np.pi

    @property
    def even_nodes(self):
        """Nodes that carry even-field (b) unknowns: all."""
        return np.arange(self.N + 1)

    @property
    def odd_nodes(self):
        """Nodes that carry odd-field (w) unknowns: k = 1..N (an odd field vanishes at s = 0)."""
        return np.arange(1, self.N + 1)

    def full_even(self, rows, end=0.0):
        """Even-field values at every node (last axis): the unknowns themselves."""
        return np.asarray(rows, dtype=float)

    def full_odd(self, rows):
        """Odd-field values at every node (last axis): a zero prepended for s = 0."""
        rows = np.asarray(rows, dtype=float)
        return np.concatenate([np.zeros(rows.shape[:-1] + (1,)), rows], axis=-1)

    def even_series(self, vals, end=0.0):
        return self.cos_coefficients(vals)

    def nodal_series(self, full):
        """Series (axis 0) of values at every node (axis 0) of an even field (the pressure)."""
        return self.cos_coefficients(full)

    def odd_series(self, vals):
        return self.sin_coefficients(vals)

    def even_values(self, coefficients):
        """Values at the nodes (axis 0) of a cosine series (coefficients along axis 0)."""
        return np.cos(np.outer(self.s, np.arange(self.N + 1))) @ coefficients

    def odd_values(self, coefficients):
        return np.sin(np.outer(self.s[1:], np.arange(1, self.N + 1))) @ coefficients

    def eval_even(self, coefficients, s, derivative: int = 0):
        return self.eval_cos(coefficients, s, derivative)

    def eval_odd(self, coefficients, s, derivative: int = 0):
        return self.eval_sin(coefficients, s, derivative)

    def pressure_values(self, Np: int):
        """Values at the nodes of the pressure modes cos(m s), m < Np, (N+1, Np)."""
        return np.cos(np.outer(self.s, np.arange(Np)))

    def pressure_coefficients(self, nodal, Np: int):
        return self.cos_coefficients(nodal)[:Np]

    def metric_series(self, dZk):
        return self.cos_coefficients(dZk)

    def map_Z(self, coefficients, s):
        r""":math:`a_0 s + \sum_m a_m\sin(ms)/m`: the integral of the metric's cosine series."""
        a = np.asarray(coefficients, dtype=float)
        m = np.arange(1, len(a))
        return a[0] * np.asarray(s, dtype=float) + self.eval_sin(a[1:] / m, s)

    def map_dZ(self, coefficients, s, derivative: int = 0):
        return self.eval_cos(coefficients, s, derivative)

    def filter_factors(self, cutoff: float, strength: float = 36.0, order: int = 36):
        r""":math:`e^{-a (m/(c N))^p}` for the cosine (m = 0..N) and the sine (m = 1..N) series."""
        m = np.arange(self.N + 1) / (cutoff * self.N)
        sig = np.exp(-strength * m**order)
        return sig, sig[1:]

    def cos_coefficients(self, f):
        """Coefficients a_m (m = 0..N) of the even trigonometric interpolant (along axis 0)."""
        return self._cos_inv @ f

    def sin_coefficients(self, f):
        """Coefficients c_m (m = 1..N) of the odd interpolant of values at k = 1..N (axis 0)."""
        return self._sin_inv @ f

    @staticmethod
    def eval_cos(coefficients, s, derivative: int = 0):
        r""":math:`\sum_m a_m \cos(m s)` (or its ``derivative``-th derivative) at ``s`` (any shape)
        for coefficients along the last axis of ``coefficients`` (broadcast against ``s``):
        the real part of :math:`\sum_m a_m (\mathrm i m)^d e^{\mathrm i m s}`."""
        return _trig_series(coefficients, s, derivative, 0).real

    @staticmethod
    def eval_sin(coefficients, s, derivative: int = 0):
        r""":math:`\sum_{m \ge 1} c_m \sin(m s)` (or a derivative) at ``s``; see :meth:`eval_cos`."""
        return _trig_series(coefficients, s, derivative, 1).imag


def _trig_series(coefficients, s, derivative: int, first: int):
    r""":math:`\sum_k c_k (\mathrm i m_k)^d z^{m_k}`, :math:`m_k = k + ` ``first``, :math:`z = e^{\mathrm i s}`,
    by Horner's rule: one complex multiply-add per mode on the points instead of a trigonometric
    function per (point, mode) -- the off-grid evaluations of the map rebuilds were a sixth of a
    full-dynamics run.  On :math:`|z| = 1` its rounding error is that of the direct sum,
    :math:`O(M\varepsilon\sum|c_k m_k^d|)`."""
    c = np.asarray(coefficients)
    m = np.arange(first, first + c.shape[-1])
    w = c * (1j * m) ** int(derivative) if derivative else c.astype(complex)
    z = np.exp(1j * np.asarray(s, dtype=float))
    if c.ndim == 1 and c.size:  # the common case, compiled (the points innermost)
        acc = horner_unit_circle(w, z)
        return acc * z if first else acc
    acc = np.zeros(np.broadcast_shapes(z.shape, c.shape[:-1]), dtype=complex)
    for k in range(c.shape[-1] - 1, -1, -1):
        acc = acc * z + w[..., k]
    return acc * z if first else acc


class PeriodicGrid(VandermondeBasis):
    r"""Full-period Fourier grid in :math:`s \in [0, 2\pi)`, no mirror plane: the axial basis of a
    periodic cell that need not be symmetric (non-symmetric starts, momentum as a property).

    ``M = 2N + 1`` equispaced nodes :math:`s_k = 2\pi k/M` (odd M: no Nyquist mode, see the module
    docstring); every field is a trigonometric polynomial of degree N, nodal at all nodes.  Series
    coefficients are ordered by wavenumber, ``[a_0, a_1, b_1, a_2, b_2, ...]`` for
    :math:`a_0 + \sum_m a_m\cos ms + b_m\sin ms`, so that "the top third of the coefficients" is the
    top third of the wavenumbers as on the other grids.  The same interface as
    :class:`MirrorGrid` and :class:`~capelastic.numerics.lobatto.LobattoGrid` (see there).
    """

    kind = "periodic"
    clamped = None
    #: the computational interval [0, span] covers one whole period
    span = 2 * np.pi

    def __init__(self, N: int):
        N = int(N)
        if N < 2:
            raise ValueError(f"N={N!r} is outside the admissible range N >= 2")
        self.N = N
        self.M = M = 2 * N + 1
        self.s = 2 * np.pi / M * np.arange(M)
        self.weights = np.full(M, 2 * np.pi / M)
        self.D = periodic_derivative(M)
        self.Ie = self.Eo = np.eye(M)
        self.De = self.Do = self.D
        self.even_nodes = self.odd_nodes = np.arange(M)
        self.wavenumber = (np.arange(M) + 1) // 2
        V = np.ones((M, M))
        m = np.arange(1, N + 1)
        V[:, 1::2] = np.cos(np.outer(self.s, m))
        V[:, 2::2] = np.sin(np.outer(self.s, m))
        self._V = V
        self._Vinv = np.linalg.inv(V)

    def __repr__(self):
        return f"PeriodicGrid(N={self.N})"

    def full_even(self, rows, end=0.0):
        """Every node carries an unknown: the values themselves."""
        return np.asarray(rows, dtype=float)

    full_odd = full_even

    def _complex(self, coefficients):
        c = np.asarray(coefficients, dtype=float)
        C = np.empty(c.shape[:-1] + (self.N + 1,), dtype=complex)
        C[..., 0] = c[..., 0]
        C[..., 1:] = c[..., 1::2] - 1j * c[..., 2::2]
        return C

    def evaluate(self, coefficients, s, derivative: int = 0):
        r"""The series (coefficients along the last axis, broadcast against ``s``) or its
        ``derivative``-th derivative at ``s``: the real part of :math:`\sum_m C_m (\mathrm i m)^d e^{\mathrm i ms}`,
        :math:`C_m = a_m - \mathrm i b_m`."""
        return _trig_series(self._complex(coefficients), s, derivative, 0).real

    eval_even = eval_odd = evaluate

    def map_Z(self, coefficients, s):
        r""":math:`a_0 s + \sum_m [a_m\sin ms + b_m(1 - \cos ms)]/m`: the integral of the metric."""
        C = self._complex(coefficients)
        s = np.asarray(s, dtype=float)
        m = np.arange(1, self.N + 1)
        I = np.zeros_like(C)
        I[..., 1:] = C[..., 1:] / (1j * m)
        return C[..., 0].real * s + (_trig_series(I, s, 0, 0) - I.sum(axis=-1)).real

    def filter_factors(self, cutoff: float, strength: float = 36.0, order: int = 36):
        """The exponential filter by wavenumber, for the coefficient layout of :meth:`series`."""
        sig = np.exp(-strength * (self.wavenumber / (cutoff * self.N)) ** order)
        return sig, sig

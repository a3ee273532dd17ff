r"""Spectral elements on :math:`s \in [0, \pi]` (or a whole period, :math:`[0, 2\pi)`): a *local*
polynomial axial basis (sparse matrices).

The global bases of the full axisymmetric cell (:class:`~capelastic.numerics.fourier.MirrorGrid`,
:class:`~capelastic.numerics.lobatto.LobattoGrid`) couple every axial node with every other: their
Newton matrices are dense, :math:`(3nN)^2` entries, which rules out the paper's Fig. 1 domain
(L = 100, thousands of axial points).  This grid splits [0, pi] into K elements (equal, graded at a
clamp, or refined locally), each carrying polynomials of degree p (default 8) on its p + 1 Gauss-Lobatto points, continuous across the
element ends (the standard spectral-element method; Patera 1984, Deville, Fischer & Mund 2002):

* the quadrature points are the element-local Lobatto points, ``K (p + 1)`` of them (the points
  at an element end appear once for each of the two elements: one-sided derivatives differ there);
  the quadrature is the composite Lobatto rule, exact for degree ``2p - 1`` on each element, so the
  discrete volume stays exact as on the global Lobatto grid;
* the unknowns of b and w sit at the ``N + 1 = K p + 1`` distinct nodes (w: zero at both ends; b:
  fixed to 1/2 at a clamped end, as on the Lobatto grid); on a whole period (``right="none"``,
  s in [0, 2 pi], no mirror plane) the end s = 2 pi is the node s = 0, and both fields have an
  unknown at each of the N distinct nodes: the elements then carry a thread without symmetry,
  refined where its beads form, wherever that is;
* the pressure is discontinuous, :math:`P_0 .. P_{p-2}` on each element (the :math:`P_p - P_{p-2}`
  pair of the global grids, element by element: Maday, Patera & Ronquist 1990).

Every s-operator (values and derivatives at the quadrature points of the unknowns) is then sparse,
with ``p + 1`` entries per row, and the Newton matrix is block banded: the cell assembles it
element by element (:meth:`ElementGrid.local`) into a scipy sparse matrix, and the time stepper
factors it with SuperLU.

"N" is the total degree ``K p`` (the number of node intervals), so that the N-refinement of the
time stepper (N -> 1.25 N in multiples of 8) refines h at fixed p when p = 8.

Series representation: per element Legendre coefficients, element-major (``K (p + 1)`` of them);
the axial tail of a field is its largest Legendre coefficient of the two highest degrees over the
elements (:meth:`ElementGrid.top_modes`).
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import legendre as Lg

from .lobatto import RIGHT_ENDS, lobatto_nodes

__all__ = ["ElementGrid", "ELEMENT_DEGREE"]

#: polynomial degree of every element (N = K p must be a multiple of it)
ELEMENT_DEGREE = 8
#: geometric layers at a clamped end, and the ratio of their sizes
CLAMP_LAYERS = 3
CLAMP_RATIO = 0.25


class ElementGrid:
    r"""K spectral elements of degree p on :math:`s \in [0, \pi]` (or :math:`[0, 2\pi]`, a whole
    period, ``right="none"``; see the module docstring): equal,
    but graded geometrically at a clamped end, or the element ends ``edges`` of a locally refined
    grid.

    Parameters
    ----------
    N : int
        Total degree ``K p`` (a multiple of ``p``, at least ``p``).
    right : {"clamp", "mirror", "none"}
        The end s = pi: a clamped end (b fixed to 1/2, w = 0) or a mirror plane (w = 0, b free).
        "none": a whole period, s in [0, 2 pi) with the end s = 2 pi the node s = 0 again (every
        node carries a b and a w unknown; no mirror plane, no clamp): the periodic cell without
        symmetry, ``ends="none"`` of the cell.
    p : int
        Degree of every element (>= 4).

    Attributes
    ----------
    s, weights : ndarray (K (p+1),)
        Quadrature points (element by element, element ends repeated) and composite Lobatto
        weights (:math:`\sum w` = span: pi, or 2 pi on a whole period).
    even_nodes, odd_nodes : ndarray of int
        For each b (w) unknown, the index of one quadrature point at its node (the first one).
    Ie, De, Eo, Do : scipy.sparse.csr_array
        Values and s-derivatives at the quadrature points of the b unknowns (``Ie``, ``De``) and of
        the w unknowns (``Eo``, ``Do``).
    clamped : tuple of ndarray or None
        (values, derivatives) at the quadrature points of the basis function of the fixed b node
        (``right="clamp"``), else None.
    """

    kind = "elements"
    sparse = True

    def __init__(self, N: int, right: str = "clamp", p: int = ELEMENT_DEGREE, layers: int | None = None,
                 ratio: float | None = None, edges=None):
        N, p = int(N), int(p)
        if p < 4:
            raise ValueError(f"p={p!r} is outside the admissible range p >= 4 (element degree)")
        if N < p or N % p:
            raise ValueError(f"N={N!r}: the spectral-element grid needs N = K p, a positive multiple of the element "
                             f"degree p = {p}")
        if right not in RIGHT_ENDS + ("none",):
            raise ValueError(f"right={right!r}: the end s = pi is one of {RIGHT_ENDS}, or 'none' (a whole period)")
        self.N, self.p, self.K, self.right = N, p, N // p, right
        #: the computational interval [0, span]: half a period (pi) or, periodic, a whole one (2 pi)
        self.span = span = 2 * np.pi if right == "none" else np.pi
        K = self.K
        m = (min(CLAMP_LAYERS, K // 4) if layers is None else int(layers)) if right == "clamp" else 0
        if not 0 <= m < K:
            raise ValueError(f"layers={layers!r} is outside the admissible range 0 <= layers < K = {K}")
        ratio = CLAMP_RATIO if ratio is None else float(ratio)
        if not 0.0 < ratio < 1.0:
            raise ValueError(f"ratio={ratio!r} is outside the admissible range 0 < ratio < 1")
        self.layers, self.ratio = m, float(ratio)
        x, w, D = lobatto_nodes(p)
        self.x = x.copy()
        if edges is None:
            # K - m equal slots; at a clamp the last one is split geometrically into m + 1 elements
            # (sizes a(1 - r), a r (1 - r), ..., a r^m): the corner of the clamped section and the free
            # surface is singular, and on equal elements its error spreads over the whole cell
            # (measured: 400x larger at N = 64, tests/test_spectral_elements.py)
            a = span / (K - m)
            edges = a * np.arange(K - m + 1)
            if m:
                edges = np.concatenate([edges[:-1], span - a * ratio ** np.arange(1, m + 1), [span]])
        else:  # given element ends (a locally refined grid)
            edges = np.array(edges, dtype=float)
            if edges.shape != (K + 1,) or not (np.all(np.diff(edges) > 0) and edges[0] == 0.0
                                                and abs(edges[-1] - span) < 1e-14):
                raise ValueError(f"edges: K + 1 = {K + 1} increasing element ends from 0 to {span:.6g} are needed "
                                 f"(got {edges.shape[0] if edges.ndim == 1 else edges.shape} values)")
            self.layers = 0
        edges[0], edges[-1] = 0.0, span
        self.edges = edges
        h = np.diff(edges)
        self.h = h                                               # element sizes
        s = (edges[:-1, None] + h[:, None] * (x[None, :] + 1) / 2)
        s[:, 0], s[:, -1] = edges[:-1], edges[1:]
        self.s = s.ravel()
        self.weights = (w[None, :] * (h[:, None] / 2)).ravel()
        self.Dloc = D[None] * (2 / h)[:, None, None]             # d/ds on each element (K, p+1, p+1)
        node = np.arange(K)[:, None] * p + np.arange(p + 1)[None, :]  # global node of each point
        self.node = node
        nq = K * (p + 1)
        self.nq = nq
        # global node -> b / w unknown index (-1: not an unknown)
        if right == "none":
            # a whole period: node N (s = 2 pi) is node 0, every node carries both unknowns
            ib = iw = np.append(np.arange(N), 0)
            nb, w_nodes = N, slice(0, N)
        else:
            nb = N if right == "clamp" else N + 1
            ib = np.arange(N + 1)
            ib[nb:] = -1
            iw = np.arange(N + 1) - 1
            iw[0] = iw[N] = -1
            w_nodes = slice(1, N)
        self._unknown = {"b": ib[node], "w": iw[node]}
        first = np.full(N + 1, -1)
        first[node.ravel()[::-1]] = np.arange(nq)[::-1]       # first point of every node
        self.even_nodes = first[:nb]
        self.odd_nodes = first[w_nodes]
        I = np.eye(p + 1)
        self.Ie, self.De = self._global(I, "b"), self._global(self.Dloc, "b")
        self.Eo, self.Do = self._global(I, "w"), self._global(self.Dloc, "w")
        if right == "clamp":
            v = np.zeros(nq)
            d = np.zeros(nq)
            v[-1] = 1.0
            d[-(p + 1):] = self.Dloc[-1, :, -1]
            self.clamped = (v, d)
        else:
            self.clamped = None
        self._V = Lg.legvander(x, p)                            # one element: points x modes
        self._Vinv = np.linalg.inv(self._V)

    def __repr__(self):
        return f"ElementGrid(N={self.N}, p={self.p}, K={self.K}, right={self.right!r})"

    def split(self, flags, merge=None) -> np.ndarray:
        """Element ends of the grid with every flagged element halved (in s): the nested, locally
        refined grid (a field of this grid is exactly a field of the refined one).  ``merge``:
        indices i of elements merged with element i + 1 (the end between them removed)."""
        flags = np.asarray(flags, dtype=bool)
        mids = 0.5 * (self.edges[:-1] + self.edges[1:])[flags]
        keep = np.ones(self.K + 1, dtype=bool)
        if merge is not None and len(merge):
            merge = np.asarray(merge, dtype=np.int64)
            if np.any(flags[merge]) or np.any(flags[merge + 1]):
                raise ValueError("an element cannot be halved and merged at once")
            keep[merge + 1] = False
        return np.sort(np.concatenate([self.edges[keep], mids]))

    def mergeable(self, small) -> np.ndarray:
        """Indices i of disjoint pairs (i, i + 1) of equal-sized elements that are both ``small``
        (a boolean per element), chosen from the left: the pairs a coarsening may merge."""
        small = np.asarray(small, dtype=bool)
        out = []
        i = 0
        while i < self.K - 1:
            if small[i] and small[i + 1] and abs(self.h[i] - self.h[i + 1]) <= 1e-12 * self.h[i]:
                out.append(i)
                i += 2
            else:
                i += 1
        return np.array(out, dtype=np.int64)

    def element_centres(self) -> np.ndarray:
        """The centre of each quadrature point's own element (the side an element end belongs to
        when a discontinuous field, the pressure, is sampled element by element)."""
        return np.repeat(0.5 * (self.edges[:-1] + self.edges[1:]), self.p + 1)

    # ------------------------------------------------------------------ element structure
    def _global(self, Lmat, field):
        """Sparse (quadrature points x unknowns) operator of the element-local matrix ``Lmat``
        (points x element nodes) for the unknowns of ``field`` ("b" or "w")."""
        import scipy.sparse as sps

        K, p = self.K, self.p
        cols = np.broadcast_to(self._unknown[field][:, None, :], (K, p + 1, p + 1))
        rows = np.broadcast_to(np.arange(K * (p + 1)).reshape(K, p + 1)[:, :, None], cols.shape)
        vals = np.broadcast_to(Lmat, cols.shape)
        keep = cols >= 0
        n = int(np.max(self._unknown[field])) + 1
        return sps.csr_array((vals[keep], (rows[keep], cols[keep])), shape=(self.nq, n))

    def local(self, name: str, n_pressure: int | None = None):
        """(element matrices, unknown indices): the operator ``name`` ("Ie", "De", "Eo", "Do", "Pc")
        on each element, (K, p + 1, nloc) (a broadcast view where all elements share it), and the
        index of each element's local column among the field's unknowns, (K, nloc), -1 where the
        column is not an unknown (a fixed end value).
        "Pc" (the pressure modes) needs ``n_pressure``, the modes per element."""
        if name == "Pc":
            m = int(n_pressure)
            return (np.broadcast_to(self._V[:, :m], (self.K, self.p + 1, m)),
                    np.arange(self.K * m).reshape(self.K, m))
        field = "b" if name in ("Ie", "De") else "w"
        q = self.p + 1
        Lmat = np.broadcast_to(np.eye(q), (self.K, q, q)) if name in ("Ie", "Eo") else self.Dloc
        return Lmat, self._unknown[field]

    def pressure_count(self, p_cut: int) -> int:
        """Number of pressure modes: ``p + 1 - p_cut`` per element."""
        return self.K * (self.p + 1 - int(p_cut))

    def pressure_row_scale(self, Np: int) -> np.ndarray:
        r"""Weight of each pressure mode's constraint row relative to the global grids' convention
        (the weight of a mode that spans the interval): :math:`\int_e P_m^2\,\mathrm ds/\pi = h_e/(\pi(2m+1))`,
        so that a row reads pi times the mode's Legendre coefficient of J - 1 on its element (of
        :math:`\mathcal Z'(J - 1)/\overline{\mathcal Z'}` on a non-uniform map): every row on the
        same scale, whatever the element's size."""
        m = np.arange(Np // self.K)
        return (self.h[:, None] / (np.pi * (2 * m[None, :] + 1))).ravel()

    def pressure_values(self, Np: int):
        """Values at the quadrature points of the pressure modes (sparse, points x Np)."""
        import scipy.sparse as sps

        m = Np // self.K
        blocks = [self._V[:, :m]] * self.K
        return sps.csr_array(sps.block_diag(blocks))

    def pressure_coefficients(self, nodal, Np: int):
        """The pressure unknowns (axis 0) of values at the quadrature points (axis 0): the first
        ``Np / K`` Legendre coefficients of each element's interpolant."""
        c = self._element_series(nodal)
        m = Np // self.K
        return c[:, :m].reshape((self.K * m,) + c.shape[2:])

    # ------------------------------------------------------------------ values <-> series
    def full_even(self, rows, end=0.0):
        """b values at every quadrature point from those at the b unknowns (last axis); ``end`` is
        the value at a clamped end (1/2 for positions, 0 for rates)."""
        rows = np.asarray(rows, dtype=float)
        out = rows @ self.Ie.T
        if self.clamped is not None:
            out = out + float(end) * self.clamped[0]
        return out

    def full_odd(self, rows):
        """w values at every quadrature point from those at the w unknowns (last axis)."""
        return np.asarray(rows, dtype=float) @ self.Eo.T

    def _element_series(self, full):
        """(K, p + 1, ...) Legendre coefficients of each element of values at the points (axis 0)."""
        f = np.asarray(full, dtype=float)
        f = f.reshape((self.K, self.p + 1) + f.shape[1:])
        return np.einsum("mj,kj...->km...", self._Vinv, f)

    def series(self, full):
        """Element-major Legendre coefficients (axis 0) of values at the quadrature points (axis 0)."""
        c = self._element_series(full)
        return c.reshape((self.nq,) + c.shape[2:])

    nodal_series = series
    metric_series = series

    def even_series(self, vals, end=0.0):
        """Coefficients (axis 0) of the b interpolant of values at the b unknowns (axis 0)."""
        v = np.moveaxis(np.asarray(vals, float), 0, -1)
        return self.series(np.moveaxis(self.full_even(v, end), -1, 0))

    def odd_series(self, vals):
        v = np.moveaxis(np.asarray(vals, float), 0, -1)
        return self.series(np.moveaxis(self.full_odd(v), -1, 0))

    def _values(self, coefficients):
        c = np.asarray(coefficients, dtype=float)
        c = c.reshape((self.K, self.p + 1) + c.shape[1:])
        return np.einsum("jm,km...->kj...", self._V, c).reshape((self.nq,) + c.shape[2:])

    def even_values(self, coefficients):
        """Values at the b unknowns (axis 0) of a series (axis 0)."""
        return self._values(coefficients)[self.even_nodes]

    def odd_values(self, coefficients):
        return self._values(coefficients)[self.odd_nodes]

    def top_modes(self, ncoef: int) -> np.ndarray:
        """Mask of the coefficients of each element's two highest degrees (the axial tail, like the
        radial one: a top third of only p + 1 = 9 degrees holds degree 6, whose coefficient is
        100-1000x the error of the element's interpolant -- measured on the paper's domain)."""
        return (np.arange(ncoef) % (self.p + 1)) >= self.p - 1

    def locate(self, s, toward=None):
        """(element index, local coordinate x in [-1, 1]) of the points s.  A point on an element
        end belongs to the element on its right -- or, with ``toward`` (points of the same shape),
        to the element on the side of its ``toward`` point; "on" an end then means within 64 ulp
        of the span (a point mapped through the discrete map and back lands an ulp or two off; a shifted
        coordinate is no remedy: on a small element the shift can be below the float spacing)."""
        s = np.asarray(s, dtype=float)
        e = np.searchsorted(self.edges, s, side="right") - 1
        if toward is not None:
            k = np.clip(np.searchsorted(self.edges, s), 1, self.K)   # nearest end: k - 1 or k
            k = np.where(np.abs(self.edges[k - 1] - s) < np.abs(self.edges[k] - s), k - 1, k)
            on = np.abs(self.edges[k] - s) <= 64 * np.finfo(float).eps * self.span
            e = np.where(on, np.where(np.asarray(toward, dtype=float) < s, k - 1, k), e)
        e = np.clip(e, 0, self.K - 1)
        return e, 2 * (s - self.edges[e]) / self.h[e] - 1

    def evaluate(self, coefficients, s, derivative: int = 0, toward=None):
        r"""The piecewise series (coefficients along the *last* axis, element-major, broadcast
        against ``s``) or its ``derivative``-th s-derivative at ``s`` (an element end belongs to the
        element on its right, the last one to the last element; ``toward``: see :meth:`locate`)."""
        c = np.asarray(coefficients, dtype=float)
        c = c.reshape(c.shape[:-1] + (self.K, self.p + 1))
        if derivative:
            c = Lg.legder(c, int(derivative), axis=-1) * ((2 / self.h) ** int(derivative))[:, None]
            if c.shape[-1] == 0:
                c = np.zeros(c.shape[:-1] + (1,))
        e, x = self.locate(s, toward)
        B = np.broadcast_shapes(c.shape[:-2], e.shape)
        cb = np.broadcast_to(c, B + c.shape[-2:])
        ce = np.take_along_axis(cb, np.broadcast_to(e, B)[..., None, None], axis=-2)[..., 0, :]
        P = Lg.legvander(np.broadcast_to(x, B), c.shape[-1] - 1)
        return np.sum(ce * P, axis=-1)

    eval_even = evaluate
    eval_odd = evaluate

    # ------------------------------------------------------------------ the discrete map
    def map_Z(self, coefficients, s):
        r""":math:`\int_0^s` of the piecewise metric series (exact)."""
        c = np.asarray(coefficients, float).reshape(self.K, self.p + 1)
        ci = Lg.legint(c, lbnd=-1, axis=-1) * (self.h / 2)[:, None]
        start = np.concatenate([[0.0], np.cumsum(Lg.legval(1.0, ci.T))[:-1]])
        e, x = self.locate(s)
        P = Lg.legvander(x, self.p + 1)
        return start[e] + np.sum(ci[e] * P, axis=-1)

    def map_dZ(self, coefficients, s, derivative: int = 0):
        return self.evaluate(coefficients, s, derivative)

    def filter_factors(self, cutoff: float, strength: float = 36.0, order: int = 36):
        """No filter (factors 1): damping an element's top Legendre mode would break the continuity
        of the fields at the element ends; the elements are refined instead."""
        one = np.ones(self.nq)
        return one, one

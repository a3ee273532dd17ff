r"""Discretisation of the periodic half cell of the full axisymmetric model: radial basis, axial map.

Radial direction (:class:`RadialBasis`)
---------------------------------------
A smooth axisymmetric field is an even (``z``, ``p``) or odd (``r``) function of :math:`R`; an even
function of :math:`R` is a smooth function of :math:`t = R^2 \in [0, 1]` (the parity of the axis,
paper ``axis``, made explicit).  The unknowns are polynomials in ``t``:

* ``w = z - Z``: degree ``n - 1``, nodal at the ``n`` Gauss-Radau points of [0, 1] (``t = 1``, the
  surface, is a node; the axis is not);
* ``b = (r/R)^2 / 2``: degree ``n - 2``, nodal at ``n - 1`` Gauss-Radau points, so that
  :math:`q = r^2/2 = t\,b` vanishes on the axis: ``r`` is odd in ``R`` by construction;
* ``p``: degree ``n - 2``, nodal at the ``n - 1`` Gauss-Legendre points -- the
  :math:`P_N - P_{N-2}` pair in ``R``.

Integrals over the section use :math:`\int_0^1 f\,R\,\mathrm dR = \tfrac12\int_0^1 f\,\mathrm dt`
with Gauss-Legendre points in ``t``: no point lies on the axis, no :math:`1/R` is ever formed.

Axial direction (:class:`AxialMap`)
-----------------------------------
The computational coordinate :math:`s \in [0, \pi]` of a :class:`~capelastic.numerics.fourier.MirrorGrid`
is mapped to the reference coordinate :math:`Z = \mathcal Z(s)`, bead centre at ``s = 0`` and the
neck at ``s = pi``.  In the thread the axial stretch is :math:`\lambda \approx 1/h^2` (18 at
alpha = 50, about 100 at alpha = 500): uniform nodes in Z leave the thread and the junction
unresolved.  :meth:`AxialMap.from_shape` places the nodes so that they equidistribute, along the
slender profile :math:`h(z)` (bead at z = 0), the monitor

.. math:: \mathrm d\sigma = h^{-1/2}\sqrt{1 + h'^2}\,[1 + A\,P_\rho(z)]\,\mathrm dz ,

the current arclength weighted by the local length scale :math:`h^{-1/2}`, times a periodic
Lorentzian bump (the Poisson kernel :math:`P_\rho`, even about both mirror planes, analytic in a
strip of half-width ``w``) centred at the steepest point of the profile, with height ``A = 10`` and
width :math:`w = (h_{max} - h_{min})/\max|h'|`.  Slender kinematics (``r = R h(z)``,
:math:`\mathrm dZ = h^2\mathrm dz`) give :math:`Z(z) = \int_0^z h^2` and :math:`s = \pi\sigma(z)/
\sigma(L/2)`.  Measured at alpha = 50 (neo-Hookean, errors of r, Tbar, Kbar against a (14, 128)
solution): pure arclength at (12, 64) 2.5e-7; the weight :math:`h^{-1/2}` alone at (12, 96)
1.2e-10; with the bump at (10, 64) 8.4e-11.  Curvature monitors were worse (their complex zeros
lie near the real axis, so the map itself is nearly singular).  The map is a coordinate choice only:
every smooth monotone map converges to the same solution; it only decides how fast.

The map is stored as the Chebyshev series of :math:`\mathcal Z(s)` on :math:`[0, \pi]` (written to
result files, so a state read back is evaluated exactly as computed).
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import chebyshev as C

from ..numerics.fourier import MirrorGrid
from ..numerics.polynomials import MonotoneSeries, chebfun, gauss_legendre01, gauss_radau01, lagrange_matrices

__all__ = ["RadialBasis", "AxialMap", "UniformShape"]


class RadialBasis:
    r"""Polynomial spaces in :math:`t = R^2` and their evaluation at the quadrature points.

    Parameters
    ----------
    n : int
        Number of ``z`` nodes (``n >= 3``); ``b`` and ``p`` have ``n - 1``.

    Attributes
    ----------
    t_z, t_b, t_p : ndarray
        Nodes of ``z`` (Radau, ``n``), ``b`` (Radau, ``n - 1``) and ``p`` (Gauss, ``n - 1``).
    t_e, w_e : ndarray
        Elastic quadrature: ``n`` Gauss-Legendre points and weights on [0, 1].
    w_p : ndarray
        Gauss weights at ``t_p`` (the incompressibility constraint lives there).
    ops : dict
        ``ops[(field, where)] = (V, D)``: values and t-derivatives of ``field`` in {"b", "z", "p"}
        at ``where`` in {"e", "p", "s"} (elastic points, pressure points, surface ``t = 1``).
    """

    def __init__(self, n: int):
        n = int(n)
        if n < 3:
            raise ValueError(f"n={n!r} is outside the admissible range n >= 3 (radial nodes)")
        self.n = n
        self.t_z, _ = gauss_radau01(n)
        self.t_b, _ = gauss_radau01(n - 1)
        self.t_p, self.w_p = gauss_legendre01(n - 1)
        self.t_e, self.w_e = gauss_legendre01(n)
        self.nodes = {"b": self.t_b, "z": self.t_z, "p": self.t_p}
        where = {"e": self.t_e, "p": self.t_p, "s": np.array([1.0])}
        self.ops = {(f, k): lagrange_matrices(nodes, x) for f, nodes in self.nodes.items() for k, x in where.items()}

    def __repr__(self):
        return f"RadialBasis(n={self.n})"

    def size(self, field: str) -> int:
        return len(self.nodes[field])

    def at(self, field: str, t):
        """(V, D): values and t-derivatives of ``field``'s basis at the points ``t``."""
        return lagrange_matrices(self.nodes[field], t)


class UniformShape:
    """The unperturbed cylinder h = 1 as a shape (a uniform axial map)."""

    def __init__(self, period: float):
        self.L = float(period)

    def __call__(self, z):
        z = np.asarray(z, dtype=float)
        return np.ones_like(z), np.zeros_like(z), np.zeros_like(z)


def _cluster_bump(shape, A: float = 10.0):
    r"""The periodic Lorentzian bump of the monitor at the steepest point of ``shape`` (see the
    module docstring); None for a flat shape."""
    L = shape.L
    zz = np.linspace(0, L / 2, 8001)
    h, hp, _ = shape(zz)
    j = int(np.argmax(np.abs(hp)))
    if abs(hp[j]) < 1e-12:
        return None
    return periodic_bump(L, float(zz[j]), float((h.max() - h.min()) / abs(hp[j])), A)


def _cluster_bumps_full(shape, A: float = 10.0, floor: float = 0.5):
    r"""The monitor's bumps on a whole period with no mirror plane: one single (not mirrored)
    periodic Lorentzian at every steep flank of ``shape`` -- each local extremum of h' whose
    magnitude is at least ``floor`` times the largest (the two necks of every bead) -- each of the
    width of :func:`_cluster_bump` at its own slope; None for a flat shape.  On a
    mirror-symmetric shape with one bead these are the mirror pair of the half cell's bump."""
    L = shape.L
    zz = np.linspace(0, L, 16001)[:-1]
    h, hp, _ = shape(zz)
    big = float(np.max(np.abs(hp)))
    if big < 1e-12:
        return None
    prev, nxt = np.roll(hp, 1), np.roll(hp, -1)
    peaks = np.nonzero(((hp >= prev) & (hp > nxt) & (hp >= floor * big)) |
                       ((hp <= prev) & (hp < nxt) & (hp <= -floor * big)))[0]
    dh = float(h.max() - h.min())
    parts = [single_periodic_bump(L, float(zz[j]), dh / abs(hp[j]), A) for j in peaks]
    return lambda z: sum(p(z) for p in parts)


def single_periodic_bump(L: float, zj: float, w: float, A: float = 10.0):
    r""":math:`A\,P(\theta - \theta_j)(1-\rho)/(1+\rho)`: one periodic Lorentzian of height ~A and
    half-width w at z = zj (one half of :func:`periodic_bump`'s mirror pair)."""
    rho = np.exp(-2 * np.pi * w / L)
    thj = 2 * np.pi * zj / L
    return lambda z: A * (1 - rho**2) / (1 - 2 * rho * np.cos(2 * np.pi * z / L - thj) + rho**2) * (1 - rho) / (1 + rho)


def periodic_bump(L: float, zj: float, w: float, A: float = 10.0):
    r""":math:`A[P(\theta - \theta_j) + P(\theta + \theta_j)](1-\rho)/(1+\rho)`,
    :math:`P(\theta) = (1-\rho^2)/(1 - 2\rho\cos\theta + \rho^2)`, :math:`\theta = 2\pi z/L`,
    :math:`\rho = e^{-2\pi w/L}`: a bump of height ~A and half-width w at z = +-zj, even about
    both mirror planes."""
    rho = np.exp(-2 * np.pi * w / L)
    thj = 2 * np.pi * zj / L

    def P(th):
        return (1 - rho**2) / (1 - 2 * rho * np.cos(th) + rho**2)

    return lambda z: A * (P(2 * np.pi * z / L - thj) + P(2 * np.pi * z / L + thj)) * (1 - rho) / (1 + rho)


#: Height parameter of the monitor's bump at a clamped end (``AxialMap.from_shape(end_width=...)``);
#: on the end plane the bump and its mirror image coincide, so the bump's height there is 2 x 10.
END_BUMP = 10.0


class AxialMap:
    r"""The map :math:`Z = \mathcal Z(s)` of the half cell, :math:`\mathcal Z(0) = 0`,
    :math:`\mathcal Z(\pi) = L/2`, increasing (see the module docstring).

    Parameters
    ----------
    period : float
        L (reference = current period, units h0).
    coefficients : array_like
        Chebyshev coefficients of :math:`\mathcal Z` in :math:`x = 2s/\pi - 1`.

    Notes
    -----
    The discrete equations use the map through its nodal values :math:`\mathcal Z(s_k)` and the
    nodal metric :math:`\mathcal Z'(s_k) > 0`, normalised by :meth:`nodes` so that
    :math:`\sum_k w_k\mathcal Z'(s_k) = L/2` exactly (the discrete volume is then exact).
    """

    def __init__(self, period: float, coefficients, *, span: float = np.pi, slender_z=None):
        self.L = float(period)
        if span not in (np.pi, 2 * np.pi):
            raise ValueError(f"span={span!r}: an axial map covers s in [0, pi] (half cell) or [0, 2 pi] (a whole "
                             "period)")
        #: the interval [0, span] of s: pi (half cell, Z(pi) = L/2) or 2 pi (whole period, Z(2 pi) = L)
        self.span = float(span)
        self.series = MonotoneSeries(coefficients, 0.0, self.span)
        #: current positions z(s) of the nodes in slender kinematics (initial guess), if known
        self.slender_z = slender_z

    @property
    def coefficients(self) -> np.ndarray:
        return self.series.c

    def __repr__(self):
        return f"AxialMap(L={self.L:.10g}, degree={len(self.coefficients) - 1})"

    @classmethod
    def uniform(cls, period: float) -> "AxialMap":
        """:math:`Z = L s/(2\\pi)`."""
        L = float(period)
        return cls(L, [L / 4, L / 4], slender_z=lambda s: L * np.asarray(s, dtype=float) / (2 * np.pi))

    @classmethod
    def from_shape(cls, shape, *, cluster: bool = True, end_width: float | None = None) -> "AxialMap":
        r"""Equidistribute :math:`h^{-1/2}\sqrt{1+h'^2}\,[1 + \text{bump}]` along the slender ``shape``
        (a callable ``z -> (h, h', h'')`` with the bead at z = 0 and an attribute ``L``).

        The monitor and :math:`h^2` are Chebyshev series on [0, L/2] (degree doubled until the tail
        is below 1e-14), integrated exactly; :math:`\sigma(z) = \sigma_k` is solved by Newton.  Then
        :math:`Z(z) = \int_0^z h^2` scaled to L/2 at the neck, and :math:`\mathcal Z(s)` is itself
        a Chebyshev series in s (its end values corrected to be exact).

        A shape with ``full = True`` is a whole period with no mirror plane (a thread that need not
        be symmetric): the same construction on its current period [z0, z0 + L] (attribute
        ``z0``), a map of s in [0, 2 pi] (``span``), with a bump at every steep flank (both necks of
        every bead, :func:`_cluster_bumps_full`); where the shape has ``reference_Z(z)`` (a state's
        surface) the nodes' reference coordinates are read from it instead of slender kinematics.
        On a mirror-symmetric shape the map is mirror-symmetric (test).
        """
        full = bool(getattr(shape, "full", False))
        span = 2 * np.pi if full else np.pi
        if isinstance(shape, UniformShape):
            return cls.uniform(shape.L)
        L = float(shape.L)
        # the current interval of the computed reference interval: [0, L/2] on the half cell (the
        # bead plane stays at z = 0); on a whole period [z0, z0 + L], z0 the current position of
        # the material at Z = 0 (a thread with no mirror plane moves along the axis)
        za = float(getattr(shape, "z0", 0.0)) if full else 0.0
        ell = L if full else L / 2
        zb = za + ell
        if not cluster:
            bump = None
        else:
            bump = _cluster_bumps_full(shape) if full else _cluster_bump(shape)
        if end_width is not None:  # nodes gathered at the end Z = L/2 too (a clamped end's layer)
            end = periodic_bump(L, zb, float(end_width), END_BUMP)
            bump = end if bump is None else (lambda z, b1=bump, b2=end: b1(z) + b2(z))

        def f(z):
            h, hp, _ = shape(z)
            mon = np.sqrt(1 + hp * hp) / np.sqrt(h)
            if bump is not None:
                mon = mon * (1 + bump(z))
            return np.stack([mon, h * h])

        (cm, ch), _ = chebfun(f, za, zb)
        Sig = MonotoneSeries(C.chebint(cm, lbnd=-1) * (ell / 2), za, zb)   # sigma(z)
        Zr = MonotoneSeries(C.chebint(ch, lbnd=-1) * (ell / 2), za, zb)    # int_za^z h^2
        sig_half = float(Sig(zb))
        scale = ell / float(Zr(zb))  # 1 + (volume error of the slender profile)

        def z_of_s(s):
            return Sig.inverse(sig_half * np.clip(np.asarray(s, dtype=float), 0, span) / span)

        # the reference coordinate of the surface material at current z: exact where the shape
        # knows it (a state's surface on a whole period), else slender kinematics dZ = h^2 dz.  On
        # a whole period the material sections shear as a bead moves along the axis (measured:
        # the surface's Z(z) 1.0 off int h^2 dz at alpha = 50, L = 16.8), and slender kinematics
        # put the neck's nodes where the neck is not
        exact = getattr(shape, "reference_Z", None) if full else None
        Zof = exact if exact is not None else (lambda z: scale * Zr(z))
        (cz,), _ = chebfun(lambda s: np.atleast_2d(Zof(z_of_s(s))), 0.0, span)
        # chop the tail below rounding (cheaper evaluation; the values change by < 1e-16 L)
        big = np.nonzero(np.abs(cz) > 1e-17 * np.max(np.abs(cz)))[0]
        cz = cz[: max(int(big[-1]) + 1, 2)].copy()
        # exact end values (mirror planes, or the period): remove the end errors (~1e-14)
        # linearly, Z = c0 T0 + c1 T1 + ...
        e0 = C.chebval(-1.0, cz)
        e1 = C.chebval(1.0, cz) - ell
        cz[0] -= (e0 + e1) / 2
        cz[1] -= (e1 - e0) / 2
        return cls(L, cz, span=span, slender_z=z_of_s)

    # ------------------------------------------------------------------ evaluation
    def Z(self, s):
        """Reference coordinate of the computational coordinate s in [0, span]."""
        return self.series(s)

    def dZ(self, s):
        """Metric :math:`\\mathcal Z'(s)`."""
        return self.series.derivative(s)

    def s_of_Z(self, Z):
        """Inverse map on 0 <= Z <= L span / (2 pi) (the half cell, or the whole period)."""
        return self.series.inverse(np.clip(np.asarray(Z, dtype=float), 0.0, self.L * self.span / (2 * np.pi)))

    def nodes(self, grid: MirrorGrid):
        r"""(:math:`\mathcal Z(s_k)`, normalised :math:`\mathcal Z'(s_k)`, normalisation factor).

        Raises ValueError if the metric is not positive at every node (a map that folds)."""
        Zk = np.asarray(self.Z(grid.s), dtype=float)
        dZ = np.asarray(self.dZ(grid.s), dtype=float)
        if not (np.all(dZ > 0) and np.all(np.isfinite(dZ))):
            raise ValueError(f"axial map: Z'(s) must be positive at the nodes (min {np.min(dZ):.3g})")
        # the grid covers half a period (mirror planes at its ends) or, span 2 pi, a whole one
        norm = (self.L * grid.span / (2 * np.pi)) / float(np.dot(grid.weights, dZ))
        return Zk, dZ * norm, norm

    def resolution(self, shape, grid: MirrorGrid) -> float:
        r"""How well ``grid`` resolves the slender ``shape`` in this map: the largest cosine
        coefficient of :math:`h(z(s_k))` in the top third of the modes relative to the largest one
        (an a-priori indicator, used to choose N)."""
        h, _, _ = shape(self.slender_z(grid.s))
        a = np.abs(grid.cos_coefficients(h))
        return float(np.max(a[2 * len(a) // 3:]) / np.max(a))

r"""The discrete periodic half cell of the full axisymmetric model: energy, residual, Jacobian, mass.

Continuous problem
------------------
Energy per :math:`2\pi` and unit :math:`\mu h_0^3` of the half cell :math:`0 \le Z \le L/2` (paper
``eq:energy`` without the slender approximation):

.. math::
    \Pi[r, z, p] = \int_0^{L/2}\!\!\int_0^1 [W(\mathbf F) - p(J - 1)]\,R\,\mathrm dR\,\mathrm dZ
                 + \alpha\gamma\int_0^{L/2} r\sqrt{r_Z^2 + z_Z^2}\,\Big|_{R=1}\mathrm dZ .

Its stationarity gives the static ``equ1`` (:math:`\mathrm{Div}(\mathbf P - p\,\mathrm{cof}\,\mathbf F) = 0`),
``incompr`` (:math:`J = 1`) and the traction condition ``stress_bc`` on R = 1 as the natural boundary
condition of the surface term (no boundary rows).  The material enters only through the compiled
constitutive kernel of :meth:`capelastic.AxisymmetricModel.constitutive` (``W``, :math:`P = \partial W/\partial F`,
:math:`\partial P/\partial F`, derived by sympy from ``W(I1, I2)``).

Unknowns (:mod:`capelastic.models.axisymmetric_grid`): :math:`b = (r/R)^2/2` (cosine series in s),
:math:`w = z - Z` (sine series: :math:`z(R, 0) = 0`, :math:`z(R, L/2) = L/2`, :math:`r_Z = 0` on both
mirror planes by construction) and :math:`p`, a cosine series truncated at ``N - p_cut``
(``p_cut = 2``: :math:`P_N - P_{N-2}` in s as in R; without the truncation a near-null
high-frequency pressure mode appeared at some N -- measured at N = 48, alpha = 50: smallest
singular value 20x below its neighbours, T-spread 1e-4 instead of 1e-7).

Why :math:`q = r^2/2 = t b`: the constraint is then *bilinear*,
:math:`J = 2(q_t z_s - q_s z_t)/\mathcal Z'(s)`, a polynomial of degree ``2n - 3`` in t, imposed at
the Gauss(n-1) points (exactly) and weakly in s.  The constant pressure mode gives, through the
skew-symmetry of the discrete s-derivative, *exactly* :math:`\int_0^\pi 2 q z_s|_{t=1}\,\mathrm ds = L/2`:
the volume per period is L to rounding, for any map.

Discrete energy (Galerkin with numerical integration)
-----------------------------------------------------
.. math::
    \Pi_h = \sum_k \omega_k\mathcal Z'_k\Big[\sum_e \tfrac{w_e}{2} W(\mathbf F_{ek})
            - \sum_g \tfrac{w_g}{2} p_{gk}(J_{gk} - 1)\Big]
            + \alpha\gamma\sum_k \omega_k\sqrt{q_s^2 + 2 q z_s^2}\,\Big|_{t=1,\,s_k}.

The residual is its exact gradient, the Jacobian its exact Hessian (a symmetric saddle-point
matrix; the pressure rows are divided by their weights so that they read ``J - 1``).  Both are
assembled from linear operators onto five primitives at the quadrature points,
:math:`(b, b_t, b_s, z_t, z_s)`, and the pointwise kinematics

.. math:: r_R = \frac{2 q_t}{a},\quad r_Z = \frac{\sqrt t\,b_s}{a\mathcal Z'},\quad z_R = 2\sqrt t\,z_t,\quad
          z_Z = \frac{z_s}{\mathcal Z'},\quad \frac rR = a = \sqrt{2b},

with their first and second derivatives (:func:`kinematics`).

For the dynamics
----------------
:meth:`AxisymmetricCell.residual` is the force vector (elastic + pressure + capillary);
:meth:`AxisymmetricCell.mass_matrix` the kinetic-energy metric :math:`\int(\delta r^2 + \delta z^2)R\,\mathrm dR\,\mathrm dZ`
in the same unknowns.  The formulation is Lagrangian: the free surface is material and ``kin_bc``
holds identically.
"""

from __future__ import annotations

import numpy as np

from ..numerics.fourier import MirrorGrid, PeriodicGrid
from .axisymmetric_grid import AxialMap, RadialBasis

__all__ = ["AxisymmetricCell", "axial_basis", "kinematics", "jacobian_det", "surface_density", "surface_coefficient"]

#: (ends, basis) -> the axial grid class's name, for every admissible pair
_GRIDS = {("mirror", "fourier"): "MirrorGrid", ("none", "fourier"): "PeriodicGrid",
          ("mirror", "lobatto"): "LobattoGrid", ("clamp", "lobatto"): "LobattoGrid",
          ("mirror", "elements"): "ElementGrid", ("clamp", "elements"): "ElementGrid",
          ("none", "elements"): "ElementGrid"}


def axial_basis(ends: str, basis: str | None = None) -> str:
    """The axial basis of a cell with these ``ends`` ("mirror", "clamp" or "none"): ``basis``, or
    by default Lobatto for a clamped end and Fourier otherwise.  A ValueError names a pair that no
    grid carries (the Fourier basis cannot hold a clamp, the Lobatto one has no full period)."""
    if ends not in ("mirror", "clamp", "none"):
        raise ValueError(f"ends={ends!r}: the end Z = L/2 of the cell is 'mirror' or 'clamp' (or 'none': the whole "
                         "period, no mirror plane)")
    basis = basis or ("lobatto" if ends == "clamp" else "fourier")
    if (ends, basis) not in _GRIDS:
        raise ValueError(f"basis={basis!r} with ends={ends!r}: the axial basis is 'fourier' (mirror ends or the whole "
                         "period), 'lobatto' (mirror or clamped end) or 'elements' (any ends)")
    return basis

PRIMS = ("b", "bt", "bs", "zt", "zs")

#: axial operators that select nodal values (one 1 per column): their blocks are scatters
SELECTIONS = ("Ie", "Eo")


def kinematics(b, bt, bs, zt, zs, t, Zp, order: int = 2):
    r"""Deformation gradient :math:`(r_R, r_Z, z_R, z_Z, r/R)` and its derivatives with respect to
    the primitives ``(b, bt, bs, zt, zs)``.

    Parameters
    ----------
    b, bt, bs, zt, zs : ndarray (same shape)
    t, Zp : ndarray, broadcastable
        :math:`t = R^2` and the map metric :math:`\mathcal Z'(s)` at the points.
    order : int
        0: F only; 1: and dF (5, 5, ...); 2: and d2F, a dict ``{(i, u, v): array}`` of the nonzero
        second derivatives (u <= v).

    Raises
    ------
    FloatingPointError
        If ``b <= 0`` somewhere (the hoop stretch :math:`\sqrt{2b}` is not real).
    """
    if np.any(np.real(b) <= 0):  # np.real: complex-step derivatives pass complex primitives
        raise FloatingPointError("hoop stretch r/R = sqrt(2b) not real: b <= 0 at some point")
    a = np.sqrt(2 * b)
    ia = 1.0 / a
    sq = np.sqrt(t)
    iZ = 1.0 / Zp
    qt = b + t * bt
    shape = np.broadcast(b, t, Zp).shape
    dt_ = np.result_type(b, bt, bs, zt, zs, t, Zp)
    F = np.empty((5,) + shape, dtype=dt_)
    F[0] = 2 * qt * ia
    F[1] = sq * bs * ia * iZ
    F[2] = 2 * sq * zt
    F[3] = zs * iZ
    F[4] = a
    if order == 0:
        return F
    ia3 = ia**3
    dF = np.zeros((5, 5) + shape, dtype=dt_)
    dF[0, 0] = 2 * ia - 2 * qt * ia3
    dF[0, 1] = 2 * t * ia
    dF[1, 0] = -sq * bs * ia3 * iZ
    dF[1, 2] = sq * ia * iZ
    dF[2, 3] = 2 * sq
    dF[3, 4] = iZ
    dF[4, 0] = ia
    if order == 1:
        return F, dF
    ia5 = ia3 * ia * ia
    d2F = {
        (0, 0, 0): -4 * ia3 + 6 * qt * ia5,
        (0, 0, 1): -2 * t * ia3,
        (1, 0, 0): 3 * sq * bs * ia5 * iZ,
        (1, 0, 2): -sq * ia3 * iZ,
        (4, 0, 0): -ia3,
    }
    return F, dF, d2F


def jacobian_value(b, bt, bs, zt, zs, t, Zp):
    r""":math:`J = 2(q_t z_s - t\,b_s z_t)/\mathcal Z'`, :math:`q_t = b + t\,b_t` (alone: the
    constraint rows need no derivatives)."""
    return 2 * ((b + t * bt) * zs - t * bs * zt) * (1.0 / Zp)


def jacobian_det(b, bt, bs, zt, zs, t, Zp):
    r""":math:`J` (:func:`jacobian_value`) and its first derivatives (5, ...)."""
    iZ = 1.0 / Zp
    qt = b + t * bt
    J = jacobian_value(b, bt, bs, zt, zs, t, Zp)
    dJ = np.stack(np.broadcast_arrays(2 * zs * iZ, 2 * t * zs * iZ, -2 * t * zt * iZ, -2 * t * bs * iZ, 2 * qt * iZ))
    return J, dJ


def surface_density(b, bs, zs, coef):
    r"""Surface energy per ds at t = 1, :math:`c\sqrt{b_s^2 + 2 b z_s^2}` (:math:`= c\,r\,|\partial_s\mathbf x|`),
    its gradient and Hessian with respect to (b, bs, zs)."""
    S = np.sqrt(bs * bs + 2 * b * zs * zs)
    g = np.stack([zs * zs, bs, 2 * b * zs])
    phi = coef * S
    grad = coef * g / S
    H = -coef * g[:, None] * g[None, :] / S**3
    H[0, 2] += 2 * coef * zs / S
    H[2, 0] += 2 * coef * zs / S
    H[1, 1] += coef / S
    H[2, 2] += 2 * coef * b / S
    return phi, grad, H


def surface_coefficient(model) -> float:
    r"""The capillary coefficient :math:`\alpha\gamma` of the full model (units :math:`\mu h_0`).

    The full model needs a surface energy per unit current area that is a constant (a
    :class:`capelastic.SurfaceEnergy` of any ``gamma``) and no terms beyond surface + elastic:
    a ValueError names what is not supported."""
    import sympy as sp

    from ..energies import ElasticEnergy, SurfaceEnergy

    terms = model.energy.terms
    extra = [type(t).__name__ for t in terms if not isinstance(t, (SurfaceEnergy, ElasticEnergy))]
    if extra:
        raise ValueError(f"the full axisymmetric equilibrium supports SurfaceEnergy + ElasticEnergy; "
                         f"the energy also has {extra}")
    surf = model.energy.surface
    g = sp.sympify(surf.area_density(**{k: sp.Float(v) for k, v in surf.parameters.items()}))
    if g.free_symbols or not g.is_number:
        raise ValueError(f"{type(surf).__name__}: the full axisymmetric model needs a constant surface energy per "
                         f"unit area, got {g}")
    return float(model.alpha) * float(g)


class AxisymmetricCell:
    r"""The discrete half cell of period L (see the module docstring).

    Parameters
    ----------
    model : AxisymmetricModel
        Material, energy and alpha (finite); the constitutive kernel is the model's.
    amap : AxialMap
        Axial map (period ``amap.L``).
    n : int
        Radial nodes (``z`` has n, ``b`` and ``p`` have n - 1).
    N : int
        Axial nodes 0..N of the :class:`~capelastic.numerics.fourier.MirrorGrid` (or degree of
        the :class:`~capelastic.numerics.lobatto.LobattoGrid`).
    p_cut : int
        Top axial modes without a pressure partner (2 on the target grid; 0 on coarse levels,
        where the pressure is only a starting value).
    ends : {"mirror", "clamp", "none"}
        The end s = pi (Z = L/2): a mirror plane, or the paper's clamped end (``1Dbasic``: r = R,
        z = Z there); the end s = 0 is then a mirror plane.  "none": the whole period
        0 <= Z < L on the full-period Fourier grid (:class:`~capelastic.numerics.fourier.PeriodicGrid`)
        or on periodic spectral elements (``basis="elements"``), no symmetry assumed.
    basis : {"fourier", "lobatto", "elements"}
        Axial basis: the mirror-folded Fourier grid (both ends mirror planes; the default for
        periodic threads), the Legendre-Gauss-Lobatto grid (a mirror or a clamped end; the default
        for "clamp"), or spectral elements (:class:`~capelastic.numerics.spectral_elements.ElementGrid`,
        any of the three ends: a local basis, sparse matrices, for long domains).
    edges : array_like, optional
        Element ends in s of a locally refined element grid (``basis="elements"``; K + 1 values
        with N = 8 K).
    tilt : array_like, optional
        A map of the (R, Z) plane instead of Z alone: nodal values, of the shape of ``w``, of
        :math:`\delta(t, s)` in :math:`Z = \mathcal Z(s) + \delta(t, s)`, zero on the surface row
        (t = 1), in the space of ``w`` (so the s-lines of the grid may follow a front that crosses
        the radius obliquely).  ``w`` is then :math:`z - \mathcal Z - \delta`, and the metric
        :math:`Z_s` and the slope :math:`\tau = Z_t / Z_s` vary per point (the attributes
        ``metric`` and ``tau``, per point set).  Statics only: the field evaluations off the
        surface, transfers from a tilted cell and the dynamics assume an untilted map and refuse
        a tilted cell (``benchmarks/bench_tilted_map.py`` measures what a tilt gains).

    Notes
    -----
    Unknown vector ``x = [b.ravel(), w.ravel(), p.ravel()]``, ``b`` of shape (n-1, len(even_nodes))
    (radial node, s node of the grid's b unknowns: all N + 1 nodes on the Fourier grid, all but the
    clamped one on a clamped Lobatto grid), ``w`` (n, len(odd_nodes)) (Fourier: s nodes 1..N;
    Lobatto: 1..N-1), ``p`` (n-1, number of nodes - p_cut) (radial node, axial pressure mode:
    cosines or Legendre polynomials).
    """

    def __init__(self, model, amap: AxialMap, n: int, N: int, p_cut: int = 2, ends: str = "mirror",
                 basis: str | None = None, edges=None, tilt=None):
        import math

        from ..numerics.lobatto import LobattoGrid
        from ..numerics.spectral_elements import ElementGrid

        if not math.isfinite(model.alpha):
            raise ValueError(f"alpha={model.alpha!r}: the full equilibrium needs a finite alpha (an elastic solid)")
        self.model = model
        self.coef = surface_coefficient(model)
        self.alpha = float(model.alpha)
        self.map = amap
        self.L = amap.L
        basis = axial_basis(ends, basis)
        if edges is not None and basis != "elements":
            raise ValueError(f"edges are the element ends of basis='elements', not of basis={basis!r}")
        grids = {"lobatto": lambda: LobattoGrid(N, right=ends),
                 "elements": lambda: ElementGrid(N, right=ends, edges=edges),
                 "fourier": lambda: PeriodicGrid(N) if ends == "none" else MirrorGrid(N)}
        self.grid = g = grids[basis]()
        if getattr(amap, "span", np.pi) > g.span:
            raise ValueError(f"the axial map covers s in [0, {amap.span:.6g}], more than the grid's [0, {g.span:.6g}]: a "
                             "whole period's map on a half cell")
        #: local axial basis: sparse operators and matrices (assembled element by element)
        self.sparse = bool(getattr(g, "sparse", False))
        self.ends, self.basis = ends, basis
        #: the reference coordinate at the end of the computed interval (L/2, or L for ends="none")
        self.Z_end = amap.L * g.span / (2 * np.pi)
        self.radial = rb = RadialBasis(n)
        self.p_cut = int(p_cut)
        self.Np = g.pressure_count(self.p_cut) if self.sparse else len(g.s) - self.p_cut
        if self.Np < 1:
            raise ValueError(f"p_cut={p_cut!r} leaves no pressure modes at N={g.N}")
        self.Cp = g.pressure_values(self.Np)  # nodal values of the pressure modes
        self.shapes = {"b": (rb.size("b"), len(g.even_nodes)), "w": (rb.size("z"), len(g.odd_nodes)),
                       "p": (rb.size("p"), self.Np)}
        self.sizes = {k: v[0] * v[1] for k, v in self.shapes.items()}
        self.offsets = {}
        o = 0
        for k in ("b", "w", "p"):
            self.offsets[k] = o
            o += self.sizes[k]
        self.n_dof = o
        self.S = {"Ie": g.Ie, "De": g.De, "Eo": g.Eo, "Do": g.Do, "Pc": self.Cp}
        self._scatter_cache: dict = {}
        # primitive -> (field, radial op kind, s-op)
        self.prim_ops = {"b": ("b", 0, "Ie"), "bt": ("b", 1, "Ie"), "bs": ("b", 0, "De"),
                         "zt": ("w", 1, "Eo"), "zs": ("w", 0, "Do")}
        self.t_pts = {"e": rb.t_e, "p": rb.t_p, "s": np.array([1.0])}
        _, self.dZk, self.map_normalisation = amap.nodes(g)
        # The discrete map: the interpolant (cosine, Fourier or Legendre series) of the nodal metric
        # (its integral is Z_end at the end exactly, by the normalisation) and its integral.
        # Off-node evaluations (sections, transfers, plots) use it rather than the exact series, whose derivative at the mirror planes loses ~n^2 eps
        # (measured: 1e-9 in K at the neck plane at alpha = 100)
        self.dZ_series = g.metric_series(self.dZk)
        self.Zk = self.Z_of_s(g.s)
        # the clamped end (ends="clamp"): b = 1/2 there is no unknown; its share of the primitives
        # b and b_s is a constant, added like the map's share Z'(s) of z_s
        self._fixed = {}
        if g.clamped is not None:
            self._fixed = {"b": 0.5 * g.clamped[0], "bs": 0.5 * g.clamped[1]}
        self._set_tilt(tilt)
        ws = g.weights[None, :]
        self.weights = {"e": (rb.w_e / 2)[:, None] * ws * self.metric["e"],
                        "p": (rb.w_p / 2)[:, None] * ws * self.metric["p"], "s": ws}
        self.Ap = rb.ops[("p", "p")][0]
        # positive row weights of the constraint (the volume weight of each radial pressure
        # function, the same for every axial mode): the rows then read ~ (a mode of) J - 1
        self.p_row_weight = np.tile((self.Ap.T @ self.weights["p"]).sum(axis=1, keepdims=True) / g.span, (1, self.Np))
        if self.sparse:  # element-local modes: a row per mode reads its coefficient of J - 1
            self.p_row_weight = self.p_row_weight * g.pressure_row_scale(self.Np)[None, :]
        self._patterns = {}
        self._lumped = None

    def __repr__(self):
        return (f"AxisymmetricCell(L={self.L:.10g}, alpha={self.alpha:g}, n={self.radial.n}, N={self.grid.N}, "
                f"p_cut={self.p_cut}, ends={self.ends!r}, basis={self.basis!r})")

    def _set_tilt(self, tilt):
        r"""The metric :math:`Z_s` and slope :math:`\tau = Z_t/Z_s` of the map at the point sets
        (``self.metric``, ``self.tau``; per axial point, and tau None, without a tilt), and the
        tilt's share of the primitives ``zt`` and ``zs``."""
        self.tilt = None
        self.metric = {k: self.dZk for k in ("e", "p", "s")}
        self.tau = {k: None for k in ("e", "p", "s")}
        self._tilt_prims = {}
        if tilt is None:
            return
        if self.sparse:
            raise ValueError("tilt: the global axial bases only (fourier, lobatto), not basis='elements'")
        d = np.array(tilt, dtype=float)
        if d.shape != self.shapes["w"] or not np.all(np.isfinite(d)):
            raise ValueError(f"tilt: finite nodal values of shape {self.shapes['w']} (those of w), got shape {d.shape}")
        if np.max(np.abs(d[-1])) > 1e-12 * self.L:
            raise ValueError(f"tilt: the surface row (t = 1) must be zero, it reaches {np.max(np.abs(d[-1])):.3g}")
        d[-1] = 0.0
        for k in ("e", "p", "s"):
            dt_ = self._rad("w", k, 1) @ d @ self.S["Eo"].T
            ds_ = self._rad("w", k, 0) @ d @ self.S["Do"].T
            Zs = self.dZk + ds_
            if not np.all(Zs > 0):
                raise ValueError(f"tilt: the map folds (Z_s = {np.min(Zs):.3g} <= 0 at some point): a smaller tilt or "
                                 "more axial nodes")
            self.metric[k], self.tau[k] = Zs, dt_ / Zs
            self._tilt_prims[k] = {"zt": dt_, "zs": ds_}
        self.tilt = d

    def kinematics_at(self, u: dict, where: str, order: int = 2):
        r""":func:`kinematics` at the point set ``where`` for the primitives ``u``, through the
        map's metric; with a tilt, the t-derivatives at fixed Z are :math:`b_t - \tau b_s` and
        :math:`z_t - \tau z_s`, and the derivatives are returned with respect to the primitives
        themselves (the chain rule of that linear change)."""
        t = self.t_pts[where][:, None]
        tau = self.tau[where]
        if tau is None:
            return kinematics(u["b"], u["bt"], u["bs"], u["zt"], u["zs"], t, self.metric[where], order=order)
        kin = kinematics(u["b"], u["bt"] - tau * u["bs"], u["bs"], u["zt"] - tau * u["zs"], u["zs"], t,
                         self.metric[where], order=order)
        if order == 0:
            return kin
        F, dF = kin[0], kin[1].copy()
        dF[:, 2] -= tau * dF[:, 1]
        dF[:, 4] -= tau * dF[:, 3]
        if order == 1:
            return F, dF
        d2F = dict(kin[2])
        d2F[(0, 0, 2)] = -tau * d2F[(0, 0, 1)]  # the one second derivative that involves b_t
        return F, dF, d2F

    # ------------------------------------------------------------------ the discrete map
    def Z_of_s(self, s):
        r"""Reference coordinate of the discrete map, the integral of the metric's interpolant
        (Fourier: :math:`a_0 s + \sum_m a_m\sin(ms)/m`)."""
        return self.grid.map_Z(self.dZ_series, s)

    def dZ_of_s(self, s, derivative: int = 0):
        """Metric of the discrete map (the interpolant of the nodal metric), or its derivatives."""
        return self.grid.map_dZ(self.dZ_series, s, derivative)

    def s_of_Z(self, Z, tol: float = 1e-15):
        """Inverse of the discrete map on the computed interval 0 <= Z <= Z_end (Newton from the
        nodal interpolant), stopped at ``tol`` or when the correction stops decreasing: the
        rounding floor of the series, which a tolerance of 1e-15 on s often lies below (measured:
        without that stop most calls ran all 50 iterations, a twelfth of a full-dynamics run)."""
        Z = np.clip(np.asarray(Z, dtype=float), 0.0, self.Z_end)
        s = np.interp(Z, *self.node_table(self.Zk))
        last = np.inf
        for _ in range(50):
            ds = (self.Z_of_s(s) - Z) / self.dZ_of_s(s)
            s = np.clip(s - ds, 0.0, self.grid.span)
            big = float(np.max(np.abs(ds), initial=0.0))
            if big < tol or big > 0.5 * last:
                break
            last = big
        return s

    def node_table(self, values_at_nodes, end_value=None):
        """(values, s) at the nodes and at the end s = span, the table of a monotone interpolation
        in s.  The Fourier grids have no node at their end; the value there is ``end_value``
        (default ``Z_end``: the reference coordinate, and z on a mirror plane)."""
        g = self.grid
        if g.s[-1] < g.span:  # the Fourier grids have no node at their end
            end = self.Z_end if end_value is None else end_value
            return np.append(values_at_nodes, end), np.append(g.s, g.span)
        return np.asarray(values_at_nodes, dtype=float), g.s

    def at_unknowns(self, values, field: str):
        """Quadrature-point weights (last axis) gathered at the s nodes of the unknowns of ``field``
        ("b" or "w"): the node's value on the global grids (a point per node), the sum over the
        points that share the node on the spectral elements (an element end belongs to two)."""
        g = self.grid
        if self.sparse:
            return np.asarray(values) @ (g.Ie if field == "b" else g.Eo)
        return np.asarray(values)[..., g.even_nodes if field == "b" else g.odd_nodes]

    # ------------------------------------------------------------------ packing
    def unpack(self, x) -> dict:
        return {k: x[self.offsets[k]: self.offsets[k] + self.sizes[k]].reshape(self.shapes[k]) for k in ("b", "w", "p")}

    def pack(self, b, w, p) -> np.ndarray:
        return np.concatenate([np.asarray(b, float).ravel(), np.asarray(w, float).ravel(), np.asarray(p, float).ravel()])

    def field_slices(self) -> dict:
        return {k: slice(self.offsets[k], self.offsets[k] + self.sizes[k]) for k in ("b", "w", "p")}

    # ------------------------------------------------------------------ primitives
    def _rad(self, field: str, where: str, kind: int):
        return self.radial.ops[("z" if field == "w" else field, where)][kind]

    def primitives(self, fields: dict, where: str) -> dict:
        """Primitive values (b, bt, bs, zt, zs) at the point set ``where`` ('e', 'p', 's')."""
        out = self.primitive_rates(fields, where)
        out["zs"] = out["zs"] + self.dZk
        for k, v in self._tilt_prims.get(where, {}).items():  # the tilt's share of z - Z
            out[k] = out[k] + v
        for k, v in self._fixed.items():  # the clamped end's b = 1/2 (constant in t)
            out[k] = out[k] + v
        return out

    # ------------------------------------------------------------------ local terms
    def _local(self, x, order: int):
        """Energy (order 0), or gradients (1) and Hessians (2) with respect to the primitives."""
        fl = self.unpack(x)
        res = {}
        # elastic
        u = self.primitives(fl, "e")
        kin = self.kinematics_at(u, "e", order)
        F = kin if order == 0 else kin[0]
        shp = F.shape[1:]
        cw = self.weights["e"]
        if order == 0:
            _, _, W = self.model.constitutive(F.reshape(5, -1), energy=True)
            res["E_el"] = float(np.sum(cw * W.reshape(shp)))
        else:
            P, dP = self.model.constitutive(F.reshape(5, -1))
            P = P.reshape((5,) + shp)
            dP = dP.reshape((5, 5) + shp)
            dF = kin[1]
            g = np.einsum("f...,fu...->u...", P, dF)
            res["e"] = {"g": {v: cw * g[i] for i, v in enumerate(PRIMS)}}
            if order >= 2:
                H = np.einsum("fu...,fg...,gv...->uv...", dF, dP, dF)
                for (i, uu, vv), val in kin[2].items():
                    H[uu, vv] += P[i] * val
                    if uu != vv:
                        H[vv, uu] += P[i] * val
                res["e"]["H"] = {(PRIMS[i], PRIMS[j]): cw * H[i, j] for i in range(5) for j in range(5)
                                 if np.any(H[i, j])}
        # pressure (Gauss points)
        up = self.primitives(fl, "p")
        tp = self.t_pts["p"][:, None]
        J, dJ = jacobian_det(up["b"], up["bt"], up["bs"], up["zt"], up["zs"], tp, self.metric["p"])
        cp = self.weights["p"]
        p = self.Ap @ fl["p"] @ self.Cp.T
        res["J"] = J
        if order == 0:
            res["E_p"] = float(-np.sum(cp * p * (J - 1)))
        else:
            gp = {v: -cp * p * dJ[i] for i, v in enumerate(PRIMS)}
            res["p"] = {"g": gp, "gp_raw": self._constraint_of(J)}
            if order >= 2:
                iZ = 1.0 / self.metric["p"]
                Hp = {("b", "zs"): -cp * p * 2 * iZ, ("bt", "zs"): -cp * p * 2 * tp * iZ,
                      ("bs", "zt"): cp * p * 2 * tp * iZ}
                for (k1, k2) in list(Hp):
                    Hp[(k2, k1)] = Hp[(k1, k2)]
                res["p"]["H"] = Hp
                res["p"]["Hup"] = {v: -cp * dJ[i] for i, v in enumerate(PRIMS)}
        # surface (t = 1)
        us = self.primitives(fl, "s")
        phi, gs, Hs = surface_density(us["b"], us["bs"], us["zs"], self.coef)
        sw = self.weights["s"]
        if order == 0:
            res["E_s"] = float(np.sum(sw * phi))
        else:
            sp_ = ("b", "bs", "zs")
            res["s"] = {"g": {v: sw * gs[i] for i, v in enumerate(sp_)}}
            if order >= 2:
                res["s"]["H"] = {(sp_[i], sp_[j]): sw * Hs[i, j] for i in range(3) for j in range(3)}
        return res

    # ------------------------------------------------------------------ energy, residual, Jacobian
    def energy(self, x) -> float:
        r"""Discrete Lagrangian :math:`\Pi_h` (energy with the pressure term), half cell, per 2 pi, units mu h0^3."""
        r = self._local(x, 0)
        return r["E_el"] + r["E_p"] + r["E_s"]

    def energy_parts(self, x) -> dict:
        r = self._local(x, 0)
        return {"elastic": r["E_el"], "pressure": r["E_p"], "surface": r["E_s"]}

    def _grad_fields(self, loc) -> dict:
        out = {k: np.zeros(self.shapes[k]) for k in ("b", "w", "p")}
        for where in ("e", "p", "s"):
            self.add_primitive_gradient(out, loc[where]["g"], where)
        out["p"] = loc["p"]["gp_raw"]  # constraint rows: a weighted mean of J - 1
        return out

    def add_primitive_gradient(self, out: dict, g: dict, where: str = "e") -> dict:
        r"""Add to the fields ``out`` the gradient with respect to the unknowns of
        :math:`\sum_{\text{points}} g_u\,\delta u` (``g`` a dict primitive -> values at ``where``): the
        transpose of :meth:`primitives`."""
        for u, val in g.items():
            f, kind, sop = self.prim_ops[u]
            out[f] += self._rad(f, where, kind).T @ val @ self.S[sop]
        return out

    def primitive_rates(self, fields: dict, where: str = "e") -> dict:
        """Rates of the primitives for rates ``fields`` of the unknowns (:meth:`primitives` without
        the map's constant part of ``zs``)."""
        return {u: self._rad(f, where, kind) @ fields[f] @ self.S[sop].T for u, (f, kind, sop) in self.prim_ops.items()}

    def primitive_matrix(self, H: dict, where: str = "e") -> np.ndarray:
        r"""Matrix (all unknowns; dense, or sparse on spectral elements) of
        :math:`\sum_{\text{points}} H_{uv}\,\delta u\,\delta v` for a dict ``{(u, v): values at where}``
        (not necessarily symmetric: row u, column v)."""
        loc = {k: {} for k in ("e", "p", "s")}
        loc[where] = {"H": H}
        return self._assemble(loc, scale_p_rows=False)

    def residual(self, x) -> np.ndarray:
        r"""Residual :math:`[\partial\Pi_h/\partial b,\ \partial\Pi_h/\partial w,\ J - 1]`."""
        g = self._grad_fields(self._local(x, 1))
        return self.pack(g["b"], g["w"], g["p"])

    def constraint_rows(self, x) -> np.ndarray:
        r"""The constraint rows of :meth:`residual` alone (:math:`J - 1` per pressure mode, the same
        operations, hence the same values): the primitives at the pressure points only.  The
        projections onto J = 1 after every step and every transfer evaluate these rows several
        times; the full residual there spent four fifths of its time on the elastic and capillary
        rows."""
        up = self.primitives(self.unpack(x), "p")
        J = jacobian_value(up["b"], up["bt"], up["bs"], up["zt"], up["zs"], self.t_pts["p"][:, None], self.metric["p"])
        return np.asarray(self._constraint_of(J), float).ravel()

    def _constraint_of(self, J):
        """The constraint rows (a weighted mean of J - 1 per pressure mode) of J at the pressure points."""
        return (self.Ap.T @ (self.weights["p"] * (J - 1)) @ self.Cp) / self.p_row_weight

    def residual_and_jacobian(self, x):
        """Residual and its exact Jacobian (dense on the global bases, whose s-derivative couples all
        nodes; a scipy sparse matrix on spectral elements)."""
        loc = self._local(x, 2)
        g = self._grad_fields(loc)
        return self.pack(g["b"], g["w"], g["p"]), self._assemble(loc)

    def constraint_jacobian(self, x) -> np.ndarray:
        """Rows of the constraint (J - 1 per pressure mode) differentiated with respect to the
        displacement unknowns (the p-u block of :meth:`jacobian`, assembled alone: cheaper; the
        derivatives of J at the pressure points only, as in :meth:`_local`)."""
        up = self.primitives(self.unpack(x), "p")
        tp = self.t_pts["p"][:, None]
        _, dJ = jacobian_det(up["b"], up["bt"], up["bs"], up["zt"], up["zs"], tp, self.metric["p"])
        cp = self.weights["p"]
        Hup = {v: -cp * dJ[i] for i, v in enumerate(PRIMS)}
        return self._assemble({"e": {}, "s": {}, "p": {"Hup": Hup}}, pu_only=True)

    def jacobian(self, x):
        return self.residual_and_jacobian(x)[1]

    # ------------------------------------------------------------------ assembly
    def _blocks(self, loc):
        """(field_u, A_u, S_u, field_v, A_v, S_v, h) for every Hessian term."""
        for where in ("e", "p", "s"):
            for (u, v), h in loc[where].get("H", {}).items():
                fu, ku, su = self.prim_ops[u]
                fv, kv, sv = self.prim_ops[v]
                yield fu, self._rad(fu, where, ku), su, fv, self._rad(fv, where, kv), sv, h
        Ap = self.Ap  # pressure coupling (symmetric; the p rows are rescaled afterwards)
        for u, h in loc["p"].get("Hup", {}).items():
            fu, ku, su = self.prim_ops[u]
            A = self._rad(fu, "p", ku)
            yield fu, A, su, "p", Ap, "Pc", h
            yield "p", Ap, "Pc", fu, A, su, h

    def _assemble(self, loc, scale_p_rows: bool = True, pu_only: bool = False) -> np.ndarray:
        # group the terms by (fu, su, fv, sv) and sum their radial contractions
        # pu_only: the constraint rows against the displacements alone, (n_p, n_b + n_w)
        groups: dict = {}
        for fu, Au, su, fv, Av, sv, h in self._blocks(loc):
            if pu_only and not (fu == "p" and fv != "p"):
                continue
            # C[m, i, j] = sum_e Au[e, i] h[e, m] Av[e, j]
            AA = (Au[:, :, None] * Av[:, None, :]).reshape(Au.shape[0], -1)
            Cm = (h.T @ AA).reshape(h.shape[1], Au.shape[1], Av.shape[1])
            key = (fu, su, fv, sv)
            groups[key] = groups[key] + Cm if key in groups else Cm
        row0 = self.offsets["p"] if pu_only else 0
        if self.sparse:
            return self._assemble_elements(groups, row0, scale_p_rows, pu_only)
        Jm = np.zeros((self.sizes["p"], row0) if pu_only else (self.n_dof, self.n_dof))
        flat = Jm.reshape(-1)
        for (fu, su, fv, sv), Cm in groups.items():
            Su, Sv = self.S[su], self.S[sv]
            nm, ni, nj = Cm.shape
            ou, ov = self.offsets[fu] - row0, self.offsets[fv]
            if su in SELECTIONS and sv in SELECTIONS:
                # two selections: J[(i, k), (j, l)] += C[m, i, j] where sel_u(k) = sel_v(l) = m, a
                # scatter of nm ni nj values (their flat positions cached per cell: no flops)
                idx, m = self._scatter(fu, su, fv, sv, ni, nj, ou, ov, Jm.shape[1])
                flat[idx] += Cm[m].ravel()
                continue
            if su in SELECTIONS:
                # one selection, m = sel_u(k): blk[i, k, j, l] = C[m, i, j] Sv[m, l] -- no sum over
                # m (the general branch below costs N times more for these half of the groups);
                # a broadcast product written in the block's own order (an einsum into the
                # transposed order was twice as slow)
                mk = np.argmax(Su, axis=0)
                blk = Cm[mk].transpose(1, 0, 2)[:, :, :, None] * Sv[mk][None, :, None, :]
            elif sv in SELECTIONS:
                ml = np.argmax(Sv, axis=0)
                blk = Su[ml].T[None, :, None, :] * Cm[ml].transpose(1, 2, 0)[:, None, :, :]
            else:
                # blk[i, k, j, l] = sum_m Su[m, k] (C[m, i, j] Sv[m, l]): one product of Su^T with
                # an (nm, ni nj nl) matrix (the former (k l)-by-m product was 5x slower)
                Y = (Cm.reshape(nm, ni * nj)[:, :, None] * Sv[:, None, :]).reshape(nm, -1)
                blk = (Su.T @ Y).reshape(Su.shape[1], ni, nj, Sv.shape[1]).transpose(1, 0, 2, 3)
            # added through a 4-index view of the block (splitting the axes of a slice is always a
            # view): reshaping the transposed blk to 2-D would copy it (a third of the assembly)
            view = Jm[ou:ou + self.sizes[fu], ov:ov + self.sizes[fv]].reshape(ni, Su.shape[1], nj, Sv.shape[1])
            view += blk
        if pu_only:
            return Jm * (-1.0 / self.p_row_weight.ravel())[:, None] if scale_p_rows else Jm
        if scale_p_rows:
            sl = self.field_slices()["p"]
            Jm[sl] *= (-1.0 / self.p_row_weight.ravel())[:, None]
        return Jm

    def _scatter(self, fu, su, fv, sv, ni, nj, ou, ov, ncol):
        """(flat positions in the dense matrix, point of each) of the entries of a block between
        two selection operators (cached: they depend on the cell only)."""
        key = (fu, su, fv, sv, ou, ov, ncol)
        hit = self._scatter_cache.get(key)
        if hit is None:
            Su, Sv = self.S[su], self.S[sv]
            K, Lv = Su.shape[1], Sv.shape[1]
            mk, ml = np.argmax(Su, axis=0), np.argmax(Sv, axis=0)
            first = {}
            for ll, m in enumerate(ml):  # the first column selecting each point
                first.setdefault(int(m), ll)
            kk = np.array([k for k, m in enumerate(mk) if int(m) in first], dtype=np.intp)
            ll = np.array([first[int(mk[k])] for k in kk], dtype=np.intp)
            i = np.arange(ni)[None, :, None]
            j = np.arange(nj)[None, None, :]
            rows = ou + i * K + kk[:, None, None]
            cols = ov + j * Lv + ll[:, None, None]
            hit = ((rows * ncol + cols).ravel(), mk[kk])
            self._scatter_cache[key] = hit
        return hit

    def _assemble_elements(self, groups, row0, scale_p_rows, pu_only):
        r"""The sparse matrix of the grouped point Hessians on the spectral elements:
        :math:`\sum_m L_u[m, k] L_v[m, l] C[m, i, j]` element by element (the element matrices of
        :meth:`~capelastic.numerics.spectral_elements.ElementGrid.local`), scattered to the
        unknowns.  The sparsity pattern (sorted unique entries) is computed once per cell and set of
        terms; each call only sums the values into it (``np.bincount``).  Returned in CSC form."""
        import scipy.sparse as sps

        g = self.grid
        K, q = g.K, g.p + 1
        acc: dict = {}
        for (fu, su, fv, sv), Cm in groups.items():
            Lu, _ = self._local_op(su)
            Lv, _ = self._local_op(sv)
            C = Cm.reshape((K, q) + Cm.shape[1:])
            blk = np.einsum("emk,eml,emij->eikjl", Lu, Lv, C, optimize=True)
            key = (fu, fv)
            acc[key] = acc[key] + blk if key in acc else blk
        keys = tuple(sorted(acc))
        nrow = self.sizes["p"] if pu_only else self.n_dof
        ncol = row0 if pu_only else self.n_dof
        pat = self._patterns.get((keys, row0))
        if pat is None:
            pat = self._patterns[(keys, row0)] = self._element_pattern(keys, row0, nrow, ncol)
        lin_sel, inv, indptr, indices, pscale = pat
        vals = np.concatenate([acc[k].ravel() for k in keys])[lin_sel]
        if scale_p_rows:
            vals = vals * pscale
        data = np.bincount(inv, weights=vals, minlength=len(indices))
        return sps.csc_array((data, indices, indptr), shape=(nrow, ncol))

    def _local_op(self, name):
        g = self.grid
        return g.local(name, self.Np // g.K) if name == "Pc" else g.local(name)

    def _element_pattern(self, keys, row0, nrow, ncol):
        """(kept entries, entry -> CSR slot, indptr, indices, pressure-row factor per entry) of the
        element blocks of ``keys`` (see :meth:`_assemble_elements`)."""
        op = {"b": "Ie", "w": "Eo", "p": "Pc"}
        rows, cols, fac = [], [], []
        prw = (-1.0 / self.p_row_weight).ravel()
        for fu, fv in keys:
            _, iu = self._local_op(op[fu])
            _, iv = self._local_op(op[fv])
            nsu, nsv = self.shapes[fu][1], self.shapes[fv][1]
            ni, nj = self.shapes[fu][0], self.shapes[fv][0]
            I = np.arange(ni)[None, :, None, None, None]
            J = np.arange(nj)[None, None, None, :, None]
            ku = iu[:, None, :, None, None]
            lv = iv[:, None, None, None, :]
            r = self.offsets[fu] - row0 + I * nsu + ku
            c = self.offsets[fv] + J * nsv + lv
            ok = (ku >= 0) & (lv >= 0)
            r, c, ok = np.broadcast_arrays(r, c, ok)
            rows.append(np.where(ok, r, -1).ravel())
            cols.append(np.where(ok, c, -1).ravel())
            f = prw[np.clip(r - (self.offsets["p"] - row0), 0, len(prw) - 1)] if fu == "p" else np.ones(r.shape)
            fac.append(f.ravel())
        rows, cols, fac = np.concatenate(rows), np.concatenate(cols), np.concatenate(fac)
        sel = np.nonzero(rows >= 0)[0]
        # column-major (CSC: what SuperLU factors, no conversion per assembly)
        lin = cols[sel].astype(np.int64) * nrow + rows[sel]
        uniq, inv = np.unique(lin, return_inverse=True)
        ucol = uniq // nrow
        indices = (uniq % nrow).astype(np.int32)
        indptr = np.searchsorted(ucol, np.arange(ncol + 1)).astype(np.int32)
        return sel, inv, indptr, indices, fac[sel]

    # ------------------------------------------------------------------ metrics
    def mass_matrix(self, x=None) -> np.ndarray:
        r"""Kinetic-energy metric :math:`\int(\delta r^2 + \delta z^2)R\,\mathrm dR\,\mathrm dZ` (half cell).

        In the unknowns :math:`\delta r = R\,\delta b/a` with :math:`a = r/R` at ``x`` (``a = 1`` if
        ``x`` is None); block diagonal in s, zero on the pressure (a constraint carries no inertia).
        """
        rb, g = self.radial, self.grid
        Vb = self._rad("b", "e", 0)
        Vz = self._rad("w", "e", 0)
        sw = g.weights[None, :] * self.metric["e"]  # per axial point, or per point with a tilt
        te = rb.t_e
        # block diagonal in s: the quadrature points are the nodes (those of the unknowns)
        sb, sz = self.at_unknowns(sw, "b"), self.at_unknowns(sw, "w")
        inv_a2 = np.ones((len(te), sb.shape[1])) if x is None else 1.0 / (2 * (Vb @ self.unpack(x)["b"]))
        wb = (rb.w_e / 2 * te)[:, None] * inv_a2 * sb
        Mb = np.einsum("ei,ek,ej->kij", Vb, wb, Vb)
        wz = np.broadcast_to((rb.w_e / 2)[:, None] * sz, (len(te), sz.shape[1]))
        Mz = np.einsum("ei,ek,ej->kij", Vz, wz, Vz)
        M = np.zeros((self.n_dof, self.n_dof))
        for f, Mk in (("b", Mb), ("w", Mz)):
            nt, ns = self.shapes[f]
            o = self.offsets[f]
            for k in range(ns):
                idx = o + np.arange(nt) * ns + k
                M[np.ix_(idx, idx)] = Mk[k]
        return M

    def sobolev_matrix(self, x=None) -> np.ndarray:
        r"""Dirichlet-energy matrix of the displacement in the reference metric,
        :math:`\int(|\nabla_X\delta r|^2 + |\nabla_X\delta z|^2)R\,\mathrm dR\,\mathrm dZ` (``a`` frozen);
        ``M + l^2 K`` is an :math:`H^1` pseudo-time metric that damps grid-scale updates."""
        te = self.radial.t_e[:, None]
        cw = self.weights["e"]
        Zs = self.metric["e"]  # with a tilt: the metric of the untilted gradient (any SPD metric will do)
        inv_a2 = np.ones_like(cw) if x is None else 1.0 / (2 * (self._rad("b", "e", 0) @ self.unpack(x)["b"]))
        wb = cw * te * inv_a2
        H = {("bs", "bs"): wb / Zs**2, ("bt", "bt"): wb * 4 * te, ("zs", "zs"): cw / Zs**2, ("zt", "zt"): cw * 4 * te}
        return self._assemble({"e": {"H": H}, "p": {}, "s": {}}, scale_p_rows=False)

    def lumped_weights(self) -> np.ndarray:
        """Positive weight per unknown (volume of its basis function; 1 for the pressure rows), to
        turn the displacement rows of the residual into force densities."""
        if self._lumped is None:
            rb, g = self.radial, self.grid
            sw = g.weights[None, :] * self.metric["e"]
            wb = self._rad("b", "e", 0).T @ self.at_unknowns((rb.w_e / 2)[:, None] * sw, "b")
            wz = self._rad("w", "e", 0).T @ self.at_unknowns((rb.w_e / 2)[:, None] * sw, "w")
            self._lumped = self.pack(wb, wz, np.ones(self.shapes["p"]))
        return self._lumped

    def residual_norms(self, R) -> dict:
        """Max-norms of the residual per block: force densities (rows / weights) and J - 1."""
        lw = self.lumped_weights()
        sl = self.field_slices()
        out = {k: float(np.max(np.abs(R[sl[k]] / lw[sl[k]]))) for k in ("b", "w")}
        out["p"] = float(np.max(np.abs(R[sl["p"]])))
        return out

    def merit(self, R) -> float:
        """Scalar residual measure: force densities / max(1, alpha) (they are O(alpha)) plus |J - 1|."""
        n = self.residual_norms(R)
        return max(n["b"], n["w"]) / max(1.0, self.alpha) + n["p"]

    def step_scale(self) -> np.ndarray:
        """Scale of the unknowns for step norms: 1 for b and w, 1/max(1, alpha) for the pressure."""
        s = np.ones(self.n_dof)
        s[self.field_slices()["p"]] = 1.0 / max(1.0, self.alpha)
        return s

    def constraint_slice(self) -> slice:
        return self.field_slices()["p"]

    def relative_change(self, x, dx) -> float:
        r"""Largest relative change of a stretch under the step ``dx``: :math:`|\delta b|/b` and
        :math:`|\delta z_s|/z_s` at the nodes (a value near 1 can invert the map)."""
        f, d = self.unpack(x), self.unpack(dx)
        rb = np.max(np.abs(d["b"]) / np.abs(f["b"]))
        zs = self.dZk + (f["w"] if self.tilt is None else f["w"] + self.tilt) @ self.grid.Do.T
        dzs = d["w"] @ self.grid.Do.T
        return float(max(rb, np.max(np.abs(dzs) / np.abs(zs))))

    # ------------------------------------------------------------------ states
    def uniform_state(self) -> np.ndarray:
        """The unperturbed cylinder (the only uniform state of a fixed period) with its exact
        pressure :math:`p = \\alpha\\gamma + P_{rR}(\\mathbf I)`."""
        P, _ = self.model.constitutive(np.array([[1.0], [0.0], [0.0], [1.0], [1.0]]))
        pc = np.zeros(self.shapes["p"])
        if self.sparse:  # the constant: the mode P_0 of every element
            pc = self.pressure_modes(np.full((self.shapes["p"][0], len(self.grid.s)), self.coef + P[0, 0]))
        else:
            pc[:, 0] = self.coef + P[0, 0]
        return self.pack(np.full(self.shapes["b"], 0.5), np.zeros(self.shapes["w"]), pc)

    def slender_state(self, shape) -> np.ndarray:
        r"""Initial guess from a slender ``shape`` (bead at z = 0; ``z -> (h, h', h'')``) in slender
        kinematics: :math:`r = R h(z)`, z uniform across the section at the node's slender position,
        and the pressure that balances the normal traction, :math:`p = P_{rR} h + \alpha\gamma\kappa`."""
        g = self.grid
        zg = self.map.slender_z(g.s)
        h, hp, hpp = shape(zg)
        q1 = 1 + hp * hp
        kap = 1 / (h * np.sqrt(q1)) - hpp / q1**1.5
        b = np.tile((h * h / 2)[g.even_nodes], (self.shapes["b"][0], 1))
        w = np.tile((zg - self.Zk)[g.odd_nodes], (self.shapes["w"][0], 1))
        P, _ = self.model.constitutive(np.stack([h, 0 * h, 0 * h, 1 / h**2, h]))
        p = self.pressure_modes(np.tile(P[0] * h + self.coef * kap, (self.shapes["p"][0], 1)))
        return self.pack(b, w, p)

    def pressure_nodal(self, x) -> np.ndarray:
        """Pressure at (radial pressure nodes, all s nodes), shape (n - 1, number of s nodes)."""
        return self.unpack(x)["p"] @ self.Cp.T

    def pressure_modes(self, p_nodal) -> np.ndarray:
        """Pressure unknowns (truncated cosine coefficients) of nodal values (n - 1, N + 1)."""
        return self.grid.pressure_coefficients(np.asarray(p_nodal, dtype=float).T, self.Np).T

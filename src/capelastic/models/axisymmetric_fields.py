r"""Fields and conserved quantities of a discrete periodic state of the full axisymmetric model.

Everything is evaluated from the spectral interpolants (polynomial in :math:`t = R^2`,
trigonometric in s), never from a plot grid.  Units: lengths :math:`h_0`; stresses :math:`\mu`
inside the integrals; ``Tbar`` and ``Kbar`` in the slender normalisations (below).

* ``r_max = r(1, 0)`` (bead centre), ``r_min = r(1, L/2)`` (neck);
* ``volume`` per period in units :math:`\pi h_0^3`, :math:`V = 2\int_0^{L/2} r^2 z_Z\,\mathrm dZ|_{R=1}`;
* ``sphericity`` :math:`\kappa h_{max}/2` at the bead top (:math:`\kappa` twice the mean curvature);
* ``Tbar`` (paper ``genT``, normalisation of ``nd_T``: :math:`\pi` absorbed, units :math:`\gamma h_0`)
  on a *current* cross-section z = const,

  .. math:: \bar T = \frac{2}{\alpha}\int_0^h \sigma_{zz}\,r\,\mathrm dr + 2\gamma h\,(\mathbf t\cdot\mathbf e_z),

  found for every Gauss radius by Newton on the interpolant (:math:`r\,\mathrm dr = RJ/z_Z\,\mathrm dR`
  along the section);
* ``Kbar`` (paper ``eshelby``, normalisation of ``barK``, comparable with the slender pbar) on a
  *reference* cross-section Z = const,

  .. math:: \bar K = \frac{1}{\alpha}\Big[-2\int_0^1 \Pi_{ZZ}R\,\mathrm dR + \frac32\Big],\qquad
            \Pi_{ZZ} = r_Z P_{rZ} + z_Z P_{zZ} - pJ - W ;

  (for the cylinder :math:`\bar K = \gamma + 3/(2\alpha)`, the slender pbar at h = 1);
  both in the units of the slender model (:math:`\gamma_0`, the reference surface tension, with
  :math:`\alpha = \gamma_0/(\mu h_0)` and ``SurfaceEnergy(gamma)``);
* ``Tbar_material``: the axial force through the material section Z = const; equal to ``Tbar`` at
  equilibrium and constant to rounding *by construction* (the discrete axial force balance is
  exact), so it is a check of the assembly, not an error indicator.

The spreads (max - min along the cell) of ``tension(z)`` and ``eshelby(Z)`` vanish for the exact
solution: they are a posteriori error indicators of the discretisation.
"""

from __future__ import annotations

import numpy as np

from ..numerics.polynomials import lagrange_matrices
from .axisymmetric_cell import jacobian_value, kinematics

__all__ = ["FieldEvaluator", "diagnostics", "tension", "eshelby", "resolution_tails", "element_tails", "transfer",
           "map_from_state", "incompressibility_defect"]


class FieldEvaluator:
    """Primitive fields of a discrete state at arbitrary (t, s) for the radial points ``t``.

    ``rates``: x holds rates of the unknowns (a velocity), not positions: the clamped end of a
    ``ends="clamp"`` cell then has b = 0, not 1/2."""

    def __init__(self, cell, x, t=None, rates: bool = False):
        self.cell = cell
        rb, g = cell.radial, cell.grid
        self.t = rb.t_e if t is None else np.atleast_1d(np.asarray(t, dtype=float))
        if getattr(cell, "tilt", None) is not None and np.any(self.t != 1.0):
            # off the surface the reference Z of a point depends on t: Z_of_s below would be wrong
            raise ValueError("FieldEvaluator: a tilted cell is evaluated on its surface (t = 1) only")
        fl = cell.unpack(x)
        Vb, Db = lagrange_matrices(rb.t_b, self.t)
        Vz, Dz = lagrange_matrices(rb.t_z, self.t)
        Vp, _ = lagrange_matrices(rb.t_p, self.t)
        rows = {"b": Vb @ fl["b"], "bt": Db @ fl["b"], "w": Vz @ fl["w"], "wt": Dz @ fl["w"],
                "p": Vp @ cell.pressure_nodal(x)}
        self.rows = rows
        self.grid = g
        self.cos = {"b": g.even_series(rows["b"].T, end=0.0 if rates else 0.5).T,
                    "bt": g.even_series(rows["bt"].T, end=0.0).T, "p": g.nodal_series(rows["p"].T).T}
        self.sin = {k: g.odd_series(rows[k].T).T for k in ("w", "wt")}

    def ev_cos(self, key, s, d: int = 0, toward=None):
        """Even field ``key`` (b, bt, p: cosine or Legendre series) at s of shape (nt, ns);
        ``toward``: the element an element end belongs to (spectral elements, see
        :meth:`~capelastic.numerics.spectral_elements.ElementGrid.locate`)."""
        if toward is None:
            return self.grid.eval_even(self.cos[key][:, None, :], s, d)
        return self.grid.eval_even(self.cos[key][:, None, :], s, d, toward=toward)

    def ev_sin(self, key, s, d: int = 0):
        """Odd field ``key`` (w, wt: sine or Legendre series, zero at the ends) at s (nt, ns)."""
        return self.grid.eval_odd(self.sin[key][:, None, :], s, d)

    def primitives(self, s) -> dict:
        """b, bt, bs, zt, zs, z, Z, p, Zp, bss at (t_i, s[i, j]); ``s`` of shape (nt, ns)."""
        s = np.asarray(s, dtype=float)
        cell = self.cell
        Zs = cell.dZ_of_s(s)
        Z = cell.Z_of_s(s)
        return dict(b=self.ev_cos("b", s), bt=self.ev_cos("bt", s), bs=self.ev_cos("b", s, 1),
                    zt=self.ev_sin("wt", s), zs=Zs + self.ev_sin("w", s, 1), z=Z + self.ev_sin("w", s),
                    Z=Z, p=self.ev_cos("p", s), Zp=Zs, bss=self.ev_cos("b", s, 2))

    def solve_z(self, z0, tol: float = 1e-14):
        """For each t_i and each current position z0[j], the s with z(t_i, s) = z0[j] (Newton)."""
        z0 = np.atleast_1d(np.asarray(z0, dtype=float))
        cell = self.cell
        nt = len(self.t)
        zn = cell.Zk[None, :] + cell.grid.full_odd(self.rows["w"])
        s = np.empty((nt, len(z0)))
        periodic = cell.ends == "none"
        if periodic:
            # no mirror plane pins the material point Z = 0 to z = 0: the surface of one period
            # covers z(0) <= z < z(0) + L; a z0 outside is the same point a period away
            z0 = zn[:, :1] + np.mod(z0[None, :] - zn[:, :1], cell.L)
        else:
            z0 = np.broadcast_to(z0, (nt, len(z0)))
        for i in range(nt):
            s[i] = np.interp(z0[i], *cell.node_table(zn[i], zn[i, 0] + cell.L if periodic else None))
        prev = np.inf
        for _ in range(60):
            pr = self.primitives(s)
            ds = (pr["z"] - z0) / pr["zs"]
            s = np.clip(s - ds, 0.0, cell.grid.span)
            step = float(np.max(np.abs(ds)))
            # converged, or at the rounding floor of z(s) (Newton's steps stop shrinking there;
            # a fixed 1e-14 is out of reach for some grids and would run all 60 iterations)
            if step < tol or (step < 1e-11 and step > 0.25 * prev):
                break
            prev = step
        return s


def _stress_terms(cell, pr, t):
    F = kinematics(pr["b"], pr["bt"], pr["bs"], pr["zt"], pr["zs"], t, pr["Zp"], order=0)
    shp = F.shape[1:]
    P, _, W = cell.model.constitutive(F.reshape(5, -1), energy=True)
    J = F[4] * (F[0] * F[3] - F[1] * F[2])
    return F, P.reshape((5,) + shp), W.reshape(shp), J


def _surface_tz(fs, s):
    p1 = fs.primitives(s)
    h = np.sqrt(2 * p1["b"][0])
    # r_s = b_s / a at t = 1; t_z = z_s / |x_s|
    tz = p1["zs"][0] / np.sqrt((p1["bs"][0] / h) ** 2 + p1["zs"][0] ** 2)
    return h, tz


def tension(cell, x, z) -> np.ndarray:
    r""":math:`\bar T` of ``genT`` on the current cross-sections z (0 <= z <= L/2), see the module docstring."""
    z = np.atleast_1d(np.asarray(z, dtype=float))
    if np.any(z < 0) or np.any(z > cell.L / 2):
        raise ValueError(f"z must lie in the half cell [0, {cell.L / 2!r}] (got {z.min()!r} .. {z.max()!r})")
    rb = cell.radial
    fe = FieldEvaluator(cell, x)
    pr = fe.primitives(fe.solve_z(z))
    F, P, W, J = _stress_terms(cell, pr, rb.t_e[:, None])
    sig_zz = (P[2] * F[2] + P[3] * F[3]) / J - pr["p"]
    bulk = rb.w_e @ (sig_zz * J / F[3])
    fs = FieldEvaluator(cell, x, t=[1.0])
    h, tz = _surface_tz(fs, fs.solve_z(z))
    # units gamma_0 h0 (the slender unit): bulk in mu h0^2 / alpha, the surface term times gamma
    return bulk / cell.alpha + 2 * (cell.coef / cell.alpha) * h * tz


def eshelby(cell, x, Z) -> tuple:
    r"""(:math:`\bar K`, material-section tension) on the reference cross-sections Z (0 <= Z <= L/2)."""
    Z = np.atleast_1d(np.asarray(Z, dtype=float))
    if np.any(Z < 0) or np.any(Z > cell.L / 2):
        raise ValueError(f"Z must lie in the half cell [0, {cell.L / 2!r}] (got {Z.min()!r} .. {Z.max()!r})")
    return _eshelby_s(cell, x, cell.s_of_Z(Z))


def _eshelby_s(cell, x, s):
    """eshelby() on the sections of computational coordinates s (the map is 1D: Z = Z(s))."""
    rb = cell.radial
    fe = FieldEvaluator(cell, x)
    pr = fe.primitives(np.tile(s, (len(fe.t), 1)))
    F, P, W, J = _stress_terms(cell, pr, rb.t_e[:, None])
    p = pr["p"]
    Pi_ZZ = F[1] * P[1] + F[3] * P[3] - p * J - W
    K = (-(rb.w_e @ Pi_ZZ) + 1.5) / cell.alpha
    PzZ = P[3] - p * F[4] * F[0]  # P_zZ - p dJ/dz_Z
    fs = FieldEvaluator(cell, x, t=[1.0])
    h, tz = _surface_tz(fs, s[None, :])
    return K, (rb.w_e @ PzZ) / cell.alpha + 2 * (cell.coef / cell.alpha) * h * tz


def diagnostics(cell, x) -> dict:
    """All derived quantities of the state ``x`` (see the module docstring), with the arrays of
    T and K along the cell at the surface nodes (and the neck plane)."""
    g = cell.grid
    if cell.ends != "mirror":
        raise ValueError(f"diagnostics() is for periodic states (both ends mirror planes), not ends={cell.ends!r}")
    out = {}
    fs = FieldEvaluator(cell, x, t=[1.0])
    ends = np.array([[0.0, np.pi]])
    pe = fs.primitives(ends)
    r_ends = np.sqrt(2 * pe["b"][0])
    out["r_max"], out["r_min"] = float(r_ends[0]), float(r_ends[1])
    ps = cell.primitives(cell.unpack(x), "s")
    out["volume"] = float(4 * np.sum(g.weights * ps["b"][0] * ps["zs"][0]))
    out["volume_error"] = out["volume"] - cell.L
    r0, bss0, zs0 = r_ends[0], pe["bss"][0, 0], pe["zs"][0, 0]
    kappa = 1 / r0 - bss0 / (r0 * zs0**2)  # r_zz = b_ss / (r z_s^2) on the mirror plane
    out["sphericity"] = float(kappa * r0 / 2)
    pa = FieldEvaluator(cell, x, t=[0.0]).ev_cos("p", ends)[0]
    out["p_axis_bead"], out["p_axis_neck"] = float(pa[0]), float(pa[1])
    Z_sec, s_sec = cell.node_table(cell.Zk)
    K, Tm = _eshelby_s(cell, x, s_sec)
    z_sec = np.clip(cell.node_table(cell.Zk + g.full_odd(cell.unpack(x)["w"][-1]))[0], 0, cell.L / 2)
    T = tension(cell, x, z_sec)
    out.update(Z_sections=Z_sec, K_of_Z=K, Tmat_of_Z=Tm, z_sections=z_sec, T_of_z=T)
    for key, arr in (("Tbar", T), ("Kbar", K), ("Tbar_material", Tm)):
        out[key] = float(np.mean(arr))
        out[key + "_spread"] = float(np.max(arr) - np.min(arr))
    out["energy"] = cell.energy(x)
    return out


def resolution_tails(cell, x) -> dict:
    """Spectral tails of the displacement fields: ``radial`` (the largest of the last two Legendre
    coefficients in t of b and w, relative to the largest) and ``axial`` (the largest cosine/sine
    coefficient of b and w in the top third of the modes, relative; on spectral elements those of
    the two highest degrees of every element).  The solver refines the
    direction whose tail exceeds the error target (measured: at alpha >= 50 with N = "auto" the
    T and K spreads are limited by n).

    ``w = z - Z`` is relative to at least ``1e-8 L``: on a cylinder (or a perturbation of 1e-10) w
    is rounding noise, and noise over noise is a tail of O(1) -- found by a fuzz: ``amplitude=0``
    drove the map rebuilds to N_max and a ConvergenceError.  (b holds its mean, ~1/2.)"""
    from numpy.polynomial import legendre as Lg

    f = cell.unpack(x)
    g = cell.grid
    rad = ax = 0.0
    for key, nodes in (("b", cell.radial.t_b), ("w", cell.radial.t_z)):
        c = np.linalg.solve(Lg.legvander(2 * nodes - 1, len(nodes) - 1), f[key])
        a, scale = _axial_magnitudes(cell, f, key)
        rad = max(rad, float(np.max(np.abs(c[-2:])) / max(np.max(np.abs(c)), _TAIL_FLOOR[key] * cell.L)))
        top = g.top_modes(a.shape[1]) if hasattr(g, "top_modes") else slice(2 * a.shape[1] // 3, None)
        ax = max(ax, float(np.max(a[:, top]) / scale))
    return {"radial": rad, "axial": ax}


def incompressibility_defect(cell, x, Z_max: float | None = None) -> dict:
    r"""Largest :math:`|J - 1|` at the elastic quadrature points, and where it lies.

    The constraint holds at the Gauss(n - 1) pressure points in t (weakly in s); the elastic
    points (Gauss(n)) lie between them, so J there departs from 1 by the discretisation error of
    the displacement *across the radius and along the axis together*: a second indicator beside
    the spectral tails of :func:`resolution_tails`, with a meaning of its own (a relative volume
    change) and without their reference to each field's largest coefficient.  It decays spectrally
    with n on a smooth state (``tests/test_axisymmetric_dynamics.py``).

    Measured on the paper's Fig. 1 runs (n = 8, degree-8 elements): at alpha = 10, 50 and 100 at
    t = 500, 2e-2, 6e-2 and 8e-2 at the clamped corner (a singular point, where the radial tail
    is largest too) and at most 8e-3 elsewhere; at alpha = 500, 0.17 at t = 332 and 2.6 at t = 379
    (where the step size collapsed), both at the neck -- and 3.1 at n = 12, t = 395.  The radial
    tails of the same states: 5e-4 to 9.5e-4 against 1.1e-3 to 3.3e-3.

    Parameters
    ----------
    cell : AxisymmetricCell
    x : ndarray
        The cell's unknowns (positions and pressures).
    Z_max : float, optional
        Only the points of reference Z <= Z_max (to leave out the clamped corner, whose defect
        does not fall with n: 2.8e-5 at n = 8 and 5.0e-5 at n = 16 on the same state).

    Returns
    -------
    dict
        ``max`` (the largest :math:`|J - 1|`), ``R`` and ``Z`` (the reference point where it lies).
    """
    fl = cell.unpack(x)
    u = cell.primitives(fl, "e")
    te = cell.t_pts["e"]
    J = jacobian_value(u["b"], u["bt"], u["bs"], u["zt"], u["zs"], te[:, None], cell.metric["e"])
    d = np.abs(J - 1.0)
    if Z_max is not None:
        d = np.where(np.asarray(cell.Zk)[None, :] <= Z_max, d, 0.0)
    i, k = np.unravel_index(int(np.argmax(d)), d.shape)
    Z = float(cell.Zk[k])
    if getattr(cell, "tilt", None) is not None:  # a tilted map: the point's own Z(s) + delta(t, s)
        Z += float((cell._rad("w", "e", 0) @ cell.tilt @ cell.S["Eo"].T)[i, k])
    return {"max": float(d[i, k]), "R": float(np.sqrt(te[i])), "Z": Z}


#: smallest reference of a field's relative tail, per unit L (w = z - Z is rounding noise on a cylinder)
_TAIL_FLOOR = {"b": 0.0, "w": 1e-8}


def _axial_magnitudes(cell, f, key):
    """|axial series coefficients| of the field ``key`` (b or w, rows: radial nodes) and the scale
    its tail is relative to (its largest coefficient, at least the floor)."""
    g = cell.grid
    a = np.abs(g.even_series(f[key].T, end=0.5).T if key == "b" else g.odd_series(f[key].T).T)
    return a, max(np.max(a), _TAIL_FLOOR[key] * cell.L)


def element_tails(cell, x) -> np.ndarray:
    """Axial tail of every element of a spectral-element cell: the largest coefficient of its two
    highest Legendre degrees over b and w (all radial nodes), relative as in
    :func:`resolution_tails` (whose ``axial`` value is the largest of these)."""
    g = cell.grid
    f = cell.unpack(x)
    out = np.zeros(g.K)
    for key in ("b", "w"):
        a, scale = _axial_magnitudes(cell, f, key)
        top = np.max(a.reshape(a.shape[0], g.K, g.p + 1)[:, :, g.p - 1:], axis=(0, 2))
        out = np.maximum(out, top / scale)
    return out


def transfer(cell_from: "AxisymmetricCell", x_from, cell_to: "AxisymmetricCell", rates: bool = False) -> np.ndarray:
    r"""Interpolate a state to another discretisation in the *reference* coordinates (R, Z).

    Every unknown of ``cell_to`` sits at a material point :math:`(R_i, \mathcal Z_{to}(s_k))`; its
    value is the spectral interpolant of ``cell_from`` at the same material point.  ``w = z - Z``
    is a property of the material point, so it transfers unchanged.  A tilted ``cell_to``
    (``tilt=``) has its nodes at :math:`Z = \mathcal Z(s) + \delta(t, s)`, a point of its own on
    every radial node; a tilted ``cell_from`` is refused.  ``rates``: x holds rates
    (see :class:`FieldEvaluator`).  Both cells must have the same ends."""
    if cell_from.ends != cell_to.ends:
        raise ValueError(f"transfer between cells with different ends ({cell_from.ends!r}, {cell_to.ends!r})")
    if getattr(cell_from, "tilt", None) is not None:
        raise ValueError("transfer: from a tilted cell (its material points are not on the lines Z = const) is not "
                         "supported; to one, it is")
    rt, gt = cell_to.radial, cell_to.grid
    s_src = cell_from.s_of_Z(cell_to.Zk)
    tilt = getattr(cell_to, "tilt", None)
    out = {}
    for key, nodes in (("b", rt.t_b), ("w", rt.t_z), ("p", rt.t_p)):
        fe = FieldEvaluator(cell_from, x_from, t=nodes, rates=rates)
        if tilt is None:
            s = np.tile(s_src, (len(nodes), 1))
        else:  # a tilted target: its node (t, s) is the material point Z(s) + delta(t, s)
            Zm = cell_to.Zk[None, :] + lagrange_matrices(rt.t_z, nodes)[0] @ gt.full_odd(tilt)
            s = cell_from.s_of_Z(Zm)
        if key == "w" and tilt is not None:  # w = z - Z at the target's material point
            ds = 0.0 if rates else cell_from.Z_of_s(s) - Zm
            out[key] = (fe.ev_sin("w", s) + ds)[:, gt.odd_nodes]
        elif key == "w":
            out[key] = fe.ev_sin("w", s[:, gt.odd_nodes])
        elif key == "b":
            out[key] = fe.ev_cos(key, s[:, gt.even_nodes])
        elif hasattr(gt, "element_centres") and hasattr(cell_from.grid, "element_centres"):
            # a discontinuous pressure: a point on an element end is read from the source element
            # on the side of its own target element
            toward = np.tile(cell_from.s_of_Z(cell_to.Z_of_s(gt.element_centres())), (len(nodes), 1))
            out[key] = fe.ev_cos(key, s, toward=toward)
        else:
            out[key] = fe.ev_cos(key, s)
    return cell_to.pack(out["b"], out["w"], cell_to.pressure_modes(out["p"]))


#: Width (units h0, the section radius) of the layer at a clamped end where a rebuilt map gathers
#: nodes: the end section is held at r = R while the thread beside it deforms (measured, alpha = 10,
#: one wavelength on the paper's domain: with the layer 8 map rebuilds to t = 378 and t = 446 after
#: 305 s; without it 14 rebuilds to t = 288 and t = 633 after 517 s).
CLAMP_LAYER_WIDTH = 1.0


class SurfaceShape:
    r"""The current free surface of a state as a shape ``z -> (h, h', h'')`` on one period (bead
    plane at z = 0), the input of :meth:`~capelastic.models.axisymmetric_grid.AxialMap.from_shape`.

    The state is low-pass filtered first (axial modes above ~N/2 damped by
    :math:`e^{-36 (m/(N/2))^8}`): the top modes hold the state's truncation error, and a map built
    on them would carry that error into the next state, and so on (measured at alpha = 50 without
    the filter: r_min 10x worse per rebuild)."""

    def __init__(self, cell, x):
        g = cell.grid
        f = cell.unpack(x)
        sig_e, sig_o = g.filter_factors(0.5, 36.0, 8)
        b = g.even_series(f["b"][-1], end=0.5) * sig_e          # the surface row t = 1
        w = g.odd_series(f["w"][-1]) * sig_o
        self.cell, self.L = cell, cell.L
        self._b, self._w = b, w
        #: a whole period with no mirror plane (the full-period grid): z in [0, L), s in [0, 2 pi]
        self.full = cell.ends == "none"
        self._span = 2 * np.pi if self.full else np.pi
        #: current z of the surface point at s = 0 (Z = 0): 0 on a mirror plane, any on a whole period
        self.z0 = float(self._z(np.array([0.0]))[0]) if self.full else 0.0

    def _z(self, s, d=0):
        c = self.cell
        g = c.grid
        if d == 0:
            return c.Z_of_s(s) + g.eval_odd(self._w, s)
        return c.dZ_of_s(s, d - 1) + g.eval_odd(self._w, s, d)

    def s_of_z(self, z):
        span = self._span
        z = np.clip(np.asarray(z, dtype=float), self.z0, self.z0 + self.L * span / (2 * np.pi))
        ss = np.linspace(0.0, span, 4 * self.cell.grid.N + 1)
        s = np.interp(z, self._z(ss), ss)
        last = np.inf
        for _ in range(60):
            ds = (self._z(s) - z) / self._z(s, 1)
            s = np.clip(s - ds, 0.0, span)
            big = float(np.max(np.abs(ds), initial=0.0))
            if big < 1e-14 or big > 0.5 * last:  # converged, or at the rounding floor
                break
            last = big
        return s

    def reference_Z(self, z):
        r"""Reference coordinate :math:`Z` of the surface material at current ``z`` (a whole period:
        z in [z0, z0 + L] -> Z in [0, L]); the exact relation that
        :meth:`~capelastic.models.axisymmetric_grid.AxialMap.from_shape` uses there instead of
        slender kinematics."""
        return self.cell.Z_of_s(self.s_of_z(z))

    def __call__(self, z):
        z = np.asarray(z, dtype=float)
        zm = np.mod(z, self.L)
        if self.full:  # no mirror plane: the period itself, [z0, z0 + L)
            zm = self.z0 + np.mod(z - self.z0, self.L)
            sign = np.ones_like(zm)
        else:
            zm = np.where(zm > self.L / 2, self.L - zm, zm)  # mirror planes at 0 and L/2
            sign = np.where(np.mod(z, self.L) > self.L / 2, -1.0, 1.0)
        s = self.s_of_z(zm)
        b, bs, bss = (self.cell.grid.eval_even(self._b, s, d) for d in (0, 1, 2))
        zs, zss = self._z(s, 1), self._z(s, 2)
        h = np.sqrt(2 * b)
        hs = bs / h
        hss = bss / h - bs * bs / h**3
        hp = hs / zs
        hpp = (hss * zs - hs * zss) / zs**3
        return h, sign * hp, hpp


def map_from_state(cell, x, *, cluster: bool = True):
    r"""A new axial map that follows the *current* state ``x`` of ``cell`` (r-adaptivity in time):
    :meth:`~capelastic.models.axisymmetric_grid.AxialMap.from_shape` -- the monitor of the
    equilibria, :math:`h^{-1/2}\sqrt{1 + h'^2}\,[1 + \text{bump}]` equidistributed along
    :math:`Z(z) = \int_0^z h^2` -- on the current free surface (:class:`SurfaceShape`, low-pass
    filtered).  The map depends on the current shape only, never on the previous map.  Like every
    map it is a coordinate choice: it decides the resolution, never the solution."""
    from .axisymmetric_grid import AxialMap

    # a clamped end: nodes gathered in a layer of one section radius at the clamp as well
    end = CLAMP_LAYER_WIDTH if cell.ends == "clamp" else None
    return AxialMap.from_shape(SurfaceShape(cell, x), cluster=cluster, end_width=end)

r"""Semi-discrete dynamics of the full axisymmetric thread: inertia and viscosity on the discrete cell.

Continuous problem
------------------
The paper's ``equ1``, ``equ2`` with the stress ``eq:numstress`` written for any law,
:math:`\boldsymbol\sigma = -p\mathbf I + 2\eta\mathbf D + \mathbf F\,\partial_{\mathbf F}W/J`, in the
Lagrangian (material) form that the equilibrium cell already uses, so the free surface is material
(``kin_bc`` holds identically) and no convective term appears.  It is Lagrange's equation of the
discrete Lagrangian with a Rayleigh dissipation function (energies per :math:`2\pi` and unit
:math:`\mu h_0^3`, time in :math:`\sqrt{\rho h_0^3/\gamma}`):

.. math::
    \frac{\mathrm d}{\mathrm dt}\frac{\partial\mathcal T}{\partial\dot u}
    - \frac{\partial\mathcal T}{\partial u} + \frac{\partial\mathcal R}{\partial\dot u}
    + \frac{\partial\Pi_h}{\partial u} = 0,\qquad J - 1 = 0,

.. math::
    \mathcal T = \frac\alpha2\int|\dot{\mathbf x}|^2\,R\,\mathrm dR\,\mathrm dZ,\qquad
    \mathcal R = \alpha\,\mathrm{Oh}\int\mathbf D:\mathbf D\,R\,\mathrm dR\,\mathrm dZ,\qquad
    \mathbf D = \operatorname{sym}(\dot{\mathbf F}\mathbf F^{-1}),

with :math:`\Pi_h` the discrete energy of :class:`~capelastic.models.axisymmetric_cell.AxisymmetricCell`
(elastic + pressure + capillary) and :math:`u = (b, w)` its displacement unknowns.  The factor
:math:`\alpha` converts the capillary scales (:math:`\rho h_0^3(h_0/\tau)^2 = \gamma h_0^2`,
:math:`\eta h_0^3/\tau^2`) to :math:`\mu h_0^3`; dividing by :math:`\alpha` gives
:math:`\rho\dot{\mathbf v} = \nabla\cdot\boldsymbol\sigma` with :math:`\mathrm{Oh}` and
:math:`1/\alpha` as in :meth:`capelastic.AxisymmetricModel.operators` (the linear stability).

Discretisation
--------------
In the unknowns :math:`r = R\sqrt{2b}`, so :math:`\dot r^2 = t\,\dot b^2/(2b)` (:math:`t = R^2`) and
the kinetic energy is a pointwise function of :math:`(b, \dot b, \dot w)` at the elastic quadrature
points: its Lagrange terms, including the velocity-quadratic one
:math:`-\alpha c\,t\,\dot b^2/(4b^2)`, are pointwise too (no Christoffel tensor is assembled).
:math:`\mathbf D` is linear in :math:`\dot{\mathbf F}`, :math:`\mathbf D = \Lambda(\mathbf F)\dot{\mathbf F}`,
with the 4 x 5 matrix :math:`\Lambda` of the components (rr, zz, sqrt2 rz, theta theta) of
:math:`\operatorname{sym}(\dot{\mathbf F}_2\mathbf F_2^{-1})\oplus\dot a/a`; the viscous force and its
velocity Jacobian are exact, its position Jacobian is a complex-step derivative (exact to rounding).

The semi-discrete energy law is exact: :math:`\mathrm d(\mathcal T + E_{el} + E_s)/\mathrm dt = -2\mathcal R`
(the pressure does no work on motions that keep the constraint rows), and the volume per period is
L exactly at every instant (the constant pressure mode, see the cell).

First-order form for the shared BDF2 controller (:mod:`capelastic.numerics.bdf2`): the state
:math:`y = (u, v, a, p)` with :math:`\dot u = v`, :math:`\dot v = a` (differential) and the momentum
and constraint rows algebraic.  The Newton matrix is reduced to the size of the equilibrium
Jacobian by eliminating :math:`\delta v = c\,\delta u - r_u`, :math:`\delta a = c\,\delta v - r_v`
(:class:`capelastic.numerics.mechanics.ReducedNewton`).
"""

from __future__ import annotations

import numpy as np

from .axisymmetric_cell import PRIMS, AxisymmetricCell

__all__ = ["AxisymmetricDynamics", "DIAGNOSTICS"]

#: Columns of :meth:`AxisymmetricDynamics.diagnostics` (units in the driver's file spec).
DIAGNOSTICS = ("volume", "free_energy", "kinetic", "dissipation", "vmax", "r_min", "r_max")
_S2 = 1.0 / np.sqrt(2.0)
_H_CS = 1e-30  # complex step


def rate_matrix(F):
    r""":math:`\Lambda(\mathbf F)` (4, 5, ...): :math:`(D_{rr}, D_{zz}, \sqrt2 D_{rz}, D_{\theta\theta}) = \Lambda\dot{\mathbf F}`
    for :math:`\mathbf F = (r_R, r_Z, z_R, z_Z, r/R)` (complex-safe)."""
    A, B, Cc, Dd, a = F
    J2 = A * Dd - B * Cc
    i11, i12, i21, i22 = Dd / J2, -B / J2, -Cc / J2, A / J2
    z = np.zeros_like(A)
    return np.array([[i11, i21, z, z, z],
                     [z, z, i12, i22, z],
                     [_S2 * i12, _S2 * i22, _S2 * i11, _S2 * i21, z],
                     [z, z, z, z, 1.0 / a]])


def _dense(A) -> np.ndarray:
    """A as a dense array (the test-facing Jacobians of a cell on spectral elements are sparse)."""
    return A.toarray() if hasattr(A, "toarray") else A


class AxisymmetricDynamics:
    r"""Inertia, viscosity and the state layout of the full dynamics on one discrete cell.

    Parameters
    ----------
    cell : AxisymmetricCell
        The discrete half cell (its map may be replaced as the thread forms: build a new object).
    Oh : float
        Ohnesorge number :math:`\eta/\sqrt{\rho\gamma h_0}` (>= 0).

    Notes
    -----
    ``y = [u, v, a, p]``: ``u = [b, w]`` the displacement unknowns of the cell, ``v``, ``a`` their
    rates, ``p`` the cell's pressure unknowns; ``mass`` is 1 on ``u, v`` and 0 on ``a, p``.
    """

    def __init__(self, cell: AxisymmetricCell, Oh: float):
        if getattr(cell, "tilt", None) is not None:
            raise ValueError("a tilted cell (tilt=...) is for statics only: the kinetic and viscous terms here use "
                             "the metric of an untilted map")
        self.cell = cell
        self.Oh = float(Oh)
        self.alpha = cell.alpha
        sl = cell.field_slices()
        self.nu = sl["p"].start
        self.np_ = cell.sizes["p"]
        nu = self.nu
        self.n = 3 * nu + self.np_
        self.su, self.sv, self.sa = slice(0, nu), slice(nu, 2 * nu), slice(2 * nu, 3 * nu)
        self.sp = slice(3 * nu, self.n)
        self.mass = np.zeros(self.n)
        self.mass[: 2 * nu] = 1.0
        self.steady_mask = np.zeros(self.n, dtype=np.int64)
        self.steady_mask[self.sv] = 1
        self.steady_mask[self.sa] = 0  # a = dv/dt is tested through f/M of the v rows
        # error and Newton norms on the positions: v is a BDF difference of u (rounding / h)
        self.error_mask = np.zeros(self.n, dtype=np.int64)
        self.error_mask[self.su] = 1
        rb = cell.radial
        self.Vb = cell._rad("b", "e", 0)
        self.Vz = cell._rad("w", "e", 0)
        self.te = rb.t_e[:, None]
        self.cw = cell.weights["e"]
        # the kinetic terms live at the nodes of the unknowns (quadrature points = nodes)
        self.cwb = cell.at_unknowns(self.cw, "b")
        self.cwz = cell.at_unknowns(self.cw, "w")
        nb, nw = cell.sizes["b"], cell.sizes["w"]
        Nb, Nw = cell.shapes["b"][1], cell.shapes["w"][1]
        # indices of the per-s-node radial blocks in u (b: (i, k) -> i Nb + k; w: nb + i Nw + k, k
        # counting the grid's w nodes)
        self._ib = [np.arange(cell.shapes["b"][0]) * Nb + k for k in range(Nb)]
        self._iw = [nb + np.arange(cell.shapes["w"][0]) * Nw + k for k in range(Nw)]
        self.nb, self.nw = nb, nw

    # ------------------------------------------------------------------ layout
    def split(self, y):
        return y[self.su], y[self.sv], y[self.sa], y[self.sp]

    def x_of(self, y) -> np.ndarray:
        """The cell's unknown vector [b, w, p] of a state."""
        return np.concatenate([y[self.su], y[self.sp]])

    def _fields(self, u):
        c = self.cell
        return {"b": u[: self.nb].reshape(c.shapes["b"]), "w": u[self.nb:].reshape(c.shapes["w"])}

    # ------------------------------------------------------------------ pointwise kinetic terms
    def _kinetic_points(self, u, v, a):
        fu, fv, fa = self._fields(u), self._fields(v), self._fields(a)
        return (self.Vb @ fu["b"], self.Vb @ fv["b"], self.Vb @ fa["b"], self.Vz @ fv["w"], self.Vz @ fa["w"])

    def inertia(self, u, v, a) -> np.ndarray:
        r""":math:`\mathrm d_t\partial_{\dot u}\mathcal T - \partial_u\mathcal T` (rows of u)."""
        be, vbe, abe, vwe, awe = self._kinetic_points(u, v, a)
        al, t, cw = self.alpha, self.te, self.cwb
        gb = al * cw * t * (abe / (2 * be) - vbe * vbe / (4 * be * be))
        gw = al * self.cwz * awe
        return np.concatenate([(self.Vb.T @ gb).ravel(), (self.Vz.T @ gw).ravel()])

    def _blocks(self, db, dw=None, invert: bool = False) -> np.ndarray:
        """Dense (nu, nu) matrix of pointwise weights db (b points) and dw (w points): block
        diagonal in s, each radial block inverted if ``invert``."""
        M = np.zeros((self.nu, self.nu))
        inv = np.linalg.inv if invert else (lambda A: A)
        for k, idx in enumerate(self._ib):
            M[np.ix_(idx, idx)] = inv((self.Vb.T * db[:, k]) @ self.Vb)
        if dw is not None:
            for k, idx in enumerate(self._iw):
                M[np.ix_(idx, idx)] = inv((self.Vz.T * dw[:, k]) @ self.Vz)
        return M

    def _mass_weights(self, be):
        """Pointwise weights of the kinetic mass: b points (alpha c t / 2b) and w points (alpha c)."""
        return (self.alpha * self.cwb * self.te / (2 * be),
                np.broadcast_to(self.alpha * self.cwz, self.cwz.shape))

    def mass_inverse(self, u, sparse: bool = False):
        """Inverse of the kinetic mass matrix (block diagonal in s: inverted block by block); a
        scipy CSR matrix if ``sparse`` (its products cost the blocks, not nu^2)."""
        w = self._mass_weights(self.Vb @ self._fields(u)["b"])
        return self._sparse_blocks(*w, invert=True) if sparse else self._blocks(*w, invert=True)

    def _sparse_blocks(self, db, dw, invert: bool = False, size: int | None = None, fmt: str = "csr"):
        """:meth:`_blocks` as a CSR matrix (the radial blocks stacked and inverted at once), of
        ``size`` rows and columns (default nu: the displacement unknowns)."""
        import scipy.sparse as sps

        rows, cols, vals = [], [], []
        for V, d, ib in ((self.Vb, db, self._ib), (self.Vz, dw, self._iw)):
            B = np.einsum("ei,ek,ej->kij", V, d, V)
            if invert:
                B = np.linalg.inv(B)
            idx = np.asarray(ib)
            rows.append(np.broadcast_to(idx[:, :, None], B.shape).ravel())
            cols.append(np.broadcast_to(idx[:, None, :], B.shape).ravel())
            vals.append(B.ravel())
        return sps.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                              shape=(size or self.nu,) * 2).asformat(fmt)

    def inertia_jacobians(self, u, v, a):
        """(d/du, d/dv, d/da) of :meth:`inertia` (dense, block-diagonal in s)."""
        be, vbe, abe, _, _ = self._kinetic_points(u, v, a)
        al, t, cw = self.alpha, self.te, self.cwb
        Ku = self._blocks(al * cw * t * (-abe / (2 * be**2) + vbe**2 / (2 * be**3)))
        Kv = self._blocks(al * cw * t * (-vbe / (2 * be**2)))
        return Ku, Kv, self._blocks(*self._mass_weights(be))

    # ------------------------------------------------------------------ viscous terms
    def _visc_local(self, prims, pv, complex_step: bool = False):
        """Pointwise viscous force in the primitives, (5, ...) -- and its 5x5 velocity Jacobian."""
        kin = self.cell.kinematics_at(prims, "e", order=1)  # the cell's own metric (one path)
        F, dF = kin
        G = np.einsum("df...,fu...->du...", rate_matrix(F), dF)  # D = G d(prims)/dt
        P = np.stack([pv[k] for k in PRIMS])
        D = np.einsum("du...,u...->d...", G, P)
        c = 2 * self.alpha * self.Oh * self.cw
        f = c * np.einsum("du...,d...->u...", G, D)
        if complex_step:
            return f
        Hv = c * np.einsum("du...,dv...->uv...", G, G)
        return f, Hv, D

    def viscous(self, u, v) -> np.ndarray:
        r""":math:`\partial\mathcal R/\partial\dot u` (rows of u)."""
        if self.Oh == 0.0:
            return np.zeros(self.nu)
        c = self.cell
        prims = c.primitives(self._fields(u), "e")
        pv = c.primitive_rates(self._fields(v), "e")
        f, _, _ = self._visc_local(prims, pv)
        out = c.add_primitive_gradient({k: np.zeros(c.shapes[k]) for k in ("b", "w")},
                                       {k: f[i] for i, k in enumerate(PRIMS)})
        return np.concatenate([out["b"].ravel(), out["w"].ravel()])

    def _viscous_hessians(self, u, v, c: float) -> dict:
        r"""Pointwise :math:`\partial f/\partial p + c\,\partial f/\partial\dot p` of the viscous force in
        the primitives (the position part by complex step), keyed (row primitive, column primitive)."""
        cl = self.cell
        prims = cl.primitives(self._fields(u), "e")
        pv = cl.primitive_rates(self._fields(v), "e")
        _, Hv, _ = self._visc_local(prims, pv)
        H = {(PRIMS[i], PRIMS[j]): c * Hv[i, j] for i in range(5) for j in range(5)}
        for j, kj in enumerate(PRIMS):
            pc = {k: (prims[k] + 1j * _H_CS if k == kj else prims[k].astype(complex)) for k in PRIMS}
            fj = self._visc_local(pc, pv, complex_step=True).imag / _H_CS
            for i in range(5):
                H[(PRIMS[i], kj)] = H[(PRIMS[i], kj)] + fj[i]
        return H

    def viscous_jacobians(self, u, v):
        """(d/du, d/dv) of :meth:`viscous` as dense matrices (for tests; the Newton matrix assembles
        their combination once, :meth:`newton_matrix`)."""
        nu = self.nu
        if self.Oh == 0.0:
            return np.zeros((nu, nu)), np.zeros((nu, nu))
        H0 = self._viscous_hessians(u, v, 0.0)
        H1 = self._viscous_hessians(u, v, 1.0)
        Cu = _dense(self.cell.primitive_matrix(H0)[:nu, :nu])
        Cv = _dense(self.cell.primitive_matrix({k: H1[k] - H0[k] for k in H0})[:nu, :nu])
        return Cu, Cv

    def dissipation_points(self, u, v):
        r""":math:`|\mathbf D|^2` at the elastic points."""
        c = self.cell
        prims = c.primitives(self._fields(u), "e")
        pv = c.primitive_rates(self._fields(v), "e")
        _, _, D = self._visc_local(prims, pv)
        return np.sum(D * D, axis=0)

    # ------------------------------------------------------------------ the semi-discrete system
    def momentum(self, y) -> np.ndarray:
        """Momentum rows (inertia + viscous + elastic/pressure/capillary forces) and constraint rows."""
        u, v, a, p = self.split(y)
        R = self.cell.residual(np.concatenate([u, p]))
        mom = self.inertia(u, v, a) + self.viscous(u, v) + R[: self.nu]
        return mom, R[self.nu:]

    def constraint(self, y):
        """The constraint rows (J - 1 per pressure mode) at y, or None outside the domain."""
        try:
            with np.errstate(divide="raise", over="raise", invalid="raise"):
                return self.cell.constraint_rows(self.x_of(y))
        except (FloatingPointError, ZeroDivisionError, ValueError):
            return None

    def filtered(self, y, order: int = 36) -> np.ndarray:
        r"""y with the exponential filter :math:`e^{-36 (m/N)^{36}}` applied to the axial
        cosine/sine coefficients of u, v, a (it changes modes above ~0.8 N only: by 3e-5 at 0.75 N,
        by 1 - e^{-36} at N)."""
        c = self.cell
        g = c.grid
        out = y.copy()
        sig_c, sig_s = g.filter_factors(1.0, 36.0, order)
        for sl in (self.su, self.sv, self.sa):
            f = self._fields(y[sl])
            b = g.even_series(f["b"].T, end=0.5 if sl is self.su else 0.0) * sig_c[:, None]
            w = g.odd_series(f["w"].T) * sig_s[:, None]
            out[sl] = np.concatenate([g.even_values(b).T.ravel(), g.odd_values(w).T.ravel()])
        return out

    def rhs(self, y, out) -> int:
        """``out = f(y)`` of ``M dy/dt = f(y)``; 0 if y is outside the equations' domain."""
        try:
            with np.errstate(divide="raise", over="raise", invalid="raise"):
                mom, con = self.momentum(y)
        except (FloatingPointError, ZeroDivisionError, ValueError):
            return 0
        if not (np.all(np.isfinite(mom)) and np.all(np.isfinite(con))):
            return 0
        out[self.su] = y[self.sv]
        out[self.sv] = y[self.sa]
        out[self.sa] = -mom
        out[self.sp] = -con
        return 1

    def jacobian_blocks(self, y):
        """(K_u, K_v, M_a, R_p, G_u) at y: derivatives of the momentum rows with respect to u, v,
        a, p and of the constraint rows with respect to u (the p-p block is zero).  Dense, for
        tests: the time stepper uses :meth:`newton_matrix`."""
        u, v, a, p = self.split(y)
        nu = self.nu
        Jc = _dense(self.cell.jacobian(np.concatenate([u, p])))
        Iu, Iv, M = self.inertia_jacobians(u, v, a)
        Cu, Cv = self.viscous_jacobians(u, v)
        return Jc[:nu, :nu] + Iu + Cu, Iv + Cv, M, Jc[:nu, nu:], Jc[nu:, :nu]

    def newton_matrix(self, y, c: float):
        r"""The reduced Newton matrix :math:`[[K_u + cK_v + c^2M_a, R_p], [G_u, 0]]` at y, assembled
        in one pass (elastic, pressure, capillary and viscous terms share the quadrature), and
        ``apply(r_u, r_v)`` :math:`= K_v r_u + M_a(c\,r_u + r_v)` (matrix-free: the viscous force is
        linear in the velocity, the kinetic terms pointwise)."""
        u, v, a, p = self.split(y)
        cl = self.cell
        loc = cl._local(np.concatenate([u, p]), 2)
        if self.Oh > 0.0:
            He = loc["e"]["H"]
            for key, val in self._viscous_hessians(u, v, c).items():
                He[key] = He[key] + val if key in He else val
        A = cl._assemble(loc)
        be, vbe, abe, _, _ = self._kinetic_points(u, v, a)
        al, t, cw = self.alpha, self.te, self.cwb
        mb, mw = self._mass_weights(be)
        ivb = al * cw * t * (-vbe / (2 * be**2))
        db = al * cw * t * (-abe / (2 * be**2) + vbe**2 / (2 * be**3)) + c * ivb + c * c * mb
        nu = self.nu
        if cl.sparse:
            A = (A + self._sparse_blocks(db, c * c * mw, size=A.shape[0], fmt="csc")).tocsc()
        else:
            A[:nu, :nu] += self._blocks(db, c * c * mw)

        def apply(ru, rv):
            fr, fz = self._fields(ru), self._fields(c * ru + rv)
            gb = self.Vb.T @ (ivb * (self.Vb @ fr["b"]) + mb * (self.Vb @ fz["b"]))
            gw = self.Vz.T @ (mw * (self.Vz @ fz["w"]))
            out = np.concatenate([gb.ravel(), gw.ravel()])
            return out + self.viscous(u, ru) if self.Oh > 0.0 else out

        return A, apply

    # ------------------------------------------------------------------ diagnostics
    def surface_radius(self, y, s):
        """Current surface radius r(R = 1) at computational coordinates s (spectral interpolant)."""
        c = self.cell
        bs = self._fields(y[self.su])["b"][-1]  # the last b node is the surface t = 1
        b = c.grid.eval_even(c.grid.even_series(bs, end=0.5), s)
        if not np.all(b > 0):
            from ..errors import ConvergenceError

            raise ConvergenceError(
                f"the surface radius interpolated between the nodes is not real (min b = {np.min(b):.3g}): the "
                f"axial grid (N = {c.grid.N}) does not resolve the thread; raise N or lower space_tol",
                {"N": c.grid.N, "b_min": float(np.min(b))})
        return np.sqrt(2 * b)

    def diagnostics(self, y) -> np.ndarray:
        r"""(volume, free energy, kinetic energy, dissipation rate, max speed, r_min, r_max) over one
        full period, in the units of the slender run (:math:`\pi h_0^3`, :math:`\pi\gamma h_0^2`,
        :math:`\pi\gamma h_0^2/\tau`, :math:`\sqrt{\gamma/\rho h_0}`, :math:`h_0`)."""
        c = self.cell
        u, v, a, p = self.split(y)
        x = np.concatenate([u, p])
        parts = c.energy_parts(x)
        g = c.grid
        rep = 2 * np.pi / g.span  # copies of the computed interval per period: 2 (half cell) or 1
        to_full = 2.0 * rep / self.alpha  # computed interval, per 2 pi, mu h0^3 -> period, per pi, gamma h0^2
        be, vbe, _, vwe, _ = self._kinetic_points(u, v, a)
        kin = rep * float(np.sum(self.cwb * self.te * vbe**2 / (2 * be)) + np.sum(self.cwz * vwe**2))
        diss = 4.0 * rep * self.Oh * float(np.sum(self.cw * self.dissipation_points(u, v))) if self.Oh > 0 else 0.0
        fl = c.unpack(x)
        # volume per period / pi = rep int_0^span 2 q z_s ds at t = 1 (q = b there)
        ps = c.primitives(fl, "s")
        vol = rep * float(np.sum(g.weights * 2 * ps["b"][0] * ps["zs"][0]))
        fv = self._fields(v)
        tb = c.radial.t_b[:, None]
        vr = np.sqrt(tb) * np.abs(fv["b"]) / np.sqrt(2 * fl["b"])
        vmax = float(max(np.max(vr), np.max(np.abs(fv["w"]), initial=0.0)))
        r_lo, r_hi = self.surface_extrema(y)
        return np.array([vol, to_full * (parts["elastic"] + parts["surface"]), kin, diss, vmax, r_lo, r_hi])

    def surface_extrema(self, y) -> tuple:
        r"""(min, max) of the current surface radius, located, not sampled: the extreme samples of
        4N + 1 points, then Newton on :math:`\partial_s b = 0` of the surface's spectral interpolant
        within one sample spacing of them.  A sampled value alone is off by
        :math:`\tfrac12|h''|\,\delta z^2` wherever the extremum lies between samples (measured: 2.3e-4
        on a full period at N = 32, where a bead sits anywhere; on a half cell the extrema lie on the
        mirror planes, which are samples).  The located value is kept only where it is more extreme
        than the sample (never worse).  On a whole period (``ends="none"``) s = 0 and s = span are
        one point: the window around an extreme sample wraps through it (an extremum just before
        s = span would otherwise be cut off by a window clipped at s = 0)."""
        c = self.cell
        g = c.grid
        bs = self._fields(y[self.su])["b"][-1]
        coef = g.even_series(bs, end=0.5)
        periodic = c.ends == "none"
        ss = np.linspace(0.0, g.span, 4 * g.N + 1)
        r = self.surface_radius(y, ss)
        ds = ss[1] - ss[0]

        def at(s, d=0):  # the interpolant at s (taken modulo the period on a whole period)
            return float(g.eval_even(coef, np.array([np.mod(s, g.span) if periodic else s]), d)[0])

        out = []
        for j, sign in ((int(np.argmin(r)), -1.0), (int(np.argmax(r)), 1.0)):
            lo, hi = (ss[j] - ds, ss[j] + ds) if periodic else (max(ss[j] - ds, 0.0), min(ss[j] + ds, g.span))
            s = ss[j]
            for _ in range(30):
                d1, d2 = at(s, 1), at(s, 2)
                if d2 == 0.0 or not np.isfinite(d1 / d2):
                    break
                s_new = min(max(s - d1 / d2, lo), hi)
                if abs(s_new - s) <= 1e-15 * g.span:
                    s = s_new
                    break
                s = s_new
            bv = at(s) if np.isfinite(s) else -1.0
            rs = float(np.sqrt(2 * bv)) if bv > 0 else float(r[j])
            out.append(sign * max(sign * rs, sign * float(r[j])))
        return out[0], out[1]

    def axial_momentum(self, y) -> float:
        r"""Total axial momentum of the computed interval, :math:`\alpha\int\dot z\,R\,\mathrm dR\,\mathrm dZ`
        (per 2 pi, units of the momentum rows): zero by construction on a half cell; conserved on a
        full-period cell (the discrete energy is invariant under axial translation w -> w + c)."""
        _, _, _, vwe, _ = self._kinetic_points(*self.split(y)[:3])
        return float(self.alpha * np.sum(self.cwz * vwe))

    # ------------------------------------------------------------------ states
    def perturbed_state(self, amplitude: float, coefficients, phases=None) -> np.ndarray:
        r"""An exactly incompressible perturbed cylinder at rest on a *uniform* map:
        :math:`r = R\rho(Z)`, :math:`z = \int_0^Z\rho^{-2}`, :math:`\rho^{-2} = 1 - a\,p(Z)` with
        :math:`p = \sum_m c_m\cos(2\pi m Z/L)` (zero mean: the period stays L), so
        :math:`h^2 = 1 + a p + O(a^2)` as in the slender ``evolve``.  On the uniform map
        :math:`2\pi m Z/L = m s` and, on the Fourier grid, the discrete J is 1 at every node exactly.

        A clamped cell (``ends="clamp"``) needs :math:`p = 0` at the clamp (r = R there): the mode
        :math:`\cos((K+1)s)` above the highest one given is added with the coefficient that makes
        :math:`p(\pi) = 0` (the mean stays zero), and p is scaled back to max |p| = 1 (so that
        ``amplitude < 1`` keeps :math:`h^2 = 1/(1 - a p)` finite: mode 1 alone would reach 2).  On
        its polynomial grid the discrete J is 1 only to the grid's truncation error: the caller
        projects the state onto the constraint.

        On a full-period cell (``ends="none"``) ``phases`` :math:`\varphi_m` shift the modes,
        :math:`p = \sum_m c_m\cos(ms + \varphi_m)` (s = 2 pi Z/L): a start without mirror symmetry."""
        c = self.cell
        L = c.L
        if np.ptp(c.dZk) > 1e-12 * np.max(c.dZk):
            raise ValueError("perturbed_state needs a cell on the uniform map (AxialMap.uniform): on another map "
                             "the state would not be exactly incompressible")
        cm = np.asarray(coefficients, dtype=float)
        if c.ends == "clamp":
            K = len(cm)
            end = float(np.sum(cm * (-1.0) ** np.arange(1, K + 1)))
            cm = np.append(cm, end * (-1.0) ** K)
            ss = np.linspace(0.0, np.pi, 2001)
            cm = cm / max(np.max(np.abs(np.cos(np.outer(ss, np.arange(1, K + 2))) @ cm)), 1e-300)
        m = np.arange(1, len(cm) + 1)
        g = c.grid
        s = g.s
        ph = np.zeros(len(cm)) if phases is None else np.asarray(phases, dtype=float)
        if phases is not None and c.ends != "none":
            raise ValueError("phases need a full-period cell (ends='none'): a half cell is mirror-symmetric")
        pz = np.cos(np.outer(s, m) + ph) @ cm
        b = np.tile((1.0 / (2.0 * (1.0 - amplitude * pz)))[g.even_nodes], (c.shapes["b"][0], 1))
        w = -amplitude * ((np.sin(np.outer(s, m) + ph) - np.sin(ph)) @ (cm * L / (2 * np.pi * m)))
        w = np.tile(w[g.odd_nodes], (c.shapes["w"][0], 1))
        x0 = c.uniform_state()
        y = np.zeros(self.n)
        y[self.su] = np.concatenate([b.ravel(), w.ravel()])
        y[self.sp] = x0[self.nu:]
        return y

r"""The full axisymmetric elastocapillary thread, linearised about the stress-free cylinder.

Physics only (no solver imports): from the material's :math:`W(I_1, I_2)` sympy derives the
tangent of the Cauchy stress of an axisymmetric deformation (via
:func:`capelastic.materials.stresses`), codegen compiles it into one small numba kernel, and the
model assembles the Chebyshev-collocation pencil of the linearised paper equations.

Linearised problem (paper ``equ1``, ``equ2``, ``eq:numstress``, ``stress_bc``, ``kin_bc``, ``axis``)
-----------------------------------------------------------------------------------------------------
Units: lengths :math:`h_0`, stresses :math:`\gamma/h_0`, time :math:`\sqrt{\rho h_0^3/\gamma}`, so the
shear modulus is :math:`1/\alpha` and the viscosity :math:`\mathrm{Oh}`.  About the uniform cylinder
of radius 1 at rest (stress :math:`-\mathbf I`, i.e. the capillary pressure), a displacement
:math:`\mathbf u` with :math:`\mathbf F = \mathbf I + \varepsilon\nabla\mathbf u` and velocity
:math:`\mathbf v = \partial_t\mathbf u` give

.. math::
    \partial_t \mathbf v = \nabla\cdot\boldsymbol\sigma, \qquad \nabla\cdot\mathbf u = 0, \qquad
    \boldsymbol\sigma = -p\mathbf I + \mathrm{Oh}(\nabla\mathbf v + \nabla\mathbf v^T)
    + \frac{1}{\alpha}\,\frac{\mathrm d}{\mathrm d\varepsilon}\boldsymbol\sigma_W(\mathbf I
    + \varepsilon\nabla\mathbf u)\Big|_{\varepsilon = 0},

where :math:`\boldsymbol\sigma_W = 2W_1\mathbf B - 2W_2\mathbf B^{-1}` (units of :math:`\mu`).  For
every isotropic incompressible law the tangent is :math:`\mu_0(\nabla\mathbf u + \nabla\mathbf u^T)
+ \lambda_W(\nabla\cdot\mathbf u)\mathbf I` with :math:`\mu_0 = 2(W_1 + W_2) = 1`; the
:math:`\lambda_W` part vanishes with :math:`\nabla\cdot\mathbf u = 0` (it is kept in the operator and
killed by the collocated continuity equation, so nothing assumes :math:`\mu_0 = 1`).  Normal modes

.. math:: u_r = U(r)\cos qz\,e^{\omega t},\quad u_z = W(r)\sin qz\,e^{\omega t},\quad
          p = P(r)\cos qz\,e^{\omega t},\quad \mathbf v = \omega\mathbf u

with the free surface :math:`h = 1 + \eta\cos qz\,e^{\omega t}`, :math:`\eta = U(1)` (``kin_bc``
integrated once), satisfy at :math:`r = 1` the linearised ``stress_bc``

.. math:: \sigma_{rr} = (1 - q^2)\,\eta, \qquad \sigma_{rz} = 0,

(:math:`\delta\kappa = -(1 - q^2)\eta`), and on the axis the parity conditions ``axis`` (``U``,
``V_r`` odd, ``W``, ``V_z``, ``P`` even), built into the grid of :class:`capelastic.spectral.RadialGrid`.

Companion linearisation of the quadratic eigenproblem (inertia :math:`\omega^2`, viscosity
:math:`\omega`, elasticity :math:`\omega^0`): unknowns :math:`x = (U, W, P, V_r, V_z)` and
:math:`A x = \omega B x` with the rows :math:`V = \omega U` and :math:`\omega V = \nabla\cdot\sigma`;
continuity and boundary rows have zero rows in ``B`` (infinite eigenvalues, filtered by the solver).
For the inviscid liquid (``Oh = 0``, ``alpha = inf``) the tangential condition is void and the
axial momentum equation is kept at the surface instead.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np
import sympy as sp

from .. import codegen
from ..validation import check_alpha, check_Oh  # noqa: F401  (check_Oh re-exported)
from ..errors import MaterialError
from ..materials import axisymmetric_gradient, stresses
from ..numerics.chebyshev import RadialGrid, radial_grid
from .base import Model, Physics

#: Symbols of the axisymmetric deformation gradient (rows r, theta, z; columns R, Theta, Z).
rR_, rZ_, zR_, zZ_, rr_ = sp.symbols("rR rZ zR zZ r_over_R", real=True)
F_SYMBOLS = (rR_, rZ_, zR_, zZ_, rr_)
#: Displacement-gradient symbols G = grad u (G_rr, G_rz, G_zr, G_zz, G_tt) and the small parameter.
G_SYMBOLS = sp.symbols("G_rr G_rz G_zr G_zz G_tt", real=True)
eps_ = sp.Symbol("epsilon", real=True)
alpha_a_ = sp.Symbol("alpha", positive=True)
#: Stress components returned by the tangent, in this order.
STRESS_COMPONENTS = ("rr", "tt", "zz", "rz")
#: Gradient components (cos-group: rr, zz, tt; sin-group: rz, zr) in the order of F_SYMBOLS.
GRAD_COMPONENTS = ("rr", "rz", "zr", "zz", "tt")

#: Stress-free reference state: F = I.
_IDENTITY_F = (1.0, 0.0, 0.0, 1.0, 1.0)


def check_alpha_axisym(alpha) -> float:
    """alpha = gamma/(mu h0) in (0, inf]; inf is the liquid."""
    return check_alpha(alpha, allow_inf=True)


#: Largest axial wavenumber of the full linear stability (units 1/h0): a wavelength of 6e-4 h0, far
#: below any continuum length; beyond it the branch continuation from small q costs minutes (q = 1e4:
#: about a minute) for a number of no physical use.
Q_MAX = 1e4


def check_q(q) -> np.ndarray:
    """Axial wavenumbers: real, 0 < q <= Q_MAX (array)."""
    from ..validation import real_array

    qa = real_array("q", q)
    bad = ~(np.isfinite(qa) & (qa > 0) & (qa <= Q_MAX))
    if np.any(bad):
        raise ValueError(f"q={float(qa[bad].ravel()[0])!r} is outside the admissible range 0 < q <= {Q_MAX:g}")
    return qa


class AxisymmetricPhysics(Physics):
    """Symbolic derivations of the full axisymmetric model (shared per energy structure)."""

    @cached_property
    def stress_expr(self) -> sp.Matrix:
        r"""Cauchy stress :math:`\sigma_W(\mathbf F)` (units mu, pressure excluded) of an axisymmetric F."""
        self.note("stress")
        F = axisymmetric_gradient(*F_SYMBOLS)
        sigma, _, _, _ = stresses(self.energy.elastic.material, F, sp.Integer(0))
        return sigma

    @cached_property
    def invariants_expr(self) -> tuple:
        r""":math:`(I_1, I_2)` of the axisymmetric F as expressions of ``F_SYMBOLS``."""
        F = axisymmetric_gradient(*F_SYMBOLS)
        C = F.T * F
        i1 = C.trace()
        return sp.expand(i1), sp.expand((i1**2 - (C * C).trace()) / 2)

    @cached_property
    def constitutive_exprs(self) -> tuple:
        r"""``(W, P, dP)``: the strain energy of an axisymmetric F, its plain gradient
        :math:`P_i = \partial W/\partial F_i` (the elastic first Piola-Kirchhoff components
        :math:`P_{rR}, P_{rZ}, P_{zR}, P_{zZ}, P_{\theta\Theta}`, the pressure excluded) and
        :math:`\partial P_i/\partial F_j`, for ``F_SYMBOLS`` (units mu).  With the pressure as the
        Lagrange multiplier of :math:`J = 1` in :math:`\int[W - p(J-1)]` the full stress is
        :math:`P - p\,\partial J/\partial F` (for I2-dependent laws this p differs from the one of
        :func:`capelastic.materials.stresses` by :math:`2W_2 I_2`; the Cauchy stress is the same)."""
        self.note("constitutive")
        from ..materials import I1, I2

        i1, i2 = self.invariants_expr
        W = self.energy.elastic.material.energy_expr().subs({I1: i1, I2: i2})
        P = tuple(sp.diff(W, f) for f in F_SYMBOLS)
        dP = tuple(tuple(sp.diff(Pi, f) for f in F_SYMBOLS) for Pi in P)
        return W, P, dP

    @cached_property
    def domain_F_expr(self):
        """The material's domain constraint (> 0 where W is defined) for an axisymmetric F, or None."""
        from ..materials import I1, I2

        g = self.energy.elastic.material.domain_expr()
        if g is None:
            return None
        i1, i2 = self.invariants_expr
        return g.subs({I1: i1, I2: i2})

    @cached_property
    def tangent_expr(self) -> tuple:
        r""":math:`\partial\sigma_{ab}/\partial F_k`: tuple of 4 x 5 expressions of ``F_SYMBOLS``,
        components ``STRESS_COMPONENTS`` x ``F_SYMBOLS`` (row-major)."""
        self.note("tangent")
        s = self.stress_expr
        comps = [s[0, 0], s[1, 1], s[2, 2], s[0, 2]]
        return tuple(sp.diff(c, f) for c in comps for f in F_SYMBOLS)


def _build_tangent(ph: AxisymmetricPhysics):
    return [codegen.Kernel("dsigma", ph.tangent_expr, F_SYMBOLS)]


def _build_constitutive(ph: AxisymmetricPhysics):
    W, P, dP = ph.constitutive_exprs
    g = ph.domain_F_expr
    outs = (W, *P, *[e for row in dP for e in row], g if g is not None else sp.Float(1.0))
    return [codegen.Kernel("constitutive", outs, F_SYMBOLS, True)]


class AxisymmetricModel(Model):
    r"""Full axisymmetric thread (paper, section "Numerical solution").

    Parameters
    ----------
    material : Material or Energy
        Any incompressible isotropic law; its linearisation is derived by sympy.
    alpha : float
        Elastocapillary number :math:`\gamma/(\mu h_0)`, ``0 < alpha <= inf`` (inf: a liquid).

    Notes
    -----
    Linear stability: ``growth_rate``, ``spectrum``, ``eigenmode``, ``fastest_mode`` and
    ``marginal_alpha`` are shorthands (attached by :mod:`capelastic`) for
    :mod:`capelastic.solvers.axisymmetric.stability`; the model itself never imports a solver.
    """

    KERNEL_KINDS = {"tangent": _build_tangent, "constitutive": _build_constitutive}
    SHAPED_BY = ("capelastic.models.axisymmetric", "capelastic.models.base", "capelastic.materials._kinematics",
                 "capelastic.materials._base", "capelastic.materials._laws")
    PHYSICS = AxisymmetricPhysics
    NAME = "axisym"
    ALLOW_INF_ALPHA = True

    def _alpha_value(self) -> float:
        return self.alpha if math.isfinite(self.alpha) else 0.0

    @property
    def inv_alpha(self) -> float:
        """Shear modulus in units gamma/h0 (0 for the liquid)."""
        return 0.0 if math.isinf(self.alpha) else 1.0 / self.alpha

    @property
    def stress_expr(self):
        return self.physics.stress_expr

    @property
    def tangent_expr(self):
        return self.physics.tangent_expr

    def linearised_stress_expr(self) -> sp.Matrix:
        r"""The paper's route, symbolically: :math:`\mathrm d\sigma(\mathbf I + \varepsilon\mathbf G)/
        \mathrm d\varepsilon` at :math:`\varepsilon = 0`, a 3 x 3 matrix linear in ``G_SYMBOLS``."""
        self.physics.note("linearised_stress")
        Grr, Grz, Gzr, Gzz, Gtt = G_SYMBOLS
        F = axisymmetric_gradient(1 + eps_ * Grr, eps_ * Grz, eps_ * Gzr, 1 + eps_ * Gzz, 1 + eps_ * Gtt)
        sigma, _, _, _ = stresses(self.material, F, sp.Integer(0))
        return sigma.diff(eps_).subs(eps_, 0)

    # ------------------------------------------------------------------ kernels
    def tangent(self, F0=_IDENTITY_F) -> np.ndarray:
        r"""Numerical :math:`\partial\sigma_{ab}/\partial F_k` at ``F0`` (units mu), shape (4, 5)."""
        k = self.kernels("tangent")
        return np.array(k.dsigma(*[float(v) for v in F0], self.par)).reshape(4, 5)

    def constitutive(self, F, energy: bool = False):
        r"""Vectorised constitutive law of the material: ``(P, dP)`` (and ``W`` with ``energy``) at
        the N deformation gradients ``F`` (shape (5, N), components ``F_SYMBOLS``); P (5, N),
        dP (5, 5, N), units mu.  Generated from W by sympy and compiled (kind ``"constitutive"``).

        Raises AdmissibilityError where F is outside the material's domain (e.g. Gent beyond
        locking), naming the first such point.
        """
        from ..codegen.abi import eval_array
        from ..errors import AdmissibilityError

        F = np.ascontiguousarray(F, dtype=np.float64)
        if F.ndim != 2 or F.shape[0] != 5:
            raise ValueError(f"F must have shape (5, N), got {F.shape}")
        ks = self.kernels("constitutive")
        out = eval_array(ks.address("constitutive"), F, self.par, 32)
        g = out[31]
        bad = ~(g > 0) | ~np.all(np.isfinite(out[:31]), axis=0)
        if bad.any():
            j = int(np.argmax(bad))
            raise AdmissibilityError(
                f"{self.material!r}: deformation outside the material's domain at {int(bad.sum())} of {F.shape[1]} "
                f"points (first: F = {dict(zip([s.name for s in F_SYMBOLS], F[:, j].round(6)))}, constraint {g[j]!r})")
        P = out[1:6]
        dP = out[6:31].reshape(5, 5, -1)
        return (P, dP, out[0]) if energy else (P, dP)

    @cached_property
    def stiffness(self) -> np.ndarray:
        r"""Linear map from :math:`\nabla\mathbf u` to :math:`\delta\sigma` about the stress-free state,
        ``C[a, k]`` for a in ``STRESS_COMPONENTS`` and k in ``GRAD_COMPONENTS`` (units mu).

        With :math:`\mathbf F = \mathbf I + \varepsilon\mathbf G` the chain rule gives
        :math:`\delta\sigma = \sum_k \partial\sigma/\partial F_k\, G_k`.  Raises MaterialError if the
        tangent couples the cos- and sin-families of an axisymmetric mode (not isotropic).
        """
        C = self.tangent(_IDENTITY_F)
        scale = max(1.0, float(np.max(np.abs(C))))
        cos_rows, sin_rows = [0, 1, 2], [3]
        cos_cols, sin_cols = [0, 3, 4], [1, 2]
        off = max(np.max(np.abs(C[np.ix_(cos_rows, sin_cols)])), np.max(np.abs(C[np.ix_(sin_rows, cos_cols)])))
        if off > 1e-12 * scale:
            raise MaterialError(
                f"{type(self.material).__name__}: the linearised stress couples normal and shear parts "
                f"(coefficient {off:.3g}); an isotropic material is required")
        return C

    @property
    def shear_modulus(self) -> float:
        r"""Initial shear modulus from the tangent, :math:`\partial\sigma_{rz}/\partial G_{rz}` (units mu)."""
        return float(self.stiffness[3, 1])

    # ------------------------------------------------------------------ operators
    def grid(self, n: int) -> RadialGrid:
        return radial_grid(n)

    @staticmethod
    def _stress_ops(C, g: RadialGrid, q: float):
        """Stress amplitudes (S_rr, S_tt, S_zz, S_rz) as (n, 2n) matrices acting on [U; w], the
        axial field ``w`` in the offset basis of :attr:`RadialGrid.Te` (W = Te @ w)."""
        n = g.n
        I = np.eye(n)
        Z = np.zeros((n, n))
        Rinv = np.diag(1.0 / g.r)
        # Gradient amplitudes in GRAD_COMPONENTS order, each (n, 2n) on [U, w].
        grads = [
            np.hstack([g.Do, Z]),         # G_rr = U'       (even)
            np.hstack([-q * I, Z]),       # G_rz = d_z u_r  (sin: -q U, odd)
            np.hstack([Z, g.DeT]),        # G_zr = W'       (sin, odd)
            np.hstack([Z, q * g.Te]),     # G_zz = q W      (even)
            np.hstack([Rinv, Z]),         # G_tt = U / r    (even)
        ]
        out = []
        for a in range(4):
            S = np.zeros((n, 2 * n))
            for k in range(5):
                if C[a, k] != 0.0:  # structural zeros of the tangent cost nothing
                    S += C[a, k] * grads[k]
            out.append(S)
        return out

    @staticmethod
    def _divergence(S, g: RadialGrid, q: float):
        r"""Amplitudes of :math:`(\nabla\cdot\sigma)_r` (cos) and :math:`(\nabla\cdot\sigma)_z` (sin)."""
        Srr, Stt, Szz, Srz = S
        Rinv = 1.0 / g.r[:, None]
        div_r = g.De @ Srr + q * Srz + Rinv * (Srr - Stt)
        div_z = g.Do @ Srz + Rinv * Srz - q * Szz
        return div_r, div_z

    @staticmethod
    def _newtonian():
        C = np.zeros((4, 5))
        C[0, 0] = 2.0  # 2 v_r'
        C[1, 4] = 2.0  # 2 v_r / r
        C[2, 3] = 2.0  # 2 d_z v_z
        C[3, 1] = C[3, 2] = 1.0
        return C

    #: Unknowns of the pencil, in order, with their parity about the axis.
    FIELDS = (("U", "odd"), ("W", "even"), ("P", "even"), ("Vr", "odd"), ("Vz", "even"),
              ("Trr", "even"), ("Trz", "odd"))

    #: Fields stored in the offset basis (value at r = 1, then deviations from it).
    OFFSET_FIELDS = ("W", "Vz", "Trr")

    def operators(self, q: float, Oh: float, n: int):
        r"""Collocation pencil :math:`(A, B)` of size ``7n`` at wavenumber ``q``: :math:`A x = \omega B x`.

        Unknowns :math:`x = (U, W, P, V_r, V_z, T_{rr}, T_{rz})` on the radial grid (``r[0] = 1``),
        with the total stresses :math:`T_{rr} = -P + \alpha^{-1}S^e_{rr}(U, W) + \mathrm{Oh}\,S^v_{rr}(V)`
        and :math:`T_{rz}` as unknowns, so that only first derivatives appear (condition number
        ~ n^2 instead of n^4 for a second-order form) and the surface conditions are Dirichlet rows:

        .. math:: T_{rr}(1) = (1 - q^2)U(1), \qquad T_{rz}(1) = 0 .

        Rows: :math:`V = \omega u` (2n), the definitions of :math:`T_{rr}, T_{rz}` (2n), momentum
        :math:`\omega V_r = T_{rr}' + qT_{rz} + (T_{rr} - T_{\theta\theta})/r`,
        :math:`\omega V_z = T_{rz}' + T_{rz}/r - qT_{zz}` (2n, surface rows replaced by the boundary
        conditions) and continuity :math:`U' + U/r + qW = 0` (n, every point; on :math:`V` for a liquid).
        """
        g = self.grid(n)
        q = float(q)
        Oh = check_Oh(Oh)
        ia = self.inv_alpha
        N = 7 * n
        A = np.zeros((N, N))
        B = np.zeros((N, N))
        cU, cW, cP, cVr, cVz, cTrr, cTrz = (slice(k * n, (k + 1) * n) for k in range(7))
        cUW, cV = slice(0, 2 * n), slice(3 * n, 5 * n)
        rVr, rVz, rDrr, rDrz, rMr, rMz, rC = (slice(k * n, (k + 1) * n) for k in range(7))
        I = np.eye(n)
        Te = g.Te  # even fields W, V_z, T_rr in the offset basis (see RadialGrid)
        Rinv = np.diag(1.0 / g.r)
        liquid = ia == 0.0
        if not liquid:
            # companion rows: V = omega u
            A[rVr, cVr] = I
            B[rVr, cU] = I
            A[rVz, cVz] = Te
            B[rVz, cW] = Te
        else:
            # A liquid has no reference state: only the surface displacement eta = U(1) is an
            # unknown (omega eta = V_r(1), kin_bc); U(r < 1) = W = 0 are placeholders (infinite
            # eigenvalues).  Without this, K = Oh omega vanishes at omega = 0 for every
            # displacement field, a spurious, infinitely degenerate eigenvalue on the branch at q = 1.
            A[rVr, cU] = I
            A[rVr.start, cU.start] = 0.0
            A[rVr.start, cVr.start] = 1.0
            B[rVr.start, cU.start] = 1.0
            A[rVz, cW] = I
        Se = self._stress_ops(self.stiffness, g, q)
        Sv = self._stress_ops(self._newtonian(), g, q)
        # definitions of the total stresses (pressure, elastic, viscous)
        A[rDrr, cTrr] = Te
        A[rDrr, cP] = I
        A[rDrr, cUW] = -ia * Se[0]
        A[rDrr, cV] = -Oh * Sv[0]
        A[rDrz, cTrz] = I
        A[rDrz, cUW] = -ia * Se[3]
        A[rDrz, cV] = -Oh * Sv[3]
        # r-momentum: omega V_r = Trr' + q Trz + (Trr - Ttt)/r,  Ttt = -P + ia Se_tt + Oh Sv_tt
        A[rMr, cTrr] = g.DeT + Rinv @ Te
        A[rMr, cTrz] = q * I
        A[rMr, cP] = Rinv
        A[rMr, cUW] = -ia * (Rinv @ Se[1])
        A[rMr, cV] = -Oh * (Rinv @ Sv[1])
        B[rMr, cVr] = I
        # z-momentum: omega V_z = Trz' + Trz/r - q Tzz,  Tzz = -P + ia Se_zz + Oh Sv_zz
        A[rMz, cTrz] = g.Do + Rinv
        A[rMz, cP] = q * I
        A[rMz, cUW] = -q * ia * Se[2]
        A[rMz, cV] = -q * Oh * Sv[2]
        B[rMz, cVz] = Te
        # continuity on the displacement (V = omega u carries it to the velocity); collocated at
        # every point, so the lambda_W (div u) I part of the tangent vanishes identically.
        if not liquid:
            A[rC, cU] = g.Do + Rinv
            A[rC, cW] = q * Te
        else:
            A[rC, cVr] = g.Do + Rinv
            A[rC, cVz] = q * Te
        # surface r = 1 (grid index 0): normal and tangential stress (stress_bc)
        r0 = rMr.start
        A[r0, :] = 0.0
        B[r0, :] = 0.0
        A[r0, cTrr.start] = 1.0
        A[r0, cU.start] = -(1.0 - q * q)        # delta kappa = -(1 - q^2) eta, eta = U(1)
        if ia != 0.0 or Oh != 0.0:
            t0 = rMz.start
            A[t0, :] = 0.0
            B[t0, :] = 0.0
            A[t0, cTrz.start] = 1.0
        return A, B

    def static_operators(self, q: float, n: int):
        r"""Pencil of the neutral (``omega = 0``) problem in :math:`\lambda = 1/\alpha`:
        :math:`(A_0 + \lambda A_1) x = 0`, :math:`x = (U, W, P, T_{rr}, T_{rz})` (first-order form
        of :meth:`operators` without velocities); the marginal curve is :math:`\alpha = 1/\lambda`."""
        g = self.grid(n)
        q = float(q)
        N = 5 * n
        A0 = np.zeros((N, N))
        A1 = np.zeros((N, N))
        cU, cW, cP, cTrr, cTrz = (slice(k * n, (k + 1) * n) for k in range(5))
        cUW = slice(0, 2 * n)
        rDrr, rDrz, rMr, rMz, rC = (slice(k * n, (k + 1) * n) for k in range(5))
        I = np.eye(n)
        Rinv = np.diag(1.0 / g.r)
        Se = self._stress_ops(self.stiffness, g, q)
        A0[rDrr, cTrr] = g.Te
        A0[rDrr, cP] = I
        A1[rDrr, cUW] = -Se[0]
        A0[rDrz, cTrz] = I
        A1[rDrz, cUW] = -Se[3]
        A0[rMr, cTrr] = g.DeT + Rinv @ g.Te
        A0[rMr, cTrz] = q * I
        A0[rMr, cP] = Rinv
        A1[rMr, cUW] = -(Rinv @ Se[1])
        A0[rMz, cTrz] = g.Do + Rinv
        A0[rMz, cP] = q * I
        A1[rMz, cUW] = -q * Se[2]
        A0[rC, cU] = g.Do + Rinv
        A0[rC, cW] = q * g.Te
        for r0, col, extra in ((rMr.start, cTrr.start, True), (rMz.start, cTrz.start, False)):
            A0[r0, :] = 0.0
            A1[r0, :] = 0.0
            A0[r0, col] = 1.0
            if extra:
                A0[r0, cU.start] = -(1.0 - q * q)
        return A0, A1

    def unpack(self, x, n: int) -> dict:
        """Split an eigenvector into U, W, P, V_r, V_z (values on the grid, ``r[0] = 1``)."""
        x = np.asarray(x)
        Te = self.grid(n).Te
        out = {}
        for i, (k, _) in enumerate(self.FIELDS):
            v = x[i * n:(i + 1) * n]
            out[k] = Te @ v if k in self.OFFSET_FIELDS else v
        return out

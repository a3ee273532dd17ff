r"""The slender (one-dimensional) model of an elastocapillary thread.

From the total energy (surface + elastic) sympy derives, for any material and any surface energy of
the form :math:`a(h)\sqrt{1+h'^2}` per unit length (:math:`a = 2\gamma h` for a constant surface
tension):

* the line energy :math:`w(h) = h^2 W(\lambda = h^{-2})` (``eq:wh``),
* the Lagrangian :math:`\mathcal L = S(h, h') + E(h) - \bar p h^2` with the surface density
  :math:`S` and :math:`E(h) = [w(h) + \tfrac32 h^2]/\alpha`,
* the Euler-Lagrange pressure equation (``EL``, ``nd_P``) and the Beltrami tension
  :math:`\bar T = \mathcal L - h'\partial\mathcal L/\partial h'` (``T``, ``nd_T``),
* the uniform-state pressure :math:`P(h) = (a' + E')/(2h)` and tension :math:`T_u = a + E - Ph^2`
  (``eq_P``, ``eq_T``) and the spinodal function
  :math:`\alpha_s(h) = -(h w'' - w')/(h a'' - a')` (:math:`(h w'' - w')/2` for :math:`a = 2h`),
* the semi-discrete dynamics (``eq:mass``, ``eq:momentum``) on a staggered grid: the cell
  pressures from the discrete free energy, the viscous force from the discrete Rayleigh
  dissipation function :math:`\tfrac32\mathrm{Oh}\,h^2 v'^2` (Trouton viscosity :math:`3\eta`), the
  conservative mass flux and the kinetic head, with their exact Jacobians.

Pressure convention (the paper's, for every material): :math:`\bar p = p h_0/\gamma + 3/(2\alpha)`,
i.e. the elastic energy carries the offset :math:`\tfrac32 h^2/\alpha`.  Then for neo-Hookean
:math:`P(h) = 1/h + (2h^2 - 1/(2h^4))/\alpha` and :math:`T_u(h) = h + (h^{-2} - h^4)/\alpha`.

The model never imports a solver: solvers ask it for kernel modules (:meth:`SlenderModel.kernels`,
kinds ``"uniform"``, ``"profile"``, ``"dynamics"``) and it derives and compiles only what is asked
for.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np
import sympy as sp

from .. import codegen
from ..errors import AdmissibilityError, NoSolutionError
from ..materials import I1, I2
from .base import Model, Physics, finite

h, hp, hpp = sp.symbols("h hp hpp", real=True)
alpha_s_ = sp.Symbol("alpha", positive=True)
pbar_, T_ = sp.symbols("pbar T", real=True)
#: Symbols of the semi-discrete dynamics: cell values A = h^2 (left-left, left, centre, right, wall),
#: face velocities (minus, centre, plus / left, right), grid spacing, Ohnesorge number.
AL_, AC_, AR_, AB_ = sp.symbols("AL AC AR AB", positive=True)
hL_, hC_, hR_, hB_ = sp.symbols("hL hC hR hB", positive=True)
vm_, v0_, vp_ = sp.symbols("vm v0 vp", real=True)
dz_, Oh_ = sp.symbols("dz Oh", positive=True)
g_ = sp.Symbol("g", real=True)

#: Bounds of the radius range explored by scans (outside: no thread of interest).
H_MIN, H_MAX = 1e-6, 1e12
#: Kernels whose finiteness bounds :meth:`SlenderModel.scan_range` (all that the uniform solvers evaluate).
_SCAN_KERNELS = ("P", "dP", "Tu", "alpha_s", "dalpha_s")
#: Grid ratio of the outward walk that brackets an edge, and the relative width the bisection ends at.
_EDGE_STEP, _EDGE_RTOL = 1.01, 1e-15
#: Relative distance the scan range keeps from a located edge (the kernels' rounding floor there).
_EDGE_MARGIN = 1e-10


def _edge(ok_vec, end: float) -> float:
    """Walking from h = 1 toward ``end`` on a geometric grid (ratio ``_EDGE_STEP``), the first radius where
    ``ok_vec`` fails is bracketed and the bracket bisected (geometric midpoints) until it is at relative
    ``_EDGE_RTOL``; returns its end where ``ok_vec`` holds (``end`` itself if it holds on the whole walk).
    ``ok_vec``: array of radii -> array of bool."""
    n = int(math.ceil(abs(math.log(end)) / math.log(_EDGE_STEP))) + 1
    grid = np.geomspace(1.0, end, n)[1:]  # h = 1 itself left out: a removable 0/0 of a kernel there is no edge
    good = np.asarray(ok_vec(grid), dtype=bool)
    if good.all():
        return float(end)
    i = int(np.argmin(good))
    if i == 0:
        raise AdmissibilityError(f"the uniform-state kernels are not defined next to the reference radius h = 1 "
                                 f"(at h = {grid[0]:.6g})")
    a, b = float(grid[i - 1]), float(grid[i])  # ok(a), not ok(b)
    while abs(b / a - 1.0) > _EDGE_RTOL:
        c = math.sqrt(a) * math.sqrt(b)
        if c == a or c == b:
            break
        if bool(np.asarray(ok_vec(np.array([c])))[0]):
            a = c
        else:
            b = c
    return a


class SlenderPhysics(Physics):
    """The slender model's symbolic derivations (shared by every model of one energy structure)."""

    # ------------------------------------------------------------------ energy densities
    @cached_property
    def w_expr(self) -> sp.Expr:
        """Line energy w(h) in units of mu h0^2."""
        self.note("w")
        return self.energy.elastic.line_energy(h)

    @cached_property
    def E_expr(self) -> sp.Expr:
        r"""Elastic part of the Lagrangian with the paper's pressure offset, :math:`(w + 3h^2/2)/\alpha`."""
        self.note("E")
        return (self.w_expr + sp.Rational(3, 2) * h**2) / alpha_s_

    @cached_property
    def surface_expr(self) -> sp.Expr:
        """Surface density S(h, h') per unit length (all surface terms of the energy)."""
        return sp.sympify(sum((t.slender_density(h, hp, alpha_s_) for t in self.energy.terms
                               if not hasattr(t, "material")), sp.S.Zero))

    @cached_property
    def surface_a(self):
        r""":math:`a(h)` with :math:`S = a(h)\sqrt{1+h'^2}`, or None if S is not of that form (then
        the profile quadrature does not apply; the dynamics still do)."""
        a = sp.simplify(self.surface_expr / sp.sqrt(1 + hp**2))
        if a.has(hp):
            return None
        return a

    @cached_property
    def lagrangian(self) -> sp.Expr:
        r""":math:`\mathcal L(h, h') = S(h, h') + E(h) - \bar p h^2`."""
        self.note("lagrangian")
        return self.surface_expr + self.E_expr - pbar_ * h**2

    @cached_property
    def pressure_expr(self) -> sp.Expr:
        r"""Euler-Lagrange equation solved for :math:`\bar p(h, h', h'')` (``EL``/``nd_P``)."""
        self.note("pressure")
        L = self.lagrangian
        dLdhp = sp.diff(L, hp)
        ddz = sp.diff(dLdhp, h) * hp + sp.diff(dLdhp, hp) * hpp
        el = sp.expand(sp.diff(L, h) - ddz)
        # el is linear in pbar: el = A + B pbar  ->  pbar = -A / B
        B = el.coeff(pbar_)
        A = (el - B * pbar_).expand()
        return sp.together(sp.factor_terms(-A / B))

    @cached_property
    def tension_expr(self) -> sp.Expr:
        r"""Beltrami first integral :math:`\bar T(h, h'; \bar p)` (``T``/``nd_T``)."""
        self.note("tension")
        L = self.lagrangian
        return sp.together(L - hp * sp.diff(L, hp))

    @cached_property
    def uniform_pressure_expr(self) -> sp.Expr:
        """P(h): pressure of a uniform cylinder of radius h (``eq_P``)."""
        self.note("uniform_pressure")
        e = self.pressure_expr.subs({hp: 0, hpp: 0})
        return sp.cancel(e) if self._rational else e

    @cached_property
    def uniform_tension_expr(self) -> sp.Expr:
        """T_u(h): tension of a uniform cylinder of radius h (``eq_T``)."""
        self.note("uniform_tension")
        e = self.tension_expr.subs(hp, 0).subs(pbar_, self.uniform_pressure_expr)
        return sp.cancel(e) if self._rational else e

    @cached_property
    def spinodal_expr(self) -> sp.Expr:
        r"""Spinodal function :math:`\alpha_s(h)`: the uniform cylinder of radius h is long-wave
        unstable iff :math:`\alpha > \alpha_s(h)`, i.e. iff :math:`P'(h) < 0`.

        With :math:`P = P_s + P_e/\alpha` (surface and elastic parts),
        :math:`\alpha_s = -P_e'/P_s' = -(h w'' - w')/(h a'' - a')`; :math:`(h w'' - w')/2` for the
        constant surface tension of the paper.  Built from w directly (alpha-free, no cancellation);
        equals :math:`\alpha(1 - T_u'(h))` for :math:`a = 2h`, which the tests check as an
        independent route.
        """
        self.note("spinodal")
        w = self.w_expr
        num = h * sp.diff(w, h, 2) - sp.diff(w, h)
        a = self.surface_a if self.surface_a is not None else self.surface_expr.subs(hp, 0)
        den = h * sp.diff(a, h, 2) - sp.diff(a, h)
        e = -num / den
        return sp.cancel(e) if self._rational else e

    @cached_property
    def _rational(self) -> bool:
        # Rational line energies (neo-Hookean, Mooney-Rivlin) are simplified exactly by cancel();
        # others (Gent's log) are left as derived: simplify() costs seconds and gains nothing.
        syms = (h, *self.energy.elastic.material.parameter_symbols, *self.energy.parameter_symbols)
        return self.w_expr.is_rational_function(*syms) and self.surface_expr.subs(hp, 0).is_rational_function(*syms)

    @cached_property
    def domain_expr(self):
        """Admissibility constraint g(h) > 0 along the slender deformation (None: everywhere)."""
        g = self.energy.elastic.material.domain_expr()
        if g is None:
            return None
        lam = 1 / h**2
        return g.subs({I1: lam**2 + 2 / lam, I2: 2 * lam + 1 / lam**2})

    def g_expr(self):
        return self.domain_expr if self.domain_expr is not None else sp.Float(1.0)

    # ------------------------------------------------------------------ linearisation (dispersion)
    @cached_property
    def curvature_coefficient_expr(self) -> sp.Expr:
        r""":math:`c(h) = \partial\bar p/\partial h''` at a uniform state (-1 for the paper's surface)."""
        return sp.simplify(sp.diff(self.pressure_expr, hpp).subs({hp: 0, hpp: 0}))

    @cached_property
    def dissipation_density(self) -> sp.Expr:
        r"""Rayleigh dissipation function per unit length, :math:`\tfrac32\mathrm{Oh}\,A\,v'^2`
        (Trouton's extensional viscosity :math:`3\eta` of a thread; ``eq:momentum``), in terms of
        :math:`A = h^2` (``AC``) and :math:`v' = g`."""
        return sp.Rational(3, 2) * Oh_ * AC_ * g_**2

    @cached_property
    def trouton_coefficient(self) -> sp.Expr:
        r"""Coefficient :math:`\beta` of the viscous term :math:`\beta\,\mathrm{Oh}(A v')'/A` (3)."""
        return sp.simplify(sp.diff(self.dissipation_density, g_, 2) / (AC_ * Oh_))

    # ------------------------------------------------------------------ semi-discrete dynamics
    def _s(self, a, b):
        return self.surface_expr.subs({h: a, hp: b}, simultaneous=True)

    @cached_property
    def cell_pressure(self) -> tuple:
        r"""Cell pressures :math:`\bar p_i = \Delta z^{-1}\partial\mathcal F_d/\partial A_i` of the discrete
        free energy :math:`\mathcal F_d = \Delta z[\sum_i E(h_i) + \sum_j S(\bar h_j, (h_j - h_{j-1})/\Delta z)]`,
        interior (neighbours hL, hR) and next to the wall h = h_b (hB, at half a cell), as functions of
        the radii (the grid computes each :math:`h_i = \sqrt{A_i}` once)."""
        self.note("dynamics")
        E1 = sp.diff(self.E_expr, h).subs(h, hC_)
        left = sp.diff(self._s((hL_ + hC_) / 2, (hC_ - hL_) / dz_), hC_)
        right = sp.diff(self._s((hC_ + hR_) / 2, (hR_ - hC_) / dz_), hC_)
        wall = sp.diff(self._s((hC_ + hB_) / 2, 2 * (hB_ - hC_) / dz_) / 2, hC_)
        interior = (left + right + E1) / (2 * hC_)
        at_wall = (left + wall + E1) / (2 * hC_)
        return interior, at_wall

    @staticmethod
    def d_dA(expr, hs) -> sp.Expr:
        """Derivative with respect to :math:`A = h^2` of an expression of the radius ``hs``."""
        return sp.diff(expr, hs) / (2 * hs)

    @cached_property
    def face_force(self) -> sp.Expr:
        r"""Advection and viscous force at face j (velocities vm, v0, vp; cells AL = left, AR = right):
        :math:`-(k_r - k_l)/\Delta z - (A_f\Delta z)^{-1}\partial D_d/\partial v_j` with the kinetic
        head :math:`k_i = (v_i^2 + v_{i+1}^2)/4` and the discrete dissipation function
        :math:`D_d = \Delta z\sum_i \phi(A_i, (v_{i+1} - v_i)/\Delta z)`."""
        phi = self.dissipation_density
        Af = (AL_ + AR_) / 2
        Dd = dz_ * (phi.subs({AC_: AL_, g_: (v0_ - vm_) / dz_}, simultaneous=True)
                    + phi.subs({AC_: AR_, g_: (vp_ - v0_) / dz_}, simultaneous=True))
        adv = -((v0_**2 + vp_**2) / 4 - (vm_**2 + v0_**2) / 4) / dz_
        return adv - sp.diff(Dd, v0_) / (Af * dz_)

    @cached_property
    def cell_flux(self) -> sp.Expr:
        r"""Mass balance of cell i: :math:`\dot A_i = -(F_{i+1} - F_i)/\Delta z`, :math:`F_j = \bar A_j v_j`
        (``eq:mass``; velocities vm = left face, vp = right face)."""
        return -((AC_ + AR_) / 2 * vp_ - (AL_ + AC_) / 2 * vm_) / dz_


# ============================================================================ kernel kinds
def _build_uniform(ph: SlenderPhysics):
    P = ph.uniform_pressure_expr
    a_s = ph.spinodal_expr
    K = codegen.Kernel
    return [
        K("P", P, (h,)),
        K("dP", sp.diff(P, h), (h,)),
        K("Tu", ph.uniform_tension_expr, (h,)),
        K("alpha_s", a_s, (h,)),
        K("dalpha_s", sp.diff(a_s, h), (h,)),
        K("g", ph.g_expr(), (h,)),
    ]


def _build_profile(ph: SlenderPhysics):
    a = ph.surface_a
    if a is None:
        raise NoSolutionError(
            f"the surface energy S(h, h') = {ph.surface_expr} is not of the form a(h) sqrt(1 + h'^2): the slender "
            "profile quadrature needs h'^2 as a function of h from the tension integral")
    U = a + ph.E_expr
    K = codegen.Kernel
    return [
        K("U0", U, (h,)),
        K("U1", sp.diff(U, h), (h,)),
        K("U2", sp.diff(U, h, 2), (h,)),
        K("U3", sp.diff(U, h, 3), (h,)),
        K("A", a, (h,)),
        K("A1", sp.diff(a, h), (h,)),
        K("TP", (ph.tension_expr, ph.pressure_expr), (h, hp, hpp, pbar_)),
    ]


def _build_dynamics(ph: SlenderPhysics):
    # array kernels: one call per sweep over the grid; dz and Oh are run-time parameters appended to par
    pc, pw = ph.cell_pressure
    ff = ph.face_force
    fl = ph.cell_flux
    K = codegen.Kernel
    w_true = ph.w_expr / alpha_s_  # the elastic energy itself, without the pressure offset
    face_surf = ph._s((sp.sqrt(AL_) + sp.sqrt(AR_)) / 2, (sp.sqrt(AR_) - sp.sqrt(AL_)) / dz_)
    wall_surf = ph._s((sp.sqrt(AL_) + sp.sqrt(AB_)) / 2, 2 * (sp.sqrt(AB_) - sp.sqrt(AL_)) / dz_) / 2
    diss = 2 * ph.dissipation_density.subs(g_, (vp_ - vm_) / dz_)  # rate = 2 D
    dA = ph.d_dA
    kernels = [
        K("pc0", (pc,), (hL_, hC_, hR_), True),
        K("pc", (pc, dA(pc, hL_), dA(pc, hC_), dA(pc, hR_)), (hL_, hC_, hR_), True),
        K("pw0", (pw,), (hL_, hC_, hB_), True),
        K("pw", (pw, dA(pw, hL_), dA(pw, hC_)), (hL_, hC_, hB_), True),
        K("force0", (ff,), (AL_, AR_, vm_, v0_, vp_), True),
        K("force", (ff, sp.diff(ff, AL_), sp.diff(ff, AR_), sp.diff(ff, vm_), sp.diff(ff, v0_), sp.diff(ff, vp_)),
          (AL_, AR_, vm_, v0_, vp_), True),
        K("flux0", (fl,), (AL_, AC_, AR_, vm_, vp_), True),
        K("flux", (fl, sp.diff(fl, AL_), sp.diff(fl, AC_), sp.diff(fl, AR_), sp.diff(fl, vm_), sp.diff(fl, vp_)),
          (AL_, AC_, AR_, vm_, vp_), True),
        K("e_cell", (w_true.subs(h, sp.sqrt(AC_)),), (AC_,), True),
        K("e_face", (face_surf,), (AL_, AR_), True),
        K("e_wall", (wall_surf,), (AL_, AB_), True),
        K("diss", (diss,), (AC_, vm_, vp_), True),
    ]
    return kernels, (dz_, Oh_)


# ============================================================================ the model
class SlenderModel(Model):
    r"""Slender elastocapillary thread :math:`h(z)` (paper, section "Slender formulation").

    Parameters
    ----------
    material : Material or Energy
        A material (the energy is then ``SurfaceEnergy() + ElasticEnergy(material)``, the paper's
        ``eq:energy``) or a total energy built from terms (e.g. another surface energy).
    alpha : float
        Elastocapillary number :math:`\alpha = \gamma_0/(\mu h_0)`, ``0 < alpha < inf``.
    prestretch : float
        Axial pre-stretch :math:`\lambda_0` of the base state, uniform radius
        :math:`h_b = \lambda_0^{-1/2}` (used by the dynamics; 1 is the stress-free cylinder).

    Notes
    -----
    Units: lengths :math:`h_0`, stresses :math:`\gamma_0/h_0`, tension :math:`\gamma_0 h_0` (times
    :math:`\pi`), time :math:`\sqrt{\rho h_0^3/\gamma_0}`.

    Solvers are reached through the shorthands (``model.coexistence()``, ``model.bead(p)``,
    ``model.selected_state(Oh)``, ``model.evolve(...)``, ...) that :mod:`capelastic` attaches, or
    directly in :mod:`capelastic.solvers.slender`.
    """

    EXTRA_PARAMETERS = {"prestretch": 1.0}
    KERNEL_KINDS = {"uniform": _build_uniform, "profile": _build_profile, "dynamics": _build_dynamics}
    SHAPED_BY = ("capelastic.models.slender", "capelastic.models.base", "capelastic.energies._energy",
                 "capelastic.materials._base", "capelastic.materials._laws")
    PHYSICS = SlenderPhysics
    NAME = "slender"

    def __init__(self, material, alpha: float, prestretch: float = 1.0):
        super().__init__(material, alpha, prestretch=finite("prestretch", prestretch, 0.0))
        self._check_base_state()

    # ------------------------------------------------------------------ derived physics (sympy)
    @property
    def base_radius(self) -> float:
        """Radius of the uniform base state, :math:`h_b = \\lambda_0^{-1/2}`."""
        return self.prestretch ** -0.5

    def __getattr__(self, name):
        # the symbolic derivations live on the shared physics object
        if name in _PHYSICS_ATTRS:
            return getattr(self.__dict__["physics"], name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    # ------------------------------------------------------------------ admissibility
    def admissible_range(self) -> tuple[float, float]:
        """Interval of radii (h_lo, h_hi) inside the material's domain (e.g. Gent locking); alpha-
        independent, computed once per material.

        Each edge is the first radius, walking out from the reference h = 1, where the domain
        function g(h) = domain(I1(h), I2(h)) stops being positive, located by bisection to round-off:
        the returned radii are admissible (g > 0 there) and within a relative 1e-15 of a radius that
        is not.  Without a ``domain()`` the range is (H_MIN, H_MAX).
        """
        cache = self.physics.__dict__.setdefault("_ranges", {})
        key = tuple(self.par[1:])
        if key not in cache:
            k = self.kernels("uniform")
            par = self.par
            if not k.g(1.0, par) > 0:
                raise AdmissibilityError(f"the reference state h = 1 is outside the domain of {self.material!r} "
                                         f"(g(1) = {k.g(1.0, par)!r})")

            def ok_vec(x):
                with np.errstate(all="ignore"):
                    return np.atleast_1d(np.asarray(k.g(np.asarray(x, dtype=float), par))) > 0

            cache[key] = (_edge(ok_vec, H_MIN), _edge(ok_vec, H_MAX))
        return cache[key]

    def scan_range(self) -> tuple[float, float]:
        """Radii (lo, hi) around the reference h = 1 where the uniform-state kernels are defined.

        Walking out from h = 1 on a geometric grid (ratio 1.01) toward H_MIN and H_MAX, the first
        radius is bracketed where any of the following fails, and the edge is then bisected on the
        same test until the bracket is at relative 1e-15 (no margin): the material's ``domain()`` is
        positive; every kernel the uniform solvers evaluate (P, P', T_u, alpha_s, alpha_s') is
        finite; and every *singular factor* of the line energy keeps the sign it has at h = 1 (the
        arguments of its logarithms, the bases of its negative or fractional powers: a pole or a
        branch point such as Gent's log(1 - (I1 - 3)/Jm) or a 1/(Jm - I1 + 3) term, which a law
        written without ``domain()`` locks at).  The singular factors are read from the sympy line
        energy, so a pole across which the kernels are finite again is an edge too.
        """
        cache = self.physics.__dict__.setdefault("_scan_ranges", {})
        key = tuple(self.par[1:])  # where W is finite does not depend on alpha
        if key not in cache:
            k = self.kernels("uniform")
            par = self.par
            fs = [getattr(k, n) for n in _SCAN_KERNELS]
            if self.material.domain_expr() is not None:
                fs.append(lambda x, p: np.where(np.asarray(k.g(x, p)) > 0, 1.0, np.nan))
            guards = self._singular_factors()

            def ok_vec(x):
                x = np.atleast_1d(np.asarray(x, dtype=float))
                with np.errstate(all="ignore"):
                    good = np.ones(x.shape, dtype=bool)
                    for f in fs:
                        good &= np.isfinite(f(x, par))
                    for sgn, g in guards:
                        good &= sgn * np.asarray(g(x), dtype=float) > 0
                return good

            lo, hi = _edge(ok_vec, H_MIN), _edge(ok_vec, H_MAX)
            # a relative _EDGE_MARGIN in from a located edge: there the kernels are finite but rounding noise
            # (Gent Jm = 3517: g = Jm - (I1 - 3) = 5e-13 by cancellation and P(lo) = +6e17 while
            # P(lo (1 + 1e-15)) = -2e16), and a bracket end with a garbage sign breaks the root finders
            # (only where the edge is the domain() function's zero, evaluated by cancellation; a law
            # without domain() keeps its located edge: its pole law's turning points lie within 1e-10)
            mg = _EDGE_MARGIN if self.material.domain_expr() is not None else 0.0
            cache[key] = (lo * (1 + mg) if lo > H_MIN else lo, hi * (1 - mg) if hi < H_MAX else hi)
        return cache[key]

    def _singular_factors(self) -> list:
        """[(sign at h = 1, numpy function of h)] for the arguments of the logarithms and the bases of the
        negative or fractional powers in the line energy and the surface density (parameters
        substituted); factors that vanish at h = 1 (e.g. (I1 - 3)^(3/2)) or are powers of h are left out."""
        cache = self.physics.__dict__.setdefault("_singular", {})
        key = tuple(self.par[1:])
        if key not in cache:
            ph = self.physics
            exprs = [ph.w_expr, ph.surface_expr.subs(hp, 0)]
            found = []
            for e in exprs:
                for node in sp.preorder_traversal(e):
                    base = None
                    if isinstance(node, sp.log):
                        base = node.args[0]
                    elif node.is_Pow:
                        b, ex = node.as_base_exp()
                        if not (ex.is_Integer and ex > 0):
                            base = b
                    if base is None or not base.has(h) or base.is_Pow and base.as_base_exp()[0] == h or base == h:
                        continue
                    if base not in found:
                        found.append(base)
            subs = dict(zip(self.par_symbols, (float(v) for v in self.par)))
            out = []
            for b in found:
                b1 = sp.simplify(b.subs(h, 1))
                if b1 == 0:
                    continue
                v1 = complex(b1.subs(subs))
                if v1.imag != 0 or v1.real == 0 or not math.isfinite(v1.real):
                    continue
                f = sp.lambdify(h, b.subs(subs), "numpy")
                out.append((1.0 if v1.real > 0 else -1.0, f))
            cache[key] = out
        return cache[key]

    def check_radius(self, hv: float, what: str = "h") -> None:
        """Raise AdmissibilityError if the radius is outside the material's domain."""
        if self.material.domain_expr() is None:
            if not (hv > 0 and math.isfinite(hv)):
                raise AdmissibilityError(f"{what}={hv!r} must be a positive finite radius")
            return
        lo, hi = self.admissible_range()
        if not (lo <= hv <= hi):  # lo and hi are admissible (g > 0 there, to round-off from the edge)
            raise AdmissibilityError(
                f"{what}={hv!r} is beyond the stretch limit of {self.material!r}: admissible radii "
                f"{lo:.6g} < h < {hi:.6g} (axial stretch 1/h^2 between {hi**-2:.6g} and {lo**-2:.6g})"
            )

    def _check_base_state(self):
        if self.material.domain_expr() is not None and self.prestretch != 1.0:
            self.check_radius(self.base_radius, "base radius prestretch^(-1/2)")

    # ------------------------------------------------------------------ numbers (vectorised)
    def _vec(self, name, x):
        k = getattr(self.kernels("uniform"), name)
        x = np.asarray(x)
        if x.dtype.kind not in "iuf":  # complex, boolean, None, strings: not radii
            raise ValueError(f"h={x.tolist()!r} must be real radii")
        x = x.astype(float, copy=False)
        if self.material.domain_expr() is not None:
            for v in x.ravel():  # beyond locking the formulas are NaN or meaningless: refuse
                self.check_radius(float(v))
        elif not np.all(np.isfinite(x) & (x > 0)):
            bad = x[~(np.isfinite(x) & (x > 0))].ravel()[0]
            raise AdmissibilityError(f"h={float(bad)!r} must be a positive finite radius")
        out = k(x, self.par)
        if not np.all(np.isfinite(out)):
            bad = np.asarray(x).ravel()[~np.isfinite(np.asarray(out).ravel())][0]
            raise AdmissibilityError(f"{name}(h={float(bad)!r}) is not finite for {self.material!r} (W overflows or "
                                     f"is undefined there)")
        return out

    def uniform_pressure(self, hv):
        """P(h) of uniform cylinders (``eq_P``), array in, array out."""
        return self._vec("P", hv)

    def uniform_tension(self, hv):
        """T_u(h) of uniform cylinders (``eq_T``), array in, array out."""
        return self._vec("Tu", hv)

    def spinodal(self, hv):
        r""":math:`\alpha_s(h)`: the cylinder of radius h is unstable iff alpha > alpha_s(h)."""
        return self._vec("alpha_s", hv)

    # ------------------------------------------------------------------ linearisation
    def linearisation(self) -> dict:
        r"""Coefficients of the linearised dynamics about the base state :math:`h_b` (``eq:dispersion``):

        :math:`\omega^2 + \beta\,\mathrm{Oh}\,q^2\omega = \tfrac{q^2 h_b}{2}\,[K + c\,q^2]` with
        :math:`K = -P'(h_b)`, :math:`c = \partial\bar p/\partial h''` (-1 for the paper's surface
        energy) and the Trouton coefficient :math:`\beta` (3).  Returns ``{"K", "c", "beta", "h_b"}``.
        """
        hb = self.base_radius
        self.check_radius(hb, "base radius")
        dP = float(self.kernels("uniform").dP(hb, self.par))
        ph = self.physics
        subs = {h: hb, **dict(zip(self.par_symbols, self.par))}
        c = float(ph.curvature_coefficient_expr.subs(subs))
        beta = float(ph.trouton_coefficient)
        return {"K": -dP, "c": c, "beta": beta, "h_b": hb}


_PHYSICS_ATTRS = {"w_expr", "E_expr", "surface_expr", "surface_a", "lagrangian", "pressure_expr", "tension_expr",
                  "uniform_pressure_expr", "uniform_tension_expr", "spinodal_expr", "domain_expr", "_rational",
                  "curvature_coefficient_expr", "dissipation_density", "trouton_coefficient"}

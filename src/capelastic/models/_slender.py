r"""The slender (one-dimensional) model of an elastocapillary thread.

From the total energy (surface + elastic) sympy derives, for any material:

* the line energy :math:`w(h) = h^2 W(\lambda = h^{-2})` (``eq:wh``),
* the Lagrangian :math:`\mathcal L = 2h\sqrt{1+h'^2} + E(h) - \bar p h^2` with
  :math:`E(h) = [w(h) + \tfrac32 h^2]/\alpha`,
* the Euler-Lagrange pressure equation (``EL``, ``nd_P``) and the Beltrami tension
  :math:`\bar T = \mathcal L - h'\partial\mathcal L/\partial h'` (``T``, ``nd_T``),
* the uniform-state pressure :math:`P(h)` and tension :math:`T_u(h)` (``eq_P``, ``eq_T``) and the
  spinodal function :math:`\alpha_s(h) = (h w'' - w')/2`.

Pressure convention (the paper's, for every material): :math:`\bar p = p h_0/\gamma + 3/(2\alpha)`,
i.e. the elastic energy carries the offset :math:`\tfrac32 h^2/\alpha`.  Then for neo-Hookean
:math:`P(h) = 1/h + (2h^2 - 1/(2h^4))/\alpha` and :math:`T_u(h) = h + (h^{-2} - h^4)/\alpha`.

The model never imports a solver: solvers ask it for kernel modules (:meth:`kernels`), and it
derives and compiles only what is asked for.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np
import sympy as sp

from .. import codegen
from ..energies import ElasticEnergy, Energy, SurfaceEnergy, TotalEnergy
from ..errors import AdmissibilityError, NoSolutionError
from ..materials import Material
from ..validation import check_alpha

h, hp, hpp = sp.symbols("h hp hpp", real=True)
alpha_s_ = sp.Symbol("alpha", positive=True)
pbar_, T_ = sp.symbols("pbar T", real=True)

#: Bounds of the radius range explored by scans (outside: no thread of interest).
H_MIN, H_MAX = 1e-6, 1e6


class SlenderModel:
    r"""Slender elastocapillary thread :math:`h(z)` (paper, section "Slender formulation").

    Parameters
    ----------
    material : Material or Energy
        A material (the energy is then ``SurfaceEnergy() + ElasticEnergy(material)``, the paper's
        ``eq:energy``) or a total energy built from terms.
    alpha : float
        Elastocapillary number :math:`\alpha = \gamma/(\mu h_0)`, ``0 < alpha < inf``.
    prestretch : float
        Axial pre-stretch :math:`\lambda_0` of the base state, uniform radius
        :math:`h_b = \lambda_0^{-1/2}` (used by the dynamics; 1 is the stress-free cylinder).

    Notes
    -----
    Units: lengths :math:`h_0`, stresses :math:`\gamma/h_0`, tension :math:`\gamma h_0` (times
    :math:`\pi`), time :math:`\sqrt{\rho h_0^3/\gamma}`.
    """

    def __init__(self, material: Material | Energy, alpha: float, prestretch: float = 1.0):
        if isinstance(material, Material):
            energy = SurfaceEnergy() + ElasticEnergy(material)
        elif isinstance(material, TotalEnergy):
            energy = material
        elif isinstance(material, Energy):
            energy = TotalEnergy((material,))
        else:
            raise TypeError(f"material must be a capelastic Material or Energy, got {type(material).__name__}")
        self.energy = energy
        self.material = energy.elastic.material
        if energy.surface.gamma != 1.0:
            raise ValueError(
                f"SurfaceEnergy(gamma={energy.surface.gamma}) : the unit of stress is gamma/h0, so the "
                "slender model takes gamma = 1; rescale alpha instead"
            )
        self.alpha = check_alpha(alpha)
        ps = float(prestretch)
        if not (math.isfinite(ps) and ps > 0):
            raise ValueError(f"prestretch={prestretch!r} is outside the admissible range 0 < prestretch < inf")
        self.prestretch = ps
        #: Names of the symbolic derivations performed so far (lazy: only what was asked for).
        self.derived: set[str] = set()
        self.par = np.ascontiguousarray([self.alpha, *self.material.parameters.values()], dtype=np.float64)
        self._check_base_state()

    def __repr__(self):
        return f"SlenderModel({self.material!r}, alpha={self.alpha!r}, prestretch={self.prestretch!r})"

    # ------------------------------------------------------------------ derived physics (sympy)
    @property
    def base_radius(self) -> float:
        """Radius of the uniform base state, :math:`h_b = \\lambda_0^{-1/2}`."""
        return self.prestretch ** -0.5

    @property
    def par_symbols(self) -> tuple:
        return (alpha_s_, *self.material.parameter_symbols)

    def _note(self, what):
        self.derived.add(what)

    @cached_property
    def w_expr(self) -> sp.Expr:
        """Line energy w(h) in units of mu h0^2."""
        self._note("w")
        return self.energy.elastic.line_energy(h)

    @cached_property
    def E_expr(self) -> sp.Expr:
        r"""Elastic part of the Lagrangian with the paper's pressure offset, :math:`(w + 3h^2/2)/\alpha`."""
        self._note("E")
        return (self.w_expr + sp.Rational(3, 2) * h**2) / alpha_s_

    @cached_property
    def lagrangian(self) -> sp.Expr:
        r""":math:`\mathcal L(h, h') = 2h\sqrt{1+h'^2} + E(h) - \bar p h^2`."""
        self._note("lagrangian")
        surface = self.energy.surface.slender_density(h, hp, alpha_s_)
        return surface + self.E_expr - pbar_ * h**2

    @cached_property
    def pressure_expr(self) -> sp.Expr:
        r"""Euler-Lagrange equation solved for :math:`\bar p(h, h', h'')` (``EL``/``nd_P``)."""
        self._note("pressure")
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
        self._note("tension")
        L = self.lagrangian
        return sp.together(L - hp * sp.diff(L, hp))

    @cached_property
    def uniform_pressure_expr(self) -> sp.Expr:
        """P(h): pressure of a uniform cylinder of radius h (``eq_P``)."""
        self._note("uniform_pressure")
        return sp.cancel(self.pressure_expr.subs({hp: 0, hpp: 0})) if self._rational else self.pressure_expr.subs({hp: 0, hpp: 0})

    @cached_property
    def uniform_tension_expr(self) -> sp.Expr:
        """T_u(h): tension of a uniform cylinder of radius h (``eq_T``)."""
        self._note("uniform_tension")
        e = self.tension_expr.subs(hp, 0).subs(pbar_, self.uniform_pressure_expr)
        return sp.cancel(e) if self._rational else e

    @cached_property
    def spinodal_expr(self) -> sp.Expr:
        r"""Spinodal function :math:`\alpha_s(h) = \alpha(1 - T_u'(h)) = (h w'' - w')/2`.

        A uniform cylinder of radius h is long-wave unstable iff :math:`\alpha > \alpha_s(h)`.
        """
        self._note("spinodal")
        # From w directly (alpha-free, no cancellation); equals alpha (1 - T_u') identically,
        # which the tests check as an independent route.
        w = self.w_expr
        e = (h * sp.diff(w, h, 2) - sp.diff(w, h)) / 2
        return sp.cancel(e) if self._rational else e

    @cached_property
    def _rational(self) -> bool:
        # Rational line energies (neo-Hookean, Mooney-Rivlin) are simplified exactly by cancel();
        # others (Gent's log) are left as derived: simplify() costs seconds and gains nothing.
        return self.w_expr.is_rational_function(h, *self.material.parameter_symbols)

    @cached_property
    def domain_expr(self):
        """Admissibility constraint g(h) > 0 along the slender deformation (None: everywhere)."""
        g = self.material.domain_expr()
        if g is None:
            return None
        lam = 1 / h**2
        from ..materials import I1, I2

        return g.subs({I1: lam**2 + 2 / lam, I2: 2 * lam + 1 / lam**2})

    # ------------------------------------------------------------------ kernels (codegen)
    def kernels(self, kind: str):
        """Compiled kernel module of the given kind (derived and compiled on first request).

        Kinds: ``"uniform"`` (P, P', T_u, alpha_s, alpha_s', g) for coexistence and critical
        points; ``"profile"`` (E and three derivatives, P, g, plus the quadrature engine) for
        equilibrium profiles.  Other kinds are registered by later solvers through
        :func:`register_kernel_kind`.
        """
        try:
            spec = _KINDS[kind]
        except KeyError:
            raise ValueError(f"unknown kernel kind {kind!r}; known: {sorted(_KINDS)}") from None
        cache = self.__dict__.setdefault("_kernel_modules", {})
        if kind not in cache:
            names, build, templates = spec
            key = [self.material.cache_key, type(self.energy.surface).__qualname__, *names, *templates]
            cache[kind] = codegen.kernel_module(
                f"slender-{kind}", key, lambda: (build(self), self.par_symbols, [codegen.template_source(t) for t in templates])
            )
        return cache[kind]

    def _g_expr(self):
        return self.domain_expr if self.domain_expr is not None else sp.Float(1.0)

    # ------------------------------------------------------------------ admissibility
    def admissible_range(self) -> tuple[float, float]:
        """Interval of radii (h_lo, h_hi) inside the material's domain (e.g. Gent locking)."""
        if "_range" not in self.__dict__:
            k = self.kernels("uniform")
            g = lambda x: k.g(x, self.par)  # noqa: E731
            lo, hi = H_MIN, H_MAX
            from scipy.optimize import brentq

            if g(1.0) <= 0:
                raise AdmissibilityError("the reference state is outside the material's domain")
            if not g(lo) > 0:
                lo = brentq(lambda s: g(math.exp(s)), math.log(lo), 0.0, xtol=1e-15, rtol=1e-15)
                lo = math.exp(lo) * (1 + 1e-14)
            if not g(hi) > 0:
                hi = brentq(lambda s: g(math.exp(s)), 0.0, math.log(hi), xtol=1e-15, rtol=1e-15)
                hi = math.exp(hi) * (1 - 1e-14)
            self.__dict__["_range"] = (lo, hi)
        return self.__dict__["_range"]

    def check_radius(self, hv: float, what: str = "h") -> None:
        """Raise AdmissibilityError if the radius is outside the material's domain."""
        if self.material.domain_expr() is None:
            if not (hv > 0 and math.isfinite(hv)):
                raise AdmissibilityError(f"{what}={hv!r} must be a positive finite radius")
            return
        lo, hi = self.admissible_range()
        if not (lo < hv < hi):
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
        x = np.asarray(x, dtype=float)
        if self.material.domain_expr() is not None:
            for v in x.ravel():  # beyond locking the formulas are NaN or meaningless: refuse
                self.check_radius(float(v))
        out = np.array([k(float(v), self.par) for v in x.ravel()]).reshape(x.shape)
        return out if out.ndim else float(out)

    def uniform_pressure(self, hv):
        """P(h) of uniform cylinders (``eq_P``), array in, array out."""
        return self._vec("P", hv)

    def uniform_tension(self, hv):
        """T_u(h) of uniform cylinders (``eq_T``), array in, array out."""
        return self._vec("Tu", hv)

    def spinodal(self, hv):
        r""":math:`\alpha_s(h)`: the cylinder of radius h is unstable iff alpha > alpha_s(h)."""
        return self._vec("alpha_s", hv)

    # ------------------------------------------------------------------ solver shorthands
    def coexistence(self, **kw):
        """COAS pair (h1, h2, pbar, Tbar) of ``eq_P``/``eq_T``; see :func:`capelastic.coexistence`."""
        from ..solvers.coexistence import coexistence

        return coexistence(self, **kw)

    def coexistence_profile(self, **kw):
        """Front joining the thread h1 to the cylinder h2; see :func:`capelastic.solvers.profiles.front`."""
        from ..solvers.profiles import coexistence_profile

        return coexistence_profile(self, **kw)

    def profile(self, pbar: float, Tbar: float, **kw):
        """Equilibrium profile for given constants between its turning points."""
        from ..solvers.profiles import profile

        return profile(self, pbar, Tbar, **kw)

    def bead(self, pbar: float, **kw):
        """Solitary bead on an infinite thread (BOAS, Fig. 2b) at pressure pbar."""
        from ..solvers.profiles import bead

        return bead(self, pbar, **kw)


    # ------------------------------------------------------------------ dynamics shorthands
    def growth_rate(self, q, Oh: float):
        """Growth rate omega(q) of the unstable branch (``eq:dispersion`` generalised); see
        :func:`capelastic.solvers.dispersion.growth_rate`."""
        from ..solvers.dispersion import growth_rate

        return growth_rate(self, q, Oh)

    def fastest_mode(self, Oh: float):
        """Fastest-growing mode (q*, omega*, q_m) (``eq:star`` generalised)."""
        from ..solvers.dispersion import fastest_mode

        return fastest_mode(self, Oh)

    def linear_spectrum(self, q, Oh: float, **kw):
        """Numerical eigenvalues of the discretised linearised slender dynamics at wavenumber q."""
        from ..solvers.dispersion import linear_spectrum

        return linear_spectrum(self, q, Oh, **kw)

    def evolve(self, **kw):
        """Time-step the nonlinear slender equations (``eq:mass``, ``eq:momentum``)."""
        from ..solvers.timestepping import evolve

        return evolve(self, **kw)

    def selected_state(self, Oh: float, **kw):
        """Dynamically selected periodic equilibrium (period 2 pi / q*, cylinder's volume)."""
        from ..solvers.selection import selected_state

        return selected_state(self, Oh, **kw)


# --------------------------------------------------------------------------- kernel kinds
def _build_uniform(m: SlenderModel):
    P = m.uniform_pressure_expr
    Tu = m.uniform_tension_expr
    a_s = m.spinodal_expr
    K = codegen.Kernel
    return [
        K("P", P, (h,)),
        K("dP", sp.diff(P, h), (h,)),
        K("Tu", Tu, (h,)),
        K("alpha_s", a_s, (h,)),
        K("dalpha_s", sp.diff(a_s, h), (h,)),
        K("g", m._g_expr(), (h,)),
    ]


def _build_profile(m: SlenderModel):
    E = m.E_expr
    K = codegen.Kernel
    return [
        K("E0", E, (h,)),
        K("E1", sp.diff(E, h), (h,)),
        K("E2", sp.diff(E, h, 2), (h,)),
        K("E3", sp.diff(E, h, 3), (h,)),
        K("P", m.uniform_pressure_expr, (h,)),
        K("g", m._g_expr(), (h,)),
    ]


_KINDS: dict[str, tuple] = {}


def register_kernel_kind(kind: str, names: tuple[str, ...], build, templates: tuple = ()) -> None:
    """Register a kernel kind: ``build(model) -> [Kernel]`` plus template files (paths)."""
    _KINDS[kind] = (tuple(names), build, tuple(str(t) for t in templates))


register_kernel_kind("uniform", ("P", "dP", "Tu", "alpha_s", "dalpha_s", "g"), _build_uniform)

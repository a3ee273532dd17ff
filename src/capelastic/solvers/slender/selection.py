r"""Dynamical selection of the nonlinear state (paper, section "Selection of bead size").

The selected state is the periodic equilibrium whose period is the fastest-growing wavelength
:math:`\lambda^* = 2\pi/q^*` (``eq:star``, generalised to any law and pre-stretch) and whose volume
per period is that of the unperturbed cylinder, :math:`h_b^2\lambda^*` (in units of
:math:`\pi h_0^3`).

Conditioning.  The string of the selected state lies exponentially close to a uniform state (a
saddle of the profile equation): its tension exceeds the thread's, :math:`\bar T = T_u(c) + \epsilon`,
by an :math:`\epsilon` far below double precision for all but the smallest alpha.  Shooting in
:math:`(\bar p, \bar T)` cannot resolve it.  Here the thread is parametrised by
:math:`\ell = \log\epsilon` and the structure of the quadrature is used: once
:math:`\epsilon < e^{-80}` the profile is independent of :math:`\ell` except for the length of the
string, which is exactly linear in :math:`\ell` (:math:`\mathrm dz/\mathrm dv` constant in the flat
part).  The period and volume conditions then eliminate :math:`\ell` in closed form and leave one
bracketed root in :math:`\bar p` (regime "bead").  Near onset (:math:`\alpha\to 6^+`,
:math:`\lambda^*\to\infty`) both the string and the cylinder are exponentially long plateaus of the
COAS pair; both lengths are linear in their :math:`\ell`'s and the two conditions are a 2x2 linear
system (regime "coas").  In between (moderate :math:`\epsilon`) a damped Newton iteration on
:math:`(\bar p, \ell)` with the full quadrature finishes the job (regime "newton").
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sp
from scipy.optimize import brentq

from ...errors import ConvergenceError, NoSolutionError
from ...models import SlenderModel
from ...numerics import quadrature as Q
from ...models.base import finite
from ...results.selection import PeriodicState, SelectedState
from . import coexistence as C
from .coexistence import coexistence
from .profiles import End, build_branch, periodic_from_clusters, profile_table

#: log eps below which the profile shape no longer depends on eps (flat part of >= 40 in v and
#: T shifted by less than rounding): the string length is then exactly linear in log eps.
_ELL_FLAT = -120.0
_ELL_REF = -1000.0


def bead_asymptote(Oh: float, material=None, prestretch: float = 1.0) -> float:
    r"""Large-alpha limit of the selected bead radius, for the law at hand.

    As :math:`\alpha\to\infty` the fastest wavenumber tends to its capillary value
    :math:`q_\infty^{*2} = K_\infty/(\beta\mathrm{Oh}\sqrt{-2c/h_b} - 2c)` (elasticity drops out of
    :math:`P'(h_b)`) and the volume :math:`h_b^2\lambda^*` of one period goes into the bead:

    * a law whose threads thin without bound (no lower locking radius): the string's volume
      vanishes and the bead is a sphere, :math:`\tfrac43 R^3 = h_b^2\lambda^*`; for
      :math:`h_b = 1` and the paper's surface energy this is ``bead_asymp``,
      :math:`R = (2+3\sqrt2\,\mathrm{Oh})^{1/6}(3\pi/2)^{1/3}`, for every such law;
    * a law with a lower locking radius :math:`h_L` (Gent): the string stays at :math:`h_L` and
      keeps its volume; the bead is the liquid (Delaunay) profile :math:`F = 2h - T - \bar p h^2`
      with a turning point at :math:`h_L` and its top at :math:`2/\bar p - h_L`, and :math:`\bar p`
      solves :math:`2V_b + h_L^2(\lambda^* - 2L_b) = h_b^2\lambda^*` (half-bead length :math:`L_b`
      and volume :math:`V_b`, quadrature).  The returned radius is then the bead's maximum.

    ``material=None`` is neo-Hookean (the paper's curve).  ``material`` may be a model (its
    material, surface energy and pre-stretch are used).
    """
    from ...materials import NeoHookean
    from .dispersion import check_Oh

    Oh = check_Oh(Oh)
    if isinstance(material, SlenderModel):
        model = material.with_parameters(alpha=1.0)
    else:
        model = SlenderModel(material if material is not None else NeoHookean(), 1.0, prestretch=prestretch)
    hb = model.base_radius
    ph = model.physics
    from ...models.slender import h as h_, hp as hp_

    subs = {h_: hb, **dict(zip(model.par_symbols[1:], model.par[1:]))}
    # the surface part of the uniform pressure, P = (S_h(h, 0) + E'(h))/(2h) without E
    P_surface = sp.diff(ph.surface_expr.subs(hp_, 0), h_) / (2 * h_)
    K = float(-sp.diff(P_surface, h_).subs(subs))
    c = float(ph.curvature_coefficient_expr.subs(subs))
    beta = float(ph.trouton_coefficient)
    q2 = K / (beta * Oh * math.sqrt(-2.0 * c / hb) - 2.0 * c)
    lam = 2.0 * math.pi / math.sqrt(q2)
    V = hb * hb * lam  # volume per period, units pi h0^3
    hL = model.admissible_range()[0] if model.material.domain_expr() is not None else 0.0
    if hL <= 2e-6:  # threads thin without bound: a sphere holds the volume
        return (0.75 * V) ** (1.0 / 3.0)
    if ph.surface_a is None or sp.simplify(ph.surface_a - 2 * h_ * model.energy.surface.area_density(
            **model.energy.surface._symbols())) != 0:
        raise NoSolutionError("bead_asymptote: the locking-law limit is derived for a constant surface tension only")
    gamma = float(model.energy.surface.gamma)

    th, wt = np.polynomial.legendre.leggauss(200)
    th = 0.25 * np.pi * (th + 1.0)  # theta in (0, pi/2)
    wt = 0.25 * np.pi * wt

    def half_bead(hm):
        # liquid branch F = 2 gamma h - T - p h^2 between h_L and h_m (p = 2 gamma/(h_L + h_m)),
        # with h = h_L + (h_m - h_L) sin^2(theta): the square-root singularities at both ends cancel
        p = 2.0 * gamma / (hL + hm)
        T = 2.0 * gamma * hL - p * hL * hL
        hv = hL + (hm - hL) * np.sin(th) ** 2
        F = p * (hv - hL) * (hm - hv)
        D = 2.0 * gamma * hv - F
        # dz/dh sqrt(F) = D/sqrt(2 gamma h + D), sqrt(F) dh = 2 (h_m - h_L)^2 sqrt(p) sin^2 cos^2 dtheta / ...
        sF_over = np.sqrt(p) * (hm - hL)  # sqrt(F) = sF_over sin(theta) cos(theta)
        w = 2.0 * (hm - hL) / sF_over * D / np.sqrt(2.0 * gamma * hv + D)
        L = float(np.sum(wt * w))
        Vb = float(np.sum(wt * w * hv * hv))
        return L, Vb, T

    def mismatch(hm):
        L, Vb, _ = half_bead(hm)
        return 2.0 * Vb + hL * hL * (lam - 2.0 * L) - V

    grid = hL + (2.0 * (0.75 * V) ** (1.0 / 3.0) - hL) * np.linspace(1e-6, 1.0, 80)
    vals = [mismatch(x) for x in grid]
    idx = [i for i in range(len(grid) - 1) if vals[i] * vals[i + 1] < 0]
    if not idx:
        raise NoSolutionError(f"bead_asymptote: no bead on a string of radius h_L={hL:.6g} holds the volume {V:.6g} "
                              f"of one period {lam:.6g}")
    hm = brentq(mismatch, grid[idx[-1]], grid[idx[-1] + 1], xtol=1e-15, rtol=8.9e-16)
    L, _, _ = half_bead(hm)
    if not 2.0 * L <= lam:
        raise NoSolutionError("bead_asymptote: the limiting bead is longer than the period")
    return float(hm)


def selection_radius(alpha: float, Oh: float) -> float:
    r"""Bead radius of ``eq:selection`` (all volume in a sphere, no pre-stretch; the paper's surface
    energy).  The onset 6 is that of every law normalised to unit shear modulus (the linear response
    of the stress-free cylinder is the same for all of them)."""
    return (1.5 * math.pi * math.sqrt((2 + 3 * math.sqrt(2) * Oh) / (1 - 6 / alpha))) ** (1 / 3)


def _upper_end(model, kt, pbar, T, hm, c_hi, near=0.1):
    Fc = Q._F(c_hi, pbar, T, kt, model.par)
    if not Fc < 0:
        return None
    b = Q.root_F(hm, c_hi, pbar, T, kt, model.par)
    if abs(c_hi - b) < near * abs(c_hi - hm):
        return End("cluster", c_hi, math.log(-Fc))
    return End("simple", b)


def _states(model: SlenderModel, pbar: float):
    """Thread c_lo, F maximum h_m and cylinder-branch c_hi of the uniform states with pressure pbar
    (compiled bracketed roots of P(h) = pbar on the three monotone branches of P)."""
    kt = profile_table(model)
    co = coexistence(model)
    hs1, hs2 = co.spinodal
    lo, hi = model.scan_range()
    out = [C.pressure_root(model, pbar, a, b) for a, b in ((lo, hs1), (hs1, hs2), (hs2, hi))]
    return kt, out[0], out[1], out[2]


def selected_state(model: SlenderModel, Oh: float, *, n: int = 24, n_gauss: int = 20,
                   tol: float = 1e-10) -> SelectedState:
    r"""The dynamically selected state at Ohnesorge number ``Oh``: :func:`periodic_state` at the
    fastest-growing wavelength :math:`2\pi/q^*` (see the module docstring).

    Raises
    ------
    NoSolutionError
        Below the onset (no unstable mode) or where no periodic state has the required period
        and volume.
    ConvergenceError
        If the Newton polish fails (diagnostics attached).
    """
    from .dispersion import fastest_mode

    fm = fastest_mode(model, Oh)
    st = periodic_state(model, 2 * math.pi / fm.q, n=n, n_gauss=n_gauss, tol=tol)
    return SelectedState(**{k: getattr(st, k) for k in PeriodicState.field_names()},
                         Oh=float(Oh), q=fm.q, omega=fm.omega, material=st.material,
                         parameters={**st.parameters, "Oh": float(Oh)})


#: Quadrature resolution of the searches (a bracket, a Jacobian): ~1e-10 in z, a quarter of the cost.
_COARSE = (12, 10)


def periodic_state(model: SlenderModel, period: float, *, n: int = 24, n_gauss: int = 20,
                   tol: float = 1e-10) -> PeriodicState:
    r"""The periodic equilibrium of period ``period`` holding the cylinder's volume
    :math:`h_b^2 L` per period, on the branch that grows from the cylinder (string at z = 0).

    The searches (brackets, Jacobians) use a coarse quadrature (``_COARSE``); the final state and
    the residuals of its period and volume conditions use ``n, n_gauss``.  A regime whose profile's
    error estimate exceeds ``tol`` is not accepted: the next regime is tried, and if none meets
    ``tol`` a ConvergenceError names the estimates.

    Raises
    ------
    ValueError
        ``period`` not positive and finite.
    NoSolutionError
        If no periodic state has that period and volume (e.g. below the marginal wavelength).
    ConvergenceError
        If the Newton polish fails or the result misses ``tol`` (diagnostics attached).
    """
    lam = finite("period", period, 0.0)
    tol = finite("tol", tol, 0.0)
    Vt = model.base_radius ** 2 * lam  # target volume per period, units pi h0^3
    co = coexistence(model)
    kt = profile_table(model)
    par = model.par
    fine = (int(n), int(n_gauss))
    rejected = []

    def finish(prof, ell, regime):
        return PeriodicState(alpha=model.alpha, wavelength=lam, pbar=float(prof.pbar), Tbar=prof.Tbar,
                             h_min=prof.h_min, h_max=prof.h_max, sphericity=prof.sphericity, log_eps=ell,
                             regime=regime, volume_error=prof.volume / Vt - 1,
                             wavelength_error=prof.wavelength / lam - 1, error_estimate=prof.error_estimate,
                             tolerance=tol, profile=prof, material=model.material, parameters=model.parameters)

    def accept(prof, regime):
        ok = prof.error_estimate <= tol and abs(prof.volume / Vt - 1) <= tol and abs(prof.wavelength / lam - 1) <= tol
        if not ok:
            rejected.append((regime, prof.error_estimate, prof.volume / Vt - 1, prof.wavelength / lam - 1))
        return ok

    # ---- regime "coas": both plateaus exponentially long, p = p_coex to rounding
    slope_lo = abs(Q.cluster_slope(co.h1, 1.0, co.pbar, kt, par))
    slope_hi = abs(Q.cluster_slope(co.h2, -1.0, co.pbar, kt, par))
    d = build_branch(model, co.pbar, co.Tbar, End("cluster", co.h1, _ELL_REF), End("cluster", co.h2, _ELL_REF),
                     n=_COARSE[0], n_gauss=_COARSE[1])  # the estimate of the plateau lengths only
    # half period and half volume are A - (s_lo l_lo + s_hi l_hi)/2 and B - (c1^2 s_lo l_lo + c2^2 s_hi l_hi)/2
    A = d["z_hi"] - d["z_lo"] + (slope_lo + slope_hi) * _ELL_REF / 2
    B = d["V_total"] + (co.h1 ** 2 * slope_lo + co.h2 ** 2 * slope_hi) * _ELL_REF / 2
    M = np.array([[slope_lo, slope_hi], [co.h1 ** 2 * slope_lo, co.h2 ** 2 * slope_hi]]) / 2
    ell_lo, ell_hi = np.linalg.solve(M, [A - lam / 2, B - Vt / 2])
    if ell_lo < _ELL_FLAT and ell_hi < _ELL_FLAT:
        prof = periodic_from_clusters(model, co.pbar, co.Tbar, End("cluster", co.h1, ell_lo),
                                      End("cluster", co.h2, ell_hi), n=fine[0], n_gauss=fine[1])
        if accept(prof, "coas"):
            return finish(prof, float(ell_lo), "coas")
    if ell_hi < -3.0 and ell_lo < -3.0:
        # both plateaus still long: Newton on (l_lo, l_hi) with the exact two-cluster quadrature
        try:
            prof, x = _solve(lambda x, res: _coas_state(model, x, res), np.array([ell_lo, ell_hi]), lam, Vt,
                             (1e-6, 1e-6), model.alpha, fine)
            if accept(prof, "coas"):
                return finish(prof, float(x[0]), "coas")
        except (ConvergenceError, NoSolutionError, ValueError):
            pass  # the top is no longer a plateau: a bead

    # ---- regime "bead": exponentially long string, top a bead (or a moderately long cylinder)
    hs1 = co.spinodal[0]
    p_max = float(model.uniform_pressure(hs1))

    def flat_solution(pb, res):
        k_, c_lo, hm, c_hi = _states(model, pb)
        T = float(model.uniform_tension(c_lo))
        hi_end = _upper_end(model, kt, pb, T, hm, c_hi)
        if hi_end is None:
            return None
        dd = build_branch(model, pb, T, End("cluster", c_lo, _ELL_REF), hi_end, n=res[0], n_gauss=res[1])
        s = abs(Q.cluster_slope(c_lo, 1.0, pb, kt, par))
        Ab = dd["z_hi"] - dd["z_lo"] + s * _ELL_REF / 2
        Bb = dd["V_total"] + c_lo ** 2 * s * _ELL_REF / 2
        ell = 2 * (Ab - lam / 2) / s
        V = 2 * (Bb - c_lo ** 2 * (Ab - lam / 2))
        return V - Vt, ell, c_lo, T, hi_end

    memo = {}

    def mismatch(pb, res):
        key = (float(pb), res)
        if key not in memo:
            memo[key] = flat_solution(pb, res)
        r = memo[key]
        if r is None:
            raise NoSolutionError(f"pbar={pb!r}: no bead top")
        return r[0]

    # bracket in pbar (coarse): large cylinders just above p_coex (too much volume), small beads near
    # p_max (too little); scanned from the small beads down, stopping at the first sign change
    grid = co.pbar + (p_max - co.pbar) * np.array([1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.01, 0.03, 0.1, 0.2, 0.35,
                                                   0.5, 0.7, 0.9, 0.99])
    vals = np.full(grid.size, math.nan)
    i = None
    for j in range(grid.size - 1, -1, -1):
        try:
            vals[j] = mismatch(grid[j], _COARSE)
        except (NoSolutionError, ValueError):
            continue
        if j + 1 < grid.size and np.isfinite(vals[j + 1]) and vals[j] * vals[j + 1] < 0:
            i = j
            break
    if i is None:
        raise NoSolutionError(f"alpha={model.alpha!r}: no periodic state of period {lam:.6g} holds the "
                              f"cylinder's volume {Vt:.6g} (volume mismatch over pbar: {vals})")
    pb_c = brentq(lambda x: mismatch(x, _COARSE), grid[i], grid[i + 1], xtol=1e-15, rtol=1e-9)
    pb = _polish(lambda x, res: mismatch(x, res), pb_c, grid[i], grid[i + 1], fine)
    _, ell, c_lo, T, hi_end = memo[(float(pb), fine)]
    if ell < _ELL_FLAT:
        prof = periodic_from_clusters(model, pb, T + math.exp(ell), End("cluster", c_lo, ell), hi_end,
                                      n=fine[0], n_gauss=fine[1])
        if accept(prof, "bead"):
            return finish(prof, float(ell), "bead")

    # ---- regime "newton": moderate eps, full quadrature in (pbar, ell)
    def state(x, res):
        pb_, ell_ = x
        k_, c_lo_, hm_, c_hi_ = _states(model, pb_)
        T_ = float(model.uniform_tension(c_lo_)) + math.exp(ell_)
        hi_ = _upper_end(model, kt, pb_, T_, hm_, c_hi_)
        if hi_ is None:
            raise NoSolutionError("no upper turning point")
        return periodic_from_clusters(model, pb_, T_, End("cluster", c_lo_, ell_), hi_, n=res[0], n_gauss=res[1])

    prof, x = _solve(state, np.array([pb, ell]), lam, Vt, (1e-7 * max(abs(pb - co.pbar), 1e-6), 1e-6), model.alpha,
                     fine)
    if accept(prof, "newton"):
        return finish(prof, float(x[1]), "newton")
    raise ConvergenceError(
        f"periodic_state: no regime meets tol={tol:g} at alpha={model.alpha!r}, period={lam!r} "
        f"(error estimates and volume/period errors per regime: {rejected})", {"rejected": rejected})


def _polish(f, x0, lo, hi, fine):
    """Root of the fine mismatch ``f(x, fine)`` next to the coarse root ``x0``: Newton steps with the
    slope of the (cheap) coarse mismatch, which agrees with the fine one to ~1e-10; each step is
    checked on the fine mismatch, and Brent on [lo, hi] is the fall-back."""
    dx = max(1e-7 * abs(x0), 1e-12)
    slope = (f(x0 + dx, _COARSE) - f(x0 - dx, _COARSE)) / (2 * dx)
    x, fx = x0, f(x0, fine)
    for _ in range(6):
        if fx == 0.0 or not (slope != 0.0 and math.isfinite(slope)):
            break
        xn = x - fx / slope
        if not lo <= xn <= hi:
            break
        fn = f(xn, fine)
        if abs(xn - x) <= 4.5e-16 * abs(xn) or abs(fn) >= abs(fx):
            return xn if abs(fn) < abs(fx) else x
        x, fx = xn, fn
    else:
        return x
    return brentq(lambda v: f(v, fine), lo, hi, xtol=1e-15, rtol=8.9e-16)


def _coas_state(model, x, res):
    """Periodic state with both ends plateaus: log eps of string and cylinder given; pbar from
    T_u(c_lo(p)) - T_u(c_hi(p)) = eps_hi - eps_lo (well conditioned: slope c_hi^2 - c_lo^2)."""
    ell_lo, ell_hi = x
    co = coexistence(model)
    e_lo, e_hi = math.exp(ell_lo), math.exp(ell_hi)
    de = e_hi - e_lo
    c1, c2 = co.h1, co.h2
    if abs(de) < 1e-10:
        pb = co.pbar + de / (c2 ** 2 - c1 ** 2)  # O(de^2) ~ 1e-20 neglected
    else:
        def delta(p):
            _, a, _, b = _states(model, p)
            return float(model.uniform_tension(a) - model.uniform_tension(b)) - de

        span = 2 * abs(de) / (c2 ** 2 - c1 ** 2) + 1e-12
        pb = brentq(delta, co.pbar - span, co.pbar + span, xtol=1e-16, rtol=8.9e-16)
    _, c_lo, _, c_hi = _states(model, pb)
    T = float(model.uniform_tension(c_lo)) + e_lo
    return periodic_from_clusters(model, pb, T, End("cluster", c_lo, ell_lo), End("cluster", c_hi, ell_hi),
                                  n=res[0], n_gauss=res[1])


def _solve(state, x, lam, Vt, steps, alpha, fine, tol=1e-13):
    """Newton (:func:`capelastic.numerics.newton.newton`) on (wavelength/lam - 1, volume/Vt - 1) = 0:
    the residual from the fine quadrature, the Jacobian by finite differences of the coarse one
    (accurate to ~1e-10: the iteration still converges, at a rate of that size)."""
    from ...numerics.newton import fd_jacobian, newton

    last = {}

    def residual_at(x, res):
        prof = state(x, res)
        if res == fine:
            last["prof"], last["x"] = prof, np.array(x, copy=True)
        return np.array([prof.wavelength / lam - 1, prof.volume / Vt - 1])

    jac = lambda x: fd_jacobian(lambda v: residual_at(v, _COARSE), x, residual_at(x, _COARSE), steps)  # noqa: E731
    try:
        res = newton(lambda x: residual_at(x, fine), x, jacobian=jac, tol=tol, maxiter=40, line_search=True,
                     max_backtracks=29, what=f"periodic state (alpha={alpha!r})")
    except (NoSolutionError, ValueError) as exc:
        raise ConvergenceError(f"periodic state: Newton left the admissible states at alpha={alpha!r} ({exc})",
                               {}) from None
    if not np.array_equal(last.get("x"), res.x):
        residual_at(res.x, fine)
    return last["prof"], res.x

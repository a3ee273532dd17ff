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

import attrs
import numpy as np
from scipy.optimize import brentq

from ..errors import ConvergenceError, NoSolutionError
from ..models._slender import SlenderModel
from .coexistence import _scan_range, coexistence
from .profiles import End, build_branch, periodic_from_clusters

#: log eps below which the profile shape no longer depends on eps (flat part of >= 40 in v and
#: T shifted by less than rounding): the string length is then exactly linear in log eps.
_ELL_FLAT = -120.0
_ELL_REF = -1000.0


@attrs.frozen(eq=False)
class SelectedState:
    r"""The dynamically selected periodic equilibrium.

    Attributes
    ----------
    wavelength : float
        :math:`\lambda^* = 2\pi/q^*` (units h0).
    q, omega : float
        Fastest-growing wavenumber and its growth rate.
    pbar, Tbar : float
        Constants of the profile (``nd_P``, ``nd_T``).
    h_min, h_max : float
        String and bead (or cylinder) radii.
    sphericity : float
        :math:`\kappa h_{max}/2` at the top of the bead.
    log_eps : float
        :math:`\log(\bar T - T_u(h_{string}))`, the exponentially small tension excess of the string.
    regime : str
        ``"bead"``, ``"coas"`` or ``"newton"`` (see module docstring).
    profile : Profile
        One period of the state, :math:`h_{min}` at z = 0.
    """

    alpha: float
    Oh: float
    wavelength: float
    q: float
    omega: float
    pbar: float
    Tbar: float
    h_min: float
    h_max: float
    sphericity: float
    log_eps: float
    regime: str
    volume_error: float
    wavelength_error: float
    profile: object

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in ("alpha", "Oh", "wavelength", "q", "omega", "pbar", "Tbar", "h_min",
                                              "h_max", "sphericity", "log_eps", "regime", "volume_error",
                                              "wavelength_error")}


def bead_asymptote(Oh: float) -> float:
    r"""Large-alpha bead radius ``bead_asymp``: :math:`(2+3\sqrt2\,Oh)^{1/6}(3\pi/2)^{1/3}`."""
    return (2 + 3 * math.sqrt(2) * Oh) ** (1 / 6) * (1.5 * math.pi) ** (1 / 3)


def selection_radius(alpha: float, Oh: float) -> float:
    r"""Bead radius of ``eq:selection`` (all volume in a sphere, neo-Hookean, no pre-stretch)."""
    return (1.5 * math.pi * math.sqrt((2 + 3 * math.sqrt(2) * Oh) / (1 - 6 / alpha))) ** (1 / 3)


def _upper_end(model, k, pbar, T, hm, c_hi, near=0.1):
    Fc = k._F(c_hi, pbar, T, model.par)
    if not Fc < 0:
        return None
    b = k.root_F(hm, c_hi, pbar, T, model.par)
    if abs(c_hi - b) < near * abs(c_hi - hm):
        return End("cluster", c_hi, math.log(-Fc))
    return End("simple", b)


def _states(model: SlenderModel, pbar: float):
    """Thread c_lo, F maximum h_m and cylinder-branch c_hi of the uniform states with pressure pbar."""
    k = model.kernels("profile")
    co = coexistence(model)
    hs1, hs2 = co.spinodal
    lo, hi = _scan_range(model)
    P = model.uniform_pressure
    c_lo = brentq(lambda x: P(x) - pbar, lo, hs1, xtol=1e-16, rtol=8.9e-16)
    hm = brentq(lambda x: P(x) - pbar, hs1, hs2, xtol=1e-16, rtol=8.9e-16)
    c_hi = brentq(lambda x: P(x) - pbar, hs2, hi, xtol=1e-16, rtol=8.9e-16)
    return k, c_lo, hm, c_hi


def selected_state(model: SlenderModel, Oh: float, *, n: int = 24) -> SelectedState:
    r"""The dynamically selected state at Ohnesorge number ``Oh`` (see module docstring).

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
    lam = 2 * math.pi / fm.q
    Vt = model.base_radius ** 2 * lam  # target volume per period, units pi h0^3
    co = coexistence(model)
    k = model.kernels("profile")
    par = model.par

    def finish(prof, ell, regime):
        return SelectedState(alpha=model.alpha, Oh=float(Oh), wavelength=lam, q=fm.q, omega=fm.omega,
                             pbar=float(prof.pbar), Tbar=prof.Tbar, h_min=prof.h_min, h_max=prof.h_max,
                             sphericity=prof.sphericity, log_eps=ell, regime=regime,
                             volume_error=prof.volume / Vt - 1, wavelength_error=prof.wavelength / lam - 1,
                             profile=prof)

    # ---- regime "coas": both plateaus exponentially long, p = p_coex to rounding
    slope_lo = abs(k.cluster_slope(co.h1, 1.0, co.pbar, par))
    slope_hi = abs(k.cluster_slope(co.h2, -1.0, co.pbar, par))
    d = build_branch(model, co.pbar, co.Tbar, End("cluster", co.h1, _ELL_REF), End("cluster", co.h2, _ELL_REF), n=n)
    # half period and half volume are A - (s_lo l_lo + s_hi l_hi)/2 and B - (c1^2 s_lo l_lo + c2^2 s_hi l_hi)/2
    A = d["z_hi"] - d["z_lo"] + (slope_lo + slope_hi) * _ELL_REF / 2
    B = d["V_total"] + (co.h1 ** 2 * slope_lo + co.h2 ** 2 * slope_hi) * _ELL_REF / 2
    M = np.array([[slope_lo, slope_hi], [co.h1 ** 2 * slope_lo, co.h2 ** 2 * slope_hi]]) / 2
    ell_lo, ell_hi = np.linalg.solve(M, [A - lam / 2, B - Vt / 2])
    if ell_lo < _ELL_FLAT and ell_hi < _ELL_FLAT:
        prof = periodic_from_clusters(model, co.pbar, co.Tbar, End("cluster", co.h1, ell_lo),
                                      End("cluster", co.h2, ell_hi), n=n)
        return finish(prof, float(ell_lo), "coas")
    if ell_hi < -3.0 and ell_lo < -3.0:
        # both plateaus still long: Newton on (l_lo, l_hi) with the exact two-cluster quadrature
        try:
            prof, x = _newton(lambda x: _coas_state(model, x, n), np.array([ell_lo, ell_hi]), lam, Vt,
                              (1e-6, 1e-6), model.alpha)
            return finish(prof, float(x[0]), "coas")
        except (ConvergenceError, NoSolutionError, ValueError):
            pass  # the top is no longer a plateau: a bead

    # ---- regime "bead": exponentially long string, top a bead (or a moderately long cylinder)
    hs1 = co.spinodal[0]
    p_max = float(model.uniform_pressure(hs1))

    def flat_solution(pb):
        k_, c_lo, hm, c_hi = _states(model, pb)
        T = float(model.uniform_tension(c_lo))
        hi_end = _upper_end(model, k, pb, T, hm, c_hi)
        if hi_end is None:
            return None
        dd = build_branch(model, pb, T, End("cluster", c_lo, _ELL_REF), hi_end, n=n)
        s = abs(k.cluster_slope(c_lo, 1.0, pb, par))
        Ab = dd["z_hi"] - dd["z_lo"] + s * _ELL_REF / 2
        Bb = dd["V_total"] + c_lo ** 2 * s * _ELL_REF / 2
        ell = 2 * (Ab - lam / 2) / s
        V = 2 * (Bb - c_lo ** 2 * (Ab - lam / 2))
        return V - Vt, ell, c_lo, T, hi_end

    # bracket in pbar: large cylinders just above p_coex (too much volume), small beads near p_max
    grid = co.pbar + (p_max - co.pbar) * np.array([1e-12, 1e-9, 1e-6, 1e-4, 1e-3, 0.01, 0.03, 0.1, 0.2, 0.35,
                                                   0.5, 0.7, 0.9, 0.99])
    vals = []
    for pb in grid:
        try:
            r = flat_solution(pb)
        except (NoSolutionError, ValueError):
            r = None
        vals.append(r[0] if r is not None else math.nan)
    vals = np.array(vals)
    idx = [i for i in range(len(grid) - 1) if np.isfinite(vals[i]) and np.isfinite(vals[i + 1])
           and vals[i] * vals[i + 1] < 0]
    if not idx:
        raise NoSolutionError(f"alpha={model.alpha!r}, Oh={Oh!r}: no periodic state of period {lam:.6g} holds the "
                              f"cylinder's volume {Vt:.6g} (volume mismatch over pbar: {vals})")
    i = idx[0]
    pb = brentq(lambda x: flat_solution(x)[0], grid[i], grid[i + 1], xtol=1e-15, rtol=8.9e-16)
    _, ell, c_lo, T, hi_end = flat_solution(pb)
    if ell < _ELL_FLAT:
        prof = periodic_from_clusters(model, pb, T + math.exp(ell), End("cluster", c_lo, ell), hi_end, n=n)
        return finish(prof, float(ell), "bead")

    # ---- regime "newton": moderate eps, full quadrature in (pbar, ell)
    def state(x):
        pb_, ell_ = x
        k_, c_lo_, hm_, c_hi_ = _states(model, pb_)
        T_ = float(model.uniform_tension(c_lo_)) + math.exp(ell_)
        hi_ = _upper_end(model, k, pb_, T_, hm_, c_hi_)
        if hi_ is None:
            raise NoSolutionError("no upper turning point")
        return periodic_from_clusters(model, pb_, T_, End("cluster", c_lo_, ell_), hi_, n=n)

    prof, x = _newton(state, np.array([pb, ell]), lam, Vt, (1e-7 * max(abs(pb - co.pbar), 1e-6), 1e-6), model.alpha)
    return finish(prof, float(x[1]), "newton")


def _coas_state(model, x, n):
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
    return periodic_from_clusters(model, pb, T, End("cluster", c_lo, ell_lo), End("cluster", c_hi, ell_hi), n=n)


def _newton(state, x, lam, Vt, steps, alpha, tol=1e-13, maxit=40):
    """Damped Newton on (wavelength/lam - 1, volume/Vt - 1) = 0 with a finite-difference Jacobian of
    the (smooth, spectrally accurate) quadrature."""

    def residual(x):
        prof = state(x)
        return np.array([prof.wavelength / lam - 1, prof.volume / Vt - 1]), prof

    hist = []
    r, prof = residual(x)
    for it in range(maxit):
        hist.append((x.copy(), r.copy()))
        if np.max(np.abs(r)) < tol:
            return prof, x
        J = np.empty((2, 2))
        for j in range(2):
            xp = x.copy()
            xp[j] += steps[j]
            J[:, j] = (residual(xp)[0] - r) / steps[j]
        dx = np.linalg.solve(J, -r)
        t = 1.0
        ok = False
        for _ in range(30):
            xn = x + t * dx
            try:
                rn, pn = residual(xn)
                if np.max(np.abs(rn)) < np.max(np.abs(r)):
                    ok = True
                    break
            except (NoSolutionError, ValueError):
                pass
            t *= 0.5
        if not ok:
            break
        x, r, prof = xn, rn, pn
    raise ConvergenceError(f"selected_state: Newton did not converge at alpha={alpha!r} "
                           f"(last residual {r}, {len(hist)} iterations)", {"history": hist})

r"""The phase map of the elastic Rayleigh-Plateau instability (the paper's Fig. 3).

Curves, all functions of alpha for one material and Ohnesorge number:

* COAS string :math:`h_1` and cylinder :math:`h_2` (``eq_P``, ``eq_T``; blue dashed) from the
  critical point :math:`(\alpha_c, h_c)` (open circle) on;
* the BOAS region (grey): bead radii :math:`h_{max}` of the solitary-bead family whose sphericity
  :math:`\kappa h_{max}/2` exceeds 0.6;
* the dynamically selected string :math:`h_{min}` and bead :math:`h_{max}` (orange) from the onset
  :math:`\alpha_s(h_b)` (orange circles: the COAS pair there) on;
* the large-alpha bead asymptote ``bead_asymp`` (black dashed);
* markers: final states of slender time-stepped runs (periodic domain of a few fastest wavelengths,
  random perturbation), string radius and the mean of the bead maxima, located between the grid
  nodes (:func:`located_extremum`), not read off them.

The selected states are computed through :func:`capelastic.sweeps.sweep` (joblib or dask).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..errors import ConvergenceError, NoSolutionError
from ..models import SlenderModel
from ..results.phase_map import DYNAMICS_AMPLITUDE, DYNAMICS_STOP_GROWTH_TIMES, PhaseMap




#: Quadrature of the solitary beads of the BOAS band and the tolerance it is held to: the band is a
#: graphical criterion (sphericity above a threshold), for which ~1e-7 in h is ample.
BAND_QUADRATURE = (10, 8)
BAND_TOL = 1e-4


def _boas_band(model: SlenderModel, threshold: float, n: int = 40):
    """(R_lo, R_hi): range of bead radii on the solitary-bead family with sphericity > threshold."""
    co = model.coexistence()
    p_hi = float(model.uniform_pressure(co.spinodal[0]))
    # bead pressures from just above coexistence (long cylinders) to the small-bead end
    u = np.geomspace(1e-8, 1 - 1e-3, n)
    R, S = [], []
    for x in u:
        try:
            b = model.bead(co.pbar + (p_hi - co.pbar) * x, n=BAND_QUADRATURE[0], n_gauss=BAND_QUADRATURE[1],
                           tol=BAND_TOL)
        except (NoSolutionError, ValueError, ConvergenceError):
            continue  # a bead outside the family's range, or one the band's quadrature does not resolve
        R.append(b.h_max)
        S.append(b.sphericity)
    R, S = np.array(R), np.array(S)
    sel = S > threshold
    if not sel.any():
        return math.nan, math.nan
    return float(R[sel].min()), float(R[sel].max())


def _dynamics_marker(model: SlenderModel, Oh: float, periods: int, n: int, seed: int):
    s = model.selected_state(Oh)
    L = periods * s.wavelength
    # white noise over the resolved modes (as from rounding errors): every wavelength starts equal,
    # so the linear growth alone selects; h^2 = h_b^2 (1 + a p) keeps the mean volume
    rng = np.random.default_rng(seed)
    z = np.linspace(0.0, L, 4 * n, endpoint=False)
    ks = np.arange(1, n // 8 + 1)
    p = rng.standard_normal(len(ks)) @ np.cos(2 * np.pi * np.outer(ks, z) / L) \
        + rng.standard_normal(len(ks)) @ np.sin(2 * np.pi * np.outer(ks, z) / L)
    p /= np.max(np.abs(p))
    hb = model.base_radius
    h0 = hb * np.sqrt(1 + DYNAMICS_AMPLITUDE * p)
    # Stop once the instability has saturated, t = 2.5 log(1/a) / omega*: later the beads coarsen
    # slowly by draining through the string (Ostwald-like ripening over t ~ 1e3-1e4), which the
    # selection argument -- and the paper's markers -- do not address.
    t_stop = DYNAMICS_STOP_GROWTH_TIMES * math.log(1 / DYNAMICS_AMPLITUDE) / s.omega
    r = model.evolve(Oh=Oh, length=L, n=n, initial=(z, h0, np.zeros_like(z)), output=None, t_end=t_stop,
                     steady_tol=1e-8, progress=False)
    h = r.h
    # a bead whose top falls between two equal samples is one peak, not two (it would weigh double
    # in the mean): >= on the left, > on the right
    peaks = [located_extremum(h, i, "max") for i in range(len(h))
             if h[i] >= h[i - 1] and h[i] > h[(i + 1) % len(h)] and h[i] > 1.0]
    h_max = float(np.mean(peaks)) if peaks else located_extremum(h, int(np.argmax(h)), "max")
    return located_extremum(h, int(np.argmin(h)), "min"), h_max, r.status


def located_extremum(h, i: int, kind: str) -> float:
    r"""The maximum (``kind="max"``) or minimum of periodic samples ``h`` on a uniform grid near the
    grid extremum ``i``: the stationary value of the quartic through the five samples
    ``i - 2 .. i + 2`` (periodic), found by Newton on its derivative within one cell of ``i``.

    The grid value itself is off by up to :math:`|h''|\,\Delta z^2/8` when the true extremum lies
    between nodes (a bead top of the phase map's slender runs, 256 cells over four wavelengths,
    :math:`h'' \approx 1/2` at alpha = 50: up to ~4e-3); the quartic's error is
    :math:`O(\Delta z^4)`.  Where the quartic has no extremum of
    that kind within the cell (a flat or noisy top), the sample is returned."""
    if kind not in ("max", "min"):
        raise ValueError(f"kind={kind!r}: 'max' or 'min'")
    h = np.asarray(h, dtype=float)
    M = len(h)
    if M < 5:
        return float(h[i])
    P = np.polynomial.polynomial
    c = P.polyfit(np.arange(-2.0, 3.0), h[(i + np.arange(-2, 3)) % M], 4)
    d1, d2 = P.polyder(c), P.polyder(c, 2)
    flat = 1e-12 * max(float(np.max(np.abs(h))), 1e-300)  # curvature at the rounding level of h
    u = 0.0
    for _ in range(30):
        curv = P.polyval(u, d2)
        if (curv > -flat) if kind == "max" else (curv < flat):
            return float(h[i])  # no extremum of that kind here
        step = P.polyval(u, d1) / curv
        u -= step
        if abs(u) > 1.0:
            return float(h[i])
        if abs(step) < 1e-13:
            break
    v = float(P.polyval(u, c))
    return max(v, float(h[i])) if kind == "max" else min(v, float(h[i]))


def phase_map(material, *, Oh: float = 1.0, alpha_range=(None, 1000.0), n_alpha: int = 40, prestretch: float = 1.0,
              dynamics_alpha=(10.0, 50.0, 200.0), dynamics_periods: int = 4, dynamics_n: int = 256,
              sphericity_threshold: float = 0.6, n_jobs: int = 1, backend: str = "loky", progress=None,
              seed: int = 1) -> PhaseMap:
    """Compute every curve of the phase map (see module docstring).

    Parameters
    ----------
    material : Material
    Oh : float
        Ohnesorge number of the selection (``Oh >= 0``).
    alpha_range : (float or None, float)
        Range of alpha; ``None`` as the lower end starts at the critical point.
    n_alpha : int
        Points per curve (log-spaced).
    dynamics_alpha : sequence of float
        Where to add time-stepped markers (empty: none).
    n_jobs, backend
        Passed to :func:`capelastic.sweeps.sweep` for the selected states.
    """
    from ..solvers.slender.coexistence import critical_point
    from ..solvers.slender.dispersion import check_Oh, onset
    from ..solvers.slender.selection import bead_asymptote
    from .sweeps import study_selected_state, sweep

    t0 = time.perf_counter()
    Oh = check_Oh(Oh)
    if n_alpha < 3:
        raise ValueError(f"n_alpha={n_alpha!r} must be >= 3")
    cp = critical_point(material)
    a_lo = cp.alpha_c if alpha_range[0] is None else float(alpha_range[0])
    a_hi = float(alpha_range[1])
    if not (a_hi > a_lo > 0):
        raise ValueError(f"alpha_range={alpha_range!r} must satisfy 0 < lo < hi")
    a_on = onset(material, prestretch=prestretch)

    # COAS pair from (just above) the critical point
    coas_a = np.geomspace(max(a_lo, cp.alpha_c * (1 + 1e-6)), a_hi, n_alpha)
    h1, h2 = [], []
    for a in coas_a:
        r = SlenderModel(material, alpha=a).coexistence()
        h1.append(r.h1)
        h2.append(r.h2)
    coas_a = np.concatenate([[cp.alpha_c], coas_a])
    h1 = np.concatenate([[cp.h_c], h1])
    h2 = np.concatenate([[cp.h_c], h2])

    # BOAS region on the solitary-bead families
    boas_a = np.geomspace(max(a_lo, cp.alpha_c * 1.05, 8.0), a_hi, max(n_alpha // 2, 3))
    band = np.array([_boas_band(SlenderModel(material, alpha=a), sphericity_threshold) for a in boas_a])

    # dynamically selected states (through the sweep machinery)
    sel_a = np.geomspace(max(a_lo, a_on) * (1 + 1e-3), a_hi, n_alpha)
    # the sweep ships numbers and strings only: the law by its class path, its parameters by name
    spec = f"{type(material).__module__}:{type(material).__qualname__}"
    kw = {"Oh": [Oh], "material": [spec], "prestretch": [prestretch],
          **{k: [v] for k, v in material.parameters.items()}}
    res = sweep(study_selected_state, {"alpha": list(sel_a), **kw}, n_jobs=n_jobs, backend=backend,
                progress=progress)
    sel_min = np.array(res.column("h_min"))
    sel_max = np.array(res.column("h_max"))
    sel_lam = np.array(res.column("wavelength"))
    onset_pair = (math.nan, math.nan)
    if prestretch == 1.0 and a_on > cp.alpha_c:
        r6 = SlenderModel(material, alpha=a_on).coexistence()
        onset_pair = (r6.h1, r6.h2)

    dyn = []
    for a in dynamics_alpha:
        if a_lo <= a <= a_hi and a > a_on:
            dyn.append((a, *_dynamics_marker(SlenderModel(material, alpha=a, prestretch=prestretch), Oh,
                                             dynamics_periods, dynamics_n, seed)[:2]))
    dyn = np.array(dyn).reshape(-1, 3)
    try:
        r_inf = bead_asymptote(Oh, material, prestretch)
    except NoSolutionError:
        r_inf = math.nan  # no large-alpha limit for this law: not drawn
    return PhaseMap(material=material, parameters={"Oh": Oh, "prestretch": prestretch, **material.parameters},
                    Oh=Oh, prestretch=prestretch, critical_point=cp, onset=a_on,
                    coas_alpha=coas_a, coas_h1=h1, coas_h2=h2, boas_alpha=boas_a, boas_R_lo=band[:, 0],
                    boas_R_hi=band[:, 1], sel_alpha=sel_a, sel_h_min=sel_min, sel_h_max=sel_max,
                    sel_wavelength=sel_lam, onset_pair=onset_pair, bead_asymptote=r_inf,
                    dyn_alpha=dyn[:, 0], dyn_h_min=dyn[:, 1], dyn_h_max=dyn[:, 2],
                    sphericity_threshold=sphericity_threshold, seconds=time.perf_counter() - t0)

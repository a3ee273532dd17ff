"""Work-precision of the COAS front at alpha = 102 (neo-Hookean): capelastic's quadrature against
scipy solve_ivp, measured in one run, on two forms a user would write:

* the first-order form ``nd_T``: :math:`h' = \sqrt{f(h)}` from the tension integral, integrated from
  h = 1 (z = 0) towards both plateaus, each with a terminal event when h' has fallen to 1e-6 of
  its maximum (beyond it h is the plateau) -- the strongest simple baseline (DOP853).  The event
  sits above the rounding floor of f(h) (a difference of O(1) terms whose square root is ~1e-8 of
  the slope's maximum): a lower threshold (1e-12, tried) leaves the error unchanged but makes the
  step-size control chase rounding noise near the plateau, 10-100x slower at rtol <= 1e-11;
* the second-order form ``nd_P`` from the middle of the front (DOP853, LSODA).

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_profiles.py

The error is max |h(z) - h_ref(z)| over 41 points of z in [-3, 30] (z measured from h = 1 for every
method), with the reference from a 40-digit mpmath quadrature of z(h) (independent of all
solvers): for a computed pair (z_i, h_i) the error in h is |z_i - z_ref(h_i)| * |h'(h_i)|, so a
point is never compared with a lucky grid value.  The time is what a user waits for the whole
front, once compiled: capelastic = build the front + evaluate h at the 41 points; solve_ivp =
integrate with dense output + evaluate.
"""

from __future__ import annotations

import math
import time
import timeit

import mpmath as mp
import numpy as np
from scipy.integrate import solve_ivp

import capelastic as ce
from capelastic.solvers.slender.profiles import End, build_branch
from capelastic.results.profile import Profile

ALPHA = 102.0
Z = np.linspace(-3.0, 30.0, 41)


def reference():
    mp.mp.dps = 40
    a = mp.mpf(ALPHA)
    P = lambda h: 1 / h + (2 * h**2 - 1 / (2 * h**4)) / a  # noqa: E731
    Tu = lambda h: h + (1 / h**2 - h**4) / a  # noqa: E731
    co = ce.SlenderModel(ce.NeoHookean(), alpha=ALPHA).coexistence()
    h1, h2 = mp.findroot([lambda x, y: P(x) - P(y), lambda x, y: Tu(x) - Tu(y)], (mp.mpf(co.h1), mp.mpf(co.h2)))
    pb, T = P(h1), Tu(h1)

    def slope(h):
        D = T - (1 / (2 * h**2) + h**4) / a + pb * h**2
        return mp.sqrt((4 * h**2 - D**2) / D**2)

    h0 = mp.mpf(1)  # z = 0 where h = 1, for every method

    def err(z, h):
        out = 0.0
        for zi, hi in zip(z, h):
            hi = mp.mpf(float(hi))
            if not (h1 < hi < h2):
                # beyond the plateau: the error is the distance from the band
                out = max(out, float(max(h1 - hi, hi - h2, 0)))
                continue
            zr = mp.quad(lambda x: 1 / slope(x), [h0, hi])
            out = max(out, float(abs(zi - zr) * slope(hi)))
        return out

    return err, float(h1), float(h2), float(pb), float(T)


def ours(model, n, ng):
    co = model.coexistence()
    def run():
        d = build_branch(model, co.pbar, co.Tbar, End("cluster", co.h1), End("cluster", co.h2), n=n, n_gauss=ng)
        p = Profile(model, "front", d)
        p._shift(float(p._z_of_rising(np.array([1.0]))[0]))  # z = 0 at h = 1, like the baselines
        return p.h(Z)

    return run


def baseline(method, rtol, h1, h2, pb, T):
    a = ALPHA

    def rhs(z, y):  # nd_P solved for h'' (plain Python, as a user would write it)
        h, hp = y
        q = 1 + hp * hp
        Pel = (2 * h * h - 1 / (2 * h**4)) / a
        return [hp, q / h + q**1.5 * (Pel - pb)]

    hm = 1.0
    D = T - (1 / (2 * hm**2) + hm**4) / a + pb * hm**2
    s0 = math.sqrt((4 * hm * hm - D * D) / (D * D))

    def run():
        fw = solve_ivp(rhs, (0, Z[-1]), [hm, s0], method=method, rtol=rtol, atol=rtol * 1e-2, dense_output=True)
        bw = solve_ivp(rhs, (0, Z[0]), [hm, s0], method=method, rtol=rtol, atol=rtol * 1e-2, dense_output=True)
        return np.where(Z >= 0, fw.sol(np.maximum(Z, 0))[0], bw.sol(np.minimum(Z, 0))[0])

    return run


def baseline_nd_T(rtol, h1, h2, pb, T):
    """The first-order form: h' = sqrt(f(h)) from nd_T, from h = 1 to both plateaus (terminal events)."""
    a = ALPHA

    def slope(h):
        D = T - (1 / (2 * h**2) + h**4) / a + pb * h**2
        return math.sqrt(max((4 * h * h - D * D) / (D * D), 0.0))

    smax = max(slope(x) for x in np.linspace(h1, h2, 200)[1:-1])

    def rhs(z, y):  # the rising front: dh/dz = +sqrt(f(h)) in both directions of integration
        return [slope(y[0])]

    def flat(z, y):  # h' has fallen to 1e-6 of its maximum: the plateau (above f's rounding floor)
        return slope(y[0]) - 1e-6 * smax

    flat.terminal = True

    def run():
        fw = solve_ivp(rhs, (0, Z[-1]), [1.0], method="DOP853", rtol=rtol, atol=rtol * 1e-2, dense_output=True,
                       events=flat)
        bw = solve_ivp(rhs, (0, Z[0]), [1.0], method="DOP853", rtol=rtol, atol=rtol * 1e-2, dense_output=True,
                       events=flat)
        out = np.empty_like(Z)
        for i, z in enumerate(Z):
            s = fw if z >= 0 else bw
            if abs(z) <= abs(s.t[-1]):
                out[i] = s.sol(z)[0]
            else:
                out[i] = h2 if z >= 0 else h1
        return out

    return run


def timed(run, number=None):
    run()  # compile / warm
    if number is None:
        t = time.perf_counter()
        run()
        number = max(1, int(0.3 / max(time.perf_counter() - t, 1e-6)))
    return min(timeit.repeat(run, number=number, repeat=3)) / number


def main():
    err, h1, h2, pb, T = reference()
    model = ce.SlenderModel(ce.NeoHookean(), alpha=ALPHA)
    rows = []
    from capelastic.solvers.slender import profiles as P

    defaults = P.PANEL_FIRST, P.PANEL_GROWTH
    for (first, growth) in (defaults, (1.0, 3.0)):
        P.PANEL_FIRST, P.PANEL_GROWTH = first, growth  # panel grading at plateaus (default 0.25, x2)
        for n, ng in [(8, 6), (10, 8), (12, 10), (16, 12), (24, 20)]:
            run = ours(model, n, ng)
            rows.append((f"capelastic n={n} gauss={ng} grade={first:g}x{growth:g}", timed(run), err(Z, run())))
    P.PANEL_FIRST, P.PANEL_GROWTH = defaults
    for rtol in (1e-8, 1e-10, 1e-11, 1e-12, 1e-13):
        run = baseline_nd_T(rtol, h1, h2, pb, T)
        try:
            rows.append((f"solve_ivp nd_T DOP853 rtol={rtol:g}", timed(run, number=1), err(Z, run())))
        except Exception as exc:  # noqa: BLE001
            rows.append((f"solve_ivp nd_T DOP853 rtol={rtol:g}", math.nan, f"failed: {exc}"))
    for method in ("DOP853", "LSODA"):
        for rtol in (1e-6, 1e-8, 1e-10, 1e-12, 1e-13):
            run = baseline(method, rtol, h1, h2, pb, T)
            try:
                rows.append((f"solve_ivp nd_P {method} rtol={rtol:g}", timed(run, number=1), err(Z, run())))
            except Exception as exc:  # noqa: BLE001
                rows.append((f"solve_ivp nd_P {method} rtol={rtol:g}", math.nan, f"failed: {exc}"))
    print(f"COAS front, neo-Hookean, alpha = {ALPHA}; error = max |h - h_ref| over {len(Z)} points in z in [-3, 30]")
    print(f"{'method':46s} {'time [ms]':>10s} {'max error':>12s}")
    for name, t, e in rows:
        es = f"{e:12.2e}" if isinstance(e, float) else e
        print(f"{name:46s} {t * 1e3:10.3f} {es}")
    # speed-up at equal error: cheapest baseline reaching each of our errors
    print()
    for name, t, e in rows[:len([r for r in rows if r[0].startswith('capelastic')])]:
        better = [(tb, nb) for nb, tb, eb in rows if nb.startswith("solve_ivp") and isinstance(eb, float) and eb <= e]
        if better:
            tb, nb = min(better)
            print(f"{name}: error {e:.1e}; fastest solve_ivp at that error: {nb} in {tb * 1e3:.1f} ms -> {tb / t:.0f}x")
        else:
            print(f"{name}: error {e:.1e}; no solve_ivp setting reaches it")


if __name__ == "__main__":
    main()

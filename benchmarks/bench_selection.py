"""selected_state across alpha: time per state and its accuracy, next to the shooting a user would
write with scipy (solve_ivp DOP853 on nd_P from the string's turning point + fsolve on the period and
volume conditions), measured in the same run.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_selection.py

Accuracy of a state: the relative errors of its period (target 2 pi/q*) and volume per period
(target the cylinder's), and how constant T and pbar are along it, each evaluated on the returned
profile.  For the baseline, period and volume come from its own integration (what its user sees).
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

import capelastic as ce
from capelastic.solvers.slender.dispersion import fastest_mode

OH = 1.0
ALPHAS = [6.5, 10.0, 20.0, 50.0, 100.0, 500.0, 1e3, 1e4]


def ours(alpha):
    m = ce.SlenderModel(ce.NeoHookean(), alpha=alpha)
    m.selected_state(OH)  # warm (compiled kernels, coexistence cache)
    t = time.perf_counter()
    s = ce.SlenderModel(ce.NeoHookean(), alpha=alpha).selected_state(OH)
    dt = time.perf_counter() - t
    p = s.profile
    z = np.linspace(0, p.wavelength, 2001)
    cons = max(np.max(np.abs(p.T(z) / p.Tbar - 1)), np.max(np.abs(p.pbar_of(z) / p.pbar - 1)))
    return dt, max(abs(s.volume_error), abs(s.wavelength_error)), cons, s


def baseline(alpha, guess):
    """Shoot from the string's minimum h0 (h' = 0) with nd_P; unknowns (h0, pbar)."""
    a = alpha
    m = ce.SlenderModel(ce.NeoHookean(), alpha=alpha)
    lam = 2 * math.pi / fastest_mode(m, OH).q

    def rhs(z, y, pb):
        h, hp, V = y
        q = 1 + hp * hp
        return [hp, q / h + q**1.5 * ((2 * h * h - 1 / (2 * h**4)) / a - pb), h * h]

    def top(z, y, pb):
        return y[1]

    top.terminal, top.direction = True, -1

    def half(x):
        h0, pb = x
        sol = solve_ivp(rhs, (0, 10 * lam), [h0, 0.0, 0.0], args=(pb,), method="DOP853", rtol=1e-12, atol=1e-14,
                        events=top)
        if not sol.t_events[0].size:
            return np.array([1.0, 1.0]), None
        zt = sol.t_events[0][0]
        Vt = sol.y_events[0][0][2]
        return np.array([2 * zt / lam - 1, 2 * Vt / lam - 1]), sol

    t = time.perf_counter()
    x, info, ier, msg = fsolve(lambda x: half(x)[0], guess, full_output=True, xtol=1e-13)
    dt = time.perf_counter() - t
    r, sol = half(x)
    return dt, float(np.max(np.abs(r))), ier == 1, x


def main():
    print(f"selected_state, neo-Hookean, Oh = {OH}")
    print(f"{'alpha':>8s} {'regime':>7s} {'ours [s]':>9s} {'ours err':>9s} {'T,p const':>9s} "
          f"{'log eps':>8s} | {'shoot [s]':>9s} {'shoot err':>9s} {'converged':>9s}")
    for a in ALPHAS:
        dt, e, cons, s = ours(a)
        # the baseline gets our answer, perturbed by 1e-3, as its initial guess (a generous start)
        g = np.array([s.h_min * (1 + 1e-3), s.pbar * (1 + 1e-3)])
        try:
            bt, be, ok, x = baseline(a, g)
        except Exception as exc:  # noqa: BLE001
            bt, be, ok = math.nan, math.nan, f"error {type(exc).__name__}"
        print(f"{a:8g} {s.regime:>7s} {dt:9.3f} {e:9.1e} {cons:9.1e} {s.log_eps:8.1f} | {bt:9.3f} {be:9.1e} {ok!s:>9s}")


if __name__ == "__main__":
    main()

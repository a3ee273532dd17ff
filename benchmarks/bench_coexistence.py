"""Per-call cost of the COAS pair at a new alpha: capelastic against what a user would write, in one
run, at equal (or better) error.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_coexistence.py

* capelastic: ``model.with_parameters(alpha=a).coexistence()`` on a warm model (kernels compiled,
  the critical point known), i.e. everything that depends on alpha: the spinodal radii and the two
  nested bracketed roots, in compiled code, with the residual check and the result object.
* baseline: ``scipy.optimize.fsolve`` on the 2x2 system eq_P / eq_T with the neo-Hookean closed
  forms written in plain Python, started from the large-alpha asymptotes (la_asmp) -- the natural
  first attempt; and ``brentq`` nested in Python on the same construction as capelastic (the
  previous implementation's approach).

Error: max relative error of (h1, h2) against a 40-digit mpmath solution.
"""

from __future__ import annotations

import math
import time

import mpmath as mp
import numpy as np
from scipy.optimize import brentq, fsolve

import capelastic as ce

ALPHAS = np.geomspace(6.0, 1e5, 25)


def ref_pair(alpha, guess):
    mp.mp.dps = 40
    a = mp.mpf(alpha)
    P = lambda h: 1 / h + (2 * h**2 - 1 / (2 * h**4)) / a  # noqa: E731
    T = lambda h: h + (1 / h**2 - h**4) / a  # noqa: E731
    h1, h2 = mp.findroot([lambda x, y: P(x) - P(y), lambda x, y: T(x) - T(y)], (mp.mpf(guess[0]), mp.mpf(guess[1])))
    return float(h1), float(h2)


def fsolve_pair(alpha):
    P = lambda h: 1 / h + (2 * h**2 - 1 / (2 * h**4)) / alpha  # noqa: E731
    T = lambda h: h + (1 / h**2 - h**4) / alpha  # noqa: E731
    x, info, ier, msg = fsolve(lambda v: [P(v[0]) - P(v[1]), T(v[0]) - T(v[1])],
                               [(2 * alpha) ** (-1 / 3), alpha ** (1 / 3)], full_output=True, xtol=1e-14)
    return x, ier == 1


def brentq_pair(alpha, hs1, hs2):
    P = lambda h: 1 / h + (2 * h**2 - 1 / (2 * h**4)) / alpha  # noqa: E731
    T = lambda h: h + (1 / h**2 - h**4) / alpha  # noqa: E731
    lo, hi = 1e-6, 1e6

    def h1_of(h2):
        p2 = P(h2)
        if P(hs1) <= p2:
            return hs1
        return brentq(lambda x: P(x) - p2, lo, hs1, xtol=1e-300, rtol=8.9e-16)

    hB = brentq(lambda x: P(x) - P(hs1), hs2, hi, xtol=1e-300, rtol=8.9e-16)
    h2 = brentq(lambda x: T(x) - T(h1_of(x)), hs2, hB, xtol=1e-300, rtol=8.9e-16)
    return h1_of(h2), h2


def per_call(f, reps=5, n=50):
    f()
    best = math.inf
    for _ in range(reps):
        t = time.perf_counter()
        for _ in range(n):
            f()
        best = min(best, (time.perf_counter() - t) / n)
    return best


def main():
    base = ce.SlenderModel(ce.NeoHookean(), 50.0)
    base.coexistence()
    rows = []
    for a in ALPHAS:
        co = base.with_parameters(alpha=float(a)).coexistence()
        ref = ref_pair(a, (co.h1, co.h2))
        err = max(abs(co.h1 / ref[0] - 1), abs(co.h2 / ref[1] - 1))
        counter = iter(np.linspace(1e-9, 1e-7, 10**6))
        t_ce = per_call(lambda: base.with_parameters(alpha=float(a) * (1 + next(counter))).coexistence())
        x, ok = fsolve_pair(a)
        e_fs = max(abs(x[0] / ref[0] - 1), abs(x[1] / ref[1] - 1)) if ok else math.inf
        t_fs = per_call(lambda: fsolve_pair(a), n=20)
        hs = co.spinodal
        y = brentq_pair(a, *hs)
        e_bq = max(abs(y[0] / ref[0] - 1), abs(y[1] / ref[1] - 1))
        t_bq = per_call(lambda: brentq_pair(a, *hs), n=10)
        rows.append((a, t_ce, err, t_fs, e_fs, t_bq, e_bq))
    print("COAS pair at a new alpha (neo-Hookean); times per call in ms, errors relative to 40-digit mpmath")
    print(f"{'alpha':>10s} {'capelastic':>11s} {'error':>9s} {'fsolve':>9s} {'error':>9s} {'brentq(py)':>11s} {'error':>9s}")
    for a, t1, e1, t2, e2, t3, e3 in rows:
        print(f"{a:10.4g} {t1 * 1e3:11.4f} {e1:9.1e} {t2 * 1e3:9.3f} {e2:9.1e} {t3 * 1e3:11.3f} {e3:9.1e}")
    t = np.array([r[1] for r in rows])
    print(f"capelastic: median {np.median(t) * 1e3:.3f} ms, max {t.max() * 1e3:.3f} ms per call (goal <= 0.2 ms); "
          f"max error {max(r[2] for r in rows):.1e}")
    bad = sum(1 for r in rows if not r[4] < 1e-10)
    print(f"fsolve from the asymptotes: error above 1e-10 (or no convergence) at {bad} of {len(rows)} alphas")


if __name__ == "__main__":
    main()

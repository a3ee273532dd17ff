"""Benchmark: slender time stepping (capelastic.evolve) against a plain method of lines.

Case: neo-Hookean, alpha = 50, Oh = 1, periodic domain of one fastest wavelength 2 pi / q*,
1% single-mode perturbation, integrated to t = 250 (steady state reached at t ~ 170).
Error: |h_max(t_end) - reference|, reference = Richardson extrapolation of capelastic runs at
n = 512 and 1024 (rtol 1e-8).  The final state is an attractor, so its error is the spatial error;
both methods are swept over n and rtol (1e-3, 1e-5) and compared on their cost/error fronts.

Baseline (what a user would write): h and v collocated on a periodic grid, second-order central
differences of the non-conservative form h_t = -(v h' + h v'/2),
v_t = -v v' - pbar' + 3 Oh (v'' + 2 h' v'/h), pbar = kappa + (2h^2 - 1/(2 h^4))/alpha,
integrated by scipy's solve_ivp(method="BDF") with the Jacobian's sparsity pattern (jac_sparsity).
Both run in the same process; the numba compile of capelastic is excluded (warm-up run).

Also: the paper-size run (L = 100, boundary "paper", alpha = 500, Oh = 1, random 1% perturbation,
n = 1000) to steady state.

Run:  .venv/bin/python benchmarks/bench_timestepping.py [--quick] [--no-paper]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.sparse as sps
from scipy.integrate import solve_ivp

import capelastic as ce

ALPHA, OH, T_END = 50.0, 1.0, 250.0


def baseline(L, n, rtol, amplitude=0.01):
    dz = L / n
    z = np.arange(n) * dz
    q = 2 * np.pi / L
    h0 = np.sqrt(1 + amplitude * np.cos(q * z))  # same volume-preserving perturbation

    def d1(f):
        return (np.roll(f, -1) - np.roll(f, 1)) / (2 * dz)

    def d2(f):
        return (np.roll(f, -1) - 2 * f + np.roll(f, 1)) / dz**2

    def rhs(t, y):
        h, v = y[:n], y[n:]
        hp, hpp, vp = d1(h), d2(h), d1(v)
        s = 1 + hp * hp
        p = 1 / (h * np.sqrt(s)) - hpp / s**1.5 + (2 * h * h - 0.5 / h**4) / ALPHA
        ht = -(v * hp + 0.5 * h * vp)
        vt = -v * vp - d1(p) + 3 * OH * (d2(v) + 2 * hp * vp / h)
        return np.concatenate([ht, vt])

    # sparsity: every equation couples points within distance 2 (pbar' of kappa(h'')), periodic
    i = np.arange(n)
    rows, cols = [], []
    for a in range(2):
        for b in range(2):
            for d in range(-2, 3):
                rows.append(a * n + i)
                cols.append(b * n + (i + d) % n)
    S = sps.csr_matrix((np.ones(np.concatenate(rows).size), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(2 * n, 2 * n))
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0, T_END), np.concatenate([h0, np.zeros(n)]), method="BDF", rtol=rtol,
                    atol=rtol * 1e-3, jac_sparsity=S)
    el = time.perf_counter() - t0
    return el, sol.y[:n, -1].max(), sol.nfev


def ours(model, L, n, rtol):
    t0 = time.perf_counter()
    r = model.evolve(Oh=OH, length=L, n=n, mode=1, amplitude=0.01, t_end=T_END, steady_tol=1e-30, rtol=rtol,
                     atol=rtol * 1e-3, output=None, progress=False)
    return time.perf_counter() - t0, r.h_max, r.stats["accepted"]


def pareto(rows):
    """(error, time) pairs on the lower-left front, sorted by error."""
    pts = sorted((e, t) for e, t in rows)
    front, best = [], np.inf
    for e, t in pts:
        if t < best:
            front.append((e, t))
            best = t
    return np.array(front)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--no-paper", action="store_true")
    a = ap.parse_args()
    m = ce.SlenderModel(ce.NeoHookean(), ALPHA)
    L = m.fastest_mode(OH).wavelength
    ours(m, L, 16, 1e-4)  # compile / load kernels
    t0 = time.perf_counter()
    # reference: Richardson extrapolation (second order in dz) of two fine capelastic runs
    nr = 256 if a.quick else 512
    _, r1, _ = ours(m, L, nr, 1e-8)
    _, r2, _ = ours(m, L, 2 * nr, 1e-8)
    ref = r2 + (r2 - r1) / 3
    print(f"reference h_max = {ref:.10f} (n = {nr}, {2 * nr} + Richardson; {time.perf_counter() - t0:.1f} s)", flush=True)
    print(f"{'method':>10} {'n':>5} {'rtol':>7} {'time/s':>9} {'|err h_max|':>12} {'steps/nfev':>10}", flush=True)
    res = {"capelastic": [], "solve_ivp": []}
    ns = [64, 128, 256] + ([] if a.quick else [512])
    for name, fun in (("capelastic", lambda n, rt: ours(m, L, n, rt)), ("solve_ivp", lambda n, rt: baseline(L, n, rt))):
        for n in ns:
            for rtol in (1e-3, 1e-5):
                el = []
                for _ in range(3 if n <= 128 else 1):  # best of a few: short runs are noisy
                    t, hm, st = fun(n, rtol)
                    el.append(t)
                t = min(el)
                res[name].append((abs(hm - ref), t))
                print(f"{name:>10} {n:5d} {rtol:7.0e} {t:9.4f} {abs(hm - ref):12.3e} {st:10d}", flush=True)
    c = pareto(res["capelastic"])
    for e, tb in pareto(res["solve_ivp"]):
        if c[:, 0].min() <= e <= c[:, 0].max():
            tc = np.exp(np.interp(np.log(e), np.log(c[:, 0]), np.log(c[:, 1])))
            print(f"at error {e:.2e}: solve_ivp {tb:.4f} s, capelastic {tc:.4f} s -> speed-up {tb / tc:.1f}x",
                  flush=True)
    if not a.no_paper:
        mp = ce.SlenderModel(ce.NeoHookean(), 500.0)
        mp.evolve(Oh=1.0, length=10.0, n=16, boundary="paper", t_end=1.0, output=None)  # compile
        t0 = time.perf_counter()
        r = mp.evolve(Oh=1.0, length=100.0, n=1000, boundary="paper", amplitude=0.01, seed=1, output=None,
                      progress=False)
        el = time.perf_counter() - t0
        print(f"paper run L=100 alpha=500 Oh=1 n=1000: {r.status} at t={r.t[-1]:.0f} after "
              f"{r.stats['accepted']} steps in {el:.1f} s; h_min={r.h_min:.4f} h_max={r.h_max:.4f}; "
              f"volume drift {abs(r.volume[-1] - r.volume[0]):.1e}", flush=True)


if __name__ == "__main__":
    main()

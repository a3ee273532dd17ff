"""Benchmark: full axisymmetric periodic equilibria (``AxisymmetricModel.periodic_state``), run time
against error, measured in one run.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_axisymmetric_equilibria.py

Main case: neo-Hookean, alpha = 50, period L = 16.7348838169 (the slender lambda* at Oh = 1).
The error is max |q - q_ref| over q = r_min, r_max, Tbar, Kbar, with q_ref from
tests/reference/axisymmetric_equilibria.json (independent variational spectral elements, two mesh
families p-refined to N = 18; quoted error <= 1.1e-12 at alpha = 50).  Compared:

* capelastic's spectral collocation (``periodic_state``), warm (called once first: kernel load,
  slender state and axial map memoised; then min of 3), on fixed grids (n radial, N axial nodes,
  ``tol=1.0`` so that no refinement happens), and the default call ``periodic_state(L)``
  (n = 12, N = "auto", tol = 1e-9, automatic refinement);
* the baseline, what a user would otherwise write: a high-order finite-element Newton solve.  It is
  the solver that made the reference values (benchmarks/reference/sem.py: P_N - P_{N-2} spectral
  elements on the energy, exact discrete Hessian, pseudo-transient continuation then Newton, sparse
  LU by SuperLU, COLAMD -- measured faster here than SuperLU's MMD orderings), on its mesh family B
  (2 x 16 elements, Z graded by the slender arclength) at degree N.  Timed: the whole solve from the
  slender guess (mesh and basis, initial state, Newton to the round-off floor, r, T, K); not timed,
  as for capelastic's warm calls: the sympy derivatives of the energy density and the slender state.
  N = 14 (18k unknowns, about 50 s here, error 1.3e-13) is left out to keep the run short.

Then alpha = 500 (no independent reference: the error is measured against a finer capelastic solve)
and the default call on the other reference cases.  Benchmarks are not tests: nothing is asserted.
"""

import json
import math
import os
import sys
import time

import capelastic as ce

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "reference"))
import sem  # noqa: E402
import sem_cases  # noqa: E402

REF_PATH = os.path.join(HERE, "..", "tests", "reference", "axisymmetric_equilibria.json")
KEYS = ("r_min", "r_max", "Tbar", "Kbar")
GRIDS = [(6, 40), (8, 48), (8, 56), (8, 64), (10, 64), (10, 80), (12, 80), (12, 96)]
SEM_N = (6, 8, 10, 12)
GOAL_ERR, GOAL_TIME = 1e-8, 0.4


def load_reference():
    with open(REF_PATH) as fh:
        return {c["case"]: c for c in json.load(fh)["cases"]}


def material(spec):
    return ce.NeoHookean() if spec["type"] == "neo-hookean" else ce.Gent(Jm=spec["Jm"])


def error(q, ref):
    get = (lambda k: getattr(q, k)) if not isinstance(q, dict) else q.__getitem__
    return max(abs(float(get(k)) - ref[k]) for k in KEYS)


def warm(f, repeat=3):
    """f() once (compile / memoise), then the min of `repeat` timed calls; returns (time, result)."""
    out = f()
    best = math.inf
    for _ in range(repeat):
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return best, out


def capelastic_alpha50(ref):
    m = ce.AxisymmetricModel(ce.NeoHookean(), alpha=ref["alpha"])
    L = ref["period"]
    t = time.perf_counter()
    m.periodic_state(L, n=GRIDS[0][0], N=GRIDS[0][1], tol=1.0)
    t_first = time.perf_counter() - t
    rows = []
    for n, N in GRIDS:
        dt, s = warm(lambda: m.periodic_state(L, n=n, N=N, tol=1.0))
        rows.append(dict(name=f"capelastic n={n:2d} N={N:3d} tol=1", time=dt, err=error(s, ref),
                         est=s.error_estimate, grid=(s.n, s.N)))
    dt, s = warm(lambda: m.periodic_state(L))
    rows.append(dict(name="capelastic default periodic_state(L)", time=dt, err=error(s, ref), est=s.error_estimate,
                     grid=(s.n, s.N)))
    return t_first, rows


def baseline_alpha50(ref):
    name = "nh_a50"
    t = time.perf_counter()
    mat = sem.make_material("nh")
    t_sympy = time.perf_counter() - t
    t = time.perf_counter()
    guess = sem_cases.Guess(name)
    t_guess = time.perf_counter() - t
    rows = []
    for N in SEM_N:
        best, q, info = math.inf, None, None
        for _ in range(2 if N <= 10 else 1):
            t = time.perf_counter()
            q, info = sem_cases.solve(name, N, "B", guess=guess, mat=mat)
            best = min(best, time.perf_counter() - t)
        rows.append(dict(name=f"SEM family B, N={N:2d} ({info['ndof']} dofs, {info['iterations']} its)",
                         time=best, err=error(q, ref), est=math.nan, grid=None))
    return t_sympy, t_guess, rows


def print_rows(rows):
    print(f"{'method':50s} {'time [s]':>9s} {'max error':>10s} {'error_estimate':>15s} {'grid (n, N)':>12s}")
    for r in rows:
        est = "" if math.isnan(r["est"]) else f"{r['est']:.1e}"
        grid = "" if r["grid"] is None else f"({r['grid'][0]}, {r['grid'][1]})"
        print(f"{r['name']:50s} {r['time']:9.3f} {r['err']:10.1e} {est:>15s} {grid:>12s}")


def summary(ours, base):
    print("\n## summary (alpha = 50)")
    ok = [r for r in ours if r["err"] <= GOAL_ERR]
    if not ok:
        print(f"no capelastic setting reaches error <= {GOAL_ERR:g}; goal NOT met")
        return
    best = min(ok, key=lambda r: r["time"])
    met = "MET" if best["time"] <= GOAL_TIME else "NOT met"
    print(f"fastest capelastic setting with error <= {GOAL_ERR:g}: {best['name'].strip()} -- {best['time']:.3f} s, "
          f"error {best['err']:.1e}; goal <= {GOAL_TIME} s: {met}")
    d = ours[-1]
    print(f"default call periodic_state(L) (tol=1e-9): {d['time']:.3f} s, error {d['err']:.1e}; "
          f"within {GOAL_TIME} s: {'yes' if d['time'] <= GOAL_TIME else 'no'}")
    for label, bound in (("equal or better error", best["err"]), (f"error <= {GOAL_ERR:g}", GOAL_ERR)):
        cand = [r for r in base if r["err"] <= bound]
        if cand:
            b = min(cand, key=lambda r: r["time"])
            print(f"  fastest baseline at {label} ({bound:.1e}): {b['name']} -- {b['time']:.2f} s, error "
                  f"{b['err']:.1e} -> capelastic {b['time'] / best['time']:.0f}x faster")
        else:
            print(f"  no baseline setting reaches {label} ({bound:.1e})")


def alpha500():
    alpha = 500.0
    L = 2 * math.pi * math.sqrt(2 + 3 * math.sqrt(2)) / math.sqrt(1 - 6 / alpha)
    print(f"\n## alpha = 500, neo-Hookean, period {L:.10f} -- NO independent reference: error against a finer "
          "capelastic solve")
    m = ce.AxisymmetricModel(ce.NeoHookean(), alpha=alpha)
    results = []
    t = time.perf_counter()
    try:
        s = m.periodic_state(L)
        results.append(("default periodic_state(L)", time.perf_counter() - t, s))
    except ce.ConvergenceError as e:
        print(f"default periodic_state(L) raised ConvergenceError after {time.perf_counter() - t:.1f} s: {e}")
        t = time.perf_counter()
        s = m.periodic_state(L, n=12, N=192, tol=1.0)
        results.append(("periodic_state(L, n=12, N=192, tol=1)", time.perf_counter() - t, s))
    n_f = max(14, s.n + 2)
    N_f = max(224, s.N + 32)
    t = time.perf_counter()
    fine = m.periodic_state(L, n=n_f, N=N_f, tol=1.0)
    t_fine = time.perf_counter() - t
    fq = {k: float(getattr(fine, k)) for k in KEYS}
    print(f"{'call (first call on the model: includes the coarse level)':58s} {'time [s]':>9s} {'grid':>10s} "
          f"{'error_estimate':>15s} {'|q - q_fine|':>13s}")
    for label, dt, st in results:
        levels = " -> ".join(h["level"] for h in st.history)
        print(f"{label:58s} {dt:9.2f} {f'({st.n}, {st.N})':>10s} {st.error_estimate:15.1e} {error(st, fq):13.1e}")
        print(f"  levels: {levels}")
    print(f"{f'finer solve periodic_state(L, n={n_f}, N={N_f}, tol=1)':58s} {t_fine:9.2f} "
          f"{f'({fine.n}, {fine.N})':>10s} {fine.error_estimate:15.1e} {'(ref.)':>13s}")
    print("  finer solve: " + ", ".join(f"{k} = {fq[k]:.13f}" for k in KEYS))


def other_cases(refs):
    print("\n## default periodic_state(L) on the other reference cases (error against the JSON)")
    print(f"{'case':16s} {'first call [s]':>14s} {'warm [s]':>9s} {'grid':>10s} {'error_estimate':>15s} "
          f"{'max error':>10s}")
    for name, ref in refs.items():
        if name == "nh_a50":
            continue
        m = ce.AxisymmetricModel(material(ref["material"]), alpha=ref["alpha"])
        t = time.perf_counter()
        try:
            s = m.periodic_state(ref["period"])
        except ce.CapelasticError as e:
            print(f"{name:16s} {time.perf_counter() - t:14.2f} raised {type(e).__name__}: {e}")
            continue
        t1 = time.perf_counter() - t
        t = time.perf_counter()
        s = m.periodic_state(ref["period"])
        t2 = time.perf_counter() - t
        print(f"{name:16s} {t1:14.2f} {t2:9.2f} {f'({s.n}, {s.N})':>10s} {s.error_estimate:15.1e} "
              f"{error(s, ref):10.1e}")


def main():
    try:
        from threadpoolctl import threadpool_info

        blas = {d["internal_api"]: d["num_threads"] for d in threadpool_info()}
    except ImportError:
        blas = "threadpoolctl missing"
    refs = load_reference()
    ref = refs["nh_a50"]
    print(f"# neo-Hookean, alpha = {ref['alpha']}, period {ref['period']}; BLAS threads {blas}; "
          f"kernel cache {os.environ.get('CAPELASTIC_CACHE_DIR', '(default)')}")
    print("# error = max |q - q_ref| over r_min, r_max, Tbar, Kbar; reference: tests/reference/"
          f"axisymmetric_equilibria.json (quoted error <= {max(ref['errors'].values()):.1e})")
    print("  reference: " + ", ".join(f"{k} = {ref[k]:.13f}" for k in KEYS))
    t_first, ours = capelastic_alpha50(ref)
    t_sympy, t_guess, base = baseline_alpha50(ref)
    print(f"\n## alpha = 50: run time against error (capelastic warm, min of 3; first call {t_first:.2f} s)")
    print(f"## baseline not timed: sympy derivatives {t_sympy:.2f} s, slender guess + mesh grading {t_guess:.2f} s")
    print_rows(ours + base)
    summary(ours, base)
    alpha500()
    other_cases(refs)


if __name__ == "__main__":
    main()

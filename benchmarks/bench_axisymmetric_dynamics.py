"""Benchmark: full axisymmetric dynamics (``AxisymmetricModel.evolve``), run time against error.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_axisymmetric_dynamics.py [--quick]

Case (issue 10): neo-Hookean, alpha = 50, Oh = 1, one period L = 2 pi / q* of the full model
(16.7666341307), from a 1 % mode-1 perturbation at rest to the steady state (max generalised
velocity and acceleration < 1e-7).  Error: max |r - r_ref| over the final r_min and r_max, with
r_ref from ``periodic_state(L)`` (Newton on the same equations, an independent route: estimate
4e-10, checked against spectral elements to 1e-11 in bench_axisymmetric_equilibria).

Compared, in the same run:

* capelastic: the map rebuilt on the current surface as the thread forms (``space_tol``), BDF2
  with ``rtol``; no knowledge of the final shape;
* the baseline a user would write first: the same discretisation and stepper on a fixed uniform
  map (``space_tol=1``: never rebuilt), at larger N, stopped after 120 s if not steady.
* The issue's finite-element peer (DOLFINx, Taylor-Hood P2/P1 on a mesh graded by the *known* final
  profile: 18 s for 4e-7, 88 s for 3e-8, uniform mesh 4e-3 off) was measured on another machine;
  DOLFINx is not installed here, so its numbers are quoted, not measured.

One row runs the same cell on the Legendre-Gauss-Lobatto basis (``basis="lobatto"``, the basis
that carries the paper's clamp) instead of the Fourier one: the price of the polynomial basis.

Then the linear growth rate measured from a 1e-6 mode (q = 2 pi / L) against the eigenproblem
(``m.growth_rate``; the issue quotes the exact 0.0993824).

Then the paper's clamped domain (``boundary="paper"``, -L..L with L = 12, alpha = 10, Oh = 1, 5 %
of mode 2, to t = 30 with a fixed step 0.1: a transient, the clamp loaded): the error of the final
r_max against a fixed uniform-map run at N = 160, for the adaptive run (``space_tol``) and for fixed uniform maps,
on the global Lobatto basis and on spectral elements (``basis="elements"``: degree 8, graded at the clamp,
refined locally).  Then a start without mirror symmetry on a whole period (``symmetric=False``,
alpha = 10, to rest): maps rebuilt on the whole period, and periodic spectral elements (the uniform
map kept, elements refined locally), against a fixed uniform map (the longer whole-period threads at
alpha = 50: benchmarks/bench_whole_period.py).  Last, the cost
of one Newton matrix (assembly + LU) against the number of unknowns:
dense LAPACK on the global basis, sparse SuperLU on the elements -- what decides whether the
paper's L = 100 is reachable (its run: benchmarks/bench_fig1.py).
Benchmarks are not tests: nothing is asserted.
"""

import argparse
import math
import time

import numpy as np

import capelastic as ce

ALPHA, OH = 50.0, 1.0
GOAL_ERR, GOAL_TIME = 4e-7, 4.0
BASELINE_WALL = 120.0  # the fixed-map baseline is stopped here if not steady
REPEAT = 3  # timings of the rows near the goal: the median of this many runs


def run_case(m, L, ref, **kw):
    t0 = time.perf_counter()
    try:
        r = m.evolve(Oh=OH, length=L, amplitude=0.01, mode=1, steady_tol=1e-7, **kw)
    except ce.CapelasticError as exc:
        return time.perf_counter() - t0, math.nan, None, str(exc)[:80]
    wall = time.perf_counter() - t0
    err = max(abs(r.final_r_min - ref.r_min), abs(r.final_r_max - ref.r_max))
    return wall, err, r, ""


def main(quick=False):
    m = ce.AxisymmetricModel(ce.NeoHookean(), ALPHA)
    L = 2 * math.pi / m.fastest_mode(OH).q
    ref = m.periodic_state(L)
    print(f"alpha = {ALPHA:g}, Oh = {OH:g}, L = {L:.10f}; reference r_min = {ref.r_min:.10f}, "
          f"r_max = {ref.r_max:.10f} (estimate {ref.error_estimate:.1e})")
    # warm the kernels (constitutive module load) outside the timings
    m.evolve(Oh=OH, length=L, n=6, N=16, amplitude=0.01, mode=1, t_end=0.1)
    # n = 6 radial nodes: the radial resolution of n = 8 is far below the goal's 4e-7 (its errors
    # are 1e-8); fewer nodes are the cheapest way to that error class (2026-12-18).  The first row
    # is the goal's row, fixed in advance (not the best of a scan); the n = 6 rows after it show how
    # the time and the error move with the settings -- the final error is decided by the last
    # rebuilt map, so it does not fall monotonically with space_tol (measured 2026-12-18: N = 32,
    # space_tol 2e-4 ends at N = 72 and 4.6e-6, while N = 40 ends at N = 56 and 6e-8).  Rows near
    # the goal are timed REPEAT times (median): the spread of one run is ~10 % on this machine.
    # The second row is the goal's row with the former Newton tolerance (1e-3, the default before
    # 2026-12-18; now 3e-2, see the docstring of evolve): the same settings otherwise.
    cases = [("capelastic", dict(n=6, N=40, space_tol=1e-4, rtol=1e-3), REPEAT),
             ("capelastic", dict(n=6, N=40, space_tol=1e-4, rtol=1e-3, newton_tol=1e-3), REPEAT),
             ("capelastic", dict(n=6, N=40, space_tol=2e-4, rtol=1e-3), REPEAT),
             ("capelastic", dict(n=6, N=40, space_tol=2e-4, rtol=3e-3), REPEAT),
             ("capelastic", dict(n=6, N=32, space_tol=1e-4, rtol=1e-3), 1),
             ("capelastic", dict(n=6, N=32, space_tol=2e-4, rtol=1e-3), 1),
             ("capelastic", dict(n=6, N=48, space_tol=1e-4, rtol=1e-3), 1),
             ("capelastic", dict(n=8, N=32, space_tol=1e-4, rtol=1e-3), 1),
             ("capelastic", dict(n=8, N=32, space_tol=1e-5, rtol=1e-3), 1),
             ("capelastic", dict(n=8, N=32, space_tol=1e-6, rtol=1e-3), 1),
             ("lobatto", dict(n=8, N=32, space_tol=1e-5, rtol=1e-3, basis="lobatto"), 1),
             ("elements", dict(n=8, N=32, space_tol=1e-6, rtol=1e-3, basis="elements"), 1)]
    if not quick:
        cases += [("capelastic", dict(n=8, N=32, space_tol=1e-7, rtol=1e-4), 1),
                  ("uniform map", dict(n=8, N=64, space_tol=1.0, rtol=1e-3, wall_time=BASELINE_WALL), 1),
                  ("uniform map", dict(n=8, N=128, space_tol=1.0, rtol=1e-3, wall_time=BASELINE_WALL), 1)]
    print(f"\n{'method':12s} {'settings':42s} {'time s':>8s} {'error':>9s} {'steps':>6s} {'LU':>5s} "
          f"{'final (n, N)':>12s} {'rebuilds':>8s} {'t_steady':>9s}")
    rows = []
    for name, kw, repeat in cases:
        walls, errs = [], []
        for _ in range(repeat):
            wall, err, r, msg = run_case(m, L, ref, **kw)
            walls.append(wall)
            errs.append(err)
        wall = float(np.median(walls))
        label = ", ".join(f"{k}={v:g}" for k, v in kw.items() if k in ("n", "N", "space_tol", "rtol", "newton_tol"))
        if r is None:
            print(f"{name:12s} {label:42s} {wall:8.1f}   failed: {msg}")
            continue
        if len(set(errs)) != 1:  # the runs are deterministic: a repeat that differs is a bug
            print(f"  WARNING: repeated runs of {label} ended with different errors {errs}")
        s = r.stats
        rows.append((name, label, wall, err))
        note = "" if r.status == "steady" else f"  ({r.status}: not steady)"
        spread = f"  (median of {repeat}: {min(walls):.2f}-{max(walls):.2f} s)" if repeat > 1 else ""
        print(f"{name:12s} {label:42s} {wall:8.2f} {err:9.2e} {s['accepted']:6d} {s['factorisations']:5d} "
              f"{str(tuple(s['final_grid'])):>12s} {len(r.remaps):8d} {r.t[-1]:9.3g}{note}{spread}")
    for target, peer in ((4e-7, 18.0), (3e-8, 88.0)):
        ok = [w for n_, _, w, e in rows if n_ == "capelastic" and e <= target]
        if ok:
            print(f"error <= {target:g}: capelastic {min(ok):.2f} s (best row), the quoted peer {peer:g} s "
                  f"(ratio {peer / min(ok):.2g}; different machines)")
    name, label, t, e = rows[0]
    met = e <= GOAL_ERR and t <= GOAL_TIME
    print(f"\ngoal: error <= {GOAL_ERR:g} in <= {GOAL_TIME:g} s (5x the quoted peer's 18 s), on the goal's row "
          f"({label}): {'met' if met else 'NOT met'} ({t:.2f} s, error {e:.2e}; {18.0 / t:.2g}x the quoted peer)")

    # linear growth rate at q = 2 pi / L
    q = 2 * math.pi / L
    t0 = time.perf_counter()
    r = m.evolve(Oh=OH, length=L, n=8, N=16, amplitude=1e-6, mode=1, t_end=80.0, rtol=1e-7, atol=1e-12,
                 steady_tol=0.0)
    wall = time.perf_counter() - t0
    sel = r.t >= 50.0
    rate = np.polyfit(r.t[sel], np.log(r.r_max[sel] - r.r_min[sel]), 1)[0]
    exact = m.growth_rate(q, OH)
    print(f"\nlinear growth rate at q = {q:.6f}: measured {rate:.7f}, eigenproblem {exact:.7f} "
          f"(relative error {abs(rate - exact) / exact:.1e}; the quoted peer: 6e-4), {wall:.1f} s")
    paper_domain(quick)
    whole_period(quick)
    linear_algebra_scaling(quick)


def paper_domain(quick=False):
    """The clamped domain of the paper's Fig. 1 set-up, a short transient (see the module docstring)."""
    m = ce.AxisymmetricModel(ce.NeoHookean(), 10.0)
    # a fixed step: the time error is then the same in every run and the differences are spatial
    kw = dict(Oh=1.0, length=12.0, boundary="paper", n=8, amplitude=0.05, mode=2, t_end=30.0, steady_tol=0.0,
              dt=0.1)
    t0 = time.perf_counter()
    ref = m.evolve(N=160, space_tol=1.0, **kw)
    print(f"\npaper domain (-12..12, clamped), alpha = 10, to t = 30 (dt = 0.1): reference N = 160 (uniform map) "
          f"r_max = {ref.final_r_max:.12f} ({time.perf_counter() - t0:.1f} s, tail {ref.error_estimate:.1e})")
    print(f"{'method':12s} {'settings':26s} {'time s':>8s} {'error':>9s} {'final (n, N)':>12s} {'rebuilds':>8s} "
          f"{'tail':>8s}")
    cases = [("capelastic", dict(N=24, space_tol=1e-5)), ("capelastic", dict(N=24, space_tol=1e-6)),
             ("uniform map", dict(N=64, space_tol=1.0)), ("uniform map", dict(N=96, space_tol=1.0)),
             ("elements", dict(N=32, space_tol=1e-6, basis="elements")),
             ("elements", dict(N=32, space_tol=1e-7, basis="elements")),
             ("elem. fixed", dict(N=64, space_tol=1.0, basis="elements")),
             ("elem. fixed", dict(N=96, space_tol=1.0, basis="elements"))]
    if not quick:
        cases.insert(2, ("capelastic", dict(N=24, space_tol=1e-7)))
    for name, c in cases:
        label = ", ".join(f"{k}={v:g}" for k, v in c.items() if k != "basis")
        r, wall = _timed_evolve(m, name, label, N_max=384, **c, **kw)
        if r is None:
            continue
        print(f"{name:12s} {label:26s} {wall:8.1f} {abs(r.final_r_max - ref.final_r_max):9.2e} "
              f"{str(tuple(r.stats['final_grid'])):>12s} {len(r.remaps):8d} {r.error_estimate:8.1e}")


def _timed_evolve(m, name, label, **kw):
    """(result, seconds) of ``m.evolve(**kw)``, or (None, seconds) with the failure printed as a row."""
    t0 = time.perf_counter()
    try:
        r = m.evolve(**kw)
    except ce.CapelasticError as exc:
        print(f"{name:12s} {label:26s} {time.perf_counter() - t0:8.1f}   failed: {str(exc)[:80]}")
        return None, time.perf_counter() - t0
    return r, time.perf_counter() - t0


def whole_period(quick=False):
    """A start without mirror symmetry on one whole period (``symmetric=False``): alpha = 10, a
    random 5 % start with random phases (seed 3), to rest (steady_tol 1e-6).  The error of the
    final r_min, r_max against ``periodic_state`` (the bead forms where the start puts it; the
    radii do not depend on where).  Rows: maps rebuilt on the whole period's surface, periodic
    spectral elements (``basis="elements"``: the uniform map kept, elements refined), against the
    baseline of a fixed uniform map (the former behaviour raised N on the uniform map: N = 192 at
    the end, 79 s, measured 2026-12-18)."""
    m = ce.AxisymmetricModel(ce.NeoHookean(), 10.0)
    L = 2 * math.pi / m.fastest_mode(OH).q
    ref = m.periodic_state(L)
    kw = dict(Oh=OH, length=L, symmetric=False, n=8, amplitude=0.05, mode=None, seed=3, steady_tol=1e-6, rtol=1e-3)
    print(f"\nwhole period, no symmetry (alpha = 10, L = {L:.6f}, random 5 % start, to rest): reference r_min = "
          f"{ref.r_min:.10f}, r_max = {ref.r_max:.10f}")
    print(f"{'method':12s} {'settings':26s} {'time s':>8s} {'error':>9s} {'steps':>6s} {'final (n, N)':>12s} "
          f"{'rebuilds':>8s}")
    cases = [("capelastic", dict(N=32, space_tol=1e-5)), ("capelastic", dict(N=32, space_tol=1e-6)),
             ("elements", dict(N=32, space_tol=1e-5, basis="elements")),
             ("elements", dict(N=32, space_tol=1e-6, basis="elements")),
             ("uniform map", dict(N=192, space_tol=1.0, wall_time=BASELINE_WALL))]
    if not quick:
        cases.insert(2, ("uniform map", dict(N=128, space_tol=1.0, wall_time=BASELINE_WALL)))
    for name, c in cases:
        label = ", ".join(f"{k}={v:g}" for k, v in c.items() if k not in ("wall_time", "basis"))
        r, wall = _timed_evolve(m, name, label, N_max=1024 if c.get("basis") == "elements" else 512, **c, **kw)
        if r is None:
            continue
        err = max(abs(r.final_r_min - ref.r_min), abs(r.final_r_max - ref.r_max))
        note = "" if r.status == "steady" else f"  ({r.status}: not steady)"
        print(f"{name:12s} {label:26s} {wall:8.1f} {err:9.2e} {r.stats['accepted']:6d} "
              f"{str(tuple(r.stats['final_grid'])):>12s} {len(r.remaps):8d}{note}")


def linear_algebra_scaling(quick=False):
    """Seconds for one reduced Newton matrix (assembly + LU factorisation) of the paper's domain
    (alpha = 50, n = 8) against the number of unknowns: dense on the global Lobatto basis, sparse
    on spectral elements; and the fill of the sparse factors."""
    from capelastic.numerics.mechanics import factorise
    from capelastic.solvers.axisymmetric.dynamics import Run, _initial_state, _perturbation
    from capelastic.models.axisymmetric_grid import AxialMap

    m = ce.AxisymmetricModel(ce.NeoHookean(), 50.0)
    print("\none Newton matrix of the paper's domain (alpha = 50, L = 100, n = 8): assembly + LU")
    print(f"{'basis':9s} {'N':>6s} {'unknowns':>9s} {'assemble s':>10s} {'LU s':>8s} {'nnz(A)':>10s} {'nnz(LU)':>10s}")
    sizes = [("lobatto", N) for N in ((64, 128, 256) if quick else (64, 128, 256, 384))]
    sizes += [("elements", N) for N in ((256, 1024, 4096) if quick else (256, 1024, 2048, 4096, 8192))]
    for basis, N in sizes:
        run = Run(m, 1.0, AxialMap.uniform(200.0), 8, N, "clamp", basis)
        y = _initial_state(run, *_perturbation(N, 0.01, None, 1)[:2])
        run.dyn.newton_matrix(y, 10.0)  # the sparsity pattern is cached per cell
        t0 = time.perf_counter()
        A, _ = run.dyn.newton_matrix(y, 10.0)
        t1 = time.perf_counter()
        lu = factorise(A)
        t2 = time.perf_counter()
        nnz = A.nnz if hasattr(A, "nnz") else A.size
        fill = lu.lu.L.nnz + lu.lu.U.nnz if basis == "elements" else A.size
        print(f"{basis:9s} {N:6d} {A.shape[0]:9d} {t1 - t0:10.3f} {t2 - t1:8.3f} {nnz:10d} {fill:10d}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="skip the slowest rows (tightest tolerance, largest uniform maps and matrices)")
    a = ap.parse_args()
    main(quick=a.quick)

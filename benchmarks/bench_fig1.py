"""Benchmark: the paper's Fig. 1 run with the full dynamics (issue 10's goal: <= 10 min on 2 cores).

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_fig1.py [--alpha 50] [--wall-time 600]
      [--n-max 16] [--J-tol 0.1]   (radial refinement, off by default: n stays 8)

Case: neo-Hookean, alpha = 50, Oh = 1, the paper's domain -L..L with L = 100 (symmetry at z = 0, no
slip and h = h0 at z = +-L), a random 1 % start (seed 1), on spectral elements (``basis="elements"``,
degree 8, n = 8 radial nodes, space_tol 1e-5, rtol 1e-3), until steady (generalised velocity and
acceleration < ``--steady-tol``, default 1e-6), ``--t-end`` (default 500: the pattern has formed by
t ~ 150; then the beads drift slowly, see examples/fig1_paper_domain.py) or ``--wall-time`` seconds.

Reported: status and final time, unknowns, steps (accepted, rejected), Newton iterations and
factorisations, the time per step, and where the time goes (cProfile of the whole run, grouped:
Newton-matrix assembly, sparse LU, residuals, refinements, the projections onto J = 1 after the
steps, output; cumulative times, so the groups overlap: the LU rows include the projections'
Schur-complement LUs and solves).  The baseline a user would otherwise write is the same scheme on the global (dense) Lobatto basis: its
cost per Newton matrix at the final number of unknowns is extrapolated (n^3 for LAPACK's LU, n^2
for the dense assembly) from the measured rows of ``bench_axisymmetric_dynamics.py`` -- running it
is out of reach (tens of GB, hours per factorisation).  Benchmarks are not tests: nothing is
asserted.
"""

import argparse
import cProfile
import pstats
import time

import numpy as np

import capelastic as ce

#: dense Lobatto rows measured in bench_axisymmetric_dynamics.py (unknowns, assembly s, LU s)
DENSE_REF = (5617, 1.937, 3.052)


def _groups(stats):
    """Seconds of the run by kind (cumulative times of the functions that bound each kind)."""
    want = {"Newton-matrix assembly": ("axisymmetric_dynamics.py", "newton_matrix"),
            "sparse LU (SuperLU)": ("mechanics.py", "__init__"),
            "LU solves": ("mechanics.py", "solve"),
            "residual evaluations (rhs)": ("axisymmetric_dynamics.py", "rhs"),
            "refinements (transfer, projection)": ("dynamics.py", "_adapt"),
            "projections onto J = 1 after the steps": ("dynamics.py", "project_step"),
            "diagnostics per step": ("axisymmetric_dynamics.py", "diagnostics"),
            "snapshots and checkpoints": ("runs.py", "flush")}
    out = {}
    for (fname, _, func), row in stats.stats.items():
        for label, (f, fn) in want.items():
            if fname.endswith(f) and func == fn:
                out[label] = out.get(label, 0.0) + row[3]
    return out


def main(alpha=50.0, wall_time=600.0, steady_tol=1e-6, t_end=500.0, n_max=8, J_tol=0.1):
    m = ce.AxisymmetricModel(ce.NeoHookean(), alpha)
    m.evolve(Oh=1.0, length=12.0, boundary="paper", basis="elements", n=8, N=32, mode=2, t_end=0.5)  # warm kernels
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.enable()
    r = m.evolve(Oh=1.0, length=100.0, boundary="paper", basis="elements", n=8, N=400, amplitude=0.01, mode=None,
                 seed=1, space_tol=1e-5, rtol=1e-3, t_end=t_end, steady_tol=steady_tol, N_max=16384,
                 wall_time=wall_time, n_max=n_max, J_tol=J_tol, progress=False)
    prof.disable()
    wall = time.perf_counter() - t0
    st = r.stats
    steps = st["accepted"] + st["rejected"]
    print(f"alpha = {alpha:g}, L = 100, Oh = 1, random 1 % start, elements (n, N) from (8, 400)")
    print(f"status {r.status} at t = {r.t[-1]:.6g} after {wall:.1f} s (goal: the stationary pattern in <= 600 s)")
    print(f"final grid {tuple(st['final_grid'])}: {st['unknowns']} unknowns; {st['accepted']} steps accepted, "
          f"{st['rejected']} rejected; {st['newton']} Newton iterations, {st['factorisations']} factorisations; "
          f"{wall / max(steps, 1):.2f} s per step; {len(r.remaps)} refinements "
          f"({sum(x.get('split', 0) for x in r.remaps)} elements halved)")
    raised = [x for x in r.remaps if x.get("radial") and not x.get("declined")]
    if n_max > 8:
        print(f"radial refinement (n_max {n_max}, J_tol {J_tol:g}): " + (", ".join(
            f"n {x['from'][0]} -> {x['to'][0]} at t = {x['t']:.4g} (J defect {x['J_before']['max']:.2g} -> "
            f"{x['J_after']['max']:.2g})" for x in raised) or "none") + f"; final J defect {st['J_defect']['max']:.2g}")
    print(f"thread r_min = {r.final_r_min:.6f}, bead r_max = {r.final_r_max:.6f}, max speed {r.vmax[-1]:.2e}, "
          f"error estimate {r.error_estimate:.1e} (space_tol 1e-5), volume drift "
          f"{np.abs(r.volume - 200.0).max():.1e}")
    groups = _groups(pstats.Stats(prof))
    for label, sec in sorted(groups.items(), key=lambda kv: -kv[1]):
        print(f"  {label:38s} {sec:8.1f} s  ({100 * sec / wall:4.1f} %)")
    n = st["unknowns"]
    f = n / DENSE_REF[0]
    print(f"dense baseline (global Lobatto basis) at {n} unknowns, extrapolated from {DENSE_REF[0]}: "
          f"assembly ~{DENSE_REF[1] * f**2:.0f} s, LU ~{DENSE_REF[2] * f**3:.0f} s per Newton matrix, "
          f"{8 * n * n / 2**30:.0f} GiB per matrix; measured here: "
          f"{groups.get('Newton-matrix assembly', 0) / max(st['factorisations'], 1):.2f} s and "
          f"{groups.get('sparse LU (SuperLU)', 0) / max(st['factorisations'], 1):.2f} s")
    return r


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--alpha", type=float, default=50.0, help="elastocapillary number (default: %(default)s)")
    ap.add_argument("--wall-time", type=float, default=600.0,
                    help="stop after this many seconds (default: %(default)s)")
    ap.add_argument("--steady-tol", type=float, default=1e-6,
                    help="steady when the generalised velocity and acceleration are below this (default: %(default)s)")
    ap.add_argument("--t-end", type=float, default=500.0, help="final time (default: %(default)s)")
    ap.add_argument("--n-max", type=int, default=8,
                    help="largest number of radial nodes; above 8 turns radial refinement on (default: %(default)s)")
    ap.add_argument("--J-tol", type=float, default=0.1,
                    help="|J - 1| that triggers radial refinement (default: %(default)s)")
    a = ap.parse_args()
    main(alpha=a.alpha, wall_time=a.wall_time, steady_tol=a.steady_tol, t_end=a.t_end, n_max=a.n_max, J_tol=a.J_tol)

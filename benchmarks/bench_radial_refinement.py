"""Benchmark: radial refinement (``evolve(n_max=, J_tol=)``) against fixed radial resolutions, run time
against error, measured in one run.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_radial_refinement.py

Case: the clamped transient of the tests -- neo-Hookean, alpha = 10, Oh = 1, the paper's domain with
L = 20 (symmetry at z = 0, clamped at z = L), a random 5 % start (seed 1), spectral elements
(space_tol 1e-7, so that the axial error is below the radial one; rtol 1e-3), to t = 40 (the neck
forming).

* Reference: n = 16 fixed.
* Baselines a user would otherwise write: n fixed at 4 (cheap, coarse) and at 8 (the default).
* Refined: n = 4 with n_max = 8 or 12 and J_tol = 1e-6 (raised where the J defect away from the
  clamp exceeds 1e-6 and the raise lowers it 2x; see docs/axisymmetric-dynamics.md).

Errors at t = 40 against the reference: the surface h on the run's output grid of current z (129
samples, the same for every run: the surface interpolated by each run's own basis, not a grid
value), the thread radius r_min and the J defect of the final state.  The time axis is shared
(t_end), so the comparison is at equal physical time.  Benchmarks are not tests: nothing is
asserted.
"""

import time

import numpy as np

import capelastic as ce

KW = dict(Oh=1.0, length=20.0, boundary="paper", basis="elements", N=32, amplitude=0.05, mode=None, seed=1,
          space_tol=1e-7, rtol=1e-3, t_end=40.0, steady_tol=0.0)


def run(m, **kw):
    t0 = time.perf_counter()
    r = m.evolve(**KW, **kw)
    return r, time.perf_counter() - t0


def main():
    m = ce.AxisymmetricModel(ce.NeoHookean(), 10.0)
    m.evolve(**{**KW, "t_end": 0.5}, n=4)  # warm the kernels
    ref, t_ref = run(m, n=16)
    print(f"reference n = 16: {t_ref:.1f} s, final grid {tuple(ref.stats['final_grid'])}")
    rows = [("n = 4 fixed", dict(n=4)), ("n = 8 fixed", dict(n=8)),
            ("n = 4, n_max = 8, J_tol 1e-6", dict(n=4, n_max=8, J_tol=1e-6)),
            ("n = 4, n_max = 12, J_tol 1e-6", dict(n=4, n_max=12, J_tol=1e-6))]
    print(f"{'run':32s} {'time s':>7s} {'final (n, N)':>13s} {'raised at t':>12s} {'|h - h_ref|':>11s} "
          f"{'r_min err':>10s} {'J defect':>9s}")
    for label, kw in rows:
        r, wall = run(m, **kw)
        raised = [e["t"] for e in r.remaps if e.get("radial") and not e.get("declined")]
        eh = np.abs(r.h - ref.h).max()
        er = r.final_r_min - ref.final_r_min
        print(f"{label:32s} {wall:7.1f} {str(tuple(r.stats['final_grid'])):>13s} "
              f"{', '.join(f'{t:.3g}' for t in raised) or '-':>12s} {eh:11.2e} {er:10.2e} "
              f"{r.stats['J_defect']['max']:9.2e}")


if __name__ == "__main__":
    main()

"""Benchmark: does a map of the (R, Z) plane that tilts with the neck help?  Run time against error
of the periodic equilibrium on the plain map Z(s) and on tilted maps Z(s) + delta(t, s), measured
in one run.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_tilted_map.py [--quick]

The question comes from the full dynamics at alpha = 500 on L = 100 (docs/axisymmetric-dynamics.md,
"Cost and limits"): there the neck between a bead and the thread is a front that crosses the
radius obliquely in the reference coordinates, and the radial basis (a polynomial in t = R^2 at
fixed s) fails to follow it.  The proposed fix was a tilted map whose s-lines lie on the lines of
constant *current* z.  This benchmark measures that proposal on the equilibrium, where a fine
reference exists: neo-Hookean, one fastest wavelength (Oh = 1), alpha = 50 and 100, n = 8 radial
nodes, N = 96 axial nodes (the axial error is far below the radial one there).

* Reference: ``periodic_state`` at n = 16, same map and N.
* Baseline: the plain map at n = 8 (what ``periodic_state`` computes).
* Tilted: delta(t, s) = f (Z_line(t, s) - Z(s)), where Z_line is the reference coordinate, on the
  radial node t, of the material at the current z of the surface node s (taken from the
  reference: a map known in advance, the most favourable case), for f = 1/2 and 1.  The state is
  transferred from the reference and solved by Newton on the tilted cell.

Errors: ``J-defect`` (largest |J - 1| between the collocation points,
:func:`capelastic.models.axisymmetric_fields.incompressibility_defect`, the local error of the
fields), the radii r_min (neck) and r_max (bead centre) and the energy against the reference.
Benchmarks are not tests: nothing is asserted.
"""

import argparse
import math
import time

import numpy as np

import capelastic as ce
from capelastic.models.axisymmetric_cell import AxisymmetricCell
from capelastic.models.axisymmetric_fields import FieldEvaluator, incompressibility_defect, transfer
from capelastic.numerics.pseudo_transient import solve


def radii(cell, x):
    """(r_min, r_max): the surface at the neck plane s = pi and the bead centre s = 0."""
    b = FieldEvaluator(cell, x, t=[1.0]).ev_cos("b", np.array([[np.pi, 0.0]]))[0]
    return tuple(np.sqrt(2 * b))


def line_tilt(ref, cell):
    """Z_line - Z at the w nodes of ``cell``: the s-lines on the lines of constant current z of ``ref``."""
    g = cell.grid
    sk = g.s[g.odd_nodes]
    zeta = FieldEvaluator(ref.cell, ref.unknowns, t=[1.0]).primitives(sk[None, :])["z"][0]
    s_line = FieldEvaluator(ref.cell, ref.unknowns, t=cell.radial.t_z).solve_z(zeta)
    d = ref.cell.Z_of_s(s_line) - cell.Zk[g.odd_nodes][None, :]
    d[-1] = 0.0
    return d


def case(alpha, n=8, N=96):
    m = ce.AxisymmetricModel(ce.NeoHookean(), alpha)
    L = 2 * math.pi / m.fastest_mode(1.0).q
    ref = m.periodic_state(L, n=16, N=N, tol=1.0, max_refinements=0)
    r_ref, E_ref = radii(ref.cell, ref.unknowns), ref.cell.energy(ref.unknowns)
    rows = []
    t0 = time.perf_counter()
    plain = m.periodic_state(L, n=n, N=N, tol=1.0, max_refinements=0)
    rows.append(("plain map", time.perf_counter() - t0, plain.cell, plain.unknowns, 0.0))
    full = line_tilt(ref, plain.cell)
    for f in (0.5, 1.0):
        cell = AxisymmetricCell(m, plain.cell.map, n, N, tilt=f * full)
        t0 = time.perf_counter()
        x, _ = solve(cell, transfer(ref.cell, ref.unknowns, cell), relaxation_time=1.0 / cell.coef)
        rows.append((f"tilted, f = {f:g}", time.perf_counter() - t0, cell, x, float(np.max(np.abs(f * full)))))
    print(f"\nalpha = {alpha:g}, L = {L:.6f}, n = {n}, N = {N}; reference n = 16: J-defect "
          f"{incompressibility_defect(ref.cell, ref.unknowns)['max']:.1e}")
    print(f"{'map':<16} {'max tilt':>9} {'time':>7} {'J-defect':>9} {'at (R, Z)':>16} {'r_min err':>10} "
          f"{'r_max err':>10} {'energy err':>10}")
    for name, dt, cell, x, tilt in rows:
        jd = incompressibility_defect(cell, x)
        r = radii(cell, x)
        print(f"{name:<16} {tilt:9.3f} {dt:6.2f}s {jd['max']:9.2e} ({jd['R']:.3f}, {jd['Z']:6.3f}) "
              f"{r[0] - r_ref[0]:10.1e} {r[1] - r_ref[1]:10.1e} {(cell.energy(x) - E_ref) / abs(E_ref):10.1e}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="alpha = 50 only (default: 50 and 100)")
    args = ap.parse_args()
    for a in ((50.0,) if args.quick else (50.0, 100.0)):
        case(a)

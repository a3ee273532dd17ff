"""Benchmark: periodic threads without mirror symmetry (``symmetric=False``), run time against error.

Run:  OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_whole_period.py [--quick]

Case: neo-Hookean, alpha = 50, Oh = 1, a random 1 % start with random phases (seed 1) on a whole
period, no symmetry imposed, to rest (max generalised velocity and acceleration < 1e-6).

* One fastest wavelength, L = 2 pi / q* = 16.7666341307: the single bead forms where the start
  puts it, and its final shape does not depend on where.  Two errors against ``periodic_state(L)``
  (Newton on the same equations, an independent route): of the final r_min and r_max (located on
  the interpolant), and of the whole final profile h(z) at its 129 output points, the reference
  translated to the bead's position by least squares -- the extrema alone can be lucky (a flat
  thread's minimum moves little with the error elsewhere).
* Four fastest wavelengths, L = 67.07 (``--quick`` leaves it out), to t = 400: the beads form where
  the random start puts them and coarsen; the row reports the grid, the steps and the final radii
  (no closed reference: the beads need not be equal, and they drift for thousands of time units).

Compared in the same run:

* periodic spectral elements (``basis="elements"``): the uniform map kept, elements of degree 8
  halved where the tail exceeds ``space_tol`` and merged where it is far below;
* the full-period Fourier grid (the default ``basis``): the map rebuilt on the whole period's
  surface (a bump at every steep flank), N raised where the rebuilt map is not enough;
* the baseline a user would write first: the full-period Fourier grid on a fixed uniform map
  (``space_tol=1``: never rebuilt) at a large N.

Every Fourier row is stopped after ``WALL`` seconds if it has not come to rest (the dense Fourier
matrices of a whole period grow as (3 n (2N + 1))^2); the element rows run to their end (the
four-wavelength one about 11 min).  Benchmarks are not tests: nothing is asserted.
"""

import argparse
import math
import time

import numpy as np

import capelastic as ce

ALPHA, OH = 50.0, 1.0
WALL = 300.0


def profile_error(r, ref, L):
    """max |h - h_ref| over the final profile's output points, h_ref translated by least squares."""
    from scipy.optimize import minimize_scalar

    z, h = r.z_out, r.h

    def folded(c):
        zz = np.mod(z - c, L)
        return ref.h(np.where(zz > L / 2, L - zz, zz))

    def misfit(c):
        return float(np.sum((h - folded(c)) ** 2))

    cs = np.linspace(0.0, L, 2001)  # a coarse scan first: a state far from rest has no clear bracket
    c0 = cs[int(np.argmin([misfit(c) for c in cs]))]
    dc = cs[1] - cs[0]
    c = minimize_scalar(misfit, bounds=(c0 - dc, c0 + dc), method="bounded", options={"xatol": 1e-12}).x
    return float(np.max(np.abs(h - folded(c))))


def _row(m, L, ref, name, **kw):
    label = ", ".join(f"{k}={v:g}" for k, v in kw.items() if k not in ("basis",))
    # only the Fourier rows are capped: they are the ones that do not come to rest in minutes
    wall = None if kw.get("basis") == "elements" else WALL
    t0 = time.perf_counter()
    try:
        r = m.evolve(Oh=OH, length=L, symmetric=False, n=8, amplitude=0.01, mode=None, seed=1, steady_tol=1e-6,
                     rtol=1e-3, wall_time=wall, progress=False, **kw)
    except ce.CapelasticError as exc:
        print(f"{name:16s} {label:34s} {time.perf_counter() - t0:8.1f}   failed: {str(exc)[:90]}")
        return
    wall = time.perf_counter() - t0
    err = (f"{max(abs(r.final_r_min - ref.r_min), abs(r.final_r_max - ref.r_max)):9.2e} "
           f"{profile_error(r, ref, L):9.2e}" if ref is not None else f"{'':19s}")
    note = "" if r.status == "steady" else f"  ({r.status} at t = {r.t[-1]:.1f}: not at rest)"
    print(f"{name:16s} {label:34s} {wall:8.1f} {err} {r.final_r_min:9.6f} {r.final_r_max:9.6f} "
          f"{r.stats['accepted']:6d} {str(tuple(r.stats['final_grid'])):>12s} {len(r.remaps):7d}{note}")


def main(quick=False):
    m = ce.AxisymmetricModel(ce.NeoHookean(), ALPHA)
    lam = 2 * math.pi / m.fastest_mode(OH).q
    ref = m.periodic_state(lam)
    head = (f"{'method':16s} {'settings':34s} {'time s':>8s} {'err r':>9s} {'err h(z)':>9s} {'r_min':>9s} "
            f"{'r_max':>9s} {'steps':>6s} {'final (n, N)':>12s} {'events':>7s}")
    print(f"one fastest wavelength, no symmetry (alpha = {ALPHA:g}, L = {lam:.10f}, random 1 % start, seed 1, to "
          f"rest): reference r_min = {ref.r_min:.10f}, r_max = {ref.r_max:.10f}")
    print(head)
    rows = [("elements", dict(basis="elements", N=32, space_tol=1e-4, N_max=4096)),
            ("elements", dict(basis="elements", N=32, space_tol=1e-5, N_max=4096)),
            ("fourier, rebuilt", dict(N=32, space_tol=1e-4, N_max=512))]
    if not quick:
        rows += [("fourier, uniform", dict(N=192, space_tol=1.0, N_max=192))]
    for name, kw in rows:
        _row(m, lam, ref, name, **kw)
    if quick:
        return
    L4 = 4 * lam
    print(f"\nfour fastest wavelengths, no symmetry (L = {L4:.6f}, the same start, to t = 400): no closed reference")
    print(head)
    for name, kw in [("elements", dict(basis="elements", N=64, space_tol=1e-4, N_max=8192, t_end=400.0)),
                     ("fourier, rebuilt", dict(N=64, space_tol=1e-4, N_max=1024, t_end=400.0))]:
        _row(m, L4, None, name, **kw)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help="one fastest wavelength only, without the uniform-map baseline")
    a = ap.parse_args()
    main(quick=a.quick)

"""A long periodic thread without mirror symmetry: beads form where the random start puts them.

``AxisymmetricModel.evolve(symmetric=False, basis="elements")`` at alpha = 50, Oh = 1 (neo-Hookean)
on four fastest wavelengths, L = 4 * 2 pi / q* = 67.07, the whole period computed with no symmetry
assumed, from a random 1 % perturbation with random phases (seed 1), to t = 400.  The axial grid is
periodic spectral elements of degree 8 on the uniform map, halved where the beads form and merged
where the thread has passed (no map has to follow several beads at once); the radial one n = 8.

Plotted: the surface h(z, t) as a space-time diagram, and the final profile (mirrored about the
axis) with the thread radius of the periodic state of one fastest wavelength (``periodic_state``)
for comparison.  The run writes ``long_periodic_thread_alpha50.h5`` beside the PNG (``_alpha10``
for ``--quick``: the two never share a file); a killed run resumes from it, a finished one is
read back.

Run time (2 cores, 2026-12-18, with another job on the second core): 691 s to t = 400 (431
steps, 20 refinement events, final N = 872).  Four beads grow, three of them coalesce at
t ~ 120-135, two remain; the thread ends at r_min 0.23232 against the single wavelength's
0.23349 (the beads are not all alike: r_max 2.85 against 2.04).  ``--quick`` (alpha = 10, two
wavelengths, a 5 % start, to t = 60, about 15 s) is what the tests use.

Usage:  python examples/long_periodic_thread.py [out.png] [--quick]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
OH = 1.0
RUN = dict(alpha=50.0, wavelengths=4, amplitude=0.01, t_end=400.0, snapshot_dt=10.0)
QUICK = dict(alpha=10.0, wavelengths=2, amplitude=0.05, t_end=60.0, snapshot_dt=5.0)

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out="long_periodic_thread.png", quick=False) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    p = QUICK if quick else RUN
    out = Path(out)
    path = out.with_name(f"{out.stem}_alpha{p['alpha']:g}.h5")  # quick and full runs never share a file
    # ----------------------------------------------------------------------- Model
    model = ce.AxisymmetricModel(material, p["alpha"])
    lam = 2 * math.pi / model.fastest_mode(OH).q
    L = p["wavelengths"] * lam
    # ----------------------------------------------------------------------- Solve (or read back / resume)
    done = None
    if path.exists():
        try:
            done = ce.read_result(path)
        except ce.CheckpointError:  # a killed run: resume it
            done = None
    if done is not None and done.status in ("steady", "t_end"):
        run = done
    else:
        run = model.evolve(Oh=OH, length=L, symmetric=False, basis="elements", n=8, N=16 * p["wavelengths"],
                           amplitude=p["amplitude"], mode=None, seed=1, t_end=p["t_end"], steady_tol=1e-6,
                           rtol=1e-3, space_tol=1e-4, N_max=8192, snapshot_dt=p["snapshot_dt"], output=path,
                           restart=path if path.exists() else None)
    eq = model.periodic_state(lam)
    h = run.h
    hp = h[:-1]  # z = L is the point z = 0 again
    beads = int(np.sum((hp > np.roll(hp, 1)) & (hp >= np.roll(hp, -1)) & (hp > 1.0)))
    print(f"alpha = {p['alpha']:g}, L = {L:.4f} ({p['wavelengths']} fastest wavelengths), no symmetry: {run.status} at "
          f"t = {run.t[-1]:.4g}, {run.stats['accepted']} steps, {len(run.remaps)} grid events, final grid "
          f"{tuple(run.stats['final_grid'])}; {beads} beads, thread r_min {run.final_r_min:.5f}, r_max "
          f"{run.final_r_max:.5f} (one wavelength at rest: {eq.r_min:.5f}, {eq.r_max:.5f}); volume drift "
          f"{np.abs(run.volume - L).max():.1e}")
    # ----------------------------------------------------------------------- Plot
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), gridspec_kw=dict(height_ratios=[2, 1]))
    ax = axes[0]
    im = ax.pcolormesh(run.z_out, run.snapshot_t, run.snapshot_h, shading="auto", cmap="viridis")
    fig.colorbar(im, ax=ax, label="h / h0")
    ax.set_ylabel("t")
    ax.set_title(f"whole period on spectral elements, alpha = {p['alpha']:g}, Oh = {OH:g}, random start "
                 "(no symmetry)", fontsize=9)
    ax = axes[1]
    ax.fill_between(run.z_out, -h, h, color="0.6")
    ax.axhline(eq.r_min, color="g", ls="--", lw=0.8, label="thread of one wavelength at rest")
    ax.axhline(-eq.r_min, color="g", ls="--", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("z / h0")
    ax.set_title(f"t = {run.t[-1]:.4g}: {beads} beads", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return dict(run=run, eq=eq, L=L, beads=beads)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default="long_periodic_thread.png", metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true",
                    help="alpha = 10, two wavelengths, a 5 %% start, to t = 60 (what the tests use)")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

"""Stationary states of the full axisymmetric dynamics (the paper's 3-D numerics, Fig. 1 style).

The paper time-steps the full problem (inertia, the viscous stress of ``eq:numstress``, surface
tension) from a perturbed cylinder to its stationary pattern.  Here: one period of the full model's
fastest wavelength 2 pi / q* (a periodic cell, mirror-symmetric about the bead and the neck), Oh = 1,
from a 1 % mode-1 perturbation at rest, for alpha = 10, 50, 100 and 500 (the paper's values); the
axial map is rebuilt on the current surface as the thread forms.  Plotted like the paper (profiles mirrored about the axis,
stacked by alpha, three periods shown), with the final radii next to the full equilibrium of the
same period (``periodic_state``) and the slender selected state.

Not the paper's Fig. 1 domain: L = 100 with symmetry at z = 0 and no slip at z = L. The full model
has that boundary (``boundary="paper"``) on a dense global basis that is practical for moderate L
only (docs/axisymmetric-dynamics.md); the slender model runs L = 100
(examples/fig1_final_profiles.py).

Run time (2 cores, measured 2026-12-17 with another job running): 4.0 s (alpha = 10), 20 s
(alpha = 50), 48 s (alpha = 100), 191 s (alpha = 500: 181 steps, final grid (8, 120), 12 map
rebuilds; r_min 0.1031533, r_max 2.1898024, within 3.2e-9 of ``periodic_state``, whose own solve
takes about another minute), with final radii within 2e-8 of the equilibrium; ``--quick`` (alpha = 10, steady_tol 1e-5, about 4 s)
is what the tests use.

Usage:  python examples/fig1_full_dynamics.py [out.png] [--quick]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
OH = 1.0
ALPHAS_FULL = [10.0, 50.0, 100.0, 500.0]
ALPHAS_QUICK = [10.0]

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out="fig1_full_dynamics.png", quick=False):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    alphas = ALPHAS_QUICK if quick else ALPHAS_FULL
    tol = dict(space_tol=1e-5, rtol=1e-3, steady_tol=1e-5 if quick else 1e-7)
    results = {}
    for alpha in alphas:
        # ------------------------------------------------------------------- Model
        model = ce.AxisymmetricModel(material, alpha)
        L = 2 * math.pi / model.fastest_mode(OH).q
        # ------------------------------------------------------------------- Solve
        run = model.evolve(Oh=OH, length=L, n=8, N=32, amplitude=0.01, mode=1, snapshot_dt=L, **tol)
        eq = model.periodic_state(L)
        sl = ce.SlenderModel(material, alpha).selected_state(OH)
        results[alpha] = dict(run=run, eq=eq, slender=sl, L=L)
        print(f"alpha={alpha:6g}: {run.status} at t={run.t[-1]:.4g} ({run.stats['accepted']} steps, "
              f"{run.stats['wall_s']:.1f} s, grid {tuple(run.stats['final_grid'])}, {len(run.remaps)} map rebuilds): "
              f"r_min={run.final_r_min:.8f} (equilibrium {eq.r_min:.8f}, slender {sl.h_min:.6f}), "
              f"r_max={run.final_r_max:.8f} (equilibrium {eq.r_max:.8f}, slender {sl.h_max:.6f})")
    # ----------------------------------------------------------------------- Plot
    fig, axes = plt.subplots(len(alphas), 1, figsize=(8, 1.6 * len(alphas) + 0.6), squeeze=False)
    for ax, alpha in zip(axes[:, 0], alphas):
        res = results[alpha]
        run, L = res["run"], res["L"]
        z, h = run.z_out, run.h
        # one period from the half cell (mirror), then three periods
        zp = np.concatenate([-z[::-1], z[1:]])
        hp = np.concatenate([h[::-1], h[1:]])
        for k in (-1, 0, 1):
            ax.fill_between(zp + k * L, -hp, hp, color="tab:green", alpha=0.35, lw=0)
            ax.plot(zp + k * L, hp, "k-", lw=0.8)
            ax.plot(zp + k * L, -hp, "k-", lw=0.8)
        ax.set_aspect("equal")
        ax.set_xlim(-1.5 * L, 1.5 * L)
        ax.set_ylabel(f"alpha = {alpha:g}")
        ax.set_yticks([])
    axes[-1, 0].set_xlabel("z / h0")
    fig.suptitle(f"full axisymmetric dynamics, stationary states (Oh = {OH:g}, one fastest wavelength)")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return results


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default="fig1_full_dynamics.png", metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true",
                    help="alpha = 10 only, steady_tol 1e-5 (about 4 s; what the tests use)")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

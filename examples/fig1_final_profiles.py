"""Final (stationary) profiles of the slender dynamics in the set-up of the paper's Fig. 1.

Reproduces, within the slender model, Fig. 1 of Pandey et al. ("Typical stationary states"): a
neo-Hookean thread on z in [0, L], L = 100, symmetric about z = 0, h = 1 and no slip at z = L,
Oh = 1, started from a uniform cylinder with a small (1%) random perturbation, time-stepped to
steady state for alpha = 10 ... 500.  The thread thins and the bulges become beads as alpha grows.

Run time: about 1-2 minutes per alpha at the default n = 1000 (2 cores); ``--quick`` (L = 20,
n = 200, two alphas) takes a few seconds and is what the tests use.

Usage:  python examples/fig1_final_profiles.py [out.png] [--quick]
"""

from __future__ import annotations

import sys

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
QUICK = "--quick" in sys.argv
ARGS = [a for a in sys.argv[1:] if not a.startswith("--")]
OUT = ARGS[0] if ARGS else "fig1_final_profiles.png"
OH = 1.0
LENGTH = 20.0 if QUICK else 100.0
N = 200 if QUICK else 1000
ALPHAS = [10.0, 500.0] if QUICK else [10.0, 20.0, 50.0, 100.0, 500.0]
SEED = 1

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main():
    results = {}
    for alpha in ALPHAS:
        # ------------------------------------------------------------------- Model
        model = ce.SlenderModel(material, alpha)
        # ------------------------------------------------------------------- Solve
        r = model.evolve(Oh=OH, length=LENGTH, n=N, boundary="paper", amplitude=0.01, seed=SEED, output=None,
                         t_end=2e3 if QUICK else np.inf)
        results[alpha] = r
        print(f"alpha={alpha:6g}: {r.status} at t={r.t[-1]:.0f}, h_min={r.h_min:.4f}, h_max={r.h_max:.4f}, "
              f"{r.stats['accepted']} steps, {r.stats['wall_s']:.1f} s")
    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(ALPHAS), 1, figsize=(8, 1.3 * len(ALPHAS) + 0.6), sharex=True)
    for ax, alpha in zip(np.atleast_1d(axes), ALPHAS):
        r = results[alpha]
        z = np.concatenate([-r.z[::-1], r.z])  # mirror: the paper's symmetric domain -L..L
        hh = np.concatenate([r.h[::-1], r.h])
        ax.fill_between(z, -hh, hh, color="tab:orange", lw=0)
        ax.set_aspect("equal")
        ax.set_ylabel(f"α={alpha:g}")
        ax.set_yticks([])
    np.atleast_1d(axes)[-1].set_xlabel("z / h0")
    fig.suptitle(f"slender dynamics, final states (Oh={OH:g}, L={LENGTH:g})")
    fig.tight_layout()
    fig.savefig(OUT, dpi=120)
    print(f"wrote {OUT}")
    return results


if __name__ == "__main__":
    main()

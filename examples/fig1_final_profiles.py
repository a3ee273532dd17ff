"""Final profiles of the slender dynamics in the set-up of the paper's Fig. 1.

Reproduces, within the slender model, Fig. 1 of Pandey et al. ("Typical stationary states"): a
neo-Hookean thread on z in [0, L], L = 100, symmetric about z = 0, h = 1 and no slip at z = L,
Oh = 1, started from a uniform cylinder with a small (1%) random perturbation, for alpha = 10 ...
500.  The thread thins and the bulges become beads as alpha grows.

Two stages per alpha, the second a restart from the first one's checkpoint: (1) to t = 400, when
the instability has saturated into a pattern of 7-9 bulges like the paper's Fig. 1 (filled);
(2) on to a true steady state (max|v| < 1e-8, outline).  In the slender model the bulges keep
draining into each other on a slow time scale (t ~ 1e4-1e5) until one bead is left.

Run time: about 30 s in all at the default n = 1000 (2 cores; alpha = 500 alone ~12 s), plus
~10 s of numba compilation on the first run;
``--quick`` (L = 20, n = 200, two alphas) takes a few seconds and is what the tests use.

Usage:  python examples/fig1_final_profiles.py [out.png] [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
OH = 1.0
SEED = 1

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out="fig1_final_profiles.png", quick=False):
    import tempfile
    from pathlib import Path

    length = 20.0 if quick else 100.0
    n = 200 if quick else 1000
    alphas = [10.0, 500.0] if quick else [10.0, 20.0, 50.0, 100.0, 500.0]
    t_pattern = 100.0 if quick else 400.0
    t_final = 2e3 if quick else float("inf")
    results, patterns = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for alpha in alphas:
            # --------------------------------------------------------------- Model
            model = ce.SlenderModel(material, alpha)
            # --------------------------------------------------------------- Solve
            path = Path(tmp) / f"alpha{alpha:g}.h5"
            kw = dict(Oh=OH, length=length, n=n, boundary="paper", amplitude=0.01, seed=SEED, output=path)
            patterns[alpha] = model.evolve(t_end=t_pattern, **kw)
            r = model.evolve(t_end=t_final, restart=path, **kw)  # continues from the checkpoint
            results[alpha] = r
            print(f"alpha={alpha:6g}: pattern at t={t_pattern:g}: h_min={patterns[alpha].h_min:.4f}, "
                  f"h_max={patterns[alpha].h_max:.4f}; {r.status} at t={r.t[-1]:.0f}: h_min={r.h_min:.4f}, "
                  f"h_max={r.h_max:.4f}; {r.stats['accepted']} steps, "
                  f"{patterns[alpha].stats['wall_s'] + r.stats['wall_s']:.1f} s")
    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(alphas), 1, figsize=(8, 1.3 * len(alphas) + 0.6), sharex=True)
    for ax, alpha in zip(np.atleast_1d(axes), alphas):
        p, r = patterns[alpha], results[alpha]
        z = np.concatenate([-r.z[::-1], r.z])  # mirror: the paper's symmetric domain -L..L
        hp = np.concatenate([p.h[::-1], p.h])
        hh = np.concatenate([r.h[::-1], r.h])
        ax.fill_between(z, -hp, hp, color="tab:orange", lw=0, label=f"t = {t_pattern:g}")
        ax.plot(z, hh, "k-", lw=0.6, label="steady state")
        ax.plot(z, -hh, "k-", lw=0.6)
        ax.set_aspect("equal")
        ax.set_ylabel(f"α={alpha:g}")
        ax.set_yticks([])
    np.atleast_1d(axes)[-1].set_xlabel("z / h0")
    np.atleast_1d(axes)[0].legend(loc="upper right", fontsize=7, ncol=2)
    fig.suptitle(f"slender dynamics (Oh={OH:g}, L={length:g}): pattern at t={t_pattern:g} and steady state")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")
    return results


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default="fig1_final_profiles.png", metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true",
                    help="L = 20, n = 200, alpha = 10 and 500 only (a few seconds; what the tests use)")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

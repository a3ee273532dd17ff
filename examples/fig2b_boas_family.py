"""The family of solitary beads at alpha = 997: the paper's Fig. 2b.

Reproduces Fig. 2(b) of Pandey et al.: for a neo-Hookean thread at alpha = 997, raising the
pressure pbar above its coexistence value turns the long COAS cylinder (h2 ~ alpha^(1/3)) into
spherical beads of decreasing size (R ~ 2/pbar), all on the same thin string
h_th ~ (2 alpha)^(-1/3) (``h_th``). Each profile is ``model.bead(pbar)``: a solitary bead on an
infinite string, which exists for pbar_COAS < pbar < P(h_s1).

For each bead it prints pbar, the string radius h_min, the bead radius h_max, the sphericity
kappa h_max / 2 (1 for a sphere, 1/2 for a cylinder; the paper's BOAS criterion is > 0.6) and
pbar h_max / 2, which tends to 1 for a spherical bead. The right panel shows the sphericity
against h_max with the 0.6 threshold.

Run time: about 10-15 s on a cold kernel cache (compiling the profile module), about 2 s warm.
``--quick`` computes four beads instead of eight.

Usage:  python examples/fig2b_boas_family.py [out.png] [--quick]
Import: ``main(out=None, quick=False) -> dict``.
"""

from __future__ import annotations

import argparse

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
ALPHA = 997.0
# relative excess over the coexistence pressure (long cylinders), then absolute pressures (beads)
REL_EXCESS = (1e-8, 1e-3, 5e-2)
PBARS = (0.4, 0.5, 0.7, 1.0, 1.5)
QUICK_REL_EXCESS = (1e-8,)
QUICK_PBARS = (0.5, 1.0, 1.5)
SPHERICITY_THRESHOLD = 0.6
Z_HALF_WINDOW = 80.0
DEFAULT_OUT = "fig2b_boas_family.png"

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out=None, quick=False) -> dict:
    """Compute the bead family, plot it, return the numbers.

    Returns
    -------
    dict
        ``{"alpha", "pbar_coas", "h1", "h2", "pbar_max", "beads": [ {"pbar", "h_min", "h_max",
        "sphericity", "Tbar", "profile"}, ... ]}`` with the beads in increasing pbar;
        ``pbar_max`` = P(h_s1), the upper end of the family.
    """
    out = DEFAULT_OUT if out is None else out
    # ----------------------------------------------------------------------- Model
    model = ce.SlenderModel(material, alpha=ALPHA)
    co = model.coexistence()
    p_max = float(model.uniform_pressure(co.spinodal[0]))
    rel, absolute = (QUICK_REL_EXCESS, QUICK_PBARS) if quick else (REL_EXCESS, PBARS)
    pbars = [co.pbar * (1 + r) for r in rel] + list(absolute)
    # ----------------------------------------------------------------------- Solve
    beads = []
    print(f"alpha = {ALPHA:g}: COAS h1 = {co.h1:.6f}, h2 = {co.h2:.6f}, pbar_COAS = {co.pbar:.6f}, "
          f"beads exist up to pbar = {p_max:.6f}")
    print("      pbar      h_min      h_max  sphericity  pbar*h_max/2")
    for p in pbars:
        b = model.bead(p)
        beads.append({"pbar": p, "h_min": b.h_min, "h_max": b.h_max, "sphericity": b.sphericity, "Tbar": b.Tbar,
                      "profile": b})
        print(f"{p:10.6f} {b.h_min:10.6f} {b.h_max:10.6f} {b.sphericity:11.6f} {p * b.h_max / 2:13.6f}")

    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 4.4), gridspec_kw={"width_ratios": [2.6, 1]})
    colors = plt.cm.viridis(np.linspace(0.0, 0.9, len(beads)))[::-1]
    colors[0] = (0, 0, 0, 1)  # the saturated (cylinder-like) member in black, as in the paper
    z = np.linspace(-Z_HALF_WINDOW, Z_HALF_WINDOW, 2001)
    for b, c in zip(beads, colors):
        h = b["profile"].h(z)
        ax.plot(z, h, color=c, lw=1.2, label=fr"$\bar p$ = {b['pbar']:.4g}, sph. = {b['sphericity']:.2f}")
        ax.plot(z, -h, color=c, lw=1.2)
    ax.set_aspect("equal")
    ax.set_xlim(-Z_HALF_WINDOW, Z_HALF_WINDOW)
    ax.set_xlabel(r"$\bar z$")
    ax.set_ylabel(r"$\pm\bar h$")
    ax.set_title(fr"(b) solitary beads, neo-Hookean, $\alpha$ = {ALPHA:g}")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.38), ncol=4, frameon=False)

    R = np.array([b["h_max"] for b in beads])
    S = np.array([b["sphericity"] for b in beads])
    ax2.scatter(R, S, c=colors, marker="D", zorder=3)
    ax2.axhline(SPHERICITY_THRESHOLD, color="0.5", ls="--", lw=1, label="BOAS threshold 0.6")
    ax2.axhline(0.5, color="0.7", ls=":", lw=1, label="cylinder (1/2)")
    ax2.axvline(co.h2, color="tab:blue", ls="--", lw=1, label=r"COAS $\bar h_2$")
    ax2.set_xscale("log")
    ax2.set_xticks([1, 2, 5, 10], ["1", "2", "5", "10"])
    ax2.minorticks_off()
    ax2.set_xlabel(r"bead radius $\bar h_{max}$")
    ax2.set_ylabel(r"sphericity $\kappa \bar h_{max}/2$")
    ax2.set_ylim(0.45, 1.02)
    ax2.legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")
    return {"alpha": ALPHA, "pbar_coas": co.pbar, "h1": co.h1, "h2": co.h2, "pbar_max": p_max, "beads": beads}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default=DEFAULT_OUT, metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true", help="four beads instead of eight")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

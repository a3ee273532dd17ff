"""COAS fronts of the slender model: the paper's Fig. 2a.

Reproduces Fig. 2(a) of Pandey et al.: the cylinders-on-a-string fronts joining the string h1 to the
cylinder h2 of ``eq_P``/``eq_T`` for a neo-Hookean thread at alpha = 10.08 (red), 102 (green) and
997 (black), drawn as h(z) and -h(z). The profiles come from ``model.coexistence_profile()``
(quadrature of ``nd_T`` with the plateaus factored out, z = 0 at h = (h1 + h2)/2).

For each alpha it prints h1, h2 and the front width, measured two ways: the 10-90 % width
z(h1 + 0.9 dh) - z(h1 + 0.1 dh), and the maximum-slope width dh / max|h'| with dh = h2 - h1.
The paper notes that the transition becomes smoother (wider relative to its height) towards the
critical point.

Run time: about 10-15 s on a cold kernel cache (compiling the profile module), about 3 s warm.
``--quick`` is the same computation (it is already cheap).

Usage:  python examples/fig2a_coas_profiles.py [out.png] [--quick]
Import: ``main(out=None, quick=False) -> dict``.
"""

from __future__ import annotations

import argparse

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
ALPHAS = (10.08, 102.0, 997.0)
COLORS = ("tab:red", "tab:green", "k")
Z_HALF_WINDOW = 20.0  # plotted z range (units h0)
DEFAULT_OUT = "fig2a_coas_profiles.png"

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out=None, quick=False) -> dict:
    """Compute the three fronts, plot them, return ``{alpha: numbers}``.

    Returns
    -------
    dict
        ``{alpha: {"h1", "h2", "pbar", "Tbar", "width_10_90", "width_slope", "max_slope",
        "profile"}}``; ``profile`` is the :class:`capelastic.Profile` of the front.
    """
    out = DEFAULT_OUT if out is None else out
    n_slope = 801 if quick else 4001
    results = {}
    for alpha in ALPHAS:
        # ------------------------------------------------------------------- Model
        model = ce.SlenderModel(material, alpha=alpha)
        # ------------------------------------------------------------------- Solve
        co = model.coexistence()
        front = model.coexistence_profile()
        dh = co.h2 - co.h1
        w1090 = float(front.z_of(co.h1 + 0.9 * dh) - front.z_of(co.h1 + 0.1 * dh))
        z, _ = front.sample(n_slope, z_range=(-3 * w1090, 3 * w1090))
        max_slope = float(np.max(np.abs(front.slope(z))))
        results[alpha] = {"h1": co.h1, "h2": co.h2, "pbar": co.pbar, "Tbar": co.Tbar,
                          "width_10_90": w1090, "width_slope": dh / max_slope, "max_slope": max_slope,
                          "profile": front}
        print(f"alpha = {alpha:7.2f}: h1 = {co.h1:.8f}  h2 = {co.h2:.8f}  pbar = {co.pbar:.8f}  "
              f"Tbar = {co.Tbar:.8f}  width(10-90%) = {w1090:.4f}  dh/max|h'| = {dh / max_slope:.4f}")

    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4.6))
    z = np.linspace(-Z_HALF_WINDOW, Z_HALF_WINDOW, 1601)
    for alpha, color in zip(ALPHAS, COLORS):
        h = results[alpha]["profile"].h(z)
        ax.plot(z, h, color=color, label=fr"$\alpha$ = {alpha:g}")
        ax.plot(z, -h, color=color)
    ax.set_aspect("equal")
    ax.set_xlim(-Z_HALF_WINDOW, Z_HALF_WINDOW)
    ax.set_xlabel(r"$\bar z$")
    ax.set_ylabel(r"$\pm\bar h$")
    ax.set_title("(a) COAS fronts, neo-Hookean (slender model)")
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")
    return results


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default=DEFAULT_OUT, metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true",
                    help="the same fronts, the maximum slope on 801 points instead of 4001")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

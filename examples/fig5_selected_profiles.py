"""Dynamically selected profiles of the slender model: the paper's Fig. 5 (orange lines).

Reproduces the slender-theory curves of Fig. 5 of Pandey et al.: for a neo-Hookean thread at
Oh = 1 and alpha = 10, 50, 200, 500, the periodic equilibrium selected by the dynamics
(``eq:selection``): its period is the fastest-growing wavelength lambda* = 2 pi/q* (``eq:star``)
and it holds the unperturbed cylinder's volume, pi h0^2 lambda* per period. Each is
``model.selected_state(Oh=1.0).profile``, drawn over one period centred on the bead, h and -h.
(The paper's black dashed 3-D profiles are not computed here.)

For each alpha it prints the wavelength, h_min (string), h_max (bead), the sphericity
kappa h_max/2 and the solver regime ("coas" near onset, "newton", "bead" at large alpha).
The thread changes from cylinders-on-a-string (alpha = 10, sphericity ~ 1/2) to nearly spherical
beads (alpha = 500).

Run time: about 12 s on a cold kernel cache (profile and selection modules), about 2.5 s warm.
``--quick`` computes alpha = 10 and 500.

Usage:  python examples/fig5_selected_profiles.py [out.png] [--quick]
Import: ``main(out=None, quick=False) -> dict``.
"""

from __future__ import annotations

import sys

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
OH = 1.0
ALPHAS = (10.0, 50.0, 200.0, 500.0)
QUICK_ALPHAS = (10.0, 500.0)
DEFAULT_OUT = "fig5_selected_profiles.png"

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out=None, quick=False) -> dict:
    """Compute the selected states, plot one period of each, return ``{alpha: numbers}``.

    Returns
    -------
    dict
        ``{alpha: {"wavelength", "q", "h_min", "h_max", "sphericity", "regime", "pbar", "Tbar",
        "volume", "profile"}}``; ``volume`` is the profile's volume per period (units pi h0^3).
    """
    out = DEFAULT_OUT if out is None else out
    alphas = QUICK_ALPHAS if quick else ALPHAS
    results = {}
    for alpha in alphas:
        # ------------------------------------------------------------------- Model
        model = ce.SlenderModel(material, alpha=alpha)
        # ------------------------------------------------------------------- Solve
        s = model.selected_state(Oh=OH)
        results[alpha] = {"wavelength": s.wavelength, "q": s.q, "h_min": s.h_min, "h_max": s.h_max,
                          "sphericity": s.sphericity, "regime": s.regime, "pbar": s.pbar, "Tbar": s.Tbar,
                          "volume": s.profile.volume, "profile": s.profile}
        print(f"alpha = {alpha:5g}: wavelength = {s.wavelength:.6f}  h_min = {s.h_min:.6f}  h_max = {s.h_max:.6f}  "
              f"sphericity = {s.sphericity:.4f}  regime = {s.regime}")

    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lam_max = max(r["wavelength"] for r in results.values())
    fig, axes = plt.subplots(len(alphas), 1, figsize=(7.5, 1.9 * len(alphas) + 0.4), sharex=True)
    for ax, alpha in zip(np.atleast_1d(axes), alphas):
        r = results[alpha]
        lam = r["wavelength"]
        z = np.linspace(-lam / 2, lam / 2, 1201)
        h = r["profile"].h(z + lam / 2)  # h_min sits at z = 0 of the profile; centre on the bead
        ax.plot(z, h, color="tab:orange", lw=1.8)
        ax.plot(z, -h, color="tab:orange", lw=1.8)
        ax.set_aspect("equal")
        ax.set_ylim(-2.6, 2.6)
        ax.text(0.01, 0.95, fr"$\alpha$ = {alpha:g}", transform=ax.transAxes, va="top")
        ax.text(0.99, 0.95, fr"$\lambda^*$ = {lam:.2f}, sph. = {r['sphericity']:.2f} ({r['regime']})",
                transform=ax.transAxes, va="top", ha="right", fontsize=8)
        ax.set_ylabel(r"$\pm\bar h$")
    ax.set_xlim(-lam_max / 2, lam_max / 2)
    ax.set_xlabel(r"$\bar z$ (one period $\lambda^* = 2\pi/q^*$)")
    fig.suptitle(f"Selected states, neo-Hookean, Oh = {OH:g} (slender theory)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")
    return results


if __name__ == "__main__":
    _args = [a for a in sys.argv[1:] if not a.startswith("--")]
    main(_args[0] if _args else None, quick="--quick" in sys.argv)

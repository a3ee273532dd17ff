"""Dynamically selected profiles, slender and full: the paper's Fig. 5.

Reproduces Fig. 5 of Pandey et al. for a neo-Hookean thread at Oh = 1 and alpha = 10, 50, 100,
500: the periodic equilibrium selected by the dynamics (``eq:selection``), whose period is the
fastest-growing wavelength lambda* = 2 pi/q* and which holds the unperturbed cylinder's volume,
pi h0^2 lambda* per period.

* orange solid: the slender state, ``SlenderModel.selected_state(Oh=1.0)`` (lambda* of ``eq:star``);
* black dashed: the full axisymmetric state, ``AxisymmetricModel.selected_state(Oh=1.0)`` (the full
  model's own lambda*, from its linear stability), without the slender approximation.

For each alpha it prints the slender wavelength, h_min (string), h_max (bead), sphericity and
solver regime, then the full r_min, r_max, Tbar, Kbar with their error estimate, and the relative
differences full/slender - 1 of r_min/h_min, r_max/h_max, Tbar/Tbar and Kbar/pbar (the two models
differ at the 0.01-1 % level: the bead is fatter in the full model).

Run time: about 2.5 s warm for the slender states; the full states take about 1 s (alpha = 10),
2 s (50), 6 s (100) and 1-2 min (500) on this machine.  ``--quick``: alpha = 10 and 500 slender,
alpha = 10 full.

Usage:  python examples/fig5_selected_profiles.py [out.png] [--quick]
Import: ``main(out=None, quick=False) -> dict``.
"""

from __future__ import annotations

import argparse

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
OH = 1.0
ALPHAS = (10.0, 50.0, 100.0, 500.0)
QUICK_ALPHAS = (10.0, 500.0)
FULL_ALPHAS = ALPHAS
QUICK_FULL_ALPHAS = (10.0,)
FULL_TOL = 1e-8  # error estimate of the full states (T and K spreads): far below the line width
DEFAULT_OUT = "fig5_selected_profiles.png"

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out=None, quick=False) -> dict:
    """Compute the selected states, plot one period of each, return ``{alpha: numbers}``.

    Returns
    -------
    dict
        ``{alpha: {"wavelength", "q", "h_min", "h_max", "sphericity", "regime", "pbar", "Tbar",
        "volume", "profile", "full"}}``; ``volume`` is the profile's volume per period (units pi h0^3);
        ``full`` (where computed) is the :class:`~capelastic.AxisymmetricSelectedState` and
        ``differences`` the relative differences full/slender - 1.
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
        if alpha in (QUICK_FULL_ALPHAS if quick else FULL_ALPHAS):
            # --------------------------------------------------------------- Full model
            f = ce.AxisymmetricModel(material, alpha=alpha).selected_state(Oh=OH, tol=FULL_TOL)
            diff = {"r_min/h_min": f.r_min / s.h_min - 1, "r_max/h_max": f.r_max / s.h_max - 1,
                    "Tbar/Tbar": f.Tbar / s.Tbar - 1, "Kbar/pbar": f.Kbar / s.pbar - 1}
            results[alpha].update(full=f, differences=diff)
            print(f"       full: wavelength = {f.wavelength:.6f}  r_min = {f.r_min:.10f}  r_max = {f.r_max:.10f}  "
                  f"Tbar = {f.Tbar:.10f}  Kbar = {f.Kbar:.10f}  (error estimate {f.error_estimate:.1e}, "
                  f"grid {f.n}x{f.N}, {f.time:.1f} s)")
            print("       full/slender - 1: " + "  ".join(f"{k} {v:+.2e}" for k, v in diff.items()))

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
        if "full" in r:
            zf, hf = r["full"].surface(1201)  # bead centre at z = 0
            zf = np.where(zf > r["full"].wavelength / 2, zf - r["full"].wavelength, zf)
            order = np.argsort(zf)
            ax.plot(zf[order], hf[order], "k--", lw=1.0)
            ax.plot(zf[order], -hf[order], "k--", lw=1.0)
        ax.set_aspect("equal")
        ax.set_ylim(-2.6, 2.6)
        ax.text(0.01, 0.95, fr"$\alpha$ = {alpha:g}", transform=ax.transAxes, va="top")
        ax.text(0.99, 0.95, fr"$\lambda^*$ = {lam:.2f}, sph. = {r['sphericity']:.2f} ({r['regime']})",
                transform=ax.transAxes, va="top", ha="right", fontsize=8)
        ax.set_ylabel(r"$\pm\bar h$")
    ax.set_xlim(-lam_max / 2, lam_max / 2)
    ax.set_xlabel(r"$\bar z$ (one period $\lambda^* = 2\pi/q^*$)")
    fig.suptitle(f"Selected states, neo-Hookean, Oh = {OH:g}: slender (orange), full axisymmetric (dashed)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")
    return results


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default=DEFAULT_OUT, metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true", help="alpha = 10 and 500 slender, alpha = 10 full")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

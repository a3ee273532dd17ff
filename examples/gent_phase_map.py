"""What finite extensibility does to the phase map: Gent (Jm = 20) next to neo-Hookean.

Not a figure of the paper: it redraws the paper's Fig. 3 (Oh = 1) for a Gent solid, whose energy
-(Jm/2) log(1 - (I1 - 3)/Jm) locks at I1 - 3 = Jm, beside the neo-Hookean map. With
lambda = 1/h^2 the locking radii solve h^-4 + 2 h^2 - 3 = Jm (``model.admissible_range()``):

* the COAS string no longer thins as (2 alpha)^(-1/3) (``la_asmp``); it saturates just above the
  axial locking radius h_lock (about 0.46 for Jm = 20), and the cylinder h2 saturates below the
  radial locking radius instead of growing as alpha^(1/3);
* the critical point moves above sqrt(32) (and h_c above 2^(-1/6)): the stiffening opposes the
  thinning of the string;
* the onset of the instability stays at alpha = 6 (alpha_s(1) = 6 for every law with mu = 1), and
  the selected bead stays close to the same asymptote, while the selected string follows h1 and
  saturates too.

Dashed grey lines: the locking radii; dotted: the neo-Hookean asymptotes (2 alpha)^(-1/3), alpha^(1/3).

Run time: about 17 s warm (30 points per curve and three time-stepped runs per law), about
40-55 s on a cold cache (each law compiles its own modules). ``--quick``: 5 points per curve, no
time-stepped runs, about 10 s cold (the Gent profile module), 2 s warm.

Usage:  python examples/gent_phase_map.py [out.png] [--quick]
Import: ``main(out=None, quick=False) -> dict``.
"""

from __future__ import annotations

import argparse

import numpy as np

import capelastic as ce
from capelastic.studies.phase_map import phase_map

# --------------------------------------------------------------------------- Parameters
OH = 1.0
JM = 20.0
ALPHA_RANGE = (None, 1000.0)
N_ALPHA, QUICK_N_ALPHA = 30, 5
DYNAMICS_ALPHA = (10.0, 50.0, 200.0)
DEFAULT_OUT = "gent_phase_map.png"

# --------------------------------------------------------------------------- Material
MATERIALS = {"neo-Hookean": ce.NeoHookean(), f"Gent Jm={JM:g}": ce.Gent(Jm=JM)}


def main(out=None, quick=False) -> dict:
    """Compute both phase maps, plot them side by side, return the numbers per law.

    Returns
    -------
    dict
        ``{label: {"alpha_c", "h_c", "onset", "locking", "coas_alpha", "coas_h1", "coas_h2",
        "sel_alpha", "sel_h_min", "sel_h_max", "bead_asymptote", "phase_map"}}``; ``locking`` is
        ``model.admissible_range()`` (``(1e-6, 1e6)``, the solver's bounds, for neo-Hookean).
    """
    out = DEFAULT_OUT if out is None else out
    results = {}
    for label, material in MATERIALS.items():
        # ------------------------------------------------------------------- Model
        locking = ce.SlenderModel(material, alpha=ALPHA_RANGE[1]).admissible_range()
        # ------------------------------------------------------------------- Solve
        pm = phase_map(material, Oh=OH, alpha_range=ALPHA_RANGE, n_alpha=QUICK_N_ALPHA if quick else N_ALPHA,
                       dynamics_alpha=() if quick else DYNAMICS_ALPHA)
        cp = pm.critical_point
        results[label] = {"alpha_c": cp.alpha_c, "h_c": cp.h_c, "onset": pm.onset, "locking": locking,
                          "coas_alpha": np.asarray(pm.coas_alpha), "coas_h1": np.asarray(pm.coas_h1),
                          "coas_h2": np.asarray(pm.coas_h2), "sel_alpha": np.asarray(pm.sel_alpha),
                          "sel_h_min": np.asarray(pm.sel_h_min), "sel_h_max": np.asarray(pm.sel_h_max),
                          "bead_asymptote": pm.bead_asymptote, "phase_map": pm}
        print(f"{label:12s}: alpha_c = {cp.alpha_c:.8f}  h_c = {cp.h_c:.8f}  onset = {pm.onset:g}  "
              f"alpha = {pm.coas_alpha[-1]:g}: h1 = {pm.coas_h1[-1]:.6f}, h2 = {pm.coas_h2[-1]:.6f}, "
              f"selected h_min = {pm.sel_h_min[-1]:.6f}, h_max = {pm.sel_h_max[-1]:.6f}  "
              f"({pm.seconds:.1f} s)")
    g = results[f"Gent Jm={JM:g}"]
    print(f"Gent locking radii: {g['locking'][0]:.6f} < h < {g['locking'][1]:.6f}; "
          f"NH (2 alpha)^(-1/3) at alpha = {ALPHA_RANGE[1]:g}: {(2 * ALPHA_RANGE[1]) ** (-1 / 3):.6f}")

    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharey=True)
    aa = np.geomspace(10.0, ALPHA_RANGE[1], 50)
    for ax, (label, r) in zip(axes, results.items()):
        r["phase_map"].plot(ax=ax)
        ax.plot(aa, (2 * aa) ** (-1 / 3), ":", color="0.3", lw=1)
        ax.plot(aa, aa ** (1 / 3), ":", color="0.3", lw=1)
        lo, hi = r["locking"]
        if label.startswith("Gent"):
            ax.axhline(lo, color="0.5", ls="--", lw=1, label=r"locking radii ($I_1 - 3 = J_m$)")
            ax.axhline(hi, color="0.5", ls="--", lw=1)
        ax.set_title(f"{label}, Oh = {OH:g}")
        ax.set_ylim(0.06, 15)
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle("Finite extensibility: the string saturates at the locking radius (slender model)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")
    return results


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default=DEFAULT_OUT, metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true", help="5 points per curve, no time-stepped runs")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

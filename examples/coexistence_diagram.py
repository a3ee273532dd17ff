"""Coexisting cylinders (COAS) against alpha for four strain-energy laws.

Reproduces the blue dashed COAS branches of the paper's Fig. 3: the string h1(alpha) and the
cylinder h2(alpha) of ``eq_P``/``eq_T``, from the critical point (alpha_c, h_c) (open circles) up to
alpha = 1e4, with the large-alpha asymptotes h1 = (2 alpha)^(-1/3), h2 = alpha^(1/3) (``la_asmp``,
dotted). Besides neo-Hookean, it draws Gent (Jm = 10, 30, 100) and Mooney-Rivlin (C2/C1 = 0.5):
finite extensibility stops the thread at the locking radius and the cylinder at the radial
locking radius; the I2 term of Mooney-Rivlin lowers alpha_c below sqrt(32).

Run time: about 5 s on a cold kernel cache (one compiled module per law), about 3 s warm
(60 points per law; ``--quick``: 8 points).

Usage:  python examples/coexistence_diagram.py [out.png] [--quick]
Import: ``main(out=None, quick=False) -> dict`` (headline numbers per law).
"""

from __future__ import annotations

import argparse

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
ALPHA_MAX = 1e4
DEFAULT_OUT = "coexistence_diagram.png"

# --------------------------------------------------------------------------- Material
MATERIALS = {
    "neo-Hookean": (ce.NeoHookean(), "k"),
    "Gent Jm=10": (ce.Gent(Jm=10.0), "tab:red"),
    "Gent Jm=30": (ce.Gent(Jm=30.0), "tab:orange"),
    "Gent Jm=100": (ce.Gent(Jm=100.0), "tab:green"),
    "Mooney-Rivlin 0.5": (ce.MooneyRivlin(ratio=0.5), "tab:purple"),
}


def main(out=None, quick=False) -> dict:
    """Compute the COAS branches for every law, plot them, return the numbers.

    Returns
    -------
    dict
        ``{label: {"alpha_c", "h_c", "alpha", "h1", "h2", "pbar", "Tbar", "locking"}}``; the
        arrays start just above alpha_c (alpha_c (1 + 1e-4)) and end at 1e4; ``locking`` is
        the admissible radius interval of the law (``model.admissible_range()``).
    """
    out = DEFAULT_OUT if out is None else out
    n = 8 if quick else 60
    results = {}
    for label, (material, _) in MATERIALS.items():
        # ------------------------------------------------------------------- Model
        cp = ce.critical_point(material)
        alphas = np.geomspace(cp.alpha_c * (1 + 1e-4), ALPHA_MAX, n)
        # ------------------------------------------------------------------- Solve
        cols = {"h1": [], "h2": [], "pbar": [], "Tbar": []}
        for a in alphas:
            co = ce.SlenderModel(material, alpha=a).coexistence()
            for k in cols:
                cols[k].append(getattr(co, k))
        res = {"alpha_c": cp.alpha_c, "h_c": cp.h_c, "alpha": alphas,
               **{k: np.array(v) for k, v in cols.items()},
               "locking": ce.SlenderModel(material, alpha=ALPHA_MAX).admissible_range()}
        results[label] = res
        print(f"{label:18s} alpha_c = {cp.alpha_c:.10g}  h_c = {cp.h_c:.10g}  "
              f"alpha=1e4: h1 = {res['h1'][-1]:.6g}  h2 = {res['h2'][-1]:.6g}")

    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for label, (material, color) in MATERIALS.items():
        r = results[label]
        a = np.concatenate([[r["alpha_c"]], r["alpha"]])
        ax.plot(a, np.concatenate([[r["h_c"]], r["h2"]]), "--", color=color, label=label)
        ax.plot(a, np.concatenate([[r["h_c"]], r["h1"]]), "--", color=color)
        ax.plot([r["alpha_c"]], [r["h_c"]], "o", mfc="white", mec=color, ms=6)
    aa = np.geomspace(10.0, ALPHA_MAX, 50)
    ax.plot(aa, (2 * aa) ** (-1 / 3), ":", color="0.4", lw=1.2, label=r"$(2\alpha)^{-1/3}$, $\alpha^{1/3}$")
    ax.plot(aa, aa ** (1 / 3), ":", color="0.4", lw=1.2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\alpha = \gamma/(\mu h_0)$")
    ax.set_ylabel(r"$\bar h_1$ (string), $\bar h_2$ (cylinder)")
    ax.set_title("COAS coexistence (eq_P, eq_T); circles: critical points")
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
    ap.add_argument("--quick", action="store_true", help="8 points per law instead of 60")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

"""Fig. 4 of the paper: dispersion relation, full axisymmetric theory against the slender law.

Reproduces: growth rate omega(q) of the elastic Rayleigh-Plateau instability for Oh = 1 and
alpha = 7, 10, 50, 1000 (neo-Hookean), from the full linearised 3D problem (Chebyshev collocation
eigenproblem, symbols; checked against the exact Kelvin-Voigt viscous-jet relation) and from the
slender law ``eq:dispersion`` (lines), plus the relative difference between the two (lower panel).
The full and slender fastest modes are printed.

Runs in about 3 s (2 cores).  Usage:  python examples/fig4_dispersion.py [out.png]
"""

import argparse

import numpy as np

import capelastic as ce
from capelastic.models.axisymmetric import AxisymmetricModel
from capelastic.solvers.axisymmetric.exact_dispersion import exact_cutoff, exact_growth_rate, slender_growth_rate


def slender(material, alpha, q, Oh):
    """eq:dispersion via the slender solver (closed form if that solver is not installed)."""
    try:
        return np.asarray(ce.SlenderModel(material, alpha).growth_rate(q, Oh), dtype=float)
    except ImportError:
        return slender_growth_rate(q, alpha, Oh).real


def main(path="fig4_dispersion.png", nq=40):
    # ---------------------------------------------------------------- Parameters
    Oh = 1.0
    alphas = [7.0, 10.0, 50.0, 1000.0]

    # ---------------------------------------------------------------- Material
    material = ce.NeoHookean()

    results = {}
    for alpha in alphas:
        # ------------------------------------------------------------ Model
        full = AxisymmetricModel(material, alpha)

        # ------------------------------------------------------------ Solve
        qm = exact_cutoff(alpha)
        q = np.linspace(qm / nq, qm * (1 - 0.5 / nq), nq)
        w_full = full.growth_rate(q, Oh)
        w_exact = exact_growth_rate(q, alpha, Oh)
        w_sl = slender(material, alpha, q, Oh)
        fm = full.fastest_mode(Oh)
        q_star_sl = np.sqrt(1 - 6 / alpha) / np.sqrt(2 + 3 * np.sqrt(2) * Oh)  # eq:star
        results[alpha] = dict(q=q, full=w_full, exact=w_exact, slender=w_sl, fastest=fm, q_star_slender=q_star_sl,
                              check=float(np.max(np.abs(w_full - w_exact) / np.abs(w_exact))))
        print(f"alpha = {alpha:7g}: full q* = {fm.q:.6f}, omega* = {fm.omega:.6f}, q_m = {fm.q_m:.6f};"
              f" slender q* = {q_star_sl:.6f};  full vs exact relation {results[alpha]['check']:.1e}")

    # ---------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(5.2, 6.4), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    colors = plt.cm.viridis(np.linspace(0, 0.85, len(alphas)))
    for (alpha, r), c, ms in zip(results.items(), colors, (3, 4, 5, 6)):
        ax.plot(r["q"], r["slender"], "-", color=c, lw=1.2)
        ax.plot(r["q"], r["full"], "s", color=c, ms=ms, mfc="none", label=rf"$\alpha = {alpha:g}$")
        rel = np.abs(r["slender"] - r["full"]) / np.abs(r["full"])
        ax2.semilogy(r["q"], rel, "-", color=c)
    ax.set_ylabel(r"$\omega\,(\rho h_0^3/\gamma)^{1/2}$")
    ax.set_title("Oh = 1: full axisymmetric (symbols) vs slender eq:dispersion (lines)", fontsize=9)
    ax.legend(fontsize=8)
    ax.set_ylim(bottom=0)
    ax2.set_xlabel(r"$q h_0$")
    ax2.set_ylabel(r"$|\omega_{slender} - \omega_{full}| / \omega_{full}$")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(f"wrote {path}")
    return results


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default="fig4_dispersion.png", metavar="out.png",
                    help="output figure (default: %(default)s)")
    a = ap.parse_args()
    main(a.out)

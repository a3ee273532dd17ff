"""Full axisymmetric dynamics beyond the symmetric periodic cell: the paper's clamped domain and a
start without mirror symmetry.

Two runs of ``AxisymmetricModel.evolve`` at alpha = 10, Oh = 1 (neo-Hookean):

* ``boundary="paper"``: the domain -L..L with L = 12, symmetric about z = 0 and clamped at z = +-L
  (the paper's ``1Dbasic``: no slip, h = h0), from 5 % of mode 2, on the Legendre-Gauss-Lobatto
  axial basis.  The thread forms against the clamp, which holds h = h0 exactly.
* ``symmetric=False``: one fastest wavelength, the whole period with no symmetry assumed, from a
  random 1 % perturbation with random phases.  The axial momentum is conserved (not imposed) and
  the thread ends at the periodic equilibrium of ``periodic_state`` -- translated: the bead sits
  wherever the random start put it.

The L = 100 domain of the paper's Fig. 1 is out of reach of the dense global basis
(docs/axisymmetric-dynamics.md).

Run time (2 cores, 2026-12-17): about 83 s (the full period to its steady state: 56 s, 115 steps,
final N = 152; r_min and r_max within 6e-7 of ``periodic_state``, the bead at z = 16.1);
``--quick`` (short transients, about 15 s) is what the tests use.

Usage:  python examples/full_dynamics_domains.py [out.png] [--quick]
"""

from __future__ import annotations

import argparse
import math

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
ALPHA, OH = 10.0, 1.0
L_PAPER = 12.0

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out="full_dynamics_domains.png", quick=False):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # ----------------------------------------------------------------------- Model
    model = ce.AxisymmetricModel(material, ALPHA)
    L = 2 * math.pi / model.fastest_mode(OH).q
    # ----------------------------------------------------------------------- Solve
    paper = model.evolve(Oh=OH, length=L_PAPER, boundary="paper", n=8, N=24, amplitude=0.05, mode=2,
                         t_end=10.0 if quick else 100.0, steady_tol=0.0, space_tol=1e-5, snapshot_dt=5.0 if quick else 25.0)
    full_kw = dict(t_end=40.0, steady_tol=0.0, amplitude=0.05) if quick else dict(steady_tol=1e-5, amplitude=0.01)
    full = model.evolve(Oh=OH, length=L, symmetric=False, n=8, N=32, mode=None, seed=1, space_tol=1e-5, rtol=1e-3,
                        snapshot_dt=L, **full_kw)
    eq = None if quick else model.periodic_state(L)
    print(f"paper domain -{L_PAPER:g}..{L_PAPER:g}: {paper.status} at t = {paper.t[-1]:.4g}, grid "
          f"{tuple(paper.stats['final_grid'])}, h at the clamp {paper.h[-1]:.15f}, r_min {paper.final_r_min:.6f}, "
          f"r_max {paper.final_r_max:.6f}, volume drift {np.abs(paper.volume - 2 * L_PAPER).max():.1e}")
    zb = full.z_out[int(np.argmax(full.h))]
    msg = "" if eq is None else (f" (periodic_state: r_min {eq.r_min:.8f}, r_max {eq.r_max:.8f})")
    print(f"full period L = {L:.6f}: {full.status} at t = {full.t[-1]:.4g}, grid {tuple(full.stats['final_grid'])}, "
          f"r_min {full.final_r_min:.8f}, r_max {full.final_r_max:.8f}{msg}, bead at z = {zb:.3f}")
    # ----------------------------------------------------------------------- Plot
    fig, axes = plt.subplots(2, 1, figsize=(8, 5))
    ax = axes[0]
    z = np.concatenate([-paper.z_out[::-1], paper.z_out[1:]])
    for t, h in zip(paper.snapshot_t, paper.snapshot_h):
        hh = np.concatenate([h[::-1], h[1:]])
        ax.plot(z, hh, lw=0.8, label=f"t = {t:.3g}")
        ax.plot(z, -hh, lw=0.8, color=ax.lines[-1].get_color())
    ax.axvline(-L_PAPER, color="k", lw=2)
    ax.axvline(L_PAPER, color="k", lw=2)
    ax.set_title(f"paper domain, clamped at z = +-{L_PAPER:g} (alpha = {ALPHA:g}, Oh = {OH:g})", fontsize=9)
    ax.set_aspect("equal")
    ax.legend(fontsize=6, ncol=3)
    ax = axes[1]
    for t, h in zip(full.snapshot_t, full.snapshot_h):
        ax.plot(full.z_out, h, lw=0.8, label=f"t = {t:.3g}")
    ax.set_title("one period, no symmetry assumed (random start with random phases)", fontsize=9)
    ax.set_xlabel("z / h0")
    ax.set_ylabel("h / h0")
    ax.legend(fontsize=6, ncol=3)
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    plt.close(fig)
    return dict(paper=paper, full=full, eq=eq, L=L)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default="full_dynamics_domains.png", metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true", help="short transients (about 15 s; what the tests use)")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

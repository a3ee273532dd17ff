"""The paper's Fig. 1 with the full axisymmetric dynamics: L = 100, a random start, the stationary pattern.

The paper's set-up (section "Numerical solution"): the domain -L..L with L = 100, symmetric about
z = 0 (``symmetry``) and clamped at z = +-L (``1Dbasic``: no slip, h = h0), Oh = 1, from a small
random perturbation of the cylinder to its stationary pattern, for alpha = 10, 50, 100 and 500.
Here ``AxisymmetricModel.evolve(boundary="paper", basis="elements")``: degree-8 spectral elements
along the axis (sparse matrices, graded at the clamp, halved locally wherever the thread needs it),
8 radial nodes, a 1 % random start (seed 1, mirror-symmetric about z = 0 like the paper's domain).

Plotted like the paper: the profiles mirrored about the axis (z from -L to L), stacked by alpha;
and the phase map of the slender model (Fig. 3) with the final thread radii and bead radii of these
runs as green squares ("full dynamics"; open: a run that did not reach its end).

"Stationary": the runs stop at t = 500 (or earlier if the largest generalised velocity and
acceleration fall below 1e-6).  On L = 100 the pattern forms by t ~ 100-150 (alpha = 50: the
kinetic energy peaks at t ~ 85); after that the beads drift slowly along the thread (measured at
alpha = 50: 0.02-0.04 h0/tau, a bead moved 10 h0 between t = 200 and 850 while the thread radius
changed by 2e-4 and the largest bead by 1 %).  A bead that moves is a front between the thread and
the bead states travelling through the material; the paper's "steady patterns" do not resolve
that drift, and following it to rest would take thousands of time units more.

Each run writes ``fig1_paper_domain_alpha<a>.h5`` next to the PNG (parameters, versions, units,
snapshots every 25 time units, checkpoints): a run stopped by ``--wall-time`` (or killed) resumes
from its file on the next call, and a finished file is read back instead of recomputed.  A run
whose step fails is recorded in its file (status "failed", its last accepted state) and drawn as
not finished; the other alphas go on.

Run time (2 cores, 2026-12-18): see docs/examples.md (alpha = 50: the issue's 10-minute goal).
``--quick`` (L = 20, alpha = 10, to t = 100) is what the tests use.

Usage:  python examples/fig1_paper_domain.py [out.png] [--quick] [--alpha A] [--wall-time S]
Import: ``main(out=None, quick=False, alphas=None, wall_time=None) -> dict``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
OH = 1.0
L_PAPER, L_QUICK = 100.0, 20.0
ALPHAS = (10.0, 50.0, 100.0, 500.0)
# newton_tol=1e-3, the former default of evolve (now 3e-2): the runs of the documented table and
# figure.  Rerun with 3e-2 (2026-12-18): alpha = 10, 50 and 100 end at the same radii to 5 digits,
# 1-30 % faster; alpha = 500 stops with a ConvergenceError at its coalescence (t = 340) instead of
# reaching t = 379 (docs/examples.md).
RUN = dict(n=8, N=400, amplitude=0.01, mode=None, seed=1, space_tol=1e-5, rtol=1e-3, t_end=500.0, steady_tol=1e-6,
           N_max=16384, snapshot_dt=25.0, checkpoint_every=20, newton_tol=1e-3)
QUICK = dict(n=8, N=32, amplitude=0.05, mode=None, seed=1, space_tol=1e-5, rtol=1e-3, t_end=100.0, steady_tol=0.0,
             snapshot_dt=10.0)
DEFAULT_OUT = "fig1_paper_domain.png"

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def run_alpha(alpha, path: Path, quick=False, wall_time=None):
    """One run of the paper's set-up at ``alpha``: read back if its file is finished (or failed),
    resumed if it was stopped, computed otherwise.

    A run whose step fails (a ``ConvergenceError``: alpha = 500 with the default Newton tolerance
    stops at its coalescence) is not the end of the figure: evolve records it in its file (status
    "failed", the last accepted state) and it is read back from there, drawn as not finished.  A
    failed file is not resumed (the same settings fail the same way); delete it to recompute."""
    # ----------------------------------------------------------------------- Model
    model = ce.AxisymmetricModel(material, alpha)
    kw = dict(Oh=OH, length=L_QUICK if quick else L_PAPER, boundary="paper", basis="elements",
              **(QUICK if quick else RUN))
    # ----------------------------------------------------------------------- Solve
    restart = None
    if path.exists():
        try:
            done = ce.read_result(path)
        except ce.CheckpointError:  # an interrupted run (killed): resume it
            done = None
        if done is not None and done.status in ("steady", "t_end", "failed"):
            return done
        restart = path
    try:
        return model.evolve(output=path, restart=restart, wall_time=wall_time, **kw)
    except ce.ConvergenceError as exc:
        print(f"alpha = {alpha:g}: the run failed ({exc}); its last accepted state is read from {path}")
        return ce.read_result(path)


def main(out=None, quick=False, alphas=None, wall_time=None) -> dict:
    """Run (or read back) the paper's Fig. 1 set-up for ``alphas`` and plot it; returns
    ``{alpha: AxisymmetricEvolution}`` and the phase map."""
    out = Path(DEFAULT_OUT if out is None else out)
    alphas = (10.0,) if quick else tuple(ALPHAS if alphas is None else alphas)
    runs = {}
    for a in alphas:
        path = out.with_name(f"{out.stem}_alpha{a:g}.h5")
        r = run_alpha(a, path, quick=quick, wall_time=wall_time)
        runs[a] = r
        st = r.stats or {}
        print(f"alpha = {a:g}: {r.status} at t = {r.t[-1]:.5g}, thread r_min = {r.final_r_min:.5f}, "
              f"bead r_max = {r.final_r_max:.5f}; grid {tuple(st.get('final_grid', ()))}, {st.get('unknowns')} "
              f"unknowns, {st.get('accepted')} steps, {len(r.remaps)} refinements, error estimate "
              f"{r.error_estimate:.1e} (tolerance {r.tolerance:.0e}), |J - 1| between the collocation points "
              f"{format(st['J_defect']['max'], '.1e') if 'J_defect' in st else 'not recorded'}, volume drift "
              f"{np.abs(r.volume - 2 * r.params['length']).max():.1e}; {path}")
    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from capelastic.studies.phase_map import phase_map

    fig = plt.figure(figsize=(12, 1.5 * len(alphas) + 3.5))
    gs = fig.add_gridspec(len(alphas) + 2, 1)
    for i, a in enumerate(alphas):
        ax = fig.add_subplot(gs[i, 0])
        r = runs[a]
        z = np.concatenate([-r.z_out[::-1], r.z_out[1:]])  # the domain -L..L, mirrored about z = 0
        h = np.concatenate([r.h[::-1], r.h[1:]])
        ax.fill_between(z, -h, h, color="tab:green", alpha=0.35, lw=0)
        ax.plot(z, h, "k-", z, -h, "k-", lw=0.7)
        ax.set_aspect("equal")
        ax.set_xlim(z[0], z[-1])
        # inside the axes: a y label would sit on the tick labels of these flat panels
        late = "" if r.status in ("steady", "t_end") else f" ({r.status})"
        ax.text(0.005, 0.97, f"alpha = {a:g}, t = {r.t[-1]:.4g}{late}", transform=ax.transAxes, fontsize=8,
                va="bottom", ha="left")
        ax.set_yticks([])
    fig.axes[-1].set_xlabel("z / h0")
    pm = phase_map(material, Oh=OH, alpha_range=(None, 1000.0), n_alpha=8 if quick else 24, dynamics_alpha=(),
                   n_jobs=1)
    ax = fig.add_subplot(gs[len(alphas):, 0])
    pm.plot(ax=ax)
    # a run that did not reach its end (alpha = 500: the step size collapsed at t = 379, or with
    # the default Newton tolerance a failed step at t = 340; docs/examples.md) is drawn open: its
    # radii are not those of a stationary, resolved pattern
    done = [a for a in runs if runs[a].status in ("steady", "t_end")]
    late = [a for a in runs if a not in done]
    L_run = runs[next(iter(runs))].params["length"]
    for group, style, label in ((done, dict(mfc="tab:green"), f"full dynamics, L = {L_run:g}"),
                                (late, dict(mfc="none"), "full dynamics, not finished")):
        if group:
            ax.plot(group + group, [runs[a].final_r_min for a in group] + [runs[a].final_r_max for a in group], "s",
                    mec="k", ms=7, label=label, **style)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    amp = (QUICK if quick else RUN)["amplitude"]
    fig.suptitle(f"full axisymmetric dynamics on the paper's domain (Oh = {OH:g}, random {100 * amp:g} % start)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)
    print(f"wrote {out}")
    return {"runs": runs, "phase_map": pm}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default=DEFAULT_OUT, metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true", help="L = 20, alpha = 10 only, a 5 %% start (what the tests use)")
    ap.add_argument("--alpha", type=float, metavar="A",
                    help="run this alpha only (default: 10, 50, 100 and 500; ignored with --quick)")
    ap.add_argument("--wall-time", type=float, metavar="S",
                    help="stop each run after S seconds; the next call resumes it from its file")
    a = ap.parse_args()
    main(a.out, quick=a.quick, alphas=None if a.alpha is None else [a.alpha], wall_time=a.wall_time)

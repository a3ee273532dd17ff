"""Phase map of the elastic Rayleigh-Plateau instability: the paper's Fig. 3 (slender model).

Reproduces Fig. 3 of Pandey et al. for a neo-Hookean thread at Oh = 1, computed with
:func:`capelastic.studies.phase_map.phase_map` and drawn with ``PhaseMap.plot()``:

* blue dashed: COAS string h1 and cylinder h2 (``eq_P``, ``eq_T``), open circle at the critical
  point alpha_c = sqrt(32), h_c = 2^(-1/6);
* grey: the BOAS region (solitary beads with sphericity > 0.6);
* orange: the dynamically selected string h_min and bead h_max (period 2 pi/q*, the cylinder's
  volume), orange circles at the onset alpha = 6 (the COAS pair there);
* black dashed: the large-alpha bead radius ``bead_asymp``;
* green squares: final states of slender time-stepped runs at alpha = 10, 50, 200 (the paper's
  squares are 3-D runs; these are the slender model's own);
* with ``--full``: black open squares, the full axisymmetric selected states (no slender
  approximation: ``AxisymmetricModel.selected_state(Oh)``, the period the full model's own fastest
  wavelength) at alpha = 10, 20, 50, 100, their r_min and r_max (about 12 s more);
* with ``--full-dynamics``: filled black squares, final states of the *full axisymmetric dynamics*
  (``AxisymmetricModel.evolve``: one fastest wavelength, a periodic cell from a 1 % mode-1
  perturbation, Oh = 1) at alpha = 10, 50, 100 and 500 -- the paper's green squares come from such
  3-D runs, but on L = 100 from random perturbations, which the full model does not run (about
  5 min more, 4 of them for alpha = 500).

Run time: about 8 s with the kernel cache warm (40 points per curve plus three time-stepped
runs), about 40 s on a cold cache (the profile, selection and time-stepping modules compile).
``--quick``: 8 points per curve, no time-stepped runs, under 2 s warm.

Usage:  python examples/fig3_phase_map.py [out.png] [--quick] [--full] [--full-dynamics]
Import: ``main(out=None, quick=False, full=False, full_dynamics=False) -> dict``.
"""

from __future__ import annotations

import argparse

import numpy as np

import capelastic as ce
from capelastic.studies.phase_map import phase_map

# --------------------------------------------------------------------------- Parameters
OH = 1.0
ALPHA_RANGE = (None, 1000.0)  # None: start at the critical point
N_ALPHA, QUICK_N_ALPHA = 40, 8
DYNAMICS_ALPHA = (10.0, 50.0, 200.0)
FULL_ALPHA = (10.0, 20.0, 50.0, 100.0)
FULL_TOL = 1e-8
FULL_DYNAMICS_ALPHA = (10.0, 50.0, 100.0, 500.0)
DEFAULT_OUT = "fig3_phase_map.png"

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out=None, quick=False, full=False, full_dynamics=False) -> dict:
    """Compute and plot the phase map; return its headline numbers.

    Returns
    -------
    dict
        ``alpha_c``, ``h_c``, ``onset`` (alpha), ``onset_pair`` (COAS h1, h2 at the onset),
        ``bead_asymptote``, ``Oh``, the curves ``coas_alpha/coas_h1/coas_h2``,
        ``sel_alpha/sel_h_min/sel_h_max/sel_wavelength``, ``boas_alpha/boas_R_lo/boas_R_hi``,
        ``dyn_alpha/dyn_h_min/dyn_h_max``, ``phase_map`` (the :class:`PhaseMap`) and, with
        ``full``, ``full_alpha/full_r_min/full_r_max`` (the full axisymmetric selected states).
    """
    out = DEFAULT_OUT if out is None else out
    # ----------------------------------------------------------------------- Model / Solve
    # phase_map builds one SlenderModel per alpha; the selected states go through the sweep API
    pm = phase_map(material, Oh=OH, alpha_range=ALPHA_RANGE, n_alpha=QUICK_N_ALPHA if quick else N_ALPHA,
                   dynamics_alpha=() if quick else DYNAMICS_ALPHA, n_jobs=1)
    cp = pm.critical_point
    print(f"critical point: alpha_c = {cp.alpha_c:.10g} (sqrt(32) = {np.sqrt(32):.10g}), h_c = {cp.h_c:.10g}")
    print(f"onset alpha = {pm.onset:.10g}: COAS pair h1 = {pm.onset_pair[0]:.6f}, h2 = {pm.onset_pair[1]:.6f}")
    print(f"selected at alpha = {pm.sel_alpha[-1]:g}: h_min = {pm.sel_h_min[-1]:.6f}, h_max = {pm.sel_h_max[-1]:.6f}, "
          f"wavelength = {pm.sel_wavelength[-1]:.6f}; bead asymptote = {pm.bead_asymptote:.6f}")
    for a, lo, hi in zip(pm.dyn_alpha, pm.dyn_h_min, pm.dyn_h_max):
        print(f"time-stepped alpha = {a:g}: string {lo:.4f}, bead {hi:.4f}")
    print(f"phase map computed in {pm.seconds:.1f} s")
    full_states = []
    if full:
        # ------------------------------------------------------------------- Full model
        for a in FULL_ALPHA:
            f = ce.AxisymmetricModel(material, alpha=a).selected_state(Oh=OH, tol=FULL_TOL)
            full_states.append(f)
            print(f"full axisymmetric alpha = {a:g}: r_min {f.r_min:.6f}, r_max {f.r_max:.6f} "
                  f"(wavelength {f.wavelength:.4f}, error estimate {f.error_estimate:.0e}, {f.time:.1f} s)")
    full_runs = []
    if full_dynamics:
        # ------------------------------------------------------------------- Full dynamics
        import math

        for a in FULL_DYNAMICS_ALPHA:
            m = ce.AxisymmetricModel(material, alpha=a)
            run = m.evolve(Oh=OH, length=2 * math.pi / m.fastest_mode(OH).q, n=8, N=32, amplitude=0.01, mode=1,
                           space_tol=1e-5, rtol=1e-3)
            full_runs.append((a, run))
            print(f"full dynamics alpha = {a:g}: {run.status} at t = {run.t[-1]:.4g}, r_min {run.final_r_min:.6f}, "
                  f"r_max {run.final_r_max:.6f} ({run.stats['wall_s']:.1f} s)")

    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = pm.plot()
    if full_states:
        fa = [f.alpha for f in full_states]
        ax.plot(fa + fa, [f.r_min for f in full_states] + [f.r_max for f in full_states], "ks", mfc="none", ms=7,
                label="full axisymmetric, selected")
    if full_runs:
        fa = [a for a, _ in full_runs]
        ax.plot(fa + fa, [r.final_r_min for _, r in full_runs] + [r.final_r_max for _, r in full_runs], "ks", ms=5,
                label="full axisymmetric, time-stepped")
    ax.set_title(f"Phase map, neo-Hookean, Oh = {OH:g} (slender model"
                 + ("; squares: full axisymmetric)" if (full or full_runs) else ")"))
    fig.set_size_inches(8.6, 4.8)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))  # keep the curves clear
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")
    names = ("coas_alpha", "coas_h1", "coas_h2", "sel_alpha", "sel_h_min", "sel_h_max", "sel_wavelength",
             "boas_alpha", "boas_R_lo", "boas_R_hi", "dyn_alpha", "dyn_h_min", "dyn_h_max")
    return {"alpha_c": cp.alpha_c, "h_c": cp.h_c, "onset": pm.onset, "onset_pair": tuple(pm.onset_pair),
            "bead_asymptote": pm.bead_asymptote, "Oh": pm.Oh, **{k: np.asarray(getattr(pm, k)) for k in names},
            "phase_map": pm, **({"full_alpha": np.array([f.alpha for f in full_states]),
                                 "full_r_min": np.array([f.r_min for f in full_states]),
                                 "full_r_max": np.array([f.r_max for f in full_states])} if full else {}),
            **({"full_dynamics": {a: r for a, r in full_runs}} if full_runs else {})}


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default=DEFAULT_OUT, metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true", help="8 points per curve, no time-stepped runs")
    ap.add_argument("--full", action="store_true",
                    help="add the full axisymmetric selected states at alpha = 10, 20, 50, 100 (about 12 s more)")
    ap.add_argument("--full-dynamics", action="store_true",
                    help="add final states of the full axisymmetric dynamics at alpha = 10, 50, 100, 500 "
                         "(about 5 min more)")
    a = ap.parse_args()
    main(a.out, quick=a.quick, full=a.full, full_dynamics=a.full_dynamics)

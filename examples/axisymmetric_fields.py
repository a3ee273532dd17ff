"""Inside a bead: the pressure and the axial stretch of a full axisymmetric equilibrium.

What the slender model cannot show: the 2D fields of the selected state of a neo-Hookean thread
at alpha = 50, Oh = 1 (``AxisymmetricModel(NeoHookean(), 50).selected_state(1.0)``), drawn on the
deformed mesh over one period centred on the bead:

* top: the pressure p (units gamma/h0, i.e. p/alpha in units of mu), high in the thread
  (about the capillary pressure 1/h_min) and low in the bead;
* bottom: the axial stretch z_Z (log scale), about 1/h_min^2 = 18 in the thread and below 1 in
  the bead, with the material lines R = const and Z = const of the reference cylinder.

It prints the pressure on the axis at the bead and neck planes, the largest stretch and the
largest |J - 1| on the plotting grid (the incompressibility constraint holds exactly at the
Gauss points of the discretisation; between them |J - 1| is the discretisation error).

Run time: about 3 s warm (the state about 1.5 s).  ``--quick``: alpha = 20, a coarser plot grid.

Usage:  python examples/axisymmetric_fields.py [out.png] [--quick]
Import: ``main(out=None, quick=False) -> dict``.
"""

from __future__ import annotations

import argparse

import numpy as np

import capelastic as ce

# --------------------------------------------------------------------------- Parameters
ALPHA, QUICK_ALPHA = 50.0, 20.0
OH = 1.0
GRID, QUICK_GRID = (33, 241), (17, 121)  # plotting points in R and along the half cell
DEFAULT_OUT = "axisymmetric_fields.png"

# --------------------------------------------------------------------------- Material
material = ce.NeoHookean()


def main(out=None, quick=False) -> dict:
    """Compute the state, plot its fields, return ``{"state", "fields", "p_axis_bead", "p_axis_neck",
    "max_stretch", "max_J_error"}``."""
    out = DEFAULT_OUT if out is None else out
    alpha = QUICK_ALPHA if quick else ALPHA
    # ----------------------------------------------------------------------- Model / Solve
    model = ce.AxisymmetricModel(material, alpha=alpha)
    s = model.selected_state(Oh=OH)
    nr, nz = QUICK_GRID if quick else GRID
    f = s.fields(nr, nz)
    res = {"state": s, "fields": f, "p_axis_bead": s.p_axis_bead, "p_axis_neck": s.p_axis_neck,
           "max_stretch": float(f["stretch_z"].max()), "max_J_error": float(np.max(np.abs(f["J"] - 1)))}
    print(f"alpha = {alpha:g}, period = {s.wavelength:.8f}: r_min = {s.r_min:.10f}, r_max = {s.r_max:.10f} "
          f"(error estimate {s.error_estimate:.1e}, grid {s.n}x{s.N})")
    print(f"pressure on the axis: bead {s.p_axis_bead:.6f}, neck {s.p_axis_neck:.6f} (units mu); "
          f"largest axial stretch {res['max_stretch']:.4f} (1/r_min^2 = {1 / s.r_min**2:.4f}); "
          f"max |J - 1| on the plot grid {res['max_J_error']:.1e}")

    # ----------------------------------------------------------------------- Plot
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    def mirrored(a, sign_z=False):
        # the half cell 0 <= z <= L/2 and its mirror image: one period centred on the bead
        b = a[:, ::-1][:, :-1]
        return np.concatenate([-b if sign_z else b, a], axis=1)

    z, r = mirrored(f["z"], True), mirrored(f["r"])
    fig, axes = plt.subplots(2, 1, figsize=(9, 4.8), sharex=True)
    for ax, key, label, norm in ((axes[0], "p", r"pressure $p$ [$\gamma/h_0$]", None),
                                 (axes[1], "stretch_z", r"axial stretch $z_Z$", LogNorm())):
        v = mirrored(f[key] / alpha if key == "p" else f[key])
        for sgn in (1, -1):
            pc = ax.pcolormesh(z, sgn * r, v, shading="gouraud", cmap="viridis", norm=norm)
        fig.colorbar(pc, ax=ax, label=label, pad=0.01)
        ax.set_aspect("equal")
        ax.set_ylabel(r"$r/h_0$")
    # material lines of the reference cylinder on the stretch panel
    for i in range(0, nr, max(1, nr // 8)):
        axes[1].plot(z[i], r[i], "w-", lw=0.3)
        axes[1].plot(z[i], -r[i], "w-", lw=0.3)
    for j in range(0, z.shape[1], max(1, z.shape[1] // 24)):
        axes[1].plot(z[:, j], r[:, j], "w-", lw=0.3)
        axes[1].plot(z[:, j], -r[:, j], "w-", lw=0.3)
    axes[1].set_xlabel(r"$z/h_0$")
    fig.suptitle(fr"Full axisymmetric selected state, neo-Hookean, $\alpha$ = {alpha:g}, Oh = {OH:g}")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)
    print(f"wrote {out}")
    return res


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", nargs="?", default=DEFAULT_OUT, metavar="out.png",
                    help="output figure (default: %(default)s)")
    ap.add_argument("--quick", action="store_true", help="alpha = 20 and a coarser plot grid")
    a = ap.parse_args()
    main(a.out, quick=a.quick)

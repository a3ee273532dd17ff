"""capelastic dispersion --alpha 10 --Oh 1 [--model slender|axisymmetric] [--q ...] [--json] [--plot out.png].

Growth rate omega(q) of the capillary branch: the full axisymmetric linear problem (Chebyshev
collocation eigenproblem, default) or the slender law (``eq:dispersion`` generalised).  With
``--exact`` the closed-form viscous-jet relation with the Kelvin-Voigt substitution is printed
beside the collocation values (axisymmetric model only).
"""

NAME = "dispersion"
HELP = "growth rate omega(q) of the linear instability (full axisymmetric or slender model)"


def add_arguments(p):
    from .. import add_material_arguments

    p.add_argument("--alpha", type=float, required=True, help="elastocapillary number alpha = gamma/(mu h0) (inf: liquid)")
    p.add_argument("--Oh", type=float, required=True, help="Ohnesorge number, Oh >= 0")
    p.add_argument("--model", choices=["axisymmetric", "slender"], default="axisymmetric")
    p.add_argument("--q", type=float, nargs="+", default=None,
                   help="wavenumbers (default: 60 points on (0, 1.2))")
    p.add_argument("-n", "--points", type=int, default=None, help="Chebyshev points across the radius (default: automatic)")
    p.add_argument("--exact", action="store_true", help="also the closed-form exact relation (axisymmetric)")
    add_material_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", default=None, metavar="PNG", help="write a plot of omega(q)")


def _slender_rates(material, alpha, Oh, q):
    import math

    import numpy as np

    try:
        from ...models import SlenderModel

        return np.asarray(SlenderModel(material, alpha).growth_rate(q, Oh), dtype=float)
    except ImportError:  # pragma: no cover - slender solver not installed: the paper's closed form
        from ...solvers.axisymmetric.exact_dispersion import slender_growth_rate

        if not math.isfinite(alpha):
            raise
        return slender_growth_rate(q, alpha, Oh).real


def run(args):
    import math
    import time

    import numpy as np

    from .. import emit, material_from_args
    from ...models.axisymmetric import check_alpha_axisym, check_Oh, check_q

    alpha = check_alpha_axisym(args.alpha)
    Oh = check_Oh(args.Oh)
    q = check_q(np.linspace(0.02, 1.2, 60) if args.q is None else np.asarray(args.q, dtype=float))
    material = material_from_args(args)
    t0 = time.perf_counter()
    out = {"model": args.model, "alpha": alpha if math.isfinite(alpha) else "inf", "Oh": Oh,
           "material": material.to_dict(), "q": q.tolist()}
    if args.model == "slender":
        if not math.isfinite(alpha):
            raise ValueError("alpha=inf is outside the admissible range 0 < alpha < inf of the slender model")
        w = _slender_rates(material, alpha, Oh, q)
        out["omega"] = w.tolist()
    else:
        from ...models.axisymmetric import AxisymmetricModel
        from ...solvers.axisymmetric.stability import default_n

        m = AxisymmetricModel(material, alpha)
        n = args.points if args.points is not None else default_n(m, q, Oh)
        wc = m.growth_rate(q, Oh, n=n, return_complex=True)
        w = wc.real
        out["n"] = int(n)
        out["omega"] = w.tolist()
        out["omega_imag"] = wc.imag.tolist()
        if args.exact:
            from ...solvers.axisymmetric.exact_dispersion import exact_growth_rate

            we = exact_growth_rate(q, alpha, Oh, guess=wc, return_complex=True)
            out["omega_exact"] = we.real.tolist()
            out["omega_exact_imag"] = we.imag.tolist()
    out["wall_s"] = time.perf_counter() - t0
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5, 3.5))
        ax.plot(q, w, "-", label=f"{args.model}")
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("q h0")
        ax.set_ylabel("omega (rho h0^3/gamma)^(1/2)")
        ax.set_title(f"alpha = {args.alpha:g}, Oh = {Oh:g}")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        plt.close(fig)
        out["plot"] = args.plot
    lines = [f"# {args.model} model, alpha = {args.alpha:g}, Oh = {Oh:g}, {material!r}"]
    if "n" in out:
        lines[0] += f", n = {out['n']} Chebyshev points"
    head = "#        q            omega" + ("      omega_exact" if "omega_exact" in out else "")
    lines.append(head)
    for i, qi in enumerate(q):
        row = f"{qi:10.6f} {out['omega'][i]: .10e}"
        if "omega_exact" in out:
            row += f" {out['omega_exact'][i]: .10e}"
        lines.append(row)
    emit(args, out, "\n".join(lines))
    return 0

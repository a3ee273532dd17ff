"""capelastic equilibrium --alpha A [--model slender|axisymmetric] [--period L | --Oh OH] -o state.h5 [--plot state.png]"""

NAME = "equilibrium"
HELP = ("periodic equilibrium of a given period, or the dynamically selected one (--Oh), of the slender "
        "or the full axisymmetric model")


def add_arguments(p):
    from .. import add_material_arguments

    p.add_argument("--alpha", type=float, required=True, help="elastocapillary number gamma/(mu h0)")
    p.add_argument("--model", choices=("slender", "axisymmetric"), default="slender",
                   help="slender (1D, default) or axisymmetric (the full 2D problem)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--period", type=float, help="period L of the state (units h0)")
    g.add_argument("--Oh", type=float, help="Ohnesorge number: the state at the model's fastest wavelength "
                   "(default: --Oh 1)")
    add_material_arguments(p)
    p.add_argument("--n", type=int, default=None, help="axisymmetric: radial nodes (default 12)")
    p.add_argument("--N", type=int, default=None, help="axisymmetric: axial nodes (default: chosen from the profile)")
    p.add_argument("--tol", type=float, default=None,
                   help="required error estimate (default 1e-10 slender, 1e-9 axisymmetric)")
    p.add_argument("-o", "--output", default="state.h5", help="HDF5 output (default state.h5)")
    p.add_argument("--plot", help="also write a PNG of the profile")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    from .. import emit, material_from_args
    from ...models import AxisymmetricModel, SlenderModel

    mat = material_from_args(args)
    kw = {}
    if args.tol is not None:
        kw["tol"] = args.tol
    if args.model == "axisymmetric":
        m = AxisymmetricModel(mat, alpha=args.alpha)
        if args.n is not None:
            kw["n"] = args.n
        if args.N is not None:
            kw["N"] = args.N
    else:
        if args.n is not None or args.N is not None:
            raise ValueError("--n and --N are grid sizes of --model axisymmetric")
        m = SlenderModel(mat, alpha=args.alpha)
    if args.period is not None:
        st = m.periodic_state(args.period, **kw)
    else:
        st = m.selected_state(1.0 if args.Oh is None else args.Oh, **kw)
    st.to_hdf5(args.output, overwrite=True)  # checked up front (--overwrite)
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        if args.model == "axisymmetric":
            fig, ax = st.plot()
        else:
            fig, ax = st.profile.plot()
        ax.set_title(f"{args.model}, alpha = {m.alpha:g}, period = {st.wavelength:.6g}")
        fig.savefig(args.plot, dpi=150, bbox_inches="tight")
    out = {"model": args.model, **st.to_dict(), "output": args.output}
    keys = ("r_min", "r_max", "Tbar", "Kbar", "error_estimate") if args.model == "axisymmetric" else \
        ("h_min", "h_max", "Tbar", "pbar", "error_estimate")
    text = f"{args.model} periodic state, alpha = {m.alpha:g}, period = {st.wavelength:.12g}\n" + \
        "\n".join(f"{k} = {out[k]!r}" for k in keys) + f"\nwritten to {args.output}"
    emit(args, out, text)
    return 0

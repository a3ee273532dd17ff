"""capelastic profile --alpha A (--front | --bead PBAR | --pbar P --Tbar T) -o out.h5 [--plot out.png]"""

NAME = "profile"
HELP = "equilibrium profile: the COAS front, a solitary bead, or the periodic state of (pbar, Tbar)"


def add_arguments(p):
    from .. import add_material_arguments

    p.add_argument("--alpha", type=float, required=True, help="elastocapillary number gamma/(mu h0)")
    add_material_arguments(p)
    g = p.add_mutually_exclusive_group()
    g.add_argument("--front", action="store_true", help="the COAS front h1 -> h2 (default)")
    g.add_argument("--bead", type=float, metavar="PBAR", help="solitary bead at this pressure")
    p.add_argument("--pbar", type=float, help="pressure of a periodic profile (with --Tbar)")
    p.add_argument("--Tbar", type=float, help="tension of a periodic profile (with --pbar)")
    p.add_argument("-o", "--output", default="profile.h5", help="HDF5 output (default profile.h5)")
    p.add_argument("--plot", help="also write a PNG plot of the profile")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    from .. import emit, material_from_args
    from ...models import SlenderModel

    m = SlenderModel(material_from_args(args), alpha=args.alpha)
    if (args.pbar is None) != (args.Tbar is None):
        raise ValueError("--pbar and --Tbar go together (the constants of a periodic profile)")
    if args.pbar is not None:
        if args.front or args.bead is not None:
            raise ValueError("--pbar/--Tbar exclude --front and --bead")
        prof = m.profile(args.pbar, args.Tbar)
    elif args.bead is not None:
        prof = m.bead(args.bead)
    else:
        prof = m.coexistence_profile()
    prof.to_hdf5(args.output, overwrite=True)  # checked up front (--overwrite)
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        fig, ax = prof.plot()
        ax.set_title(f"{prof.kind}, alpha = {m.alpha:g}")
        fig.savefig(args.plot, dpi=150, bbox_inches="tight")
    out = prof.summary()
    out["output"] = args.output
    emit(args, out, "\n".join(f"{k} = {v}" for k, v in out.items()))
    return 0

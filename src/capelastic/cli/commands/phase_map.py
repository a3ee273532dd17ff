"""capelastic phase-map [-o phase.h5] [--plot phase.png] [--material ...] [--Oh 1] [--alpha-range 5 1000]"""

NAME = "phase-map"
HELP = "the phase map of the paper's Fig. 3 (COAS, BOAS region, selected states) to PNG + HDF5"


def add_arguments(p):
    from .. import add_material_arguments

    add_material_arguments(p)
    p.add_argument("--Oh", type=float, default=1.0, help="Ohnesorge number of the selection (default 1)")
    p.add_argument("--alpha-range", type=float, nargs=2, metavar=("LO", "HI"), default=None,
                   help="alpha range (default: from the critical point to 1000)")
    p.add_argument("--n-alpha", type=int, default=40, help="points per curve (default 40)")
    p.add_argument("--prestretch", type=float, default=1.0, help="axial pre-stretch of the base state")
    p.add_argument("--dynamics-alpha", type=float, nargs="*", default=[10.0, 50.0, 200.0],
                   help="alphas of the time-stepped markers (none: --dynamics-alpha with no value)")
    p.add_argument("-j", "--jobs", type=int, default=1, help="parallel workers of the sweep")
    p.add_argument("--backend", default="loky", choices=["loky", "threading", "dask"])
    p.add_argument("-o", "--output", default="phase_map.h5", help="HDF5 file of every curve (default phase_map.h5)")
    p.add_argument("--plot", default="phase_map.png", help="PNG of the map (default phase_map.png)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    import matplotlib

    matplotlib.use("Agg")
    from .. import emit, material_from_args
    from ...studies.phase_map import phase_map

    mat = material_from_args(args)
    rng = (None, 1000.0) if args.alpha_range is None else tuple(args.alpha_range)
    pm = phase_map(mat, Oh=args.Oh, alpha_range=rng, n_alpha=args.n_alpha, prestretch=args.prestretch,
                   dynamics_alpha=args.dynamics_alpha, n_jobs=args.jobs, backend=args.backend,
                   progress=None if not args.json else False)
    pm.to_hdf5(args.output, overwrite=True)  # checked up front (--overwrite)
    fig, ax = pm.plot()
    fig.savefig(args.plot, dpi=150, bbox_inches="tight")
    out = {"output": args.output, "plot": args.plot, "alpha_c": pm.critical_point.alpha_c,
           "h_c": pm.critical_point.h_c, "onset": pm.onset, "bead_asymptote": pm.bead_asymptote,
           "n_selected": int(len(pm.sel_alpha)), "seconds": pm.seconds, "material": mat.to_dict()}
    emit(args, out, "\n".join(f"{k}: {v}" for k, v in out.items()))
    return 0

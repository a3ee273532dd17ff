"""capelastic sweep <study> --alpha ... [--material gent --Jm ...] [-j N] [--backend dask] -o sweep.h5.

Every option given with several values spans one axis of a Cartesian grid; the study is run at
every point (see :mod:`capelastic.sweeps` and docs/sweeps.md).  With ``-o`` the sweep is written
point by point and a rerun of the same command resumes it.
"""

NAME = "sweep"
RESUMES_OUTPUT = True  # the output is the resume file: rerun to continue a sweep
HELP = "run a study over a grid of parameters (joblib or dask), resumable HDF5 output"

# Grid options: name on the command line -> study keyword, type (the law's parameters come from
# --param NAME=V1,V2,... and the --Jm/--ratio shorthands).
_AXES = {"alpha": float, "Oh": float, "prestretch": float}


def add_arguments(p):
    from ...studies.sweeps import STUDIES

    p.add_argument("study", choices=sorted(STUDIES), help="what to compute at each point")
    p.add_argument("--alpha", type=float, nargs="+", help="elastocapillary numbers alpha = gamma/(mu h0)")
    from .. import add_material_arguments

    add_material_arguments(p, sweep=True)
    p.add_argument("--Oh", type=float, nargs="+", help="Ohnesorge numbers (dynamic studies)")
    p.add_argument("--prestretch", type=float, nargs="+", help="axial pre-stretches (dynamic studies)")
    p.add_argument("-j", "--jobs", type=int, default=None,
                   help="parallel workers (default 1; with --backend dask all workers of the cluster)")
    p.add_argument("--backend", choices=["loky", "threading", "dask"], default="loky")
    p.add_argument("--scheduler", default=None,
                   help="dask scheduler address (tcp://host:8786); default: a local cluster of -j workers")
    p.add_argument("-o", "--output", default=None, help="HDF5 file, written point by point; rerun to resume")
    p.add_argument("--errors", choices=["raise", "record"], default="record",
                   help="a failing point (e.g. no coexistence below alpha_c) is recorded (default) or aborts")
    p.add_argument("--progress", action="store_true", default=None, help="force the progress bar")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def _grid(args, func):
    import inspect

    accepted = set(inspect.signature(func).parameters)
    grid = {}
    for name in _AXES:
        vals = getattr(args, name)
        if vals is None:
            continue
        if name not in accepted:
            raise ValueError(f"--{name} does not apply to study {args.study!r} (its parameters: {sorted(accepted)})")
        grid[name] = vals
    if "material" in accepted:
        from .. import material_parameters

        grid = {"material": [args.material], **grid, **material_parameters(args, sweep=True)}
    return grid


def run(args):
    import contextlib

    import numpy as np

    from .. import emit
    from ...studies.sweeps import STUDIES, sweep

    func = STUDIES[args.study]
    grid = _grid(args, func)
    with contextlib.ExitStack() as stack:
        client = None
        if args.backend == "dask":
            import logging

            from dask.distributed import Client, LocalCluster

            if not getattr(args, "verbose", 0):
                # distributed logs cluster start/stop at INFO through the root handler: keep stderr quiet.
                logging.getLogger("distributed").setLevel(logging.WARNING)

            if args.scheduler:
                client = stack.enter_context(Client(args.scheduler))
            else:
                cluster = stack.enter_context(LocalCluster(n_workers=max(args.jobs or 1, 1), threads_per_worker=1,
                                                           processes=True, dashboard_address=":0",
                                                           silence_logs=logging.WARNING))
                client = stack.enter_context(Client(cluster))
        res = sweep(func, grid, n_jobs=args.jobs, backend=args.backend, progress=args.progress,
                    output=args.output, errors=args.errors, client=client)

    table = res.table()

    def _list(col):
        col = np.asarray(col)
        if col.dtype == object:
            return [str(v) for v in col]
        return [None if not np.isfinite(v) else float(v) for v in col]

    obj = {
        "study": args.study,
        "function": res.function,
        "output": args.output,
        "n_points": len(res),
        "n_done": int(res.done.sum()),
        "n_failed": int(res.failed.sum()),
        "columns": {k: _list(v) for k, v in table.items()},
        "errors": res.errors,
    }
    cols = list(table)
    lines = ["  ".join(f"{c:>14s}" for c in cols)]
    for i in range(len(res)):
        cells = []
        for c in cols:
            v = table[c][i]
            cells.append(f"{v:>14s}" if isinstance(v, str) else f"{v:>14.8g}")
        line = "  ".join(cells)
        if res.errors[i]:
            line += f"  [{res.errors[i]}]"
        lines.append(line)
    lines.append(f"{int(res.done.sum())}/{len(res)} points done, {int(res.failed.sum())} failed"
                 + (f"; written to {args.output}" if args.output else ""))
    emit(args, obj, "\n".join(lines))
    if not res.complete:
        return 1
    # every point failed: nothing was computed -- not a success
    return 1 if len(res) and res.failed.all() else 0

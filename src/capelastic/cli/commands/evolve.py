"""capelastic evolve: time-step the nonlinear slender equations (``eq:mass``, ``eq:momentum``)."""

NAME = "evolve"
HELP = "time-step the slender thread from a perturbed cylinder (HDF5 output, restartable)"


def add_arguments(p):
    from .. import add_material_arguments

    p.add_argument("--alpha", type=float, required=True, help="elastocapillary number gamma/(mu h0)")
    p.add_argument("--Oh", type=float, required=True, help="Ohnesorge number")
    p.add_argument("--prestretch", type=float, default=1.0, help="axial pre-stretch (default 1)")
    p.add_argument("--length", type=float, default=None,
                   help="domain length (default: one fastest wavelength 2 pi / q*)")
    p.add_argument("--n", type=int, default=256, help="number of cells (default 256)")
    p.add_argument("--boundary", choices=["periodic", "paper"], default="periodic")
    p.add_argument("--amplitude", type=float, default=0.01, help="relative perturbation of h^2 (default 0.01)")
    p.add_argument("--mode", type=int, default=None, help="single perturbation mode k (default: random)")
    p.add_argument("--seed", type=int, default=None, help="seed of the random perturbation")
    p.add_argument("--t-end", type=float, default=float("inf"), help="end time (default: until steady)")
    p.add_argument("--steady-tol", type=float, default=1e-8, help="steady when max|v|, max|dv/dt| below it")
    p.add_argument("--wall-time", type=float, default=None, help="stop (with checkpoint) after so many seconds")
    p.add_argument("--rtol", type=float, default=1e-6)
    p.add_argument("--atol", type=float, default=1e-9)
    p.add_argument("--snapshot-dt", type=float, default=None, help="time between stored snapshots")
    p.add_argument("--checkpoint-every", type=int, default=500, help="accepted steps between checkpoints")
    p.add_argument("--restart", default=None, help="resume from the checkpoint in this file")
    p.add_argument("-o", "--output", default="run.h5", help="HDF5 output (default run.h5)")
    add_material_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    from .. import emit, material_from_args
    from ...models import SlenderModel

    mat = material_from_args(args)
    m = SlenderModel(mat, args.alpha, prestretch=args.prestretch)
    length = args.length
    if length is None:
        length = m.fastest_mode(args.Oh).wavelength
    r = m.evolve(Oh=args.Oh, length=length, n=args.n, boundary=args.boundary, amplitude=args.amplitude,
                 mode=args.mode, seed=args.seed, restart=args.restart, t_end=args.t_end, steady_tol=args.steady_tol,
                 wall_time=args.wall_time, output=args.output, overwrite=args.overwrite, checkpoint_every=args.checkpoint_every,
                 snapshot_dt=args.snapshot_dt, rtol=args.rtol, atol=args.atol,
                 progress=None if not args.json else False)
    d = r.to_dict()
    text = (f"{d['status']} at t = {d['t']:.6g} after {d['accepted']} steps ({d['wall_s']:.3g} s)\n"
            f"h_min = {d['h_min']:.8g}, h_max = {d['h_max']:.8g}, energy = {d['energy']:.10g}, "
            f"volume drift = {d['volume_drift']:.3g}\noutput: {d['path']}")
    emit(args, d, text)
    return 0

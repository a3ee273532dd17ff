"""capelastic evolve: time-step the nonlinear slender equations (``eq:mass``, ``eq:momentum``) or the
full axisymmetric ones (``equ1``, ``equ2``, ``eq:numstress``) with ``--model axisymmetric``."""

NAME = "evolve"
HELP = "time-step the thread from a perturbed cylinder, slender or full axisymmetric (HDF5 output, restartable)"


def add_arguments(p):
    from .. import add_material_arguments

    p.add_argument("--model", choices=("slender", "axisymmetric"), default="slender",
                   help="slender (h(z), default) or the full axisymmetric model")
    p.add_argument("--alpha", type=float, required=True, help="elastocapillary number gamma/(mu h0)")
    p.add_argument("--Oh", type=float, required=True, help="Ohnesorge number")
    p.add_argument("--prestretch", type=float, default=1.0, help="axial pre-stretch (default 1)")
    p.add_argument("--length", type=float, default=None,
                   help="domain length (default: one fastest wavelength 2 pi / q*)")
    p.add_argument("--n", type=int, default=None, help="slender: cells (default 256); axisymmetric: radial nodes "
                   "(default 8)")
    p.add_argument("--N", type=int, default=32, help="axisymmetric: initial axial nodes (default 32; grows)")
    p.add_argument("--space-tol", type=float, default=1e-6, help="axisymmetric: largest axial spectral tail "
                   "(default 1e-6)")
    p.add_argument("--n-max", type=int, default=None, help="axisymmetric: largest radial nodes; n is raised by 4 "
                   "where the J defect exceeds --J-tol (default: n, not adapted)")
    p.add_argument("--J-tol", type=float, default=None, help="axisymmetric: largest |J - 1| between the collocation "
                   "points before n is raised (default 0.1; with --n-max)")
    p.add_argument("--boundary", choices=["periodic", "paper"], default="periodic",
                   help="periodic cell (default) or the paper's Fig. 1 domain -L..L, clamped at z = +-L")
    p.add_argument("--basis", choices=["fourier", "lobatto", "elements"], default=None,
                   help="axisymmetric: axial basis (default Fourier for periodic, Lobatto for paper; elements: "
                        "spectral elements, sparse, for long domains such as the paper's L = 100)")
    p.add_argument("--full-period", action="store_true",
                   help="axisymmetric: compute the whole period, no mirror symmetry assumed (a random start "
                        "then has random phases; Fourier, or --basis elements for long periodic threads)")
    p.add_argument("--amplitude", type=float, default=0.01, help="relative perturbation of h^2 (default 0.01)")
    p.add_argument("--mode", type=int, default=None, help="single perturbation mode k (default: random)")
    p.add_argument("--seed", type=int, default=None, help="seed of the random perturbation")
    p.add_argument("--t-end", type=float, default=float("inf"), help="end time (default: until steady)")
    p.add_argument("--steady-tol", type=float, default=None, help="steady when max|v|, max|dv/dt| below it "
                   "(default 1e-8 slender, 1e-7 axisymmetric)")
    p.add_argument("--wall-time", type=float, default=None, help="stop (with checkpoint) after so many seconds")
    p.add_argument("--rtol", type=float, default=1e-6)
    p.add_argument("--atol", type=float, default=1e-9)
    p.add_argument("--snapshot-dt", type=float, default=None, help="time between stored snapshots")
    p.add_argument("--checkpoint-every", type=int, default=None, help="accepted steps between checkpoints "
                   "(default 500 slender, 100 axisymmetric)")
    p.add_argument("--restart", default=None, help="resume from the checkpoint in this file")
    p.add_argument("-o", "--output", default="run.h5", help="HDF5 output (default run.h5)")
    add_material_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    from .. import emit, material_from_args
    from ...models import AxisymmetricModel, SlenderModel

    mat = material_from_args(args)
    common = dict(amplitude=args.amplitude, mode=args.mode, seed=args.seed, restart=args.restart, t_end=args.t_end,
                  wall_time=args.wall_time, output=args.output, overwrite=args.overwrite,
                  snapshot_dt=args.snapshot_dt, rtol=args.rtol, atol=args.atol,
                  progress=None if not args.json else False)
    if args.model == "axisymmetric":
        if args.prestretch != 1.0:
            raise ValueError(f"--prestretch={args.prestretch!r}: the full axisymmetric model has no pre-stretch")
        if args.J_tol is not None and args.n_max is None:
            raise ValueError(f"--J-tol={args.J_tol!r} needs --n-max (the radial refinement is off without it)")
        m = AxisymmetricModel(mat, args.alpha)
        length = args.length if args.length is not None else m.fastest_mode(args.Oh).wavelength
        r = m.evolve(Oh=args.Oh, length=length, n=8 if args.n is None else args.n, N=args.N, space_tol=args.space_tol,
                     n_max=args.n_max, J_tol=0.1 if args.J_tol is None else args.J_tol,
                     boundary=args.boundary, basis=args.basis, symmetric=not args.full_period,
                     steady_tol=1e-7 if args.steady_tol is None else args.steady_tol,
                     checkpoint_every=100 if args.checkpoint_every is None else args.checkpoint_every, **common)
        d = r.to_dict()
        text = (f"{d['status']} at t = {d['t']:.6g} after {d['accepted']} steps ({d['wall_s']:.3g} s), grid "
                f"(n, N) = {tuple(d['final_grid'])}, {d['remaps']} grid events\n"
                f"r_min = {d['r_min']:.10g}, r_max = {d['r_max']:.10g} (axial tail {d['error_estimate']:.2g}), "
                f"energy = {d['energy']:.10g}, volume drift = {d['volume_drift']:.3g}\noutput: {d['path']}")
        emit(args, d, text)
        return 0
    if args.basis is not None or args.full_period or args.n_max is not None or args.J_tol is not None:
        raise ValueError(f"--basis={args.basis!r} / --full-period / --n-max={args.n_max!r} / --J-tol="
                         f"{args.J_tol!r}: options of --model "
                         "axisymmetric (the slender model has no axial basis, no mirror symmetry to drop and no "
                         "radial nodes)")
    m = SlenderModel(mat, args.alpha, prestretch=args.prestretch)
    length = args.length
    if length is None:
        length = m.fastest_mode(args.Oh).wavelength
    r = m.evolve(Oh=args.Oh, length=length, n=256 if args.n is None else args.n, boundary=args.boundary,
                 steady_tol=1e-8 if args.steady_tol is None else args.steady_tol,
                 checkpoint_every=500 if args.checkpoint_every is None else args.checkpoint_every, **common)
    d = r.to_dict()
    text = (f"{d['status']} at t = {d['t']:.6g} after {d['accepted']} steps ({d['wall_s']:.3g} s)\n"
            f"h_min = {d['h_min']:.8g}, h_max = {d['h_max']:.8g}, energy = {d['energy']:.10g}, "
            f"volume drift = {d['volume_drift']:.3g}\noutput: {d['path']}")
    emit(args, d, text)
    return 0

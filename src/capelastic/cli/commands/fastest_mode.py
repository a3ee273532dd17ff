"""capelastic fastest-mode: onset and fastest-growing mode of a uniform thread (``eq:star``)."""

NAME = "fastest-mode"
HELP = "onset alpha_s(h_b) and fastest-growing mode (q*, omega*, q_m) of the slender thread"


def add_arguments(p):
    from .. import add_material_arguments

    p.add_argument("--alpha", type=float, required=True, help="elastocapillary number gamma/(mu h0)")
    p.add_argument("--Oh", type=float, default=1.0, help="Ohnesorge number (default 1)")
    p.add_argument("--prestretch", type=float, default=1.0, help="axial pre-stretch (base radius prestretch^-1/2)")
    add_material_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    from .. import emit, material_from_args
    from ...models import SlenderModel
    from ...solvers.slender.dispersion import onset

    mat = material_from_args(args)
    m = SlenderModel(mat, args.alpha, prestretch=args.prestretch)
    a_s = onset(mat, args.prestretch)
    fm = m.fastest_mode(args.Oh)
    d = {**fm.to_dict(), "onset": a_s, "prestretch": args.prestretch, "material": mat.to_dict()}
    text = (f"onset alpha_s = {a_s:.12g} (base radius {fm.base_radius:.6g})\n"
            f"fastest mode q* = {fm.q:.12g}, omega* = {fm.omega:.12g}, wavelength = {fm.wavelength:.12g}\n"
            f"cut-off q_m = {fm.q_m:.12g}")
    emit(args, d, text)
    return 0

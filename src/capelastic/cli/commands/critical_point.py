"""capelastic critical-point [--material ...] [--json]"""

NAME = "critical-point"
HELP = "critical point of coexistence: alpha_c = min alpha_s(h) and h_c"


def add_arguments(p):
    from .. import add_material_arguments

    add_material_arguments(p)
    p.add_argument("-o", "--output", help="write the result to this HDF5 file")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    from .. import emit, material_from_args
    from ...solvers.slender.coexistence import critical_point

    r = critical_point(material_from_args(args))
    if args.output:
        r.to_hdf5(args.output, overwrite=True)  # checked up front (--overwrite)
    emit(args, r.to_dict(), f"alpha_c = {r.alpha_c:.15g}\nh_c = {r.h_c:.15g}\npbar = {r.pbar:.15g}\nTbar = {r.Tbar:.15g}")
    return 0

"""capelastic coexistence --alpha A [--material ...] [--json] [-o out.h5]"""

NAME = "coexistence"
HELP = "coexisting uniform cylinders h1 < h2 (COAS, eq_P/eq_T) at one alpha"


def add_arguments(p):
    from .. import add_material_arguments

    p.add_argument("--alpha", type=float, required=True, help="elastocapillary number gamma/(mu h0)")
    add_material_arguments(p)
    p.add_argument("-o", "--output", help="write the result to this HDF5 file")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    from .. import emit, material_from_args
    from ...models import SlenderModel

    r = SlenderModel(material_from_args(args), alpha=args.alpha).coexistence()
    if args.output:
        r.to_hdf5(args.output, overwrite=True)  # checked up front (--overwrite)
    emit(args, r.to_dict(), f"alpha = {r.alpha:.10g}  ({r.material!r})\n"
         f"h1 = {r.h1:.15g}  (thread)\nh2 = {r.h2:.15g}  (cylinder)\npbar = {r.pbar:.15g}\nTbar = {r.Tbar:.15g}")
    return 0

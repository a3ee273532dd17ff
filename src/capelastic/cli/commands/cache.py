"""capelastic cache info|clear."""

NAME = "cache"
HELP = "inspect or clear the compiled-kernel cache"


def add_arguments(p):
    p.add_argument("action", choices=["info", "clear"])
    p.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    from ... import codegen
    from .. import emit

    if args.action == "info":
        info = codegen.cache_info()
        emit(args, info, "\n".join(f"{k}: {v}" for k, v in info.items()))
    else:
        n = codegen.cache_clear()
        emit(args, {"removed": n, "cache_dir": str(codegen.cache_dir())}, f"removed {n} files from {codegen.cache_dir()}")
    return 0

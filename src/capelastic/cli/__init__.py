"""Command-line interface: ``capelastic <command> ...`` (also ``python -m capelastic``).

Commands live in :mod:`capelastic.commands`, one module each, discovered automatically: a module
defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and ``run(args) -> int``.  ``--json`` prints
exactly one JSON object on stdout and nothing else (logs go to stderr).
"""

from __future__ import annotations

import argparse
import importlib
import json
import logging
import pkgutil
import sys

from . import commands
from ..errors import CapelasticError


def add_material_arguments(p: argparse.ArgumentParser, *, sweep: bool = False) -> None:
    """--material NAME|module:Class [--param NAME=VALUE ...] [--Jm X] [--ratio X]."""
    nargs = "+" if sweep else None
    p.add_argument("--material", default="neo-hookean",
                   help="a law: neo-hookean (default), gent, mooney-rivlin, or package.module:Class (imported)")
    p.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                   help="a parameter of the law (repeatable; several comma-separated values span a sweep axis)")
    p.add_argument("--Jm", type=float, nargs=nargs, default=None, help="shorthand for --param Jm=X (Gent)")
    p.add_argument("--ratio", type=float, nargs=nargs, default=None,
                   help="shorthand for --param ratio=X (Mooney-Rivlin)")


def material_parameters(args, *, sweep: bool = False) -> dict:
    """The law's parameters given on the command line (name -> value, or list of values for sweeps),
    checked against the law: a parameter it does not have is an error, never ignored."""
    import attrs

    from ..materials import material_class

    out: dict = {}
    for item in args.param:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier():
            raise ValueError(f"--param {item!r} must be NAME=VALUE")
        try:
            vals = [float(v) for v in value.split(",")]
        except ValueError:
            raise ValueError(f"--param {item!r}: {value!r} is not a number") from None
        if not sweep and len(vals) != 1:
            raise ValueError(f"--param {item!r}: one value expected")
        out[name] = vals if sweep else vals[0]
    for name in ("Jm", "ratio"):
        v = getattr(args, name, None)
        if v is not None:
            if name in out:
                raise ValueError(f"--{name} and --param {name}=... given together")
            out[name] = list(v) if sweep else v
    cls = material_class(args.material)
    fields = [f.name for f in attrs.fields(cls)]
    bad = sorted(set(out) - set(fields))
    if bad:
        raise ValueError(f"material {args.material!r} ({cls.__name__}) has no parameter(s) {bad}; its parameters "
                         f"are {fields}")
    return out


def material_from_args(args):
    from ..materials import load_material

    return load_material(args.material, **material_parameters(args))


def emit(args, obj: dict, text: str) -> None:
    """Print one JSON object (``--json``) or human-readable text."""
    if getattr(args, "json", False):
        sys.stdout.write(json.dumps(obj, default=float) + "\n")
    else:
        sys.stdout.write(text.rstrip("\n") + "\n")


class UsageError(Exception):
    """A command line that argparse refuses (raised instead of argparse's exit, so that ``--json``
    can still print its one JSON error object)."""

    def __init__(self, parser, message):
        super().__init__(message)
        self.parser = parser


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(self, message)


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = _Parser(prog="capelastic", description="Elastocapillary threads: the elastic Rayleigh-Plateau instability.")
    parser.add_argument("--version", action="version", version=f"capelastic {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="log to stderr (-v info, -vv debug)")
    sub = parser.add_subparsers(dest="command", metavar="command")
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{commands.__name__}.{info.name}")
        p = sub.add_parser(mod.NAME, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        opts = p._option_string_actions
        if ("--output" in opts or "--plot" in opts) and not getattr(mod, "RESUMES_OUTPUT", False):
            p.add_argument("--overwrite", action="store_true",
                           help="replace existing output files (default: an existing file is an error)")
        p.set_defaults(_run=mod.run)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        args = parser.parse_args(argv)
    except UsageError as exc:
        exc.parser.print_usage(sys.stderr)
        sys.stderr.write(f"{exc.parser.prog}: error: {exc}\n")
        if "--json" in argv:
            sys.stdout.write(json.dumps({"error": "UsageError", "message": str(exc), "command": exc.parser.prog}) + "\n")
        return 2
    level = logging.WARNING if args.verbose == 0 else (logging.INFO if args.verbose == 1 else logging.DEBUG)
    logging.basicConfig(level=level, stream=sys.stderr, format="%(name)s: %(message)s")
    if not getattr(args, "_run", None):
        parser.print_help()
        return 2
    try:
        _check_paths(args)
        return int(args._run(args) or 0)
    except (CapelasticError, ValueError, OSError, MemoryError) as exc:
        # bad input, a solver's failure or a file that cannot be written: one line on stderr and,
        # with --json, one JSON error object on stdout (never a traceback)
        kind = type(exc).__name__
        sys.stderr.write(f"capelastic {args.command}: error: {exc}\n")
        if getattr(args, "json", False):
            err = {"error": kind, "message": str(exc), "command": args.command}
            diag = getattr(exc, "diagnostics", None)
            if diag:
                err["diagnostics"] = {k: v for k, v in diag.items() if isinstance(v, (int, float, str))}
            sys.stdout.write(json.dumps(err) + "\n")
        return 2


def _check_paths(args) -> None:
    """Output files must go to an existing, writable directory and must not replace an existing
    file unless ``--overwrite`` is given (``evolve --restart F -o F`` continues F): say so before
    computing anything."""
    import os
    from pathlib import Path

    for name in ("output", "plot"):
        path = getattr(args, name, None)
        if not path:
            continue
        p = Path(path).expanduser()
        resumed = getattr(args, "restart", None) and Path(args.restart).expanduser().resolve() == p.resolve()
        if hasattr(args, "overwrite") and p.exists() and not args.overwrite and not resumed:
            raise FileExistsError(f"--{name} {path} exists; pass --overwrite to replace it")
        d = p.parent
        if not d.is_dir():
            raise FileNotFoundError(f"--{name} {path}: directory {d} does not exist")
        if not os.access(d, os.W_OK):
            raise PermissionError(f"--{name} {path}: directory {d} is not writable")

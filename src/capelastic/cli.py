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
from .errors import CapelasticError


def add_material_arguments(p: argparse.ArgumentParser) -> None:
    """--material NAME [--Jm X] [--ratio X]."""
    p.add_argument("--material", default="neo-hookean", help="neo-hookean (default), gent, mooney-rivlin")
    p.add_argument("--Jm", type=float, default=None, help="Gent locking parameter (default 10)")
    p.add_argument("--ratio", type=float, default=None, help="Mooney-Rivlin modulus ratio C2/C1 (default 0.5)")


def material_from_args(args):
    from .materials import material_from_cli

    return material_from_cli(args.material, Jm=args.Jm, ratio=args.ratio)


def emit(args, obj: dict, text: str) -> None:
    """Print one JSON object (``--json``) or human-readable text."""
    if getattr(args, "json", False):
        sys.stdout.write(json.dumps(obj, default=float) + "\n")
    else:
        sys.stdout.write(text.rstrip("\n") + "\n")


def build_parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(prog="capelastic", description="Elastocapillary threads: the elastic Rayleigh-Plateau instability.")
    parser.add_argument("--version", action="version", version=f"capelastic {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="log to stderr (-v info, -vv debug)")
    sub = parser.add_subparsers(dest="command", metavar="command")
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda i: i.name):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{commands.__name__}.{info.name}")
        p = sub.add_parser(mod.NAME, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    level = logging.WARNING if args.verbose == 0 else (logging.INFO if args.verbose == 1 else logging.DEBUG)
    logging.basicConfig(level=level, stream=sys.stderr, format="%(name)s: %(message)s")
    if not getattr(args, "_run", None):
        parser.print_help()
        return 2
    try:
        return int(args._run(args) or 0)
    except (CapelasticError, ValueError) as exc:
        sys.stderr.write(f"capelastic {args.command}: error: {exc}\n")
        return 2

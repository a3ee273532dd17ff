"""Render sympy expressions as numba ``cfunc`` kernels (see :mod:`capelastic.codegen.abi`)."""

from __future__ import annotations

from typing import Sequence

import attrs
import sympy as sp

from . import abi
from .printer import KernelPrinter


@attrs.frozen
class Kernel:
    """One generated kernel: ``name(args..., par) -> exprs``.

    Parameters
    ----------
    name : str
        Python identifier of the generated function.
    expr : sympy expression or tuple of them
        What it returns.  One input and one expression: the scalar ABI; otherwise the vector ABI
        (outputs written in order).
    args : tuple of sympy.Symbol
        Scalar float64 inputs, in order.
    vectorised : bool
        Generate the array ABI: the kernel loops over many points per call (arrays in, arrays out).
    """

    name: str
    expr: object
    args: tuple
    vectorised: bool = False

    @property
    def exprs(self) -> tuple:
        return tuple(self.expr) if isinstance(self.expr, (tuple, list)) else (self.expr,)

    @property
    def abi(self) -> str:
        if self.vectorised:
            return "array"
        return "scalar" if len(self.args) == 1 and not isinstance(self.expr, (tuple, list)) else "vector"

    @property
    def n_in(self) -> int:
        return len(self.args)

    @property
    def n_out(self) -> int:
        return len(self.exprs)


def _ok(name: str) -> bool:
    # leading underscores are reserved for the pointer arguments and the CSE temporaries
    return name.isidentifier() and not name.startswith("_") and name not in ("math", "nb")


def _names(k: Kernel, par_symbols):
    names = {}
    for i, s in enumerate(k.args):
        names[s] = s.name if _ok(s.name) else f"a{i}"
    for i, s in enumerate(par_symbols):
        names.setdefault(s, s.name if _ok(s.name) else f"p{i}")
    return names


def render_kernel(k: Kernel, par_symbols: Sequence[sp.Symbol], printer: KernelPrinter) -> str:
    if not k.name.isidentifier():
        raise ValueError(f"kernel name {k.name!r} is not a Python identifier")
    names = _names(k, par_symbols)
    rename = {s: sp.Symbol(n, real=True) for s, n in names.items()}
    exprs = [sp.sympify(e).xreplace(rename) for e in k.exprs]
    unknown = set().union(*[e.free_symbols for e in exprs]) - set(rename.values())
    if unknown:
        raise ValueError(f"kernel {k.name!r}: expression has symbols {sorted(map(str, unknown))} that are neither "
                         f"arguments {[s.name for s in k.args]} nor parameters {[s.name for s in par_symbols]}")
    repl, red = sp.cse(exprs, symbols=sp.numbered_symbols("_x"), optimizations="basic")
    used = set().union(*[e.free_symbols for e in red], *[e.free_symbols for _, e in repl])
    argnames = [names[s] for s in k.args]
    ind = "    "
    if k.abi == "scalar":
        lines = [f'@nb.cfunc("{abi.SCALAR_SIGNATURE}", cache=True, error_model="numpy")',
                 f"def {k.name}({argnames[0]}, _par):"]
    elif k.abi == "vector":
        lines = [f'@nb.cfunc("{abi.VECTOR_SIGNATURE}", cache=True, error_model="numpy")',
                 f"def {k.name}(_in, _par, _out):"]
    else:
        lines = [f'@nb.cfunc("{abi.ARRAY_SIGNATURE}", cache=True, error_model="numpy")',
                 f"def {k.name}(_in, _m, _par, _out):"]
    for i, s in enumerate(par_symbols):
        nm = names[s]
        if sp.Symbol(nm, real=True) in used:
            lines.append(f"    {nm} = _par[{i}]")
    if k.abi == "array":
        lines.append("    for _i in range(_m):")
        ind = "        "
    for i, a in enumerate(argnames):
        if k.abi == "scalar" or sp.Symbol(a, real=True) not in used:
            continue
        lines.append(f"{ind}{a} = _in[{i}]" if k.abi == "vector" else f"{ind}{a} = _in[{i} * _m + _i]")
    for sym, e in repl:
        lines.append(f"{ind}{sym} = {printer.doprint(e)}")
    body = [printer.doprint(e) for e in red]
    if k.abi == "scalar":
        lines.append(f"    return {body[0]}")
    elif k.abi == "vector":
        for i, b in enumerate(body):
            lines.append(f"    _out[{i}] = {b}")
    else:
        for i, b in enumerate(body):
            lines.append(f"{ind}_out[{i} * _m + _i] = {b}")
    return "\n".join(lines)


def render_kernels(kernels: Sequence[Kernel], par_symbols: Sequence[sp.Symbol]) -> str:
    """The source of a kernel module body: one cfunc per kernel plus the ``KERNELS`` table
    ``name -> (abi, n_in, n_out)`` that :class:`~capelastic.codegen.KernelSet` checks."""
    pr = KernelPrinter()
    seen = set()
    for k in kernels:
        if k.name in seen:
            raise ValueError(f"duplicate kernel name {k.name!r}")
        seen.add(k.name)
    out = [render_kernel(k, par_symbols, pr) for k in kernels]
    table = ",\n".join(f"    {k.name!r}: ({k.abi!r}, {k.n_in}, {k.n_out})" for k in kernels)
    out.append("KERNELS = {\n" + table + ",\n}" if kernels else "KERNELS = {}")
    out.append(f"PARAMETERS = {[s.name for s in par_symbols]!r}")
    return "\n\n\n".join(out) + "\n"

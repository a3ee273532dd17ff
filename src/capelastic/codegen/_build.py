"""sympy -> numba code generation with an on-disk cache.

A *kernel module* is a real ``.py`` file written into the cache directory: scalar kernels printed
from sympy expressions (with common-subexpression elimination) plus optional *templates* (plain
numba source of generic algorithms that call the kernels by name).  The file name carries a hash of
everything that shapes the code (the request key, the package source, the sympy/numba/numpy/Python
versions), so a stale module is never reused.  Numba's own cache (``cache=True``) then stores the
machine code beside it: a second process loads instead of compiling.

Physical parameters are never baked in: every kernel takes a float64 array ``par`` whose layout is
fixed by the request (e.g. ``[alpha, Jm]``), so a new parameter value compiles nothing.

Why real files: numba cannot cache functions created by ``exec``/``lambdify`` (no source file), and a
generated module must sit in ``sys.modules`` before it is executed or the second process fails to
load numba's cache.  Generated modules import only math/numpy/numba, because numba does not
notice changes in other files.
"""

from __future__ import annotations

import hashlib
import importlib.util
import logging
import os
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable, Sequence

import attrs
import numba
import numpy as np
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

log = logging.getLogger("capelastic.codegen")

#: Bump when the layout of generated code changes.
CODEGEN_VERSION = "1"

#: Every kernel-module load in this process: dicts with keys module, kind, action, seconds, path.
EVENTS: list[dict] = []

_LOADED: dict[str, object] = {}


def cache_dir() -> Path:
    """The kernel cache: ``$CAPELASTIC_CACHE_DIR``, else ``$XDG_CACHE_HOME/capelastic``, else
    ``~/.cache/capelastic``."""
    env = os.environ.get("CAPELASTIC_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "capelastic"


def _package_digest() -> str:
    """Hash of the package's own sources: any change of the deriving code invalidates the cache."""
    global _PKG_DIGEST
    if _PKG_DIGEST is None:
        root = Path(__file__).resolve().parents[1]
        h = hashlib.sha256()
        for p in sorted(root.rglob("*.py")):
            h.update(p.relative_to(root).as_posix().encode())
            h.update(p.read_bytes())
        _PKG_DIGEST = h.hexdigest()
    return _PKG_DIGEST


_PKG_DIGEST: str | None = None


@attrs.frozen
class Kernel:
    """One scalar kernel ``name(args..., par) -> value`` (or a tuple of values).

    Parameters
    ----------
    name : str
        Python identifier of the generated function.
    expr : sympy expression or tuple of them
        What it returns.
    args : tuple of sympy.Symbol
        Scalar float64 arguments, in order.
    """

    name: str
    expr: object
    args: tuple


class _Printer(PythonCodePrinter):
    def __init__(self):
        super().__init__({"fully_qualified_modules": True, "standard": "python3"})

    def _print_Pow(self, expr, rational=False):
        # Small integer powers as products: exact and faster than pow() in numba.
        b, e = expr.as_base_exp()
        if e.is_Integer and 1 < abs(int(e)) <= 4:
            base = self.parenthesize(b, 100)
            prod = "*".join([base] * abs(int(e)))
            return f"({prod})" if e > 0 else f"(1.0/({prod}))"
        if e == sp.S.Half:
            return f"math.sqrt({self._print(b)})"
        return super()._print_Pow(expr, rational=rational)


def render_kernels(kernels: Sequence[Kernel], par_symbols: Sequence[sp.Symbol]) -> str:
    """Print kernels as numba functions with explicit signatures (compiled/loaded at import)."""
    pr = _Printer()
    out = []
    for k in kernels:
        exprs = list(k.expr) if isinstance(k.expr, (tuple, list)) else [k.expr]
        names = {}
        for i, s in enumerate(k.args):
            names[s] = s.name if s.name.isidentifier() else f"a{i}"
        for i, s in enumerate(par_symbols):
            names.setdefault(s, s.name if s.name.isidentifier() else f"p{i}")
        rename = {s: sp.Symbol(n, real=True) for s, n in names.items()}
        exprs = [sp.sympify(e).xreplace(rename) for e in exprs]
        repl, red = sp.cse(exprs, symbols=sp.numbered_symbols("_x"), optimizations="basic")
        argnames = [names[s] for s in k.args]
        n = len(exprs)
        ret = "float64" if n == 1 and not isinstance(k.expr, (tuple, list)) else f"UniTuple(float64, {n})"
        sig = f"{ret}({', '.join(['float64'] * len(argnames) + ['float64[::1]'])})"
        lines = [f'@nb.njit("{sig}", cache=True, error_model="numpy")', f"def {k.name}({', '.join(argnames + ['par'])}):"]
        used = set().union(*[e.free_symbols for e in exprs] + [e.free_symbols for _, e in repl]) if exprs else set()
        for i, s in enumerate(par_symbols):
            nm = names[s]
            if sp.Symbol(nm, real=True) in used:
                lines.append(f"    {nm} = par[{i}]")
        for sym, e in repl:
            lines.append(f"    {sym} = {pr.doprint(e)}")
        body = [pr.doprint(e) for e in red]
        if len(body) == 1 and ret == "float64":
            lines.append(f"    return {body[0]}")
        else:
            lines.append(f"    return ({', '.join(body)},)")
        out.append("\n".join(lines))
    return "\n\n\n".join(out)


HEADER = '''"""Generated by capelastic.codegen -- do not edit (the file name is a hash of its inputs).

kind: {kind}
key: {key}
parameters (par layout): {params}
"""
import math

import numba as nb
import numpy as np
from numba import float64, int64  # noqa: F401  (used in signatures)

'''


def _versions() -> str:
    return f"py{sys.version_info[:3]}|numba{numba.__version__}|sympy{sp.__version__}|numpy{np.__version__}|cg{CODEGEN_VERSION}"


def kernel_module(kind: str, key_parts: Sequence[str], build: Callable[[], tuple]):
    """Return the compiled kernel module for a request, generating it only if not cached.

    Parameters
    ----------
    kind : str
        Human-readable module kind, e.g. ``"slender-uniform"``; appears in file name and logs.
    key_parts : sequence of str
        Everything (besides package source and library versions) that shapes the code: material
        cache key, kernel names, template names.  Parameter *values* must not appear here.
    build : callable
        Called only on a cache miss; returns ``(kernels, par_symbols, templates)`` where templates
        is a list of numba source strings appended verbatim.
    """
    h = hashlib.sha256("||".join([kind, *key_parts, _versions(), _package_digest()]).encode()).hexdigest()[:20]
    modname = f"_ce_{kind.replace('-', '_')}_{h}"
    if modname in _LOADED:
        return _LOADED[modname]
    cdir = cache_dir()
    cdir.mkdir(parents=True, exist_ok=True)
    path = cdir / f"{modname}.py"
    t0 = time.perf_counter()
    generated = False
    if not path.exists():
        kernels, par_symbols, templates = build()
        src = HEADER.format(kind=kind, key="|".join(key_parts), params=[s.name for s in par_symbols])
        src += render_kernels(kernels, par_symbols) + "\n\n\n" + "\n\n".join(templates) + "\n"
        if templates:
            src += "\n_ce_templates = True\n"
        fd, tmp = tempfile.mkstemp(dir=cdir, suffix=".tmp")
        with os.fdopen(fd, "w") as f:
            f.write(src)
        os.replace(tmp, path)  # atomic: a concurrent process sees the whole file or none
        generated = True
    t1 = time.perf_counter()
    spec = importlib.util.spec_from_file_location(modname, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[modname] = mod  # before exec, or numba's cache index is not found next time
    try:
        spec.loader.exec_module(mod)
    except Exception:
        sys.modules.pop(modname, None)
        raise
    t2 = time.perf_counter()
    hits = misses = 0
    for obj in vars(mod).values():
        st = getattr(obj, "stats", None)
        if st is not None and hasattr(st, "cache_hits"):
            hits += sum(st.cache_hits.values())
            misses += sum(st.cache_misses.values())
    action = "compiled" if (generated or misses) else "loaded from cache"
    EVENTS.append({"module": modname, "kind": kind, "action": action, "generate_s": t1 - t0,
                   "load_s": t2 - t1, "path": str(path), "cache_hits": hits, "cache_misses": misses})
    if action == "compiled":
        lazy = " (template functions compile on their first call)" if "_ce_templates" in vars(mod) else ""
        log.info("kernel module %s %s: generated in %.2f s, compiled in %.2f s%s", kind, modname, t1 - t0, t2 - t1,
                 lazy)
    else:
        log.info("kernel module %s %s loaded from cache in %.2f s", kind, modname, t2 - t1)
    _LOADED[modname] = mod
    return mod


def cache_info() -> dict:
    """Summary of the on-disk cache: directory, number of modules, size in bytes, module kinds."""
    cdir = cache_dir()
    files = sorted(cdir.glob("_ce_*.py")) if cdir.exists() else []
    size = sum(p.stat().st_size for p in cdir.rglob("*") if p.is_file()) if cdir.exists() else 0
    kinds: dict[str, int] = {}
    for p in files:
        k = p.stem[4:].rsplit("_", 1)[0].replace("_", "-")
        kinds[k] = kinds.get(k, 0) + 1
    return {"cache_dir": str(cdir), "modules": len(files), "bytes": size, "kinds": kinds}


def cache_clear() -> int:
    """Delete every generated module and numba cache file; returns the number of files removed."""
    cdir = cache_dir()
    n = 0
    if not cdir.exists():
        return 0
    for p in list(cdir.glob("_ce_*.py")) + list((cdir / "__pycache__").glob("_ce_*")):
        p.unlink(missing_ok=True)
        n += 1
    _LOADED.clear()
    return n


def template_source(path: str | Path) -> str:
    """Read a template file shipped with the package (numba source appended to modules)."""
    return Path(path).read_text()

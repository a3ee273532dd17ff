"""The checked contract between generated kernels and the generic numerics.

A generic compiled routine (e.g. the profile quadrature) declares the kernels it calls as a
:class:`Layout`: names, ABI and arity, in the order of the kernel table it indexes.
:meth:`Layout.bind` checks a generated :class:`KernelSet` against it *before* any compiled code
runs and returns the table of addresses; a missing kernel or a wrong arity is a
:class:`~capelastic.errors.KernelContractError` naming both sides, never a crash in compiled code.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..errors import KernelContractError
from . import abi


class KernelSet:
    """A loaded kernel module: its kernels by name, their addresses and metadata.

    Attributes
    ----------
    module : module
        The generated module (``module.__file__`` is its source in the cache).
    kind : str
    info : dict
        ``name -> (abi, n_in, n_out)`` as recorded by the generator.
    parameters : list of str
        Layout of the ``par`` array the kernels read.
    """

    def __init__(self, module, kind: str):
        self.module = module
        self.kind = kind
        try:
            self.info = {str(k): (str(v[0]), int(v[1]), int(v[2])) for k, v in module.KERNELS.items()}
            self.parameters = [str(p) for p in module.PARAMETERS]
        except (AttributeError, TypeError, IndexError, ValueError) as exc:
            raise KernelContractError(f"kernel module {getattr(module, '__file__', module)!r} has no valid KERNELS/"
                                      f"PARAMETERS table ({exc})") from None
        self._addr = {}
        for name, (a, _, _) in self.info.items():
            fn = getattr(module, name, None)
            if fn is None or not hasattr(fn, "address") or a not in abi.ABIS:
                raise KernelContractError(f"kernel module {module.__file__}: {name!r} is listed in KERNELS as {a!r} "
                                          "but is not a compiled cfunc of that ABI")
            self._addr[name] = int(fn.address)
        self._bound: dict[str, BoundKernel] = {}

    @property
    def __file__(self) -> str:
        return self.module.__file__

    def __contains__(self, name: str) -> bool:
        return name in self.info

    def address(self, name: str) -> int:
        try:
            return self._addr[name]
        except KeyError:
            raise KernelContractError(f"kernel module {self.kind!r} has no kernel {name!r}; it has "
                                      f"{sorted(self.info)}") from None

    def __getattr__(self, name: str) -> "BoundKernel":
        if name.startswith("_") or name not in self.__dict__.get("info", {}):
            raise AttributeError(f"kernel module {self.__dict__.get('kind')!r} has no kernel {name!r}")
        b = self._bound.get(name)
        if b is None:
            b = self._bound[name] = BoundKernel(name, *self.info[name], self._addr[name])
        return b

    def __repr__(self):
        return f"KernelSet({self.kind!r}, {sorted(self.info)})"


class BoundKernel:
    """Python-callable view of one kernel: scalar ABI ``k(x, par)`` (float or array, array out);
    vector ABI ``k(*inputs, par)`` -> tuple of outputs (each broadcast over array inputs)."""

    def __init__(self, name, abi_, n_in, n_out, addr):
        self.name, self.abi, self.n_in, self.n_out, self.address = name, abi_, n_in, n_out, addr

    def __call__(self, *args):
        *xs, par = args
        if not (isinstance(par, np.ndarray) and par.dtype == np.float64 and par.flags.c_contiguous):
            par = np.ascontiguousarray(par, dtype=np.float64)
        if self.abi == "scalar" and len(xs) == 1 and isinstance(xs[0], (float, int)):
            return abi.eval_scalar1(self.address, float(xs[0]), par)
        if len(xs) != self.n_in:
            raise TypeError(f"kernel {self.name} takes {self.n_in} inputs and par, got {len(xs)} inputs")
        if self.abi == "scalar":
            x = np.asarray(xs[0], dtype=np.float64)
            out = abi.eval_scalar(self.address, np.ascontiguousarray(x.ravel()), par).reshape(x.shape)
            return float(out) if out.ndim == 0 else out
        arrs = np.broadcast_arrays(*[np.asarray(v, dtype=np.float64) for v in xs])
        shape = arrs[0].shape
        if self.abi == "array":
            X = np.ascontiguousarray(np.stack([a.ravel() for a in arrs], axis=0))
            out = abi.eval_array(self.address, X, par, self.n_out).T
        else:
            X = np.ascontiguousarray(np.stack([a.ravel() for a in arrs], axis=1))
            out = abi.eval_vector(self.address, X, par, self.n_out)
        cols = [out[:, j].reshape(shape) for j in range(self.n_out)]
        return tuple(float(c) if c.ndim == 0 else c for c in cols)


class Layout:
    """The kernels a generic routine calls, in kernel-table order.

    Parameters
    ----------
    name : str
        The routine or module (for messages).
    specs : sequence of (name, abi, n_in, n_out)
    """

    def __init__(self, name: str, specs: Sequence[tuple]):
        self.name = name
        self.specs = tuple((str(n), str(a), int(i), int(o)) for n, a, i, o in specs)
        self.names = tuple(s[0] for s in self.specs)
        for s in self.specs:
            if s[1] not in abi.ABIS:
                raise ValueError(f"layout {name}: kernel {s[0]!r} has unknown ABI {s[1]!r}")

    def index(self, name: str) -> int:
        return self.names.index(name)

    def bind(self, kernels: KernelSet) -> np.ndarray:
        """Check ``kernels`` against the layout and return the ``int64`` table of addresses."""
        problems = []
        for n, a, i, o in self.specs:
            if n not in kernels.info:
                problems.append(f"missing kernel {n!r} ({a}, {i} -> {o})")
                continue
            got = kernels.info[n]
            if got != (a, i, o):
                problems.append(f"kernel {n!r} is {got[0]} {got[1]} -> {got[2]}, {self.name} needs {a} {i} -> {o}")
        if problems:
            raise KernelContractError(f"kernel module {kernels.kind!r} ({kernels.__file__}) does not satisfy the "
                                      f"contract of {self.name}: " + "; ".join(problems))
        return np.array([kernels.address(n) for n in self.names], dtype=np.int64)

    def __repr__(self):
        return f"Layout({self.name!r}, {list(self.names)})"

r"""The calling convention between generated kernels and the generic compiled numerics.

Every generated kernel is a numba ``cfunc`` (a C function) with one of two signatures:

* ``"scalar"``: ``double f(double x, const double *par)`` -- one input, one output (the line
  energy and its derivatives, the uniform pressure, ...);
* ``"vector"``: ``void f(const double *x, const double *par, double *out)`` -- ``n_in`` inputs,
  ``n_out`` outputs (the tangent of the 3D stress, ...);
* ``"array"``: ``void f(const double *x, int64 m, const double *par, double *out)`` -- the same at
  ``m`` points at once (arrays in, arrays out): ``x`` holds ``n_in`` rows of ``m`` values, ``out``
  ``n_out`` rows; one call per sweep over a grid (the stencils of the time stepper), so the call
  costs nothing against the arithmetic and the loop vectorises.

A third signature serves generic compiled callbacks (not generated from sympy), e.g. the
objective of a root finder or the residual of a time-stepped problem:

* ``"objective"``: ``double f(double x, const double *fctx, const int64 *ictx)``;
* ``"problem"``: ``int64 f(const double *y, double *out, double *w, int64 *iw)`` -- a problem
  callback of :mod:`capelastic.numerics.bdf2` (``w``, ``iw``: the problem's workspace).

``par`` holds the run-time parameters (``alpha``, the material's parameters, ...) in the order the
model fixes, so a new parameter value never recompiles anything.

The generic numerics (:mod:`capelastic.numerics`) are ordinary importable numba modules, compiled
once per installation: they receive a *kernel table*, an ``int64`` array of kernel addresses, and
call the kernels through the two intrinsics below.  Passing addresses (rather than numba's
first-class function objects) keeps the call of a compiled routine from Python at ~1 us and lets
numba cache the generic code, which never depends on the material.

:func:`eval_scalar` and :func:`eval_vector` evaluate one kernel on arrays (arrays in, arrays out)
for Python callers.
"""

from __future__ import annotations

import numba as nb
import numpy as np
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

#: numba signatures of the two ABIs (strings, as written into generated modules).
SCALAR_SIGNATURE = "float64(float64, CPointer(float64))"
VECTOR_SIGNATURE = "void(CPointer(float64), CPointer(float64), CPointer(float64))"
ARRAY_SIGNATURE = "void(CPointer(float64), int64, CPointer(float64), CPointer(float64))"
OBJECTIVE_SIGNATURE = "float64(float64, CPointer(float64), CPointer(int64))"
PROBLEM_SIGNATURE = "int64(CPointer(float64), CPointer(float64), CPointer(float64), CPointer(int64))"
ABIS = ("scalar", "vector", "array")


@intrinsic
def call_scalar(typingctx, addr, x, par):
    """``f(x, par)`` for a kernel of the scalar ABI at address ``addr`` (int64)."""
    sig = types.float64(types.int64, types.float64, types.CPointer(types.float64))

    def codegen(context, builder, signature, args):
        dbl = ir.DoubleType()
        fnty = ir.FunctionType(dbl, [dbl, dbl.as_pointer()])
        fptr = builder.inttoptr(args[0], fnty.as_pointer())
        return builder.call(fptr, [args[1], args[2]])

    return sig, codegen


@intrinsic
def call_vector(typingctx, addr, x, par, out):
    """``f(x, par, out)`` for a kernel of the vector ABI at address ``addr`` (int64)."""
    sig = types.void(types.int64, types.CPointer(types.float64), types.CPointer(types.float64),
                     types.CPointer(types.float64))

    def codegen(context, builder, signature, args):
        dp = ir.DoubleType().as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [dp, dp, dp])
        fptr = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fptr, [args[1], args[2], args[3]])
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def call_array(typingctx, addr, x, m, par, out):
    """``f(x, m, par, out)`` for a kernel of the array ABI at address ``addr`` (int64)."""
    dp = types.CPointer(types.float64)
    sig = types.void(types.int64, dp, types.int64, dp, dp)

    def codegen(context, builder, signature, args):
        d = ir.DoubleType().as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [d, ir.IntType(64), d, d])
        fptr = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fptr, [args[1], args[2], args[3], args[4]])
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def call_objective(typingctx, addr, x, fctx, ictx):
    """``f(x, fctx, ictx)`` for a callback of the objective ABI at address ``addr``."""
    sig = types.float64(types.int64, types.float64, types.CPointer(types.float64), types.CPointer(types.int64))

    def codegen(context, builder, signature, args):
        dbl = ir.DoubleType()
        fnty = ir.FunctionType(dbl, [dbl, dbl.as_pointer(), ir.IntType(64).as_pointer()])
        fptr = builder.inttoptr(args[0], fnty.as_pointer())
        return builder.call(fptr, [args[1], args[2], args[3]])

    return sig, codegen


@intrinsic
def call_problem(typingctx, addr, y, out, w, iw):
    """``f(y, out, w, iw) -> int64`` for a callback of the problem ABI at address ``addr``."""
    dp = types.CPointer(types.float64)
    sig = types.int64(types.int64, dp, dp, dp, types.CPointer(types.int64))

    def codegen(context, builder, signature, args):
        d = ir.DoubleType().as_pointer()
        i64 = ir.IntType(64)
        fnty = ir.FunctionType(i64, [d, d, d, i64.as_pointer()])
        fptr = builder.inttoptr(args[0], fnty.as_pointer())
        return builder.call(fptr, list(args[1:]))

    return sig, codegen


@nb.njit(cache=True)
def eval_scalar1(addr, x, par):
    """Kernel of the scalar ABI at one point."""
    return call_scalar(addr, x, par.ctypes)


@nb.njit(cache=True)
def eval_scalar(addr, x, par):
    """Kernel of the scalar ABI at every point of the 1-D array ``x``."""
    out = np.empty(x.size)
    p = par.ctypes
    for i in range(x.size):
        out[i] = call_scalar(addr, x[i], p)
    return out


@nb.njit(cache=True)
def eval_array(addr, X, par, n_out):
    """Kernel of the array ABI on the columns of ``X`` (shape (n_in, m), C order); returns (n_out, m)."""
    m = X.shape[1]
    out = np.empty((n_out, m))
    call_array(addr, X.ctypes, m, par.ctypes, out.ctypes)
    return out


@nb.njit(cache=True)
def eval_vector(addr, X, par, n_out):
    """Kernel of the vector ABI at every row of ``X`` (shape (N, n_in)); returns (N, n_out)."""
    N, n_in = X.shape
    out = np.empty((N, n_out))
    xb = np.empty(n_in)
    ob = np.empty(n_out)
    p = par.ctypes
    for i in range(N):
        for j in range(n_in):
            xb[j] = X[i, j]
        call_vector(addr, xb.ctypes, p, ob.ctypes)
        for j in range(n_out):
            out[i, j] = ob[j]
    return out

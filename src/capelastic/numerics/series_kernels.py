r"""Compiled evaluation of long series at many points (numba): the inner loops of the axial map
rebuilds of the full axisymmetric model.

* :func:`chebyshev_values` -- :math:`\sum_k c_k T_k(x)` by Clenshaw's recurrence, the same
  recurrence as :func:`numpy.polynomial.chebyshev.chebval` (hence the same rounding,
  :math:`O(K\varepsilon\sum|c_k|)`), with the loop over the points innermost;
* :func:`horner_unit_circle` -- :math:`\sum_k w_k z^k` on points :math:`|z| = 1` by Horner's rule
  (the trigonometric series of :mod:`capelastic.numerics.fourier`).

Why compiled: the map of a rebuild is a Chebyshev series of ~2000 terms evaluated at ~1000
points inside Newton iterations, and numpy's vectorised Clenshaw costs a Python-level array
operation per term; measured on the periodic alpha = 50 cell (n = 6, N = 40) these evaluations
were 0.55 s of a 4.4 s run.  Both kernels are compiled once per machine (``cache=True``) and take
no parameter of the physics: a new alpha or L never recompiles them.
"""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["chebyshev_values", "horner_unit_circle"]


@nb.njit(cache=True)
def _clenshaw(x, c):  # pragma: no cover - compiled
    n = x.shape[0]
    K = c.shape[0]
    out = np.empty(n)
    if K == 1:
        out[:] = c[0]
        return out
    b0 = np.full(n, c[K - 2])
    b1 = np.full(n, c[K - 1])
    x2 = 2.0 * x
    for i in range(3, K + 1):
        ck = c[K - i]
        for j in range(n):
            tmp = b0[j]
            b0[j] = ck - b1[j]
            b1[j] = tmp + b1[j] * x2[j]
    for j in range(n):
        out[j] = b0[j] + b1[j] * x[j]
    return out


@nb.njit(cache=True)
def _horner(wr, wi, zr, zi):  # pragma: no cover - compiled
    # real arithmetic, the points innermost: the loop vectorises (a complex accumulator per point
    # does not, and was slower than numpy on 8001 points)
    n = zr.shape[0]
    K = wr.shape[0]
    ar = np.zeros(n)
    ai = np.zeros(n)
    for k in range(K - 1, -1, -1):
        a, b = wr[k], wi[k]
        for j in range(n):
            t = ar[j] * zr[j] - ai[j] * zi[j] + a
            ai[j] = ar[j] * zi[j] + ai[j] * zr[j] + b
            ar[j] = t
    return ar + 1j * ai


def chebyshev_values(x, c) -> np.ndarray:
    r""":math:`\sum_k c_k T_k(x)` for a 1-D coefficient array ``c`` at ``x`` (any shape; the
    result has the shape of ``x``).  Equal to ``numpy.polynomial.chebyshev.chebval(x, c)`` to
    rounding."""
    c = np.ascontiguousarray(c, dtype=np.float64)
    if c.ndim != 1 or c.size == 0:
        raise ValueError(f"chebyshev_values: c must be a non-empty 1-D array (shape {c.shape})")
    xa = np.asarray(x, dtype=np.float64)
    return _clenshaw(np.ascontiguousarray(xa.ravel()), c).reshape(xa.shape)


def horner_unit_circle(w, z) -> np.ndarray:
    r""":math:`\sum_k w_k z^k` for 1-D complex ``w`` at complex ``z`` (any shape)."""
    w = np.asarray(w, dtype=np.complex128)
    if w.ndim != 1 or w.size == 0:
        raise ValueError(f"horner_unit_circle: w must be a non-empty 1-D array (shape {w.shape})")
    za = np.asarray(z, dtype=np.complex128)
    zf = za.ravel()
    out = _horner(np.ascontiguousarray(w.real), np.ascontiguousarray(w.imag), np.ascontiguousarray(zf.real),
                  np.ascontiguousarray(zf.imag))
    return out.reshape(za.shape)

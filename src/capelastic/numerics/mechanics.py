r"""Newton matrices of constrained mechanical systems for the BDF2 controller.

A semi-discrete mechanical system in first-order form, :math:`y = (u, v, a, p)`:

.. math:: \dot u = v,\qquad \dot v = a,\qquad 0 = m(u, v, a, p),\qquad 0 = g(u),

(momentum rows ``m``, position constraints ``g`` with multipliers ``p``).  The controller of
:mod:`capelastic.numerics.bdf2` factors :math:`cM - \partial f/\partial y` with
:math:`M = \mathrm{diag}(1, 1, 0, 0)` and :math:`f = (v, a, -m, -g)`; eliminating
:math:`\delta v = c\,\delta u - r_u` and :math:`\delta a = c\,\delta v - r_v` leaves

.. math:: \begin{pmatrix} K_u + c K_v + c^2 M_a & m_p\\ g_u & 0\end{pmatrix}
          \begin{pmatrix}\delta u\\ \delta p\end{pmatrix} =
          \begin{pmatrix} r_m + K_v r_u + M_a(c\,r_u + r_v)\\ r_g\end{pmatrix},

the size of the equilibrium Jacobian (``K = dm/du, dm/dv``, ``M_a = dm/da``).  The position
constraint makes the DAE index 3: positions and velocities are in the error test, ``a`` and ``p``
are not (they follow from u and v).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
import scipy.sparse.linalg as spla

__all__ = ["ReducedNewton", "factorise"]


class _SparseLU:
    """SuperLU factors of a sparse matrix, with the check that no pivot vanished."""

    def __init__(self, A):
        try:
            with np.errstate(divide="raise", over="raise", invalid="raise"):
                self.lu = spla.splu(A if A.format == "csc" else A.tocsc())
        except RuntimeError as exc:  # SuperLU: "Factor is exactly singular" (also for NaN entries)
            raise np.linalg.LinAlgError(str(exc)) from None
        d = self.lu.U.diagonal()
        if not np.all(np.isfinite(d)) or np.min(np.abs(d)) == 0.0:
            raise np.linalg.LinAlgError("singular sparse matrix")

    def solve(self, b):
        return self.lu.solve(np.asarray(b, dtype=float))


class _DenseLU:
    def __init__(self, A):
        with np.errstate(divide="raise", over="raise", invalid="raise"):
            self.lu = sla.lu_factor(A, check_finite=True)
        if not np.all(np.isfinite(self.lu[0])) or np.min(np.abs(np.diag(self.lu[0]))) == 0.0:
            raise np.linalg.LinAlgError("singular matrix")

    def solve(self, b):
        return sla.lu_solve(self.lu, b, check_finite=False)


def factorise(A):
    """LU factors of A with a ``solve(b)`` method: LAPACK for a dense array, SuperLU (COLAMD
    ordering) for a scipy sparse matrix.  Raises numpy.linalg.LinAlgError if a pivot vanishes."""
    return _SparseLU(A) if sps.issparse(A) else _DenseLU(A)


class ReducedNewton:
    """``factor`` / ``solve`` callbacks (controller signature ``fn(y, out, w, iw)``) of the reduced
    Newton matrix.  The problem gives ``matrix(y, c) -> (A, apply)``: the reduced matrix (dense or
    scipy sparse, ``nu + np`` square) and ``apply(r_u, r_v) = K_v r_u + M_a (c r_u + r_v)`` at the same state."""

    def __init__(self, matrix, nu: int, np_: int):
        self.matrix = matrix
        self.nu, self.np_ = nu, np_
        self._lu = None
        self._c = None
        self._apply = None
        self._key = None
        self.factorisations = 0

    def factor(self, y, cbuf, w=None, iw=None) -> int:
        c = float(cbuf[0])
        key = (c, y.tobytes())
        if key == self._key:
            return 1  # the controller re-enters with the matrix it already holds (chunked runs)
        self._key = None
        try:
            A, apply = self.matrix(y, c)
            lu = factorise(A)
        except (FloatingPointError, ValueError, ZeroDivisionError, RuntimeError, np.linalg.LinAlgError):
            return 0
        self._lu, self._c, self._apply = lu, c, apply
        self._key = key
        self.factorisations += 1
        return 1

    def solve(self, r, out, w=None, iw=None) -> int:
        nu, c = self.nu, self._c
        ru, rv, rm, rg = r[:nu], r[nu:2 * nu], r[2 * nu:3 * nu], r[3 * nu:]
        rhs = np.concatenate([rm + self._apply(ru, rv), rg])
        d = self._lu.solve(rhs)
        du = d[:nu]
        dv = c * du - ru
        da = c * dv - rv
        out[:nu] = du
        out[nu:2 * nu] = dv
        out[2 * nu:3 * nu] = da
        out[3 * nu:] = d[nu:]
        return 1

    def constraint_correction(self, g) -> np.ndarray:
        r"""Position correction :math:`\delta u` with :math:`g_u\,\delta u = -g` (and no momentum
        residual), from the factored matrix: a Newton step on the constraint alone."""
        nu = self.nu
        d = self._lu.solve(np.concatenate([np.zeros(nu), -np.asarray(g)]))
        return d[:nu]


r"""Band LU without pivoting (numba), for the Newton matrices of the time stepper.

Storage is *transposed* band: ``ab[j, ku + i - j]`` holds :math:`A_{ij}`, so that a column is
contiguous.  Rows and columns are permuted by ``pos`` (unknown index -> band position), which turns
the local couplings of a staggered grid -- and the wrap of a periodic one, folded -- into a band.

No pivoting: the BDF matrix :math:`cM - J` is dominated by its diagonal blocks (inertia :math:`c`,
viscosity); a pivot below 1e-300 or not finite returns False and the caller retries with a smaller
step.
"""

import math

import numba as nb


@nb.njit(cache=True)
def band_assemble(rows, cols, vals, nnz, pos, kl, ku, scale, diag, ab):
    """``ab = diag(diag) + scale J`` (J in COO form, duplicates summed), permuted by ``pos``."""
    n = ab.shape[0]
    for b in range(n):
        for a in range(ab.shape[1]):
            ab[b, a] = 0.0
    for k in range(n):
        b = pos[k]
        ab[b, ku] = diag[k]
    for k in range(nnz):
        i = pos[rows[k]]
        j = pos[cols[k]]
        ab[j, ku + i - j] += scale * vals[k]


@nb.njit(cache=True)
def band_lu(ab, kl, ku):
    """In-place LU of the band matrix; False on a vanishing or non-finite pivot."""
    n = ab.shape[0]
    for kk in range(n):
        piv = ab[kk, ku]
        if not (abs(piv) > 1e-300) or not math.isfinite(piv):
            return False
        imax = min(n - 1, kk + kl)
        jmax = min(n - 1, kk + ku)
        for i in range(kk + 1, imax + 1):
            lik = ab[kk, ku + i - kk] / piv
            ab[kk, ku + i - kk] = lik
            if lik != 0.0:
                for jj in range(kk + 1, jmax + 1):
                    ab[jj, ku + i - jj] -= lik * ab[jj, ku + kk - jj]
    return True


@nb.njit(cache=True)
def band_solve(ab, kl, ku, b):
    """Solve with the LU of :func:`band_lu`, in place (``b`` in band order)."""
    # column-oriented substitutions: the updates of one column are independent (no FMA chain)
    n = ab.shape[0]
    for kk in range(n):
        bk = b[kk]
        if bk != 0.0:
            for i in range(kk + 1, min(n - 1, kk + kl) + 1):
                b[i] -= ab[kk, ku + i - kk] * bk
    for jj in range(n - 1, -1, -1):
        bj = b[jj] / ab[jj, ku]
        b[jj] = bj
        if bj != 0.0:
            for i in range(max(0, jj - ku), jj):
                b[i] -= ab[jj, ku + i - jj] * bj


def bandwidth(rows, cols, pos) -> tuple[int, int]:
    """(kl, ku) of a COO pattern after the permutation ``pos``."""
    d = pos[rows] - pos[cols]
    return int(max(d.max(), 0)), int(max(-d.min(), 0))

r"""The semi-discrete slender dynamics: the problem :math:`\dot y = f(y)` posed by the slender model.

Equations (``eq:mass``, ``eq:momentum``; lengths :math:`h_0`, time :math:`\sqrt{\rho h_0^3/\gamma}`):

.. math::

    \partial_t A + (A v)' = 0, \qquad
    \partial_t v + \big(\tfrac12 v^2\big)' = -\bar p' + \frac{(\beta\,\mathrm{Oh}\,A v')'}{A},
    \qquad A = h^2,\quad \bar p = \frac{1}{2h}\frac{\delta \mathcal F}{\delta h}.

Discretisation (conservative, variational finite volumes): :math:`A_i` at cell centres, :math:`v_j`
at faces.  Every term is a generated kernel of the model (:func:`capelastic.models.slender`, kind
``"dynamics"``), derived with sympy from its energy and dissipation function:

* the cell pressure :math:`\bar p_i = \Delta z^{-1}\partial\mathcal F_d/\partial A_i` of the discrete
  free energy :math:`\mathcal F_d = \Delta z[\sum_i E(h_i) + \sum_j S(\bar h_j, \delta h_j/\Delta z)]`
  (``pc``, and ``pw`` next to the wall of the "paper" boundary; inputs the radii, derivatives with
  respect to A);
* the face force: advection as the gradient of the kinetic head :math:`k_i = (v_i^2 + v_{i+1}^2)/4`
  and the viscous force :math:`-(\bar A_j\Delta z)^{-1}\partial D_d/\partial v_j` of the discrete
  Rayleigh function :math:`D_d = \Delta z\sum_i \phi(A_i, (v_{i+1} - v_i)/\Delta z)` (``force``);
* the mass flux :math:`F_j = \bar A_j v_j` (``flux``), and the energies of the diagnostics;

each with its exact Jacobian, also from sympy.  With these choices the volume
:math:`\Delta z\sum A_i` is conserved to round-off and the semi-discrete energy
:math:`\mathcal F_d + K_d` decays exactly at the discrete dissipation rate :math:`2D_d`.

This module is generic in the law: the assembly loops below are compiled once (numba) and call the
kernels through the model's kernel table.  The problem callbacks (``cfunc`` of the problem ABI of
:mod:`capelastic.numerics.bdf2`) let the BDF2 controller run the whole step loop in compiled code.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..codegen.abi import PROBLEM_SIGNATURE, call_array
from ..codegen.contract import Layout
from ..numerics.banded import band_assemble, band_lu, band_solve, bandwidth

LAYOUT = Layout("the slender dynamics (capelastic.models.slender_dynamics)", [
    ("pc0", "array", 3, 1), ("pc", "array", 3, 4), ("pw0", "array", 3, 1), ("pw", "array", 3, 3),
    ("force", "array", 5, 6), ("flux", "array", 5, 6), ("e_cell", "array", 1, 1), ("e_face", "array", 2, 1),
    ("e_wall", "array", 2, 1), ("diss", "array", 3, 1), ("force0", "array", 5, 1), ("flux0", "array", 5, 1)])
K_PC0, K_PC, K_PW0, K_PW, K_FORCE, K_FLUX, K_ECELL, K_EFACE, K_EWALL, K_DISS, K_FORCE0, K_FLUX0 = range(12)

BOUNDARIES = ("periodic", "paper")
#: Diagnostics per step, in order.
DIAGNOSTICS = ("volume", "free_energy", "kinetic", "dissipation", "vmax")


# --------------------------------------------------------------------------- compiled assembly
# Every kernel has the array ABI (one call per sweep over the grid); ``par`` is the model's
# parameters followed by dz and Oh (the kind's own run-time parameters).

LAYOUT_PARAMS = ("dz", "Oh")


@nb.njit(cache=True)
def pressures(y, N, bc, AB, kt, par, PD, deriv):
    """Cell pressures into PD[0] (and with ``deriv`` their derivatives w.r.t. A of the neighbours
    (i-1, i, i+1) into PD[1:4]); for bc = 1 the symmetric ghost A_{-1} = A_0 folds into the centre
    and the last cell uses the wall stencil.  False if some A <= 0 or a pressure is not finite."""
    hh = np.empty(N)
    for i in range(N):
        if not (y[i] > 0.0):
            return False
        hh[i] = math.sqrt(y[i])
    X = np.empty((3, N))
    for i in range(N):
        if bc == 0:
            im = i - 1 if i > 0 else N - 1
            ip = i + 1 if i < N - 1 else 0
        else:
            im = i - 1 if i > 0 else 0
            ip = i + 1 if i < N - 1 else N - 1
        X[0, i] = hh[im]
        X[1, i] = hh[i]
        X[2, i] = hh[ip]
    if deriv:
        call_array(kt[K_PC], X.ctypes, N, par.ctypes, PD.ctypes)
    else:
        call_array(kt[K_PC0], X.ctypes, N, par.ctypes, PD.ctypes)
    if bc == 1:
        if deriv:
            PD[2, 0] += PD[1, 0]  # ghost = A_0
            PD[1, 0] = 0.0
        Xw = np.empty((3, 1))
        Xw[0, 0] = hh[N - 2]
        Xw[1, 0] = hh[N - 1]
        Xw[2, 0] = math.sqrt(AB)
        o = np.empty((3, 1))
        call_array(kt[K_PW] if deriv else kt[K_PW0], Xw.ctypes, 1, par.ctypes, o.ctypes)
        PD[0, N - 1] = o[0, 0]
        if deriv:
            PD[1, N - 1] = o[1, 0]
            PD[2, N - 1] = o[2, 0]
            PD[3, N - 1] = 0.0
    for i in range(N):
        if not math.isfinite(PD[0, i]):
            return False
    return True


@nb.njit(cache=True)
def _cell_flux(y, N, bc, kt, par, out, deriv):
    # mass balance of every cell: inputs (A_l, A_c, A_r, v_left face, v_right face)
    X = np.empty((5, N))
    for i in range(N):
        if bc == 0:
            il = i - 1 if i > 0 else N - 1
            ir = i + 1 if i < N - 1 else 0
            jr = ir
        else:
            il = i - 1 if i > 0 else 0
            ir = i + 1 if i < N - 1 else N - 1
            jr = i + 1
        X[0, i] = y[il]
        X[1, i] = y[i]
        X[2, i] = y[ir]
        X[3, i] = y[N + i]
        X[4, i] = y[N + jr]
    call_array(kt[K_FLUX] if deriv else kt[K_FLUX0], X.ctypes, N, par.ctypes, out.ctypes)


@nb.njit(cache=True)
def _interior_faces(N, nv, bc):
    # the faces that carry a momentum equation (all, or all but the two walls)
    if bc == 0:
        return np.arange(nv)
    return np.arange(1, N)


@nb.njit(cache=True)
def _face_force(y, N, nv, bc, kt, par, faces, out, deriv):
    m = faces.size
    X = np.empty((5, m))
    for q in range(m):
        j = faces[q]
        l, r, jm, jp = _faces(j, N, bc)
        X[0, q] = y[l]
        X[1, q] = y[r]
        X[2, q] = y[N + jm]
        X[3, q] = y[N + j]
        X[4, q] = y[N + jp]
    call_array(kt[K_FORCE] if deriv else kt[K_FORCE0], X.ctypes, m, par.ctypes, out.ctypes)


@nb.njit(cache=True)
def _faces(j, N, bc):
    # cells left/right of face j and neighbouring faces
    if bc == 0:
        l = j - 1 if j > 0 else N - 1
        jm = j - 1 if j > 0 else N - 1
        jp = j + 1 if j < N - 1 else 0
    else:
        l = j - 1
        jm = j - 1
        jp = j + 1
    return l, j, jm, jp


@nb.njit(cache=True)
def rhs(y, f, N, nv, bc, AB, kt, par, PD):
    """f = dy/dt of the semi-discrete equations (periodic: with the momentum multiplier of
    :func:`conserve_momentum`); False if some A <= 0 or a value is not finite."""
    if not rhs_plain(y, f, N, nv, bc, AB, kt, par, PD):
        return False
    if bc == 0:
        conserve_momentum(y, f, N)
    return True


@nb.njit(cache=True)
def rhs_plain(y, f, N, nv, bc, AB, kt, par, PD):
    """The finite-volume right-hand side without the momentum multiplier."""
    if not pressures(y, N, bc, AB, kt, par, PD, False):
        return False
    dz = par[par.size - 2]
    fl = np.empty((1, N))
    _cell_flux(y, N, bc, kt, par, fl, False)
    for i in range(N):
        f[i] = fl[0, i]
    faces = _interior_faces(N, nv, bc)
    fo = np.empty((1, faces.size))
    _face_force(y, N, nv, bc, kt, par, faces, fo, False)
    for j in range(nv):
        f[N + j] = 0.0
    for q in range(faces.size):
        j = faces[q]
        l, r, jm, jp = _faces(j, N, bc)
        f[N + j] = -(PD[0, r] - PD[0, l]) / dz + fo[0, q]
    for k in range(N + nv):
        if not math.isfinite(f[k]):
            return False
    return True


@nb.njit(cache=True)
def momentum_rate(y, f, N):
    """(dP/dt, S) on a periodic domain: P = sum_j Abar_j v_j (per dz), S = sum_j Abar_j."""
    S = 0.0
    dP = 0.0
    for j in range(N):
        jm = j - 1 if j > 0 else N - 1
        S += 0.5 * (y[jm] + y[j])
        dP += 0.5 * (f[jm] + f[j]) * y[N + j] + 0.5 * (y[jm] + y[j]) * f[N + j]
    return dP, S


@nb.njit(cache=True)
def conserve_momentum(y, f, N):
    """Periodic domains: add the uniform acceleration lambda = -(dP/dt)/S that makes the
    semi-discrete total momentum exactly constant.

    The face-area-weighted pressure force does not telescope, so the plain scheme changes
    P = dz sum_j Abar_j v_j at O(dz^2); from a random start this left a uniform drift that never
    decayed.  lambda is the Lagrange multiplier of the momentum invariant in the kinetic-energy
    metric (a uniform force): it does no work when P = 0 (the energy law stays exact for a thread at
    rest in the mean) and vanishes on every non-uniform Fourier mode of the linearisation about the
    cylinder (the spectrum is unchanged).  The Jacobian leaves out its O(dz^2) rank-one part
    (simplified Newton)."""
    dP, S = momentum_rate(y, f, N)
    lam = -dP / S
    for j in range(N):
        f[N + j] += lam


@nb.njit(cache=True)
def jacobian(y, N, nv, bc, AB, kt, par, rows, cols, vals, PD):
    """Jacobian df/dy in COO form (duplicates are summed); returns nnz (-1 for an invalid state)."""
    if not pressures(y, N, bc, AB, kt, par, PD, True):
        return -1
    dz = par[par.size - 2]
    fl = np.empty((6, N))
    _cell_flux(y, N, bc, kt, par, fl, True)
    k = 0
    for i in range(N):
        if bc == 0:
            il = i - 1 if i > 0 else N - 1
            ir = i + 1 if i < N - 1 else 0
            jl = i
            jr = ir
            has_l = True
            has_r = True
        else:
            il = i - 1
            ir = i + 1
            jl = i
            jr = i + 1
            has_l = i > 0
            has_r = i < N - 1
        rows[k] = i; cols[k] = i; vals[k] = fl[2, i]; k += 1  # noqa: E702
        if has_l:
            rows[k] = i; cols[k] = il; vals[k] = fl[1, i]; k += 1  # noqa: E702
            rows[k] = i; cols[k] = N + jl; vals[k] = fl[4, i]; k += 1  # noqa: E702
        if has_r:
            rows[k] = i; cols[k] = ir; vals[k] = fl[3, i]; k += 1  # noqa: E702
            rows[k] = i; cols[k] = N + jr; vals[k] = fl[5, i]; k += 1  # noqa: E702
    faces = _interior_faces(N, nv, bc)
    fo = np.empty((6, faces.size))
    _face_force(y, N, nv, bc, kt, par, faces, fo, True)
    for q in range(faces.size):
        j = faces[q]
        l, r, jm, jp = _faces(j, N, bc)
        row = N + j
        if bc == 0:
            lm = l - 1 if l > 0 else N - 1
            rp = r + 1 if r < N - 1 else 0
        else:
            lm = l - 1 if l > 0 else 0
            rp = r + 1 if r < N - 1 else N - 1
        # pressure gradient -(P_r - P_l)/dz
        if not (bc == 1 and r == N - 1):
            rows[k] = row; cols[k] = rp; vals[k] = -PD[3, r] / dz; k += 1  # noqa: E702
        rows[k] = row; cols[k] = r; vals[k] = -PD[2, r] / dz; k += 1  # noqa: E702
        rows[k] = row; cols[k] = l; vals[k] = -PD[1, r] / dz; k += 1  # noqa: E702
        rows[k] = row; cols[k] = r; vals[k] = PD[3, l] / dz; k += 1  # noqa: E702
        rows[k] = row; cols[k] = l; vals[k] = PD[2, l] / dz; k += 1  # noqa: E702
        if not (bc == 1 and l == 0):
            rows[k] = row; cols[k] = lm; vals[k] = PD[1, l] / dz; k += 1  # noqa: E702
        rows[k] = row; cols[k] = l; vals[k] = fo[1, q]; k += 1  # noqa: E702
        rows[k] = row; cols[k] = r; vals[k] = fo[2, q]; k += 1  # noqa: E702
        rows[k] = row; cols[k] = N + jm; vals[k] = fo[3, q]; k += 1  # noqa: E702
        rows[k] = row; cols[k] = N + j; vals[k] = fo[4, q]; k += 1  # noqa: E702
        rows[k] = row; cols[k] = N + jp; vals[k] = fo[5, q]; k += 1  # noqa: E702
    return k


def max_nnz(N: int, nv: int) -> int:
    return 5 * N + 11 * nv + 8


@nb.njit(cache=True)
def diagnostics(y, N, nv, bc, AB, kt, par, out):
    """out = (volume, free energy, kinetic energy, dissipation rate, max|v|), per pi (units of
    pi h0^3, pi gamma h0^2, pi gamma h0^2 / time)."""
    dz = par[par.size - 2]
    vol = 0.0
    for i in range(N):
        vol += y[i]
    Xc = np.empty((1, N))
    for i in range(N):
        Xc[0, i] = y[i]
    oc = np.empty((1, N))
    call_array(kt[K_ECELL], Xc.ctypes, N, par.ctypes, oc.ctypes)
    el = 0.0
    for i in range(N):
        el += oc[0, i]
    # surface energy on the faces between cells (plus, for bc = 1, the half face at z = 0 and the wall)
    nf = N if bc == 0 else N - 1
    Xf = np.empty((2, nf + 1))
    kin = 0.0
    for q in range(nf):
        j = q if bc == 0 else q + 1
        l = j - 1 if j > 0 else N - 1
        Xf[0, q] = y[l]
        Xf[1, q] = y[j]
        kin += 0.25 * (y[l] + y[j]) * y[N + j] * y[N + j]
    Xf[0, nf] = y[0]
    Xf[1, nf] = y[0]
    of = np.empty((1, nf + 1))
    call_array(kt[K_EFACE], Xf.ctypes, nf + 1, par.ctypes, of.ctypes)
    sf = 0.0
    for q in range(nf):
        sf += of[0, q]
    if bc == 1:
        sf += 0.5 * of[0, nf]  # the half face at the symmetry plane z = 0
        Xw = np.empty((2, 1))
        Xw[0, 0] = y[N - 1]
        Xw[1, 0] = AB
        ow = np.empty((1, 1))
        call_array(kt[K_EWALL], Xw.ctypes, 1, par.ctypes, ow.ctypes)
        sf += ow[0, 0]
    Xd = np.empty((3, N))
    for i in range(N):
        jr = i + 1
        if bc == 0 and jr == N:
            jr = 0
        Xd[0, i] = y[i]
        Xd[1, i] = y[N + i]
        Xd[2, i] = y[N + jr]
    od = np.empty((1, N))
    call_array(kt[K_DISS], Xd.ctypes, N, par.ctypes, od.ctypes)
    diss = 0.0
    for i in range(N):
        diss += od[0, i]
    vmax = 0.0
    for j in range(nv):
        a = abs(y[N + j])
        if a > vmax:
            vmax = a
    out[0] = vol * dz
    out[1] = (sf + el) * dz
    out[2] = kin * dz
    out[3] = diss * dz
    out[4] = vmax


# --------------------------------------------------------------------------- problem callbacks
# Workspace layout.  iw: [0] len(iw), [1] len(w), [2] N, [3] nv, [4] bc, [5] kl, [6] ku, [7] len(par),
# [8..19] kernel table, [20 .. 20+n) band positions pos, then rows[m], cols[m] (COO scratch).
# w: [0] AB, [1 .. 1+npar) par (with dz, Oh), then ab (n x (kl+ku+1)), vals[m], PD (4 x N), and two
# scratch vectors of n (the diagonal of c M, the permuted right-hand side).
_IH = 20


@nb.njit(cache=True)
def _unpack(wp, iwp):
    iw = nb.carray(iwp, (2,))
    niw = iw[0]
    nw = iw[1]
    iw = nb.carray(iwp, (niw,))
    w = nb.carray(wp, (nw,))
    N, nv, bc, kl, ku, npar = iw[2], iw[3], iw[4], iw[5], iw[6], iw[7]
    n = N + nv
    m = 5 * N + 11 * nv + 8
    kt = iw[8:20]
    pos = iw[_IH:_IH + n]
    rows = iw[_IH + n:_IH + n + m]
    cols = iw[_IH + n + m:_IH + n + 2 * m]
    par = w[1:1 + npar]
    o = 1 + npar
    nb_ = kl + ku + 1
    ab = w[o:o + n * nb_].reshape((n, nb_))
    o += n * nb_
    vals = w[o:o + m]
    o += m
    PD = w[o:o + 4 * N].reshape((4, N))
    o += 4 * N
    s1 = w[o:o + n]
    s2 = w[o + n:o + 2 * n]
    return w[0], N, nv, bc, kl, ku, kt, pos, rows, cols, par, ab, vals, PD, s1, s2


@nb.cfunc(PROBLEM_SIGNATURE, cache=True)
def cb_rhs(yp, outp, wp, iwp):
    AB, N, nv, bc, kl, ku, kt, pos, rows, cols, par, ab, vals, PD, s1, s2 = _unpack(wp, iwp)
    n = N + nv
    y = nb.carray(yp, (n,))
    f = nb.carray(outp, (n,))
    return 1 if rhs(y, f, N, nv, bc, AB, kt, par, PD) else 0


@nb.cfunc(PROBLEM_SIGNATURE, cache=True)
def cb_factor(yp, cp, wp, iwp):
    # LU of c I - J(y) into the band storage of the workspace (c = cp[0])
    AB, N, nv, bc, kl, ku, kt, pos, rows, cols, par, ab, vals, PD, s1, s2 = _unpack(wp, iwp)
    n = N + nv
    y = nb.carray(yp, (n,))
    c = nb.carray(cp, (1,))[0]
    nnz = jacobian(y, N, nv, bc, AB, kt, par, rows, cols, vals, PD)
    if nnz < 0:
        return 0
    for k in range(n):
        s1[k] = c
    band_assemble(rows, cols, vals, nnz, pos, kl, ku, -1.0, s1, ab)
    return 1 if band_lu(ab, kl, ku) else 0


@nb.cfunc(PROBLEM_SIGNATURE, cache=True)
def cb_solve(bp, outp, wp, iwp):
    AB, N, nv, bc, kl, ku, kt, pos, rows, cols, par, ab, vals, PD, s1, s2 = _unpack(wp, iwp)
    n = N + nv
    b = nb.carray(bp, (n,))
    for k in range(n):
        s2[pos[k]] = b[k]
    band_solve(ab, kl, ku, s2)
    for k in range(n):
        b[k] = s2[pos[k]]
    return 1


@nb.cfunc(PROBLEM_SIGNATURE, cache=True)
def cb_diagnostics(yp, outp, wp, iwp):
    AB, N, nv, bc, kl, ku, kt, pos, rows, cols, par, ab, vals, PD, s1, s2 = _unpack(wp, iwp)
    y = nb.carray(yp, (N + nv,))
    out = nb.carray(outp, (5,))
    diagnostics(y, N, nv, bc, AB, kt, par, out)
    return 1


@nb.cfunc(PROBLEM_SIGNATURE, cache=True)
def cb_project(yp, ynp, wp, iwp):
    # Periodic domains: restore the total momentum dz sum_j Abar_j v_j of the last accepted state
    # (Abar_j = (A_{j-1} + A_j)/2, the face areas of the kinetic energy K_d).  The semi-discrete
    # scheme conserves it only to O(dz^2) (the pressure force Abar_j (pbar_j - pbar_{j-1}) does
    # not telescope), which left a uniform drift that never decayed.  The correction is the
    # orthogonal projection in the kinetic-energy metric onto {P = P_n}: a uniform shift of v, which
    # does no work on a thread at rest in the mean (it lowers K_d).  No-op for the "paper" domain
    # (its wall takes momentum).
    AB, N, nv, bc, kl, ku, kt, pos, rows, cols, par, ab, vals, PD, s1, s2 = _unpack(wp, iwp)
    if bc != 0:
        return 0
    n = N + nv
    y = nb.carray(yp, (n,))
    yn = nb.carray(ynp, (n,))
    S = 0.0
    P = 0.0
    Pn = 0.0
    for j in range(N):
        jm = j - 1 if j > 0 else N - 1
        a = 0.5 * (y[jm] + y[j])
        S += a
        P += a * y[N + j]
        Pn += 0.5 * (yn[jm] + yn[j]) * yn[N + j]
    c = (P - Pn) / S
    for j in range(N):
        y[N + j] -= c
    return 1


# --------------------------------------------------------------------------- the problem object
class SlenderDynamics:
    r"""Grid, unknowns and operators of the semi-discrete slender equations on one domain.

    Unknowns :math:`y = [A_0..A_{N-1}, v_0..v_{nv-1}]` (:math:`A = h^2` at cell centres, v at faces).
    ``boundary = "periodic"`` on [0, L) (nv = N, face j between cells j-1 and j, indices mod N);
    ``"paper"`` the paper's Fig. 1 set-up on [0, L] (nv = N + 1, v_0 = v_N = 0, symmetry at z = 0,
    h = h_b at z = L).  Mass matrix M = I.
    """

    def __init__(self, model, length: float, n: int, boundary: str, Oh: float = 0.0):
        from .base import finite

        length = finite("length", length, 0.0)
        if boundary not in BOUNDARIES:
            raise ValueError(f"boundary={boundary!r} must be one of {BOUNDARIES}")
        try:
            ni = int(n)
        except (TypeError, ValueError):
            raise ValueError(f"n={n!r} cells must be an integer >= 8") from None
        if ni != n or ni < 8:
            raise ValueError(f"n={n!r} cells is outside the admissible range: an integer n >= 8")
        self.model = model
        self.length = length
        self.N = N = ni
        self.boundary = boundary
        self.bc = 0 if boundary == "periodic" else 1
        self.nv = N if self.bc == 0 else N + 1
        self.dz = length / N
        # the stencils divide by up to dz^3 (the Jacobian of the curvature): beyond that the
        # operators are not finite numbers
        dz_min = np.finfo(float).tiny ** (1 / 3) * 1e3
        if not self.dz > dz_min:
            raise ValueError(f"length={length!r} with n={n} cells gives a cell size {self.dz:.3g} outside the "
                             f"admissible range length/n > {dz_min:.1e} (the discrete operators overflow)")
        self.hB = model.base_radius
        self.AB = self.hB ** 2
        self.Oh = float(Oh)
        self.zc = (np.arange(N) + 0.5) * self.dz
        self.zf = np.arange(self.nv) * self.dz
        self.kt = model.kernel_table(LAYOUT, "dynamics")
        self.par = model.par
        self.n = N + self.nv
        self._PD = np.zeros((4, N))
        self._band_order()
        self.mass = np.ones(self.n)
        #: components of the steady-state test (the velocities) and of the conserved sum (the volume)
        self.steady_mask = np.r_[np.zeros(N, np.int64), np.ones(self.nv, np.int64)]
        self.volume_mask = np.r_[np.ones(N, np.int64), np.zeros(self.nv, np.int64)]

    def _band_order(self):
        N, nv = self.N, self.nv
        # interleave v_j (2j) and A_i (2i+1): local couplings become a band of width 3
        ring = np.empty(N + nv, dtype=np.int64)
        ring[:N] = 2 * np.arange(N) + 1
        ring[N:] = 2 * np.arange(nv)
        if self.bc == 0:
            # fold the ring (0, M-1, 1, M-2, ...) so that the periodic wrap stays within a band
            M = N + nv
            ring = np.where(ring < M / 2, 2 * ring, 2 * (M - 1 - ring) + 1)
        self.pos = np.ascontiguousarray(ring)
        y = self.uniform_state()
        y[N:] = 1e-3  # generic pattern (v = 0 would hide structural entries)
        r, c, _ = self.jacobian_coo(y)
        self.kl, self.ku = bandwidth(r, c, self.pos)

    def uniform_state(self) -> np.ndarray:
        y = np.zeros(self.n)
        y[: self.N] = self.AB
        return y

    # ------------------------------------------------------------------ Python-level operators
    def parx(self, Oh=None) -> np.ndarray:
        """The kernels' parameters: the model's, then dz and Oh."""
        return np.ascontiguousarray(np.r_[self.par, self.dz, self.Oh if Oh is None else float(Oh)])

    def rhs(self, y, Oh=None) -> np.ndarray:
        f = np.zeros(self.n)
        ok = rhs(np.ascontiguousarray(y, float), f, self.N, self.nv, self.bc, self.AB, self.kt, self.parx(Oh),
                 self._PD)
        if not ok:
            raise ValueError("state outside the domain of the equations (h^2 <= 0 or non-finite pressure)")
        return f

    def jacobian_coo(self, y, Oh=None):
        m = max_nnz(self.N, self.nv)
        rows = np.zeros(m, dtype=np.int64)
        cols = np.zeros(m, dtype=np.int64)
        vals = np.zeros(m)
        nnz = jacobian(np.ascontiguousarray(y, float), self.N, self.nv, self.bc, self.AB, self.kt, self.parx(Oh),
                       rows, cols, vals, self._PD)
        if nnz < 0:
            raise ValueError("state outside the domain of the equations (h^2 <= 0)")
        return rows[:nnz], cols[:nnz], vals[:nnz]

    def jacobian_dense(self, y, Oh=None, *, momentum: bool = True) -> np.ndarray:
        r"""The exact Jacobian of :meth:`rhs` (dense).  ``jacobian_coo`` (the banded Newton matrix
        of the time stepper) leaves out the rank-one part of the periodic momentum multiplier,
        ``1_v (grad lambda)^T`` with :math:`\lambda = -\dot P/S`, which is O(dz^2); it is added here
        unless ``momentum=False``."""
        r, c, v = self.jacobian_coo(y, Oh)
        J = np.zeros((self.n, self.n))
        np.add.at(J, (r, c), v)
        if momentum and self.bc == 0:
            J += self._momentum_rank_one(np.asarray(y, float), J, Oh)
        return J

    def _momentum_rank_one(self, y, J0, Oh):
        N = self.N
        f0 = np.zeros(self.n)
        rhs_plain(np.ascontiguousarray(y), f0, N, self.nv, self.bc, self.AB, self.kt, self.parx(Oh), self._PD)
        A, v = y[:N], y[N:]
        jm = np.roll(np.arange(N), 1)
        Abar = 0.5 * (A[jm] + A)
        S = Abar.sum()
        dP = np.sum(0.5 * (f0[jm] + f0[:N]) * v + Abar * f0[N:])
        # gradient of dP = sum_j (f0_A[j-1] + f0_A[j])/2 v_j + Abar_j f0_v[j] and of S
        g = (0.5 * (J0[jm] + J0[:N]) * v[:, None]).sum(axis=0) + (Abar[:, None] * J0[N:]).sum(axis=0)
        g[N:] += 0.5 * (f0[jm] + f0[:N])
        fv = f0[N:]
        g[:N] += 0.5 * (fv + fv[(np.arange(N) + 1) % N])  # d Abar_j / d A_i = 1/2 for j = i, i + 1
        gS = np.zeros(self.n)
        gS[:N] = 1.0
        glam = -g / S + dP / S**2 * gS
        out = np.zeros((self.n, self.n))
        out[N:] = glam[None, :]
        return out

    def diagnostics(self, y, Oh=None) -> np.ndarray:
        out = np.zeros(5)
        diagnostics(np.ascontiguousarray(y, float), self.N, self.nv, self.bc, self.AB, self.kt, self.parx(Oh), out)
        return out

    def pressure(self, y) -> np.ndarray:
        """Cell pressures pbar_i (the discrete ``eq:momentum`` driving term)."""
        PD = np.zeros((4, self.N))
        if not pressures(np.ascontiguousarray(y, float), self.N, self.bc, self.AB, self.kt, self.parx(), PD, False):
            raise ValueError("state outside the domain of the equations (h^2 <= 0)")
        return PD[0].copy()

    # ------------------------------------------------------------------ compiled callbacks
    def workspace(self, Oh: float):
        """(w, iw) of the problem callbacks (see the layout comment above)."""
        N, nv, n = self.N, self.nv, self.n
        m = max_nnz(N, nv)
        parx = self.parx(Oh)
        npar = parx.size
        niw = _IH + n + 2 * m
        nw = 1 + npar + n * (self.kl + self.ku + 1) + m + 4 * N + 2 * n
        iw = np.zeros(niw, dtype=np.int64)
        iw[:8] = [niw, nw, N, nv, self.bc, self.kl, self.ku, npar]
        iw[8:20] = self.kt
        iw[_IH:_IH + n] = self.pos
        w = np.zeros(nw)
        w[0] = self.AB
        w[1:1 + npar] = parx
        return w, iw

    @staticmethod
    def callbacks() -> tuple[int, int, int, int, int]:
        """Addresses of the compiled callbacks (rhs, factor, solve, diagnostics, project)."""
        return cb_rhs.address, cb_factor.address, cb_solve.address, cb_diagnostics.address, cb_project.address

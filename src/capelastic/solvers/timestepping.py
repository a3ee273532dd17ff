r"""Time stepping of the nonlinear slender equations (``eq:mass``, ``eq:momentum``).

Equations (dimensionless: lengths :math:`h_0`, time :math:`\sqrt{\rho h_0^3/\gamma}`,
:math:`\mathrm{Oh} = \eta/\sqrt{\rho\gamma h_0}`, :math:`\alpha = \gamma/(\mu h_0)`):

.. math::

    \partial_t A + (A v)' = 0, \qquad
    \partial_t v + \big(\tfrac12 v^2\big)' = -\bar p' + 3\,\mathrm{Oh}\,\frac{(A v')'}{A},
    \qquad A = h^2,\quad \bar p = \frac{1}{2h}\frac{\delta \mathcal F}{\delta h}
    = \kappa + \frac{E'(h)}{2h},

with the full curvature :math:`\kappa = 1/(h\sqrt{1+h'^2}) - h''/(1+h'^2)^{3/2}` and the material's
:math:`E(h) = [w(h) + \tfrac32 h^2]/\alpha`.

Discretisation (conservative, variational finite volumes): :math:`A_i` at cell centres, :math:`v_j`
at faces.  The discrete free energy

.. math:: \mathcal F_d = \Delta z\Big[\sum_i E(h_i) + \sum_j s\big(\tfrac{h_{j-1}+h_j}2,
          \tfrac{h_j - h_{j-1}}{\Delta z}\big)\Big],\qquad s(h, h') = 2h\sqrt{1+h'^2},

defines the cell pressure :math:`\bar p_i = \Delta z^{-1}\,\partial\mathcal F_d/\partial A_i`
(derived and differentiated with sympy, compiled by numba); the mass flux is
:math:`F_j = \tfrac12(A_{j-1}+A_j) v_j`, the advection the gradient of
:math:`k_i = (v_i^2 + v_{i+1}^2)/4`.  With these choices volume :math:`\Delta z\sum A_i` is
conserved to round-off and the semi-discrete energy :math:`\mathcal F_d + K_d` decays exactly at
the discrete viscous dissipation rate.  Time: variable-step BDF2 (L-stable, second order) with a
Milne-device error estimate against a Hermite predictor, Newton iterations with the analytic
(sympy) Jacobian and banded LU (periodic domains folded into a band).  The integrator loop runs in
numba; Python only handles output, checkpoints, wall time and progress.
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import numpy as np
import sympy as sp

from .. import codegen
from ..errors import CheckpointError, ConvergenceError
from ..models import register_kernel_kind
from .dispersion import check_Oh

__all__ = ["evolve", "read_evolution", "BOUNDARIES"]

BOUNDARIES = ("periodic", "paper")
_TEMPLATE = Path(__file__).with_name("_timestepping_template.py")
_KIND = "dynamics"
_STATUS = {0: "max_steps", 1: "t_end", 2: "steady", 3: "snapshot", -1: "step_underflow"}
#: Minimum number of cells per wavelength of a requested perturbation mode.
MIN_CELLS_PER_WAVELENGTH = 8


# --------------------------------------------------------------------------- sympy kernels
def _build_dynamics(model):
    r"""Kernels of the discrete pressure :math:`\bar p_i = \partial_{A_i}\mathcal F_d/\Delta z`."""
    from ..models._slender import h, hp

    hL, hC, hR, hB, dz, hm, g = sp.symbols("hL hC hR hB dz hm g", real=True)
    s = model.energy.surface.slender_density(h, hp, model.par_symbols[0])
    s_fun = lambda a, b: s.subs({h: a, hp: b}, simultaneous=True)  # noqa: E731
    E = model.E_expr
    E1 = sp.diff(E, h).subs(h, hC)
    # Derivatives w.r.t. the centre value of the face terms joining it to its neighbours
    left = sp.diff(s_fun((hL + hC) / 2, (hC - hL) / dz), hC)
    right = sp.diff(s_fun((hC + hR) / 2, (hR - hC) / dz), hC)
    # last cell before the wall h = hB at distance dz/2: half-weight face term
    wall = sp.diff(s_fun((hC + hB) / 2, 2 * (hB - hC) / dz) / 2, hC)
    pic = (left + right + E1) / (2 * hC)
    pir = (left + wall + E1) / (2 * hC)
    K = codegen.Kernel
    return [
        K("pic0", pic, (hL, hC, hR, dz)),
        K("pir0", pir, (hL, hC, hB, dz)),
        K("pic", (pic, sp.diff(pic, hL), sp.diff(pic, hC), sp.diff(pic, hR)), (hL, hC, hR, dz)),
        K("pir", (pir, sp.diff(pir, hL), sp.diff(pir, hC)), (hL, hC, hB, dz)),
        K("surf", s.subs({h: hm, hp: g}, simultaneous=True), (hm, g)),
        K("Eh", E, (h,)),
    ]


register_kernel_kind(_KIND, ("pic0", "pir0", "pic", "pir", "surf", "Eh"), _build_dynamics, templates=(_TEMPLATE,))


# --------------------------------------------------------------------------- discretisation
class _Discretisation:
    """Grid, unknown layout and band ordering of the finite-volume slender equations."""

    def __init__(self, model, length, n, boundary):
        length = float(length)
        if not (math.isfinite(length) and length > 0):
            raise ValueError(f"length={length!r} is outside the admissible range 0 < length < inf")
        if boundary not in BOUNDARIES:
            raise ValueError(f"boundary={boundary!r} must be one of {BOUNDARIES}")
        n = int(n)
        if n < 8:
            raise ValueError(f"n={n!r} cells is outside the admissible range n >= 8")
        self.model = model
        self.length = length
        self.N = n
        self.boundary = boundary
        self.bc = 0 if boundary == "periodic" else 1
        self.nv = n if self.bc == 0 else n + 1
        self.dz = length / n
        self.hB = model.base_radius
        self.zc = (np.arange(n) + 0.5) * self.dz
        self.zf = np.arange(self.nv) * self.dz
        self.k = model.kernels(_KIND)
        self.par = model.par
        self._band_order()

    def _band_order(self):
        N, nv = self.N, self.nv
        # interleave v_j (2j) and A_i (2i+1): local couplings become a band of width 3
        ring = np.empty(N + nv, dtype=np.int64)
        ring[:N] = 2 * np.arange(N) + 1
        ring[N:] = 2 * np.arange(nv)
        if self.bc == 0:
            # fold the ring (0, M-1, 1, M-2, ...) so that the periodic wrap stays within a band
            M = N + nv
            fold = np.where(ring < M / 2, 2 * ring, 2 * (M - 1 - ring) + 1)
            ring = fold
        self.pos = np.ascontiguousarray(ring)
        y = self.uniform_state()
        y[self.N:] = 1e-3  # generic pattern (v = 0 would hide structural entries)
        r, c, _ = self.jacobian_coo(y, 1.0)
        d = self.pos[r] - self.pos[c]
        self.kl = int(max(d.max(), 0))
        self.ku = int(max(-d.min(), 0))

    def uniform_state(self):
        y = np.zeros(self.N + self.nv)
        y[: self.N] = self.hB**2
        return y

    def _work(self):
        N = self.N
        return [np.zeros(N) for _ in range(5)]

    def rhs(self, y, Oh):
        f = np.zeros_like(y)
        ok = self.k.ce_rhs(np.ascontiguousarray(y, float), self.N, self.nv, self.bc, self.dz, float(Oh), self.hB,
                           self.par, f, *self._work())
        if not ok:
            raise ValueError("state outside the domain of the equations (h^2 <= 0 or non-finite pressure)")
        return f

    def jacobian_coo(self, y, Oh):
        m = 5 * self.N + 14 * self.nv + 8
        rows = np.zeros(m, dtype=np.int64)
        cols = np.zeros(m, dtype=np.int64)
        vals = np.zeros(m)
        nnz = self.k.ce_jac(np.ascontiguousarray(y, float), self.N, self.nv, self.bc, self.dz, float(Oh), self.hB,
                            self.par, rows, cols, vals, *self._work())
        if nnz < 0:
            raise ValueError("state outside the domain of the equations (h^2 <= 0)")
        return rows[:nnz], cols[:nnz], vals[:nnz]

    def jacobian_dense(self, y, Oh):
        r, c, v = self.jacobian_coo(y, Oh)
        J = np.zeros((y.size, y.size))
        np.add.at(J, (r, c), v)
        return J

    def diagnostics(self, y, Oh):
        out = np.zeros(5)
        self.k.ce_diagnostics(np.ascontiguousarray(y, float), self.N, self.nv, self.bc, self.dz, float(Oh), self.hB,
                              self.par, out)
        return out

    def pressure(self, y):
        """Cell pressures pbar_i (the discrete ``eq:momentum`` driving term)."""
        P, a, b, c, hw = self._work()
        for i in range(self.N):
            hw[i] = math.sqrt(y[i])
        self.k.ce_pressure(hw, self.N, self.bc, self.dz, self.hB, self.par, P, a, b, c)
        return P


# --------------------------------------------------------------------------- initial data
def _initial_state(disc, amplitude, mode, seed, initial):
    N, hb = disc.N, disc.hB
    y = disc.uniform_state()
    A0 = hb**2
    if initial is not None:
        try:
            z, hh, vv = (np.asarray(a, dtype=float) for a in initial)
        except (TypeError, ValueError):
            raise ValueError("initial must be a tuple (z, h, v) of arrays") from None
        if z.ndim != 1 or hh.shape != z.shape or vv.shape != z.shape or z.size < 2:
            raise ValueError(f"initial=(z, h, v): three 1-D arrays of equal length >= 2, got shapes "
                             f"{z.shape}, {hh.shape}, {vv.shape}")
        if not (np.all(np.isfinite(hh)) and np.all(hh > 0) and np.all(np.isfinite(vv))):
            raise ValueError("initial profile h must be positive and finite, v finite")
        if np.any(np.diff(z) <= 0):
            raise ValueError("initial z must be strictly increasing")
        period = disc.length if disc.bc == 0 else None
        y[:N] = np.interp(disc.zc, z, hh, period=period) ** 2
        v = np.interp(disc.zf, z, vv, period=period)
        if disc.bc == 1:
            v[0] = v[-1] = 0.0
        y[N:] = v
        return y
    a = float(amplitude)
    if not (math.isfinite(a) and 0 <= a < 1):
        raise ValueError(f"amplitude={amplitude!r} is outside the admissible range 0 <= amplitude < 1")
    # wavenumber of mode k: periodic 2 pi k / L; paper pi k / L (cos satisfies h' = 0 at z = 0)
    base = (2 * np.pi if disc.bc == 0 else np.pi) / disc.length
    if mode is not None:
        k = int(mode)
        if k < 1 or k != mode:
            raise ValueError(f"mode={mode!r} must be a positive integer")
        cells = 2 * np.pi / (k * base) / disc.dz
        if cells < MIN_CELLS_PER_WAVELENGTH:
            raise ValueError(
                f"n={N} is too coarse for mode={k}: {cells:.3g} cells per wavelength, need at least "
                f"{MIN_CELLS_PER_WAVELENGTH} (use n >= {int(math.ceil(MIN_CELLS_PER_WAVELENGTH * N / cells))})")
        pert = np.cos(k * base * disc.zc)
    else:
        rng = np.random.default_rng(seed)
        kmax = max(1, int(N // MIN_CELLS_PER_WAVELENGTH) if disc.bc == 0 else int(2 * N // MIN_CELLS_PER_WAVELENGTH))
        ks = np.arange(1, kmax + 1)
        ca = rng.standard_normal(kmax) / ks
        sa = rng.standard_normal(kmax) / ks if disc.bc == 0 else np.zeros(kmax)
        ph = ks[:, None] * base * disc.zc[None, :]
        pert = ca @ np.cos(ph) + sa @ np.sin(ph)
        pert /= max(np.max(np.abs(pert)), 1e-300)
    # h^2 = hb^2 (1 + a p) with p of zero mean: the volume is exactly that of the cylinder
    pert = pert - pert.mean()
    A = A0 * (1.0 + a * pert)
    A *= (A0 * N) / A.sum()  # renormalise the round-off of the mean
    y[:N] = A
    return y


# --------------------------------------------------------------------------- checkpoint I/O
_FMT_KIND = "slender-evolution"


def _model_params(model, Oh, disc):
    return {"alpha": model.alpha, "prestretch": model.prestretch, "Oh": float(Oh), "length": disc.length,
            "n": disc.N, "boundary": disc.boundary}


def _create_file(path, model, Oh, disc, settings):
    import h5py

    from ..results._hdf5 import write_dataset, write_header

    f = h5py.File(path, "w")
    write_header(f, _FMT_KIND, material=model.material, params={**_model_params(model, Oh, disc), **settings})
    write_dataset(f, "z_cells", disc.zc, "h0", "cell centres (h^2 lives here)")
    write_dataset(f, "z_faces", disc.zf, "h0", "faces (v lives here)")
    g = f.create_group("snapshots")
    t = write_dataset(g, "t", np.zeros(0), "sqrt(rho h0^3/gamma)", "snapshot times", maxshape=(None,), chunks=(64,))
    t.make_scale("t")
    hs = write_dataset(g, "h", np.zeros((0, disc.N)), "h0", "radius at cell centres",
                       maxshape=(None, disc.N), chunks=(8, disc.N))
    vs = write_dataset(g, "v", np.zeros((0, disc.nv)), "sqrt(gamma/(rho h0))", "axial velocity at faces",
                       maxshape=(None, disc.nv), chunks=(8, disc.nv))
    hs.dims[0].attach_scale(t)
    vs.dims[0].attach_scale(t)
    d = f.create_group("diagnostics")
    units = {"t": "sqrt(rho h0^3/gamma)", "dt": "sqrt(rho h0^3/gamma)", "volume": "pi h0^3",
             "free_energy": "pi gamma h0^2", "kinetic": "pi gamma h0^2", "dissipation": "pi gamma h0^2/time",
             "vmax": "sqrt(gamma/(rho h0))", "error": "1"}
    desc = {"t": "time after each accepted step", "dt": "step size", "volume": "integral of h^2",
            "free_energy": "surface + elastic energy (discrete)", "kinetic": "kinetic energy",
            "dissipation": "viscous dissipation rate 3 Oh int h^2 v'^2", "vmax": "max |v|",
            "error": "weighted local error estimate"}
    tt = write_dataset(d, "t", np.zeros(0), units["t"], desc["t"], maxshape=(None,), chunks=(1024,))
    tt.make_scale("t")
    for name in _DIAG_NAMES[1:]:
        ds = write_dataset(d, name, np.zeros(0), units[name], desc[name], maxshape=(None,), chunks=(1024,))
        ds.dims[0].attach_scale(tt)
    return f


_DIAG_NAMES = ("t", "dt", "volume", "free_energy", "kinetic", "dissipation", "vmax", "error")


def _append(f, diag_rows, snaps):
    d = f["diagnostics"]
    if len(diag_rows):
        arr = np.concatenate(diag_rows, axis=0)
        n0 = d["t"].shape[0]
        for i, name in enumerate(_DIAG_NAMES):
            ds = d[name]
            ds.resize((n0 + arr.shape[0],))
            ds[n0:] = arr[:, i]
    if snaps:
        g = f["snapshots"]
        n0 = g["t"].shape[0]
        k = len(snaps)
        for name in ("t", "h", "v"):
            ds = g[name]
            ds.resize((n0 + k,) + ds.shape[1:])
        g["t"][n0:] = [s[0] for s in snaps]
        g["h"][n0:] = np.array([s[1] for s in snaps])
        g["v"][n0:] = np.array([s[2] for s in snaps])


def _write_checkpoint(f, yn, ym1, yJ, tinfo, iinfo, extra):
    from ..results._hdf5 import write_dataset

    # Write the new checkpoint beside the old one and swap names only when it is complete, so that
    # a process killed at any moment leaves one complete checkpoint in the file.
    if "checkpoint_new" in f:
        del f["checkpoint_new"]
    c = f.create_group("checkpoint_new")
    write_dataset(c, "y", yn, "mixed", "current state [h^2 at cells, v at faces]")
    write_dataset(c, "y_prev", ym1, "mixed", "previous accepted state (BDF2 history)")
    write_dataset(c, "y_jac", yJ, "mixed", "state of the reused Newton Jacobian")
    write_dataset(c, "tinfo", tinfo, "sqrt(rho h0^3/gamma)",
                  "[t_n, t_(n-1), next step size, a0/dt of the reused Newton matrix]")
    write_dataset(c, "iinfo", iinfo, "1", "[history length, accepted, rejected, Newton iterations, factorisations]")
    for k, v in extra.items():
        c.attrs[k] = v
    c.attrs["complete"] = True
    f.flush()
    if "checkpoint" in f:
        del f["checkpoint"]
    f.move("checkpoint_new", "checkpoint")
    f.flush()


def _read_checkpoint(path, model, Oh, disc):
    from ..results._hdf5 import open_result

    f = open_result(path, _FMT_KIND)
    try:
        name = "checkpoint"
        if name not in f and "checkpoint_new" in f:
            name = "checkpoint_new"  # killed between deleting the old and renaming the new one
        if name not in f or not f[name].attrs.get("complete", False):
            raise CheckpointError(f"{path}: holds no complete checkpoint")
        want = _model_params(model, Oh, disc)
        for k, v in want.items():
            got = f.attrs.get(k)
            got = got.decode() if isinstance(got, bytes) else got
            if isinstance(v, float) and not (got is not None and float(got) == v):
                raise CheckpointError(f"{path}: checkpoint has {k}={got!r}, this run has {k}={v!r}")
            if not isinstance(v, float) and str(got) != str(v):
                raise CheckpointError(f"{path}: checkpoint has {k}={got!r}, this run has {k}={v!r}")
        try:
            from ..results._hdf5 import read_material

            mat = read_material(f)
        except Exception as exc:  # unknown type, malformed parameters
            raise CheckpointError(f"{path}: unreadable material record ({exc})") from None
        if mat.to_dict() != model.material.to_dict():
            raise CheckpointError(f"{path}: checkpoint material {mat!r} differs from {model.material!r}")
        c = f[name]
        yn = np.array(c["y"], dtype=float)
        ym1 = np.array(c["y_prev"], dtype=float)
        yJ = np.array(c["y_jac"], dtype=float)
        tinfo = np.array(c["tinfo"], dtype=float)
        iinfo = np.array(c["iinfo"], dtype=np.int64)
        n = disc.N + disc.nv
        if (yn.shape != (n,) or ym1.shape != (n,) or yJ.shape != (n,) or tinfo.shape != (4,)
                or iinfo.shape != (5,)):
            raise CheckpointError(f"{path}: checkpoint arrays have wrong shapes for n={disc.N}")
        if not (np.all(np.isfinite(yn)) and np.all(np.isfinite(ym1)) and np.all(np.isfinite(yJ))
                and np.all(np.isfinite(tinfo))):
            raise CheckpointError(f"{path}: checkpoint contains non-finite values")
        extra = dict(c.attrs)
        diag = np.stack([np.array(f["diagnostics"][k]) for k in _DIAG_NAMES], axis=1)
        g = f["snapshots"]
        snaps = (np.array(g["t"]), np.array(g["h"]), np.array(g["v"]))
        # a kill between appending output and swapping the checkpoint leaves rows beyond it
        nd = int(np.searchsorted(diag[:, 0], tinfo[0], side="right"))
        ns = int(np.searchsorted(snaps[0], tinfo[0], side="right"))
        diag = diag[:nd]
        snaps = tuple(a[:ns] for a in snaps)
    except KeyError as exc:
        raise CheckpointError(f"{path}: corrupt checkpoint file (missing {exc})") from None
    finally:
        f.close()
    return yn, ym1, yJ, tinfo, iinfo, extra, diag, snaps


# --------------------------------------------------------------------------- driver
def _want_progress(progress):
    if progress is not None:
        return bool(progress)
    if os.environ.get("CI"):
        return False
    return sys.stderr.isatty()


def evolve(model, *, Oh, length, n=256, boundary="periodic", amplitude=0.01, mode=None, seed=None, initial=None,
           restart=None, t_end=np.inf, steady_tol=1e-8, wall_time=None, max_steps=None, output="run.h5",
           checkpoint_every=500, snapshot_dt=None, rtol=1e-6, atol=1e-9, dt=None, dt0=1e-3, newton_tol=1e-3,
           progress=None):
    r"""Integrate the nonlinear slender equations ``eq:mass``, ``eq:momentum`` in time.

    Parameters
    ----------
    model : SlenderModel
        Material, alpha and pre-stretch (base radius :math:`h_b`).
    Oh : float
        Ohnesorge number (Trouton viscosity :math:`3\,\mathrm{Oh}`), ``Oh >= 0``.
    length : float
        Domain length L (units :math:`h_0`), ``L > 0``.
    n : int
        Number of cells (``n >= 8``).
    boundary : {"periodic", "paper"}
        ``"periodic"`` on [0, L); ``"paper"`` the paper's Fig. 1 set-up on [0, L]: symmetry at
        z = 0 (h' = 0, v = 0), h = h_b and no slip v = 0 at z = L.
    amplitude, mode, seed : float, int or None, int or None
        Initial perturbation of the uniform cylinder, :math:`h^2 = h_b^2(1 + a\,p(z))` with
        :math:`p` of zero mean (volume exactly that of the cylinder): ``mode=k`` the single mode
        :math:`\cos(2\pi k z/L)` (periodic) or :math:`\cos(\pi k z/L)` (paper), else a random
        smooth perturbation (``seed``), normalised to max |p| = 1.
    initial : tuple (z, h, v), optional
        User profile (interpolated onto the grid; periodic data are taken L-periodic).
    restart : path, optional
        Resume from the checkpoint in this file: continues exactly as if uninterrupted.
    t_end : float
        Stop time.
    steady_tol : float
        Stop when max|v| and max|dv/dt| fall below it (steady state).  A nearly uniform unstable
        cylinder (tiny amplitude, v = 0) also passes this test: use a smaller steady_tol or t_end.
    wall_time : float, optional
        Stop (with a checkpoint) after this many seconds of wall-clock time.
    max_steps : int, optional
        Stop (with a checkpoint) after this total number of accepted steps.
    output : path or None
        HDF5 file with snapshots, per-step diagnostics and checkpoints (None: nothing written).
    checkpoint_every : int
        Accepted steps between checkpoints.
    snapshot_dt : float, optional
        Time between stored snapshots (default: only the initial and the final state).
    rtol, atol : float
        Local error tolerances of the adaptive BDF2 scheme.
    dt : float, optional
        Fixed step size (no adaptivity; for convergence studies).
    dt0 : float
        First step size (adapted afterwards).
    newton_tol : float
        Newton tolerance in the error-weighted norm.
    progress : bool or None
        tqdm progress bar; None: only on a terminal and not under CI.

    Returns
    -------
    capelastic.results.evolution.EvolutionResult
    """
    from ..results.evolution import EvolutionResult

    Oh = check_Oh(Oh)
    disc = _Discretisation(model, length, n, boundary)
    for name, val, lo in (("rtol", rtol, 0.0), ("atol", atol, 0.0), ("steady_tol", steady_tol, 0.0),
                          ("dt0", dt0, 0.0)):
        if not (float(val) > lo and math.isfinite(float(val))):
            raise ValueError(f"{name}={val!r} is outside the admissible range 0 < {name} < inf")
    if dt is not None and not (math.isfinite(float(dt)) and float(dt) > 0):
        raise ValueError(f"dt={dt!r} is outside the admissible range 0 < dt < inf")
    t_end = float(t_end)
    if not t_end > 0:
        raise ValueError(f"t_end={t_end!r} is outside the admissible range 0 < t_end <= inf")
    if not (math.isfinite(t_end) or steady_tol > 0):
        raise ValueError("an infinite t_end needs a steady_tol > 0")
    if max_steps is not None and int(max_steps) < 0:
        raise ValueError(f"max_steps={max_steps!r} must be >= 0")
    if wall_time is not None and not float(wall_time) > 0:
        raise ValueError(f"wall_time={wall_time!r} is outside the admissible range 0 < wall_time")
    checkpoint_every = int(checkpoint_every)
    if checkpoint_every < 1:
        raise ValueError(f"checkpoint_every={checkpoint_every!r} must be >= 1")
    settings = {"rtol": float(rtol), "atol": float(atol), "dt_fixed": float(dt or 0.0), "newton_tol": float(newton_tol)}

    t0_wall = time.perf_counter()
    k = disc.k
    prior_diag = np.zeros((0, len(_DIAG_NAMES)))
    prior_snaps = None
    if restart is not None:
        yn, ym1, yJ, tinfo, iinfo, extra, prior_diag, prior_snaps = _read_checkpoint(restart, model, Oh, disc)
        next_snap = float(extra.get("next_snapshot", np.inf))
        for kk, v in settings.items():
            if kk in extra and float(extra[kk]) != v:
                raise CheckpointError(f"{restart}: checkpoint was written with {kk}={extra[kk]!r}, this run has {v!r}")
    else:
        yn = _initial_state(disc, amplitude, mode, seed, initial)
        ym1 = yn.copy()
        yJ = yn.copy()
        tinfo = np.array([0.0, 0.0, float(dt0) if dt is None else float(dt), 0.0])
        iinfo = np.zeros(5, dtype=np.int64)
        iinfo[0] = 1
        next_snap = float(snapshot_dt) if snapshot_dt else np.inf

    f = None
    if output is not None:
        same = restart is not None and Path(restart).resolve() == Path(output).resolve()
        if same:
            import h5py

            f = h5py.File(output, "a")
            for name in _DIAG_NAMES:
                f["diagnostics"][name].resize((prior_diag.shape[0],))
            for name in ("t", "h", "v"):
                ds = f["snapshots"][name]
                ds.resize((prior_snaps[0].shape[0],) + ds.shape[1:])
        else:
            f = _create_file(output, model, Oh, disc, settings)
            if restart is not None:
                # carry the history of the interrupted run into the new file
                _append(f, [prior_diag], [(t, hh, vv) for t, hh, vv in zip(*prior_snaps)])
    chunk = 256
    buf = np.zeros((chunk, len(_DIAG_NAMES)))
    rows = []  # diagnostics of this call
    pending = []  # ... not yet written to the file
    snaps = []  # snapshots of this call
    snaps_buf = []  # ... not yet written
    if restart is None:
        rows.append(np.array([[0.0, 0.0, *disc.diagnostics(yn, Oh), 0.0]]))
        pending.append(rows[-1])
        snaps.append((0.0, np.sqrt(yn[: disc.N]).copy(), yn[disc.N:].copy()))
        snaps_buf.append(snaps[-1])
    since_ckpt = 0
    status = 0
    total_limit = int(max_steps) if max_steps is not None else None
    dt_fixed = float(dt or 0.0)
    bar = None
    if _want_progress(progress):
        from tqdm.auto import tqdm

        bar = tqdm(total=None if not math.isfinite(t_end) else t_end, unit="t", leave=False,
                   desc=f"evolve alpha={model.alpha:g} Oh={Oh:g}")
    reason = None
    try:
        while True:
            left = chunk
            if total_limit is not None:
                left = min(left, total_limit - int(iinfo[1]))
                if left <= 0:
                    reason = "max_steps"
                    break
            left = min(left, checkpoint_every - since_ckpt)
            t_before = tinfo[0]
            status, m = k.ce_bdf2(yn, ym1, yJ, tinfo, iinfo, disc.N, disc.nv, disc.bc, disc.dz, Oh, disc.hB, disc.par,
                                  disc.pos, disc.kl, disc.ku, t_end, next_snap, left, float(rtol), float(atol),
                                  dt_fixed, float(steady_tol), float(newton_tol), buf)
            if m:
                rows.append(buf[:m].copy())
                pending.append(rows[-1])
                since_ckpt += m
            if bar is not None:
                bar.update(min(tinfo[0], t_end if math.isfinite(t_end) else tinfo[0]) - t_before)
            if status == -1:
                raise ConvergenceError(
                    f"time stepping failed at t={tinfo[0]:.6g}: step size underflow (Newton/ error control); "
                    "the state may have left the material's domain or the grid is too coarse",
                    {"t": float(tinfo[0]), "dt": float(tinfo[2]), "steps": int(iinfo[1]), "rejected": int(iinfo[2]),
                     "h_min": float(np.sqrt(max(yn[: disc.N].min(), 0.0)))})
            if status == 3:
                snaps.append((float(tinfo[0]), np.sqrt(yn[: disc.N]).copy(), yn[disc.N:].copy()))
                snaps_buf.append(snaps[-1])
                while next_snap <= tinfo[0]:
                    next_snap += float(snapshot_dt)
            if status in (1, 2):
                reason = _STATUS[status]
                break
            if since_ckpt >= checkpoint_every:
                if f is not None:
                    _append(f, pending, snaps_buf)
                    _write_checkpoint(f, yn, ym1, yJ, tinfo, iinfo, {**settings, "next_snapshot": next_snap})
                pending, snaps_buf = [], []
                since_ckpt = 0
            if wall_time is not None and time.perf_counter() - t0_wall > float(wall_time):
                reason = "wall_time"
                break
    except BaseException:
        if f is not None:
            f.close()
        raise
    finally:
        if bar is not None:
            bar.close()
    if not snaps or snaps[-1][0] != float(tinfo[0]):
        snaps.append((float(tinfo[0]), np.sqrt(yn[: disc.N]).copy(), yn[disc.N:].copy()))
        snaps_buf.append(snaps[-1])
    new_diag = np.concatenate(rows, axis=0) if rows else np.zeros((0, len(_DIAG_NAMES)))
    if f is not None:
        _append(f, pending, snaps_buf)
        _write_checkpoint(f, yn, ym1, yJ, tinfo, iinfo, {**settings, "next_snapshot": next_snap})
        f.attrs["status"] = reason
        f.close()
    # full history (including the part before a restart)
    all_diag = np.concatenate([prior_diag, new_diag], axis=0)
    st = list(snaps)
    if prior_snaps is not None:
        st = [(float(t), hh, vv) for t, hh, vv in zip(*prior_snaps)] + st
    return EvolutionResult.from_run(model, Oh, disc, yn, all_diag, st, reason,
                                    {"accepted": int(iinfo[1]), "rejected": int(iinfo[2]), "newton": int(iinfo[3]),
                                     "factorisations": int(iinfo[4]),
                                     "wall_s": time.perf_counter() - t0_wall}, output)


def read_evolution(path):
    """Read an evolution file written by :func:`evolve` (see :class:`EvolutionResult.from_hdf5`)."""
    from ..results.evolution import EvolutionResult

    return EvolutionResult.from_hdf5(path)

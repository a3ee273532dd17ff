r"""Time stepping of the nonlinear slender equations (``eq:mass``, ``eq:momentum``).

The semi-discrete problem (staggered finite volumes, every term a sympy-derived kernel of the
model) is :class:`capelastic.models.slender_dynamics.SlenderDynamics`; the integrator is the shared
variable-step BDF2 controller of :mod:`capelastic.numerics.bdf2` with the band LU of
:mod:`capelastic.numerics.banded`, run in compiled mode (the step loop in numba, the problem's
callbacks compiled once for every law); the files are the shared evolution files of
:mod:`capelastic.results.checkpoint`.  Python only handles output, checkpoints, wall time and
progress.

Equations (dimensionless: lengths :math:`h_0`, time :math:`\sqrt{\rho h_0^3/\gamma}`,
:math:`\mathrm{Oh} = \eta/\sqrt{\rho\gamma h_0}`, :math:`\alpha = \gamma/(\mu h_0)`):

.. math::

    \partial_t A + (A v)' = 0, \qquad
    \partial_t v + \big(\tfrac12 v^2\big)' = -\bar p' + 3\,\mathrm{Oh}\,\frac{(A v')'}{A},
    \qquad A = h^2,\quad \bar p = \frac{1}{2h}\frac{\delta \mathcal F}{\delta h}.

Volume :math:`\Delta z\sum A_i` is conserved to round-off and the semi-discrete energy decays
exactly at the discrete viscous dissipation rate.
"""

from __future__ import annotations

import json
import math
import time

import numpy as np

from ...errors import CheckpointError, ConvergenceError
from ...models.slender_dynamics import BOUNDARIES, DIAGNOSTICS, SlenderDynamics
from ...numerics import bdf2
from ...results.checkpoint import read_checkpoint
from ...validation import check_Oh
from ..runs import RunLog, next_snapshot_time, open_output, progress_bar

__all__ = ["evolve", "read_evolution", "BOUNDARIES"]

_KIND = "slender-evolution"
#: Minimum number of cells per wavelength of a requested perturbation mode.
MIN_CELLS_PER_WAVELENGTH = 8
_DIAG_NAMES = ("t", "dt", *DIAGNOSTICS, "error")
_DIAG_SPEC = {
    "t": ("sqrt(rho h0^3/gamma)", "time after each accepted step"),
    "dt": ("sqrt(rho h0^3/gamma)", "step size"),
    "volume": ("pi h0^3", "integral of h^2"),
    "free_energy": ("pi gamma h0^2", "surface + elastic energy (discrete)"),
    "kinetic": ("pi gamma h0^2", "kinetic energy"),
    "dissipation": ("pi gamma h0^2/time", "viscous dissipation rate 3 Oh int h^2 v'^2"),
    "vmax": ("sqrt(gamma/(rho h0))", "max |v|"),
    "error": ("1", "weighted local error estimate"),
}


def _Discretisation(model, length, n, boundary):
    """The model's semi-discrete problem on one domain (kept for the numerical dispersion)."""
    return SlenderDynamics(model, length, n, boundary)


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


# --------------------------------------------------------------------------- files
def _model_params(model, Oh, disc):
    return {"alpha": model.alpha, "prestretch": model.prestretch, "Oh": float(Oh), "length": disc.length,
            "n": disc.N, "boundary": disc.boundary}


def _snapshot_fields(disc):
    return {"h": ((disc.N,), "h0", "radius at cell centres"),
            "v": ((disc.nv,), "sqrt(gamma/(rho h0))", "axial velocity at faces")}


def _snap(disc, t, y):
    return (float(t), {"h": np.sqrt(y[: disc.N]).copy(), "v": y[disc.N:].copy()})


def _write_checkpoint(ef, yn, ym1, yJ, tinfo, iinfo, extra):
    ef.write_checkpoint(_checkpoint_arrays(yn, ym1, yJ, tinfo, iinfo), extra)


def _checkpoint_arrays(yn, ym1, yJ, tinfo, iinfo):
    return {"y": (yn, "mixed", "current state [h^2 at cells, v at faces]"),
            "y_prev": (ym1, "mixed", "previous accepted state (BDF2 history)"),
            "y_jac": (yJ, "mixed", "state of the reused Newton Jacobian"),
            "tinfo": (tinfo, "sqrt(rho h0^3/gamma)", "[t_n, t_(n-1), next step size, a0/dt of the reused Newton matrix]"),
            "iinfo": (iinfo, "1", "[history length, accepted, rejected, Newton iterations, factorisations]")}


# --------------------------------------------------------------------------- driver
def evolve(model, *, Oh, length, n=256, boundary="periodic", amplitude=0.01, mode=None, seed=None, initial=None,
           restart=None, t_end=np.inf, steady_tol=1e-8, wall_time=None, max_steps=None, output=None,
           overwrite=False, checkpoint_every=500, snapshot_dt=None, rtol=1e-6, atol=1e-9, dt=None, dt0=1e-3,
           newton_tol=1e-3, progress=None):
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
        HDF5 file with snapshots, per-step diagnostics and checkpoints (None, the default: nothing
        written, the run is not restartable).  With ``restart=output`` the file is continued.
    overwrite : bool
        Replace an existing ``output`` (that is not the ``restart`` file).  Default False: an
        existing file is refused with FileExistsError before anything is computed.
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

    Raises
    ------
    ConvergenceError
        Step-size underflow (the state left the material's domain, or the grid is too coarse).
        With ``output``, the run up to its last accepted step is first recorded in the file with
        status "failed" (``diagnostics["output"]``): it reads back with :func:`capelastic.read_result`.
    CheckpointError
        A restart file that is not a complete, intact checkpoint of the same run.
    """
    from ...results.evolution import EvolutionResult

    Oh = check_Oh(Oh)
    disc = SlenderDynamics(model, length, n, boundary, Oh)
    for name, val, lo in (("rtol", rtol, 0.0), ("atol", atol, 0.0), ("steady_tol", steady_tol, 0.0),
                          ("dt0", dt0, 0.0), ("newton_tol", newton_tol, 0.0)):
        if not (math.isfinite(float(val)) and float(val) > lo):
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
    if snapshot_dt is not None and not (math.isfinite(float(snapshot_dt)) and float(snapshot_dt) > 0):
        raise ValueError(f"snapshot_dt={snapshot_dt!r} is outside the admissible range 0 < snapshot_dt < inf")
    checkpoint_every = int(checkpoint_every)
    if checkpoint_every < 1:
        raise ValueError(f"checkpoint_every={checkpoint_every!r} must be >= 1")
    settings = {"rtol": float(rtol), "atol": float(atol), "dt_fixed": float(dt or 0.0), "newton_tol": float(newton_tol)}

    t0_wall = time.perf_counter()
    fields = _snapshot_fields(disc)
    prior_diag = np.zeros((0, len(_DIAG_NAMES)))
    prior_snaps = []
    if restart is not None:
        n_tot = disc.n
        ck = read_checkpoint(restart, _KIND, want=_model_params(model, Oh, disc), material=model.material,
                             shapes={"y": ((n_tot,), float), "y_prev": ((n_tot,), float), "y_jac": ((n_tot,), float),
                                     "tinfo": ((4,), float), "iinfo": ((5,), np.int64)},
                             snapshot_fields=fields)
        a = ck["arrays"]
        yn, ym1, yJ, tinfo, iinfo = a["y"], a["y_prev"], a["y_jac"], a["tinfo"], a["iinfo"]
        extra = ck["extra"]
        if not (np.all(yn[: disc.N] > 0) and np.all(ym1[: disc.N] > 0) and np.all(yJ[: disc.N] > 0)):
            raise CheckpointError(f"{restart}: checkpoint state has h^2 <= 0")
        prior_diag = np.stack([ck["diag"][k] for k in _DIAG_NAMES], axis=1) if len(ck["diag"]["t"]) else prior_diag
        prior_snaps = ck["snaps"]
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

    ef = open_output(output, restart=restart, overwrite=overwrite, kind=_KIND, material=model.material,
                     params={**_model_params(model, Oh, disc), **settings},
                     grids={"z_cells": (disc.zc, "h0", "cell centres (h^2 lives here)"),
                            "z_faces": (disc.zf, "h0", "faces (v lives here)")},
                     fields=fields, diagnostics=_DIAG_SPEC, prior_diag=prior_diag, prior_snaps=prior_snaps)
    chunk = 256
    buf = np.zeros((chunk, len(_DIAG_NAMES)))
    log = RunLog(ef, progress_bar(progress, t_end, f"evolve alpha={model.alpha:g} Oh={Oh:g}"), checkpoint_every,
                 wall_time, t0_wall)
    if restart is None:
        log.start(np.array([[0.0, 0.0, *disc.diagnostics(yn, Oh), 0.0]]), _snap(disc, 0.0, yn))
    total_limit = int(max_steps) if max_steps is not None else None
    dt_fixed = float(dt or 0.0)
    w, iw = disc.workspace(Oh)
    cb = disc.callbacks()
    emask = (disc.mass != 0.0).astype(np.int64)  # every differential component is in the error test
    reason = None

    def checkpoint():
        log.flush()
        _write_checkpoint(ef, yn, ym1, yJ, tinfo, iinfo, {**settings, "next_snapshot": next_snap})

    def finish(why, failure=None):
        """The end of this call (also of a failed one): the final snapshot, a checkpoint, the status."""
        log.final_snapshot(tinfo[0], lambda: _snap(disc, tinfo[0], yn))
        stats = {"accepted": int(iinfo[1]), "rejected": int(iinfo[2]), "newton": int(iinfo[3]),
                 "factorisations": int(iinfo[4]), "wall_s": time.perf_counter() - t0_wall,
                 **({} if failure is None else {"failure": failure})}
        if ef is not None:
            checkpoint()
            ef.f.attrs["status"] = str(why)
            ef.f.attrs["stats"] = json.dumps(stats)
            ef.close()
        return stats

    with log.running(finish):
        while True:
            left = chunk
            if total_limit is not None:
                left = min(left, total_limit - int(iinfo[1]))
                if left <= 0:
                    reason = "max_steps"
                    break
            t_before = tinfo[0]
            status, m = bdf2.advance_compiled(*cb, w, iw, disc.mass, disc.steady_mask, emask, disc.volume_mask, yn, ym1, yJ,
                                              tinfo, iinfo, t_end, next_snap, log.steps_left(left), float(rtol),
                                              float(atol), dt_fixed, float(steady_tol), float(newton_tol), buf)
            log.chunk(buf, m, t_before, tinfo[0], t_end)
            if status == -1:
                raise ConvergenceError(
                    f"time stepping failed at t={tinfo[0]:.6g}: step size underflow (Newton/ error control); "
                    "the state may have left the material's domain or the grid is too coarse",
                    {"t": float(tinfo[0]), "dt": float(tinfo[2]), "steps": int(iinfo[1]), "rejected": int(iinfo[2]),
                     "h_min": float(np.sqrt(max(yn[: disc.N].min(), 0.0)))})
            if status == 3:
                log.snapshot(_snap(disc, tinfo[0], yn))
                next_snap = next_snapshot_time(next_snap, tinfo[0], snapshot_dt)
            if status in (1, 2):
                reason = bdf2.STATUS[status]
                break
            log.checkpoint_if_due(checkpoint)
            if log.out_of_time():
                reason = "wall_time"
                break
    stats = finish(reason)
    new_diag = log.diagnostics(len(_DIAG_NAMES))
    # full history (including the part before a restart)
    all_diag = np.concatenate([prior_diag, new_diag], axis=0)
    st = list(prior_snaps) + list(log.snaps)
    return EvolutionResult.from_run(model, Oh, disc, yn, all_diag, st, reason, stats, output)


def read_evolution(path):
    """Read an evolution file written by :func:`evolve` (see :class:`EvolutionResult.from_hdf5`)."""
    from ...results.evolution import EvolutionResult

    return EvolutionResult.from_hdf5(path)

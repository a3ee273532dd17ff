r"""Time stepping of the full axisymmetric thread (the paper's 3-D numerics, section "Numerical solution").

The semi-discrete problem is :class:`capelastic.models.axisymmetric_dynamics.AxisymmetricDynamics`
(the equilibrium cell's residual plus inertia and the Kelvin-Voigt viscous stress of
``eq:numstress``); the integrator is the shared variable-step BDF2 controller
(:func:`capelastic.numerics.bdf2.advance`, interpreted mode: the linear solver is LAPACK) with the
reduced Newton matrix of :mod:`capelastic.numerics.mechanics`; the files are the shared evolution
files of :mod:`capelastic.results.checkpoint`.

Domain: one period L of a thread mirror-symmetric about z = 0 and z = L/2 (the half cell of the
equilibria; the ``"periodic"`` boundary, Fourier in s), or the paper's Fig. 1 domain
(``"paper"``): -L <= z <= L, symmetric about z = 0 (``symmetry``) and clamped at z = +-L
(``1Dbasic``: no slip, r = R, z = L), computed on 0 <= z <= L with the Legendre-Gauss-Lobatto basis
of :mod:`capelastic.numerics.lobatto` (a cell of period 2L whose end Z = L is clamped).
Lagrangian: the free surface is material.

The grid follows the thread.  Every ``remap_every`` accepted steps the spectral tails of the
displacement fields are compared with ``space_tol``; above it the axial map is rebuilt on the
*current* surface (:func:`capelastic.models.axisymmetric_fields.map_from_state`: the current
arclength weighted by :math:`h^{-1/2}` and a bump at the steepest point), the state is interpolated
spectrally at the same material points and projected back onto the constraint, and the BDF2
history restarts (one BDF1 step).  If the rebuilt map still leaves the tail above ``space_tol``,
N is raised.  No knowledge of the final shape is used.
"""

from __future__ import annotations

import json
import math
import time

import numpy as np
import scipy.sparse as sps

from ...errors import AdmissibilityError, CheckpointError, ConvergenceError
from ...models.axisymmetric_cell import AxisymmetricCell, axial_basis
from ...models.axisymmetric_dynamics import AxisymmetricDynamics
from ...models.axisymmetric_fields import (FieldEvaluator, element_tails, incompressibility_defect, map_from_state,
                                            resolution_tails, transfer)
from ...models.axisymmetric_grid import AxialMap
from ...numerics import bdf2
from ...numerics.mechanics import ReducedNewton, factorise
from ...numerics.spectral_elements import ELEMENT_DEGREE
from ...results.axisymmetric_evolution import DIAG_NAMES, AxisymmetricEvolution
from ...results.checkpoint import read_checkpoint
from ...validation import check_integer, check_Oh, check_range
from ..runs import RunLog, next_snapshot_time, open_output, progress_bar

__all__ = ["evolve", "BOUNDARIES", "Run"]

_KIND = "axisymmetric-evolution"
BOUNDARIES = ("periodic", "paper")
#: cell ends of each boundary (the end Z = L_cell/2; Z = 0 is a mirror plane in both)
_ENDS = {"periodic": "mirror", "paper": "clamp"}
#: Output grids: surface samples on [0, L/2] (current z) and material points (R, Z).
N_Z_OUT = 129
R_OUT = np.linspace(0.0, 1.0, 5)
N_ZM_OUT = 65
#: The constraint rows (|J - 1| per pressure mode) are restored to this after each step.
CONSTRAINT_TOL = 1e-13
#: ... or to where Newton steps on the constraint stop reducing it, if that is below this (the
#: floor of the rows -- the rounding of J and of the Schur solve -- rises with N and the axial
#: stretch: measured 1.2e-13 on 48 elements, 1.1e-11 on 212 elements at L = 100, alpha = 50
#: (stretch 20), 1.1e-9 on 285 elements at alpha = 500 (stretch 100); far below any truncation
#: error a space_tol admits, and the volume drift it allows is in the run's diagnostics).
ROUNDING_FLOOR = 1e-7
#: A residual above this fraction of the previous one has stalled (a contraction slower than
#: this -- a stale matrix in the step's projection -- goes on to CONSTRAINT_TOL).  Spectral
#: elements only: the global bases keep the plain rule.
STALL = 0.9
#: ... and a stall of the step's projection after a contraction by this factor at least (in one
#: of its earlier iterations) is the rows' rounding floor, not a stale matrix: a chord iteration
#: contracts at a steady rate, and only rounding stops it at once.  Measured on the Fig. 1 runs
#: (alpha = 10 to t = 500 and 50 to t = 150): every such stall (76 of 195 projections at
#: alpha = 10) ended within 3x of where the exact projection then ended (below 2e-12); the exact
#: projection after it cost 0.3-1.1 s a step at N > 700 and lowered nothing.
FAST = 0.5
#: Iterations of the exact projection onto J = 1 (transfers, and steps whose projection with the
#: factored matrix did not reach the floor) ...
PROJECTION_ITERATIONS = 16
#: ... whose Schur complement is updated only where a correction contracted the residual by less
#: than this (from a state off by 1e-3: one update instead of Newton's three, tested; on the Fig. 1
#: run at alpha = 50 the 23 refinements then cost 36 s instead of 62 s, docs/benchmarks.md)
SCHUR_UPDATE = 0.1
#: A rebuilt map at a raised N must bring the axial tail to this fraction of space_tol (at the
#: current N, below space_tol suffices: N is raised only when the map alone cannot do it).
REMAP_MARGIN = 0.5
#: Spectral elements are refined locally: every element whose own tail exceeds this fraction of
#: space_tol is halved (its tail then falls by ~2^-(p-1); the others need not wait for the next check).
REFINE_FRACTION = 0.1
#: ... and in the same event neighbouring equal elements whose tails are both below this fraction
#: of space_tol are merged.
COARSEN_FRACTION = 3e-4
#: Smallest element (in s, of [0, pi] or a whole period's [0, 2 pi]) a refinement may make: below
#: it the derivative operators (scale 2/h) amplify rounding by more than 1e6 and the corner's slow
#: decay is the likely cause.
MIN_ELEMENT = 1e-6
_DIAG_SPEC = {
    "t": ("sqrt(rho h0^3/gamma)", "time after each accepted step"),
    "dt": ("sqrt(rho h0^3/gamma)", "step size"),
    "volume": ("pi h0^3", "volume per period (L for the cylinder; 2L, the whole domain -L..L, for 'paper')"),
    "free_energy": ("pi gamma h0^2", "surface + elastic energy per period (discrete)"),
    "kinetic": ("pi gamma h0^2", "kinetic energy per period"),
    "dissipation": ("pi gamma h0^2/time", "viscous dissipation rate 2 Oh int D:D per period"),
    "vmax": ("sqrt(gamma/(rho h0))", "largest speed at the nodes"),
    "r_min": ("h0", "smallest surface radius"),
    "r_max": ("h0", "largest surface radius"),
    "error": ("1", "weighted local error estimate (positions)"),
}


class Run:
    """The discretisation of a run at one moment: cell (map, n, N), dynamics and Newton matrix."""

    def __init__(self, model, Oh, amap: AxialMap, n: int, N: int, ends: str = "mirror", basis: str | None = None,
                 edges=None):
        self.model, self.Oh, self.ends = model, float(Oh), ends
        self.cell = AxisymmetricCell(model, amap, n, N, ends=ends, basis=basis, edges=edges)
        self.basis = self.cell.basis
        self.dyn = AxisymmetricDynamics(self.cell, Oh)
        self.newton = ReducedNewton(self.dyn.newton_matrix, self.dyn.nu, self.dyn.np_)
        self.n, self.N = int(n), int(N)

    @property
    def map_coefficients(self) -> np.ndarray:
        return self.cell.map.coefficients

    @property
    def edges(self):
        """Element ends in s (spectral elements), else None."""
        return self.cell.grid.edges if self.basis == "elements" else None

    def callbacks(self):
        dyn = self.dyn

        def rhs(y, out, w, iw):
            return dyn.rhs(y, out)

        def diag(y, out, w, iw):
            out[:] = dyn.diagnostics(y)
            return 1

        def project_step(y, yprev, w, iw):
            # the position constraint (hence the volume) to rounding, not just to the Newton
            # tolerance: Newton steps on g(u) = 0 alone with the factored matrix
            changed = 0
            prev = np.inf
            # the global bases: as before (no floor; a stall is a residual that does not fall)
            floor, stall = (ROUNDING_FLOOR, STALL) if self.cell.sparse else (0.0, 1.0)
            best, best_u = np.inf, y[dyn.su].copy()
            fast = False  # has an iteration contracted by FAST at least?
            at_floor = False  # stalled at the rounding floor after a fast contraction
            for _ in range(12):  # contracts at the staleness of the factored matrix
                g = dyn.constraint(y)
                if g is None:
                    break
                res = float(np.max(np.abs(g)))
                if res < best:
                    best, best_u = res, y[dyn.su].copy()
                if res <= CONSTRAINT_TOL:
                    break
                # stalled: at the rows' rounding floor (where the residual is noise and may
                # rise), or not contracting at all (a matrix factored far from this state)
                if res >= stall * prev:
                    at_floor = fast and res <= floor
                    break
                fast = fast or (np.isfinite(prev) and res <= FAST * prev)
                prev = res
                y[dyn.su] += self.newton.constraint_correction(g)
                changed = 1
            if changed:
                y[dyn.su] = best_u  # the best state of the iteration (the last one if it contracted)
            if not np.isfinite(best):
                return changed  # outside the equations' domain: the controller rejects the step
            if best > CONSTRAINT_TOL and not at_floor:
                # the factored matrix contracts too slowly (it may be many steps old), or its
                # iteration stalls without having contracted fast first (measured on the Fig. 1
                # domain at alpha = 10 with newton_tol 3e-2: 12 iterations at a rate of 0.25-0.35
                # end near 1e-9, volume excursions of 2.7e-9):
                # the exact projection, whose Newton steps on the constraint converge
                # quadratically, down to the rows' rounding floor (5.7e-13 there)
                try:
                    with np.errstate(divide="raise", over="raise", invalid="raise"):
                        y[dyn.su] = self.project_positions(y)[dyn.su]
                except (ConvergenceError, FloatingPointError, ZeroDivisionError, ValueError):
                    return changed
                changed = 1
            return changed

        return rhs, self.newton.factor, self.newton.solve, diag, project_step

    def tails(self, y) -> dict:
        return resolution_tails(self.cell, self.dyn.x_of(y))

    # ------------------------------------------------------------------ transfer to another grid
    def transfer_to(self, other: "Run", y) -> np.ndarray:
        """The state y at the same material points of ``other``, projected onto its constraint
        (positions and velocities, in the kinetic metric).

        The source is filtered first (the exponential filter of
        :meth:`~capelastic.models.axisymmetric_dynamics.AxisymmetricDynamics.filtered`): its top modes
        hold its own truncation error, which the new map would move to wavenumbers beyond any
        grid (measured at alpha = 50: without the filter the tail on the rebuilt map stalled at
        5e-8 whatever N, and N ran to 240; the removed content is below the tail that triggered
        the rebuild)."""
        d0, d1 = self.dyn, other.dyn
        c0, c1 = self.cell, other.cell
        y = d0.filtered(y)
        x = transfer(c0, d0.x_of(y), c1)
        zp = np.zeros(d0.np_)
        v = transfer(c0, np.concatenate([y[d0.sv], zp]), c1, rates=True)[: d1.nu]
        a = transfer(c0, np.concatenate([y[d0.sa], zp]), c1, rates=True)[: d1.nu]
        out = np.zeros(d1.n)
        out[d1.su], out[d1.sp], out[d1.sv], out[d1.sa] = x[: d1.nu], x[d1.nu:], v, a
        out = other.project(out)
        if c1.ends == "none":
            # the total axial momentum of a whole period, exactly: interpolation keeps it only to
            # the truncation error (measured 8e-11 after a rebuild); a uniform axial velocity
            # restores it, and leaves g_u v = 0 (J is invariant under an axial translation)
            unit = np.zeros(d1.n)
            unit[d1.sv.start + d1.nb: d1.sv.stop] = 1.0  # w -> w + t: momentum per unit speed
            dP = d0.axial_momentum(y) - d1.axial_momentum(out)
            out += (dP / d1.axial_momentum(unit)) * unit
        return out

    def project(self, y, tol: float = 1e-13) -> np.ndarray:
        r"""Closest state (kinetic metric M) with :math:`g(u) = 0` and :math:`g_u v = 0`:
        :math:`\delta u = -M^{-1}G^T(GM^{-1}G^T)^{-1}g` (Newton, :meth:`project_positions`), then the
        same for :math:`Gv`.  M is block diagonal in s, so only the Schur complement
        (pressure-sized) is factored."""
        d, c = self.dyn, self.cell
        y = self.project_positions(y, tol)
        x = d.x_of(y)
        G = c.constraint_jacobian(x)
        MiGt = d.mass_inverse(y[d.su], sparse=True) @ G.T
        try:
            y[d.sv] -= MiGt @ _solve(G @ MiGt, G @ y[d.sv])
        except np.linalg.LinAlgError as exc:
            raise ConvergenceError(f"projection of the velocity onto g_u v = 0: singular Schur complement ({exc})",
                                   {"residual": float(np.max(np.abs(c.constraint_rows(x))))}) from None
        return y

    def project_positions(self, y, tol: float = 1e-13) -> np.ndarray:
        r"""The positions of :meth:`project` alone: Newton on :math:`g(u) = 0` in the kinetic metric
        (a copy of y with u moved), to ``tol`` or, on spectral elements, to the rows' rounding
        floor (below :data:`ROUNDING_FLOOR`).  The Schur complement is kept from one iteration to
        the next while the residual falls by :data:`SCHUR_UPDATE` at least."""
        d, c = self.dyn, self.cell
        y = y.copy()
        g = None
        prev = np.inf
        floor = ROUNDING_FLOOR if c.sparse else 0.0  # the global bases: as before
        lu = MiGt = None  # the Schur complement of the last update, and M^-1 G^T there
        fresh = False  # was the last correction made with a Schur complement of its own iterate?
        best, best_y = np.inf, y
        for _ in range(PROJECTION_ITERATIONS):
            x = d.x_of(y)
            g = c.constraint_rows(x)
            res = float(np.max(np.abs(g)))
            if res < best:
                best, best_y = res, y.copy()
            # converged, or stalled at the rounding floor of the rows after a Newton step (a
            # residual that no longer falls then is rounding; see ROUNDING_FLOOR); a stall of a
            # kept Schur complement gets a fresh one first
            if res <= tol or (res <= floor and res > STALL * prev and fresh):
                break
            fresh = lu is None or res > SCHUR_UPDATE * prev
            if fresh:
                # the Schur complement G M^-1 G^T at this state: its product costs most of an
                # iteration on spectral elements (0.3 s of 0.4 s at N = 1 216), so it is kept while
                # the iteration contracts by SCHUR_UPDATE at least (a chord: linear convergence
                # at the rate |delta u| of the first correction; Newton where it is slower)
                G = c.constraint_jacobian(x)
                MiGt = d.mass_inverse(y[d.su], sparse=True) @ G.T
                try:
                    lu = factorise(G @ MiGt)
                except (np.linalg.LinAlgError, FloatingPointError, ValueError) as exc:
                    raise ConvergenceError(f"projection onto J = 1: the constraint's Schur complement is singular "
                                           f"({exc})", {"residual": res}) from None
            prev = res
            y[d.su] -= MiGt @ lu.solve(g)
        else:
            raise ConvergenceError(f"projection onto J = 1 (initial state or transfer) did not converge (|J - 1| = "
                                   f"{np.max(np.abs(g)):.3g})", {"residual": float(np.max(np.abs(g)))})
        return best_y  # at a stall the last iterate may be above the best by rounding

    # ------------------------------------------------------------------ output
    def snapshot(self, t, y) -> tuple:
        c, d = self.cell, self.dyn
        x = d.x_of(y)
        zo = np.linspace(0.0, c.Z_end, N_Z_OUT)
        fe = FieldEvaluator(c, x, t=[1.0])
        s = fe.solve_z(zo)
        h = np.sqrt(2 * fe.ev_cos("b", s))[0]
        fm = FieldEvaluator(c, x, t=R_OUT**2)
        sm = np.tile(c.s_of_Z(np.linspace(0.0, c.Z_end, N_ZM_OUT)), (len(R_OUT), 1))
        pr = fm.primitives(sm)
        r = R_OUT[:, None] * np.sqrt(2 * pr["b"])
        return (float(t), {"h": h, "r": r, "z": pr["z"], "p": pr["p"]})


def _solve(S, b):
    """S^-1 b for the (pressure-sized) Schur complement: LAPACK if dense, SuperLU if sparse."""
    return factorise(S).solve(b) if sps.issparse(S) else np.linalg.solve(S, b)


def _snapshot_fields():
    return {"h": ((N_Z_OUT,), "h0", "free-surface radius at z_out"),
            "r": ((len(R_OUT), N_ZM_OUT), "h0", "current radius of the material points (R_out, Z_out)"),
            "z": ((len(R_OUT), N_ZM_OUT), "h0", "current axial position of the material points"),
            "p": ((len(R_OUT), N_ZM_OUT), "mu", "pressure at the material points")}


def _initial_run(model, Oh, L, n, N, amplitude, mode, seed, space_tol, N_max, ends="mirror", basis=None):
    """The first discretisation and state: the perturbation (fixed by the N asked for) on a uniform
    map whose N is raised until the state's axial tail is within REMAP_MARGIN space_tol.

    A state that starts unresolved cannot be rescued by later rebuilds (its truncation error moves
    with every transfer) -- found by a fuzz: amplitude 0.9 on L = 2 at N = 16 starts with a tail of
    9e-3 (N = 64 gives 3e-9), and the run ended 'cannot follow the thread' at N_max."""
    a, coef, phases = _perturbation(N, amplitude, mode, seed, full=ends == "none")
    while True:
        run = Run(model, Oh, AxialMap.uniform(L), n, N, ends, basis)
        y = _initial_state(run, a, coef, phases)
        tail = run.tails(y)["axial"]
        if tail <= REMAP_MARGIN * space_tol:
            return run, y
        if N >= N_max:
            raise ConvergenceError(
                f"the initial state (amplitude={a!r}, mode={mode!r}) is not resolved to space_tol={space_tol:.3g} "
                f"on a uniform grid of N = N_max = {N_max} (axial tail {tail:.3g}): raise N_max or lower amplitude",
                {"N": N, "tail": tail})
        N = min(_next_N(N), N_max)


def _perturbation(N, amplitude, mode, seed, full: bool = False):
    """(amplitude, coefficients of p(Z) in cos(2 pi k Z / L), k >= 1, phases or None) of the initial
    state; random phases only for a random start on a full period (``full``)."""
    a = check_range("amplitude", amplitude, 0.0, 1.0, lo_open=False)
    if mode is not None:
        k = check_integer("mode", mode, 1, "perturbation mode", max(1, N // 4))
        coef = np.zeros(k)
        coef[-1] = 1.0
    else:
        rng = np.random.default_rng(seed)
        kmax = max(1, N // 8)
        coef = rng.standard_normal(kmax) / np.arange(1, kmax + 1)
        phases = rng.uniform(0.0, 2 * np.pi, kmax) if full else np.zeros(kmax)
        ss = np.linspace(0, 2 * np.pi, 2001) if full else np.linspace(0, np.pi, 1001)  # as before: same seed, same run
        coef /= max(np.max(np.abs(np.cos(np.outer(ss, np.arange(1, kmax + 1)) + phases) @ coef)), 1e-300)
        return a, coef, (phases if full else None)
    return a, coef, None


def _initial_state(run: Run, a, coef, phases=None):
    y = run.dyn.perturbed_state(a, coef, phases)
    try:
        if run.basis != "fourier":  # J = 1 to the truncation error only on the polynomial grid
            y = run.project(y)
        run.dyn.diagnostics(y)
    except AdmissibilityError as exc:  # e.g. a large amplitude beyond a Gent law's locking stretch
        raise AdmissibilityError(f"amplitude={a!r}: the initial state leaves the material's domain ({exc})") from None
    return y


def _next_N(N: int) -> int:
    return int(8 * math.ceil(1.25 * N / 8))


def _prev_N(N: int, N_min: int) -> int:
    return max(N_min, int(8 * math.floor(N / 1.25 / 8)))


def _map_on(run: Run, y, t, tails):
    """The map rebuilt on the current surface, and whether its monitor has the cluster bump.

    A surface that is itself poorly resolved (space_tol loose, the neck forming) can give a map
    whose Chebyshev series is not increasing (measured: alpha = 50, n = 8, space_tol = 1e-3 at
    t ~ 2e3); the bump's steep flanks are then dropped (the plain monitor is smoother), and if that
    fails too, (None, the errors): the caller keeps the current map and raises N -- never a map
    that folds.  The metric is checked on 4097 points of the half cell (8193 of a whole period),
    more than any grid the run may use (N_max <= 2048)."""
    x = run.dyn.x_of(y)
    errors = []
    s_check = np.linspace(0.0, run.cell.grid.span, 4097 if run.ends != "none" else 8193)
    for cluster in (True, False):
        try:
            amap = map_from_state(run.cell, x, cluster=cluster)
        except ValueError as exc:
            errors.append(str(exc))
            continue
        dz = np.asarray(amap.dZ(s_check))
        if np.all(dz > 0) and np.all(np.isfinite(dz)):
            return amap, cluster
        errors.append(f"the map folds: min Z'(s) = {np.min(dz):.3g}")
    return None, errors


def restart_step(dyn, y, rtol: float, atol: float, target: float = 0.5) -> float:
    r"""The step that the BDF1 step restarting the history after a grid event can take, a priori.

    The controller's BDF1 error estimate on the positions is :math:`\tfrac h2(v_{n+1} - v_n)
    \approx \tfrac{h^2}2 a_n`, with the acceleration :math:`a_n` part of the state, so a step

    .. math:: h = \sqrt{2\,\mathrm{target}/\|a_n\|},\qquad
              \|a\| = \mathrm{rms}\big(a_k/(\mathrm{atol} + \mathrm{rtol}\,|u_k|)\big),

    has the estimate ``target`` (< 1: accepted).  The step the BDF2 controller had chosen is
    sized for BDF2's h^3 error and is usually far too long for BDF1: measured on the Fig. 1 run at
    alpha = 10, every restart was rejected once or twice (errors 2.6-7.2) before this bound.
    Returns inf where the state's acceleration is zero (a state at rest, or the start of a run,
    whose a is not yet solved for)."""
    x = np.zeros_like(y)
    x[dyn.su] = y[dyn.sa]  # a on the position rows: the controller's own norm of its estimate
    W = float(bdf2.wnorm(x, y, y, dyn.error_mask, rtol, atol))
    return np.inf if W == 0.0 else float(np.sqrt(2.0 * target / W))


def _transferred(run: Run, new: Run, y):
    """``run.transfer_to(new, y)``, or None where the interpolated state leaves the material's
    domain (measured: Gent Jm = 10 at alpha = 815 beyond locking on the coarser grid of a rebuild:
    the overshoot of the interpolant between the old nodes) or its projection onto J = 1 fails."""
    try:
        return run.transfer_to(new, y)
    except (AdmissibilityError, ConvergenceError, FloatingPointError, np.linalg.LinAlgError):
        return None


def _attempt(run: Run, amap, N: int, y, why: list):
    """(run on ``amap`` with N nodes, the state transferred to it, its tails), or None -- with the
    reason appended to ``why`` -- where the map folds at the nodes of this N or the transferred
    state leaves the material's domain."""
    try:
        cand = Run(run.model, run.Oh, amap, run.n, N, run.ends, run.basis)
    except ValueError as exc:  # a map that folds at the nodes of this N
        why.append(f"the map is not usable with N = {N} ({exc})")
        return None
    ycand = _transferred(run, cand, y)
    if ycand is None:
        why.append(f"the state cannot be transferred to N = {N}: its interpolant leaves the material's domain "
                   "(a thread at its locking stretch?)")
        return None
    return cand, ycand, cand.tails(ycand)


def _adapt(run: Run, y, space_tol, N_max, t, step, remaps: list, larger: bool = False, N_min: int = 16):
    """Rebuild the map on the current state (and raise N) while the axial tail exceeds space_tol.
    Returns the (possibly new) run and state, or (run, None) if nothing changed.

    Only the axial tail drives it: the thread forms along z.  The radial tail (the last Legendre
    coefficients in t) is no error measure at these scales -- measured on the alpha = 50
    equilibrium: 5e-5 at n = 8 where r_min, r_max are right to 8e-9; n is raised, where the
    user allows it, by :func:`_raise_n` on the J defect instead.
    ``larger``: raise N in any case (a steady state that its rebuilt map does not hold below
    space_tol: each rebuild would otherwise be followed by the same steady state again).
    Otherwise one notch fewer nodes (down to ``N_min``) is tried first and kept if its tail is
    below REMAP_MARGIN space_tol: N needed in the transient is not kept for the rest of the run."""
    if run.basis == "elements":
        return _refine_elements(run, y, space_tol, N_max, t, step, remaps)
    tails = run.tails(y)
    if tails["axial"] <= space_tol:
        return run, None
    rec = {"t": float(t), "step": int(step), "from": [run.n, run.N], "tails_before": tails}
    amap, how = _map_on(run, y, t, tails)
    rec["cluster"] = how if amap is not None else None
    N = run.N
    if amap is None:  # no map can be built on this surface: refine the current one
        rec["map_errors"] = how
        if N >= N_max:
            raise ConvergenceError(
                f"no monotone axial map can be built on the current surface at t={t:.6g} (axial tail "
                f"{tails['axial']:.3g}): {how[-1]}; and N = N_max = {N_max} on the current map does not resolve "
                f"the state -- use a smaller space_tol or a larger N_max", {"t": float(t), "tails": tails, "n": run.n,
                                                                            "N": N, "errors": how})
        larger = True
    if larger:
        if N >= N_max:
            raise ConvergenceError(
                f"the steady state at t={t:.6g} is not resolved to space_tol={space_tol:.3g} (axial tail "
                f"{tails['axial']:.3g}) with N = N_max = {N_max}", {"t": float(t), "tails": tails, "N": N})
        N = min(_next_N(N), N_max)
    if amap is not None and not larger and _prev_N(N, N_min) < N:
        low = _attempt(run, amap, _prev_N(N, N_min), y, [])
        if low is not None and low[2]["axial"] <= REMAP_MARGIN * space_tol:
            rec.update({"to": [low[0].n, low[0].N], "tails_after": low[2], "map_kept": False})
            remaps.append(rec)
            return low[0], low[1]

    while True:
        why: list = []
        # the rebuilt map (or, where none can be built on this surface, the current one at a raised N)
        best = _attempt(run, amap if amap is not None else run.cell.map, N, y, why)
        if best is None and amap is not None and N != run.N:  # the rebuilt map unusable at this N
            best = _attempt(run, run.cell.map, N, y, why)
        if best is not None:
            new, ynew, tails = best
            # margin: a rebuilt map that only just meets the tolerance would be rebuilt again a
            # few steps later; and a state whose tail has run far above it cannot be rescued by
            # interpolation (its truncation error moves with it), hence checks at every step
            if tails["axial"] <= REMAP_MARGIN * space_tol or (N in (run.N, N_max) and tails["axial"] <= space_tol):
                break  # at N_max the margin is waived: within space_tol is what was asked for
        if N >= N_max:
            # last resort, the current map at N_max: the rebuilt map is built in slender kinematics
            # (dZ = h^2 dz), which can misplace the nodes of a short, steep cell (found by a fuzz:
            # amplitude 0.9 on L = 2, a tail of 2.5e-3 at N = 256 on the rebuilt map, 4e-16 on the
            # uniform one); only as a last resort, since a kept map does not follow the thread
            cur = _attempt(run, run.cell.map, N, y, why) if (amap is not None and N != run.N) else None
            if cur is not None and cur[2]["axial"] <= space_tol:
                new, ynew, tails = cur
                break
            what = (f"axial spectral tail {best[2]['axial']:.3g} above space_tol={space_tol:.3g}" if best is not None
                    else "; ".join(why))
            raise ConvergenceError(
                f"the grid cannot follow the thread at t={t:.6g}: {what}, with N = N_max = {N_max} (raise N_max or "
                f"space_tol)", {"t": float(t), "tails": best[2] if best is not None else None, "n": run.n, "N": N,
                                "why": why})
        N = min(_next_N(N), N_max)
    rec.update({"to": [new.n, new.N], "tails_after": tails, "map_kept": new.cell.map is run.cell.map})
    remaps.append(rec)
    return new, ynew


def _refine_elements(run: Run, y, space_tol, N_max, t, step, remaps: list):
    """h-refinement of a spectral-element run (instead of map rebuilds): while the axial tail
    exceeds space_tol, halve every element whose own tail exceeds REFINE_FRACTION space_tol and
    transfer the state (exact on the nested grid, then projected onto the refined constraint
    rows), until the tail is within REMAP_MARGIN space_tol.  The map is kept.

    In the same event (never on its own: each transfer restarts the BDF2 history) pairs of
    neighbouring equal elements whose tails are both below COARSEN_FRACTION space_tol are merged:
    a bead that migrates along the thread leaves refined elements behind it (measured at L = 100,
    alpha = 50 without merging: N grew from 1 344 to 1 912 between t = 200 and 830 while the bead
    moved 10 h0).  A merged element's tail (its degrees p - 1 and p) grows by up to 2^p = 256, to
    at most ~0.08 space_tol."""
    tails = run.tails(y)
    if tails["axial"] <= space_tol:
        return run, None
    rec = {"t": float(t), "step": int(step), "from": [run.n, run.N], "tails_before": tails, "split": 0}
    cur, ycur = run, y
    p = cur.cell.grid.p
    first = True
    rec["merged"] = 0
    while True:
        et = element_tails(cur.cell, cur.dyn.x_of(ycur))
        flags = et > REFINE_FRACTION * space_tol
        merge = cur.cell.grid.mergeable(et < COARSEN_FRACTION * space_tol) if first else None
        first = False
        n_merge = 0 if merge is None else len(merge)
        N = (cur.cell.grid.K + int(flags.sum()) - n_merge) * p
        if N > N_max:
            raise ConvergenceError(
                f"the elements cannot follow the thread at t={t:.6g}: halving the {int(flags.sum())} elements above "
                f"{REFINE_FRACTION:g} space_tol needs N = {N} > N_max = {N_max} (axial tail {tails['axial']:.3g}, "
                f"space_tol={space_tol:.3g}): raise N_max or space_tol", {"t": float(t), "tails": tails, "N": cur.N})
        h_min = float(np.min(cur.cell.grid.h[flags])) / 2 if flags.any() else np.inf
        if h_min < MIN_ELEMENT:
            raise ConvergenceError(
                f"the elements cannot follow the thread at t={t:.6g}: an element would be halved to {h_min:.3g} in s, "
                f"below {MIN_ELEMENT:g} (axial tail {tails['axial']:.3g} above space_tol={space_tol:.3g}; at the "
                "clamped corner the tail falls only slowly with h): raise space_tol",
                {"t": float(t), "tails": tails, "N": cur.N})
        new = Run(cur.model, cur.Oh, cur.cell.map, cur.n, N, cur.ends, "elements",
                  edges=cur.cell.grid.split(flags, merge))
        ynew = _transferred(cur, new, ycur)
        if ynew is None:
            raise ConvergenceError(f"the state at t={t:.6g} cannot be transferred to the refined elements "
                                   f"(N = {N}): its projection onto J = 1 fails", {"t": float(t), "N": N})
        rec["split"] += int(flags.sum())
        rec["merged"] += n_merge
        cur, ycur = new, ynew
        tails = cur.tails(ycur)
        if tails["axial"] <= REMAP_MARGIN * space_tol:
            break
    rec.update({"to": [cur.n, cur.N], "tails_after": tails, "map_kept": True})
    remaps.append(rec)
    return cur, ycur


#: radial nodes added per radial refinement (n = 8 -> 12 -> 16: the defect falls by ~10 per 4
#: nodes on a smooth state, measured at the alpha = 50 equilibrium: 3.9e-4, 3.4e-5, 3.5e-6)
N_RADIAL_STEP = 4
#: reference length left out of the radial criterion next to a clamp (one radius h0): the
#: clamped corner is a singular point whose defect does not fall with n
CLAMP_EXCLUSION = 1.0
#: a radial raise is kept where it lowers the J defect by this factor at least, and a declined
#: one is tried again when the defect has grown by RADIAL_RETRY since
RADIAL_GAIN, RADIAL_RETRY = 2.0, 2.0


def _radial_defect(run: Run, y) -> dict:
    """The J defect of the criterion: :func:`incompressibility_defect` away from a clamp (by one
    h0, or a quarter of a shorter cell)."""
    Ze = run.cell.Z_end
    zmax = Ze - min(CLAMP_EXCLUSION, Ze / 4) if run.ends == "clamp" else None
    return incompressibility_defect(run.cell, run.dyn.x_of(y), Z_max=zmax)


def _raise_n(run: Run, y, J_tol, n_max, t, step, remaps: list):
    """Raise the radial nodes n (by N_RADIAL_STEP, up to ``n_max``) while the largest |J - 1|
    between the collocation points, away from a clamp, exceeds ``J_tol``.  Returns the (possibly
    new) run and state, or (run, None) if nothing changed; it never raises (a trial that cannot
    be built or transferred is declined), so its records in ``remaps`` always describe the state
    the run goes on with -- also in the file of a run that fails later.

    The criterion is the incompressibility defect, not the radial tail: at n = 8 on the paper's
    Fig. 1 domain the healthy runs (alpha = 10 - 100) end at or below 8e-3 away from the clamp
    at t = 500 (and alpha = 50 stays below 0.1 at every step),
    while the alpha = 500 run reaches 0.17 at the junction of a bead with the thread at t = 332
    and fails at 2.6; the radial tails of the same states (1e-3 against 3e-3) do not separate
    them (docs/axisymmetric-dynamics.md).  The defect measures the error across the radius and
    along the axis together, so a raise is kept only where it lowers the defect by RADIAL_GAIN at
    least (measured: a defect of 1.2e-7 from the axial grid was 1.2e-7 after n = 8 -> 16); a raise
    that does not is declined, recorded, and tried again only once the defect has doubled since
    the last declined trial.  A kept raise or an axial refinement since (which changes the axial
    part of the defect) resets that; the threshold is read from ``remaps``, so a restarted run
    makes the same decisions.  Called after the axial refinement of the same event, so that a
    trial is judged on a state whose axial tail is within space_tol."""
    if run.n >= n_max:
        return run, None  # off (the default) or at n_max: no defect to evaluate
    tol = J_tol
    if remaps and remaps[-1].get("declined"):  # the last event a declined raise: retry at twice its defect
        tol = RADIAL_RETRY * remaps[-1]["J_before"]["max"]
    jd = _radial_defect(run, y)
    if not jd["max"] > tol:  # (a NaN defect is no reason to refine)
        return run, None
    rec = {"t": float(t), "step": int(step), "from": [run.n, run.N], "radial": True, "J_before": jd}
    cur, ycur = run, y
    while jd["max"] > J_tol and cur.n < n_max:
        n = min(cur.n + N_RADIAL_STEP, n_max)
        try:
            new = Run(cur.model, cur.Oh, cur.cell.map, n, cur.N, cur.ends, cur.basis, edges=cur.edges)
        except ValueError:
            new = None
        ynew = None if new is None else _transferred(cur, new, ycur)
        jnew = None if ynew is None else _radial_defect(new, ynew)
        if jnew is None or jnew["max"] > jd["max"] / RADIAL_GAIN:
            break  # not a radial error (or not transferable): the raise would not help
        cur, ycur, jd = new, ynew, jnew
    if cur is run:
        rec.update({"declined": True, "trial": [n, run.N], "J_trial": jnew})
        remaps.append(rec)
        return run, None
    rec.update({"to": [cur.n, cur.N], "J_after": jd, "tails_after": cur.tails(ycur), "map_kept": True})
    remaps.append(rec)
    if jd["max"] > J_tol and cur.n < n_max:  # kept a raise, declined the next one: record that too
        remaps.append({"t": float(t), "step": int(step), "from": [cur.n, cur.N], "radial": True, "J_before": jd,
                       "declined": True, "trial": [n, cur.N], "J_trial": jnew})
    return cur, ycur


def _checkpoint_arrays(run, yn, ym1, yJ, tinfo, iinfo):
    return {"y": (yn, "mixed", "current state [u, v, a, p]"),
            "y_prev": (ym1, "mixed", "previous accepted state (BDF2 history)"),
            "y_jac": (yJ, "mixed", "state of the reused Newton matrix"),
            "tinfo": (tinfo, "sqrt(rho h0^3/gamma)", "[t_n, t_(n-1), next step size, a0/dt of the Newton matrix]"),
            "iinfo": (iinfo, "1", "[history length, accepted, rejected, Newton iterations, factorisations]"),
            "grid": (np.array([run.n, run.N], dtype=np.int64), "1", "(n, N) of the current discretisation"),
            "map": (run.map_coefficients, "h0", "Chebyshev coefficients of the current axial map Z(s)"),
            **({} if run.edges is None else {"edges": (run.edges, "1", "element ends in s (spectral elements)")})}


def _write_checkpoint(ef, arrays, extra):
    ef.write_checkpoint(arrays, extra)


def _peek_checkpoint(path):
    """(n, N, map length) recorded in the checkpoint (validated afterwards by read_checkpoint)."""
    from ...results._hdf5 import open_result

    f = open_result(path, _KIND)
    try:
        name = "checkpoint" if "checkpoint" in f else "checkpoint_new"
        c = f[name]
        grid = np.array(c["grid"], dtype=np.int64)
        nmap = int(c["map"].shape[0])
        nedges = int(c["edges"].shape[0]) if "edges" in c else None
        has = {k for k in ("basis", "symmetric") if k in f.attrs}
    except (KeyError, OSError, ValueError, TypeError) as exc:
        raise CheckpointError(f"{path}: holds no readable checkpoint ({exc})") from None
    finally:
        f.close()
    if grid.shape != (2,):
        raise CheckpointError(f"{path}: checkpoint grid has shape {grid.shape}, expected (2,)")
    return int(grid[0]), int(grid[1]), nmap, has, nedges


def _alias(name, value, alias, alias_value, default):
    """One of two spellings of a parameter (the issue's ``n_r``/``n_z`` and ``n``/``N``)."""
    if value is not None and alias_value is not None and value != alias_value:
        raise ValueError(f"{name}={value!r} and {alias}={alias_value!r} name the same parameter: give one")
    return default if value is None and alias_value is None else (value if value is not None else alias_value)


def evolve(model, *, Oh, length, n=None, N=None, n_r=None, n_z=None, boundary="periodic", basis=None, symmetric=True,
           amplitude=0.01, mode=1, seed=None, restart=None,
           t_end=np.inf, steady_tol=1e-7, wall_time=None, max_steps=None, output=None, overwrite=False,
           checkpoint_every=100, snapshot_dt=None, rtol=1e-6, atol=1e-9, dt=None, dt0=1e-2, newton_tol=3e-2,
           space_tol=1e-6, remap_every=1, N_max=256, n_max=None, J_tol=0.1,
           progress=None) -> AxisymmetricEvolution:
    r"""Integrate the full axisymmetric equations (``equ1``, ``equ2``, ``eq:numstress``, ``stress_bc``,
    ``kin_bc``) in time for any law.

    Parameters
    ----------
    model : AxisymmetricModel
        Material and a finite alpha.
    Oh : float
        Ohnesorge number :math:`\eta/\sqrt{\rho\gamma h_0}` (>= 0; the viscous stress
        :math:`2\,\mathrm{Oh}\,\mathbf D` in units :math:`\gamma/h_0`).
    length : float
        Period L (units :math:`h_0`).
    n, N : int
        Radial nodes (>= 4, default 8) and initial axial nodes (>= 16, default 32) of the half
        cell; N grows when the axial tail demands it, n where ``n_max`` allows it (below).
    n_r, n_z : int, optional
        The same as ``n`` and ``N`` (the names of the paper's grid, radial x axial points).
    boundary : {"periodic", "paper"}
        "periodic": a thread periodic in z with mirror planes at z = 0 and z = L/2 (Fourier in
        the axial coordinate).  "paper": the paper's Fig. 1 set-up, the domain -L <= z <= L,
        symmetric about z = 0 and clamped at z = +-L (no slip, h = h0), computed on [0, L] with
        a Legendre-Gauss-Lobatto basis (default) or spectral elements; diagnostics are over the
        whole domain (volume 2L).  The global bases have dense matrices and are practical up to L
        of a few fastest wavelengths; the paper's L = 100 needs ``basis="elements"``
        (docs/axisymmetric-dynamics.md).
    basis : {None, "fourier", "lobatto", "elements"}
        Axial basis (None: Fourier for "periodic", Lobatto for "paper"; the Fourier basis cannot
        carry the clamp).  "lobatto" on a periodic cell is an independent check of a Fourier run.
        "elements": spectral elements of degree 8 (:mod:`capelastic.numerics.spectral_elements`:
        sparse matrices, SuperLU), graded at a clamp and refined locally (below), on any ends
        (a mirror plane, the clamp, or a whole period with ``symmetric=False``); N and N_max
        are then multiples of 8 (N = 8 K for K elements, up to 8192 and 16384; N counts the
        computed interval: half a period, or the whole one).
    symmetric : bool
        True (default): the periodic thread is mirror-symmetric about z = 0 and z = L/2 and half a
        period is computed.  False: the whole period, no symmetry assumed (a random start then has
        random phases; momentum and symmetry are properties, not constructions: the transfers to
        another grid keep the total axial momentum exactly), on the full-period Fourier grid
        (:class:`~capelastic.numerics.fourier.PeriodicGrid`; the map is rebuilt on the whole
        period's surface, a bump at every steep flank, the surface's own Z(z), not slender
        kinematics, wherever the bead forms) or, ``basis="elements"``, on periodic spectral
        elements (``ElementGrid(right="none")``: the uniform map kept, the elements halved and
        merged where the beads form; long periodic threads).  Outputs cover 0 <= z <= L.
    amplitude, mode, seed : float, int or None, int or None
        Initial state at rest, exactly incompressible: :math:`r = R\rho(Z)`,
        :math:`z = \int_0^Z\rho^{-2}`, :math:`\rho^{-2} = 1 - a\,p(Z)`, so
        :math:`h^2 = 1 + a\,p + O(a^2)`: ``mode=k`` :math:`p = \cos(2\pi kZ/L)`; ``mode=None`` a
        random mirror-symmetric smooth :math:`p` (``seed``), max |p| = 1.  On the paper's domain
        the cell's period is 2L, so mode k is :math:`\cos(\pi kZ/L)`, completed by the next mode
        so that p = 0 at the clamp, and scaled to max |p| = 1.
    restart : path, optional
        Resume from the checkpoint of this file (bit for bit).
    t_end, steady_tol : float
        Stop at t_end, or when the largest generalised velocity and acceleration fall below
        steady_tol (at least one must be finite / positive).
    wall_time, max_steps : optional
        Stop with a checkpoint after so many seconds or accepted steps.
    output, overwrite : path or None, bool
        HDF5 file with snapshots, diagnostics and checkpoints; an existing file is refused unless
        ``overwrite`` (or it is the ``restart`` file).
    checkpoint_every : int
        Accepted steps between checkpoints.
    snapshot_dt : float, optional
        Time between stored snapshots (default: the initial and the final state only).
    rtol, atol, dt, dt0, newton_tol : float
        BDF2 local error tolerances (on the positions), fixed step (no adaptivity), first step,
        Newton tolerance in the error-weighted norm (where the local error tolerance is 1): the
        default 3e-2 keeps the iteration error a few per cent of the local error, inside the range
        0.01-0.1 of Hairer & Wanner (IV.8; CVODE uses 0.1).  It was 1e-3 before 2026-12-18: measured
        on the issue's work-precision case, 3e-2 takes 13-19 % less time (43 instead of 59
        factorisations), with errors in the same range (``benchmarks/bench_axisymmetric_dynamics.py``).
        With a fixed ``dt`` nothing scales it to the time error: a convergence study in space at
        fixed dt needs a small one (``tests/test_axisymmetric_dynamics.py``).  The constraint rows
        (hence the volume) do not depend on it: after each accepted step they are restored to 1e-13
        by Newton steps on the constraint alone (the controller's ``project``: with the factored
        matrix, then, if that contracts too slowly, the exact projection in the kinetic metric; on
        spectral elements to 1e-13 or to the rows' rounding floor where that is higher, below 1e-7:
        a stall of the exact projection, not a slow contraction).
    space_tol : float
        Largest axial spectral tail of the displacement fields accepted (the spatial error
        indicator, conservative: at the alpha = 50 equilibrium a tail of 1.7e-7 goes with errors
        of 8e-9); above it the map is rebuilt on the current state, then N raised.  On spectral
        elements instead every element whose own tail exceeds 0.1 space_tol is halved (and, in
        the same event, neighbouring equal elements with tails below 3e-4 space_tol are merged);
        the map is kept.
    remap_every : int
        Accepted steps between the tail checks (a multiple of it is where the checks happen, so
        a restarted run makes the same decisions).
    N_max : int
        Largest N the adaptivity may reach before a ConvergenceError.
    n_max, J_tol : int or None, float
        Radial refinement: where the largest :math:`|J - 1|` between the collocation points
        (:func:`~capelastic.models.axisymmetric_fields.incompressibility_defect`, a local relative
        volume error; away from a clamp, within one h0 of which the corner's singular defect
        does not fall with n) exceeds ``J_tol``, n is raised by 4 up to ``n_max`` (at the tail
        checks; the state is transferred like an axial refinement and the event recorded in
        ``remaps`` with ``"radial": True``).  Default n_max = n: off.  The healthy runs of the
        paper's Fig. 1 end at or below 8e-3 at n = 8 at t = 500; the thinnest thread (alpha = 500)
        passes 0.1 between t = 301 (0.077) and 316 (0.11).
    progress : bool or None
        tqdm progress bar (None: on a terminal and not under CI).

    Returns
    -------
    AxisymmetricEvolution
        ``error_estimate`` is the axial tail (what ``space_tol`` controls).  ``stats`` adds the
        steps, Newton iterations, factorisations, the final grid, ``tails`` (axial and radial, see
        :func:`~capelastic.models.axisymmetric_fields.resolution_tails`) and ``J_defect``, the
        largest :math:`|J - 1|` between the collocation points and where it lies
        (:func:`~capelastic.models.axisymmetric_fields.incompressibility_defect`): unless
        ``n_max`` allows it n is not adapted, and these two say whether it sufficed.

    Raises
    ------
    ValueError
        Bad parameters (named with their admissible range).
    ConvergenceError
        Step-size underflow, or a grid that cannot follow the thread within N_max.  With
        ``output``, the run up to its last accepted step is first recorded in the file with status
        "failed" (``diagnostics["output"]``): it reads back with :func:`capelastic.read_result`.
    CheckpointError
        A restart file that is not a complete, intact checkpoint of the same run.
    """
    Oh = check_Oh(Oh)
    L = check_range("length", length, 0.0)
    if boundary not in BOUNDARIES:
        raise ValueError(f"boundary={boundary!r}: the full axisymmetric model supports {BOUNDARIES}")
    ends = _ENDS[boundary]
    if symmetric not in (True, False):
        raise ValueError(f"symmetric={symmetric!r} must be True or False")
    if not symmetric:
        if boundary != "periodic":
            raise ValueError("symmetric=False needs boundary='periodic' (the paper's domain is symmetric about z = 0)")
        ends = "none"
    basis = axial_basis(ends, basis)
    # the cell: one period (Z = 0..L/2 computed, or 0..L if not symmetric), or the clamped domain
    # -L..L (Z = 0..L computed)
    Lc = L if boundary == "periodic" else 2 * L
    z_end = Lc if ends == "none" else Lc / 2
    n = check_integer("n", _alias("n", n, "n_r", n_r, 8), 4, "radial nodes", 40)
    # the local basis (sparse matrices) reaches the paper's Fig. 1 grids; a global one is dense
    local = basis == "elements"
    N = check_integer("N", _alias("N", N, "n_z", n_z, 32), 16, "axial nodes", 8192 if local else 1024)
    N_max = check_integer("N_max", N_max, N, "largest axial grid", 16384 if local else 2048)
    if local:
        for name, val in (("N", N), ("N_max", N_max)):
            if val % ELEMENT_DEGREE:
                raise ValueError(f"{name}={val!r}: with basis='elements' the axial grid is K elements of degree "
                                 f"{ELEMENT_DEGREE}, so {name} = K * {ELEMENT_DEGREE} must be a multiple of "
                                 f"{ELEMENT_DEGREE}")
    n_max = check_integer("n_max", n if n_max is None else n_max, n, "largest radial nodes", 40)
    J_tol = check_range("J_tol", J_tol, 0.0)
    remap_every = check_integer("remap_every", remap_every, 1, "steps between tail checks")
    checkpoint_every = check_integer("checkpoint_every", checkpoint_every, 1, "steps between checkpoints")
    for name, val in (("rtol", rtol), ("atol", atol), ("dt0", dt0), ("newton_tol", newton_tol),
                      ("space_tol", space_tol)):
        check_range(name, val, 0.0)
    steady_tol = check_range("steady_tol", steady_tol, 0.0, lo_open=False)
    if dt is not None:
        check_range("dt", dt, 0.0)
    t_end = float(t_end)
    if not t_end > 0:
        raise ValueError(f"t_end={t_end!r} is outside the admissible range 0 < t_end <= inf")
    if not (math.isfinite(t_end) or steady_tol > 0):
        raise ValueError("an infinite t_end needs a steady_tol > 0")
    if max_steps is not None:
        check_integer("max_steps", max_steps, 0, "accepted steps")
    if wall_time is not None:
        check_range("wall_time", wall_time, 0.0)
    if snapshot_dt is not None:
        check_range("snapshot_dt", snapshot_dt, 0.0)
    settings = {"rtol": float(rtol), "atol": float(atol), "dt_fixed": float(dt or 0.0), "newton_tol": float(newton_tol),
                "space_tol": float(space_tol), "remap_every": int(remap_every), "n_max": int(n_max),
                "J_tol": float(J_tol)}
    params = {"alpha": float(model.alpha), "Oh": float(Oh), "length": L, "n": n, "N": N, "boundary": boundary,
              "basis": basis, "symmetric": bool(symmetric)}

    t0_wall = time.perf_counter()
    fields = _snapshot_fields()
    prior_diag = np.zeros((0, len(DIAG_NAMES)))
    prior_snaps: list = []
    remaps: list = []
    if restart is not None:
        nn, NN, nmap, has, nedges = _peek_checkpoint(restart)
        # files of earlier versions hold no "basis" / "symmetric": they are Fourier runs of a half cell
        old = {"basis": "fourier", "symmetric": True}
        want = {k: v for k, v in params.items() if k in has or k not in old or v != old[k]}
        if (nedges is not None) != (basis == "elements"):
            raise CheckpointError(f"{restart}: checkpoint {'holds' if nedges else 'holds no'} element ends; this run "
                                  f"has basis={basis!r}")
        if nedges is not None and nedges != NN // ELEMENT_DEGREE + 1:
            raise CheckpointError(f"{restart}: checkpoint has {nedges} element ends for N = {NN}")
        # the probe only sizes the state: uniform elements have the same unknowns as refined ones
        probe = Run(model, Oh, AxialMap.uniform(Lc), nn, NN, ends, basis)
        ntot = probe.dyn.n
        ck = read_checkpoint(restart, _KIND, want=want, material=model.material,
                             shapes={"y": ((ntot,), float), "y_prev": ((ntot,), float), "y_jac": ((ntot,), float),
                                     "tinfo": ((4,), float), "iinfo": ((5,), np.int64), "grid": ((2,), np.int64),
                                     "map": ((nmap,), float),
                                     **({} if nedges is None else {"edges": ((nedges,), float)})},
                             snapshot_fields=fields)
        a = ck["arrays"]
        extra = ck["extra"]
        for kk, v in settings.items():
            if kk in extra and float(extra[kk]) != float(v):
                raise CheckpointError(f"{restart}: checkpoint was written with {kk}={extra[kk]!r}, this run has {v!r}")
        try:
            # files of earlier versions hold no map_span: their maps were on [0, pi]
            span = float(extra.get("map_span", np.pi))
            run = Run(model, Oh, AxialMap(Lc, a["map"], span=span), nn, NN, ends, basis,
                      edges=a["edges"] if nedges is not None else None)
        except ValueError as exc:
            raise CheckpointError(f"{restart}: checkpoint map or element ends are not valid ({exc})") from None
        yn, ym1, yJ, tinfo, iinfo = a["y"], a["y_prev"], a["y_jac"], a["tinfo"], a["iinfo"]
        probe_out = np.zeros(run.dyn.n)
        if run.dyn.rhs(yn, probe_out) == 0:
            raise CheckpointError(f"{restart}: checkpoint state is outside the equations' domain")
        prior_diag = np.stack([ck["diag"][k] for k in DIAG_NAMES], axis=1) if len(ck["diag"]["t"]) else prior_diag
        prior_snaps = ck["snaps"]
        remaps = json.loads(extra.get("remaps", "[]"))
        next_snap = float(extra.get("next_snapshot", np.inf))
    else:
        run, yn = _initial_run(model, Oh, Lc, n, N, amplitude, mode, seed, float(space_tol), N_max, ends, basis)
        ym1, yJ = yn.copy(), yn.copy()
        tinfo = np.array([0.0, 0.0, float(dt0) if dt is None else float(dt), 0.0])
        iinfo = np.zeros(5, dtype=np.int64)
        iinfo[0] = 1
        next_snap = float(snapshot_dt) if snapshot_dt else np.inf

    ef = open_output(output, restart=restart, overwrite=overwrite, kind=_KIND, material=model.material,
                     params={**params, **settings},
                     grids={"z_out": (np.linspace(0.0, z_end, N_Z_OUT), "h0",
                                      "current axial positions of the surface samples (half cell)"),
                            "R_out": (R_OUT, "h0", "material radii of the field samples"),
                            "Z_out": (np.linspace(0.0, z_end, N_ZM_OUT), "h0",
                                      "material axial coordinates of the field samples")},
                     fields=fields, diagnostics=_DIAG_SPEC, prior_diag=prior_diag, prior_snaps=prior_snaps)
    log = RunLog(ef, progress_bar(progress, t_end, f"evolve (full) alpha={model.alpha:g} Oh={Oh:g}"),
                 checkpoint_every, wall_time, t0_wall)
    if restart is None:
        log.start(np.array([[0.0, 0.0, *run.dyn.diagnostics(yn), 0.0]]), run.snapshot(0.0, yn))
    steady_rebuilds = int(extra.get("steady_rebuilds", 0)) if restart is not None else 0
    w = np.zeros(1)
    iw = np.zeros(1, dtype=np.int64)
    reason = None
    dt_fixed = float(dt or 0.0)
    buf = np.zeros((max(remap_every, 1), len(DIAG_NAMES)))
    corr = np.zeros(1, dtype=np.int64)

    def checkpoint():
        log.flush()
        _write_checkpoint(ef, _checkpoint_arrays(run, yn, ym1, yJ, tinfo, iinfo),
                          {**settings, "next_snapshot": next_snap, "remaps": json.dumps(remaps),
                           "steady_rebuilds": steady_rebuilds, "map_span": run.cell.map.span})

    def finish(why, failure=None):
        """The end of this call (also of a failed one): the final snapshot, a checkpoint, the status."""
        log.final_snapshot(tinfo[0], lambda: run.snapshot(tinfo[0], yn))
        tails = run.tails(yn)
        stats = {"accepted": int(iinfo[1]), "rejected": int(iinfo[2]), "newton": int(iinfo[3]),
                 "factorisations": int(iinfo[4]), "wall_s": time.perf_counter() - t0_wall,
                 "final_grid": [run.n, run.N], "unknowns": int(run.cell.n_dof), "tails": tails,
                 "J_defect": incompressibility_defect(run.cell, run.dyn.x_of(yn)),
                 **({} if failure is None else {"failure": failure})}
        if ef is not None:
            checkpoint()
            ef.f.attrs["status"] = str(why)
            ef.f.attrs["stats"] = json.dumps(stats)
            ef.f.attrs["remaps"] = json.dumps(remaps)
            ef.f.attrs["error_estimate"] = float(tails["axial"])
            ef.close()
        return stats, float(tails["axial"])

    with log.running(finish):
        while True:
            left = remap_every - int(iinfo[1]) % remap_every
            if max_steps is not None:
                left = min(left, int(max_steps) - int(iinfo[1]))
                if left <= 0:
                    reason = "max_steps"
                    break
            t_before = tinfo[0]
            dyn = run.dyn
            corr = np.zeros(dyn.n, dtype=np.int64) if corr.shape[0] != dyn.n else corr
            status, m = bdf2.advance(*run.callbacks(), w, iw, dyn.mass, dyn.steady_mask, dyn.error_mask, corr, yn,
                                     ym1, yJ, tinfo, iinfo, t_end, next_snap, log.steps_left(left), float(rtol),
                                     float(atol), dt_fixed, float(steady_tol), float(newton_tol), buf)
            log.chunk(buf, m, t_before, tinfo[0], t_end)
            if status == -1:
                d = dyn.diagnostics(yn)
                tl = run.tails(yn)
                jd = incompressibility_defect(run.cell, dyn.x_of(yn))
                # name the radial tail and the J defect, the usual suspects when the axial tail is
                # within space_tol (alpha = 500 on L = 100 stalled at n = 8 with a radial tail of 3e-3)
                what = (f"Newton did not converge with the fixed step dt={dt_fixed:.6g}" if dt_fixed > 0 else
                        "step size underflow (Newton / error control)")
                radial = ("which is not adapted: if it is large, raise n (or allow n_max > n)" if n_max == n else
                          f"adapted up to n_max={n_max} where J_tol={J_tol:.2g} is exceeded")
                raise ConvergenceError(
                    f"full time stepping failed at t={tinfo[0]:.6g}: {what}; the state may have left the "
                    f"material's domain or the grid is too coarse (axial tail "
                    f"{tl['axial']:.2g} against space_tol={float(space_tol):.2g}; radial tail {tl['radial']:.2g} at "
                    f"n={run.n}, {radial}; |J - 1| between the collocation "
                    f"points up to {jd['max']:.2g} at R={jd['R']:.3g}, Z={jd['Z']:.6g})",
                    {"t": float(tinfo[0]), "dt": float(tinfo[2]), "steps": int(iinfo[1]), "rejected": int(iinfo[2]),
                     "r_min": float(d[5]), "grid": [run.n, run.N], "tails": tl, "J_defect": jd})
            if status == 3:
                log.snapshot(run.snapshot(tinfo[0], yn))
                next_snap = next_snapshot_time(next_snap, tinfo[0], snapshot_dt)
            if status in (1, 2) or (int(iinfo[1]) % remap_every == 0 and m):
                # the final state too: a run never returns a state whose tail exceeds space_tol
                # (a steady state found on a grid that no longer resolves it goes on, rebuilt)
                new, ynew = _adapt(run, yn, float(space_tol), N_max, tinfo[0], iinfo[1], remaps,
                                   larger=status == 2 and steady_rebuilds >= 2, N_min=N)
                steady_rebuilds = steady_rebuilds + 1 if (status == 2 and ynew is not None) else 0
                # then the radial resolution, on the axially refined state
                rad, yrad = _raise_n(new if ynew is not None else run, yn if ynew is None else ynew, J_tol, n_max,
                                     tinfo[0], iinfo[1], remaps)
                if yrad is not None:
                    new, ynew = rad, yrad
                if ynew is not None:
                    run = new
                    yn = ynew
                    ym1, yJ = yn.copy(), yn.copy()
                    iinfo[0] = 1  # restart the BDF2 history (one BDF1 step) on the new grid
                    tinfo[3] = 0.0
                    if dt_fixed <= 0.0:
                        h_restart = restart_step(run.dyn, yn, float(rtol), float(atol))
                        if np.isfinite(h_restart) and h_restart > 0.0:
                            tinfo[2] = min(tinfo[2], h_restart)
                    if status == 2:
                        status = 0
                if status in (1, 2):
                    reason = bdf2.STATUS[status]
                    break
            log.checkpoint_if_due(checkpoint)
            if log.out_of_time():
                reason = "wall_time"
                break
    stats, est = finish(reason)
    diag = np.concatenate([prior_diag, log.diagnostics(len(DIAG_NAMES))], axis=0)
    st = list(prior_snaps) + list(log.snaps)
    col = {k: diag[:, i].copy() for i, k in enumerate(DIAG_NAMES)}
    return AxisymmetricEvolution(
        z_out=np.linspace(0.0, z_end, N_Z_OUT), h=st[-1][1]["h"], R_out=R_OUT.copy(),
        Z_out=np.linspace(0.0, z_end, N_ZM_OUT), t=col["t"], free_energy=col["free_energy"], kinetic=col["kinetic"],
        dissipation=col["dissipation"], volume=col["volume"], vmax=col["vmax"], r_min=col["r_min"],
        r_max=col["r_max"], dt=col["dt"], snapshot_t=np.array([s[0] for s in st]),
        snapshot_h=np.array([s[1]["h"] for s in st]), snapshot_r=np.array([s[1]["r"] for s in st]),
        snapshot_z=np.array([s[1]["z"] for s in st]), snapshot_p=np.array([s[1]["p"] for s in st]),
        error_estimate=est, tolerance=float(space_tol), remaps=remaps, status=reason,
        params={**params, "material": model.material.to_dict()}, stats=stats,
        path=None if output is None else str(output), material=model.material,
        parameters={**model.parameters, "Oh": float(Oh)})

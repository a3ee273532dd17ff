r"""Periodic equilibria of the full axisymmetric problem (paper, "Analysis beyond the slender
approximation"; Fig. 5 dashed, the green squares of Figs. 3-4).

Strategy
--------
1. The slender periodic state of the same period and volume
   (:func:`capelastic.solvers.slender.selection.periodic_state`), bead moved to z = 0.
2. The axial map equidistributing :math:`h^{-1/2}\,\mathrm d\ell` plus a bump at the steepest
   point of that profile (:class:`~capelastic.models.axisymmetric_grid.AxialMap`), and the initial
   guess in slender kinematics (``r = R h(z)``, ``dZ = h^2 dz``, ``p = P_rR h + alpha kappa``).
3. A coarse level (n = 6, the smallest N that resolves the slender profile to 2e-5): damped Newton
   from the slender guess (backtracking and a limit on the relative change of the stretches;
   *plain* Newton from this guess fails at alpha = 100).  If it fails: pseudo-transient
   continuation in the :math:`H^1` metric (l = 1, then 2), in the kinetic-energy metric, then
   larger coarse N (every attempt is recorded in ``history``).
4. The target grid (n, N) from the spectrally interpolated coarse solution (in the reference
   coordinates, on the new map): a few Newton/chord steps, typically one LU.
5. The a posteriori error indicator, the spreads of ``tension(z)`` and ``eshelby(Z)`` along the
   cell: above ``tol`` the grid is refined in N (the next candidate of :data:`AUTO_N`, from the
   interpolated state) or in n (+2) -- whichever direction's spectral tail is not resolved
   (:func:`~capelastic.models.axisymmetric_fields.resolution_tails`) -- up to ``max_refinements``
   times, then a ConvergenceError.

Measured (neo-Hookean, period the slender :math:`\lambda^*` at Oh = 1, defaults, this machine,
``benchmarks/bench_axisymmetric_equilibria.py``): see docs/axisymmetric.md.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...errors import ConvergenceError, NoSolutionError
from ...models.axisymmetric_cell import AxisymmetricCell
from ...models.axisymmetric_fields import diagnostics, resolution_tails, transfer  # noqa: F401  (transfer: re-export)
from ...models.axisymmetric_grid import AxialMap, UniformShape
from ...models.base import finite
from ...numerics.fourier import MirrorGrid
from ...numerics.pseudo_transient import solve
from ...results.axisymmetric import AxisymmetricSelectedState, AxisymmetricState
from ..memo import Memo

__all__ = ["periodic_state", "selected_state", "transfer", "choose_N", "SlenderShape", "AUTO_N", "COARSE_N"]

#: Candidates of N="auto" and of the refinements.
AUTO_N = (32, 40, 48, 56, 64, 72, 80, 96, 112, 128, 160, 192, 224, 256)
#: Candidates of the coarse level.
COARSE_N = (24, 32, 40, 48, 64, 80, 96, 128)
#: Coarse radial nodes (the coarse level only provides the start of Newton).
N_COARSE = 6
_SHAPES = Memo(16)


class SlenderShape:
    r"""A slender periodic profile with the bead at z = 0: ``shape(z) -> (h, h', h'')``.

    Wraps the :class:`~capelastic.results.profile.Profile` of a slender periodic state (string at
    z = 0 there; shifted by L/2)."""

    def __init__(self, state):
        self.state = state
        self.profile = state.profile
        self.L = float(state.wavelength)

    def __call__(self, z):
        z = np.asarray(z, dtype=float)
        return self.profile._eval(z + self.L / 2)


def _slender_shape(model, period: float):
    """Slender periodic state of the period (same energy and alpha), memoised per model."""
    from ...models import SlenderModel
    from ..slender.selection import periodic_state as slender_periodic_state

    def compute():
        st = slender_periodic_state(SlenderModel(model.energy, model.alpha), period)
        return SlenderShape(st)

    return _SHAPES.get((model.key, float(period)), compute)


def _map(shape) -> AxialMap:
    """The axial map of a shape (N-independent; built once per shape and kept on it)."""
    m = shape.__dict__.get("_axial_map")
    if m is None:
        m = shape.__dict__["_axial_map"] = AxialMap.from_shape(shape)
    return m


def choose_N(shape, tol: float, candidates=AUTO_N) -> int:
    """Smallest N of ``candidates`` whose map resolves the slender ``shape`` to ``tol``
    (:meth:`AxialMap.resolution`; measured: 1e-10 gives T and K spreads of 1e-10 to 1e-9 and
    errors of about 1e-11 on r and T for alpha <= 100)."""
    if isinstance(shape, UniformShape):
        return candidates[0]
    amap = _map(shape)
    for N in candidates:
        if amap.resolution(shape, MirrorGrid(N)) < tol:
            return N
    return candidates[-1]


def _check_grid(n, N):
    from ...validation import check_integer

    ni = check_integer("n", n, 4, "radial nodes")
    if isinstance(N, str):
        if N != "auto":
            raise ValueError(f"N={N!r} must be 'auto' or an integer >= 16")
        return ni, N
    return ni, check_integer("N", N, 16, "axial nodes")


def _check_problem(model, period: float):
    from .stability import cutoff, onset

    if not math.isfinite(model.alpha):
        raise ValueError(f"alpha={model.alpha!r}: the full equilibrium needs a finite alpha (an elastic solid)")
    a0 = onset(model)
    if model.alpha <= a0:
        raise NoSolutionError(f"alpha={model.alpha!r} is at or below the onset alpha = {a0:.6g}: the cylinder is "
                              "stable and the only periodic state is the cylinder (admissible range alpha > onset)")
    qm = cutoff(model)
    Lm = 2 * math.pi / qm
    if period <= Lm:
        raise NoSolutionError(f"period={period!r} is below the marginal wavelength 2 pi/q_m = {Lm:.10g} of the full "
                              f"model at alpha={model.alpha!r}: no non-uniform branch (admissible range period > {Lm:.10g})")
    return Lm


def _coarse(model, shape, Nt: int, attempts: list):
    """Stage 3: a coarse solution from the slender guess (damped Newton, then gradient flows, then
    larger coarse N); returns (cell, x, info)."""
    uniform = isinstance(shape, UniformShape)
    Nc = min(Nt, choose_N(shape, 2e-5, COARSE_N))
    grids = [Nc] + [m for m in COARSE_N if Nc < m <= Nt][:2]
    methods = ("newton", ("sobolev", 1.0), ("sobolev", 2.0), "mass")
    amap = AxialMap.uniform(shape.L) if uniform else _map(shape)
    for N in grids:
        # the coarse level only provides the start of Newton: full pressure resolution in s there
        # (measured: with p_cut = 2 the H1 gradient flow fails at alpha = 50 on (6, 40))
        cell = AxisymmetricCell(model, amap, N_COARSE, N, p_cut=0)
        x0 = cell.uniform_state() if uniform else cell.slender_state(shape)
        for met in methods:
            ptc = met != "newton"
            try:
                x, info = solve(cell, x0, pseudo_transient=ptc, metric=met if ptc else "mass",
                                relaxation_time=1.0 / max(cell.coef, 1.0), what=f"coarse level (6, {N}), {met}")
            except ConvergenceError as e:
                attempts.append(dict(n=N_COARSE, N=N, method=str(met), ok=False,
                                     iterations=len(e.diagnostics.get("history", [])),
                                     merit=float(e.diagnostics.get("merit", math.nan))))
                continue
            attempts.append(dict(n=N_COARSE, N=N, method=str(met), ok=True, iterations=info["iterations"],
                                 merit=float(info["merit"])))
            return cell, x, info
    raise ConvergenceError(f"the coarse solve from the slender guess failed on every attempt: {attempts}",
                           {"attempts": attempts})


def _level(model, amap, n, N, cell_from, x_from, history):
    cell = AxisymmetricCell(model, amap, n, N, p_cut=2)
    x0 = transfer(cell_from, x_from, cell)
    try:
        x, info = solve(cell, x0, relaxation_time=1.0 / max(cell.coef, 1.0), what=f"level ({n}, {N})")
    except ConvergenceError as e:
        history.append(dict(level=f"({n}, {N})", method="newton", ok=False,
                            iterations=len(e.diagnostics.get("history", []))))
        raise ConvergenceError(f"Newton on the grid (n={n}, N={N}) failed from the interpolated state: {e}",
                               {**e.diagnostics, "levels": history}) from None
    history.append(dict(level=f"({n}, {N})", method="newton", ok=True, iterations=info["iterations"],
                        factorizations=info["factorizations"], merit=float(info["merit"]), time=info["time"]))
    return cell, x


def periodic_state(model, period: float, *, n: int = 12, N="auto", tol: float = 1e-9, map_tol: float = 1e-10,
                   max_refinements: int = 2, _shape=None, _cls=AxisymmetricState, _extra=None) -> AxisymmetricState:
    r"""The periodic equilibrium of the full axisymmetric model with period ``period``.

    Mirror-symmetric about the bead centre (z = 0) and the neck (z = L/2), so that the current
    period equals the reference one; the cylinder's volume (exact, by incompressibility and the
    fixed period); on the branch that grows from the cylinder through the mode of wavelength L.

    Parameters
    ----------
    model : AxisymmetricModel
        Any law; finite alpha above the onset (``6 G``).
    period : float
        L (units h0), above the marginal wavelength :math:`2\pi/q_m` of the full model.
    n : int
        Radial nodes of the target grid (``z`` has n, ``b`` and ``p`` have n - 1; >= 4).
    N : int or "auto"
        Axial nodes 0..N; "auto": the smallest of :data:`AUTO_N` whose map resolves the slender
        profile to ``map_tol``.
    tol : float
        Required ``error_estimate`` (the T and K spreads along the cell); above it the grid is
        refined (N or n, see the module docstring).
    max_refinements : int
        Refinements before a ConvergenceError.

    Returns
    -------
    AxisymmetricState

    Raises
    ------
    ValueError
        ``period`` not positive and finite, bad grid sizes, an energy the full model does not
        support (terms beyond surface + elastic).
    NoSolutionError
        alpha at or below the onset, or a period at or below the marginal wavelength.
    ConvergenceError
        Newton failure (with the per-level history), or ``tol`` not reached after the refinements.
    """
    t0 = time.perf_counter()
    L = finite("period", period, 0.0)
    tol = finite("tol", tol, 0.0)
    n, N = _check_grid(n, N)
    _check_problem(model, L)
    shape = _shape if _shape is not None else _slender_shape(model, L)
    if isinstance(N, str):
        N = choose_N(shape, map_tol)
    history: list = []
    attempts: list = []
    cell, x, info = _coarse(model, shape, N, attempts)
    history.append(dict(level=f"({cell.radial.n}, {cell.grid.N})", method="coarse", ok=True, attempts=attempts,
                        iterations=info["iterations"], merit=float(info["merit"])))
    amap = cell.map
    cell, x = _level(model, amap, n, N, cell, x, history)
    diag = diagnostics(cell, x)
    est = max(diag["Tbar_spread"], diag["Kbar_spread"])
    history[-1]["error_estimate"] = est
    for _ in range(int(max_refinements)):
        if est <= tol:
            break
        # refine where the spectrum is not resolved: N while the axial tail is above the
        # estimate, otherwise n (measured at alpha >= 50 with N = "auto": the spreads are radial);
        # both where both tails are within 10x of it -- found by a property test: alpha = 38 on a
        # long period (4 L*), tails 3.7e-7 (axial) and 5.9e-7 (radial) at an estimate of 4.3e-7:
        # n alone went 12 -> 16 with the estimate rising to 5.2e-7, where N = 160 gives 1.2e-10
        tails = resolution_tails(cell, x)
        history[-1]["tails"] = tails
        larger = [m for m in AUTO_N if m > cell.grid.N]
        if tails["axial"] > est and larger:
            nn, NN = cell.radial.n, larger[0]
        elif larger and min(tails["axial"], tails["radial"]) > 0.1 * est:
            nn, NN = cell.radial.n + 2, larger[0]
        else:
            nn, NN = cell.radial.n + 2, cell.grid.N
        cell, x = _level(model, amap, nn, NN, cell, x, history)
        diag = diagnostics(cell, x)
        est = max(diag["Tbar_spread"], diag["Kbar_spread"])
        history[-1]["error_estimate"] = est
    if not est <= tol:
        raise ConvergenceError(
            f"periodic_state(alpha={model.alpha!r}, period={L!r}): error estimate {est:.3g} (T spread "
            f"{diag['Tbar_spread']:.3g}, K spread {diag['Kbar_spread']:.3g}) above tol={tol:.3g} on the finest grid "
            f"(n={cell.radial.n}, N={cell.grid.N}); raise n, N or max_refinements, or loosen tol",
            {"levels": history, "error_estimate": est})
    sl = getattr(shape, "state", None)
    slender = {} if sl is None else dict(h_min=sl.h_min, h_max=sl.h_max, Tbar=sl.Tbar, pbar=sl.pbar,
                                         sphericity=sl.sphericity)
    return _cls(alpha=model.alpha, wavelength=L, r_min=diag["r_min"], r_max=diag["r_max"], volume=diag["volume"],
                volume_error=diag["volume_error"], sphericity=diag["sphericity"], Tbar=diag["Tbar"],
                Kbar=diag["Kbar"], Tbar_spread=diag["Tbar_spread"], Kbar_spread=diag["Kbar_spread"],
                Tbar_material_spread=diag["Tbar_material_spread"], p_axis_bead=diag["p_axis_bead"],
                p_axis_neck=diag["p_axis_neck"], error_estimate=est, tolerance=tol, n=cell.radial.n, N=cell.grid.N,
                p_cut=cell.p_cut, map_coefficients=amap.coefficients.copy(), unknowns=x,
                z_sections=diag["z_sections"], T_of_z=diag["T_of_z"], Z_sections=diag["Z_sections"],
                K_of_Z=diag["K_of_Z"], history=history, slender=slender, time=time.perf_counter() - t0,
                model=model, material=model.material, parameters=model.parameters, **(_extra or {}))


def selected_state(model, Oh: float, **kw) -> AxisymmetricSelectedState:
    r"""The full-model counterpart of :meth:`SlenderModel.selected_state`: :func:`periodic_state` at
    the full model's own fastest-growing wavelength :math:`2\pi/q^*` (``model.fastest_mode(Oh)``).

    Keyword arguments go to :func:`periodic_state`."""
    from .stability import fastest_mode

    fm = fastest_mode(model, Oh)
    return periodic_state(model, fm.wavelength, _cls=AxisymmetricSelectedState,
                          _extra=dict(Oh=fm.Oh, q=fm.q, omega=fm.omega), **kw)

r"""Parameter sweeps: one study mapped over a grid of parameters, in parallel, resumable.

A *study* is a top-level (picklable) function that takes keyword parameters and returns a dict of
numbers (floats or numeric arrays), e.g. :func:`study_coexistence` returning the COAS pair
``h1, h2, pbar, Tbar`` of ``eq_P``/``eq_T`` at one ``alpha``.  :func:`sweep` evaluates it at every
point of a grid through joblib (``"loky"`` processes, ``"threading"``) or on a dask.distributed
cluster (``"dask"``), writes each point to an HDF5 file the moment it is done, and on a second call
with the same file runs only the points still missing -- a killed sweep loses at most the points
that were in flight.

Example::

    import capelastic as ce
    from capelastic.sweeps import study_coexistence

    res = ce.sweep(study_coexistence, {"alpha": [10, 20, 50], "material": ["gent"], "Jm": [10, 20]},
                   n_jobs=2, output="coexistence.h5")
    res.column("h1")        # array over the 6 points, in grid order

Files hold numbers and strings only (no pickles): parameters as columns, each point's results as
datasets of a group ``points/<index>``.
"""

from __future__ import annotations

import inspect
import itertools
import numbers
import sys
import time
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Callable

import attrs
import h5py
import numpy as np

from ..errors import CheckpointError
from ..results._hdf5 import USERBLOCK, open_result, seal
from ..results.sweep import KIND, SweepResult, _init_file, _read_file, _read_table, _write_point  # noqa: F401

__all__ = ["SweepResult", "sweep", "make_grid", "study_coexistence", "study_critical_point", "study_fastest_mode",
           "study_selected_state", "STUDIES"]

BACKENDS = ("loky", "threading", "dask")


# --------------------------------------------------------------------------- grid
def _scalar(name, v):
    """A grid value as a plain Python int, float or str (numbers are compared exactly on resume)."""
    if isinstance(v, (bool, np.bool_)):
        return int(v)
    if isinstance(v, numbers.Integral):
        return int(v)
    if isinstance(v, numbers.Real):
        return float(v)
    if isinstance(v, str):
        return v
    raise ValueError(f"parameter {name}: value {v!r} of type {type(v).__name__} is not a number or a string")


def make_grid(grid) -> tuple[tuple[str, ...], list[dict]]:
    """Parameter names and the list of points of a grid.

    Parameters
    ----------
    grid : dict[str, sequence] or list[dict]
        A dict of value lists is expanded as a Cartesian product (the last name varies fastest); a
        scalar value counts as a list of one.  A list of dicts is taken as the points themselves
        (all with the same names).

    Raises
    ------
    ValueError
        Empty grid, empty value list, points with different names, or a value that is neither a
        number nor a string.
    """
    if isinstance(grid, Mapping):
        if not grid:
            raise ValueError("grid={} is empty: give at least one parameter with at least one value")
        names = tuple(str(k) for k in grid)
        axes = []
        for k, vals in grid.items():
            if isinstance(vals, (str, numbers.Number)):
                vals = [vals]
            vals = list(np.asarray(vals).ravel()) if isinstance(vals, np.ndarray) else list(vals)
            if not vals:
                raise ValueError(f"grid parameter {k!r} has an empty list of values: give at least one value")
            axes.append([_scalar(k, v) for v in vals])
        points = [dict(zip(names, combo)) for combo in itertools.product(*axes)]
    elif isinstance(grid, Sequence) and not isinstance(grid, str):
        if len(grid) == 0:
            raise ValueError("grid=[] is empty: give at least one point")
        if not all(isinstance(p, Mapping) for p in grid):
            raise ValueError("grid as a list must hold dicts (one per point) of parameter name -> value")
        names = tuple(str(k) for k in grid[0])
        if not names:
            raise ValueError("grid points must name at least one parameter, got an empty dict")
        points = []
        for i, p in enumerate(grid):
            if tuple(str(k) for k in p) != names and set(map(str, p)) != set(names):
                raise ValueError(f"grid point {i} has parameters {sorted(p)}, expected {sorted(names)} like point 0")
            points.append({n: _scalar(n, p[n]) for n in names})
    else:
        raise ValueError(f"grid must be a dict of value lists or a list of dicts, got {type(grid).__name__}")
    for n in names:
        if not n.isidentifier():
            raise ValueError(f"grid parameter name {n!r} is not a valid Python identifier (keyword argument)")
        kinds = {type(p[n]) is str for p in points}
        if len(kinds) > 1:
            raise ValueError(f"grid parameter {n!r} mixes strings and numbers; use one type per parameter")
    return names, points


def _check_signature(func, names):
    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):
        return
    params = sig.parameters
    if any(p.kind is p.VAR_KEYWORD for p in params.values()):
        return
    accepted = [n for n, p in params.items() if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    unknown = [n for n in names if n not in accepted]
    if unknown:
        raise ValueError(
            f"unknown parameter(s) {unknown} for study {_func_name(func)}: it accepts {accepted}"
        )
    missing = [n for n, p in params.items()
               if p.default is p.empty and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY) and n not in names]
    if missing:
        raise ValueError(f"study {_func_name(func)} needs parameter(s) {missing}, which the grid does not give")


def _func_name(func) -> str:
    return f"{getattr(func, '__module__', '?')}.{getattr(func, '__qualname__', repr(func))}"


# --------------------------------------------------------------------------- one point (runs on workers)
def _run_point(func, index, kwargs, record_errors):
    """Evaluate one point; top level so that loky and dask can ship it to workers."""
    t0 = time.perf_counter()
    try:
        out = func(**kwargs)
        res = _check_output(out)
    except Exception as exc:  # noqa: BLE001 - recorded with its type, or re-raised
        if not record_errors:
            raise
        return index, None, f"{type(exc).__name__}: {exc}", time.perf_counter() - t0
    return index, res, None, time.perf_counter() - t0


def _check_output(out) -> dict:
    if not isinstance(out, Mapping):
        raise ValueError(f"a study must return a dict of numbers, got {type(out).__name__}")
    res = {}
    for k, v in out.items():
        k = str(k)
        if not k or "/" in k or k == ".":
            raise ValueError(f"result name {k!r} cannot name an HDF5 dataset (empty or contains '/')")
        a = np.asarray(v)
        if a.dtype.kind not in "biufc":
            raise ValueError(f"result {k!r} = {v!r}: a study must return numbers or numeric arrays (dtype {a.dtype})")
        res[k] = a.astype(np.float64) if a.dtype.kind in "biu" else a
    return res


def _want_progress(progress) -> bool:
    if progress is None:
        try:
            return sys.stderr.isatty()
        except (AttributeError, ValueError):
            return False
    return bool(progress)


def sweep(func: Callable[..., dict], grid, n_jobs: int | None = None, backend: str = "loky", progress=None,
          output=None, errors: str = "raise", client=None) -> SweepResult:
    r"""Evaluate a study at every point of a parameter grid.

    Parameters
    ----------
    func : callable
        Top-level (picklable) function taking the grid's parameters as keyword arguments and
        returning a dict of numbers or numeric arrays, e.g. :func:`study_coexistence`.
    grid : dict[str, sequence] or list[dict]
        Cartesian grid ``{"alpha": [10, 20], "Jm": [5, 10]}`` (last name fastest) or explicit
        points ``[{"alpha": 10, "Jm": 5}, ...]``.  Values are numbers or strings.
    n_jobs : int, optional
        Parallel workers; ``None`` means 1 for ``"loky"``/``"threading"`` and every worker thread
        of the cluster (-1) for ``"dask"``.
    backend : {"loky", "threading", "dask"}
        joblib backend.  ``"dask"`` runs on a dask.distributed cluster: pass ``client`` or create a
        ``dask.distributed.Client(address)`` before the call (see docs/sweeps.md).
    progress : bool, optional
        tqdm progress bar on stderr; ``None`` (default) shows it only when stderr is a terminal.
    output : path, optional
        HDF5 file written point by point.  If it exists and holds the same sweep (same study,
        same parameter table), only the missing points run (resume); a different sweep in it
        raises :class:`~capelastic.CheckpointError`.
    errors : {"raise", "record"}
        What a point whose study raises does: abort the sweep (the points done so far stay in
        ``output``), or record ``"ExceptionType: message"`` for it and go on (e.g.
        ``NoSolutionError`` below the critical point).
    client : dask.distributed.Client, optional
        Cluster for ``backend="dask"`` (default: the current client).

    Returns
    -------
    SweepResult

    Raises
    ------
    ValueError
        Empty grid, a parameter the study does not accept, a missing required parameter, an
        unknown backend or ``errors`` value, a function that cannot be shipped to workers.
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend={backend!r} is not one of {list(BACKENDS)}")
    if errors not in ("raise", "record"):
        raise ValueError(f"errors={errors!r} is not one of ['raise', 'record']")
    if not callable(func):
        raise ValueError(f"func={func!r} is not callable")
    qual = getattr(func, "__qualname__", "")
    if backend != "threading" and ("<locals>" in qual or "<lambda>" in qual):
        raise ValueError(f"func={qual!r} must be a top-level function (picklable) for backend {backend!r}")
    if client is not None and backend != "dask":
        raise ValueError(f"client= is only used with backend='dask', got backend={backend!r}")
    names, points = make_grid(grid)
    _check_signature(func, names)
    _check_grid(func, names, points)
    if n_jobs is None:
        n_jobs = -1 if backend == "dask" else 1
    if not isinstance(n_jobs, numbers.Integral) or n_jobs == 0:
        raise ValueError(f"n_jobs={n_jobs!r} must be a nonzero integer (-1: all cores)")
    fname = _func_name(func)
    n = len(points)

    f = None
    if output is not None:
        output = Path(output).absolute()
        if output.exists():
            f = open_result(output, KIND, mode="a")
            try:
                old_names, old_points = _read_table(f, output)
                if str(f.attrs["function"]) != fname or old_names != names or old_points != points:
                    raise CheckpointError(
                        f"{output}: holds a different sweep (study {f.attrs['function']}, {len(old_points)} points "
                        f"over {list(old_names)}) than requested (study {fname}, {n} points over {list(names)}); "
                        "choose another output file or delete this one"
                    )
                # Groups of points killed mid-write lack the 'complete' flag: drop them, rerun them.
                for key in [k for k, g in f["points"].items() if not g.attrs.get("complete", False)]:
                    del f["points"][key]
                prior = _read_file(f, output)
            except BaseException:
                f.close()
                raise
        else:
            output.parent.mkdir(parents=True, exist_ok=True)
            f = h5py.File(output, "w", userblock_size=USERBLOCK)
            _init_file(f, fname, names, points)
            f.flush()
            prior = None
    else:
        prior = None

    results = list(prior.results) if prior else [None] * n
    errs = list(prior.errors) if prior else [None] * n
    seconds = prior.seconds.copy() if prior else np.full(n, np.nan)
    todo = [i for i in range(n) if results[i] is None and errs[i] is None]

    try:
        if todo:
            for i, res, err, sec in _execute(func, points, todo, n_jobs, backend, errors == "record",
                                             _want_progress(progress), client):
                results[i], errs[i], seconds[i] = res, err, sec
                if f is not None:
                    _write_point(f, i, res, err, sec)
                    f.flush()  # a kill now loses only the points still in flight
    finally:
        if f is not None:
            f.close()
            try:  # a growing file: a kill before this leaves a stale seal (a probe on the next read)
                seal(output, final=False)
            except OSError as exc:  # never mask the error the sweep may be failing with
                warnings.warn(f"{output}: could not seal the file ({exc})", RuntimeWarning, stacklevel=2)
    return SweepResult(function=fname, names=names, points=points, results=results, errors=errs, seconds=seconds)


def _execute(func, points, todo, n_jobs, backend, record, progress, client):
    """Yield ``(index, result, error, seconds)`` as points finish (any order)."""
    from joblib import Parallel, delayed, parallel_config

    tasks = (delayed(_run_point)(func, i, points[i], record) for i in todo)
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(todo), desc="sweep", unit="point", file=sys.stderr)
    try:
        if backend == "dask":
            try:
                import distributed
            except ImportError:
                raise ValueError("backend='dask' needs dask.distributed (pip install 'capelastic[dist]')") from None
            if client is None:
                try:
                    client = distributed.get_client()
                except ValueError:
                    raise ValueError(
                        "backend='dask' needs a running dask.distributed Client: create one with "
                        "dask.distributed.Client(address) (or Client(LocalCluster(...))) before calling sweep, "
                        "or pass client="
                    ) from None
            cfg = parallel_config(backend="dask", client=client)
        else:
            cfg = parallel_config(backend=backend)
        with cfg:
            gen = Parallel(n_jobs=n_jobs, return_as="generator_unordered")(tasks)
            for item in gen:
                if bar is not None:
                    bar.update(1)
                yield item
    finally:
        if bar is not None:
            bar.close()


# --------------------------------------------------------------------------- built-in studies
# A study takes the material as a spec (a registered name or "package.module:Class") plus the law's
# parameters by name (any attrs field of any law): one material registry serves every study, and a
# parameter the law does not have is an error (checked before anything runs, see _check_grid).

def _material(material: str, **params):
    from ..materials import load_material

    return load_material(material, **{k: v for k, v in params.items() if v is not None})


def study_coexistence(alpha, material: str = "neo-hookean", **params) -> dict:
    r"""COAS pair of uniform cylinders at one elastocapillary number (``eq_P``, ``eq_T``).

    Returns ``h1`` (thread), ``h2`` (cylinder), ``pbar`` and ``Tbar`` of
    ``SlenderModel(material, alpha).coexistence()``.  Below the critical point
    (:math:`\alpha_c = \sqrt{32}` for neo-Hookean) it raises NoSolutionError (use
    ``sweep(..., errors="record")`` to keep going).
    """
    from ..models import SlenderModel

    r = SlenderModel(_material(material, **params), alpha).coexistence()
    return {"h1": float(r.h1), "h2": float(r.h2), "pbar": float(r.pbar), "Tbar": float(r.Tbar)}


def study_critical_point(material: str = "neo-hookean", **params) -> dict:
    r"""Critical point of coexistence :math:`\alpha_c = \min_h \alpha_s(h)` and its radius ``h_c``."""
    from ..solvers.slender.coexistence import critical_point

    cp = critical_point(_material(material, **params))
    return {"alpha_c": float(cp.alpha_c), "h_c": float(cp.h_c), "pbar": float(cp.pbar), "Tbar": float(cp.Tbar)}


def study_fastest_mode(alpha, Oh, material: str = "neo-hookean", prestretch=1.0, **params) -> dict:
    r"""Fastest-growing mode of the uniform (pre-stretched) thread (``eq:star`` generalised).

    Returns ``q`` (:math:`q^*`), ``omega`` (:math:`\omega^*`), ``q_m`` (cut-off) and
    ``wavelength`` (:math:`2\pi/q^*`) of ``SlenderModel(material, alpha, prestretch).fastest_mode(Oh)``;
    for neo-Hookean without stretch :math:`q^* = (1 - 6/\alpha)^{1/2}/(2 + 3\sqrt2\,\mathrm{Oh})^{1/2}`.
    A stable thread (:math:`\alpha \le \alpha_s(h_b)`) raises NoSolutionError.
    """
    from ..models import SlenderModel

    fm = SlenderModel(_material(material, **params), alpha, prestretch=prestretch).fastest_mode(Oh)
    return {"q": float(fm.q), "omega": float(fm.omega), "q_m": float(fm.q_m), "wavelength": float(fm.wavelength)}


def study_selected_state(alpha, Oh, material: str = "neo-hookean", prestretch=1.0, **params) -> dict:
    r"""The dynamically selected state (period :math:`2\pi/q^*`, the cylinder's volume): string and
    bead radii, wavelength, sphericity, pbar and Tbar."""
    from ..models import SlenderModel

    s = SlenderModel(_material(material, **params), alpha=alpha, prestretch=prestretch).selected_state(Oh)
    return {"h_min": s.h_min, "h_max": s.h_max, "wavelength": s.wavelength, "sphericity": s.sphericity,
            "pbar": s.pbar, "Tbar": s.Tbar}


#: Studies available to ``capelastic sweep <study>``.
STUDIES: dict[str, Callable[..., dict]] = {
    "coexistence": study_coexistence,
    "critical-point": study_critical_point,
    "fastest-mode": study_fastest_mode,
    "selected-state": study_selected_state,
}


def _check_grid(func, names, points) -> None:
    """A study taking ``material`` and ``**params``: every extra grid name must be a parameter of
    every law named in the grid (a clear error before anything runs)."""
    try:
        sig = inspect.signature(func)
    except (TypeError, ValueError):
        return
    params = sig.parameters
    if "material" not in params or not any(p.kind is p.VAR_KEYWORD for p in params.values()):
        return
    from ..materials import material_class

    fixed = {n for n, p in params.items() if p.kind is not p.VAR_KEYWORD}
    extra = [n for n in names if n not in fixed]
    specs = {p.get("material", params["material"].default) for p in points}
    for spec in specs:
        cls = material_class(spec)
        fields = [f.name for f in attrs.fields(cls)]
        bad = sorted(set(extra) - set(fields))
        if bad:
            raise ValueError(f"parameter(s) {bad} do not apply to material={spec!r} (its parameters: {fields}); "
                             f"study {_func_name(func)} takes {sorted(fixed)} and the law's parameters")

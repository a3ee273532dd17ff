"""Sweep results: the parameter table and one result per point, written point by point (a killed
sweep keeps every completed point; :func:`capelastic.studies.sweeps.sweep` resumes it)."""

from __future__ import annotations

import json

import attrs
import h5py
import numpy as np

from ..errors import CheckpointError
from ._hdf5 import write_dataset, write_header
from .base import Result

#: Result kind written into the HDF5 header.
KIND = "sweep"


@attrs.define(eq=False, kw_only=True)
class SweepResult(Result):
    """Outcome of :func:`capelastic.studies.sweeps.sweep`: the parameter table and one result per
    point.

    Attributes
    ----------
    function : str
        Qualified name of the study (``module.qualname``).
    names : tuple of str
        Parameter names (columns of the table).
    points : list of dict
        Parameter values of every point, in grid order.
    results : list of (dict of str -> numpy array) or None
        Results per point; ``None`` where the point is not done or failed.
    errors : list of str or None
        ``"ExceptionType: message"`` for points that failed with ``errors="record"``.
    seconds : numpy.ndarray
        Wall time of each point (NaN where not run).
    """

    function: str
    names: tuple
    points: list
    results: list
    errors: list
    seconds: np.ndarray

    def __len__(self):
        return len(self.points)

    @property
    def done(self) -> np.ndarray:
        """Boolean mask of the points that ran (successfully or with a recorded error)."""
        return np.array([r is not None or e is not None for r, e in zip(self.results, self.errors)], dtype=bool)

    @property
    def complete(self) -> bool:
        return bool(self.done.all())

    @property
    def failed(self) -> np.ndarray:
        return np.array([e is not None for e in self.errors], dtype=bool)

    def parameter(self, name: str) -> np.ndarray:
        """Column of parameter values (float array, or object array of strings)."""
        if name not in self.names:
            raise KeyError(f"no parameter {name!r}; parameters: {list(self.names)}")
        vals = [p[name] for p in self.points]
        return np.array(vals, dtype=object) if isinstance(vals[0], str) else np.array(vals, dtype=np.float64)

    @property
    def keys(self) -> list[str]:
        """Names of the results (union over the points that succeeded)."""
        seen: dict[str, None] = {}
        for r in self.results:
            for k in r or ():
                seen.setdefault(k, None)
        return list(seen)

    def column(self, key: str) -> np.ndarray:
        """Result ``key`` stacked over the points, shape ``(n_points, *shape)``, NaN where missing
        (not done, failed); raises ValueError if the shapes differ between points."""
        vals = [None if r is None else r.get(key) for r in self.results]
        present = [v for v in vals if v is not None]
        if not present:
            raise KeyError(f"no point has a result {key!r}; results: {self.keys}")
        shape = present[0].shape
        if any(v.shape != shape for v in present):
            raise ValueError(f"result {key!r} has different shapes between points; use .results instead")
        dtype = np.result_type(*present, np.float64)
        out = np.full((len(vals), *shape), np.nan, dtype=dtype)
        for i, v in enumerate(vals):
            if v is not None:
                out[i] = v
        return out

    def table(self) -> dict[str, np.ndarray]:
        """Parameter columns plus every scalar result column (e.g. for ``pandas.DataFrame``)."""
        t = {n: self.parameter(n) for n in self.names}
        for k in self.keys:
            try:
                c = self.column(k)
            except ValueError:
                continue
            if c.ndim == 1:
                t[k] = c
        return t

    KIND = KIND
    DIGESTED = False  # written point by point; each point carries its own SHA-256

    # ---------------------------------------------------------------- HDF5 (the point-by-point layout)
    def _write(self, f) -> None:
        _init_file(f, self.function, self.names, self.points)
        for i in range(len(self)):
            if self.results[i] is not None or self.errors[i] is not None:
                _write_point(f, i, self.results[i], self.errors[i], float(self.seconds[i]))

    @classmethod
    def _read(cls, f, path) -> "SweepResult":
        """Read a sweep file (complete or partial); raises CheckpointError for foreign files."""
        return _read_file(f, path)


# --------------------------------------------------------------------------- file layout
def _init_file(f: h5py.File, function: str, names, points):
    write_header(f, KIND, params={"function": function, "parameter_names": json.dumps(list(names)),
                                  "n_points": len(points)})
    g = f.create_group("parameters")
    for n in names:
        vals = [p[n] for p in points]
        if isinstance(vals[0], str):
            g.create_dataset(n, data=np.array(vals, dtype=object), dtype=h5py.string_dtype("utf-8"))
        elif all(isinstance(v, int) for v in vals):
            g.create_dataset(n, data=np.array(vals, dtype=np.int64))
        else:
            g.create_dataset(n, data=np.array(vals, dtype=np.float64))
    f.create_group("points")


def _write_point(f: h5py.File, index: int, res, err, seconds: float):
    name = f"{index:07d}"
    pts = f["points"]
    if name in pts:
        del pts[name]
    g = pts.create_group(name)
    for k, v in (res or {}).items():
        write_dataset(g, k, v, unit="see study", description="")
    if err is not None:
        g.attrs["error"] = err
    g.attrs["seconds"] = seconds
    g.attrs["sha256"] = _point_digest(res, err)
    # Written last: a group without it (process killed mid-write) is discarded on resume.
    g.attrs["complete"] = True


def _point_digest(res, err) -> str:
    """SHA-256 of a point's results (names, dtypes, shapes, bytes) and error message."""
    import hashlib

    h = hashlib.sha256()
    for k in sorted(res or {}):
        a = np.ascontiguousarray(np.asarray(res[k]))
        h.update(k.encode() + a.dtype.str.encode() + str(a.shape).encode() + a.tobytes())
    h.update(("" if err is None else err).encode())
    return h.hexdigest()


def _read_table(f, path):
    try:
        names = tuple(json.loads(f.attrs["parameter_names"]))
        n = int(f.attrs["n_points"])
        cols = {}
        for nm in names:
            ds = f["parameters"][nm]
            if h5py.check_string_dtype(ds.dtype) is not None:
                cols[nm] = [s.decode() if isinstance(s, bytes) else str(s) for s in ds[()]]
            elif ds.dtype.kind == "i":
                cols[nm] = [int(v) for v in ds[()]]
            else:
                cols[nm] = [float(v) for v in ds[()]]
    except (KeyError, ValueError, TypeError) as exc:
        raise CheckpointError(f"{path}: corrupt sweep file ({exc})") from None
    points = [{nm: cols[nm][i] for nm in names} for i in range(n)]
    return names, points


def _read_file(f, path) -> SweepResult:
    names, points = _read_table(f, path)
    n = len(points)
    results: list = [None] * n
    errors: list = [None] * n
    seconds = np.full(n, np.nan)
    for key, g in f["points"].items():
        if not g.attrs.get("complete", False):
            continue
        i = int(key)
        if not 0 <= i < n:
            raise CheckpointError(f"{path}: point {key} outside the table of {n} points")
        errors[i] = str(g.attrs["error"]) if "error" in g.attrs else None
        try:
            res = None if errors[i] is not None else {k: np.asarray(ds[()]) for k, ds in g.items()}
        except OSError as exc:
            raise CheckpointError(f"{path}: point {key} is unreadable ({exc})") from None
        sha = g.attrs.get("sha256")
        sha = sha.decode() if isinstance(sha, bytes) else sha
        if sha != _point_digest(res, errors[i]):
            raise CheckpointError(f"{path}: point {key} fails its SHA-256 check (corrupt or edited); delete the group "
                                  f"points/{key} to recompute it")
        results[i] = res
        seconds[i] = float(g.attrs.get("seconds", np.nan))
    return SweepResult(function=str(f.attrs["function"]), names=names, points=points, results=results,
                       errors=errors, seconds=seconds)


# --------------------------------------------------------------------------- sweep

r"""Evolution files: snapshots, per-step diagnostics and restartable checkpoints (any model).

Layout (dedalus-like, one file per run):

* attributes: provenance, kind, material, the run's parameters and settings;
* grid datasets (e.g. ``z_cells``, ``z_faces``) with units;
* ``snapshots/``: ``t`` (a dimension scale) and one dataset per field, growing along time;
* ``diagnostics/``: ``t`` and one column per diagnostic (volume, energies, dissipation, ...),
  growing along time, with units and descriptions;
* ``checkpoint/``: the complete integrator state (arrays and numbers), written beside the previous
  one and swapped in only when complete, so that a process killed at any moment leaves one
  complete checkpoint; with the SHA-256 of its arrays.

Resuming (:func:`read_checkpoint`) checks that the file holds a complete checkpoint of the same
kind, parameters and material, the shapes, finiteness and hashes of every array, and that time
increases; output written after the checkpoint (a kill between appending output and swapping the
checkpoint) is dropped, so a resumed run continues bit for bit.
"""

from __future__ import annotations

import hashlib
import os
import warnings

import numpy as np

from ..errors import CheckpointError
from ._hdf5 import USERBLOCK, mark_growing, open_result, read_material, seal, write_dataset, write_header


def _sha(a: np.ndarray) -> str:
    a = np.ascontiguousarray(a)
    return hashlib.sha256(a.dtype.str.encode() + str(a.shape).encode() + a.tobytes()).hexdigest()


class EvolutionFile:
    """Writer of one evolution file (see the module docstring).

    Parameters
    ----------
    f : h5py.File
        Open for writing.
    kind : str
        Result kind (e.g. ``"slender-evolution"``).
    snapshot_fields : dict
        name -> (shape of one snapshot, unit, description).
    diagnostics : dict
        name -> (unit, description), in column order, ``t`` first.
    """

    #: attributes that describe a run's end (written when a call of the driver returns or its
    #: step fails); a reopened file drops them, so that a resumed run killed midway reads as
    #: interrupted, not as the previous call's end with the new rows after it
    END_ATTRS = ("status", "stats", "error_estimate", "remaps")

    def __init__(self, f, kind, snapshot_fields: dict, diagnostics: dict):
        self.f = f
        self.path = os.path.abspath(f.filename)
        self.kind = kind
        self.snapshot_fields = dict(snapshot_fields)
        self.diag_names = tuple(diagnostics)

    @classmethod
    def create(cls, path, kind, *, material, params: dict, grids: dict, snapshot_fields: dict, diagnostics: dict):
        import h5py

        f = h5py.File(path, "w", userblock_size=USERBLOCK)
        write_header(f, kind, material=material, params=params)
        for name, (data, unit, desc) in grids.items():
            write_dataset(f, name, data, unit, desc)
        g = f.create_group("snapshots")
        t = write_dataset(g, "t", np.zeros(0), "sqrt(rho h0^3/gamma)", "snapshot times", maxshape=(None,), chunks=(64,),
                          fletcher32=True)
        t.make_scale("t")
        for name, (shape, unit, desc) in snapshot_fields.items():
            ds = write_dataset(g, name, np.zeros((0, *shape)), unit, desc, maxshape=(None, *shape),
                               chunks=(max(1, min(8, 2 ** 20 // max(1, int(np.prod(shape)) * 8))), *shape),
                               fletcher32=True)
            ds.dims[0].attach_scale(t)
        d = f.create_group("diagnostics")
        names = list(diagnostics)
        tt = write_dataset(d, names[0], np.zeros(0), *diagnostics[names[0]], maxshape=(None,), chunks=(1024,),
                           fletcher32=True)
        tt.make_scale("t")
        for name in names[1:]:
            ds = write_dataset(d, name, np.zeros(0), *diagnostics[name], maxshape=(None,), chunks=(1024,),
                               fletcher32=True)
            ds.dims[0].attach_scale(tt)
        return cls(f, kind, snapshot_fields, diagnostics)

    @classmethod
    def reopen(cls, path, kind, snapshot_fields: dict, diagnostics: dict, n_diag: int, n_snap: int):
        """Open an existing file for appending, truncated to ``n_diag`` rows and ``n_snap`` snapshots."""
        import h5py

        mark_growing(path)  # a kill while appending leaves a stale seal, never a broken one
        f = h5py.File(path, "a")
        for name in cls.END_ATTRS:
            if name in f.attrs:
                del f.attrs[name]
        self = cls(f, kind, snapshot_fields, diagnostics)
        for name in self.diag_names:
            f["diagnostics"][name].resize((n_diag,))
        for name in ("t", *self.snapshot_fields):
            ds = f["snapshots"][name]
            ds.resize((n_snap,) + ds.shape[1:])
        return self

    def append(self, diag_rows, snaps) -> None:
        """Append diagnostic rows (list of 2-D arrays, columns in ``diagnostics`` order) and snapshots
        (list of (t, {field: array}))."""
        d = self.f["diagnostics"]
        if len(diag_rows):
            arr = np.concatenate(diag_rows, axis=0)
            n0 = d[self.diag_names[0]].shape[0]
            for i, name in enumerate(self.diag_names):
                ds = d[name]
                ds.resize((n0 + arr.shape[0],))
                ds[n0:] = arr[:, i]
        if snaps:
            g = self.f["snapshots"]
            n0 = g["t"].shape[0]
            k = len(snaps)
            for name in ("t", *self.snapshot_fields):
                ds = g[name]
                ds.resize((n0 + k,) + ds.shape[1:])
            g["t"][n0:] = [s[0] for s in snaps]
            for name in self.snapshot_fields:
                g[name][n0:] = np.array([s[1][name] for s in snaps])

    def write_checkpoint(self, arrays: dict, extra: dict) -> None:
        """Write the integrator state beside the old checkpoint and swap names when complete."""
        f = self.f
        if "checkpoint_new" in f:
            del f["checkpoint_new"]
        c = f.create_group("checkpoint_new")
        for name, (a, unit, desc) in arrays.items():
            ds = write_dataset(c, name, a, unit, desc)
            ds.attrs["sha256"] = _sha(np.asarray(a))
        for k, v in extra.items():
            c.attrs[k] = v
        c.attrs["complete"] = True
        f.flush()
        if "checkpoint" in f:
            del f["checkpoint"]
        f.move("checkpoint_new", "checkpoint")
        f.flush()

    def close(self) -> None:
        """Close the file and seal it (a growing file: a run killed before this leaves the seal
        stale, which costs the next reader a probe, never the run).  A seal that cannot be written
        is a warning: it must not mask the error a failing run is closing its file for."""
        if not self.f.id.valid:  # closed already (a failed run's epilogue closes it first)
            return
        path = self.path
        self.f.close()
        try:
            seal(path, final=False)
        except OSError as exc:
            warnings.warn(f"{path}: could not seal the file ({exc}); its next reader probes it", RuntimeWarning,
                          stacklevel=2)


def read_checkpoint(path, kind, *, want: dict, material, shapes: dict, snapshot_fields) -> dict:
    """Read and validate the checkpoint of an evolution file.

    Parameters
    ----------
    want : dict
        Parameters that must match the run being resumed (name -> value).
    material : Material
        Must match the recorded material.
    shapes : dict
        name -> (shape, dtype) of every checkpoint array.

    Returns
    -------
    dict
        ``arrays`` (name -> array), ``extra`` (attributes), ``diag`` (2-D, rows up to the
        checkpoint time), ``snaps`` (t, {field: array}) up to it.
    """
    f = open_result(path, kind)
    try:
        name = "checkpoint"
        if name not in f and "checkpoint_new" in f:
            name = "checkpoint_new"  # killed between deleting the old and renaming the new one
        if name not in f or not f[name].attrs.get("complete", False):
            raise CheckpointError(f"{path}: holds no complete checkpoint")
        for k, v in want.items():
            got = f.attrs.get(k)
            got = got.decode() if isinstance(got, bytes) else got
            if isinstance(v, float):
                ok = got is not None and float(got) == v
            else:
                ok = str(got) == str(v)
            if not ok:
                raise CheckpointError(f"{path}: checkpoint has {k}={got!r}, this run has {k}={v!r}")
        try:
            mat = read_material(f)
        except Exception as exc:  # unknown type, malformed parameters
            raise CheckpointError(f"{path}: unreadable material record ({exc})") from None
        if mat.to_dict() != material.to_dict():
            raise CheckpointError(f"{path}: checkpoint material {mat!r} differs from {material!r}")
        c = f[name]
        arrays = {}
        for k, (shape, dtype) in shapes.items():
            if k not in c:
                raise CheckpointError(f"{path}: corrupt checkpoint (missing {k!r})")
            a = np.array(c[k], dtype=dtype)
            if a.shape != tuple(shape):
                raise CheckpointError(f"{path}: checkpoint array {k} has shape {a.shape}, expected {tuple(shape)}")
            if a.dtype.kind == "f" and not np.all(np.isfinite(a)):
                raise CheckpointError(f"{path}: checkpoint array {k} holds non-finite values")
            sha = c[k].attrs.get("sha256")
            if sha is None or (sha.decode() if isinstance(sha, bytes) else sha) != _sha(a):
                raise CheckpointError(f"{path}: checkpoint array {k} fails its SHA-256 check (corrupt or edited)")
            arrays[k] = a
        extra = dict(c.attrs)
        d = f["diagnostics"]
        names = list(d)
        tcol = np.array(d["t"])
        diag = {k: np.array(d[k]) for k in names}
        g = f["snapshots"]
        st = np.array(g["t"])
        fields = {k: np.array(g[k]) for k in snapshot_fields}
    except KeyError as exc:
        raise CheckpointError(f"{path}: corrupt checkpoint file (missing {exc})") from None
    except OSError as exc:  # fletcher32 checksum failures surface here
        raise CheckpointError(f"{path}: unreadable data ({exc})") from None
    finally:
        f.close()
    t_ck = float(arrays["tinfo"][0]) if "tinfo" in arrays else float("inf")
    if np.any(np.diff(tcol) < 0) or np.any(np.diff(st) < 0):
        raise CheckpointError(f"{path}: recorded times are not increasing")
    nd = int(np.searchsorted(tcol, t_ck, side="right"))
    ns = int(np.searchsorted(st, t_ck, side="right"))
    return {"arrays": arrays, "extra": extra, "diag": {k: v[:nd] for k, v in diag.items()},
            "snaps": [(float(st[i]), {k: fields[k][i] for k in snapshot_fields}) for i in range(ns)]}


def read_run_records(f, path, *, params, diagnostics, snapshots, grids, attrs=()) -> dict:
    """The records every evolution file holds, read and checked the same way for every model.

    Returns ``material``, ``params`` (the names in ``params``, strings decoded, plus the material's
    dict), ``diag`` and ``snaps`` (name -> array), ``grids`` (name -> array), ``status``,
    ``stats`` and the JSON ``attrs`` asked for.  A missing record or unreadable data is a
    CheckpointError; so are diagnostics of unequal lengths, no snapshot, and times that do not
    increase (shapes specific to a model are the caller's check)."""
    import json

    try:
        mat = read_material(f)
        par = {k: (f.attrs[k].item() if hasattr(f.attrs[k], "item") else f.attrs[k]) for k in params}
        par = {k: (v.decode() if isinstance(v, bytes) else (str(v) if isinstance(v, np.str_) else v))
               for k, v in par.items()}
        par["material"] = mat.to_dict()
        diag = {k: np.array(f["diagnostics"][k]) for k in diagnostics}
        snaps = {k: np.array(f["snapshots"][k]) for k in ("t", *snapshots)}
        grid = {k: np.array(f[k]) for k in grids}
        status = f.attrs.get("status")
        stats = json.loads(f.attrs["stats"]) if "stats" in f.attrs else {}
        extra = {k: json.loads(f.attrs[k]) if k in f.attrs else None for k in attrs}
    except KeyError as exc:
        raise CheckpointError(f"{path}: corrupt evolution file (missing {exc})") from None
    except OSError as exc:
        raise CheckpointError(f"{path}: unreadable evolution data ({exc})") from None
    n = len(diag[diagnostics[0]])
    if len(snaps["t"]) == 0:
        raise CheckpointError(f"{path}: evolution file holds no snapshot")
    if any(len(v) != n for v in diag.values()) or any(len(v) != len(snaps["t"]) for v in snaps.values()):
        raise CheckpointError(f"{path}: evolution arrays have inconsistent shapes")
    if np.any(np.diff(diag[diagnostics[0]]) < 0) or np.any(np.diff(snaps["t"]) < 0):
        raise CheckpointError(f"{path}: recorded times are not increasing")
    return {"material": mat, "params": par, "diag": diag, "snaps": snaps, "grids": grid,
            "status": None if status is None else str(status), "stats": stats, "attrs": extra}

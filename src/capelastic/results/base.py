r"""The Result family: every solver result is an attrs class with parameters, provenance and a
generic, validated HDF5 round trip.

A result class declares its fields with attrs and a ``KIND`` (the ``kind`` attribute of its files).
:class:`Result` then provides

* ``parameters`` -- the model parameters it was computed at (alpha, material and energy parameters,
  model-specific ones), ``material`` and ``provenance`` (package and library versions, creation time);
* :meth:`Result.to_dict` (JSON-friendly summary), :meth:`Result.to_hdf5` and
  :meth:`Result.from_hdf5`, written once here: numbers and strings become attributes, arrays
  datasets (with units where the class declares them), dicts JSON attributes, the material a record
  rebuilt through the material registry, nested results subgroups.  Files never contain pickles.
* :func:`read_result` -- any result file, by its ``kind``, in a fresh process.

Files are written to a temporary file in the same directory and renamed into place, so a result
file is either complete or absent; an existing file is replaced only with ``overwrite=True``.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import ClassVar

import attrs
import numpy as np

from ..errors import CheckpointError
from ._hdf5 import (DIGEST_ATTR, FORMAT, READ_ERRORS, USERBLOCK, content_digest, open_result, provenance as _provenance,
                    seal,
                    read_material, verify_digest, write_header)

_KINDS: dict[str, type] = {}
#: Root attributes written by the header: fields of these names are not flattened onto the root.
_RESERVED = {"kind", "format", "format_version", "material", "material_parameters", "units", "created",
             "parameters", "result_class"}


def _now_provenance() -> dict:
    return _provenance()


_PROV_STATIC: dict = {}


def cached_provenance() -> dict:
    """Provenance with the library versions looked up once per process (cheap: for results that
    are created many times inside searches); the creation time is current."""
    import datetime as _dt

    import time as _time

    if not _PROV_STATIC:
        _PROV_STATIC.update(_provenance())
    sec = int(_time.time())
    if _PROV_STATIC.get("_sec") != sec:  # the ISO string changes once a second: format it then
        _PROV_STATIC["_sec"] = sec
        _PROV_STATIC["_iso"] = _dt.datetime.fromtimestamp(sec, _dt.timezone.utc).isoformat(timespec="seconds")
    out = {k: v for k, v in _PROV_STATIC.items() if not k.startswith("_")}
    out["created"] = _PROV_STATIC["_iso"]
    return out


@attrs.define(eq=False, kw_only=True)
class Result:
    """Base class of every solver result (see the module docstring)."""

    KIND: ClassVar[str] = "result"
    #: Whether files of this kind are whole-file results (written once by :meth:`to_hdf5`, carrying a
    #: content digest that readers verify).  False for files appended as a run goes (evolution runs,
    #: sweeps): those protect their records with per-record SHA-256 digests of their own.
    DIGESTED: ClassVar[bool] = True
    #: Units of fields (field name -> unit string), written beside the values.
    UNITS: ClassVar[dict] = {}
    #: Fields that are recomputable views and are not written (e.g. a cached object).
    TRANSIENT: ClassVar[tuple] = ()

    parameters: dict = attrs.field(factory=dict)
    material: object = None
    provenance: dict = attrs.field(factory=lambda: cached_provenance(), repr=False)

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        kind = cls.__dict__.get("KIND")
        if kind:
            _KINDS[kind] = cls

    # ------------------------------------------------------------------ summaries
    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        """The class's own fields (without parameters, material, provenance)."""
        base = {f.name for f in attrs.fields(Result)}
        return tuple(f.name for f in attrs.fields(cls) if f.name not in base)

    def to_dict(self) -> dict:
        """JSON-friendly summary: scalar fields, parameters and the material record."""
        out = {}
        for name in self.field_names():
            v = getattr(self, name)
            if isinstance(v, (bool, int, float, str)) or v is None:
                out[name] = v
            elif isinstance(v, complex):
                out[name] = [v.real, v.imag]
            elif isinstance(v, tuple) and all(isinstance(x, (int, float)) for x in v):
                out[name] = list(v)
        if self.parameters:
            out["parameters"] = dict(self.parameters)
        if self.material is not None:
            out["material"] = self.material.to_dict()
        return out

    # ------------------------------------------------------------------ HDF5
    def to_hdf5(self, path, *, overwrite: bool = False) -> Path:
        """Write the result (atomically: a temporary file renamed into place), with a SHA-256
        digest of its whole content that every reader verifies.

        Raises FileExistsError if ``path`` exists and ``overwrite`` is False (the default: an
        existing file is never replaced silently).
        """
        import h5py

        path = Path(path)
        if path.exists() and not overwrite:
            raise FileExistsError(f"{path} exists; pass overwrite=True to replace it")
        directory = path.parent if str(path.parent) else Path(".")
        if not directory.is_dir():
            raise FileNotFoundError(f"cannot write {path}: directory {directory} does not exist")
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
        os.close(fd)
        try:
            with h5py.File(tmp, "w", userblock_size=USERBLOCK) as f:
                self._write(f)
                if self.DIGESTED:
                    f.flush()
                    f.attrs[DIGEST_ATTR] = content_digest(f)
            seal(tmp, final=True)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        return path

    def _write_common(self, g) -> None:
        # parameters and scalar fields also as plain root attributes: a file reads without capelastic
        flat = {k: v for k, v in self.parameters.items() if isinstance(v, (int, float, str))}
        for name in self.field_names():
            v = getattr(self, name, None)
            if isinstance(v, (int, float, str)) and not isinstance(v, bool) and name not in _RESERVED:
                flat[name] = v
        write_header(g, self.KIND, material=self.material, params=flat)
        for k, v in self.provenance.items():
            g.attrs[f"computed_{k}"] = v
        g.attrs["parameters"] = json.dumps(self.parameters)
        g.attrs["result_class"] = f"{type(self).__module__}:{type(self).__qualname__}"

    def _write(self, g) -> None:
        self._write_common(g)
        fields = g.create_group("fields")
        for name in self.field_names():
            if name in self.TRANSIENT:
                continue
            _write_value(fields, name, getattr(self, name), self.UNITS.get(name))
        self._write_extra(g)

    def _write_extra(self, g) -> None:
        """Hook for subclasses with data beyond their fields."""

    @classmethod
    def from_hdf5(cls, path) -> "Result":
        """Read a file written by :meth:`to_hdf5` (of this class or, on the base, of any kind)."""
        kinds = tuple(k for k, c in _KINDS.items() if issubclass(c, cls))
        with open_result(path, kinds) as f:
            return _read_verified(f, path)

    @classmethod
    def _read(cls, g, path) -> "Result":
        try:
            material = read_material(g) if "material" in g.attrs else None
            params = json.loads(g.attrs.get("parameters", "{}"))
            prov = {k[len("computed_"):]: _plain(v) for k, v in g.attrs.items() if k.startswith("computed_")}
            fields = g["fields"]
            kw = {}
            for a in attrs.fields(cls):
                if a.name in ("parameters", "material", "provenance") or a.name in cls.TRANSIENT:
                    continue
                if a.name in fields.attrs or a.name in fields:
                    kw[a.name] = _read_value(fields, a.name)
            extra = cls._read_extra(g, kw, material, params)
            _check_required_numbers(cls, kw, path)
            obj = cls(**kw, **extra, parameters=params, material=material, provenance=prov)
        except READ_ERRORS + (json.JSONDecodeError,) as exc:
            raise CheckpointError(f"{path}: corrupt or incompatible {cls.KIND!r} result ({type(exc).__name__}: {exc})") \
                from None
        obj._validate_read(path)
        return obj

    @classmethod
    def _read_extra(cls, g, kw, material, params) -> dict:
        """Hook: extra constructor arguments read from the file."""
        return {}

    def _validate_read(self, path) -> None:
        """Hook: check what was read (shapes, ranges); raise CheckpointError naming what is wrong."""


def _check_required_numbers(cls, kw: dict, path) -> None:
    """Every required float field of a result (no default: a computed number, h1, Tbar, r_max ...)
    must read back as a finite real number; optional ones (NaN when not computed) as a real number."""
    for a in attrs.fields(cls):
        if a.type not in (float, "float") or a.name in cls.TRANSIENT:
            continue
        if a.name not in kw:
            if a.default is attrs.NOTHING:
                raise CheckpointError(f"{path}: field {a.name!r} of the {cls.KIND!r} result is missing")
            continue
        v = kw[a.name]
        ok = isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_))
        if not ok or (a.default is attrs.NOTHING and not math.isfinite(float(v))):
            raise CheckpointError(f"{path}: field {a.name!r} of the {cls.KIND!r} result reads {v!r}; "
                                  "expected a finite number")
        kw[a.name] = float(v)


def _plain(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v


def _write_value(g, name, v, unit=None) -> None:
    from ..materials import Material

    if isinstance(v, Result):
        sub = g.create_group(name)
        sub.attrs["__result__"] = True
        v._write(sub)
        return
    if isinstance(v, np.ndarray):
        ds = g.create_dataset(name, data=v, fletcher32=v.dtype.kind in "fiuc" and v.size > 0, chunks=True
                              if v.dtype.kind in "fiuc" and v.size > 0 else None)
        if unit:
            ds.attrs["units"] = unit
        return
    if isinstance(v, Material):
        g.attrs[name] = json.dumps({"__material__": v.to_dict()})
        return
    if isinstance(v, dict):
        g.attrs[name] = json.dumps({"__dict__": v}, default=float)
        return
    if isinstance(v, (list, tuple)):
        g.attrs[name] = json.dumps({"__tuple__" if isinstance(v, tuple) else "__list__": list(v)}, default=float)
        return
    if v is None:
        g.attrs[name] = json.dumps({"__none__": True})
        return
    g.attrs[name] = v
    if unit:
        g.attrs[f"{name}.units"] = unit


def _read_value(g, name):
    from ..materials import material_from_dict

    if name in g:
        obj = g[name]
        if hasattr(obj, "keys"):  # a group: a nested result
            return _KINDS[obj.attrs["kind"]]._read(obj, f"{obj.file.filename}:{obj.name}")
        return np.array(obj)
    v = _plain(g.attrs[name])
    if isinstance(v, str) and v.startswith("{"):
        try:
            d = json.loads(v)
        except json.JSONDecodeError:
            return v
        if isinstance(d, dict) and len(d) == 1:
            (k, x), = d.items()
            if k == "__material__":
                return material_from_dict(x)
            if k == "__dict__":
                return x
            if k == "__tuple__":
                return tuple(x)
            if k == "__list__":
                return list(x)
            if k == "__none__":
                return None
    return v


def read_result(path) -> Result:
    """Any capelastic result file, by the ``kind`` it records (a fresh process needs nothing else)."""
    from . import _register_all  # noqa: F401  (every result class, so every kind is known)

    with open_result(path, tuple(_KINDS)) as f:
        return _read_verified(f, path)


def _read_verified(f, path) -> Result:
    from ..errors import CapelasticError

    cls = _KINDS[f.attrs["kind"]]
    if cls.DIGESTED:
        verify_digest(f, path)
    try:
        return cls._read(f, path)
    except CapelasticError:
        raise
    except READ_ERRORS as exc:  # a reader of its own (profiles, runs, sweeps) meeting a damaged file
        raise CheckpointError(f"{path}: corrupt or incompatible {cls.KIND!r} result ({type(exc).__name__}: {exc})") \
            from None


def plot_outline(ax, z, h, xlabel: str, ylabel: str, figsize=(7, 2.5), **kw):
    """Draw a thread's outline, h and its mirror image -h; returns (fig, ax) (new axes if None)."""
    import matplotlib.pyplot as plt

    fig, ax = (plt.subplots(figsize=figsize) if ax is None else (ax.figure, ax))
    (line,) = ax.plot(z, h, **kw)
    ax.plot(z, -h, color=line.get_color())
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_aspect("equal", adjustable="datalim")
    return fig, ax


def finite_or_raise(name: str, value, path) -> float:
    """Check a scalar read from a file: finite, or CheckpointError naming the field."""
    v = float(value)
    if not math.isfinite(v):
        raise CheckpointError(f"{path}: field {name} = {value!r} is not finite")
    return v


__all__ = ["Result", "read_result", "FORMAT"]

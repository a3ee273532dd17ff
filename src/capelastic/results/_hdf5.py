"""HDF5 helpers shared by every result: provenance attributes, datasets with units, and a safe
reader.  Files never contain pickles: parameters are plain attributes, materials a type name plus
numeric parameters (rebuilt through the material registry, never eval'ed)."""

from __future__ import annotations

import datetime as _dt
import json
import platform

import h5py
import numpy as np

from ..errors import CheckpointError

FORMAT = "capelastic-result"
FORMAT_VERSION = 1


def provenance() -> dict:
    """Attributes every capelastic file carries: package and library versions, creation time."""
    import numba
    import scipy
    import sympy

    from .. import __version__

    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "capelastic_version": __version__,
        "created": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "sympy": sympy.__version__,
        "numba": numba.__version__,
        "h5py": h5py.__version__,
    }


def write_header(group: h5py.Group, kind: str, *, material=None, params: dict | None = None, units: dict | None = None):
    """Write provenance, result kind, material and parameters as attributes of ``group``."""
    for k, v in provenance().items():
        group.attrs[k] = v
    group.attrs["kind"] = kind
    if material is not None:
        d = material.to_dict()
        group.attrs["material"] = d["type"]
        group.attrs["material_parameters"] = json.dumps({k: v for k, v in d.items() if k != "type"})
    for k, v in (params or {}).items():
        group.attrs[k] = v
    group.attrs["units"] = json.dumps(units or {
        "length": "h0 (unperturbed radius)", "stress": "gamma/h0", "tension": "pi gamma h0",
        "time": "sqrt(rho h0^3/gamma)"})


def write_dataset(group: h5py.Group, name: str, data, unit: str, description: str = "", **kw):
    """Create a dataset with ``units`` and ``description`` attributes."""
    ds = group.create_dataset(name, data=np.asarray(data), **kw)
    ds.attrs["units"] = unit
    if description:
        ds.attrs["description"] = description
    return ds


def open_result(path, kind: str | tuple[str, ...], mode: str = "r") -> h5py.File:
    """Open a capelastic file and check that it holds a result of the expected kind.

    Raises :class:`~capelastic.CheckpointError` for a file that is not HDF5, not capelastic's or
    of another kind.
    """
    kinds = (kind,) if isinstance(kind, str) else tuple(kind)
    try:
        f = h5py.File(path, mode)
    except (OSError, ValueError) as exc:
        raise CheckpointError(f"{path}: not a readable HDF5 file ({exc})") from None
    fmt = f.attrs.get("format")
    if fmt != FORMAT:
        f.close()
        raise CheckpointError(f"{path}: not a capelastic result file (format attribute {fmt!r})")
    k = f.attrs.get("kind")
    if k not in kinds:
        f.close()
        raise CheckpointError(f"{path}: holds a {k!r} result, expected one of {kinds}")
    return f


def read_material(group: h5py.Group):
    """Rebuild the material recorded by :func:`write_header`."""
    from ..materials import material_from_dict

    params = json.loads(group.attrs["material_parameters"])
    return material_from_dict({"type": group.attrs["material"], **params})

"""HDF5 helpers shared by every result: provenance attributes, datasets with units, and a safe
reader.  Files never contain pickles: parameters are plain attributes, materials a type name plus
numeric parameters (rebuilt through the material registry, never eval'ed)."""

from __future__ import annotations

import datetime as _dt
import hashlib
import json
import os
import platform
import re
import subprocess
import sys

import h5py
import numpy as np

from ..errors import CheckpointError

FORMAT = "capelastic-result"
FORMAT_VERSION = 1
#: What h5py raises on damaged files (truncated, a flipped byte in a header, a heap or a name):
#: readers turn these into CheckpointError.
READ_ERRORS = (OSError, RuntimeError, ValueError, KeyError, TypeError, UnicodeDecodeError, IndexError)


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
    of another kind, or whose seal (:func:`check_integrity`) says it is damaged -- before the HDF5
    library parses any of it.
    """
    kinds = (kind,) if isinstance(kind, str) else tuple(kind)
    check_integrity(path)
    if mode != "r":
        try:
            mark_growing(path)
        except OSError as exc:
            raise CheckpointError(f"{path}: cannot be opened for appending ({exc})") from None
    try:
        f = h5py.File(path, mode)
    except (OSError, ValueError, RuntimeError) as exc:
        raise CheckpointError(f"{path}: not a readable HDF5 file ({exc})") from None
    try:
        fmt = f.attrs.get("format")
        k = f.attrs.get("kind")
    except READ_ERRORS as exc:  # a corrupt header or attribute heap
        f.close()
        raise CheckpointError(f"{path}: corrupt HDF5 attributes ({type(exc).__name__}: {exc})") from None
    if fmt != FORMAT:
        f.close()
        raise CheckpointError(f"{path}: not a capelastic result file (format attribute {fmt!r})")
    if k not in kinds:
        f.close()
        raise CheckpointError(f"{path}: holds a {k!r} result, expected one of {kinds}")
    return f


def read_material(group: h5py.Group):
    """Rebuild the material recorded by :func:`write_header`."""
    from ..materials import material_from_dict

    params = json.loads(group.attrs["material_parameters"])
    return material_from_dict({"type": group.attrs["material"], **params})


#: Root attribute holding the SHA-256 of everything else in a result file (see :func:`content_digest`).
DIGEST_ATTR = "content_sha256"


def _digest_bytes(v) -> bytes:
    if isinstance(v, str):
        return b"s" + v.encode()
    if isinstance(v, bytes):
        return b"b" + v
    a = np.asarray(v)
    if a.dtype.kind in "OSU":  # strings (variable or fixed length): their text
        return b"o" + repr([x.decode() if isinstance(x, bytes) else str(x) for x in a.ravel().tolist()]).encode()
    return f"{a.dtype.str}{a.shape}".encode() + np.ascontiguousarray(a).tobytes()


def content_digest(group: h5py.Group) -> str:
    """SHA-256 of a group's whole content -- every attribute (except the digest itself) and every
    dataset's dtype, shape and bytes, recursively, in sorted name order -- as it reads back from
    the file.  Written last by ``Result.to_hdf5`` and verified before a reader uses any value, so an
    edited value or a flipped byte (which fletcher32 misses once a chunk is rewritten with a fresh
    checksum) is refused rather than returned."""
    import hashlib

    h = hashlib.sha256()

    def name(k) -> bytes:  # a damaged name may come back as bytes
        return k if isinstance(k, bytes) else k.encode("utf-8", "surrogateescape")

    def walk(g):
        for k in sorted(g.attrs, key=name):
            if g is group and k == DIGEST_ATTR:
                continue
            h.update(b"a" + name(k) + b"\0" + _digest_bytes(g.attrs[k]))
        if isinstance(g, h5py.Dataset):
            h.update(b"d" + _digest_bytes(g[()]))
            return
        for k in sorted(g, key=name):
            h.update(b"n" + name(k) + b"\0")
            walk(g[k])

    walk(group)
    return h.hexdigest()


def verify_digest(f: h5py.File, path) -> None:
    """Raise CheckpointError unless the file's content matches the digest it records."""
    try:
        want = f.attrs.get(DIGEST_ATTR)
        got = content_digest(f) if want is not None else None
    except READ_ERRORS as exc:  # a dataset failing its fletcher32 check, a damaged heap or name
        raise CheckpointError(f"{path}: unreadable content ({type(exc).__name__}: {exc})") from None
    if want is None:
        raise CheckpointError(f"{path}: no content digest ({DIGEST_ATTR!r} attribute): not written by "
                              "Result.to_hdf5 of this capelastic version, or the attribute was removed")
    if _plain_str(want) != got:
        raise CheckpointError(f"{path}: content does not match its SHA-256 digest (the file was edited or is "
                              "corrupt); refusing to read it")


def _plain_str(v) -> str:
    return v.decode() if isinstance(v, bytes) else str(v)


# ---------------------------------------------------------------------- the seal
#: Bytes reserved before the HDF5 superblock (an HDF5 "user block", which the library never reads
#: or writes after creating it): the file's seal, the SHA-256 of every byte after it.
USERBLOCK = 512
_SEAL_MAGIC = b"capelastic-seal-v1 "
_SEAL_RE = re.compile(rb"([FL]) sha256=([0-9a-f]{64})\n\0*\Z")
_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
#: Seconds a probe of an unsealed file may take before the file is refused as hanging the reader.
PROBE_TIMEOUT_S = 120.0


def _body_sha256(fh) -> str:
    fh.seek(USERBLOCK)
    h = hashlib.sha256()
    for chunk in iter(lambda: fh.read(1 << 20), b""):
        h.update(chunk)
    return h.hexdigest()


def seal(path, *, final: bool = True) -> bool:
    """Write into the file's user block the SHA-256 of every byte after it (the file closed).

    ``final=True`` for files written once, atomically (:meth:`Result.to_hdf5`): a mismatch later
    means damage and the file is refused.  ``final=False`` for files that grow in place (evolution
    runs, sweeps): a run killed between a write and its next seal leaves a stale seal, so a mismatch
    only costs a probe (:func:`check_integrity`).  Returns False (and writes nothing) for a file
    without a user block (written by capelastic 0.x before the seal)."""
    with open(path, "r+b") as fh:
        if fh.read(len(_HDF5_SIGNATURE)) == _HDF5_SIGNATURE:
            return False
        block = _SEAL_MAGIC + (b"F" if final else b"L") + b" sha256=" + _body_sha256(fh).encode() + b"\n"
        fh.seek(0)
        fh.write(block.ljust(USERBLOCK, b"\0"))
    return True


def seal_state(path) -> str:
    """``"sealed"`` (the bytes match the seal), ``"broken"`` (a final seal that does not match),
    ``"stale"`` (a growing file's seal that does not match), ``"unsealed"`` (an empty user
    block), ``"absent"`` (no user block) or ``"damaged"`` (a user block that is not a seal)."""
    with open(path, "rb") as fh:
        block = fh.read(USERBLOCK)
        if block[: len(_HDF5_SIGNATURE)] == _HDF5_SIGNATURE:
            return "absent"
        if len(block) == USERBLOCK and not any(block):
            return "unsealed"
        m = _SEAL_RE.match(block[len(_SEAL_MAGIC):]) if block.startswith(_SEAL_MAGIC) else None
        if m is None:
            return "damaged"
        if _body_sha256(fh) == m.group(2).decode():
            return "sealed"
        return "broken" if m.group(1) == b"F" else "stale"


def mark_growing(path) -> None:
    """Before a file is opened for appending: turn a final seal into a growing one (same digest),
    so that a process killed while appending leaves a *stale* seal (a probe on the next read), not
    a broken one that would refuse the file forever."""
    with open(path, "r+b") as fh:
        block = fh.read(USERBLOCK)
        if block.startswith(_SEAL_MAGIC) and block[len(_SEAL_MAGIC):len(_SEAL_MAGIC) + 1] == b"F":
            fh.seek(len(_SEAL_MAGIC))
            fh.write(b"L")


#: Exit codes of the probe: read completely (0), a Python exception while reading (2: the reader in
#: this process raises it too, as a CheckpointError), h5py not importable in the child (3).  Any
#: other outcome -- a signal on POSIX, an access-violation code on Windows -- is a crash.
_PROBE_OK, _PROBE_RAISED, _PROBE_NO_H5PY = 0, 2, 3
_PROBE = """\
import sys
try:
    import h5py
except Exception:
    sys.exit(3)
def walk(g):
    for k in g.attrs:
        g.attrs[k]
    if isinstance(g, h5py.Dataset):
        if g.shape and g.shape[0] > 1 and g.size * g.dtype.itemsize > (1 << 26):
            step = max(1, (1 << 26) // max(1, g.dtype.itemsize * (g.size // g.shape[0])))
            for i in range(0, g.shape[0], step):  # bounded memory for large datasets
                g[i:i + step]
        else:
            g[()]
        return
    for k in g:
        walk(g[k])
try:
    with h5py.File(sys.argv[1], "r") as f:
        walk(f)
except Exception:
    sys.exit(2)
sys.exit(0)
"""
#: Files already probed in this process, by (path, size, SHA-256): a resume reads a file twice.
_PROBED: dict = {}


def _cannot_probe(path, state, why) -> None:
    import warnings

    warnings.warn(f"{path}: this {state} file cannot be probed in a child process ({why}); reading it in this "
                  "process (a damaged file could crash it)", RuntimeWarning, stacklevel=4)


def check_integrity(path) -> None:
    """Refuse a damaged file before the HDF5 library parses it in this process.

    A sealed file is checked by its SHA-256 alone (a flipped bit or an edit anywhere is refused).
    Some damage crashes the HDF5 library itself (measured, HDF5 2.0 / h5py 3.16: one flipped bit in
    the size field of a string attribute, SIGSEGV), which no in-process check can survive; so a
    file that cannot be proved intact by its seal (no seal, or a growing file killed before its
    next seal) is first read completely by a child process (``python -P``: nothing is imported
    from the working directory), and refused if that crashes or hangs.

    The seal detects damage, not tampering: anyone can recompute it, and a crafted file with a
    valid seal is read in this process as before (the in-file digest, checksums and physics checks
    still apply).  Where no child interpreter can be started (an embedded or frozen Python), an
    unsealed file is read in this process with a RuntimeWarning.

    Raises
    ------
    CheckpointError
        Naming the path and what is wrong.
    """
    try:
        state = seal_state(path)
        st = os.stat(path)
    except OSError as exc:
        raise CheckpointError(f"{path}: cannot be read ({exc})") from None
    if state == "sealed":
        return
    if state == "broken":
        raise CheckpointError(f"{path}: the file does not match its SHA-256 digest (the seal in its HDF5 user "
                              "block): it was edited or is corrupt; refusing to read it")
    with open(path, "rb") as fh:  # the key is the content: a file rewritten in place is probed again
        key = (os.path.abspath(path), st.st_size, hashlib.file_digest(fh, "sha256").hexdigest())
    if key in _PROBED:
        return
    exe = sys.executable
    if not exe or getattr(sys, "frozen", False):
        _cannot_probe(path, state, "no Python interpreter to start" if not exe else "a frozen application")
        return
    timeout = PROBE_TIMEOUT_S + st.st_size / 20e6  # 20 MB/s of slow storage on top
    try:
        proc = subprocess.run([exe, "-P", "-c", _PROBE, os.fspath(path)], capture_output=True,
                              stdin=subprocess.DEVNULL, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise CheckpointError(f"{path}: reading this {state} file hangs the HDF5 library "
                              f"(> {timeout:.0f} s in a probe); refusing it") from None
    except (OSError, ValueError) as exc:  # the interpreter cannot be started
        _cannot_probe(path, state, exc)
        return
    if proc.returncode == _PROBE_NO_H5PY:
        _cannot_probe(path, state, "h5py is not importable there")
        return
    if proc.returncode not in (_PROBE_OK, _PROBE_RAISED):
        raise CheckpointError(f"{path}: the file is damaged: reading it crashes the HDF5 library (exit status "
                              f"{proc.returncode} of a probe of this {state} file); refusing it")
    _PROBED[key] = True

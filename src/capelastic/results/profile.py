r"""Equilibrium profiles h(z) of the slender model (result object).

A profile is stored as the panels of its rising monotone branch (Chebyshev series in the
singularity-adapted variables of :mod:`capelastic.solvers.profiles`); the other branches follow by
symmetry:

* ``"periodic"``: turning points :math:`h_{min}` at :math:`z = 0` and :math:`h_{max}` at half the
  wavelength, even and periodic;
* ``"front"``: the COAS heteroclinic profile, rising from :math:`h_1` (:math:`z\to-\infty`) to
  :math:`h_2` (:math:`z\to+\infty`), :math:`z = 0` at :math:`h = (h_1+h_2)/2`;
* ``"bead"``: a solitary bead with its top at :math:`z = 0` on a thread at :math:`z\to\pm\infty`.

Volumes are in units of :math:`\pi h_0^3` (so a unit cylinder has volume 1 per unit length).
"""

from __future__ import annotations

import json
import math

import attrs
import numpy as np

from ..errors import CheckpointError
from ._hdf5 import write_dataset
from .base import Result, cached_provenance as _provenance

_ARRAYS = ("kinds", "prm", "tt", "z0", "zlo", "V0", "hend", "ch", "cz", "cZ", "cV", "ext_lo", "ext_hi", "qd")
_SCALARS = ("z_lo", "z_hi", "V_total", "h_m", "n", "n_gauss", "error_estimate", "pbar", "Tbar")


class _Constant(float):
    """A float that is also callable: ``prof.pbar`` is the constant, ``prof.pbar(z)`` the pressure
    evaluated along the profile (which equals it to rounding)."""

    def __new__(cls, value, fn):
        obj = super().__new__(cls, value)
        obj._fn = fn
        return obj

    def __call__(self, z):
        return self._fn(z)

    def __reduce__(self):
        return (float, (float(self),))


@attrs.define(eq=False, init=False, slots=False)
class Profile(Result):
    """Equilibrium profile (see module docstring).  Built by the solvers, not by hand.

    Attributes
    ----------
    kind : str
        ``"periodic"``, ``"front"`` or ``"bead"``.
    data : dict
        The panels (Chebyshev series in the singularity-adapted variables) and constants.
    model : SlenderModel
        The model it belongs to (not written to files: rebuilt from the parameters).
    """

    KIND = "profile"

    kind: str
    data: dict
    model: object

    def __init__(self, model, kind: str, data: dict):
        from ..numerics import quadrature as Q

        # a profile is built many times inside searches: no validation, no provenance lookup here
        self.kind, self.data, self.model = kind, data, model
        self.parameters, self.material, self.provenance = model.parameters, model.material, _provenance()
        self._Q = Q
        self._kt = model.kernel_table(Q.LAYOUT, "profile")
        self._qd = data["qd"]

    # ------------------------------------------------------------------ basic numbers
    @property
    def alpha(self) -> float:
        return self.model.alpha

    @property
    def pbar(self) -> float:
        """Pressure constant (paper's convention, ``nd_P``); ``pbar(z)`` evaluates ``nd_P`` along the
        profile (same as :meth:`pbar_of`)."""
        return _Constant(self.data["pbar"], self.pbar_of)

    @property
    def Tbar(self) -> float:
        """Tension constant (``nd_T``)."""
        return self.data["Tbar"]

    @property
    def error_estimate(self) -> float:
        """A posteriori bound on the quadrature error in z (trailing Chebyshev coefficients)."""
        return self.data["error_estimate"]

    @property
    def tolerance(self) -> float:
        """The tolerance the profile was asked for (its error estimate is below it); NaN if none."""
        return float(self.data.get("tolerance", math.nan))

    @property
    def half_period(self) -> float:
        return self.data["z_hi"] - self.data["z_lo"]

    @property
    def wavelength(self) -> float:
        """Period of a periodic profile (inf for fronts and solitary beads)."""
        return 2 * self.half_period if self.kind == "periodic" else math.inf

    @property
    def h_min(self) -> float:
        lo = self.data["lo"]
        if lo[0] == "simple" or lo[2] == -math.inf:
            return lo[1]
        return float(self._rising(np.array([self.data["z_lo"]]))[0][0])

    @property
    def h_max(self) -> float:
        hi = self.data["hi"]
        if hi[0] == "simple" or hi[2] == -math.inf:
            return hi[1]
        return float(self._rising(np.array([self.data["z_hi"]]))[0][0])

    @property
    def sphericity(self) -> float:
        r"""Sphericity :math:`\kappa h_{max}/2` at the top (1 for a sphere, 1/2 for a cylinder).

        At a turning point :math:`h'' = F'(h_{max})/a(h_{max})` (surface density
        :math:`a(h)\sqrt{1+h'^2}`), so :math:`\kappa h_{max}/2 = (1 - h_{max}F'/a)/2` exactly
        (:math:`(2 - F')/4` for the paper's :math:`a = 2h`).
        """
        hi = self.data["hi"]
        if hi[0] == "cluster" and hi[2] == -math.inf:
            return 0.5
        hm = self.h_max
        par = self.model.par
        F1 = self._Q._F1(hm, self.data["pbar"], self._kt, par)
        a = self.model.kernels("profile").A(hm, par)
        return 0.5 * (1.0 - hm * F1 / a)

    @property
    def volume(self) -> float:
        """Volume of one period in units of pi h0^3 (periodic profiles)."""
        if self.kind != "periodic":
            raise ValueError(f"volume per period is defined for periodic profiles, this is a {self.kind!r}; "
                             "use volume_between(z0, z1)")
        return 2.0 * self.data["V_total"]

    # ------------------------------------------------------------------ evaluation
    def _shift(self, zs: float) -> None:
        d = self.data
        d["z0"] = d["z0"] - zs
        d["zlo"] = d["zlo"] - zs
        d["ext_lo"][self._Q.EXT_Z] -= zs
        d["ext_hi"][self._Q.EXT_Z] -= zs
        d["z_lo"] -= zs
        d["z_hi"] -= zs

    def _rising(self, zz):
        d = self.data
        zz = np.clip(np.asarray(zz, dtype=float), d["z_lo"], d["z_hi"])
        return self._Q.eval_profile(np.ascontiguousarray(zz.ravel()), d["kinds"], d["prm"], d["tt"], d["z0"], d["zlo"],
                                    d["ch"], d["cZ"], d["cz"], d["n"], d["ext_lo"], d["ext_hi"], self.data["pbar"],
                                    self._kt, self.model.par, self._qd)

    def _fold(self, z):
        """Map z onto the rising branch: (z on branch, sign of h')."""
        z = np.asarray(z, dtype=float)
        if self.kind == "periodic":
            L = self.wavelength
            zr = np.mod(z - self.data["z_lo"], L) + self.data["z_lo"]
            fall = zr > self.data["z_hi"]
            return np.where(fall, 2 * self.data["z_hi"] - zr, zr), np.where(fall, -1.0, 1.0)
        if self.kind == "bead":
            return -np.abs(z), np.where(z > 0, -1.0, 1.0)
        return z, np.ones_like(z)

    def _eval(self, z):
        z = np.asarray(z, dtype=float)
        zz, sg = self._fold(z)
        H, HZ, HZZ = self._rising(zz)
        return H.reshape(z.shape), (HZ * sg.ravel()).reshape(z.shape), HZZ.reshape(z.shape)

    def h(self, z):
        """Radius h(z) (units h0), array in, array out."""
        return self._eval(z)[0]

    def slope(self, z):
        """h'(z) from the profile's own series."""
        return self._eval(z)[1]

    def curvature(self, z):
        r"""Twice the mean curvature :math:`\kappa = 1/(h\sqrt{1+h'^2}) - h''/(1+h'^2)^{3/2}`."""
        H, HZ, HZZ = self._eval(z)
        q = 1 + HZ**2
        return 1 / (H * np.sqrt(q)) - HZZ / q**1.5

    def _z_of_rising(self, hq):
        d = self.data
        qd = self._qd
        return self._Q.z_of_h(np.ascontiguousarray(np.asarray(hq, dtype=float).ravel()), d["kinds"], d["prm"],
                              d["tt"], d["hend"], d["z0"], d["cZ"], d["n"], d["ext_lo"], d["ext_hi"], self.data["pbar"],
                              self._kt, self.model.par, qd)

    def z_of(self, h, branch: str = "rising"):
        """Position z(h) on a monotone branch: ``"rising"`` (h' > 0) or ``"falling"`` (mirror image).

        Rising branch: ``[0, wavelength/2]`` for periodic profiles, ``z <= 0`` for beads, the whole
        line for fronts.  nan outside the branch's range of radii.
        """
        h = np.asarray(h, dtype=float)
        z = self._z_of_rising(h).reshape(h.shape)
        if branch == "rising":
            return z
        if branch != "falling":
            raise ValueError(f"branch={branch!r} must be 'rising' or 'falling'")
        if self.kind == "periodic":
            return self.wavelength - z
        if self.kind == "bead":
            return -z
        raise ValueError("a front has a single (rising) branch")

    def T(self, z):
        """Tension evaluated from the profile itself, ``nd_T`` with h, h' of the profile (constant)."""
        H, HZ, HZZ = self._eval(z)
        T, _ = self._Q.tension_pressure(H.ravel(), HZ.ravel(), HZZ.ravel(), self.data["pbar"], self._kt, self.model.par)
        return T.reshape(np.shape(z))

    def pbar_of(self, z):
        """Pressure evaluated from the profile itself, ``nd_P`` with h, h', h'' (constant)."""
        H, HZ, HZZ = self._eval(z)
        _, Pz = self._Q.tension_pressure(H.ravel(), HZ.ravel(), HZZ.ravel(), self.data["pbar"], self._kt, self.model.par)
        return Pz.reshape(np.shape(z))

    # ``pbar(z)`` in the wording; pbar is also the constant, so offer both names
    def pbar_z(self, z):
        return self.pbar_of(z)

    def volume_between(self, z0: float, z1: float, n: int = 400) -> float:
        """Volume (units pi h0^3) between z0 and z1, composite Gauss-Legendre on h(z)^2."""
        if not (math.isfinite(z0) and math.isfinite(z1)):
            raise ValueError(f"z0={z0!r}, z1={z1!r} must be finite")
        m = max(1, int(n // 16))
        x, w = np.polynomial.legendre.leggauss(16)
        edges = np.linspace(z0, z1, m + 1)
        tot = 0.0
        for a, b in zip(edges[:-1], edges[1:]):
            zz = 0.5 * (a + b) + 0.5 * (b - a) * x
            tot += 0.5 * (b - a) * float(np.sum(w * self.h(zz) ** 2))
        return tot

    def sample(self, n: int = 401, z_range=None):
        """(z, h) table: one period, or the window that shows a front/bead."""
        if z_range is None:
            if self.kind == "periodic":
                z_range = (0.0, self.wavelength)
            else:
                w = self._window()
                z_range = (-w, w) if self.kind == "front" else (-w, w)
        z = np.linspace(*z_range, n)
        return z, self.h(z)

    def _window(self) -> float:
        # half-width beyond which the profile is within 1e-6 of its plateau(s)
        d = self.data
        Q = self._Q
        slopes = [abs(e[Q.EXT_SLOPE]) for e in (d["ext_lo"], d["ext_hi"]) if e[Q.EXT_ACTIVE] > 0.5]
        slopes += [abs(d["prm"][p, 2]) for p in np.nonzero(d["kinds"] == Q.TAIL)[0]]  # plateau tails
        edges = [abs(x) for x in (d["ext_lo"][Q.EXT_Z], d["ext_hi"][Q.EXT_Z]) if x != 0.0]
        edges += [abs(d["z0"][p]) for p in np.nonzero(d["kinds"] == Q.TAIL)[0]]
        base = max(edges + [1.0])
        return base + 14 * max(slopes + [1.0])

    def summary(self) -> dict:
        out = {"kind": self.kind, "alpha": self.alpha, "pbar": float(self.pbar), "Tbar": self.Tbar, "h_min": self.h_min,
               "h_max": self.h_max, "sphericity": self.sphericity, "error_estimate": self.error_estimate,
               "material": self.material.to_dict()}
        if self.kind == "periodic":
            out.update(wavelength=self.wavelength, volume=self.volume)
        return out

    def __repr__(self):
        s = self.summary()
        return (f"Profile({self.kind}, alpha={self.alpha:g}, pbar={self.pbar:.10g}, Tbar={self.Tbar:.10g}, "
                f"h_min={s['h_min']:.6g}, h_max={s['h_max']:.6g})")

    # ------------------------------------------------------------------ plots and files
    def plot(self, ax=None, n: int = 801, **kw):
        """Plot h and its mirror image -h (the thread's outline); returns (fig, ax)."""
        from .base import plot_outline

        z, h = self.sample(n)
        return plot_outline(ax, z, h, r"$\bar z$", r"$\bar h$", **kw)

    def _write(self, g) -> None:
        d = self.data
        self._write_common(g)
        g.attrs["profile_kind"] = self.kind
        g.attrs["energy"] = json.dumps(_energy_record(self.model))
        for k in ("pbar", "Tbar", "h_min", "h_max", "sphericity", "error_estimate", "tolerance"):
            g.attrs[k] = float(getattr(self, k))
        g.attrs["ends"] = json.dumps({"lo": list(d["lo"]), "hi": list(d["hi"])})
        if self.kind == "periodic":
            g.attrs["wavelength"] = self.wavelength
            g.attrs["volume"] = self.volume
        p = g.create_group("panels")
        for k in _ARRAYS:
            p.create_dataset(k, data=d[k], fletcher32=True, chunks=True)
        for k in _SCALARS:
            p.attrs[k] = d[k]
        z, h = self.sample(1001)
        write_dataset(g, "z", z, "h0", "axial position (current configuration)")
        write_dataset(g, "h", h, "h0", "radius of the thread")

    @classmethod
    def _read(cls, g, path) -> "Profile":
        from ..models import SlenderModel

        try:
            params = json.loads(g.attrs["parameters"])
            model = SlenderModel(_energy_from_record(json.loads(g.attrs["energy"]), g), alpha=params["alpha"],
                                 prestretch=params.get("prestretch", 1.0))
            p = g["panels"]
            data = {k: np.array(p[k]) for k in _ARRAYS}
            for k in _SCALARS:
                v = p.attrs[k]
                data[k] = int(v) if k in ("n", "n_gauss") else float(v)
            if "tolerance" in g.attrs:
                data["tolerance"] = float(g.attrs["tolerance"])
            ends = json.loads(g.attrs["ends"])
            data["lo"], data["hi"] = tuple(ends["lo"]), tuple(ends["hi"])
            kind = str(g.attrs["profile_kind"])
            z_s, h_s = np.array(g["z"], dtype=float), np.array(g["h"], dtype=float)
        except (KeyError, ValueError, TypeError, json.JSONDecodeError) as exc:
            raise CheckpointError(f"{path}: corrupt profile file ({type(exc).__name__}: {exc})") from None
        _validate_panels(data, kind, path)
        prof = cls(model, kind, data)
        _check_consistent(prof, z_s, h_s, path)
        prof.provenance = {k[len("computed_"):]: v for k, v in g.attrs.items() if k.startswith("computed_")}
        return prof


def _energy_record(model) -> list:
    """The energy's terms as records: surface terms by class and parameters, the elastic by material."""
    out = []
    for t in model.energy.terms:
        if hasattr(t, "material"):
            out.append({"term": "elastic"})
        else:
            out.append({"term": f"{type(t).__module__}:{type(t).__qualname__}", **t.parameters})
    return out


def _energy_from_record(rec, g):
    """Rebuild the energy of :func:`_energy_record` (classes looked up, never evaluated)."""
    import importlib
    import sys

    from ..energies import ElasticEnergy, Energy, SurfaceEnergy, TotalEnergy
    from ._hdf5 import read_material

    terms = []
    for r in rec:
        r = dict(r)
        kind = r.pop("term")
        if kind == "elastic":
            terms.append(ElasticEnergy(read_material(g)))
            continue
        mod, _, qual = kind.partition(":")
        if kind == f"{SurfaceEnergy.__module__}:{SurfaceEnergy.__qualname__}":
            cls = SurfaceEnergy
        elif mod in sys.modules:
            cls = importlib.import_module(mod)
            for part in qual.split("."):
                cls = getattr(cls, part)
        else:
            raise CheckpointError(f"energy term {kind!r} is not defined in this process: import {mod} first")
        if not (isinstance(cls, type) and issubclass(cls, Energy)):
            raise CheckpointError(f"energy term {kind!r} is not a capelastic Energy")
        terms.append(cls(**{k: float(v) for k, v in r.items()}))
    return TotalEnergy(tuple(terms))


def _check_consistent(prof, z_s, h_s, path) -> None:
    """Values read back must describe one equilibrium: the panels reproduce the file's own samples
    h(z) (two independent records of the shape), and T(z), pbar(z) evaluated from the panels equal
    the recorded Tbar, pbar (eqs. nd_T, nd_P).  A crafted or edited file that passes the shape checks
    (a panel kind swapped, a shifted panel, an edited end) fails here instead of returning a wrong h(z)."""
    tol_h = 1e-9 + 100 * max(prof.error_estimate, 0.0)
    try:
        with np.errstate(all="ignore"):
            if z_s.shape != h_s.shape or z_s.size < 8:
                raise CheckpointError(f"{path}: samples z, h of shapes {z_s.shape}, {h_s.shape}")
            h = prof.h(z_s)
            dh = float(np.max(np.abs(h - h_s))) if np.all(np.isfinite(h)) else math.inf
            if not dh <= tol_h:
                raise CheckpointError(f"{path}: the panel data do not reproduce the file's samples h(z) "
                                      f"(max difference {dh:.3g}, allowed {tol_h:.1e}): edited or inconsistent file")
            zq = z_s[np.linspace(0, z_s.size - 1, 9).astype(int)[1:-1]]
            scale = max(1.0, abs(prof.Tbar), abs(prof.pbar))
            dT = float(np.max(np.abs(prof.T(zq) - prof.Tbar)))
            dp = float(np.max(np.abs(prof.pbar_of(zq) - prof.pbar)))
    except ArithmeticError as exc:
        raise CheckpointError(f"{path}: panel data fail to evaluate ({type(exc).__name__}: {exc})") from None
    # T and pbar are constant along a profile to ~1e-12 (tests: 1e-11 fronts, 1e-9 periodic states);
    # 1e-8 leaves margin and still refuses a recorded Tbar shifted by a relative 1e-7
    tol_c = 1e-8 * scale + 100 * max(prof.error_estimate, 0.0)
    if not (dT <= tol_c and dp <= tol_c):
        raise CheckpointError(f"{path}: T(z), pbar(z) from the panels differ from the recorded Tbar, pbar by "
                              f"{dT:.3g}, {dp:.3g} (allowed {tol_c:.1e}): not an equilibrium; edited file")
    if prof.kind == "periodic":  # the recorded volume against a quadrature of the panels' own h(z)
        half = prof.half_period
        try:
            with np.errstate(all="ignore"):
                v = prof.volume_between(-half, half, n=16 * max(25, math.ceil(4 * half)))
        except ArithmeticError:
            v = math.nan
        if not abs(v - prof.volume) <= 1e-8 * abs(prof.volume):
            raise CheckpointError(f"{path}: the recorded volume per period {prof.volume!r} differs from the "
                                  f"panels' h(z) ({v!r}): edited file")


def _validate_panels(d: dict, kind: str, path) -> None:
    """Shapes and ranges of panel data read from a file, checked before compiled code sees them."""
    if kind not in ("periodic", "front", "bead"):
        raise CheckpointError(f"{path}: unknown profile kind {kind!r}")
    n, ng = d["n"], d["n_gauss"]
    npan = d["kinds"].shape[0] if d["kinds"].ndim == 1 else -1
    shapes = {"kinds": (npan,), "prm": (npan, 4), "tt": (npan, 2), "z0": (npan,), "zlo": (npan,), "V0": (npan,),
              "hend": (npan, 2), "ch": (npan, n), "cz": (npan, n), "cZ": (npan, n + 1), "cV": (npan, n + 1),
              "ext_lo": (8,), "ext_hi": (8,), "qd": (3 + 2 * ng,)}
    if not (2 <= n <= 200 and 2 <= ng <= 200 and npan >= 1):
        raise CheckpointError(f"{path}: panel sizes n={n}, n_gauss={ng}, panels={npan} out of range")
    for k, shp in shapes.items():
        if d[k].shape != shp:
            raise CheckpointError(f"{path}: panel array {k} has shape {d[k].shape}, expected {shp}")
        if k not in ("qd", "zlo", "prm", "ext_lo", "ext_hi") and d[k].dtype.kind == "f" and not np.all(np.isfinite(d[k])):
            raise CheckpointError(f"{path}: panel array {k} holds NaN or inf")
        if d[k].dtype.kind == "f" and np.any(np.isnan(d[k])):
            raise CheckpointError(f"{path}: panel array {k} holds NaN")
    if not set(np.unique(d["kinds"])) <= {0, 1, 2, 3, 4}:
        raise CheckpointError(f"{path}: unknown panel kinds {sorted(set(np.unique(d['kinds'])))}")
    if int(d["qd"][0]) != ng:
        raise CheckpointError(f"{path}: quadrature table of {d['qd'][0]} nodes, n_gauss={ng}")
    if not np.all(np.diff(d["zlo"][np.isfinite(d["zlo"])]) >= 0):
        raise CheckpointError(f"{path}: panels are not ordered in z")

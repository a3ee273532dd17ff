"""Result of a slender time-stepping run (:func:`capelastic.solvers.timestepping.evolve`)."""

from __future__ import annotations

import json

import attrs
import numpy as np

from .base import Result

__all__ = ["EvolutionResult"]

_KIND = "slender-evolution"
_DIAG = ("t", "dt", "volume", "free_energy", "kinetic", "dissipation", "vmax", "error")


@attrs.define(eq=False, kw_only=True)
class EvolutionResult(Result):
    """Final state and history of a run of the slender dynamics.

    Attributes
    ----------
    z, h : ndarray
        Cell centres and final radius (units :math:`h_0`).
    z_faces, v : ndarray
        Faces and final axial velocity.
    t : ndarray
        Times of the recorded steps (0 first); the time series below are on these times.
    energy : ndarray
        Total energy, free (surface + elastic) + kinetic, per :math:`\\pi` (units
        :math:`\\pi\\gamma h_0^2`); never increases.
    free_energy, kinetic, dissipation, volume, vmax, dt : ndarray
        Diagnostics per step (volume :math:`\\int h^2 dz`, dissipation rate
        :math:`3\\mathrm{Oh}\\int h^2 v'^2 dz`).
    snapshot_t, snapshot_h, snapshot_v : ndarray
        Stored snapshots.
    status : str
        Why the run stopped: "t_end", "steady", "wall_time", "max_steps", or "failed" (read back
        from the file of a run whose step failed with a ConvergenceError: the state is the last
        accepted one, ``stats["failure"]`` the error's message; not a finished or resolved run).
    params : dict
        alpha, prestretch, Oh, length, n, boundary, material.
    stats : dict
        accepted / rejected steps, Newton iterations, wall time.
    path : str or None
        The HDF5 file written.
    """

    z: np.ndarray
    h: np.ndarray
    z_faces: np.ndarray
    v: np.ndarray
    t: np.ndarray
    free_energy: np.ndarray
    kinetic: np.ndarray
    dissipation: np.ndarray
    volume: np.ndarray
    vmax: np.ndarray
    dt: np.ndarray
    snapshot_t: np.ndarray
    snapshot_h: np.ndarray
    snapshot_v: np.ndarray
    status: str | None
    params: dict
    stats: dict = attrs.field(factory=dict)
    path: str | None = None

    KIND = _KIND
    DIGESTED = False  # appended as the run goes; checkpoints carry their own SHA-256 per array

    @property
    def energy(self) -> np.ndarray:
        """Total energy (free + kinetic) per step."""
        return self.free_energy + self.kinetic

    @property
    def h_min(self) -> float:
        return float(self.h.min())

    @property
    def h_max(self) -> float:
        return float(self.h.max())

    @classmethod
    def from_run(cls, model, Oh, disc, y, diag, snaps, status, stats, path):
        N = disc.N
        params = {"alpha": model.alpha, "prestretch": model.prestretch, "Oh": float(Oh), "length": disc.length,
                  "n": N, "boundary": disc.boundary, "material": model.material.to_dict()}
        return cls(z=disc.zc.copy(), h=np.sqrt(y[:N]), z_faces=disc.zf.copy(), v=y[N:].copy(),
                   t=diag[:, 0].copy(), free_energy=diag[:, 3].copy(), kinetic=diag[:, 4].copy(),
                   dissipation=diag[:, 5].copy(), volume=diag[:, 2].copy(), vmax=diag[:, 6].copy(),
                   dt=diag[:, 1].copy(), snapshot_t=np.array([s[0] for s in snaps]),
                   snapshot_h=np.array([s[1]["h"] for s in snaps]), snapshot_v=np.array([s[1]["v"] for s in snaps]),
                   status=status, params=params, stats=dict(stats), path=None if path is None else str(path),
                   material=model.material, parameters={**model.parameters, "Oh": float(Oh)})

    def to_dict(self) -> dict:
        """Summary (JSON-friendly)."""
        return {"status": self.status, "t": float(self.t[-1]), "h_min": self.h_min, "h_max": self.h_max,
                "energy": float(self.energy[-1]), "volume": float(self.volume[-1]),
                "volume_drift": float(self.volume[-1] - self.volume[0]), "vmax": float(self.vmax[-1]),
                **{k: v for k, v in self.params.items() if k != "material"}, "material": self.params["material"],
                **self.stats, "path": self.path}

    # ------------------------------------------------------------------ HDF5
    def to_hdf5(self, path, *, overwrite: bool = False):
        """Write final state, diagnostics and snapshots (no checkpoint: not restartable).

        Raises FileExistsError if ``path`` exists and ``overwrite`` is False.
        """
        import h5py
        from pathlib import Path

        if Path(path).exists() and not overwrite:
            raise FileExistsError(f"{path} exists; pass overwrite=True to replace it")

        from ..materials import material_from_dict
        from ._hdf5 import USERBLOCK, seal, write_dataset, write_header

        mat = material_from_dict(dict(self.params["material"]), allow_import=False)
        with h5py.File(path, "w", userblock_size=USERBLOCK) as f:
            write_header(f, _KIND, material=mat, params={k: v for k, v in self.params.items() if k != "material"})
            f.attrs["status"] = str(self.status)
            f.attrs["stats"] = json.dumps(self.stats)
            write_dataset(f, "z_cells", self.z, "h0", "cell centres")
            write_dataset(f, "z_faces", self.z_faces, "h0", "faces")
            g = f.create_group("snapshots")
            t = write_dataset(g, "t", self.snapshot_t, "sqrt(rho h0^3/gamma)", "snapshot times")
            t.make_scale("t")
            for name, data, unit in (("h", self.snapshot_h, "h0"), ("v", self.snapshot_v, "sqrt(gamma/(rho h0))")):
                ds = write_dataset(g, name, data, unit)
                ds.dims[0].attach_scale(t)
            d = f.create_group("diagnostics")
            cols = {"t": self.t, "dt": self.dt, "volume": self.volume, "free_energy": self.free_energy,
                    "kinetic": self.kinetic, "dissipation": self.dissipation, "vmax": self.vmax,
                    "error": np.zeros_like(self.t)}
            for name in _DIAG:
                write_dataset(d, name, cols[name], "see evolve()")
        seal(path, final=True)

    @classmethod
    def _read(cls, f, path) -> "EvolutionResult":
        """Read a file written by :func:`evolve` or :meth:`to_hdf5` (``from_hdf5`` opens it)."""
        from ..errors import CheckpointError
        from .checkpoint import read_run_records

        rec = read_run_records(f, path, params=("alpha", "prestretch", "Oh", "length", "n", "boundary"),
                               diagnostics=_DIAG, snapshots=("h", "v"), grids=("z_cells", "z_faces"))
        d, snaps, params = rec["diag"], rec["snaps"], rec["params"]
        zc, zf = rec["grids"]["z_cells"], rec["grids"]["z_faces"]
        sh, sv = snaps["h"], snaps["v"]
        if sh.shape[1:] != zc.shape or sv.shape[1:] != zf.shape:
            raise CheckpointError(f"{path}: evolution arrays have inconsistent shapes")
        return cls(z=zc, h=sh[-1], z_faces=zf, v=sv[-1], t=d["t"], free_energy=d["free_energy"],
                   kinetic=d["kinetic"], dissipation=d["dissipation"], volume=d["volume"], vmax=d["vmax"],
                   dt=d["dt"], snapshot_t=snaps["t"], snapshot_h=sh, snapshot_v=sv, status=rec["status"],
                   params=params, stats=rec["stats"], path=str(path), material=rec["material"],
                   parameters={k: v for k, v in params.items() if k != "material"})

"""Result of a full axisymmetric time-stepping run (:func:`capelastic.solvers.axisymmetric.dynamics.evolve`)."""

from __future__ import annotations


import attrs
import numpy as np

from .base import Result

__all__ = ["AxisymmetricEvolution", "DIAG_NAMES"]

_KIND = "axisymmetric-evolution"
DIAG_NAMES = ("t", "dt", "volume", "free_energy", "kinetic", "dissipation", "vmax", "r_min", "r_max", "error")


@attrs.define(eq=False, kw_only=True)
class AxisymmetricEvolution(Result):
    r"""Final state and history of a run of the full axisymmetric dynamics.

    Attributes
    ----------
    z_out, h : ndarray
        Current axial positions of the output grid on one period (bead plane at z = 0) and the final
        free-surface radius there (units :math:`h_0`).
    R_out, Z_out : ndarray
        Material output grid of the field snapshots (radius and axial reference coordinate on the
        half cell).
    t : ndarray
        Times of the recorded steps (0 first); the time series are on these times.
    free_energy, kinetic, dissipation, volume, vmax, r_min, r_max, dt : ndarray
        Per step: surface + elastic and kinetic energy over one period (units :math:`\pi\gamma h_0^2`),
        dissipation rate :math:`2\mathcal R` (units :math:`\pi\gamma h_0^2/\tau`), volume per period
        (:math:`\pi h_0^3`), the largest speed, the smallest and largest surface radius.
    snapshot_t, snapshot_h : ndarray
        Snapshots of the surface h(z_out, t).
    snapshot_r, snapshot_z, snapshot_p : ndarray
        Snapshots of the current positions and pressure at the material points (R_out, Z_out).
    error_estimate : float
        Spatial error indicator of the final state: the largest relative spectral tail (axial or
        radial) of the displacement fields.
    tolerance : float
        The tail the run was asked to keep (``space_tol``): above it the map is rebuilt on the
        current shape and, if that is not enough, N is raised.
    remaps : list of dict
        Every grid event: time, step, (n, N) before and after, tails.  Axial: a rebuild of the
        map or (spectral elements) elements halved / merged.  Radial (``"radial": True``, with
        ``n_max``): n raised, with the J defect before and after, or a raise declined
        (``"declined": True``, the trial's defect).
    status : str
        Why the run stopped: "t_end", "steady", "wall_time", "max_steps", or "failed" (read back
        from the file of a run whose step failed with a ConvergenceError: the state is the last
        accepted one, ``stats["failure"]`` the error's message; not a finished or resolved run).
    params, stats : dict
    path : str or None
    """

    z_out: np.ndarray
    h: np.ndarray
    R_out: np.ndarray
    Z_out: np.ndarray
    t: np.ndarray
    free_energy: np.ndarray
    kinetic: np.ndarray
    dissipation: np.ndarray
    volume: np.ndarray
    vmax: np.ndarray
    r_min: np.ndarray
    r_max: np.ndarray
    dt: np.ndarray
    snapshot_t: np.ndarray
    snapshot_h: np.ndarray
    snapshot_r: np.ndarray
    snapshot_z: np.ndarray
    snapshot_p: np.ndarray
    error_estimate: float
    tolerance: float
    remaps: list = attrs.field(factory=list)
    status: str | None = None
    params: dict = attrs.field(factory=dict)
    stats: dict = attrs.field(factory=dict)
    path: str | None = None

    KIND = _KIND
    DIGESTED = False  # appended as the run goes; checkpoints carry their own SHA-256 per array

    @property
    def energy(self) -> np.ndarray:
        """Total energy (free + kinetic) per step."""
        return self.free_energy + self.kinetic

    @property
    def final_r_min(self) -> float:
        return float(self.r_min[-1])

    @property
    def final_r_max(self) -> float:
        return float(self.r_max[-1])

    def to_dict(self) -> dict:
        return {"status": self.status, "t": float(self.t[-1]), "r_min": self.final_r_min, "r_max": self.final_r_max,
                "energy": float(self.energy[-1]), "volume": float(self.volume[-1]),
                "volume_drift": float(np.max(np.abs(self.volume - self.volume[0]))), "vmax": float(self.vmax[-1]),
                "error_estimate": self.error_estimate, "tolerance": self.tolerance, "remaps": len(self.remaps),
                **{k: v for k, v in self.params.items() if k != "material"}, "material": self.params["material"],
                **self.stats, "path": self.path}

    def plot(self, ax=None):
        """The snapshots of the surface, mirrored about the axis (returns (fig, ax))."""
        import matplotlib.pyplot as plt

        if ax is None:
            fig, ax = plt.subplots(figsize=(7, 2.5))
        else:
            fig = ax.figure
        for k in range(len(self.snapshot_t)):
            c = plt.cm.viridis(k / max(1, len(self.snapshot_t) - 1))
            ax.plot(self.z_out, self.snapshot_h[k], color=c, lw=0.8)
            ax.plot(self.z_out, -self.snapshot_h[k], color=c, lw=0.8)
        ax.set_aspect("equal")
        ax.set_xlabel("z / h0")
        ax.set_ylabel("r / h0")
        ax.set_title(f"full axisymmetric, alpha = {self.params['alpha']:g}, Oh = {self.params['Oh']:g}")
        return fig, ax

    # ------------------------------------------------------------------ HDF5
    @classmethod
    def _read(cls, f, path) -> "AxisymmetricEvolution":
        from ..errors import CheckpointError
        from .checkpoint import read_run_records

        rec = read_run_records(f, path, params=("alpha", "Oh", "length", "n", "N", "boundary"), diagnostics=DIAG_NAMES,
                               snapshots=("h", "r", "z", "p"), grids=("z_out", "R_out", "Z_out"),
                               attrs=("remaps",))
        d, snaps, gr, params = rec["diag"], rec["snaps"], rec["grids"], rec["params"]
        basis = f.attrs.get("basis", "fourier")  # files of earlier versions: Fourier runs
        params["basis"] = basis.decode() if isinstance(basis, bytes) else str(basis)
        params["symmetric"] = bool(f.attrs.get("symmetric", True))
        try:
            est = float(f.attrs.get("error_estimate", np.nan))
            tol = float(f.attrs["space_tol"])
        except (KeyError, TypeError, ValueError) as exc:
            raise CheckpointError(f"{path}: corrupt evolution file ({exc})") from None
        ns = len(snaps["t"])
        z_out, R_out, Z_out = gr["z_out"], gr["R_out"], gr["Z_out"]
        if snaps["h"].shape != (ns, len(z_out)) or any(snaps[k].shape != (ns, len(R_out), len(Z_out))
                                                       for k in ("r", "z", "p")):
            raise CheckpointError(f"{path}: evolution arrays have inconsistent shapes")
        if not (np.all(np.isfinite(snaps["h"])) and np.all(snaps["h"] > 0)):
            raise CheckpointError(f"{path}: recorded surface radii are not positive and finite")
        if not np.isfinite(est):
            raise CheckpointError(f"{path}: the run's error estimate is missing (an interrupted write)")
        return cls(z_out=z_out, h=snaps["h"][-1], R_out=R_out, Z_out=Z_out, t=d["t"], free_energy=d["free_energy"],
                   kinetic=d["kinetic"], dissipation=d["dissipation"], volume=d["volume"], vmax=d["vmax"],
                   r_min=d["r_min"], r_max=d["r_max"], dt=d["dt"], snapshot_t=snaps["t"], snapshot_h=snaps["h"],
                   snapshot_r=snaps["r"], snapshot_z=snaps["z"], snapshot_p=snaps["p"], error_estimate=est,
                   tolerance=tol, remaps=rec["attrs"]["remaps"] or [], status=rec["status"], params=params,
                   stats=rec["stats"], path=str(path), material=rec["material"],
                   parameters={k: v for k, v in params.items() if k != "material"})

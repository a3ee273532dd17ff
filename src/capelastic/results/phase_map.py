"""The phase map of the elastic Rayleigh-Plateau instability (result of
:func:`capelastic.studies.phase_map.phase_map`)."""

from __future__ import annotations

import math

import attrs
import numpy as np

from ._hdf5 import read_material, write_dataset
from .base import Result

#: Time-stepped markers: white-noise amplitude, and the stop time in units of the linear growth
#: time log(1/amplitude)/omega* (the pattern has saturated, coarsening has not begun).
DYNAMICS_AMPLITUDE = 1e-3
DYNAMICS_STOP_GROWTH_TIMES = 2.5


@attrs.define(eq=False, kw_only=True)
class PhaseMap(Result):
    """Every curve of the phase map (arrays of equal length per curve) and its parameters
    (:func:`capelastic.studies.phase_map.phase_map`)."""

    KIND = "phase-map"

    Oh: float
    prestretch: float
    critical_point: object
    onset: float
    coas_alpha: np.ndarray
    coas_h1: np.ndarray
    coas_h2: np.ndarray
    boas_alpha: np.ndarray
    boas_R_lo: np.ndarray
    boas_R_hi: np.ndarray
    sel_alpha: np.ndarray
    sel_h_min: np.ndarray
    sel_h_max: np.ndarray
    sel_wavelength: np.ndarray
    onset_pair: tuple
    bead_asymptote: float
    dyn_alpha: np.ndarray
    dyn_h_min: np.ndarray
    dyn_h_max: np.ndarray
    sphericity_threshold: float = 0.6
    seconds: float = 0.0

    def _write(self, f) -> None:
        self._write_common(f)
        f.attrs.update({
            "Oh": self.Oh, "prestretch": self.prestretch, "alpha_c": self.critical_point.alpha_c,
            "h_c": self.critical_point.h_c, "onset_alpha": self.onset,
            "onset_h1": self.onset_pair[0], "onset_h2": self.onset_pair[1],
            "bead_asymptote": self.bead_asymptote, "sphericity_threshold": self.sphericity_threshold,
            "dynamics_amplitude": DYNAMICS_AMPLITUDE, "dynamics_stop_growth_times": DYNAMICS_STOP_GROWTH_TIMES,
            "seconds": self.seconds})
        for grp, cols in {
            "coas": {"alpha": (self.coas_alpha, "1"), "h1": (self.coas_h1, "h0"), "h2": (self.coas_h2, "h0")},
            "boas_region": {"alpha": (self.boas_alpha, "1"), "R_lo": (self.boas_R_lo, "h0"),
                            "R_hi": (self.boas_R_hi, "h0")},
            "selected": {"alpha": (self.sel_alpha, "1"), "h_min": (self.sel_h_min, "h0"),
                         "h_max": (self.sel_h_max, "h0"), "wavelength": (self.sel_wavelength, "h0")},
            "dynamics": {"alpha": (self.dyn_alpha, "1"), "h_min": (self.dyn_h_min, "h0"),
                         "h_max": (self.dyn_h_max, "h0")},
        }.items():
            g = f.create_group(grp)
            for name, (data, unit) in cols.items():
                write_dataset(g, name, data, unit)

    @classmethod
    def _read(cls, f, path) -> "PhaseMap":
        from .uniform import CriticalPoint

        a = f.attrs
        mat = read_material(f)
        g = {k: {n: np.array(f[k][n]) for n in f[k]} for k in ("coas", "boas_region", "selected", "dynamics")}
        return cls(material=mat, Oh=float(a["Oh"]), prestretch=float(a["prestretch"]),
                   critical_point=CriticalPoint(alpha_c=float(a["alpha_c"]), h_c=float(a["h_c"]), pbar=math.nan,
                                                Tbar=math.nan, material=mat),
                   onset=float(a["onset_alpha"]), coas_alpha=g["coas"]["alpha"], coas_h1=g["coas"]["h1"],
                   coas_h2=g["coas"]["h2"], boas_alpha=g["boas_region"]["alpha"],
                   boas_R_lo=g["boas_region"]["R_lo"], boas_R_hi=g["boas_region"]["R_hi"],
                   sel_alpha=g["selected"]["alpha"], sel_h_min=g["selected"]["h_min"],
                   sel_h_max=g["selected"]["h_max"], sel_wavelength=g["selected"]["wavelength"],
                   onset_pair=(float(a["onset_h1"]), float(a["onset_h2"])),
                   bead_asymptote=float(a["bead_asymptote"]), dyn_alpha=g["dynamics"]["alpha"],
                   dyn_h_min=g["dynamics"]["h_min"], dyn_h_max=g["dynamics"]["h_max"],
                   sphericity_threshold=float(a["sphericity_threshold"]), seconds=float(a["seconds"]))

    def plot(self, ax=None):
        """Draw the phase map (log-log, the paper's Fig. 3); returns (fig, ax)."""
        import matplotlib.pyplot as plt

        fig, ax = (plt.subplots(figsize=(6.4, 4.8)) if ax is None else (ax.figure, ax))
        ok = np.isfinite(self.boas_R_lo)
        ax.fill_between(self.boas_alpha[ok], self.boas_R_lo[ok], self.boas_R_hi[ok], color="0.85",
                        label=f"BOAS (sphericity > {self.sphericity_threshold:g})", lw=0)
        ax.plot(self.coas_alpha, self.coas_h1, "--", color="tab:blue", label="COAS string $h_1$")
        ax.plot(self.coas_alpha, self.coas_h2, "--", color="tab:blue", label="COAS cylinder $h_2$")
        cp = self.critical_point
        ax.plot([cp.alpha_c], [cp.h_c], "o", mfc="white", mec="tab:blue", ms=7, label=r"critical point")
        ax.plot(self.sel_alpha, self.sel_h_min, "-", color="tab:orange", label=f"selected, Oh = {self.Oh:g}")
        ax.plot(self.sel_alpha, self.sel_h_max, "-", color="tab:orange")
        ax.plot([self.onset] * 2, self.onset_pair, "o", color="tab:orange", ms=6, label="onset")
        if math.isfinite(self.bead_asymptote):
            ax.axhline(self.bead_asymptote, color="k", ls="--", lw=1, label=r"bead asymptote ($\alpha\to\infty$)")
        if len(self.dyn_alpha):
            ax.plot(self.dyn_alpha, self.dyn_h_min, "s", color="tab:green", ms=6, label="time-stepped (slender)")
            ax.plot(self.dyn_alpha, self.dyn_h_max, "s", color="tab:green", ms=6)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"$\alpha = \gamma/(\mu h_0)$")
        ax.set_ylabel(r"$\bar h$")
        ax.set_title(f"{type(self.material).__name__} {self.material.parameters or ''}".strip())
        ax.legend(fontsize=7, loc="upper left")
        return fig, ax



r"""Periodic equilibria of the full axisymmetric model (paper, "Analysis beyond the slender approximation").

:class:`AxisymmetricState` holds the discrete solution (unknowns, axial map, grid sizes) and its
derived numbers; the fields, the conserved quantities at any section, the surface and the
stresses are evaluated on request from the spectral interpolants
(:mod:`capelastic.models.axisymmetric_fields`), also after an HDF5 round trip (the map is stored
as its Chebyshev series, so a state read back evaluates exactly as computed).
"""

from __future__ import annotations

import json

import attrs
import numpy as np

from ..errors import CheckpointError
from .base import Result, finite_or_raise

__all__ = ["AxisymmetricState", "AxisymmetricSelectedState"]


@attrs.define(eq=False, kw_only=True, slots=False)  # slots=False: the rebuilt cell is cached
class AxisymmetricState(Result):
    r"""A periodic equilibrium of the full axisymmetric thread, mirror-symmetric about the bead
    centre (z = 0) and the neck (z = L/2), with the cylinder's volume.

    Attributes
    ----------
    alpha : float
    wavelength : float
        Period L (reference = current, units h0).
    r_min, r_max : float
        Current surface radius at the neck plane and at the bead centre (units h0).
    volume : float
        Volume per period, units :math:`\pi h_0^3` (equal to L for the cylinder's volume);
        ``volume_error`` is ``volume - L`` (rounding: exact by construction).
    sphericity : float
        :math:`\kappa r_{max}/2` at the bead top (1 for a sphere).
    Tbar, Kbar : float
        Means over the cell of the tension of ``genT`` on current sections (normalisation of
        ``nd_T``, comparable with the slender Tbar) and the Eshelby invariant of ``eshelby`` on
        reference sections (normalisation of ``barK``, comparable with the slender pbar).
    Tbar_spread, Kbar_spread : float
        max - min of those along the cell: a posteriori error indicators (0 for the exact state).
    Tbar_material_spread : float
        The same for the force through material sections (rounding by construction: a check).
    p_axis_bead, p_axis_neck : float
        Pressure on the axis at the bead and neck planes (units mu).
    error_estimate : float
        ``max(Tbar_spread, Kbar_spread)``; measured to bound the errors of r_min, r_max, Tbar and
        Kbar against an independent reference (docs/axisymmetric.md).
    tolerance : float
        What was asked for (error_estimate <= tolerance).
    n, N, p_cut : int
        Grid: radial nodes, axial nodes 0..N, truncated pressure modes.
    map_coefficients : ndarray
        Chebyshev series of the axial map :math:`\mathcal Z(s)`.
    unknowns : ndarray
        The discrete solution ``[b, w, p]`` (:class:`~capelastic.models.axisymmetric_cell.AxisymmetricCell`).
    z_sections, T_of_z, Z_sections, K_of_Z : ndarray
        The sections (current positions of the surface nodes and the neck; reference positions of
        the nodes and the neck) and the values of T and K there.
    history : list
        Per level (coarse, target, refinements): grid, method, Newton iterations and final merit.
    slender : dict
        The slender state of the same period used as initial guess (h_min, h_max, Tbar, pbar).
    time : float
        Wall time of the full solve (s), the slender guess included.
    """

    KIND = "axisymmetric-periodic-state"
    UNITS = {"wavelength": "h0", "r_min": "h0", "r_max": "h0", "volume": "pi h0^3", "Tbar": "pi gamma h0",
             "Kbar": "gamma/h0", "p_axis_bead": "mu", "p_axis_neck": "mu", "z_sections": "h0", "Z_sections": "h0",
             "T_of_z": "pi gamma h0", "K_of_Z": "gamma/h0", "time": "s"}
    TRANSIENT = ("model",)

    alpha: float
    wavelength: float
    r_min: float
    r_max: float
    volume: float
    volume_error: float
    sphericity: float
    Tbar: float
    Kbar: float
    Tbar_spread: float
    Kbar_spread: float
    Tbar_material_spread: float
    p_axis_bead: float
    p_axis_neck: float
    error_estimate: float
    tolerance: float
    n: int
    N: int
    p_cut: int
    map_coefficients: np.ndarray
    unknowns: np.ndarray
    z_sections: np.ndarray
    T_of_z: np.ndarray
    Z_sections: np.ndarray
    K_of_Z: np.ndarray
    history: list = attrs.field(factory=list)
    slender: dict = attrs.field(factory=dict)
    time: float = float("nan")
    model: object = attrs.field(default=None, repr=False)

    # ------------------------------------------------------------------ the discrete state
    @property
    def cell(self):
        """The discrete cell of this state (rebuilt on first use)."""
        c = self.__dict__.get("_cell")
        if c is None:
            from ..models.axisymmetric_cell import AxisymmetricCell
            from ..models.axisymmetric_grid import AxialMap

            c = AxisymmetricCell(self.model, AxialMap(self.wavelength, self.map_coefficients), self.n, self.N,
                                 p_cut=self.p_cut)
            self.__dict__["_cell"] = c
        return c

    def tension(self, z) -> np.ndarray:
        r""":math:`\bar T` (``genT``, normalisation of ``nd_T``) on the current cross-sections z
        (folded into the half cell by the symmetries); constant along an exact state."""
        from ..models.axisymmetric_fields import tension

        return tension(self.cell, self.unknowns, self._fold(z))

    def eshelby(self, Z) -> np.ndarray:
        r""":math:`\bar K` (``eshelby``, normalisation of ``barK``) on the reference cross-sections Z."""
        from ..models.axisymmetric_fields import eshelby

        return eshelby(self.cell, self.unknowns, self._fold(Z))[0]

    def _fold(self, z):
        L = self.wavelength
        zr = np.mod(np.asarray(z, dtype=float), L)
        return np.minimum(zr, L - zr)

    def surface(self, n_points: int = 401):
        """(z, h): the free surface over one period, bead centre at z = 0 (n_points >= 3)."""
        from ..models.axisymmetric_fields import FieldEvaluator

        if int(n_points) < 3:
            raise ValueError(f"n_points={n_points!r} is outside the admissible range n_points >= 3")
        half = (int(n_points) + 1) // 2
        fs = FieldEvaluator(self.cell, self.unknowns, t=[1.0])
        pr = fs.primitives(np.linspace(0, np.pi, half)[None, :])
        z, h = pr["z"][0], np.sqrt(2 * pr["b"][0])
        zz = np.concatenate([z, self.wavelength - z[-2::-1]])
        hh = np.concatenate([h, h[-2::-1]])
        return zz[:n_points], hh[:n_points]

    def h(self, z) -> np.ndarray:
        """Surface radius at the current positions z (units h0), from the spectral interpolant."""
        from ..models.axisymmetric_fields import FieldEvaluator

        zf = np.atleast_1d(self._fold(z))
        fs = FieldEvaluator(self.cell, self.unknowns, t=[1.0])
        pr = fs.primitives(fs.solve_z(zf.ravel()))
        out = np.sqrt(2 * pr["b"][0]).reshape(zf.shape)
        return out if np.ndim(z) else float(out[0])

    def fields(self, n_r: int = 17, n_z: int = 129) -> dict:
        r"""The fields on a plotting grid of the half cell: reference ``R, Z`` (n_r x n_z, the axis
        and the surface included), current ``r, z``, pressure ``p`` (units mu), axial stretch
        :math:`\lambda_z = z_Z` and hoop stretch :math:`r/R`, and the Cauchy stresses
        ``sigma_rr, sigma_zz, sigma_tt, sigma_rz`` (units mu, pressure included)."""
        from ..models.axisymmetric_cell import kinematics
        from ..models.axisymmetric_fields import FieldEvaluator

        R = np.linspace(0.0, 1.0, int(n_r))
        t = R**2
        cell = self.cell
        s = np.tile(np.linspace(0, np.pi, int(n_z)), (len(t), 1))
        fe = FieldEvaluator(cell, self.unknowns, t=t)
        pr = fe.primitives(s)
        F = kinematics(pr["b"], pr["bt"], pr["bs"], pr["zt"], pr["zs"], t[:, None], pr["Zp"], order=0)
        P, _ = cell.model.constitutive(F.reshape(5, -1))
        P = P.reshape(F.shape)
        J = F[4] * (F[0] * F[3] - F[1] * F[2])
        p = pr["p"]
        # sigma = (P F^T)/J - p I for the components (rows r, theta, z; columns R, Theta, Z)
        s_rr = (P[0] * F[0] + P[1] * F[1]) / J - p
        s_zz = (P[2] * F[2] + P[3] * F[3]) / J - p
        s_rz = (P[0] * F[2] + P[1] * F[3]) / J
        s_tt = P[4] * F[4] / J - p
        r = np.sqrt(2 * pr["b"]) * R[:, None]
        return dict(R=np.broadcast_to(R[:, None], s.shape).copy(), Z=pr["Z"], r=r, z=pr["z"], p=p, stretch_z=F[3],
                    stretch_hoop=F[4], J=J, sigma_rr=s_rr, sigma_zz=s_zz, sigma_tt=s_tt, sigma_rz=s_rz)

    @property
    def spreads(self) -> dict:
        return {"Tbar": self.Tbar_spread, "Kbar": self.Kbar_spread, "Tbar_material": self.Tbar_material_spread}

    # ------------------------------------------------------------------ output
    def to_dict(self) -> dict:
        d = super().to_dict()
        d.pop("parameters", None)
        d["slender"] = dict(self.slender)
        return d

    def plot(self, ax=None, n_points: int = 801, **kw):
        """The free surface (both sides of the axis) over one period; returns (fig, ax)."""
        from .base import plot_outline

        z, h = self.surface(n_points)
        return plot_outline(ax, z, h, r"$z/h_0$", r"$r/h_0$", figsize=(8, 2.5), **kw)

    def _write_extra(self, g) -> None:
        from .profile import _energy_record

        g.attrs["energy"] = json.dumps(_energy_record(self.model))

    @classmethod
    def _read_extra(cls, g, kw, material, params) -> dict:
        from ..models import AxisymmetricModel
        from .profile import _energy_from_record

        energy = _energy_from_record(json.loads(g.attrs["energy"]), g)
        kw["n"], kw["N"], kw["p_cut"] = int(kw["n"]), int(kw["N"]), int(kw["p_cut"])
        return {"model": AxisymmetricModel(energy, alpha=float(params["alpha"]))}

    def _validate_read(self, path) -> None:
        for k in ("alpha", "wavelength", "r_min", "r_max", "Tbar", "Kbar", "error_estimate"):
            finite_or_raise(k, getattr(self, k), path)
        if not (3 <= self.n <= 64 and 2 <= self.N <= 4096 and 0 <= self.p_cut < self.N):
            raise CheckpointError(f"{path}: grid n={self.n}, N={self.N}, p_cut={self.p_cut} out of range")
        size = (self.n - 1) * (self.N + 1) + self.n * self.N + (self.n - 1) * (self.N + 1 - self.p_cut)
        if self.unknowns.shape != (size,) or not np.all(np.isfinite(self.unknowns)):
            raise CheckpointError(f"{path}: unknowns have shape {self.unknowns.shape}, expected ({size},), or are "
                                  "not finite")
        c = self.map_coefficients
        if c.ndim != 1 or c.size < 2 or not np.all(np.isfinite(c)):
            raise CheckpointError(f"{path}: map coefficients of shape {c.shape} are not a finite series")


@attrs.define(eq=False, kw_only=True, slots=False)
class AxisymmetricSelectedState(AxisymmetricState):
    r"""The full-model counterpart of :class:`~capelastic.results.selection.SelectedState`: the
    :class:`AxisymmetricState` at the full model's fastest-growing wavelength :math:`2\pi/q^*`.

    Attributes
    ----------
    Oh : float
    q, omega : float
        Fastest-growing wavenumber of the full model and its growth rate.
    """

    KIND = "axisymmetric-selected-state"

    Oh: float
    q: float
    omega: float

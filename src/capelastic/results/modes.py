"""Linear-stability results: fastest-growing modes, numerical spectra and eigenfunctions."""

from __future__ import annotations


import attrs
import numpy as np

from .base import Result


@attrs.define(eq=False, kw_only=True, frozen=True)
class FastestMode(Result):
    """Fastest-growing mode of a uniform thread (``eq:star``, generalised).

    Attributes
    ----------
    q : float
        Wavenumber :math:`q^*` of maximal growth (units :math:`1/h_0`).
    omega : float
        Its growth rate :math:`\\omega^*` (units :math:`\\sqrt{\\gamma/\\rho h_0^3}`).
    q_m : float
        Cut-off :math:`q_m`: unstable band :math:`0 < q < q_m`.
    wavelength : float
        :math:`2\\pi/q^*`.
    Oh, alpha, base_radius : float
        Inputs (base radius 1 for the full model).
    model : str
        ``"slender"`` or ``"axisymmetric"``.
    """

    KIND = "fastest-mode"

    q: float
    omega: float
    q_m: float
    wavelength: float
    Oh: float
    alpha: float
    base_radius: float = 1.0
    model: str = "slender"

    def to_dict(self) -> dict:
        return {k: getattr(self, k) for k in self.field_names()}


@attrs.define(eq=False, kw_only=True, frozen=True)
class LinearSpectrum(Result):
    """Numerical eigenvalues of the discretised linearised slender dynamics.

    Attributes
    ----------
    q, Oh : float
        Wavenumber and Ohnesorge number.
    omega : float
        Growth rate of the unstable branch at wavenumber q (Richardson-extrapolated in the grid).
    omega_n : ndarray
        The same on each grid of ``ns`` (before extrapolation).
    ns : ndarray
        Cells per wavelength of the grids.
    eigenvalues : ndarray (complex)
        All eigenvalues on the finest grid.
    order : float
        Observed convergence order of ``omega_n`` (polyfit; 2 expected).
    """

    KIND = "linear-spectrum"

    q: float
    Oh: float
    omega: float
    omega_n: np.ndarray
    ns: np.ndarray
    eigenvalues: np.ndarray
    order: float


@attrs.define(eq=False, kw_only=True)
class AxisymmetricMode(Result):
    r"""Eigenfunctions of one mode across the radius (on the collocation grid, ``r[0] = 1``).

    :math:`u_r = U\cos qz`, :math:`u_z = W\sin qz`, :math:`p = P\cos qz` (times :math:`e^{\omega t}`),
    velocity :math:`V = \omega U`, total stresses :math:`T_{rr}` (cos) and :math:`T_{rz}` (sin);
    normalised to a unit surface displacement :math:`\eta = U(1) = 1`.
    """

    KIND = "axisymmetric-mode"

    q: float
    omega: complex
    r: np.ndarray
    U: np.ndarray
    W: np.ndarray
    P: np.ndarray
    Vr: np.ndarray
    Vz: np.ndarray
    Trr: np.ndarray
    Trz: np.ndarray
    n: int

    def at(self, r_new) -> dict:
        """Spectral interpolation of every field to radii ``r_new`` (parity respected)."""
        from ..numerics.chebyshev import radial_grid

        g = radial_grid(self.n)
        par = {"U": "odd", "W": "even", "P": "even", "Vr": "odd", "Vz": "even", "Trr": "even", "Trz": "odd"}
        return {k: g.interpolate(getattr(self, k), p, r_new) for k, p in par.items()}



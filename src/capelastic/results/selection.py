"""Periodic equilibria of the slender model: the state of a given period and the dynamically
selected one (period 2 pi / q*)."""

from __future__ import annotations

import attrs

from .base import Result


@attrs.define(eq=False, kw_only=True)
class PeriodicState(Result):
    r"""The periodic slender equilibrium of a given period holding the cylinder's volume.

    Attributes
    ----------
    alpha : float
    wavelength : float
        Period :math:`L` (units h0).
    pbar, Tbar : float
        Constants of the profile (``nd_P``, ``nd_T``).
    h_min, h_max : float
        String and bead (or cylinder) radii.
    sphericity : float
        :math:`\kappa h_{max}/2` at the top of the bead.
    log_eps : float
        :math:`\log(\bar T - T_u(h_{string}))`, the exponentially small tension excess of the string.
    regime : str
        ``"bead"``, ``"coas"`` or ``"newton"`` (see :mod:`capelastic.solvers.slender.selection`).
    volume_error, wavelength_error : float
        Relative errors of volume and period of the returned profile.
    error_estimate : float
        A posteriori bound on the quadrature error of the profile in z.
    tolerance : float
        What was asked for: the error estimate and the volume and period errors are below it.
    profile : Profile
        One period of the state, :math:`h_{min}` at z = 0.
    """

    KIND = "slender-periodic-state"
    UNITS = {"wavelength": "h0", "h_min": "h0", "h_max": "h0", "pbar": "gamma/h0", "Tbar": "pi gamma h0"}

    alpha: float
    wavelength: float
    pbar: float
    Tbar: float
    h_min: float
    h_max: float
    sphericity: float
    log_eps: float
    regime: str
    volume_error: float
    wavelength_error: float
    error_estimate: float = float("nan")
    tolerance: float = float("nan")
    profile: object = None

    def to_dict(self) -> dict:
        d = super().to_dict()
        d.pop("parameters", None)
        return d


@attrs.define(eq=False, kw_only=True)
class SelectedState(PeriodicState):
    r"""The dynamically selected periodic equilibrium (paper, "Selection of bead size"): the
    :class:`PeriodicState` at the fastest-growing wavelength :math:`\lambda^* = 2\pi/q^*`.

    Attributes
    ----------
    Oh : float
        Ohnesorge number of the selection.
    q, omega : float
        Fastest-growing wavenumber and its growth rate.
    """

    KIND = "slender-selected-state"

    Oh: float
    q: float
    omega: float

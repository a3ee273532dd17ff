"""Built-in constitutive laws (all in units of the initial shear modulus mu)."""

from __future__ import annotations

import math

import attrs
from sympy.codegen.cfunctions import log1p

from ._base import Material


@attrs.define(frozen=True)
class NeoHookean(Material):
    r"""Neo-Hookean solid, :math:`W = (I_1 - 3)/2` (the paper's law)."""

    name = "neo-hookean"

    def strain_energy(self, I1, I2):
        return (I1 - 3) / 2


@attrs.define(frozen=True)
class Gent(Material):
    r"""Gent solid with finite extensibility,

    .. math:: W = -\frac{J_m}{2} \log\left(1 - \frac{I_1 - 3}{J_m}\right),

    written with ``log1p`` (the naive log loses ~1e-3 relative accuracy near ``I1 = 3`` at large
    ``Jm``).  Admissible while ``I1 - 3 < Jm``; tends to neo-Hookean as ``Jm -> inf``.

    Parameters
    ----------
    Jm : float
        Locking parameter, ``0 < Jm < inf``.
    """

    name = "gent"
    Jm: float = 10.0

    def strain_energy(self, I1, I2, Jm):
        # sympy keeps log1p as a function: the printer emits math.log1p (accurate near I1 = 3).
        return -(Jm / 2) * log1p(-(I1 - 3) / Jm)

    def domain(self, I1, I2, Jm):
        return Jm - (I1 - 3)

    def check_parameters(self):
        Jm = float(self.Jm)
        if not (math.isfinite(Jm) and Jm > 0):
            raise ValueError(f"Gent: Jm={self.Jm!r} is outside the admissible range 0 < Jm < inf")


@attrs.define(frozen=True)
class MooneyRivlin(Material):
    r"""Mooney-Rivlin solid,

    .. math:: W = \frac{1}{2(1+\beta)}\left[(I_1 - 3) + \beta (I_2 - 3)\right],

    with the modulus ratio :math:`\beta = C_2/C_1 \ge 0` (``ratio``); ``ratio = 0`` is
    neo-Hookean.  Normalised to unit initial shear modulus.
    """

    name = "mooney-rivlin"
    ratio: float = 0.5

    def strain_energy(self, I1, I2, ratio):
        return ((I1 - 3) + ratio * (I2 - 3)) / (2 * (1 + ratio))

    def check_parameters(self):
        r = float(self.ratio)
        if not (math.isfinite(r) and r >= 0):
            raise ValueError(f"MooneyRivlin: ratio={self.ratio!r} is outside the admissible range 0 <= ratio < inf")

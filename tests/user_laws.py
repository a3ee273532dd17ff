"""User-defined laws for the tests (importable as ``user_laws`` when tests/ is on the path)."""

import attrs
import sympy as sp

import capelastic as ce


@attrs.define(frozen=True)
class Yeoh(ce.Material):
    """Yeoh-type law W = (I1 - 3)/2 + c2 (I1 - 3)^2 (unit initial shear modulus)."""

    c2: float = 0.05

    def strain_energy(self, I1, I2, c2):
        return (I1 - 3) / 2 + c2 * (I1 - 3) ** 2


@attrs.frozen
class ScaledSurface(ce.SurfaceEnergy):
    """A surface energy whose density is 1.1 times the standard one."""

    def area_density(self, gamma=1):
        return sp.Rational(11, 10) * gamma

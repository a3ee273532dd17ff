"""Materials: strain-energy densities W(I1, I2) in units of the initial shear modulus."""

from ._base import I1, I2, Material, material_from_dict, registered_materials
from ._kinematics import axisymmetric_gradient, stresses
from ._laws import Gent, MooneyRivlin, NeoHookean, material_from_cli

__all__ = [
    "I1", "I2", "Material", "NeoHookean", "Gent", "MooneyRivlin", "material_from_dict",
    "material_from_cli", "registered_materials", "stresses", "axisymmetric_gradient",
]

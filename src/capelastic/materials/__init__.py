"""Materials: strain-energy densities W(I1, I2) in units of the initial shear modulus."""

from ._base import I1, I2, Material, load_material, material_class, material_from_dict, registered_materials
from ._kinematics import axisymmetric_gradient, stresses
from ._laws import Gent, MooneyRivlin, NeoHookean

__all__ = [
    "I1", "I2", "Material", "NeoHookean", "Gent", "MooneyRivlin", "material_from_dict", "load_material",
    "material_class", "registered_materials", "stresses", "axisymmetric_gradient",
]

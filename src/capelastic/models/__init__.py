"""Models: the slender thread h(z) and the full axisymmetric problem (physics only, no solvers)."""

from .axisymmetric import AxisymmetricModel
from .base import Model, Physics
from .slender import SlenderModel

__all__ = ["Model", "Physics", "SlenderModel", "AxisymmetricModel"]

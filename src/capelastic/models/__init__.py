"""Models: the slender thread h(z) and (later) the full axisymmetric problem."""

from ._slender import SlenderModel, check_alpha, register_kernel_kind

__all__ = ["SlenderModel", "check_alpha", "register_kernel_kind"]

"""Code generation: sympy expressions -> cached numba ``cfunc`` kernels with a checked contract.

See :mod:`capelastic.codegen.abi` (calling convention), :mod:`~capelastic.codegen.render`
(printing), :mod:`~capelastic.codegen.cache` (the on-disk cache) and
:mod:`~capelastic.codegen.contract` (kernel tables checked before compiled code runs).
"""

from .cache import EVENTS, cache_clear, cache_dir, cache_info, kernel_module, source_digest
from .contract import BoundKernel, KernelSet, Layout
from .render import Kernel, render_kernels

__all__ = ["EVENTS", "Kernel", "KernelSet", "BoundKernel", "Layout", "cache_clear", "cache_dir", "cache_info",
           "kernel_module", "render_kernels", "source_digest"]

"""Code generation: sympy expressions -> cached numba kernel modules."""

from ._build import (EVENTS, Kernel, cache_clear, cache_dir, cache_info, kernel_module, render_kernels,
                     template_source)

__all__ = ["EVENTS", "Kernel", "cache_clear", "cache_dir", "cache_info", "kernel_module", "render_kernels",
           "template_source"]

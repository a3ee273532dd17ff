"""sympy -> Python/numba source printer.

Small integer powers become products (exact and faster than ``pow`` in numba), square roots
``math.sqrt``; ``log1p`` and the other functions of :mod:`math` print as such (sympy keeps
``log1p`` as a function, so Gent's energy stays accurate near the reference state).
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter


class KernelPrinter(PythonCodePrinter):
    def __init__(self):
        super().__init__({"fully_qualified_modules": True, "standard": "python3"})

    def _print_Pow(self, expr, rational=False):
        b, e = expr.as_base_exp()
        if e.is_Integer and 1 < abs(int(e)) <= 4:
            base = self.parenthesize(b, 100)
            prod = "*".join([base] * abs(int(e)))
            return f"({prod})" if e > 0 else f"(1.0/({prod}))"
        if e == sp.S.Half:
            return f"math.sqrt({self._print(b)})"
        if e.is_Rational and e.q == 2 and abs(e.p) <= 9:
            # half-integer powers: products of sqrt (exact to rounding, no pow call)
            p = abs(int(e.p))
            base = self.parenthesize(b, 100)
            prod = "*".join([base] * (p // 2) + [f"math.sqrt({self._print(b)})"])
            return f"({prod})" if e > 0 else f"(1.0/({prod}))"
        return super()._print_Pow(expr, rational=rational)


def doprint(expr) -> str:
    return KernelPrinter().doprint(expr)

"""Validation of the dimensionless groups shared by every model and solver.

Each check returns the value as a float or raises ValueError naming the parameter, its value and the
admissible range.
"""

from __future__ import annotations

import math


def check_alpha(alpha, *, allow_inf: bool = False) -> float:
    """Elastocapillary number alpha = gamma/(mu h0): 0 < alpha < inf (or <= inf: the liquid)."""
    rng = "0 < alpha <= inf" if allow_inf else "0 < alpha < inf"
    try:
        a = float(alpha)
    except (TypeError, ValueError):
        raise ValueError(f"alpha={alpha!r} must be a real number, {rng}") from None
    if math.isnan(a) or a <= 0 or (math.isinf(a) and not allow_inf):
        raise ValueError(f"alpha={alpha!r} is outside the admissible range {rng}")
    return a


def check_Oh(Oh) -> float:
    """Ohnesorge number Oh = eta/sqrt(rho gamma h0): 0 <= Oh < inf."""
    try:
        o = float(Oh)
    except (TypeError, ValueError):
        raise ValueError(f"Oh={Oh!r} must be a real number, 0 <= Oh < inf") from None
    if not (math.isfinite(o) and o >= 0):
        raise ValueError(f"Oh={Oh!r} is outside the admissible range 0 <= Oh < inf")
    return o


def check_range(name: str, value, lo=None, hi=None, *, lo_open=True, hi_open=True) -> float:
    """A float parameter checked against its admissible range; ValueError naming all three."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r} must be a real number") from None
    ok = math.isfinite(v)
    if ok and lo is not None:
        ok = v > lo if lo_open else v >= lo
    if ok and hi is not None:
        ok = v < hi if hi_open else v <= hi
    if not ok:
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        raise ValueError(f"{name}={value!r} is outside the admissible range {lo_s} {'<' if lo_open else '<='} {name} "
                         f"{'<' if hi_open else '<='} {hi_s}")
    return v


def check_integer(name: str, value, minimum: int, what: str = "", maximum: int | None = None) -> int:
    """An integer parameter in [minimum, maximum]; ValueError naming it, its value and the range."""
    label = f"{name}={value!r}" + (f" ({what})" if what else "")
    rng = f"an integer >= {minimum}" if maximum is None else f"an integer {minimum} <= {name} <= {maximum}"
    try:
        iv = int(value)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{label} must be {rng}") from None
    if isinstance(value, bool) or iv != value or iv < minimum or (maximum is not None and iv > maximum):
        raise ValueError(f"{label} is outside the admissible range: {rng}")
    return iv


def real_number(name: str, value) -> float:
    """A real number (int or float, not bool, complex, None or a sequence) as a float; ValueError
    naming the parameter otherwise.  NaN and inf pass: the caller checks the range."""
    import numbers

    import numpy as np

    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.ndarray)) or \
            (isinstance(value, np.ndarray) and (value.ndim != 0 or value.dtype.kind not in "iuf")):
        raise ValueError(f"{name}={value!r} must be a real number")
    return float(value)


def real_array(name: str, value):
    """Real numbers (a number or an array-like of them) as a float array; ValueError naming the
    parameter for complex, boolean, None or non-numeric input."""
    import numpy as np

    try:
        a = np.asarray(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r} must be real numbers") from None
    if a.dtype.kind not in "iuf":
        raise ValueError(f"{name}={value!r} must be real numbers")
    return a.astype(float)

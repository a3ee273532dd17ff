"""Solver-side memoisation: results keyed by a model's identity (:attr:`Model.key`), bounded.

Solvers never write into a model; they keep what they have computed here, so that repeated
questions (the coexistence pair asked by every profile of a sweep, the critical point of a material
asked at every alpha) cost a dict lookup.
"""

from __future__ import annotations

from collections import OrderedDict


class Memo:
    """A bounded least-recently-used mapping ``key -> value``."""

    def __init__(self, maxsize: int = 256):
        self.maxsize = int(maxsize)
        self._d: OrderedDict = OrderedDict()

    def get(self, key, compute):
        """The value for ``key``, computed by ``compute()`` on a miss."""
        d = self._d
        if key in d:
            d.move_to_end(key)
            return d[key]
        value = compute()
        d[key] = value
        if len(d) > self.maxsize:
            d.popitem(last=False)
        return value

    def clear(self) -> None:
        self._d.clear()

    def __len__(self) -> int:
        return len(self._d)

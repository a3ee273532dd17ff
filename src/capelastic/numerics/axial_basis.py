r"""What the nodal axial bases share: a series basis with its Vandermonde matrix at the nodes.

:class:`~capelastic.numerics.lobatto.LobattoGrid` (Legendre polynomials) and
:class:`~capelastic.numerics.fourier.PeriodicGrid` (the full trigonometric basis) hold every field
as values at all their nodes, ``f = V c`` with an invertible Vandermonde matrix ``V`` (nodes x
modes, modes ordered by degree): the transforms, the pressure modes (the first ``Np`` basis
functions) and the discrete map's metric series follow from ``V`` alone.  A subclass sets ``_V``,
``_Vinv``, ``even_nodes``, ``odd_nodes`` and defines ``full_even``, ``full_odd`` (the values at every
node from those of the unknowns) and ``evaluate`` (the series off the nodes).
"""

from __future__ import annotations

import numpy as np

__all__ = ["VandermondeBasis"]


class VandermondeBasis:
    """Transforms of a nodal series basis (see the module docstring)."""

    def series(self, full):
        """Coefficients (axis 0, by degree) of values at every node (axis 0)."""
        return np.tensordot(self._Vinv, np.asarray(full, dtype=float), axes=(1, 0))

    nodal_series = series

    def even_series(self, vals, end=0.0):
        """Coefficients (axis 0) of the b interpolant of values at ``even_nodes`` (axis 0); ``end``
        is the value of a clamped end node (1/2 for positions, 0 for rates), if the grid has one."""
        return self.series(np.moveaxis(self.full_even(np.moveaxis(np.asarray(vals, float), 0, -1), end), -1, 0))

    def odd_series(self, vals):
        """Coefficients (axis 0) of the w interpolant of values at ``odd_nodes`` (axis 0)."""
        return self.series(np.moveaxis(self.full_odd(np.moveaxis(np.asarray(vals, float), 0, -1)), -1, 0))

    def even_values(self, coefficients):
        """Values at ``even_nodes`` (axis 0) of a series (coefficients along axis 0)."""
        return np.tensordot(self._V[self.even_nodes], coefficients, axes=(1, 0))

    def odd_values(self, coefficients):
        return np.tensordot(self._V[self.odd_nodes], coefficients, axes=(1, 0))

    def pressure_values(self, Np: int):
        """Values at the nodes of the first Np basis functions (the pressure modes), (nodes, Np)."""
        return self._V[:, :Np].copy()

    def pressure_coefficients(self, nodal, Np: int):
        """The first Np coefficients (axis 0) of nodal pressure values (axis 0)."""
        return self.series(nodal)[:Np]

    def metric_series(self, dZk):
        """Coefficients of the interpolant of the nodal metric (its integral is the discrete map)."""
        return self.series(dZk)

    def map_dZ(self, coefficients, s, derivative: int = 0):
        return self.evaluate(coefficients, s, derivative)

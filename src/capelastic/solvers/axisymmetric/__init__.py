"""Solvers of the full axisymmetric model: linear stability (collocation and the exact relation),
nonlinear equilibria."""

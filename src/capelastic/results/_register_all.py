"""Import every result module so that :func:`capelastic.results.read_result` knows every kind."""

from . import axisymmetric, axisymmetric_evolution, evolution, modes, phase_map, profile, selection, sweep, uniform  # noqa: F401

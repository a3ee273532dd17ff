"""Import every result module so that :func:`capelastic.results.read_result` knows every kind."""

from . import evolution, modes, phase_map, profile, selection, sweep, uniform  # noqa: F401

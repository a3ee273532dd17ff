"""Import every result module so that :func:`capelastic.results.read_result` knows every kind."""

from . import evolution, modes, profile, selection, uniform  # noqa: F401

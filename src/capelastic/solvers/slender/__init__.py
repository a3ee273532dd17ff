"""Solvers of the slender model: coexistence, profiles, selection, dispersion, time stepping."""

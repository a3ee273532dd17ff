"""Solvers: equilibria (coexistence, profiles), dynamics, eigenproblems."""

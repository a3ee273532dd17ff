"""CLI commands, one module each (discovered by :mod:`capelastic.cli`)."""

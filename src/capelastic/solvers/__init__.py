"""Solvers (the physics drivers), one folder per model; generic numerics live in
:mod:`capelastic.numerics`.  Solvers talk to models only through kernels and model methods, and keep
their memoised results in :mod:`capelastic.solvers.memo` (never in a model)."""

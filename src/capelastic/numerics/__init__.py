"""Shared numerics, generic over models and materials (one of each).

* :mod:`~capelastic.numerics.newton` -- damped Newton with line search, convergence reason and
  history;
* :mod:`~capelastic.numerics.continuation` -- natural and pseudo-arclength continuation in any
  named parameter;
* :mod:`~capelastic.numerics.bdf2` -- the variable-step BDF2 controller for ``M y' = f(y)``
  (diagonal, possibly singular M) with a pluggable linear solver, run compiled (problem callbacks
  as cfunc addresses) or interpreted (Python callables);
* :mod:`~capelastic.numerics.banded` -- band LU (numba); :mod:`~capelastic.numerics.linear` --
  the linear-solver interface (band, dense, scipy sparse LU);
* :mod:`~capelastic.numerics.eigen` -- dense QZ with infinite-eigenvalue filtering, Newton
  refinement, eigenvalue tracking, sparse shift-invert;
* :mod:`~capelastic.numerics.roots` -- bracketed roots (Brent) in compiled code, on callbacks;
* :mod:`~capelastic.numerics.quadrature` -- the singularity-adapted profile quadrature;
* :mod:`~capelastic.numerics.chebyshev` -- Chebyshev points, differentiation, parity grids.

The compiled modules are ordinary numba modules (``cache=True``), compiled once per installation:
materials enter only through kernel tables (:mod:`capelastic.codegen.abi`).
"""

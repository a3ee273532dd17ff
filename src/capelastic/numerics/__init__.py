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
* :mod:`~capelastic.numerics.chebyshev` -- Chebyshev points, differentiation, parity grids;
* :mod:`~capelastic.numerics.polynomials` -- Gauss rules on [0, 1], Lagrange matrices, Chebyshev
  series of smooth functions and their monotone inverses;
* :mod:`~capelastic.numerics.fourier` -- the mirror-folded Fourier grid (cosine/sine fields between
  two mirror planes);
* :mod:`~capelastic.numerics.series_kernels` -- compiled Clenshaw (Chebyshev) and unit-circle
  Horner (Fourier) evaluation of long series at many points, for the axial map rebuilds;
* :mod:`~capelastic.numerics.pseudo_transient` -- damped Newton with a stretch limiter and chord
  steps, pseudo-transient continuation (for large dense systems with an admissible set).

The compiled modules are ordinary numba modules (``cache=True``), compiled once per installation:
materials enter only through kernel tables (:mod:`capelastic.codegen.abi`).
"""

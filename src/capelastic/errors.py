"""Exceptions of capelastic.  Bad input raises ValueError (or a subclass of it) that names the
parameter, its value and the admissible range; a solver that fails raises ConvergenceError with
its diagnostics."""


class CapelasticError(Exception):
    """Base class of capelastic's own exceptions."""


class MaterialError(CapelasticError, ValueError):
    """A material definition that violates the framework's requirements (normalisation, ...)."""


class AdmissibilityError(CapelasticError, ValueError):
    """A state outside the material's domain (e.g. a Gent stretch beyond locking)."""


class NoSolutionError(CapelasticError, ValueError):
    """Parameters for which the requested state does not exist (e.g. alpha below alpha_c)."""


class ConvergenceError(CapelasticError, RuntimeError):
    """An iterative solver that did not converge; ``diagnostics`` holds its history."""

    def __init__(self, message: str, diagnostics: dict | None = None):
        super().__init__(message)
        self.diagnostics = diagnostics or {}


class CheckpointError(CapelasticError, ValueError):
    """A corrupt, foreign or incompatible checkpoint / result file."""


class KernelContractError(CapelasticError, TypeError):
    """Generated kernels that do not match what a generic compiled routine expects (a missing
    kernel, another ABI or arity); raised before any compiled code runs."""

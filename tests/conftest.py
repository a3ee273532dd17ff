import os
import tempfile

import pytest
from hypothesis import settings

# The default run is reproducible (derandomize: the same examples on every machine, so CI's verdict
# is the local one); CAPELASTIC_HYPOTHESIS=explore pytest [-m slow] draws new examples each run,
# which is where new counterexamples come from (Gent Jm = 3516.97 was found that way).
settings.register_profile("ce", deadline=None, print_blob=True, derandomize=True)
settings.register_profile("explore", deadline=None, print_blob=True)
settings.load_profile(os.environ.get("CAPELASTIC_HYPOTHESIS", "ce"))

# The default run is spread over the cores by pytest-xdist (pyproject's addopts): one BLAS thread per
# worker, so that two workers on two cores do not run four threads between them.
# (The variables hold where numpy is not yet loaded, threadpoolctl where it is.)
if os.environ.get("PYTEST_XDIST_WORKER"):
    for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[_var] = "1"  # also over a value set outside: scipy loads its own OpenBLAS later
    import numpy  # noqa: F401  (loads BLAS, so that the limit below finds it)
    import scipy.linalg  # noqa: F401  (scipy's OpenBLAS too)
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)

# One kernel cache per test session: tests see cold-then-warm behaviour and never touch the user's.
if "CAPELASTIC_CACHE_DIR" not in os.environ:
    os.environ["CAPELASTIC_CACHE_DIR"] = tempfile.mkdtemp(prefix="capelastic-cache-")


def _on_kth_call(monkeypatch, name: str, k: int, action):
    """Replace ``capelastic.numerics.bdf2.<name>`` by a wrapper whose k-th call returns
    ``action()`` instead of stepping; returns the function that restores the real stepper."""
    from capelastic.numerics import bdf2

    real, calls = getattr(bdf2, name), [0]

    def wrapped(*a):
        calls[0] += 1
        return action() if calls[0] == k else real(*a)

    monkeypatch.setattr(bdf2, name, wrapped)
    return lambda: monkeypatch.setattr(bdf2, name, real)


@pytest.fixture
def fail_step(monkeypatch):
    """``fail_step(name, k)``: make the time stepper ``capelastic.numerics.bdf2.<name>`` (the one a
    driver calls: ``advance`` or ``advance_compiled``) report a failed step on its k-th call,
    before it steps, so that a run stops with a ConvergenceError at a known state; returns the
    function that restores the real stepper."""
    return lambda name, k: _on_kth_call(monkeypatch, name, k, lambda: (-1, 0))


@pytest.fixture
def interrupt_step(monkeypatch):
    """``interrupt_step(name, k)``: the k-th call of the stepper ``bdf2.<name>`` raises
    KeyboardInterrupt, which stands for a run killed midway (the exception closes the file
    without an end; a real SIGKILL is tested in the slow tests)."""

    def interrupt():
        raise KeyboardInterrupt

    return lambda name, k: _on_kth_call(monkeypatch, name, k, interrupt)


@pytest.fixture
def momentum_log(monkeypatch):
    """A list that receives the total axial momentum of the state each time the full-dynamics
    driver checks its tails (every accepted step): a spy on ``Run.tails``, removed at teardown."""
    from capelastic.solvers.axisymmetric import dynamics as D

    log, real = [], D.Run.tails

    def spy(self, y):
        log.append(self.dyn.axial_momentum(y))
        return real(self, y)

    monkeypatch.setattr(D.Run, "tails", spy)
    return log

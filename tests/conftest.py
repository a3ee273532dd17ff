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

# One kernel cache per test session: tests see cold-then-warm behaviour and never touch the user's.
if "CAPELASTIC_CACHE_DIR" not in os.environ:
    os.environ["CAPELASTIC_CACHE_DIR"] = tempfile.mkdtemp(prefix="capelastic-cache-")


@pytest.fixture
def fail_step(monkeypatch):
    """``fail_step(name, k)``: make the time stepper ``capelastic.numerics.bdf2.<name>`` (the one a
    driver calls: ``advance`` or ``advance_compiled``) report a failed step on its k-th call,
    before it steps, so that a run stops with a ConvergenceError at a known state; returns the
    function that restores the real stepper."""
    from capelastic.numerics import bdf2

    def fail(name: str, k: int):
        real, calls = getattr(bdf2, name), [0]

        def wrapped(*a):
            calls[0] += 1
            return (-1, 0) if calls[0] == k else real(*a)

        monkeypatch.setattr(bdf2, name, wrapped)
        return lambda: monkeypatch.setattr(bdf2, name, real)

    return fail

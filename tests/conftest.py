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

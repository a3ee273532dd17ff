import os
import tempfile

import pytest
from hypothesis import settings

settings.register_profile("ce", deadline=None, print_blob=True)
settings.load_profile("ce")

# One kernel cache per test session: tests see cold-then-warm behaviour and never touch the user's.
if "CAPELASTIC_CACHE_DIR" not in os.environ:
    os.environ["CAPELASTIC_CACHE_DIR"] = tempfile.mkdtemp(prefix="capelastic-cache-")

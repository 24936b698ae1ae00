import os

import pytest
from hypothesis import settings

settings.register_profile("kpdyn", derandomize=True, deadline=None, max_examples=60, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "kpdyn"))

import kpdyn  # noqa: E402


@pytest.fixture(scope="session")
def pentagon():
    return kpdyn.regular_polygon(5)

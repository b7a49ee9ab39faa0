import os

import pytest

os.environ.setdefault("NUMBA_NUM_THREADS", "1")


def pytest_collection_modifyitems(config, items):
    """Skip ``slow`` tests unless a marker expression was given (e.g. ``-m slow``).

    Same default as the main branch's ``addopts = -m 'not slow'``, for runs of this directory
    where that setting is absent.
    """
    if config.getoption("markexpr"):
        return
    skip = pytest.mark.skip(reason="slow (minutes); run with -m slow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)

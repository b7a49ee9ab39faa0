import os
import warnings

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "data")


@pytest.fixture
def rng():
    return np.random.default_rng(20261214)


@pytest.fixture(autouse=True)
def _quiet_estimate_warnings():
    from nolds_sc.results import EstimateWarning

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        yield

"""Tier 5: one contract over every public estimator (extend ESTIMATORS as estimators arrive)."""
import numpy as np
import pytest

from nolds_sc import datasets, lyap_kantz, lyap_rosenstein, lyap_wolf
from nolds_sc.results import LyapunovResult, WolfResult

X = datasets.henon(3000, random_state=0)[:, 0]

# name -> (callable taking the series, result class, minimum-length callable or None)
ESTIMATORS = {
    "rosenstein": (lambda x, **kw: lyap_rosenstein(x, dim=2, theiler=3, max_steps=20, **kw),
                   LyapunovResult),
    "kantz": (lambda x, **kw: lyap_kantz(x, dim=2, theiler=3, max_steps=20, **kw),
              LyapunovResult),
    "wolf": (lambda x, random_state=None: lyap_wolf(x, dim=2, theiler=3), WolfResult),
}


@pytest.fixture(params=sorted(ESTIMATORS))
def estimator(request):
    return ESTIMATORS[request.param]


def test_returns_its_dataclass(estimator):
    fn, cls = estimator
    assert isinstance(fn(X), cls)


def test_rejects_nan(estimator):
    fn, _ = estimator
    x = X.copy()
    x[100] = np.nan
    with pytest.raises(ValueError, match="NaN or infinite value.*index 100"):
        fn(x)


def test_rejects_2d_with_a_clear_message(estimator):
    fn, _ = estimator
    with pytest.raises(ValueError, match="shape|dimensional"):
        fn(np.zeros((10, 10, 2)))


def test_rejects_too_short(estimator):
    fn, _ = estimator
    with pytest.raises(ValueError, match="needs at least"):
        fn(X[:30])


def test_rejects_text(estimator):
    fn, _ = estimator
    with pytest.raises(TypeError, match="numeric"):
        fn(np.array(["a", "b", "c"]))


def test_deterministic(estimator):
    fn, _ = estimator
    a, b = fn(X, random_state=3), fn(X, random_state=3)
    assert a.to_dict() == b.to_dict()


def test_to_dict_round_trips(estimator):
    fn, cls = estimator
    res = fn(X)
    assert cls.from_dict(res.to_dict()).to_dict() == res.to_dict()


def test_records_parameters_and_warnings(estimator):
    fn, _ = estimator
    res = fn(X)
    assert {"dim", "tau", "theiler", "dt"} <= set(res.params)
    assert isinstance(res.warnings, tuple)

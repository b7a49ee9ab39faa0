"""Surrogate test: IAAFT properties, power against chaos, false-positive rate at the nominal level."""
import numpy as np
import pytest

from nolds_sc import datasets
from nolds_sc.surrogates import iaaft, prediction_error, surrogate_test


def test_iaaft_keeps_the_values_and_the_spectrum(rng):
    x = np.cumsum(rng.normal(size=4096)) ** 2  # skewed, correlated
    s = iaaft(x, random_state=1)
    np.testing.assert_array_equal(np.sort(s), np.sort(x))  # exactly the same values
    a, b = np.abs(np.fft.rfft(x)), np.abs(np.fft.rfft(s))
    assert np.linalg.norm(a - b) / np.linalg.norm(a) < 0.05
    assert not np.array_equal(s, x)


def test_iaaft_is_seeded():
    x = datasets.henon(500, random_state=0)[:, 0]
    np.testing.assert_array_equal(iaaft(x, random_state=3), iaaft(x, random_state=3))


def test_p_value_is_the_rank_formula():
    calls = iter([5.0] + [1.0, 2.0, 6.0, 7.0])  # data 5, surrogates 1, 2, 6, 7
    res = surrogate_test(np.arange(100.0) % 7, statistic=lambda v: next(calls), n_surrogates=4)
    assert res.p_value == pytest.approx((1 + 2) / 5)  # two surrogates at least as large
    assert not res.reject
    assert res.warnings  # 4 surrogates cannot reach alpha = 0.05


def test_nan_statistic_is_the_least_extreme():
    vals = iter([float("nan")] + [1.0] * 19)
    assert surrogate_test(np.arange(100.0) % 7, statistic=lambda v: next(vals)).p_value == 1.0
    vals = iter([1.0] + [float("nan")] * 19)
    assert surrogate_test(np.arange(100.0) % 7, statistic=lambda v: next(vals)).p_value == pytest.approx(0.05)


def test_rejects_for_henon_and_lorenz():
    h = surrogate_test(datasets.henon(2000, random_state=1)[:, 0], dim=2, tau=1)
    assert h.reject and h.p_value == pytest.approx(0.05)
    lz = surrogate_test(datasets.lorenz(5000, random_state=1)[:, 0], dim=3, tau=18)
    assert lz.reject and lz.statistic_data < lz.statistic_surrogates.min()


def test_exponent_statistic_rejects_for_henon():
    res = surrogate_test(datasets.henon(3000, random_state=2)[:, 0], statistic="exponent", dim=2, tau=1)
    assert res.reject and np.isfinite(res.statistic_data)


def test_false_positive_rate_for_ar1_is_at_the_nominal_level():
    """20 AR(1) records, 19 surrogates each, alpha = 0.05: expected 1 rejection; 4 or more has
    probability 1.6 % under the null (binomial(20, 0.05)), so allow at most 3."""
    rejections = sum(
        surrogate_test(datasets.ar1(1500, phi=0.9, random_state=seed), dim=3, tau=1,
                       random_state=100 + seed).reject
        for seed in range(20))
    assert rejections <= 3


@pytest.mark.slow  # 20 surrogate tests of 19 surrogates each: 12-15 s
def test_a_surrogate_of_lorenz_is_not_rejected():
    """A surrogate is a realisation of the null; testing it must reject at the nominal rate."""
    x = datasets.lorenz(3000, random_state=4)[:, 0]
    rejections = sum(
        surrogate_test(iaaft(x, random_state=seed), dim=3, tau=18, random_state=200 + seed).reject
        for seed in range(20))
    assert rejections <= 3


def test_prediction_error_is_small_for_determinism_and_one_for_noise(rng):
    assert prediction_error(datasets.henon(3000, random_state=1)[:, 0], dim=2) < 0.1
    assert prediction_error(rng.normal(size=3000), dim=2) > 0.9


def test_bad_inputs():
    with pytest.raises(ValueError, match="constant"):
        surrogate_test(np.ones(100), dim=2)
    with pytest.raises(ValueError, match="unknown surrogate kind"):
        surrogate_test(np.arange(100.0), dim=2, kind="aaft")
    with pytest.raises(ValueError, match="unknown statistic"):
        surrogate_test(np.arange(100.0), statistic="entropy")


def test_fast_length_is_the_largest_11_smooth_length_not_above_n():
    from nolds_sc.surrogates import fast_length

    def smooth(m):
        for p in (2, 3, 5, 7, 11):
            while m % p == 0:
                m //= p
        return m == 1

    for n in (1, 2, 97, 1000, 27626, 33001, 65536):
        m = fast_length(n)
        assert m <= n and smooth(m)
        assert not any(smooth(k) for k in range(m + 1, n + 1))
    assert fast_length(27626) == 27500  # 2 x 19 x 727 -> 2^2 x 5^4 x 11

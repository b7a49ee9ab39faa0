"""Delay selection: analytic oracles, naive twin, Lorenz reference, rules, fallbacks, bad input."""
import math

import numpy as np
import pytest

from nolds_sc import datasets
from nolds_sc.delay import _codes, autocorrelation, mi_noise_depth, mutual_information, select_delay
from nolds_sc.results import EstimateWarning
from tests import naive


@pytest.mark.parametrize("bins", [2, 8, 16, 25])
def test_mutual_information_with_itself_is_ln_b_for_equiprobable_bins(rng, bins):
    x = rng.normal(size=bins * 400)  # n divisible by b: exactly equal bin counts
    mi = mutual_information(x, max_lag=3, bins=bins, binning="equiprobable")
    assert mi.values[0] == pytest.approx(math.log(bins), abs=1e-12)


@pytest.mark.parametrize("binning", ["equal-width", "equiprobable"])
def test_mutual_information_equals_naive_twin(rng, binning):
    x = np.cumsum(rng.normal(size=3000))
    curve = mutual_information(x, max_lag=40, bins=12, binning=binning)
    codes = _codes(x, 12, binning)
    ref = [naive.mutual_information(codes, 12, lag) for lag in range(41)]
    np.testing.assert_allclose(curve.values, ref, rtol=1e-10, atol=1e-12)


def test_mutual_information_of_independent_samples_is_only_the_bias(rng):
    x = rng.normal(size=100_000)
    mi = mutual_information(x, max_lag=5, bins=16).values[1:]
    # Roulston (1999): bias (b-1)^2 / (2n) = 1.1e-3 nats; allow 3x for the fluctuations
    assert np.all(mi < 3 * 15**2 / (2 * 100_000))


def test_autocorrelation_of_a_sine():
    n = 20_000
    k = np.arange(201)
    w = 2 * np.pi / 37.3
    acf = autocorrelation(np.sin(w * np.arange(n)), max_lag=200).values
    # biased estimator of a sine: (1 - k/n) cos(w k), up to end effects of order 1/n
    np.testing.assert_allclose(acf, (1 - k / n) * np.cos(w * k), atol=2e-3)


def test_lorenz_first_minimum_of_mutual_information():
    """Lorenz x, dt = 0.01: first minimum at 0.15-0.19 time units (TISEAN and nolitsa: lag 17-19)."""
    x = datasets.lorenz(100_000, random_state=1)[:, 0]
    choice = select_delay(mutual_information(x, max_lag=100))
    assert choice.rule == "first_minimum" and not choice.fallback
    assert 0.15 <= choice.tau * 0.01 <= 0.19


def test_autocorrelation_rules():
    w = 2 * np.pi / 41.0
    curve = autocorrelation(np.sin(w * np.arange(10_000)), max_lag=100)
    assert select_delay(curve).tau == 11  # cos(w k) first <= 0 after a quarter period, 10.25
    one_e = select_delay(curve, rule="1/e").tau
    assert one_e == int(np.ceil(np.arccos(math.exp(-1)) / w))


def test_fallback_warns_and_is_recorded():
    x = np.linspace(0, 1, 2000) ** 2  # monotone trend: mutual information has no minimum
    with pytest.warns(EstimateWarning, match="found no delay"):
        choice = select_delay(mutual_information(x, max_lag=20))
    assert choice.fallback and "fallback" in choice.rule and choice.warnings


def test_noise_floor_dips_are_not_minima():
    x = datasets.henon(10_000, random_state=1)[:, 0]
    curve = mutual_information(x, max_lag=50)
    v = curve.values
    choice = select_delay(curve)
    k = choice.tau
    # any accepted minimum must be followed by a rise larger than the estimator noise
    assert choice.fallback or v[k:].max() - v[k] >= mi_noise_depth(curve)


def test_bad_inputs():
    with pytest.raises(ValueError, match="constant"):
        mutual_information(np.ones(100), max_lag=10)
    with pytest.raises(ValueError, match="needs at least 52"):
        mutual_information(np.arange(20.0), max_lag=50)
    with pytest.raises(ValueError, match="rule 'first_zero' does not apply"):
        select_delay(mutual_information(np.arange(100.0) % 7, max_lag=10), rule="first_zero")
    with pytest.raises(ValueError, match="unknown binning"):
        mutual_information(np.arange(100.0), max_lag=10, binning="kde")

"""Theiler window: mean period and decorrelation time oracles, space-time separation."""
import math

import numpy as np
import pytest

from nolds_sc.theiler import decorrelation_time, default_theiler, mean_period, space_time_separation


def test_mean_period_of_a_sine():
    x = np.sin(2 * np.pi * np.arange(40_000) / 50.0)
    assert mean_period(x) == pytest.approx(50.0, rel=0.01)


def test_decorrelation_time_of_ar1():
    # AR(1) with phi: autocorrelation phi^k; first k with phi^k < 1/e is ceil(1/-ln phi) (+-1)
    rng = np.random.default_rng(0)
    phi = 0.95
    x = np.zeros(200_000)
    e = rng.normal(size=x.size)
    for i in range(1, x.size):
        x[i] = phi * x[i - 1] + e[i]
    expected = math.ceil(1 / -math.log(phi))
    assert abs(decorrelation_time(x) - expected) <= 1
    assert default_theiler(x) >= expected


def test_space_time_separation_of_noise_is_flat_and_ordered(rng):
    res = space_time_separation(rng.normal(size=20_000), dim=3, max_lag=50, n_pairs=4000)
    assert np.all(np.diff(res.distances, axis=0) > 0)  # higher fraction, larger distance
    spread = res.distances.max(axis=1) / res.distances.min(axis=1)
    assert np.all(spread[1:] < 1.3)  # no dependence on the time separation


def test_space_time_separation_of_a_smooth_signal_rises_then_saturates():
    t = np.arange(50_000) * 0.05
    x = np.sin(t) + 0.5 * np.sin(math.sqrt(3) * t)
    res = space_time_separation(x, dim=3, tau=10, max_lag=400)
    median = res.distances[list(res.fractions).index(0.5)]
    assert median[0] < 0.1 * median.max()  # close in time, close in space

"""Wolf et al. (1985): known systems, negative controls, diagnostics (tier 4).

Reference values: Sprott (2003), see docs/references.md.
"""
import math

import numpy as np
import pytest

from nolds_sc import datasets, lyap_wolf
from nolds_sc.results import WolfResult


def test_henon():
    """N = 1e4: the issue's target is 5 %; the block interval is about +-3 %."""
    res = lyap_wolf(datasets.henon(10_000, random_state=1)[:, 0], dim=2)
    assert isinstance(res, WolfResult) and res.method == "wolf"
    assert abs(res.exponent / 0.41922 - 1) < 0.05
    assert res.exponent_bits == pytest.approx(res.exponent / math.log(2))
    assert res.n_replacements > 0.8 * res.n_evolutions and res.memory > 0.5


def test_lorenz():
    """Lorenz x, N = 1e5, dim 3, tau 17. Wolf's algorithm overestimates on flows when it replaces
    often (docs/performance.md: +8 to +11 % at one mean period of evolution); tolerance 15 %."""
    res = lyap_wolf(datasets.lorenz(100_000, random_state=2)[:, 0], dim=3, tau=17, dt=0.01)
    assert abs(res.exponent / 0.9056 - 1) < 0.15
    assert res.running.size == res.times.size == res.n_evolutions
    assert abs(res.running[-1] - res.exponent) < 1e-12


def test_running_estimate_converges_for_henon():
    res = lyap_wolf(datasets.henon(10_000, random_state=3)[:, 0], dim=2)
    tail = res.running[len(res.running) // 2 :]
    assert np.ptp(tail) < 0.05 * res.exponent


@pytest.mark.parametrize("maker", [lambda r: r.normal(size=10_000),
                                   lambda r: datasets.ar1(10_000, random_state=r)])
def test_noise_is_not_reported_as_chaos(rng, maker):
    res = lyap_wolf(maker(rng), dim=4)
    assert math.isnan(res.exponent) and res.memory < 0.5
    assert "no exponential divergence" in res.warnings[0]


def test_sine_is_about_zero():
    x = np.sin(np.arange(20_000) * 0.05 * math.sqrt(5))
    res = lyap_wolf(x, dim=3, tau=15, dt=0.05)
    assert abs(res.exponent) < 0.01


def test_round_trip_and_bad_input():
    res = lyap_wolf(datasets.henon(3000, random_state=2)[:, 0], dim=2)
    assert WolfResult.from_dict(res.to_dict()).to_dict() == res.to_dict()
    with pytest.raises(ValueError, match="scale_min < scale_max"):
        lyap_wolf(datasets.henon(3000, random_state=2)[:, 0], dim=2, scale_min=1.0, scale_max=0.5)
    with pytest.raises(ValueError, match="needs at least"):
        lyap_wolf(np.arange(50.0), dim=2, evolve=5)


def test_the_run_is_a_divergence_curve_with_its_fit():
    # issue #17 item 3: Wolf gets a curve and a fit like Rosenstein and Kantz. The curve is the
    # cumulative log-stretching against the time evolved; its end over its length is the
    # exponent, by the algorithm's definition (Wolf et al. 1985: total stretching / time)
    res = lyap_wolf(datasets.henon(10_000, random_state=3)[:, 0], dim=2)
    c, f = res.curve, res.fit
    assert c.aggregate == "sum" and c.steps[0] == 0 and c.log_divergence[0] == 0.0
    assert np.all(np.diff(c.steps) == res.params["evolve"]) and c.steps.size == res.n_evolutions + 1
    assert f.chosen == "run" and f.fit_range == (0, int(c.steps[-1])) and f.intercept == 0.0
    assert f.slope == pytest.approx(res.exponent_per_sample, rel=1e-12)
    assert c.log_divergence[-1] / c.time[-1] == pytest.approx(res.exponent, rel=1e-12)
    assert f.r2 > 0.99 and f.scaling_region  # a chaotic map stretches steadily
    # white noise: no exponent, and the fit says so
    noise = lyap_wolf(np.random.default_rng(0).normal(size=5000), dim=3)
    assert np.isnan(noise.exponent) and np.isnan(noise.fit.slope) and not noise.fit.scaling_region

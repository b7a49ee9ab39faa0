"""Tier 1: the scaling-region detector on curves whose answer is known exactly."""
import numpy as np
import pytest

from nolds_sc.fit import combine_interval, find_scaling_region, linear_fit, window_sensitivity


def test_linear_fit_exact():
    k = np.arange(20)
    slope, intercept, r2 = linear_fit(k, 0.3 * k - 2.0)
    assert slope == pytest.approx(0.3, abs=1e-12)
    assert intercept == pytest.approx(-2.0, abs=1e-12)
    assert r2 == pytest.approx(1.0)


def _flow_like_curve():
    """Transient (slope 1.5) for k < 50, scaling region (slope 0.9) to k = 300, then saturation."""
    k = np.arange(600, dtype=float)
    y = np.where(k < 50, 1.5 * k, 75 + 0.9 * (k - 50))
    y = np.minimum(y, 75 + 0.9 * 250)  # flat from k = 300
    return y * 0.01  # per-sample slopes 0.015 and 0.009


def test_detector_finds_the_straight_part_between_transient_and_saturation():
    y = _flow_like_curve()
    a, b = find_scaling_region(y)
    assert 40 <= a <= 70 and 270 <= b <= 305
    slope = linear_fit(np.arange(a, b + 1), y[a : b + 1])[0]
    assert slope == pytest.approx(0.009, rel=0.03)


def test_detector_is_invariant_to_a_shift_of_the_curve():
    y = _flow_like_curve()
    assert find_scaling_region(y) == find_scaling_region(y - 7.3)


@pytest.mark.parametrize(
    "name, curve",
    [
        ("noise: jump to saturation then flat", np.r_[-5.0, np.zeros(40)]),
        ("flat: periodic motion", np.full(100, -3.0)),
        ("diffusive: 0.5 ln k", 0.5 * np.log(np.arange(1, 400))),
        ("linear drift: ln(1 + k)", np.log1p(np.arange(400) * 0.05)),
        ("decaying", -0.01 * np.arange(100)),
    ],
)
def test_detector_finds_nothing_without_exponential_growth(name, curve):
    assert find_scaling_region(curve) is None, name


def test_detector_requires_a_minimum_rise():
    y = 0.001 * np.arange(100)  # straight, but rises by 0.1 nats only
    assert find_scaling_region(y) is None
    assert find_scaling_region(y, min_rise=0.05) is not None


def test_window_sensitivity_on_a_line_is_exact():
    y = 0.2 * np.arange(100)
    s = window_sensitivity(y, 10, 60)
    assert s.size == 9 and np.allclose(s, 0.2)


def test_combine_interval_adds_half_widths_in_quadrature():
    lo, hi = combine_interval(1.0, boot=np.r_[np.full(50, 0.97), np.full(50, 1.04)],
                              window_slopes=np.array([0.96, 1.0, 1.0]))
    assert lo == pytest.approx(1.0 - np.hypot(0.03, 0.04))
    assert hi == pytest.approx(1.0 + 0.04)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_window_scan_returns_exactly_the_windows_that_pass_the_cheap_tests(seed):
    """Naive twin of the scan: fit.window_stats (numpy) on every window of the grid. The scan
    returns the windows with slope > 0, rise >= min_rise and residual <= max_residual, and
    their numbers agree with window_stats."""
    from nolds_sc import _kernels
    from nolds_sc.fit import _grid, window_stats

    rng = np.random.default_rng(seed)
    y = _flow_like_curve() + 0.003 * rng.standard_normal(600)
    y[rng.integers(0, 600, 3)] = np.nan  # windows containing NaN are skipped
    grid = _grid(y.size).astype(np.int64)
    min_rise, max_res = 0.5, 0.05
    a, b, slope, rise, residual, drift = _kernels.window_scan(y, grid, 4, min_rise, max_res)
    got = {(int(p), int(q)): (s, r, e, d) for p, q, s, r, e, d in
           zip(a, b, slope, rise, residual, drift)}
    want = {}
    for i, p in enumerate(grid):
        for q in grid[i + 1:]:
            s, _, _, r, e, d = window_stats(y, p, q)
            if q - p + 1 >= 4 and s > 0 and r >= min_rise and e <= max_res:
                want[(int(p), int(q))] = (s, r, e, d)
    assert got.keys() == want.keys() and len(want) > 100
    for key, vals in want.items():
        np.testing.assert_allclose(got[key], vals, rtol=1e-9, atol=1e-12)

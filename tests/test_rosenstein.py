"""Rosenstein exponent: naive twin, properties, known systems and negative controls (tiers 2-4).

Reference values: Sprott, *Chaos and Time-Series Analysis* (2003), as collected in
docs/references.md (Hénon 0.41922 per iteration, logistic r=4 ln 2, Lorenz 0.9056 and
Rössler 0.0714 per time unit).
"""
import math

import numba
import numpy as np
import pandas as pd
import pytest

from nolds_sc import (
    LyapunovResult,
    NoScalingRegionWarning,
    datasets,
    lyap_rosenstein,
    refit_rosenstein,
    rosenstein_min_length,
)
from tests import naive


@pytest.fixture(scope="module")
def henon_x():
    return datasets.henon(10_000, random_state=7)[:, 0]


# ---------------------------------------------------------------- tier 2: naive twin
@pytest.mark.parametrize("metric", ["euclidean", "chebyshev"])
def test_mean_curve_equals_naive_twin(metric):
    x = datasets.henon(1200, random_state=3)[:, 0]
    res = lyap_rosenstein(x, dim=3, tau=2, theiler=5, max_steps=15, metric=metric,
                          aggregate="mean", check_halves=False)
    y, counts = naive.rosenstein_curve(x, 3, 2, 5, 15, metric)
    np.testing.assert_allclose(res.curve.log_divergence, y, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(res.curve.counts, counts)


@pytest.mark.parametrize("subsample", [False, True])
def test_a_curve_beyond_the_pair_step_budget_follows_every_sth_reference(monkeypatch, subsample):
    """A curve of more pair-steps than PAIR_STEP_BUDGET follows reference points 0, s, 2s, ...
    (the naive twin with that stride), says so in params, and its halves do the same."""
    from nolds_sc import rosenstein

    x = datasets.lorenz(3000, dt=0.02, random_state=3)[:, 0]
    n_ref = 3000 - 2 * 4 - 40
    monkeypatch.setattr(rosenstein, "PAIR_STEP_BUDGET", n_ref * 40 // 3)
    res = lyap_rosenstein(x, dim=3, tau=4, theiler=10, max_steps=40, aggregate="mean",
                          subsample=subsample, dt=0.02)
    assert res.params["reference_stride"] == 3
    assert res.n_references == -(-n_ref // 3)
    y, counts = naive.rosenstein_curve(x, 3, 4, 10, 40, subsample=subsample, stride=3)
    tol = 1e-6 if subsample else 1e-10  # as test_subsample_curve_equals_naive_twin
    np.testing.assert_allclose(res.curve.log_divergence, y, rtol=0, atol=tol)
    np.testing.assert_array_equal(res.curve.counts, counts)
    from nolds_sc.embed import embed_record

    _, pts, _, xs = embed_record(x, dim=3, tau=4)
    h = pts.shape[0] // 2
    halves = rosenstein._half_curves(pts, 10, 40, 0, "mean", subsample, xs, 4, 3)
    for part, y_half in zip((x[:h + 8], x[h:]), halves):
        np.testing.assert_allclose(
            y_half, naive.rosenstein_curve(part, 3, 4, 10, 40, subsample=subsample, stride=3)[0],
            rtol=0, atol=tol)


def test_no_record_of_the_validation_corpus_is_thinned():
    """The corpus's longest records (10^5 samples) followed for the automatic search's cap of
    MAX_AUTO_STEPS steps stay within the budget: every reference point is followed."""
    from nolds_sc.curve_windows import MAX_AUTO_STEPS
    from nolds_sc.rosenstein import reference_stride

    assert all(reference_stride(100_000 - k, max_steps=k) == 1 for k in range(1, MAX_AUTO_STEPS + 1, 97))
    assert reference_stride(3_000_000, max_steps=20_000) == 30


@pytest.mark.parametrize("metric", ["euclidean", "chebyshev"])
def test_median_curve_equals_naive_twin_within_a_bin(metric):
    from nolds_sc.rosenstein import MEDIAN_BINS

    x = datasets.henon(1200, random_state=3)[:, 0]
    res = lyap_rosenstein(x, dim=3, tau=2, theiler=5, max_steps=15, metric=metric,
                          aggregate="median", check_halves=False)
    assert res.curve.aggregate == "median"
    y = naive.rosenstein_curve(x, 3, 2, 5, 15, metric, aggregate="median")[0]
    # the histogram spans ln(min distance) - 2 .. ln(diameter) + 0.5 in MEDIAN_BINS bins; the
    # interpolated median is within one bin of the exact one
    span = np.log(np.ptp(x) * (np.sqrt(3) if metric == "euclidean" else 1.0))
    width = (span + 0.5 - (np.nanmin(y) - 2.0)) / MEDIAN_BINS
    np.testing.assert_allclose(res.curve.log_divergence, y, atol=1.5 * width)


@pytest.fixture(scope="module")
def coarse_lorenz_x():
    # a flow sampled coarsely (about 15 samples per loop), so that the nearest sample is
    # clearly off the closest point of the neighbour's trajectory
    return datasets.lorenz(1500, dt=0.05, random_state=4)[:, 0]


@pytest.mark.parametrize("metric,theiler", [("euclidean", 10), ("chebyshev", 10), ("euclidean", 0)])
def test_closest_approach_equals_naive_twin(coarse_lorenz_x, metric, theiler):
    from nolds_sc import _kernels
    from nolds_sc.neighbors import metric_code

    x = coarse_lorenz_x
    m = x.size - 2 * 2
    pts = np.ascontiguousarray(np.column_stack([x[k * 2 : k * 2 + m] for k in range(3)]))
    steps = 15
    nn, d_sample = naive.nearest_neighbors(pts[: m - steps], theiler, metric)
    base, frac, dist = _kernels.closest_approach(pts, nn, theiler, steps,
                                                  metric_code(metric))
    shift = base + frac - nn
    assert np.all(np.abs(shift) <= 1.0) and np.all((frac >= 0) & (frac < 1))
    assert np.all(dist <= d_sample * (1 + 1e-12))  # s = 0 is one of the candidates
    for i in range(0, nn.size, 37):
        s_ref, d_ref = naive.closest_approach(pts, i, nn[i], theiler, steps, metric)
        # as close as brute force; the Chebyshev distance has a kink at its minimum, so the
        # refinement's last bracket (5e-8 of a sample) shows in it linearly, not quadratically
        rtol = 1e-9 if metric == "euclidean" else 1e-5
        assert dist[i] <= d_ref * (1 + rtol), i
        assert abs(shift[i] - s_ref) < 1e-4 or abs(dist[i] - d_ref) < rtol * d_ref, i
    if theiler > 0:
        assert np.median(dist / d_sample) < 0.9  # the sampling offset along the flow is removed
    # the shifted neighbour stays outside the Theiler window
    assert np.all(np.abs(nn + shift - np.arange(nn.size)) >= theiler + 1 - 1e-12)
    if theiler == 0:
        assert np.any(np.abs(nn - np.arange(nn.size)) == 1)  # pairs at the window's edge exist


def test_distance_polynomial_is_the_interpolated_distance(rng):
    """The closest-approach search evaluates the squared Euclidean distance to the cubic
    interpolant as a degree-6 polynomial on each unit piece; it must be that distance (here
    against the Lagrange weights solved from a Vandermonde system, naive.py)."""
    from nolds_sc._kernels import divergence as _kernels

    pts = rng.normal(size=(12, 4))
    for i, r in ((0, 5), (3, 8), (10, 2)):
        d = _kernels._distance_polynomial(pts, i, r)
        for u in np.linspace(0.0, 1.0, 11):
            w = naive._lagrange_weights(u)[0]
            curve = w @ pts[r - 1 : r + 3]
            want = float(((curve - pts[i]) ** 2).sum())
            got = _kernels._poly6(d, u)
            assert got == pytest.approx(want, rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("metric", ["euclidean", "chebyshev"])
def test_subsample_curve_equals_naive_twin(coarse_lorenz_x, metric):
    x = coarse_lorenz_x
    res = lyap_rosenstein(x, dim=3, tau=2, theiler=10, max_steps=15, metric=metric,
                          aggregate="mean", subsample=True, check_halves=False)
    assert res.params["subsample"] is True and "subsample" not in res.params["auto"]
    y, counts = naive.rosenstein_curve(x, 3, 2, 10, 15, metric, subsample=True)
    np.testing.assert_allclose(res.curve.log_divergence, y, rtol=0, atol=1e-6)
    np.testing.assert_array_equal(res.curve.counts, counts)


@pytest.mark.parametrize("metric", [0, 1])
def test_delay_series_path_equals_row_interpolation(metric):
    """The kernels interpolate a scalar series once per pair (delay vectors read from it) or,
    for several channels (empty xs), the rows at every step: the same numbers either way."""
    from nolds_sc import _kernels
    from nolds_sc.embed import embed_record

    x = datasets.rossler(6000, random_state=2)[:, 0]
    _, pts, _, xs = embed_record(x, dim=4, tau=15)
    steps = 200
    n_ref = pts.shape[0] - steps
    tree = _kernels.kdtree_build(pts[:n_ref], 16)
    nn, _ = _kernels.kdtree_nearest_theiler(pts[:n_ref], *tree, 60, metric, 256)
    base, frac, _ = _kernels.closest_approach(pts, nn, 60, steps, metric)
    assert np.mean(frac > 0) > 0.9
    edges = np.linspace(0, n_ref, 9).round().astype(np.int64)
    a = _kernels.divergence_blocks(pts, base, frac, n_ref, steps, metric, edges, xs, 15, 0)
    b = _kernels.divergence_blocks(pts, base, frac, n_ref, steps, metric, edges, np.empty(0), 15, 0)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    args = (pts, base, frac, n_ref, steps, metric, edges, -8.0, 0.03, 400)
    np.testing.assert_array_equal(_kernels.divergence_histograms(*args, xs, 15, 0),
                                  _kernels.divergence_histograms(*args, np.empty(0), 15, 0))


@pytest.mark.parametrize("aggregate,subsample", [("mean", True), ("median", True), ("mean", False)])
def test_half_curves_over_the_fit_range_only_are_the_same_numbers(aggregate, subsample):
    """The half-record curves are computed only over the fit range k = a..b (the pair at step
    k is the pair shifted by a at step k - a): bit for bit the values of the whole curves."""
    from nolds_sc.embed import embed_record
    from nolds_sc.rosenstein import _half_curves

    x = datasets.lorenz(4000, dt=0.01, random_state=5)[:, 0]
    _, pts, _, xs = embed_record(x, dim=4, tau=10)
    a, b = 37, 160
    for channels in (xs, np.empty(0)):
        whole = _half_curves(pts, 40, b, 0, aggregate, subsample, channels, 10, 1)
        part = _half_curves(pts, 40, b, 0, aggregate, subsample, channels, 10, 1, k_first=a)
        for w, p in zip(whole, part):
            np.testing.assert_array_equal(p[a : b + 1], w[a : b + 1])
            assert np.all(np.isnan(p[:a])) and np.all(np.isfinite(w))


def test_closest_approach_of_a_periodic_record_is_at_interpolation_error():
    """Analytic oracle: a sine's neighbour one period later lies on the same curve, so its
    closest approach is zero up to the cubic interpolation error, at most
    h^4 / 24 * max|(u+1) u (u-1) (u-2)| = (9/16) h^4 / 24 per coordinate (h = omega dt, unit
    amplitude), while the nearest sample is up to half a step away along the curve."""
    from nolds_sc import _kernels

    dt, omega = 0.05, math.sqrt(5.0)  # irrational number of samples per period
    x = np.sin(omega * np.arange(4000) * dt)
    pts = np.ascontiguousarray(np.column_stack([x[k * 15 : k * 15 + 3970] for k in range(3)]))
    steps = 20
    tree = _kernels.kdtree_build(pts[:-steps], 16)
    nn, d_sample = _kernels.kdtree_nearest_theiler(pts[:-steps], *tree, 60, 0, 256)
    _, _, dist = _kernels.closest_approach(pts, nn, 60, steps, 0)
    h = omega * dt
    bound = math.sqrt(3) * (9 / 16) * h**4 / 24
    inner = (nn >= 2) & (nn + 3 + steps <= pts.shape[0] - 1)  # near the end s = 0 is kept
    assert inner.mean() > 0.95
    assert np.all(dist[inner] <= bound)
    assert np.median(d_sample[inner]) > 100 * bound


def test_subsample_is_chosen_for_flows_only(rng):
    flows = {"lorenz": datasets.lorenz(5000, dt=0.01, random_state=1)[:, 0],
             "sine": np.sin(0.1 * np.arange(5000))}
    others = {"henon": datasets.henon(5000, random_state=1)[:, 0],
              "logistic": datasets.logistic(5000, random_state=1),
              "white noise": rng.normal(size=5000)}
    import warnings

    from nolds_sc.rosenstein import SMOOTH_MIN, smooth_trajectory
    for name, x in {**flows, **others}.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = lyap_rosenstein(x, dim=3, tau=1, n_boot=0, check_halves=False)
        assert "subsample" in res.params["auto"]
        assert res.params["subsample"] is (name in flows), name
        pts = np.column_stack([x[:-2], x[1:-1], x[2:]])
        assert (smooth_trajectory(pts) >= SMOOTH_MIN) is (name in flows)
    with pytest.raises(ValueError, match="subsample"):
        lyap_rosenstein(flows["lorenz"], dim=3, subsample="yes")


# ---------------------------------------------------------------- tier 3: properties
def test_affine_invariance(henon_x):
    a = lyap_rosenstein(henon_x, dim=2, random_state=1)
    b = lyap_rosenstein(3.7 * henon_x - 12.0, dim=2, random_state=1)
    assert b.exponent == pytest.approx(a.exponent, rel=1e-9)
    assert b.fit.fit_range == a.fit.fit_range


@pytest.mark.parametrize("scale", [1e-25, 1e19, 1e25])
def test_mean_curve_at_extreme_scales(henon_x, scale):
    """The mean curve takes one logarithm of the product of several pairs' distances; distances
    whose product could under- or overflow (squared distances outside 1e-37..1e37, all of them
    at 1e-25 and 1e25, some at 1e19) are taken one at a time. Scaling the data by c shifts the
    curve by ln c exactly (here to rounding)."""
    kw = dict(dim=2, aggregate="mean", check_halves=False, n_boot=0)
    a = lyap_rosenstein(henon_x, **kw).curve.log_divergence
    b = lyap_rosenstein(scale * henon_x, **kw).curve.log_divergence
    np.testing.assert_allclose(b - math.log(scale), a, rtol=0, atol=1e-12 * abs(math.log(scale)))


def test_units_exponent_is_per_sample_over_dt(henon_x):
    a = lyap_rosenstein(henon_x, dim=2, dt=1.0)
    b = lyap_rosenstein(henon_x, dim=2, dt=0.25)
    assert b.exponent == pytest.approx(b.exponent_per_sample / 0.25, rel=1e-12)
    assert b.exponent_per_sample == pytest.approx(a.exponent_per_sample, rel=1e-12)
    assert b.exponent_bits == pytest.approx(b.exponent / math.log(2), rel=1e-12)
    assert b.ci95[0] == pytest.approx(a.ci95[0] / 0.25) and b.ci95[1] == pytest.approx(a.ci95[1] / 0.25)


def test_input_types_agree():
    x = np.round(datasets.henon(3000, random_state=11)[:, 0] * 1e4).astype(np.int64)
    ref = lyap_rosenstein(x.astype(np.float64), dim=2).exponent
    for variant in (x, list(x), pd.Series(x), x.astype(np.float32)):
        assert lyap_rosenstein(variant, dim=2).exponent == ref


def test_same_result_for_any_thread_count(henon_x):
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = lyap_rosenstein(henon_x, dim=2)
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        many = lyap_rosenstein(henon_x, dim=2)
    finally:
        numba.set_num_threads(before)
    np.testing.assert_array_equal(one.curve.log_divergence, many.curve.log_divergence)
    assert one.exponent == many.exponent and one.ci95 == many.ci95


def test_minimum_length_boundary():
    need = rosenstein_min_length(dim=3, tau=2, theiler=4, max_steps=10)
    x = datasets.logistic(need, random_state=1)
    lyap_rosenstein(x, dim=3, tau=2, theiler=4, max_steps=10)  # exactly enough
    with pytest.raises(ValueError, match=f"needs at least {need:,}"):
        lyap_rosenstein(x[:-1], dim=3, tau=2, theiler=4, max_steps=10)


def test_deterministic_for_a_fixed_seed(henon_x):
    a = lyap_rosenstein(henon_x, dim=2, random_state=5)
    b = lyap_rosenstein(henon_x, dim=2, random_state=5)
    assert a.ci95 == b.ci95
    np.testing.assert_array_equal(a.fit.bootstrap_slopes, b.fit.bootstrap_slopes)


def test_result_is_frozen_and_round_trips(henon_x):
    res = lyap_rosenstein(henon_x, dim=2)
    assert isinstance(res, LyapunovResult)
    with pytest.raises(AttributeError):  # frozen dataclass: FrozenInstanceError
        res.exponent = 1.0
    assert not res.curve.log_divergence.flags.writeable
    back = LyapunovResult.from_dict(res.to_dict())
    assert back.exponent == res.exponent and back.fit.fit_range == res.fit.fit_range
    np.testing.assert_array_equal(back.curve.log_divergence, res.curve.log_divergence)
    assert back.to_dict() == res.to_dict()


def test_user_fit_range_and_refit(henon_x):
    auto = lyap_rosenstein(henon_x, dim=2, max_steps=20)
    user = lyap_rosenstein(henon_x, dim=2, max_steps=20, fit_range=auto.fit.fit_range)
    assert user.exponent == pytest.approx(auto.exponent, rel=1e-12)
    assert user.fit.chosen == "user"
    bad = refit_rosenstein(auto, fit_range=(0, 20))  # includes saturation: not a scaling region
    assert bad.fit.chosen == "user" and not bad.fit.scaling_region
    assert any("not a scaling region" in w for w in bad.warnings)
    assert bad.exponent < auto.exponent


def test_bad_parameters_are_rejected(henon_x):
    with pytest.raises(ValueError, match="fit_range"):
        lyap_rosenstein(henon_x, dim=2, fit_range=(5, 5))
    with pytest.raises(ValueError, match="beyond max_steps"):
        lyap_rosenstein(henon_x, dim=2, max_steps=10, fit_range=(0, 15))
    with pytest.raises(ValueError, match="dt must be positive"):
        lyap_rosenstein(henon_x, dim=2, dt=0)
    with pytest.raises(ValueError, match="unknown metric"):
        lyap_rosenstein(henon_x, dim=2, metric="cosine")
    with pytest.raises(ValueError, match="NaN"):
        lyap_rosenstein(np.r_[henon_x, np.nan], dim=2)


# ---------------------------------------------------------------- tier 4: known systems
def _check(res, truth, rel):
    assert res.divergence == "exponential" and res.fit.scaling_region
    assert abs(res.exponent / truth - 1) < rel, (res.exponent, truth)
    assert res.ci95[0] <= res.exponent <= res.ci95[1]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_henon(seed):
    """Hénon, N = 1e4, dim 2: the interval half-width is about 2 %, so 2.5 % is ~ one interval."""
    x = datasets.henon(10_000, random_state=seed)[:, 0]
    res = lyap_rosenstein(x, dim=2)
    _check(res, 0.41922, 0.025)
    assert res.ci95[0] <= 0.41922 <= res.ci95[1]


@pytest.mark.parametrize("dim", [1, 2])
def test_logistic(dim):
    """Logistic r = 4: ln 2 exactly; N = 1e4 gives a ~1 % interval, tolerance 2 %."""
    x = datasets.logistic(10_000, random_state=4)
    res = lyap_rosenstein(x, dim=dim)
    _check(res, math.log(2), 0.02)
    assert res.ci95[0] <= math.log(2) <= res.ci95[1]


def test_lorenz():
    """Lorenz x, N = 1e5, dt = 0.01, dim 5, tau 10 (the parameters of the reference notes).

    With Rosenstein's mean of ln d the existing tools reach -5 % at this N (reference notes);
    here the mean gives -2.4 % over 5 records (-1.6 to -3.8 %) and the median of ln d, which
    early-saturating pairs do not bend, +1.0 % (-0.6 to +4.6 %). aggregate="auto" takes the
    mean on this noise-free record (noise estimate below 1 %; the median wins only on noisy
    records, see the docstring). Tolerance 5 % (the issue's).
    """
    x = datasets.lorenz(100_000, random_state=1)[:, 0]
    res = lyap_rosenstein(x, dim=5, tau=10, dt=0.01)
    assert res.params["aggregate"] == "mean" and "aggregate" in res.params["auto"]
    assert res.divergence == "exponential"
    assert -0.05 < res.exponent / 0.9056 - 1 < 0.0  # the known bias of the mean, from below
    assert res.ci95[0] <= 0.9056 <= res.ci95[1]
    # the fit must avoid the steep alignment transient of the first ~0.5 time units
    assert res.fit.fit_range[0] * 0.01 >= 0.5
    med = lyap_rosenstein(x, dim=5, tau=10, dt=0.01, aggregate="median")
    assert abs(med.exponent / 0.9056 - 1) < 0.05 and med.ci95[0] <= 0.9056 <= med.ci95[1]


def test_rossler():
    """Rössler x, N = 1e5, dt = 0.1, dim 4, tau 15 (the reference notes' parameters).

    The reference notes report -11 % for the existing tools at this N. Followed from the
    nearest samples, the straight part of the curve lies at -11 % (median); from the closest
    approach (subsample, automatic here) the five records of docs/performance.md give -8.4 %
    on average (-4.6 .. -11.5 %). The remaining deficit is Rössler's own: with the true tangent
    dynamics, the growth rate of ln |delta| over the first 5-50 time units is 0.8-0.95 lambda,
    because the separation leaves the neutral (flow) direction only at the rate
    lambda_1 - lambda_2 = 0.0714 per time unit. Tolerance -15 % .. +5 %.
    """
    x = datasets.rossler(100_000, random_state=1)[:, 0]
    res = lyap_rosenstein(x, dim=4, tau=15, dt=0.1)
    assert res.params["subsample"] is True
    assert res.divergence == "exponential"
    assert -0.15 < res.exponent / 0.0714 - 1 < 0.05


# ---------------------------------------------------------------- tier 4: negative controls
@pytest.mark.parametrize("dim", [1, 3, 6])
def test_white_noise_is_not_reported_as_chaos(dim, rng):
    x = rng.normal(size=10_000)
    with pytest.warns(NoScalingRegionWarning):
        res = lyap_rosenstein(x, dim=dim)
    assert math.isnan(res.exponent)
    assert res.divergence == "immediate"
    assert not res.fit.scaling_region
    assert any("no scaling region" in w for w in res.warnings)


@pytest.mark.parametrize("phi", [0.5, 0.9, 0.99])
def test_ar1_red_noise_is_not_reported_as_chaos(phi):
    x = datasets.ar1(10_000, phi=phi, random_state=2)
    with pytest.warns(NoScalingRegionWarning):
        res = lyap_rosenstein(x, dim=4)
    assert math.isnan(res.exponent)
    assert res.divergence in ("immediate", "non-exponential")


def test_sine_has_no_divergence():
    t = np.arange(20_000) * 0.05
    x = np.sin(np.sqrt(5.0) * t)  # irrational number of samples per period: no exact repeats
    with pytest.warns(NoScalingRegionWarning):
        res = lyap_rosenstein(x, dim=3, tau=15, dt=0.05)
    assert res.divergence == "bounded"
    assert abs(res.exponent) < 0.01  # per time unit; the sine's exponent is 0
    # a flat curve bounds the exponent only as far as it was followed: its interval reaches
    # the rate that would have looked as flat (divergence.bounded_resolution)
    from nolds_sc.divergence import bounded_resolution

    y = np.asarray(res.curve.log_divergence)
    bound = bounded_resolution(y, embedding_window=2 * 15) / 0.05
    # the curve never rises by 1 nat: 1 nat over the K - 30 steps after the window
    assert bound == pytest.approx(1.0 / (y.size - 1 - 30) / 0.05)
    assert 0 < bound < 0.05 and res.ci95[1] >= bound * (1 - 1e-12)
    assert any("would look as flat" in w and f"{bound:.3g}" in w for w in res.warnings)


def test_bounded_resolution_is_the_steepest_e_fold_rise_or_one_nat_over_the_curve():
    """A flat curve of K steps cannot exclude a rate below 1 nat (the detector's min_rise) over
    the K - window steps after the embedding window; a curve that rises by 1 nat or more above
    its first step by a step past the window, without a straight part, any rate up to its
    steepest such average rise."""
    from nolds_sc.divergence import bounded_resolution

    y = np.full(1001, -6.0)
    assert bounded_resolution(y, embedding_window=100) == pytest.approx(1.0 / 900)
    assert math.isnan(bounded_resolution(y[:50], embedding_window=100))
    bump = y.copy()
    bump[300:] += 1.5  # 1.5 nats from step 300 on: at most 1.5 nats over 299 steps
    assert bounded_resolution(bump, embedding_window=100) == pytest.approx(1.5 / 299)
    jump = y.copy()
    jump[1:] += 2.0  # a noisy record's jump at the first step: not counted
    assert bounded_resolution(jump, embedding_window=100) == pytest.approx(1.0 / 900)
    early = y.copy()
    early[50:] += 1.5  # a rise within the window, seen from the first step after it
    assert bounded_resolution(early, embedding_window=100) == pytest.approx(1.5 / 100)
    small = y.copy()
    small[300:] += 0.5  # never an e-fold rise: the flat bound
    assert bounded_resolution(small, embedding_window=100) == pytest.approx(1.0 / 900)


def test_exactly_repeating_record_is_flagged():
    t = np.arange(20_000) * 0.05
    x = np.sin(2 * np.pi * t / 3.1)  # exactly 62 samples per period: neighbours at rounding level
    res = lyap_rosenstein(x, dim=3, tau=15, dt=0.05)
    assert res.divergence in ("bounded", "non-exponential")  # rounding grows, but not cleanly
    assert not (res.exponent > 0.01)
    assert any("rounding-error distance" in w for w in res.warnings)


def test_quasi_periodic_signal_is_not_chaos():
    t = np.arange(20_000) * 0.1
    x = np.sin(t) + np.sin(math.sqrt(2) * t)
    res = lyap_rosenstein(x, dim=4, tau=5, dt=0.1)
    assert res.divergence in ("bounded", "non-exponential")
    assert not res.fit.scaling_region
    assert not (res.exponent > 0.02)  # NaN or about 0


@pytest.mark.parametrize("fit_range, aggregate", [(None, "auto"), ((1, 8), "median")])
def test_halves_that_disagree_are_warned_about(fit_range, aggregate):
    """A record whose halves are two different maps (logistic r = 4, exponent ln 2; tent map of
    slope 1.5, exponent ln 1.5, both analytic): the halves' exponents differ by 0.29 per step,
    more than the interval is wide, with an automatic or a given fit range. (The rule compares
    with the interval after the record-length term widened it, so that a stationary short
    record is not flagged: Lorenz 2x10^4 has halves 0.98 and 0.81. With the mean of ln d and
    the range (1, 8) that widened interval is 0.38 wide here, so the given-range case uses the
    median, whose interval stays narrower.)"""
    a = datasets.logistic(10_000, random_state=1)
    b = np.empty(10_000)
    v = 0.3
    for i in range(b.size):
        v = 1.5 * min(v, 1.0 - v) + 0.25 * (1.0 - 1.5 / 2.0)  # tent map of slope 1.5 on [0.125, 0.875]
        b[i] = v
    res = lyap_rosenstein(np.concatenate([a, b]), dim=1, fit_range=fit_range, aggregate=aggregate)
    h1, h2 = res.half_exponents
    assert h1 > h2 + 0.2
    assert any("the two halves of the record give different exponents" in w for w in res.warnings)


def test_short_record_message_counts_lyapunov_times():
    from nolds_sc.divergence import MIN_LYAPUNOV_TIMES, short_record_message

    # exponent 1 per time unit over 2,000 samples of dt = 0.01: 20 e-folding times
    msg = short_record_message(1.0, 0.5, 2000, 0.01)
    assert "20 Lyapunov times" in msg and f"at least {MIN_LYAPUNOV_TIMES}" in msg
    assert "3x longer" in msg  # ceil(50 / 20)
    assert short_record_message(1.0, -0.1, 2000, 0.01) is None  # interval reaches zero
    assert short_record_message(1.0, 0.5, 10_000, 0.01) is None  # 100 e-folding times
    assert short_record_message(float("nan"), 0.5, 2000, 0.01) is None


def test_lorenz_record_of_30_lyapunov_times_is_not_determined():
    # 4,000 samples at dt = 0.01 span 40 time units, 36 e-folding times of the exponent 0.9056
    # (Sprott 2003): too few for an exponent, whatever its estimate
    x = datasets.lorenz(4000, dt=0.01, random_state=1)[:, 0]
    with pytest.warns(NoScalingRegionWarning, match="Lyapunov times"):
        res = lyap_rosenstein(x, dim=3, tau=10, dt=0.01)
    assert res.divergence == "short-record" and math.isnan(res.exponent)
    assert all(math.isnan(v) for v in res.ci95)
    # the same sampling over 5x the time gives a number
    long = lyap_rosenstein(datasets.lorenz(20_000, dt=0.01, random_state=1)[:, 0], dim=3,
                           tau=10, dt=0.01)
    assert long.divergence == "exponential" and math.isfinite(long.exponent)


@pytest.mark.parametrize("estimator", ["rosenstein", "kantz"])
def test_record_too_short_for_its_automatic_windows_is_not_determined(estimator):
    # Lorenz at dt = 0.002: the mean period (about 0.7 time units) is ~300 samples and the
    # automatic Theiler window ~600; 4,000 samples span fewer than 7 such windows, while the
    # automatic curve starts at 5 windows of steps plus 2 windows of references. Before, this
    # raised "series too short"; now the curve is cut to what the record holds, shown, and the
    # answer is "not determined" with the length that would do.
    from nolds_sc import lyap_kantz
    from nolds_sc.curve_windows import curve_min_length

    fn = lyap_rosenstein if estimator == "rosenstein" else lyap_kantz
    x = datasets.lorenz(4000, dt=0.002, random_state=0)[:, 0]
    with pytest.warns(NoScalingRegionWarning, match="too short for its Theiler window"):
        res = fn(x, dim=3, tau=40, dt=0.002)
    assert math.isnan(res.exponent) and all(math.isnan(v) for v in res.ci95)
    assert res.divergence == "short-record"
    assert res.warnings[0].startswith("not determined: the record (4,000 samples)")
    theiler, steps = res.params["theiler"], res.params["max_steps"]
    assert "max_steps" in res.params["auto"] and "theiler" in res.params["auto"]
    need = curve_min_length(dim=3, tau=40, theiler=theiler, max_steps=5 * theiler)
    assert need > 4000 and f"needs at least {need:,} samples" in res.warnings[0]
    # the curve shown is the longest the record holds with half of the vectors as references
    m = 4000 - 2 * 40
    assert steps == min(m // 2, m - 2 * (theiler + 1) - 20) and len(res.curve.log_divergence) == steps + 1
    # a max_steps the user gives is still checked as given
    with pytest.raises(ValueError, match="needs at least"):
        fn(x, dim=3, tau=40, dt=0.002, max_steps=5 * theiler)
    # a Theiler window the record can hold gives the usual analysis (no such warning)
    ok = fn(x, dim=3, tau=40, dt=0.002, theiler=100)
    assert not any("too short for its Theiler window" in w for w in ok.warnings)


def _curve_result(y, sat):
    """A LyapunovResult fitted automatically to the curve y (no bootstrap), for the rule tests."""
    from nolds_sc.divergence import assemble_result

    return assemble_result(np.asarray(y, float), np.full(len(y), 1000), sat, dt=0.01,
                           fit_range=None, n_boot=0, rng=np.random.default_rng(0), detector=None,
                           params=dict(dim=1, tau=1, dt=0.01), n_references=1000, n_samples=100_000,
                           notes=(), blocks=None)


def test_curve_that_stalls_far_below_saturation_is_not_determined():
    from nolds_sc.divergence import STALL_FRACTION, stalled

    k = np.arange(1201)
    # straight for 200 steps (3 nats), then flat 4 nats below the saturation level for 1000
    # steps, in which its slope would have covered those 4 nats 3.75 times over
    y = np.where(k <= 200, -8.0 + 0.015 * k, -5.0 + 1e-4 * (k - 200))
    res = _curve_result(y, sat=-1.0)
    assert res.divergence == "exponential" and 150 <= res.fit.fit_range[1] <= 205
    with pytest.warns(NoScalingRegionWarning, match="stalls after its straight part"):
        out = stalled(res)
    assert out.divergence == "stalled" and np.isnan(out.exponent) and np.isnan(out.ci95[0])
    assert "stalls" in out.warnings[0] and out.curve is res.curve  # the curve kept for diagnosis
    # the same straight part, then rising on to saturation: untouched
    y2 = np.minimum(-8.0 + 0.015 * k, -1.0)
    res2 = _curve_result(y2, sat=-1.0)
    assert stalled(res2) is res2
    # rising after the fit by just more than STALL_FRACTION of the gap: untouched
    y3 = np.where(k <= 200, -8.0 + 0.015 * k, -5.0 + (STALL_FRACTION + 0.02) * 4.0 * (k - 200) / 1000)
    res3 = _curve_result(y3, sat=-1.0)
    assert stalled(res3) is res3
    # not followed far enough for the slope to reach saturation: cannot tell, untouched
    res4 = _curve_result(y[:400], sat=-1.0)
    assert stalled(res4) is res4


@pytest.mark.parametrize("metric", ["euclidean", "chebyshev"])
def test_uniform_motion_gives_a_flat_curve_at_the_theiler_distance(metric):
    """Analytic oracle. x_n = a + b n embedded in one dimension: the nearest neighbour outside
    the Theiler window w is w + 1 samples away, at distance (w + 1)|b|, and the pair keeps that
    distance for ever, so ln d(k) = ln((w + 1)|b|) at every step."""
    w, b = 5, 0.003
    x = 0.1 + b * np.arange(2000)
    res = lyap_rosenstein(x, dim=1, tau=1, theiler=w, max_steps=50, aggregate="mean",
                          fit_range=(5, 40), metric=metric)
    np.testing.assert_allclose(res.curve.log_divergence, math.log((w + 1) * b), atol=1e-12)
    assert res.exponent == pytest.approx(0.0, abs=1e-12)


def test_a_uniformly_stretching_series_gives_its_stretching_rate():
    """Analytic oracle. x_n = a^n: every pair's distance grows by the factor a per step,
    |a^(i+k) - a^(j+k)| = a^k |a^i - a^j|, so ln d(k) rises by exactly ln a per step and the
    exponent is ln a per sample (here per unit time with dt = 1)."""
    a = 1.001
    x = a ** np.arange(2000.0)
    res = lyap_rosenstein(x, dim=1, tau=1, theiler=5, max_steps=50, aggregate="mean",
                          fit_range=(5, 40))
    np.testing.assert_allclose(np.diff(res.curve.log_divergence), math.log(a), rtol=1e-9)
    assert res.exponent == pytest.approx(math.log(a), rel=1e-9)

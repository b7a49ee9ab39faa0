"""Kantz exponent: naive twins of the kernels, known systems, noise (tiers 2 and 4).

Reference values: Sprott (2003), see docs/references.md. TISEAN's lyap_k reaches
+0.3 % on Lorenz at N = 1e5 (median over 5 radii).
"""
import math

import numpy as np
import pytest

from nolds_sc import _kernels, datasets, lyap_kantz
from nolds_sc.results import LyapunovResult
from tests import naive


@pytest.mark.parametrize("metric", [0, 1])
@pytest.mark.parametrize("grid", [False, True])
def test_knn_within_radius_equals_brute_force(rng, metric, grid):
    pts = rng.integers(0, 3, size=(400, 2)).astype(float) if grid else rng.normal(size=(400, 3))
    tree = _kernels.kdtree_build(pts, 6)
    queries = np.arange(0, 400, 3, dtype=np.int64)
    for radius in (np.inf, 0.9):
        idx, _ = _kernels.kdtree_knn_theiler(pts, queries, *tree, 4, metric, 6, radius, 8)
        ref = naive.knn_within(pts, 4, 6, radius, "euclidean" if metric == 0 else "chebyshev")
        for q, i in enumerate(queries):
            assert [j for j in idx[q] if j >= 0] == ref[i]


def test_curve_equals_naive_twin():
    x = datasets.henon(700, random_state=5)[:, 0]
    res = lyap_kantz(x, dim=2, theiler=3, max_steps=8, radii=[0.05], max_neighbors=5,
                     n_references=10_000, n_boot=0)
    y, cnt = naive.kantz_curve(x, 2, 1, 3, 8, 0.05, 5)
    np.testing.assert_allclose(res.curve.log_divergence, y, rtol=1e-10)
    np.testing.assert_array_equal(res.curve.counts, cnt)


def test_henon():
    """N = 1e4: interval half-width about 3 %; tolerance 3 %."""
    res = lyap_kantz(datasets.henon(10_000, random_state=1)[:, 0], dim=2)
    assert isinstance(res, LyapunovResult) and res.method == "kantz"
    assert abs(res.exponent / 0.41922 - 1) < 0.03
    assert len(res.by_radius) == 5


def test_lorenz():
    """Lorenz x, N = 1e5, dim 5, tau 10: the issue's target is 3 % (TISEAN lyap_k: +0.3 %)."""
    x = datasets.lorenz(100_000, random_state=1)[:, 0]
    res = lyap_kantz(x, dim=5, tau=10, dt=0.01)
    assert abs(res.exponent / 0.9056 - 1) < 0.03
    assert res.ci95[0] <= 0.9056 <= res.ci95[1]
    assert res.exponent_bits == pytest.approx(res.exponent / math.log(2))


def test_white_noise_has_no_exponent(rng):
    res = lyap_kantz(rng.normal(size=8000), dim=4)
    assert math.isnan(res.exponent) and not any(r["scaling_region"] for r in res.by_radius)
    assert res.warnings and "no radius gives a scaling region" in res.warnings[0]


def test_round_trip():
    res = lyap_kantz(datasets.henon(3000, random_state=2)[:, 0], dim=2)
    assert LyapunovResult.from_dict(res.to_dict()).to_dict() == res.to_dict()


def test_the_medians_own_warnings_are_python_warnings_too():
    # the noise warning (and the radius warnings) were recorded in .warnings but not emitted
    from nolds_sc.results import EstimateWarning

    x = datasets.henon(5000, random_state=1)[:, 0]
    x = x + 0.05 * x.std() * np.random.default_rng(0).standard_normal(x.size)
    with pytest.warns(EstimateWarning, match="the record carries noise of about"):
        res = lyap_kantz(x, dim=2, tau=1)
    assert any("the record carries noise" in w for w in res.warnings)


@pytest.mark.parametrize("record", ["noise", "henon_noisy", "lorenz_short"])
def test_every_recorded_warning_is_emitted_once_and_nothing_else(record):
    # issue #17: one warning per radius was emitted, and recorded warnings were not all emitted
    import warnings

    r = np.random.default_rng(0)
    x, kw = {"noise": (r.normal(size=5000), dict(dim=3)),
             "henon_noisy": (datasets.henon(5000, random_state=1)[:, 0] + 0.05 * r.normal(size=5000),
                             dict(dim=2)),
             "lorenz_short": (datasets.lorenz(3000, random_state=1)[:, 0],
                              dict(dim=3, tau=10, dt=0.01))}[record]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = lyap_kantz(x, **kw)
    assert sorted(str(w.message) for w in caught) == sorted(res.warnings)


def test_a_reversed_fit_range_is_refused():
    x = datasets.henon(3000, random_state=2)[:, 0]
    with pytest.raises(ValueError, match="k0 < k1"):
        lyap_kantz(x, dim=2, fit_range=(8, 3))


def test_with_an_even_number_of_radii_the_exponent_is_that_of_the_curve_shown():
    # issue #17: the mean of the two middle radii was reported beside the lower one's curve/fit
    x = datasets.henon(10_000, random_state=1)[:, 0]
    res = lyap_kantz(x, dim=2, radii=[0.02, 0.04, 0.08, 0.16])
    good = [b for b in res.by_radius if b["scaling_region"]]
    assert len(good) % 2 == 0
    lower_middle = sorted(good, key=lambda b: b["exponent"])[(len(good) - 1) // 2]
    assert res.exponent == lower_middle["exponent"]
    assert res.fit.fit_range == lower_middle["fit_range"]
    assert res.fit.slope / res.params["dt"] == pytest.approx(res.exponent, rel=1e-12)


def test_refitting_a_kantz_result_keeps_its_label_and_radii():
    # issue #17: refit_rosenstein(kantz result) relabelled it "rosenstein"
    from nolds_sc import refit_rosenstein

    res = lyap_kantz(datasets.henon(5000, random_state=2)[:, 0], dim=2)
    again = refit_rosenstein(res, fit_range=(1, 6))
    assert again.method == "kantz" and again.by_radius == res.by_radius
    assert again.fit.fit_range == (1, 6)

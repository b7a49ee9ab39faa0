"""divergence_curve and fit_divergence: the curve apart from the decision (issue #17 item 2).

The curve must be the one the estimators report, and the decision read from it the one they
make: both are checked against lyap_rosenstein / lyap_kantz on the same record. Reference value:
Hénon's largest exponent 0.41922 (Sprott, Chaos and Time-Series Analysis, 2003, Appendix A).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from nolds_sc import (NoScalingRegionWarning, datasets, divergence_curve, fit_divergence, lyap_kantz,
                      lyap_rosenstein, refit_rosenstein)
from nolds_sc.results import DivergenceCurve, LyapunovResult


@pytest.fixture(scope="module")
def henon_x():
    return datasets.henon(10_000, random_state=7)[:, 0]


@pytest.mark.parametrize("method", ["rosenstein", "kantz"])
def test_the_curve_is_the_estimators_curve(henon_x, method):
    est = lyap_rosenstein if method == "rosenstein" else lyap_kantz
    res = est(henon_x, dim=2)
    curve = divergence_curve(henon_x, dim=2, method=method)
    assert isinstance(curve, DivergenceCurve)
    np.testing.assert_array_equal(curve.log_divergence, res.curve.log_divergence)
    np.testing.assert_array_equal(curve.counts, res.curve.counts)
    assert curve.saturation_level == res.curve.saturation_level


@pytest.mark.parametrize("method", ["rosenstein", "kantz"])
def test_the_decision_on_a_result_is_the_estimators(henon_x, method):
    est = lyap_rosenstein if method == "rosenstein" else lyap_kantz
    res = est(henon_x, dim=2)
    again = fit_divergence(res)
    assert isinstance(again, LyapunovResult) and again.method == method
    assert again.fit.fit_range == res.fit.fit_range and again.exponent == res.exponent
    assert abs(again.exponent / 0.41922 - 1) < 0.03
    lo, hi = again.ci95
    assert lo < again.exponent < hi


def test_a_bare_curve_gives_the_same_fit(henon_x):
    res = lyap_rosenstein(henon_x, dim=2)
    fitted = fit_divergence(divergence_curve(henon_x, dim=2), dim=2, n_samples=henon_x.size)
    assert fitted.fit.fit_range == res.fit.fit_range and fitted.exponent == res.exponent
    # no per-block data in a curve: the interval is the window sensitivity plus the systematic
    # term, not the bootstrap; it still holds the reference
    assert fitted.ci95[0] < 0.41922 < fitted.ci95[1]


def test_a_given_range_is_refit_rosenstein(henon_x):
    res = lyap_rosenstein(henon_x, dim=2)
    a = fit_divergence(res, fit_range=(1, 8))
    b = refit_rosenstein(res, fit_range=(1, 8))
    assert a.exponent == b.exponent and a.fit.fit_range == (1, 8) and a.fit.chosen == "user"
    assert a.exponent == pytest.approx(np.polyfit(np.arange(1, 9), res.curve.log_divergence[1:9], 1)[0])


def test_noise_gives_no_number():
    x = np.random.default_rng(3).normal(size=5000)
    with pytest.warns(NoScalingRegionWarning):
        res = fit_divergence(divergence_curve(x, dim=3), dim=3)
    assert math.isnan(res.exponent) and res.divergence == "immediate"


def test_bad_arguments(henon_x):
    res = lyap_rosenstein(henon_x, dim=2)
    with pytest.raises(ValueError, match="fit_range must satisfy"):
        fit_divergence(res, fit_range=(5, 10**6))
    with pytest.raises(ValueError, match="fit_range must satisfy"):
        fit_divergence(res, fit_range=(8, 3))
    with pytest.raises(TypeError, match="DivergenceCurve or a LyapunovResult"):
        fit_divergence(np.arange(10.0))
    with pytest.raises(ValueError, match="unknown method"):
        divergence_curve(henon_x, dim=2, method="wolf")

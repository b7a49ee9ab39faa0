"""lyap_consensus: the decision rules on constructed member rows, then known systems.

Known values: Lorenz (10, 28, 8/3) 0.9056 per time unit, Hénon (1.4, 0.3) 0.41922 per
iteration (J. C. Sprott, Chaos and Time-Series Analysis, Oxford 2003, Appendix A).
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from nolds_sc import datasets
from nolds_sc.consensus import (CONSENSUS_RTOL, _decide, contradiction, declined, lyap_consensus,
                               unsupported)
from nolds_sc.results import ConsensusResult, EstimateWarning


def _row(name, lam, lo, hi, dim=3, status="exponential"):
    return dict(name=name, dim=dim, exponent=lam, ci95=(lo, hi), status=status, result=None)


def _rows(r, k, s, r1, k1):
    out = {}
    for name, v, dim in (("rosenstein", r, 3), ("kantz", k, 3), ("spectrum", s, 3),
                         ("rosenstein_dim+1", r1, 4), ("kantz_dim+1", k1, 4)):
        out[name] = _row(name, v, v * 0.95, v * 1.05, dim) if v is not None else _row(
            name, math.nan, math.nan, math.nan, dim, "bounded")
    return out


def test_kantz_and_wolf_need_the_divergence_the_curves_show():
    """`nolds-sc lyap --method kantz|wolf` (consensus.declined): a number whose record shows no
    exponential divergence in Rosenstein's curve is "unsupported"; Wolf, who has no curve of its
    own, also needs Rosenstein's or Kantz's curve to have a straight part; a contradiction is
    reported first; Rosenstein's own number is never "unsupported" (its curve is the test)."""
    nan = math.nan
    wolf = _row("wolf", 0.7, 0.35, 1.1)
    kan = _row("kantz", 0.8, 0.6, 1.0)
    flat = _row("rosenstein", nan, nan, nan, status="non-exponential")
    assert declined([flat, kan, wolf], name="wolf")[0] == "unsupported"
    assert "Rosenstein's curve at this embedding shows no exponential divergence" in unsupported(
        [flat, kan, wolf], name="wolf")
    assert declined([flat, kan], name="kantz")[0] == "unsupported"
    for status in ("immediate", "stalled"):
        assert unsupported([dict(flat, status=status), kan], name="kantz") is not None
    # Rosenstein bounded (a flat curve, not "no straight part"): Kantz's straight part suffices
    bounded = _row("rosenstein", 0.02, -0.01, 0.9, status="bounded")
    assert declined([bounded, kan, wolf], name="wolf") is None
    assert declined([bounded, kan], name="kantz") is None
    # ... but not with Kantz stalled too: no curve shows the divergence Wolf measures
    stalled = _row("kantz", nan, nan, nan, status="stalled")
    verdict, why = declined([bounded, stalled, wolf], name="wolf")
    assert verdict == "unsupported" and "neither Rosenstein's nor Kantz's" in why
    # both curves exponential and overlapping: Wolf is reported
    assert declined([_row("rosenstein", 0.75, 0.6, 0.9), kan, wolf], name="wolf") is None
    # intervals that exclude each other: contradicted, whatever the curves say
    far = _row("spectrum", 3.0, 2.0, 4.0)
    assert declined([_row("rosenstein", 0.75, 0.6, 0.9), kan, far, wolf], name="wolf")[0] == "contradicted"
    assert declined([_row("rosenstein", 0.75, 0.6, 0.9), far, kan], name="kantz")[0] == "contradicted"
    assert unsupported([flat, kan], name="rosenstein") is None
    # the spectrum's lambda_1 (nolds-sc lyapspec) is held to Wolf's rule
    spec = _row("spectrum", 0.9, 0.4, 1.4)
    assert declined([flat, stalled, spec], name="spectrum")[0] == "unsupported"
    assert declined([bounded, kan, spec], name="spectrum") is None
    assert declined([_row("rosenstein", 3.0, 2.8, 3.2), kan, spec], name="spectrum")[0] == "contradicted"
    assert unsupported([flat, _row("wolf", nan, nan, nan)], name="wolf") is None  # no number


def test_contradiction_needs_intervals_that_do_not_overlap():
    """Two 95 % intervals that do not overlap cannot both hold the exponent: the default
    estimate is then "not determined"; touching, overlapping or absent ones contradict nothing."""
    ros = _row("rosenstein", 0.15, -0.05, 0.22)
    far = [ros, _row("kantz", math.nan, math.nan, math.nan, status="bounded"),
           _row("spectrum", 0.9, 0.32, 1.49)]
    why = contradiction(far)
    assert why.startswith("not determined") and "lambda_1's 0.9" in why and "Kantz" not in why
    assert contradiction([ros, _row("spectrum", 0.9, 0.22, 1.49)]) is None  # touching
    assert contradiction([ros, _row("kantz", 0.2, 0.1, 0.3)]) is None
    assert contradiction([ros]) is None
    # a number that is not the default's own: nothing to contradict
    assert contradiction([_row("rosenstein", math.nan, math.nan, math.nan), far[2]]) is None
    both = contradiction([ros, _row("kantz", 0.5, 0.4, 0.6), far[2]])
    assert "Kantz's 0.5" in both and "lambda_1's 0.9" in both


def test_a_bounded_number_is_contradicted_by_a_positive_interval_elsewhere():
    """A "bounded" Rosenstein curve has an interval that reaches the rate the flat curve cannot
    exclude (divergence.bounded_resolution), so it overlaps most things; what contradicts it is
    another method whose interval lies above zero (the record's other evidence says chaos)."""
    flat = _row("rosenstein", 0.02, -0.01, 0.3, status="bounded")
    why = contradiction([flat, _row("kantz", 0.14, 0.10, 0.18)])  # overlaps, but above zero
    assert why.startswith("not determined") and "stays flat" in why and "Kantz's 0.14" in why
    assert contradiction([flat, _row("kantz", 0.14, -0.02, 0.30)]) is None  # not above zero
    assert contradiction([flat, _row("kantz", -0.01, -0.03, 0.01, status="bounded")]) is None
    # the same intervals without the label: overlap, no contradiction
    assert contradiction([dict(flat, status="exponential"), _row("kantz", 0.14, 0.10, 0.18)]) is None


def test_agreeing_members_give_their_median_and_the_hull_of_their_intervals():
    """Three members within 25 %: the median of the three; the interval spans the members."""
    est, (lo, hi), reason, trusted = _decide(_rows(1.0, 1.1, 0.95, 1.02, 1.08), CONSENSUS_RTOL)
    assert reason == ""
    assert est == pytest.approx(1.0)  # median of 1.0, 1.1, 0.95
    # the hull of Rosenstein's and Kantz's intervals (and their dim+1 twins') and of all values:
    # the spectrum's value 0.95 is the lowest point, its own interval (0.9025) is not used
    assert lo == pytest.approx(0.95) and hi == pytest.approx(1.1 * 1.05)
    assert set(trusted) == {"rosenstein", "kantz", "spectrum", "rosenstein_dim+1", "kantz_dim+1"}


def test_dimension_sensitivity_means_not_determined():
    est, ci, reason, _ = _decide(_rows(1.0, 1.05, 1.0, 1.4, 1.05), 0.25)
    assert math.isnan(est) and math.isnan(ci[0])
    assert "depends on the embedding dimension" in reason and "dim=5" in reason


def test_disagreeing_methods_mean_not_determined():
    est, _, reason, _ = _decide(_rows(1.0, 1.6, 2.4, 1.0, 1.6), 0.25)
    assert math.isnan(est) and "disagree" in reason
    # the same spread is accepted with a looser tolerance: the largest agreeing group wins
    est, _, reason, trusted = _decide(_rows(1.0, 1.6, 2.4, 1.0, 1.6), 0.7)
    assert est == pytest.approx(1.3) and reason == ""  # Rosenstein and Kantz: 1.6 <= 1.7 x 1.0
    assert "spectrum" not in trusted


def test_two_agreeing_methods_outvote_the_third():
    est, (lo, hi), reason, trusted = _decide(_rows(1.0, 1.1, 2.0, 1.02, 1.08), 0.25)
    assert reason == "" and est == pytest.approx(1.05)  # median of Rosenstein and Kantz
    assert "spectrum" not in trusted and hi == pytest.approx(1.1 * 1.05)


def test_no_divergence_in_rosenstein_and_kantz_means_not_determined():
    est, _, reason, _ = _decide(_rows(None, None, 0.5, None, None), 0.25)
    assert math.isnan(est) and "neither Rosenstein nor Kantz" in reason


def test_a_single_method_is_not_enough():
    est, _, reason, _ = _decide(_rows(1.0, None, None, 1.0, None), 0.25)
    assert math.isnan(est) and "only one method" in reason


def test_lorenz_is_determined_and_its_interval_holds_the_published_value():
    x = datasets.lorenz(20_000, random_state=1)[:, 0]
    res = lyap_consensus(x, dim=3, tau=17, dt=0.01)
    assert res.determined
    assert res.ci95[0] <= 0.9056 <= res.ci95[1]
    assert res.exponent == pytest.approx(0.9056, rel=0.15)
    assert res.rosenstein is not None and res.rosenstein.method == "rosenstein"
    assert [m["name"] for m in res.members] == ["rosenstein", "kantz", "spectrum",
                                                "rosenstein_dim+1", "kantz_dim+1"]


def test_henon_is_determined():
    x = datasets.henon(10_000, random_state=0)[:, 0]
    res = lyap_consensus(x, dim=2, tau=1)
    assert res.determined and res.ci95[0] <= 0.41922 <= res.ci95[1]


def test_white_noise_is_not_determined(rng):
    with pytest.warns(EstimateWarning, match="not determined"):
        res = lyap_consensus(rng.normal(size=10_000), dim=3)
    assert not res.determined and math.isnan(res.exponent)
    assert res.warnings and res.warnings[0].startswith("not determined: ")


def test_to_dict_round_trips_and_is_json():
    x = datasets.henon(5_000, random_state=0)[:, 0]
    res = lyap_consensus(x, dim=2)
    d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
    back = ConsensusResult.from_dict(d)
    assert back.exponent == res.exponent and back.trusted == res.trusted
    assert back.rosenstein.exponent == res.rosenstein.exponent
    assert "ConsensusResult(" in repr(res) and len(repr(res)) < 300


def test_bad_parameters_and_too_short_series_are_rejected():
    with pytest.raises(ValueError, match="series has 40 samples"):
        lyap_consensus(np.sin(np.arange(40.0)), dim=5)
    x = np.sin(np.arange(1000) * 0.1)
    with pytest.raises(ValueError, match="unknown member"):
        lyap_consensus(x, dim=2, members=("wolf",))
    with pytest.raises(ValueError, match="rtol"):
        lyap_consensus(x, dim=2, rtol=-1)


def test_the_cross_check_members_can_read_the_first_samples_only():
    """others_max_samples: every member but Rosenstein at dim runs on the first samples (what
    the default `nolds-sc lyap` does above 2x10^5 samples): the Kantz member is then exactly
    lyap_kantz of the shortened record, Rosenstein that of the whole one."""
    from nolds_sc import lyap_kantz, lyap_rosenstein

    x = datasets.henon(8000, random_state=4)[:, 0]
    res = lyap_consensus(x, dim=2, members=("rosenstein", "kantz"), others_max_samples=3000)
    rows = {m["name"]: m for m in res.members}
    assert rows["kantz"]["exponent"] == lyap_kantz(x[:3000], dim=2).exponent
    assert rows["rosenstein"]["exponent"] == lyap_rosenstein(x, dim=2).exponent
    assert res.params["others_max_samples"] == 3000

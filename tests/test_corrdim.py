"""Correlation dimension (nolds_sc.corrdim): naive twin of the pair counts, analytic C(r),
Takens-Theiler on an exact power law, published values (Hénon, Lorenz), negative controls,
contract and CLI."""
from __future__ import annotations

import json
import math
import warnings

import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nolds_sc import datasets
from nolds_sc.cli import main
from nolds_sc.corrdim import (CorrelationDimensionResult, NoSaturationWarning,
                              corrdim_min_length, correlation_dimension, correlation_sums,
                              plot_corrdim, takens_theiler)
from nolds_sc.embed import delay_embed
from nolds_sc.results import EstimateWarning


# ------------------------------------------------------------------------------------------
# naive twin: O(N^2) loops, distances accumulated in the kernel's order (so equal bit for bit)


def naive_counts(points, radii, theiler, refs=None, metric="euclidean"):
    pts = np.asarray(points, float)
    m, d = pts.shape
    refs = np.arange(m) if refs is None else np.asarray(refs)
    r2 = radii * radii if metric == "euclidean" else np.asarray(radii, float)
    counts = np.zeros(len(radii), np.int64)
    total = 0
    j = np.arange(m)
    for i in refs:
        acc = np.zeros(m)
        for k in range(d):
            t = pts[:, k] - pts[i, k]
            acc = acc + t * t if metric == "euclidean" else np.maximum(acc, np.abs(t))
        ok = np.abs(j - i) > theiler
        total += int(ok.sum())
        dd = acc[ok]
        counts += (dd[None, :] <= r2[:, None]).sum(axis=1)
    return counts, total


CASES = [
    ("gauss2", lambda rng: rng.normal(size=(700, 2)), 0),
    ("gauss5", lambda rng: rng.normal(size=(600, 5)), 3),
    ("henon3", lambda rng: np.ascontiguousarray(delay_embed(datasets.henon(800, random_state=3)[:, 0], dim=3, tau=1)), 2),
    ("lorenz4", lambda rng: np.ascontiguousarray(delay_embed(datasets.lorenz(900, random_state=2)[:, 0], dim=4, tau=5)), 40),
    # integer grid: many exact ties, distances equal to radii, duplicated points
    ("grid", lambda rng: rng.integers(0, 6, size=(500, 3)).astype(float), 1),
]


@pytest.mark.parametrize("metric", ["euclidean", "chebyshev"])
@pytest.mark.parametrize("name, make, theiler", CASES, ids=[c[0] for c in CASES])
def test_pair_counts_equal_naive_twin(name, make, theiler, metric):
    rng = np.random.default_rng(7)
    pts = make(rng)
    if name == "grid":
        radii = np.arange(1.0, 8.0) if metric == "chebyshev" else np.sqrt(np.arange(1.0, 30.0))
    else:
        dist = np.sqrt(((pts[:50, None, :] - pts[None, :, :]) ** 2).sum(-1)).ravel()
        radii = np.geomspace(np.quantile(dist[dist > 0], 0.001), np.quantile(dist, 0.6), 25)
    counts, total = correlation_sums(pts, radii, theiler=theiler, metric=metric)
    want, want_total = naive_counts(pts, radii, theiler, metric=metric)
    np.testing.assert_array_equal(counts, want)
    assert total == want_total
    refs = np.sort(rng.choice(pts.shape[0], size=97, replace=False))
    counts, total = correlation_sums(pts, radii, theiler=theiler, refs=refs, metric=metric)
    want, want_total = naive_counts(pts, radii, theiler, refs=refs, metric=metric)
    np.testing.assert_array_equal(counts, want)
    assert total == want_total


@settings(max_examples=40, deadline=None)
@given(n=st.integers(2, 120), d=st.integers(1, 4), theiler=st.integers(0, 10),
       seed=st.integers(0, 2**31), metric=st.sampled_from(["euclidean", "chebyshev"]),
       quantize=st.booleans())
def test_pair_counts_equal_naive_twin_property(n, d, theiler, seed, metric, quantize):
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n, d))
    if quantize:  # ties and duplicates
        pts = np.round(pts, 1)
    radii = np.geomspace(0.05, 3.0, 12)
    counts, total = correlation_sums(pts, radii, theiler=theiler, metric=metric)
    want, want_total = naive_counts(pts, radii, theiler, metric=metric)
    np.testing.assert_array_equal(counts, want)
    assert total == want_total and np.all(np.diff(counts) >= 0) and counts[-1] <= total


def test_estimator_counts_equal_naive_twin_for_every_dimension():
    """The whole pipeline (embedding, automatic radii, blocks, normalisation) on a small input
    with every delay vector a reference point."""
    x = datasets.lorenz(1500, random_state=5)[:, 0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = correlation_dimension(x, dims=[1, 2, 4], tau=6, theiler=30, n_references=10**6)
    m_min = x.size - 3 * 6
    for q, m in enumerate(res.dims):
        pts = delay_embed(x, dim=int(m), tau=6)
        want, total = naive_counts(pts, res.radii[q], 30, refs=np.arange(m_min))
        np.testing.assert_array_equal(res.pair_counts[q], want)
        np.testing.assert_allclose(res.correlation_sum[q], want / total, rtol=1e-15)
    assert res.n_references == m_min and any("exceeds" in w for w in res.warnings)


def test_counts_identical_for_any_thread_count():
    pts = np.ascontiguousarray(delay_embed(datasets.henon(3000, random_state=1)[:, 0], dim=3, tau=1))
    radii = np.geomspace(1e-3, 0.5, 30)
    n0 = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = correlation_sums(pts, radii, theiler=2)[0]
    finally:
        numba.set_num_threads(n0)
    np.testing.assert_array_equal(one, correlation_sums(pts, radii, theiler=2)[0])


# ------------------------------------------------------------------------------------------
# analytic oracles


def test_unit_square_correlation_sum_is_exact_formula():
    """Two independent uniform points of the unit square lie within r (<= 1) with probability
    pi r^2 - 8 r^3 / 3 + r^4 / 2 (the distance distribution of the square, e.g. Philip 2007).
    With 3000 points the U-statistic's standard error is below 0.5 % of C at these radii, so
    3 % is more than 6 standard errors."""
    pts = np.random.default_rng(11).uniform(size=(3000, 2))
    r = np.array([0.05, 0.1, 0.2, 0.4, 0.7])
    counts, total = correlation_sums(pts, r, theiler=0)
    exact = np.pi * r**2 - 8 * r**3 / 3 + r**4 / 2
    np.testing.assert_allclose(counts / total, exact, rtol=0.03)


def test_circle_correlation_sum_is_exact_formula():
    """Uniform points on the unit circle: the chord 2 sin(D/2), D uniform on [0, pi], is <= r
    with probability (2 / pi) arcsin(r / 2): C(r) ~ r / pi, dimension 1."""
    th = np.random.default_rng(12).uniform(0, 2 * np.pi, size=3000)
    pts = np.column_stack([np.cos(th), np.sin(th)])
    r = np.array([0.01, 0.05, 0.2, 1.0, 1.8])
    counts, total = correlation_sums(pts, r, theiler=0)
    np.testing.assert_allclose(counts / total, 2 / np.pi * np.arcsin(r / 2), rtol=0.03)


def test_takens_theiler_of_an_exact_power_law_is_its_exponent():
    r = np.geomspace(1e-3, 1.0, 30)
    for dim in (0.7, 1.26, 2.05):
        np.testing.assert_allclose(takens_theiler(r, (r / 2.0) ** dim), dim, rtol=1e-12)
    # 2-D rows (the bootstrap) equal row by row; zeros below the first count give NaN there
    c = np.vstack([(r / 2.0) ** 1.5, np.where(r < 0.01, 0.0, (r / 2.0) ** 1.5)])
    out = takens_theiler(r, c)
    np.testing.assert_allclose(out[0], 1.5, rtol=1e-12)
    assert np.all(np.isnan(out[1][r < 0.01])) and np.allclose(out[1][r >= 0.01], 1.5, rtol=1e-12)


def test_circle_series_has_dimension_one():
    """sin(0.05 n): the delay vectors lie on a closed curve (an ellipse): dimension 1 exactly."""
    x = np.sin(0.05 * np.arange(20000))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = correlation_dimension(x, dims=range(1, 6), n_references=3000)
    assert abs(res.dimension - 1.0) < 0.03
    assert res.ci95[0] <= 1.0 <= res.ci95[1]
    assert abs(res.takens_dimension - 1.0) < 0.03


def test_quasiperiodic_torus_series_has_dimension_near_two():
    """sin(t) + sin(sqrt(2) t), t = 0.5 n: a 2-torus. Its delay vectors carry a positive bias at
    this length (local slopes 2.05-2.1 over the scaling region, from the curvature of the
    embedded torus and the spacing of the windings), so the test asks for 2 within 0.15 and a
    clear separation from both 1 and 3."""
    t = 0.5 * np.arange(20000)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = correlation_dimension(np.sin(t) + np.sin(np.sqrt(2) * t), dims=range(1, 7), n_references=3000)
    assert abs(res.dimension - 2.0) < 0.15


# ------------------------------------------------------------------------------------------
# published values


def test_henon_correlation_dimension():
    """Grassberger & Procaccia (1983, PRL 50, 346): nu = 1.21 +- 0.01 for the Hénon map
    (a = 1.4, b = 0.3). The local slope of Hénon's C(r) oscillates by +-0.05 (lacunarity), so
    the fitted window moves the estimate: at N = 2e4 with 5000 reference points seeds 1-5 gave
    GP 1.208, 1.241, 1.243, 1.216, 1.247 and Takens-Theiler 1.204, 1.208, 1.233, 1.205, 1.199,
    each GP interval holding 1.21. One record is asked for 1.21 within 0.04 (GP) and 0.03
    (Takens-Theiler), the spread over records, and an interval that holds 1.21."""
    x = datasets.henon(20000, random_state=1)[:, 0]
    res = correlation_dimension(x, dims=range(1, 7), n_references=5000)
    assert abs(res.dimension - 1.21) <= 0.04
    assert res.ci95[0] <= 1.21 <= res.ci95[1]
    assert abs(res.takens_dimension - 1.21) <= 0.03
    assert res.saturation_dim == 2 and res.params["tau"] == 1 and res.reason is None


def test_lorenz_correlation_dimension():
    """Grassberger & Procaccia (1983): nu = 2.05 +- 0.01 for Lorenz (10, 28, 8/3). From the x
    component, N = 1e5 at dt = 0.01 (1000 time units), the estimate varies with the record by
    about +-0.03 (seeds 1-4: GP 2.066, 2.066, 2.071, 2.013, every interval holding 2.05;
    Takens-Theiler 2.043, 2.047, 2.042, 2.030), so one record is asked for 2.05 within 0.05 and
    an interval that contains 2.05; the mean over records is the slow test below."""
    x = datasets.lorenz(100000, random_state=1)[:, 0]
    res = correlation_dimension(x)
    assert abs(res.dimension - 2.05) <= 0.05
    assert res.ci95[0] <= 2.05 <= res.ci95[1]
    assert abs(res.takens_dimension - 2.05) <= 0.05
    assert 2 <= res.saturation_dim <= 4


@pytest.mark.slow
def test_henon_correlation_dimension_over_records():
    """The mean over five records of 1e5 samples (the default settings) lies within GP's
    1.21 +- 0.01, and every interval holds 1.21. Measured 2026-12-24: seeds 1-5 gave 1.2035,
    1.2135, 1.2079, 1.2042, 1.1960 (mean 1.205; at 2e4 samples the mean is 1.224, as the
    fitted window moves along the oscillating local slope with N: docs/performance.md)."""
    est = []
    for seed in (1, 2, 3, 4, 5):
        res = correlation_dimension(datasets.henon(100000, random_state=seed)[:, 0])
        assert res.ci95[0] <= 1.21 <= res.ci95[1]
        est.append(res.dimension)
    assert abs(np.mean(est) - 1.21) <= 0.01


@pytest.mark.slow
def test_lorenz_correlation_dimension_over_records():
    """The mean over four records of 1e5 samples lies within GP's 2.05 +- 0.02."""
    est = []
    for seed in (1, 2, 3, 4):
        res = correlation_dimension(datasets.lorenz(100000, random_state=seed)[:, 0])
        assert res.ci95[0] <= 2.05 <= res.ci95[1]
        est.append(res.dimension)
    assert abs(np.mean(est) - 2.05) <= 0.02


# ------------------------------------------------------------------------------------------
# negative controls: noise and short records are "not determined"


@pytest.mark.parametrize("kind", ["gauss", "uniform"])
def test_white_noise_does_not_saturate(kind):
    rng = np.random.default_rng(1)
    x = rng.normal(size=5000) if kind == "gauss" else rng.uniform(size=5000)
    with pytest.warns(NoSaturationWarning, match="does not saturate"):
        res = correlation_dimension(x, n_references=1500)
    assert math.isnan(res.dimension) and math.isnan(res.takens_dimension)
    assert not res.saturated and res.saturation_dim is None
    assert "does not saturate" in res.reason
    fin = res.slopes[np.isfinite(res.slopes)]
    assert fin.size >= 3 and np.all(np.diff(fin) > 0.5)  # nu(m) keeps rising with m
    d = res.to_dict()
    assert d["dimension"] is None and d["ci95"] == [None, None]
    back = CorrelationDimensionResult.from_dict(json.loads(json.dumps(d)))
    assert math.isnan(back.dimension) and back.to_dict() == d


def test_short_lorenz_record_is_not_determined():
    x = datasets.lorenz(2000, random_state=1)[:, 0]
    with pytest.warns(NoSaturationWarning):
        res = correlation_dimension(x)
    assert math.isnan(res.dimension) and res.reason
    assert any("not determined" in w for w in res.warnings)


def test_plateau_rule_and_eckmann_ruelle_limit():
    """The plateau is the longest run of the highest dimensions within 5 % of its mean; an
    estimate above 2 log10(N) (Eckmann & Ruelle 1992) is not determined."""
    from nolds_sc.corrdim import _decide

    dims = np.arange(1, 7)
    vals = np.array([1.0, 1.9, 2.35, 2.40, 2.45, 2.42])
    win = [(0.01, 0.01)] * 6
    boot = np.tile(vals, (50, 1))
    est, ci, sat, members, reason = _decide("GP", vals, win, boot, dims, 0.05, 3, 10**5)
    assert reason is None and sat == 3 and members.tolist() == [3, 4, 5, 6]
    assert est == pytest.approx(np.mean(vals[2:]))
    half = 0.5 * (2.45 - 2.35)  # window and dimension spreads in quadrature (bootstrap flat)
    assert ci == pytest.approx((est - math.hypot(0.01, half), est + math.hypot(0.01, half)))
    est, ci, sat, members, reason = _decide("GP", vals, win, boot, dims, 0.05, 3, 10)
    assert math.isnan(est) and "Eckmann" in reason and "2 log10(N) = 2" in reason
    rising = np.array([1.0, 2.0, 3.0, 3.9, 4.8, 5.6])
    est, _, sat, _, reason = _decide("GP", rising, win, boot, dims, 0.05, 3, 10**5)
    assert math.isnan(est) and sat is None and "does not saturate" in reason
    est, _, _, _, reason = _decide("GP", np.array([1.0, np.nan, 2.0, np.nan, np.nan, np.nan]),
                                   win, boot, dims, 0.05, 3, 10**5)
    assert math.isnan(est) and "only 2 of 6 dimensions" in reason


# ------------------------------------------------------------------------------------------
# contract


def test_bad_input_is_rejected_with_a_clear_message():
    with pytest.raises(ValueError, match="NaN or infinite"):
        correlation_dimension(np.array([1.0, np.nan] * 500))
    with pytest.raises(ValueError, match="one-dimensional"):
        correlation_dimension(np.ones((100, 3)))
    with pytest.raises(ValueError, match=r"series has 150 samples; dims up to 8, tau=5, theiler=10 "
                                         r"needs at least 157"):
        correlation_dimension(np.sin(np.arange(150)), tau=5, theiler=10)
    assert corrdim_min_length(max_dim=8, tau=5, theiler=10) == 157
    with pytest.raises(ValueError, match="unknown method"):
        correlation_dimension(np.sin(np.arange(2000)), method="ml")
    with pytest.raises(ValueError, match="radii must be"):
        correlation_dimension(np.sin(np.arange(2000)), radii=[0.5, 0.1])
    with pytest.raises(ValueError, match="geometrically spaced"):  # the fits assume one ln r step
        correlation_dimension(np.sin(np.arange(2000)), radii=np.linspace(0.01, 1.0, 30))
    with pytest.warns(EstimateWarning, match="n_references=5000 exceeds"):  # clipped, so it warns
        correlation_dimension(datasets.henon(2000, random_state=1)[:, 0], dims=[1, 2, 3], tau=1,
                              theiler=1, n_references=5000, n_boot=0)
    with pytest.raises(ValueError, match="dims is empty"):
        correlation_dimension(np.sin(np.arange(2000)), dims=[])
    with pytest.raises(ValueError, match="constant"):
        correlation_dimension(np.ones(2000), tau=1, theiler=1)


def test_result_is_frozen_readonly_deterministic_and_serialisable():
    x = datasets.henon(4000, random_state=4)[:, 0]
    a = correlation_dimension(x, dims=range(1, 5), random_state=3, n_references=1000)
    b = correlation_dimension(list(x), dims=range(1, 5), random_state=3, n_references=1000)
    assert isinstance(a, CorrelationDimensionResult)
    np.testing.assert_array_equal(a.pair_counts, b.pair_counts)
    assert a.dimension == b.dimension and a.ci95 == b.ci95
    with pytest.raises(ValueError):
        a.slopes[0] = 1.0
    with pytest.raises(dataclasses_error()):
        a.dimension = 2.0
    d = json.loads(json.dumps(a.to_dict(), allow_nan=False))
    assert CorrelationDimensionResult.from_dict(d).to_dict() == a.to_dict()
    assert {"dimension", "ci95", "dims", "slopes", "fit", "warnings"} <= set(d)
    assert d["dims"] == [1, 2, 3, 4] and len(d["fit"]) == 4 and "fit_range" in d["fit"][1]
    assert set(d["params"]["auto"]) == {"tau", "theiler", "radii"}
    assert len(repr(a)) < 300 and "CorrelationDimensionResult(gp " in repr(a)


def dataclasses_error():
    import dataclasses

    return dataclasses.FrozenInstanceError


def test_dimension_invariant_under_scaling():
    """x -> 4 x is exact in floating point: identical counts; an offset changes only rounding."""
    x = datasets.henon(8000, random_state=4)[:, 0]
    a = correlation_dimension(x, dims=range(1, 5), n_references=1000)
    b = correlation_dimension(4.0 * x, dims=range(1, 5), n_references=1000)
    c = correlation_dimension(4.0 * x + 10.0, dims=range(1, 5), n_references=1000)
    assert math.isfinite(a.dimension)
    np.testing.assert_array_equal(a.pair_counts, b.pair_counts)
    np.testing.assert_allclose(b.radii, 4.0 * a.radii, rtol=1e-13)
    assert a.dimension == pytest.approx(b.dimension, rel=1e-12)  # ln r shifts by ln 4
    assert abs(a.dimension - c.dimension) < 1e-3


def test_given_tau_theiler_radii_are_used_and_recorded():
    x = datasets.henon(4000, random_state=4)[:, 0]
    r = np.geomspace(1e-3, 0.5, 30)
    res = correlation_dimension(x, dims=[2, 3, 4], tau=1, theiler=10, radii=r, n_references=800)
    assert res.params["tau"] == 1 and res.params["theiler"] == 10 and res.params["auto"] == []
    np.testing.assert_array_equal(res.radii, np.tile(r, (3, 1)))
    assert res.n_references == 800


def test_plot_corrdim_draws_without_recomputing():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    res = correlation_dimension(datasets.henon(4000, random_state=4)[:, 0], dims=range(1, 5),
                                n_references=800)
    ax = plot_corrdim(res)
    assert len(ax.lines) >= 4
    ax = plot_corrdim(res, kind="sums")
    assert ax.get_ylabel() == "ln C(r)"
    plt.close("all")


# ------------------------------------------------------------------------------------------
# CLI


def _run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def _henon_csv(tmp_path, n=3000):
    x = datasets.henon(n, random_state=2)[:, 0]
    p = tmp_path / "h.csv"
    p.write_text("t,x\n" + "".join(f"{i},{float(v)!r}\n" for i, v in enumerate(x)))
    return str(p)


def test_cli_corrdim_json(tmp_path, capsys):
    path = _henon_csv(tmp_path)
    png = tmp_path / "cd.png"
    code, out, err = _run(["corrdim", path, "--column", "x", "--dims", "1-5", "--json",
                           "--plot", str(png)], capsys)
    assert code == 0, err
    env = json.loads(out)
    d = env["result"]
    assert {"dimension", "ci95", "dims", "slopes", "fit", "warnings"} <= set(d)
    assert d["dims"] == [1, 2, 3, 4, 5] and len(d["slopes"]) == 5
    assert env["selection"]["dt_source"] and png.stat().st_size > 1000
    code, out, _ = _run(["corrdim", path, "--column", "x", "--dims", "2,3,4", "--method", "takens",
                         "--tau", "1", "--theiler", "5"], capsys)
    assert code == 0 and "Takens-Theiler" in out and "theiler=5;" in out


@pytest.mark.parametrize("text, extra, message", [
    ("t,x\n0,1\n1,nan\n2,3\n", [], "NaN or infinite"),
    ("t,x\n" + "".join(f"{i},{np.sin(i)}\n" for i in range(60)), ["--tau", "2", "--theiler", "3"],
     r"series has 60 samples; dims up to 8, tau=2, theiler=3 needs at least 122"),
    ("t,x\n" + "".join(f"{i},{np.sin(i)}\n" for i in range(500)), ["--dims", "x-y"], "expected A-B"),
    ("t,x\n" + "".join(f"{i},1.0\n" for i in range(500)), ["--tau", "1", "--theiler", "1"], "constant"),
])
def test_cli_corrdim_bad_input_exits_2_and_writes_nothing(tmp_path, capsys, text, extra, message):
    import re

    p = tmp_path / "bad.csv"
    p.write_text(text)
    png = tmp_path / "out.png"
    code, out, err = _run(["corrdim", str(p), "--column", "x", *extra, "--plot", str(png)], capsys)
    assert code == 2 and out == ""
    assert re.search(message, err), err
    assert "Traceback" not in err and not png.exists()

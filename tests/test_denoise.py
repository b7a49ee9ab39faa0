"""Noise reduction: the noise level against the clean signal falls on Hénon and Lorenz; CLI."""
import json
import os

import numpy as np
import pytest

from nolds_sc import _kernels, datasets, lyap_rosenstein
from nolds_sc._kernels import noise_reduction as _knr
from nolds_sc.cli import main
from nolds_sc.embed import delay_embed
from nolds_sc.noise_reduction import (END_WEIGHT, DenoiseResult, denoise, noise_fraction,
                                      noise_level, plot_denoise)


# ---------------------------------------------------------------- naive twins of the kernels
def naive_lazy_pass(pts, radius, theiler, centre):
    """Schreiber (1993): the centre coordinate replaced by its mean over the vector and every j
    with max_k |x_jk - x_ik| <= radius, |i - j| > theiler (brute force, O(N^2))."""
    n = pts.shape[0]
    idx = np.arange(n)
    out, sizes = np.empty(n), np.empty(n, np.int64)
    for i in range(n):
        nb = (np.max(np.abs(pts - pts[i]), axis=1) <= radius) & (np.abs(idx - i) > theiler)
        out[i] = (pts[i, centre] + pts[nb, centre].sum()) / (nb.sum() + 1)
        sizes[i] = nb.sum() + 1
    return out, sizes


def naive_ghkss_pass(pts, radius, theiler, k, q, weights):
    """Grassberger et al. (1993), brute force: neighbourhood within radius (else the k nearest,
    by distance then index), mean m, covariance of R (s_j - m), correction
    R^-1 sum_{dim - q least} e e^T R (m - s_i)."""
    n, d = pts.shape
    idx = np.arange(n)
    corr, sizes = np.zeros((n, d)), np.empty(n, np.int64)
    for i in range(n):
        dist = np.max(np.abs(pts - pts[i]), axis=1)
        ok = np.abs(idx - i) > theiler
        nb = np.flatnonzero(ok & (dist <= radius))
        if nb.size < k:
            cand = np.flatnonzero(ok)
            nb = cand[np.lexsort((cand, dist[cand]))[:k]]
        members = np.r_[i, nb]
        sizes[i] = members.size
        if members.size <= q + 1:
            continue
        mean = pts[members].mean(axis=0)
        u = weights * (pts[members] - mean)
        _, vecs = np.linalg.eigh(u.T @ u / members.size)
        e = vecs[:, : d - q]
        corr[i] = e @ (e.T @ (weights * (mean - pts[i]))) / weights
    return corr, sizes


def _noisy_henon_points(n=400, dim=5, seed=3):
    x = datasets.henon(n + dim, random_state=seed)[:, 0]
    x = x + 0.03 * np.random.default_rng(seed).normal(size=x.size)
    return np.ascontiguousarray(delay_embed(x, dim=dim, tau=1))


@pytest.mark.parametrize("radius,theiler", [(0.05, 0), (0.15, 3), (1e-4, 0)])
def test_lazy_kernel_equals_naive_twin(radius, theiler):
    pts = _noisy_henon_points()
    tree = _kernels.kdtree_build(pts, 16)
    new, sizes = _knr.lazy_pass(pts, *tree, theiler, _kernels.CHEBYSHEV, radius, 2, 64)
    want, want_sizes = naive_lazy_pass(pts, radius, theiler, 2)
    np.testing.assert_array_equal(sizes, want_sizes)
    np.testing.assert_allclose(new, want, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("radius,theiler,k,q", [
    (0.15, 0, 10, 2),   # most neighbourhoods from the radius
    (0.02, 2, 12, 3),   # most from the k-nearest fallback
    (1e-4, 0, 300, 2),  # the fallback with k above the 256 indices first allocated per thread
])
def test_ghkss_kernel_equals_naive_twin(radius, theiler, k, q):
    pts = _noisy_henon_points()
    d = pts.shape[1]
    w = np.ones(d)
    w[0] = w[-1] = END_WEIGHT
    tree = _kernels.kdtree_build(pts, 16)
    corr, sizes = _knr.ghkss_pass(pts, *tree, theiler, _kernels.CHEBYSHEV, radius, k, q, w, 64)
    want, want_sizes = naive_ghkss_pass(pts, radius, theiler, k, q, w)
    np.testing.assert_array_equal(sizes, want_sizes)
    np.testing.assert_allclose(corr, want, rtol=1e-7, atol=1e-9 * np.abs(want).max())


def test_denoise_pipeline_equals_naive_twin():
    """Two GHKSS passes: every sample gets the mean of the corrections of the dim vectors it
    belongs to, the next pass embeds the corrected series."""
    x = datasets.henon(300, random_state=5)[:, 0]
    x = x + 0.03 * np.random.default_rng(5).normal(size=x.size)
    dim, tau, q, k, radius = 5, 1, 2, 10, 0.1
    res = denoise(x, dim=dim, tau=tau, q=q, min_neighbors=k, radius=radius, iterations=2)
    w = np.ones(dim)
    w[0] = w[-1] = END_WEIGHT
    y = x.copy()
    for _ in range(2):
        pts = delay_embed(y, dim=dim, tau=tau)
        corr, _ = naive_ghkss_pass(pts, radius, 0, k, q, w)
        tot, cnt = np.zeros(y.size), np.zeros(y.size)
        for a in range(dim):
            tot[a * tau: a * tau + pts.shape[0]] += corr[:, a]
            cnt[a * tau: a * tau + pts.shape[0]] += 1
        y = y + tot / cnt
    np.testing.assert_allclose(res.cleaned, y, rtol=1e-7, atol=1e-9)


def _noisy(clean, level, seed=0):
    noise = level * clean.std() * np.random.default_rng(seed).normal(size=clean.size)
    return clean + noise, noise.std()


@pytest.fixture(scope="module")
def henon():
    return datasets.henon(10000, random_state=1)[:, 0]


@pytest.fixture(scope="module")
def lorenz():
    return datasets.lorenz(10000, random_state=1)[:, 0]


# "A real improvement" here: the rms error against the clean signal at most 0.8 of the added
# noise (-2 dB). Grassberger et al. (1993) and Schreiber (1993) report reductions by factors of
# about 3-10 on the Hénon map for long records; at N = 1e4 we measured ~2.5 (GHKSS).
REAL = 0.8


@pytest.mark.parametrize("level", [0.01, 0.05])
def test_ghkss_lowers_the_noise_on_henon_and_lorenz(henon, lorenz, level):
    for clean, tau in ((henon, 1), (lorenz, 3)):
        y, sigma = _noisy(clean, level)
        res = denoise(y, method="ghkss", tau=tau)
        assert np.std(res.cleaned - clean) < REAL * sigma
        assert res.correction_rms[-1] < res.correction_rms[0]  # the passes converge


@pytest.mark.parametrize("level", [0.01, 0.05])
def test_lazy_lowers_the_noise_on_henon(henon, level):
    y, sigma = _noisy(henon, level)
    res = denoise(y, method="lazy")
    assert np.std(res.cleaned - henon) < REAL * sigma
    c = 7 // 2
    np.testing.assert_array_equal(res.cleaned[:c], y[:c])  # edges untouched


def test_ghkss_brings_the_henon_exponent_back(henon):
    """Hénon lambda_1 = 0.41922 (Sprott 2003). 5 % noise pulls the Rosenstein estimate down
    (neighbours at the noise floor diverge less); after GHKSS (q = 2) it must be closer."""
    y, _ = _noisy(henon, 0.05)
    noisy = lyap_rosenstein(y, dim=2, tau=1, theiler=1).exponent
    cleaned = lyap_rosenstein(denoise(y, method="ghkss", q=2).cleaned, dim=2, tau=1,
                              theiler=1).exponent
    assert abs(cleaned - 0.41922) < abs(noisy - 0.41922)


def test_noise_level_is_near_the_added_noise(henon):
    """Documented range: 0.9-1.7 sigma on these records; a factor 2 either side must hold."""
    for level in (0.01, 0.05):
        y, sigma = _noisy(henon, level)
        assert 0.5 * sigma < noise_level(y) < 2.0 * sigma


def test_noise_fraction_of_white_noise_is_one():
    """White noise has no context: x_i - x_j is the difference of two independent N(0, 1)
    samples, whose |.| / sqrt 2 has median 0.6745 (the Gaussian MAD), so the estimate is 1 up
    to the sampling error of a median of 10^4 values (about 1.2 %)."""
    for seed in range(3):
        assert abs(noise_fraction(np.random.default_rng(seed).normal(size=10_000)) - 1) < 0.05


@pytest.mark.parametrize("level", [0.01, 0.05, 0.2])
def test_noise_fraction_reads_the_added_noise(henon, lorenz, level):
    """Clean Hénon and Lorenz: a deterministic context leaves almost nothing (< 0.5 %); with
    white noise the estimate is the added noise, read slightly high (1.1-1.2x: the clean
    spacing of the contexts and the noise in the neighbour's own context add to it)."""
    for clean, theiler in ((henon, 1), (lorenz, 30)):
        assert noise_fraction(clean, theiler=theiler) < 0.005
        y, sigma = _noisy(clean, level)
        assert 0.9 < noise_fraction(y, theiler=theiler) / (sigma / clean.std()) < 1.35


def test_noise_widens_the_exponent_interval_not_the_estimate(henon, monkeypatch):
    """The noise part of the systematic term (nolds_sc.calibration): same estimate, wider
    interval than without it, the noise estimate in params, and a warning that names it."""
    import warnings

    from nolds_sc import calibration

    y, sigma = _noisy(henon, 0.05)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = lyap_rosenstein(y, dim=2, tau=1)
        monkeypatch.setitem(calibration.SYSTEMATIC, "rosenstein",
                            calibration.SYSTEMATIC["rosenstein"][:2] + (0.0,))
        without = lyap_rosenstein(y, dim=2, tau=1)
    assert res.exponent == without.exponent
    assert res.ci95[0] < without.ci95[0] and res.ci95[1] > without.ci95[1]
    assert res.params["noise_fraction"] == pytest.approx(sigma / henon.std(), rel=0.35)
    assert any("noise of about" in w for w in res.warnings)
    clean = lyap_rosenstein(henon, dim=2, tau=1)
    assert not any("noise of about" in w for w in clean.warnings)


def test_result_and_errors(henon):
    y, _ = _noisy(henon[:2000], 0.03)
    res = denoise(y, method="lazy", iterations=2)
    assert isinstance(res, DenoiseResult)
    d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
    assert d["params"]["iterations"] == 2 and len(d["correction_rms"]) == 2
    assert not res.cleaned.flags.writeable
    np.testing.assert_allclose(res.cleaned - res.correction, y, atol=1e-12)
    with pytest.raises(ValueError, match="method"):
        denoise(y, method="median")
    with pytest.raises(ValueError, match="samples"):
        denoise(y[:50])
    with pytest.raises(ValueError, match="q"):
        denoise(y, q=7)
    with pytest.raises(ValueError, match="constant"):
        denoise(np.ones(500))


def test_plot_denoise_draws(henon):
    import matplotlib

    matplotlib.use("Agg", force=True)
    ax = plot_denoise(denoise(_noisy(henon[:2000], 0.03)[0], method="lazy"))
    assert len(ax.lines) == 2


@pytest.fixture
def lorenz_csv(tmp_path, lorenz):
    p = tmp_path / "lorenz.csv"
    y, _ = _noisy(lorenz[:3000], 0.03)
    np.savetxt(p, np.c_[0.01 * np.arange(3000), y, lorenz[:3000]], delimiter=",",
               header="t,x,z", comments="")
    return str(p)


def test_cli_writes_the_same_columns(lorenz_csv, tmp_path, capsys):
    out = tmp_path / "clean.csv"
    code = main(["denoise", lorenz_csv, "-o", str(out), "--column", "x", "--tau", "3", "--json"])
    o, err = capsys.readouterr()
    assert code == 0, err
    d = json.loads(o)
    assert d["column"] == ["x"] and d["selection"]["time_column"] == "t" and list(d["result"]) == ["x"]
    src = np.loadtxt(lorenz_csv, delimiter=",", skiprows=1)
    new = np.loadtxt(out, delimiter=",", skiprows=1)
    assert open(out).readline().strip() == "t,x,z"
    np.testing.assert_array_equal(new[:, 0], src[:, 0])  # time kept
    np.testing.assert_array_equal(new[:, 2], src[:, 2])  # other column kept
    assert not np.array_equal(new[:, 1], src[:, 1])  # the filtered column replaced


def test_cli_refuses_the_input_as_output_and_bad_input(lorenz_csv, tmp_path, capsys):
    before = open(lorenz_csv, "rb").read()
    assert main(["denoise", lorenz_csv, "-o", lorenz_csv]) == 2
    assert "input file" in capsys.readouterr()[1]
    assert open(lorenz_csv, "rb").read() == before
    out = tmp_path / "never.csv"
    assert main(["denoise", lorenz_csv, "-o", str(out), "--column", "nope"]) == 2
    assert main(["denoise", lorenz_csv, "-o", str(out), "--q", "9"]) == 2
    err = capsys.readouterr()[1]
    assert "q" in err and "Traceback" not in err
    assert main(["denoise", lorenz_csv, "-o", str(out), "--column", "t"]) == 2
    assert not out.exists()
    assert not any(n.startswith(".nolds-sc-") for n in os.listdir(tmp_path))


def test_cli_checks_the_output_path_before_computing(lorenz_csv, tmp_path, capsys, monkeypatch):
    import nolds_sc.noise_reduction as nr

    def never(*a, **k):
        raise AssertionError("denoise ran before the output path was checked")

    monkeypatch.setattr(nr, "denoise", never)
    assert main(["denoise", lorenz_csv, "-o", str(tmp_path / "no" / "such" / "dir.csv")]) == 2
    assert "does not exist" in capsys.readouterr()[1]
    assert main(["denoise", lorenz_csv, "-o", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr()[1]

"""Recurrence quantification: dense twin (exact), analytic cases, pyunicorn, CLI."""
import json
import math
import os

import numpy as np
import pytest

from nolds_sc import datasets
from nolds_sc.cli import main
from nolds_sc.embed import delay_embed
from nolds_sc.recurrence import EXACT_PAIRS, RQA_CONVENTIONS, RQAResult, plot_recurrence, radius_for_rate, rqa
from tests.naive_rqa import dense_recurrence, measures, rate_bound

KEYS = ("RR", "DET", "L", "Lmax", "ENTR", "LAM", "TT", "Vmax")


def _same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


CASES = [  # (series kind, dim, tau, theiler, metric, rate or None, radius or None)
    ("noise", 1, 1, 0, "euclidean", 0.05, None),
    ("walk", 2, 1, 1, "euclidean", 0.03, None),
    ("henon", 2, 1, 3, "chebyshev", None, 0.1),
    ("sine", 2, 5, 2, "euclidean", 0.1, None),
    ("walk", 3, 2, 10, "chebyshev", 0.02, None),
    ("noise", 1, 1, 5, "chebyshev", None, 1e-4),  # almost no recurrence
]


def _series(kind, n, seed):
    rng = np.random.default_rng(seed)
    if kind == "noise":
        return rng.normal(size=n)
    if kind == "walk":
        return rng.normal(size=n).cumsum()
    if kind == "henon":
        return datasets.henon(n, random_state=seed)[:, 0]
    return np.sin(2 * np.pi * np.arange(n) / 23.0) + 0.05 * rng.normal(size=n)


@pytest.mark.parametrize("case", CASES)
def test_equals_the_dense_twin_exactly(case):
    kind, dim, tau, w, metric, rate, radius = case
    x = _series(kind, 260, 11)
    pts = np.ascontiguousarray(delay_embed(x, dim=dim, tau=tau))
    res = rqa(x, dim=dim, tau=tau, theiler=w, metric=metric, rate=rate, radius=radius)
    bound = rate_bound(pts, rate, w, metric) if rate else (radius ** 2 if metric == "euclidean" else radius)
    R = dense_recurrence(pts, bound, w, metric)
    ref, dh, vh = measures(R, theiler=w)
    for k in KEYS:
        assert _same(getattr(res, k), ref[k]), (k, getattr(res, k), ref[k])
    assert res.n_recurrences == R.sum()
    assert np.array_equal(res.diagonal_hist, np.trim_zeros(dh, "b") if dh.any() else [0])
    assert np.array_equal(res.vertical_hist, np.trim_zeros(vh, "b") if vh.any() else [0])
    assert res.image_step == 1 and np.array_equal(res.image, R.astype(float))


def test_lmin_vmin_and_downsampled_picture_match_the_twin():
    x = _series("walk", 300, 3)
    pts = np.ascontiguousarray(delay_embed(x, dim=2, tau=1))
    res = rqa(x, dim=2, theiler=2, rate=0.05, lmin=3, vmin=4, max_pixels=40)
    R = dense_recurrence(pts, rate_bound(pts, 0.05, 2), 2)
    ref, _, _ = measures(R, lmin=3, vmin=4, theiler=2)
    for k in KEYS:
        assert _same(getattr(res, k), ref[k]), k
    step = res.image_step
    assert step == math.ceil(pts.shape[0] / 40)
    side = res.image.shape[0]
    pad = np.zeros((side * step, side * step))
    pad[: R.shape[0], : R.shape[0]] = R
    counts = pad.reshape(side, step, side, step).sum(axis=(1, 3))
    cells = np.full(side, float(step))
    cells[-1] = R.shape[0] - step * (side - 1)
    np.testing.assert_allclose(res.image, counts / np.outer(cells, cells), rtol=1e-12)


def test_periodic_signal_determinism_one_and_analytic_rr():
    """Points on a circle: d(i, j) = 2 |sin(pi (j - i) / P)|; with 2 sin(2 pi / P) < r <
    2 sin(3 pi / P) exactly the offsets k = 0, +-1, +-2 (mod P) recur, every such diagonal is
    recurrent over its whole length N - k, so DET = 1, L = mean(N - k), Lmax = N - k_min."""
    P, tau, w = 20, 5, 3
    N = 20 * P + 4  # N - 1 = 3 (mod P): no recurrent corner point (a line of length 1)
    x = np.sin(2 * np.pi * np.arange(N + tau) / P)
    res = rqa(x, dim=2, tau=tau, theiler=w, radius=0.75)
    ks = [k for k in range(w + 1, N) if k % P in (0, 1, 2, P - 1, P - 2)]
    assert res.n_points == N
    assert res.RR == pytest.approx(sum(2 * (N - k) for k in ks) / ((N - w) * (N - w - 1)), rel=1e-12)
    assert res.DET == 1.0
    assert res.L == pytest.approx(np.mean([N - k for k in ks]), rel=1e-12)
    assert res.Lmax == N - min(ks)


def test_white_noise_determinism_is_chance_level():
    """iid uniform noise, dim 1: (i, j) and (i + 1, j + 1) involve other samples, so a point
    continues a line with probability p = P(|x - y| <= r) = 2r - r^2, and DET = 1 - (1 - p)^2
    (borders aside). LAM: the column's neighbours share x_j, so P(not on a vertical line) =
    E[q (1 - q)^2] / E[q] with q(y) = P(|x - y| <= r | y). DET to 5 %: about 4 standard errors
    of the ~6,400 line continuations. LAM is far noisier: its continuations come in clusters
    (about N P(|x_i - x_{i+1}| <= 2r) = 160 close consecutive pairs, each shared by the ~40
    columns j near them), a relative standard error of about 1 / sqrt(160) = 8 %: 30 %."""
    r = 0.02
    x = np.random.default_rng(5).uniform(size=2000)
    res = rqa(x, radius=r, theiler=1)
    p = 2 * r - r * r
    assert res.RR == pytest.approx(p, rel=0.02)
    assert res.DET == pytest.approx(1 - (1 - p) ** 2, rel=0.05)
    y = np.linspace(0, 1, 200001)
    q = np.minimum(y + r, 1) - np.maximum(y - r, 0)
    lam = 1 - np.trapezoid(q * (1 - q) ** 2, y) / np.trapezoid(q, y)
    assert res.LAM == pytest.approx(lam, rel=0.30)
    assert res.DET < 0.1 and res.ENTR < 0.5


def test_pyunicorn_agrees_on_the_henon_map():
    """pyunicorn (Donges et al. 2015) counts R_ij = [d < r] with the main diagonal kept in RR and
    in the vertical lines, and none of it in the diagonal lines: with theiler=0 our RR equals
    (RR_pu N^2 - N) / (N (N - 1)); DET, L, Lmax, ENTR equal; LAM, TT equal once its recurrence
    matrix loses the main diagonal. pyunicorn adds 1e-10 to denominators: rel 1e-9."""
    pu = pytest.importorskip("pyunicorn.timeseries")
    x = datasets.henon(600, random_state=3)[:, 0]
    r = 0.1
    for metric, name in (("chebyshev", "supremum"), ("euclidean", "euclidean")):
        rp = pu.RecurrencePlot(x, dim=2, tau=1, metric=name, threshold=r, silence_level=10)
        n = rp.N
        mine = rqa(x, dim=2, radius=r, theiler=0, metric=metric)
        assert mine.RR == pytest.approx((rp.recurrence_rate() * n * n - n) / (n * (n - 1)), rel=1e-12)
        assert mine.DET == pytest.approx(rp.determinism(2), rel=1e-9)
        assert mine.L == pytest.approx(rp.average_diaglength(2), rel=1e-9)
        assert mine.Lmax == rp.max_diaglength()
        assert mine.ENTR == pytest.approx(rp.diag_entropy(2), rel=1e-9)
        R = rp.recurrence_matrix().copy()
        np.fill_diagonal(R, 0)
        rp2 = pu.RecurrencePlot(x, dim=2, tau=1, metric=name, threshold=r, silence_level=10)
        rp2.R = R.astype("int8")
        assert mine.LAM == pytest.approx(rp2.laminarity(2), rel=1e-9)
        assert mine.TT == pytest.approx(rp2.trapping_time(2), rel=1e-9)


def test_rate_from_random_pairs_on_long_records():
    """Above EXACT_PAIRS the radius is a quantile of 2e6 random pairs: the achieved RR is within
    3 % of the target (the sampling error is sqrt(1 / (0.01 * 2e6)) = 0.7 %, so 4 sigma)."""
    x = datasets.henon(4000, random_state=2)[:, 0]
    res = rqa(x, dim=2, rate=0.01, theiler=1)
    assert 4000 * 3999 / 2 > EXACT_PAIRS
    assert "random" in res.params["radius_source"]
    assert res.RR == pytest.approx(0.01, rel=0.03)
    r = radius_for_rate(x, rate=0.01, dim=2, theiler=1)
    assert r == pytest.approx(res.radius, rel=1e-12)


def test_result_dict_params_and_errors():
    x = datasets.henon(500, random_state=1)[:, 0]
    res = rqa(x, dim=2, rate=0.02)
    assert isinstance(res, RQAResult)
    d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
    assert set(KEYS) <= set(d) and "image" not in d
    assert d["params"]["conventions"] == RQA_CONVENTIONS
    for k in ("dim", "tau", "theiler", "metric", "lmin", "vmin", "radius", "radius_source"):
        assert k in d["params"]
    assert not res.image.flags.writeable
    with pytest.raises(ValueError, match="exactly one"):
        rqa(x, radius=0.1, rate=0.01)
    with pytest.raises(ValueError, match="exactly one"):
        rqa(x)
    with pytest.raises(ValueError, match="rate"):
        rqa(x, rate=1.5)
    with pytest.raises(ValueError, match="NaN"):
        rqa(np.r_[x, np.nan], rate=0.01)
    with pytest.raises(ValueError, match="theiler"):
        rqa(x[:5], rate=0.01, theiler=10)
    col = rqa(x.reshape(-1, 1), dim=2, tau=1, rate=0.02)  # one column is a series: embedded
    assert col.params["dim"] == 2 and col.n_points == res.n_points and col.RR == res.RR
    assert rqa(delay_embed(x, dim=2, tau=1), rate=0.02).params["dim"] == 1  # points given
    empty = rqa(x, radius=1e-9)
    assert empty.n_recurrences == 0 and math.isnan(empty.DET) and empty.warnings


def test_plot_recurrence_draws(tmp_path):
    import matplotlib

    matplotlib.use("Agg", force=True)
    res = rqa(datasets.henon(3000, random_state=1)[:, 0], dim=2, rate=0.02, max_pixels=500)
    ax = plot_recurrence(res)
    assert res.image_step == 6 and ax.images
    ax.figure.savefig(tmp_path / "rp.png")


@pytest.fixture
def henon_csv(tmp_path):
    p = tmp_path / "henon.csv"
    np.savetxt(p, datasets.henon(1500, random_state=4), delimiter=",", header="x,y", comments="")
    return str(p)


def test_cli_json_keys_and_plot(henon_csv, tmp_path, capsys):
    png = tmp_path / "rp.png"
    code = main(["rqa", henon_csv, "--column", "x", "--dim", "2", "--tau", "1", "--theiler", "1",
                 "--rate", "0.02", "--json", "--plot", str(png)])
    out, err = capsys.readouterr()
    assert code == 0, err
    env = json.loads(out)
    assert env["column"] == "x" and env["selection"]["embedding"]["auto"] == []
    d = env["result"]
    for k in KEYS + ("radius", "params", "warnings"):
        assert k in d
    assert d["RR"] == pytest.approx(0.02, rel=1e-3)
    assert set(RQAResult.__dataclass_fields__) - {"image"} == set(d)  # to_dict() without the image
    assert d["params"]["lmin"] == 2 and d["params"]["theiler"] == 1
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_cli_text_and_bad_input(henon_csv, tmp_path, capsys):
    assert main(["rqa", henon_csv, "--column", "x", "--dim", "2", "--radius", "0.05"]) == 0
    assert "DET" in capsys.readouterr()[0]
    png = tmp_path / "never.png"
    code = main(["rqa", henon_csv, "--rate", "2", "--plot", str(png)])
    err = capsys.readouterr()[1]
    assert code == 2 and "rate" in err and "Traceback" not in err and not png.exists()
    code = main(["rqa", henon_csv, "--column", "x", "--radius", "-1"])
    assert code == 2 and "radius" in capsys.readouterr()[1]
    code = main(["rqa", henon_csv, "--plot", henon_csv])
    assert code == 2 and "input file" in capsys.readouterr()[1]
    assert main(["rqa", henon_csv, "--radius", "0.1", "--rate", "0.01"]) == 2
    assert not any(n.startswith(".nolds-sc-") for n in os.listdir(tmp_path))

"""Hurst exponent (R/S, Anis-Lloyd-Peters) and DFA: naive twins of nolds, nolds, exact fGn, CLI."""
import json
import math

import numpy as np
import pytest

from nolds_sc.cli import main
from nolds_sc.datasets import fgn
from nolds_sc.fluctuation import (DFAResult, HurstResult, dfa, dfa_min_length, expected_rs,
                                  hurst_min_length, hurst_rs, plot_fluctuation, scale_grid)
from tests.nolds_loader import nolds_or_skip


def _nolds():
    return nolds_or_skip()


# ---------------------------------------------------------------- naive twins of nolds 0.6.2
def naive_expected_rs(n):
    front = (n - 0.5) / n
    back = sum(math.sqrt((n - i) / i) for i in range(1, n))
    if n <= 340:
        middle = math.gamma((n - 1) * 0.5) / math.sqrt(math.pi) / math.gamma(n * 0.5)
    else:
        middle = 1.0 / math.sqrt(n * math.pi * 0.5)
    return front * middle * back


def naive_rs(x, n):
    m = len(x) // n
    seqs = np.reshape(x[: m * n], (m, n))
    y = np.cumsum(seqs - seqs.mean(axis=1, keepdims=True), axis=1)
    r = y.max(axis=1) - y.min(axis=1)
    s = seqs.std(axis=1, ddof=1)
    keep = r != 0
    return np.mean(r[keep] / s[keep])


def naive_hurst_rs(x, nvals, corrected=True):
    """nolds.hurst_rs(x, nvals, fit="poly", corrected, unbiased=True) re-typed."""
    ys = np.log([naive_rs(x, n) for n in nvals])
    if corrected:
        ys = ys - np.log([naive_expected_rs(n) for n in nvals])
    slope = np.polyfit(np.log(nvals), ys, 1)[0]
    return slope + 0.5 if corrected else slope


def naive_dfa(x, nvals, order=1, overlap=True):
    """nolds.dfa(x, nvals, order, overlap, fit_trend="poly", fit_exp="poly") re-typed."""
    walk = np.cumsum(x - np.mean(x))
    f = []
    for n in nvals:
        if overlap:
            d = np.array([walk[i:i + n] for i in range(0, len(walk) - n, n // 2)])
        else:
            d = walk[: len(x) - len(x) % n].reshape(len(x) // n, n)
        t = np.arange(n)
        res = [np.mean((w - np.polyval(np.polyfit(t, w, order), t)) ** 2) for w in d]
        f.append(np.sqrt(np.mean(res)))
    return np.polyfit(np.log(nvals), np.log(f), 1)[0]


def test_expected_rs_equals_the_formula_and_white_noise_mean():
    for n in (5, 10, 50, 340, 341, 1000):
        assert expected_rs(n) == pytest.approx(naive_expected_rs(n), rel=1e-13)
    # Anis & Lloyd (1976) is the exact mean of R/S of i.i.d. normal windows (the (n-1/2)/n
    # factor is Peters' small-n adjustment); the empirical mean over 20,000 windows of n = 20
    # matches it within 1 % (the standard error is 0.2 %)
    x = np.random.default_rng(0).normal(size=20 * 20000)
    assert naive_rs(x, 20) == pytest.approx(expected_rs(20), rel=0.01)


@pytest.mark.parametrize("corrected", [True, False])
def test_hurst_rs_equals_naive_twin_of_nolds(corrected):
    x = np.random.default_rng(1).normal(size=3000)
    x[100:140] = 1.0  # a constant window: R = 0 is skipped
    nv = [10, 20, 40, 100, 300]
    r = hurst_rs(x, scales=nv, corrected=corrected)
    assert abs(r.hurst - naive_hurst_rs(x, nv, corrected)) <= 1e-10
    assert r.fit["fit_range"] == [10, 300] and r.fit["chosen"] == "auto"


@pytest.mark.parametrize("order,overlap", [(1, True), (2, True), (1, False), (2, False)])
def test_dfa_equals_naive_twin_of_nolds(order, overlap):
    x = fgn(3000, hurst=0.7, random_state=2) + 50.0
    nv = [4, 6, 9, 14, 21, 32, 48, 72, 108, 162, 243]
    assert abs(dfa(x, order=order, scales=nv, overlap=overlap).alpha
               - naive_dfa(x, nv, order, overlap)) <= 1e-10


def test_agreement_with_nolds():
    nolds = _nolds()
    x = fgn(3000, hurst=0.65, random_state=3)
    nv = nolds.logmid_n(len(x), ratio=1 / 4.0, nsteps=15)
    for corrected in (True, False):
        assert abs(hurst_rs(x, scales=nv, corrected=corrected).hurst
                   - nolds.hurst_rs(x, nvals=nv, fit="poly", corrected=corrected)) <= 1e-10
    nv = nolds.logarithmic_n(4, 0.1 * len(x), 1.2)
    for order in (1, 2):
        for overlap in (True, False):
            ours = dfa(x, order=order, scales=nv, overlap=overlap).alpha
            ref = nolds.dfa(x, nvals=nv, order=order, overlap=overlap, fit_trend="poly",
                            fit_exp="poly")
            assert abs(ours - ref) <= 1e-10


def test_fgn_generator_is_exact():
    """Var(sum of n fGn samples) = n^(2H) exactly (self-similarity of fBm). Over 3000 seeded
    replicates the sample variance has a relative standard error of sqrt(2/3000) = 2.6 %;
    tolerance 4 SE."""
    for h in (0.3, 0.8):
        x = np.array([fgn(128, hurst=h, random_state=s) for s in range(3000)])
        for n in (1, 8, 128):
            assert x[:, :n].sum(axis=1).var() / n ** (2 * h) == pytest.approx(1.0, abs=0.105)


@pytest.mark.parametrize("h", [0.3, 0.5, 0.8])
def test_dfa_recovers_the_hurst_exponent_of_fgn(h):
    """Exact fGn: DFA-1 and DFA-2 give alpha = H (Kantelhardt et al. 2001). The issue asks for
    +-0.05; at N = 2^16 the spread over seeds is 0.013 (measured, benchmarks/bench_toolbox.py)."""
    x = fgn(2 ** 16, hurst=h, random_state=10)
    for order in (1, 2):
        r = dfa(x, order=order)
        assert abs(r.alpha - h) < 0.05
        assert r.ci95[0] < r.alpha < r.ci95[1]
        assert r.fit["fit_range"][1] <= x.size // 10 and r.fit["r2"] > 0.99


def test_dfa_of_white_noise_is_one_half():
    """White noise: alpha = 0.5 (Peng et al. 1994); issue tolerance +-0.05."""
    x = np.random.default_rng(4).normal(size=50000)
    r = dfa(x)
    assert abs(r.alpha - 0.5) < 0.05 and r.ci95[0] < 0.5 < r.ci95[1]
    # the profile of a random walk's increments: a walk gives alpha = 1.5
    assert abs(dfa(np.cumsum(x)).alpha - 1.5) < 0.05


@pytest.mark.parametrize("n", [2 ** 14, 2 ** 17])
@pytest.mark.parametrize("h", [0.3, 0.5, 0.8])
def test_hurst_rs_recovers_the_hurst_exponent_of_fgn(h, n):
    """Anis-Lloyd-Peters corrected R/S on exact fGn: within +-0.05 (the issue). The fit alone is
    biased towards 0.5 (Weron 2002, Table 1): at H = 0.8 it gives 0.75-0.77 at 2^14 and
    0.76-0.78 at 2^17 over seeds (measured), outside or at the edge of the tolerance; the
    default subtracts the fGn bias measured on other seeds (50000-50023, nolds_sc.rs_bias)."""
    x = fgn(n, hurst=h, random_state=11)
    r = hurst_rs(x)
    assert abs(r.hurst - h) < 0.05
    assert r.fit["fit_range"][0] >= 64 and r.params["correction"] == "anis-lloyd-peters"
    assert r.hurst == pytest.approx(r.params["hurst_fitted"] - r.params["fgn_bias_value"])


def test_invariances_and_input_types():
    x = fgn(5000, hurst=0.6, random_state=5)
    base = dfa(x)
    assert dfa(3 * x - 2).alpha == pytest.approx(base.alpha, abs=1e-12)
    assert dfa(list(x)).alpha == base.alpha
    assert hurst_rs(5 * x + 1).hurst == pytest.approx(hurst_rs(x).hurst, abs=1e-12)
    assert np.array_equal(dfa(x).jackknife, base.jackknife)  # deterministic


def test_crossover_warning():
    """White noise plus a slow random walk: alpha 0.5 at small n, 1.5 at large n."""
    from nolds_sc.fluctuation import CrossoverWarning

    rng = np.random.default_rng(6)
    x = rng.normal(size=40000) + 0.05 * np.cumsum(rng.normal(size=40000))
    with pytest.warns(CrossoverWarning, match="crossover"):
        r = dfa(x)
    lo, hi = r.fit["halves"]
    assert hi - lo > 0.3 and r.warnings


def test_errors_and_minimum_lengths():
    assert dfa_min_length(1) == 640 and dfa_min_length(2) == 1280 and hurst_min_length() == 2560
    rng = np.random.default_rng(7)
    dfa(rng.normal(size=640))
    with pytest.raises(ValueError, match="needs at least 640"):
        dfa(rng.normal(size=639))
    with pytest.raises(ValueError, match="needs at least 2,560"):
        hurst_rs(rng.normal(size=2000))
    with pytest.raises(ValueError, match="constant"):
        dfa(np.ones(1000))
    with pytest.raises(ValueError, match="order must be <= 2"):
        dfa(rng.normal(size=1000), order=3)
    with pytest.raises(ValueError, match="below the series length"):
        dfa(rng.normal(size=100), scales=[4, 100])
    with pytest.raises(ValueError, match="fit range"):
        dfa(rng.normal(size=1000), fit_range=(500, 600))
    assert list(scale_grid(4, 64, per_octave=1)) == [4, 8, 16, 32, 64]


def test_results_round_trip_and_plot():
    import matplotlib

    matplotlib.use("Agg")
    x = fgn(4000, hurst=0.7, random_state=8)
    for res, cls in ((hurst_rs(x), HurstResult), (dfa(x, order=2), DFAResult)):
        d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
        back = cls.from_dict(d)
        assert back.ci95 == pytest.approx(res.ci95)
        assert not res.log_fluctuation.flags.writeable
        assert plot_fluctuation(res).get_legend() is not None


@pytest.mark.slow
def test_interval_coverage_on_fgn():
    """95 % interval coverage of DFA-1 and of R/S over 30 seeded fGn records of 2^14 samples per
    H. Measured: DFA-1 0.93 at H = 0.3, 0.5, 0.8 (binomial SE 0.04); R/S 0.90 / 0.87 / 0.90 with
    its fGn bias subtracted (nolds_sc.rs_bias, measured on seeds 50000-50023, not these; the
    default), 0.77 / 0.93 / 0.67 for the fit alone."""
    for h in (0.3, 0.5, 0.8):
        hits = {"dfa": 0, "rs": 0}
        for s in range(30):
            x = fgn(2 ** 14, hurst=h, random_state=1000 + s)
            for key, r in (("dfa", dfa(x)), ("rs", hurst_rs(x))):
                hits[key] += r.ci95[0] <= h <= r.ci95[1]
        assert min(hits.values()) >= 24, (h, hits)  # more than 3 binomial SE below 0.95 fails


def test_rs_fgn_bias_modes():
    """The default R/S analysis subtracts the bias of corrected R/S on fGn (nolds_sc.rs_bias)
    from the estimate and its interval; "widen" keeps the fitted value and widens the interval
    on the side of the truth (up for a persistent estimate: R/S reads H = 0.8 low; down for an
    anti-persistent one); "none", scales or a fit range of one's own: the fit alone."""
    from nolds_sc.rs_bias import BIAS, BIAS_H, rs_bias

    x = fgn(2 ** 14, hurst=0.8, random_state=5)
    raw = hurst_rs(x, fit_range=(64, 2 ** 14 // 10))
    assert math.isnan(raw.params["fgn_bias_value"]) and raw.hurst == raw.params["hurst_fitted"]
    none = hurst_rs(x, fgn_bias="none")
    assert none.hurst == raw.hurst and none.ci95 == raw.ci95 and math.isnan(none.params["fgn_bias_value"])
    up = hurst_rs(x, fgn_bias="widen")
    b = up.params["fgn_bias_value"]
    assert up.hurst == raw.hurst and b < -0.02  # same estimate
    assert up.ci95[0] == raw.ci95[0] and up.ci95[1] == pytest.approx(raw.ci95[1] - b)
    moved = hurst_rs(x)
    assert moved.params["fgn_bias"] == "subtract" and moved.params["fgn_bias_value"] == b
    assert moved.hurst == pytest.approx(raw.hurst - b)
    assert moved.ci95 == pytest.approx((raw.ci95[0] - b, raw.ci95[1] - b))
    assert np.asarray(moved.jackknife) == pytest.approx(np.asarray(raw.jackknife) - b)
    down = hurst_rs(fgn(2 ** 14, hurst=0.2, random_state=5), fgn_bias="widen")
    assert down.params["fgn_bias_value"] > 0.02 and down.ci95[0] < down.hurst - 0.05
    with pytest.raises(ValueError, match="fgn_bias must be one of subtract, widen, none"):
        hurst_rs(x, fgn_bias="yes")
    # the table: zero within its scatter at H = 0.5, of opposite signs either side, and the
    # inverse map hits the table's own points
    assert all(abs(v) < 0.01 for v in BIAS[0.5])
    assert all(BIAS[0.2][i] > 0 > BIAS[0.8][i] for i in range(len(BIAS[0.2])))
    assert rs_bias(0.8 + BIAS[0.8][3], 2 ** 14) == pytest.approx(BIAS[0.8][3])
    assert BIAS_H == tuple(sorted(BIAS))


# ---------------------------------------------------------------- CLI
@pytest.fixture
def fgn_file(tmp_path):
    p = tmp_path / "fgn.csv"
    x = fgn(8000, hurst=0.75, random_state=9)
    p.write_text("x\n" + "\n".join(f"{v:.10f}" for v in x) + "\n")
    return str(p)


def test_cli_json_keys(capsys, fgn_file, tmp_path):
    png = tmp_path / "f.png"
    assert main(["hurst", fgn_file, "--json", "--plot", str(png)]) == 0
    d = json.loads(capsys.readouterr()[0])["result"]
    for key in ("hurst", "ci95", "fit", "scales", "log_fluctuation", "params", "warnings"):
        assert key in d
    assert d["ci95"][0] < d["hurst"] < d["ci95"][1] and png.stat().st_size > 1000
    assert set(HurstResult.__dataclass_fields__) == set(d)  # result.to_dict()
    assert main(["dfa", fgn_file, "--order", "2", "--no-overlap", "--json"]) == 0
    d = json.loads(capsys.readouterr()[0])["result"]
    assert "alpha" in d and d["params"]["order"] == 2 and not d["params"]["overlap"]
    assert main(["dfa", fgn_file, "--scales", "8,16,32,64,128", "--fit", "16:128"]) == 0
    out = capsys.readouterr()[0]
    assert "DFA-1 exponent" in out and "n = 16..128" in out and "(user)" in out


@pytest.mark.parametrize("argv,msg", [
    (["dfa", "--order", "3"], "order must be <= 2"),
    (["dfa", "--fit", "500:600"], "fit range"),
    (["hurst", "--scales", "1,10"], "at least 2 samples"),
])
def test_cli_bad_input_exit_2(capsys, fgn_file, tmp_path, argv, msg):
    png = tmp_path / "never.png"
    code = main([argv[0], fgn_file, "--plot", str(png)] + argv[1:])
    err = capsys.readouterr()[1]
    assert code == 2 and msg in err and err.startswith("nolds-sc: error:")
    assert not png.exists()


def test_cli_too_short(capsys, tmp_path):
    p = tmp_path / "short.csv"
    p.write_text("x\n" + "\n".join(str(v) for v in np.random.default_rng(0).normal(size=300)) + "\n")
    assert main(["dfa", str(p)]) == 2
    assert "needs at least 640" in capsys.readouterr()[1]


def test_parameters_are_checked_and_recorded():
    x = np.random.default_rng(12).normal(size=5000)
    with pytest.raises(ValueError, match="whole numbers"):
        dfa(x, scales=[10.5, 20.2, 40.9])  # was silently truncated to 10, 20, 40
    with pytest.raises(ValueError, match="fit_range must be two integers"):
        hurst_rs(x, fit_range=(64,))
    with pytest.raises(ValueError, match="fit_range must satisfy"):
        dfa(x, fit_range=(200, 20))
    assert dfa(x, scales=[8, 16, 32, 64]).params["scales"] == "user"  # was "auto"
    assert hurst_rs(x, scales=[16, 32, 64, 128]).params["scales"] == "user"
    assert dfa(x).params["scales"] == "auto" and dfa(x, fit_range=(16, 400)).params["scales"] == "auto"

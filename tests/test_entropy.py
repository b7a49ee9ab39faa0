"""Sample, approximate and permutation entropy: naive twins, nolds, analytic values, CLI."""
import itertools
import json
import math
import os

import numpy as np
import pytest

from nolds_sc import _kernels
from nolds_sc._kernels import entropy as _kernels_entropy
from nolds_sc.cli import main
from nolds_sc.entropy import (EntropyResult, EntropyWarning, _counts, _pair_total,
                              approximate_entropy, permutation_entropy, plot_entropy,
                              sample_entropy, sample_entropy_min_length)
from tests.conftest import DATA
from tests.nolds_loader import nolds_or_skip


def _nolds():
    return nolds_or_skip()


# ---------------------------------------------------------------- naive twins
def naive_sampen_nolds(x, emb_dim=2, tolerance=None, lag=1, closed=False):
    """nolds.sampen (0.6.2) re-typed: the same templates, the same loop, the same comparison."""
    x = np.asarray(x, float)
    if tolerance is None:
        tolerance = np.std(x, ddof=1) * 0.1164 * (0.5627 * np.log(emb_dim) + 1.3334)
    n = len(x)
    rows = n - emb_dim * lag
    t = np.array([[x[i + k * lag] for k in range(emb_dim + 1)] for i in range(rows)])
    counts = []
    for m in (emb_dim, emb_dim + 1):
        tm = t[:, :m]
        c = 0
        for i in range(len(tm) - 1):
            d = np.max(np.abs(tm[i + 1:] - tm[i]), axis=1)
            c += int(np.sum(d <= tolerance)) if closed else int(np.sum(d < tolerance))
        counts.append(c)
    return -np.log(counts[1] / counts[0]), counts


def naive_apen(x, m, r, lag=1):
    """Pincus (1991): Phi^m - Phi^(m+1), C_i with d <= r, self-matches included."""
    x = np.asarray(x, float)

    def phi(mm):
        n = len(x) - (mm - 1) * lag
        t = np.array([[x[i + k * lag] for k in range(mm)] for i in range(n)])
        c = [(np.max(np.abs(t - t[i]), axis=1) <= r).sum() / n for i in range(n)]
        return np.mean(np.log(c))

    return phi(m) - phi(m + 1)


def naive_permutation_entropy(x, m, lag=1):
    x = list(x)
    pats = {}
    for i in range(len(x) - (m - 1) * lag):
        w = [x[i + k * lag] for k in range(m)]
        key = tuple(sorted(range(m), key=lambda k: (w[k], k)))
        pats[key] = pats.get(key, 0) + 1
    p = np.array(list(pats.values()), float) / sum(pats.values())
    return float(-(p * np.log(p)).sum())


def _brute_counts(pts, r, closed):
    d = np.max(np.abs(pts[:, None, :] - pts[None, :, :]), axis=-1)
    return ((d <= r) if closed else (d < r)).sum(axis=1)


@pytest.mark.parametrize("dim", [1, 2, 3, 4])
@pytest.mark.parametrize("closed", [True, False])
def test_pair_counts_equal_brute_force_with_ties(dim, closed):
    rng = np.random.default_rng(dim + 10 * closed)
    x = np.round(rng.normal(size=1500), 1)  # many exact ties and distances exactly r
    pts = _kernels_entropy.template_points(x, dim, 2, x.size - 2 * dim)
    brute = _brute_counts(pts, 0.3, closed)
    assert np.array_equal(_counts(pts, 0.3, closed), brute)
    assert _pair_total(pts, 0.3, closed) == (brute.sum() - brute.size) // 2


def test_dual_tree_counts_equal_brute_force_on_a_map():
    from nolds_sc.datasets import henon

    x = henon(2000, random_state=3)[:, 0]
    pts = _kernels_entropy.template_points(x, 3, 1, x.size - 2)
    tree = _kernels.kdtree_build(pts, 8)
    c = _kernels_entropy.dual_range_counts(*tree, 0.05, True, np.array([0], np.int64))
    assert np.array_equal(c, _brute_counts(pts, 0.05, True))


@pytest.mark.parametrize("dim,lag", [(1, 1), (2, 1), (2, 3), (3, 1)])
def test_sample_entropy_equals_naive_twin_of_nolds(dim, lag):
    x = np.random.default_rng(7).normal(size=800)
    ours = sample_entropy(x, dim=dim, tau=lag, definition="nolds")
    ref, (b, a) = naive_sampen_nolds(x, dim, lag=lag)
    assert (ours.counts["B"], ours.counts["A"]) == (b, a)
    assert abs(ours.value - ref) <= 1e-12
    r = 0.15
    ours = sample_entropy(x, dim=dim, tau=lag, tolerance=r)
    ref, _ = naive_sampen_nolds(x, dim, tolerance=r, lag=lag, closed=True)
    assert abs(ours.value - ref) <= 1e-12


def test_sample_entropy_equals_nolds():
    nolds = _nolds()
    rng = np.random.default_rng(11)
    for x, dim, lag in [(rng.normal(size=3000), 2, 1), (np.cumsum(rng.normal(size=2000)), 3, 2),
                        (np.round(rng.normal(size=2000), 1), 2, 1)]:
        ours = sample_entropy(x, dim=dim, tau=lag, definition="nolds").value
        assert abs(ours - nolds.sampen(x, emb_dim=dim, lag=lag)) <= 1e-12
        ours = sample_entropy(x, dim=dim, tau=lag, tolerance=0.2, definition="nolds").value
        assert abs(ours - nolds.sampen(x, emb_dim=dim, lag=lag, tolerance=0.2)) <= 1e-12
        ours = sample_entropy(x, dim=dim, tau=lag, tolerance=0.2).value  # closed interval
        assert abs(ours - nolds.sampen(x, emb_dim=dim, lag=lag, tolerance=0.2, closed=True)) <= 1e-12


def test_sample_entropy_of_iid_uniform_noise():
    """I.i.d. U(0, 1): p = P(|x - y| <= r) = 2r - r^2 at every length, SampEn -> -ln p
    (Richman & Moorman 2000). r = 0.1: -ln 0.19 = 1.6607. N = 2e4 leaves A ~ 7e5 matching
    pairs; the sampling spread of SampEn is then about 0.005 (measured over seeds), tolerance
    0.02."""
    x = np.random.default_rng(1).uniform(size=20000)
    res = sample_entropy(x, tolerance=0.1)
    assert abs(res.value + math.log(0.19)) < 0.02
    assert res.params["closed"] and res.params["tolerance_rule"] == "user"


def test_sample_entropy_of_gaussian_noise_default_tolerance():
    """Gaussian white noise, r = 0.2 SD: x - y ~ N(0, 2), p = erf(0.1), SampEn -> 2.1851
    (Richman & Moorman 2000, the noise benchmark of their Fig. 3). Tolerance 0.03 at N = 3e4."""
    x = np.random.default_rng(2).normal(size=30000)
    res = sample_entropy(x)
    assert abs(res.value + math.log(math.erf(0.1))) < 0.03
    assert res.params["tolerance"] == pytest.approx(0.2 * np.std(x, ddof=1))


def test_approximate_entropy_equals_naive_twin_and_limit():
    x = np.random.default_rng(3).uniform(size=600)
    for m, lag in [(1, 1), (2, 1), (2, 2)]:
        assert abs(approximate_entropy(x, dim=m, tau=lag, tolerance=0.1).value
                   - naive_apen(x, m, 0.1, lag)) <= 1e-12
    # ApEn is biased low at finite N (self-matches) but tends to -ln(2r - r^2) for i.i.d. noise
    x = np.random.default_rng(4).uniform(size=40000)
    v = approximate_entropy(x, tolerance=0.1).value
    assert -0.05 < v + math.log(0.19) < 0.02


def test_permutation_entropy_bandt_pompe_example():
    """Bandt & Pompe (2002), Phys. Rev. Lett. 88, 174102: x = (4, 7, 9, 10, 6, 11, 3) has
    H(2) = 0.918 bits and H(3) = 1.522 bits (patterns 2/5, 2/5, 1/5)."""
    x = [4, 7, 9, 10, 6, 11, 3]
    h2 = permutation_entropy(x, dim=2).value_nats
    h3 = permutation_entropy(x, dim=3).value_nats
    assert h2 / math.log(2) == pytest.approx(-(4 / 6) * math.log2(4 / 6) - (2 / 6) * math.log2(2 / 6), abs=1e-12)
    assert h3 / math.log(2) == pytest.approx(1.5219, abs=1e-4)
    r = permutation_entropy(x, dim=3, normalize=True)
    assert r.value == pytest.approx(h3 / math.log(6)) and r.counts["observed"] == 3


def test_permutation_entropy_naive_twin_ties_and_limits():
    rng = np.random.default_rng(5)
    x = rng.integers(0, 4, size=3000).astype(float)  # many ties: ranked by position
    for m, lag in [(2, 1), (3, 2), (5, 1)]:
        assert permutation_entropy(x, dim=m, tau=lag).value == pytest.approx(
            naive_permutation_entropy(x, m, lag), abs=1e-12)
    assert permutation_entropy(np.arange(100.0), dim=4).value == 0.0  # monotone: one pattern
    # i.i.d. noise: every pattern equally likely, H -> ln(m!); bias about (m! - 1) / (2 N)
    noise = rng.normal(size=200000)
    assert permutation_entropy(noise, dim=4, normalize=True).value == pytest.approx(1.0, abs=2e-4)


def test_ordinal_codes_are_a_bijection():
    for m in (2, 3, 4, 5):
        codes = set()
        for perm in itertools.permutations(range(m)):
            codes.add(int(_kernels_entropy.ordinal_codes(np.array(perm, float), m, 1, 1)[0]))
        assert codes == set(range(math.factorial(m)))


def test_invariance_under_affine_maps_and_input_types():
    x = np.random.default_rng(6).normal(size=2000)
    base = sample_entropy(x).value
    assert sample_entropy(3.0 * x + 7.0).value == pytest.approx(base, rel=1e-9)
    assert sample_entropy(list(x)).value == base
    assert sample_entropy(x.astype(np.float32)).value == pytest.approx(base, rel=1e-3)
    assert permutation_entropy(-2 * x + 1).value == pytest.approx(
        permutation_entropy(x[::-1]).value, abs=1e-12)  # x -> -x reverses every pattern


def test_errors_and_warnings():
    with pytest.raises(ValueError, match="constant"):
        sample_entropy(np.ones(100))
    with pytest.raises(ValueError, match="needs at least"):
        sample_entropy(np.arange(4.0), dim=3)
    assert sample_entropy_min_length(dim=2, tau=1) == 4
    sample_entropy(np.random.default_rng(0).normal(size=4), dim=2)  # exactly the minimum
    with pytest.raises(ValueError, match="definition"):
        sample_entropy(np.arange(10.0), definition="pincus")
    with pytest.raises(ValueError, match="dim must be <= 10"):
        permutation_entropy(np.arange(100.0), dim=11)
    with pytest.raises(ValueError, match="NaN"):
        approximate_entropy([1.0, np.nan, 2.0, 3.0])
    x = np.random.default_rng(1).normal(size=200)
    with pytest.warns(EntropyWarning, match="undefined"):
        r = sample_entropy(x, dim=2, tolerance=1e-6)
    assert math.isnan(r.value) and r.warnings
    with pytest.warns(EntropyWarning, match="10\\^dim"):
        sample_entropy(x, dim=3)


def test_result_round_trip_and_plot():
    import matplotlib

    matplotlib.use("Agg")
    x = np.random.default_rng(2).normal(size=1000)
    for res in (sample_entropy(x), approximate_entropy(x), permutation_entropy(x, dim=4)):
        d = json.loads(json.dumps(res.to_dict(), allow_nan=False))
        back = EntropyResult.from_dict(d)
        assert back.value == pytest.approx(res.value) and back.kind == res.kind
        assert not res.histogram.flags.writeable
        ax = plot_entropy(res)
        assert ax.get_title()


# ---------------------------------------------------------------- CLI
LORENZ = os.path.join(DATA, "lorenz.csv")


def test_cli_entropy_json_keys(capsys, tmp_path):
    png = tmp_path / "e.png"
    code = main(["entropy", LORENZ, "--column", "x", "--json", "--plot", str(png)])
    out, err = capsys.readouterr()
    assert code == 0, err
    env = json.loads(out)
    assert env["column"] == "x" and env["command"] == "entropy"
    d = env["result"]
    for key in ("value", "params", "warnings", "counts", "kind"):
        assert key in d
    assert d["kind"] == "sample" and d["params"]["dim"] == 2 and png.stat().st_size > 1000
    code = main(["entropy", LORENZ, "--column", "x", "--kind", "permutation", "--dim", "4",
                 "--normalize", "--json"])
    d = json.loads(capsys.readouterr()[0])["result"]
    assert code == 0 and 0 < d["value"] < 1 and d["params"]["normalize"]
    assert set(EntropyResult.__dataclass_fields__) == set(d)  # result.to_dict()
    code = main(["entropy", LORENZ, "--column", "x", "--kind", "approximate", "--tolerance-sd",
                 "0.25"])
    out = capsys.readouterr()[0]
    assert code == 0 and "Approximate entropy" in out and "0.25 SD" in out


@pytest.mark.parametrize("argv,msg", [
    (["--dim", "0"], "dim must be >= 1"),
    (["--kind", "permutation", "--tolerance", "0.1"], "--tolerance applies"),
    (["--tolerance-sd", "-1"], "must be positive"),
    (["--kind", "permutation", "--dim", "12"], "dim must be <= 10"),
])
def test_cli_entropy_bad_input_exit_2(capsys, tmp_path, argv, msg):
    png = tmp_path / "never.png"
    code = main(["entropy", LORENZ, "--column", "x", "--plot", str(png)] + argv)
    err = capsys.readouterr()[1]
    assert code == 2 and msg in err and err.startswith("nolds-sc: error:")
    assert not png.exists()


def test_cli_entropy_missing_file(capsys):
    assert main(["entropy", "no/such/file.csv"]) == 2
    assert "nolds-sc: error:" in capsys.readouterr()[1]

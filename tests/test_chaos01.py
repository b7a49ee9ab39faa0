"""0-1 test for chaos: naive twin of the displacement, the random-walk oracle, known systems, CLI."""
import json
import math
import os

import numpy as np
import pytest

from nolds_sc.zero_one import (Chaos01Result, OversamplingWarning, _kc, chaos01, oversampling,
                              plot_chaos01)
from nolds_sc.cli import main
from nolds_sc.datasets import logistic, lorenz
from tests.conftest import DATA


def naive_kc(phi, c, n_cut):
    """Gottwald & Melbourne (2009), eqs. (2.1)-(2.5), written as loops: p, q, M_c(n) as the
    mean over j = 1..N-n, D_c = M_c - V_osc, K_c = corr(n, D_c)."""
    N = len(phi)
    p = np.zeros(N + 1)
    q = np.zeros(N + 1)
    for j in range(1, N + 1):
        p[j] = p[j - 1] + phi[j - 1] * math.cos(j * c)
        q[j] = q[j - 1] + phi[j - 1] * math.sin(j * c)
    mean = float(np.mean(phi))
    D = []
    for n in range(1, n_cut + 1):
        m = sum((p[j + n] - p[j]) ** 2 + (q[j + n] - q[j]) ** 2 for j in range(1, N - n + 1)) / (N - n)
        D.append(m - mean ** 2 * (1 - math.cos(n * c)) / (1 - math.cos(c)))
    D = np.array(D)
    return np.corrcoef(np.arange(1, n_cut + 1), D)[0, 1], D


@pytest.mark.parametrize("c", [0.7, 1.3, 2.4])
def test_displacement_equals_naive_twin(c):
    rng = np.random.default_rng(1)
    phi = 0.3 + rng.normal(size=600)
    k, D = _kc(phi, c, 60, float(phi.mean()))
    k0, D0 = naive_kc(phi, c, 60)
    assert np.allclose(D, D0, rtol=1e-10, atol=1e-9)
    assert k == pytest.approx(k0, abs=1e-10)


def test_modified_displacement_of_iid_noise_is_n_sigma2():
    """Oracle: for i.i.d. phi with mean mu and variance s^2, E M_c(n) = n s^2 + mu^2 (1 - cos nc)
    / (1 - cos c) exactly (the increments z(j+n) - z(j) are sums of n independent unit-modulus
    rotations of phi plus the deterministic mean term), so E D_c(n) = n s^2. Averaged over 300
    seeded records the ratio D/(n s^2) is 1 within 3 % (relative SE ~1.5 % at n = 100)."""
    c, mu, s = 1.1, 2.0, 0.5
    ds = []
    for seed in range(300):
        phi = mu + s * np.random.default_rng(seed).normal(size=1000)
        ds.append(_kc(phi, c, 100, mu)[1])  # the true mean, as in the oracle
    ratio = np.mean(ds, axis=0) / (np.arange(1, 101) * s * s)
    assert np.all(np.abs(ratio[9:] - 1) < 0.03)


def test_logistic_chaotic_and_periodic():
    """Gottwald & Melbourne (2004, 2009) test the logistic map at r = 3.97 (chaotic: K close to
    1) and r = 3.55 (period 8: K close to 0). Issue thresholds 0.9 / 0.1 at N = 10^4."""
    r = chaos01(logistic(10000, r=3.97, random_state=1))
    assert r.K > 0.9 and r.suggested_subsample == 1 and not r.warnings
    r = chaos01(logistic(10000, r=3.55, random_state=1))
    assert abs(r.K) < 0.1


def test_quasi_periodic_is_regular():
    """Two incommensurate frequencies (a quasi-periodic observable): K near 0 (Gottwald &
    Melbourne 2009 use the modified displacement precisely for this case)."""
    j = np.arange(10000)
    x = np.sin(0.7 * j) + 0.8 * np.sin(0.7 * math.sqrt(2) * j)
    assert abs(chaos01(x).K) < 0.1


def test_lorenz_oversampled_warns_and_subsampled_is_chaotic():
    """Lorenz x at dt = 0.01 is oversampled: the test returns K near 0 for this chaotic flow.
    The diagnosis suggests the first minimum of the mutual information, 17-19 samples
    (docs/references.md), and subsampled by it the flow tests chaotic, K > 0.9."""
    x = lorenz(60000, random_state=2)[:, 0]
    with pytest.warns(OversamplingWarning, match="subsample by"):
        raw = chaos01(x, n_freq=20)
    assert raw.K < 0.5 and 15 <= raw.suggested_subsample <= 20
    sub = chaos01(x, subsample="auto")
    assert sub.K > 0.9 and sub.subsample == raw.suggested_subsample and not sub.warnings
    assert sub.params["n_tested"] == len(x[::sub.subsample])


def test_oversampling_of_maps_and_slow_sines():
    assert oversampling(logistic(5000, random_state=0))[0] == 1
    t = np.arange(20000) * 0.01
    k, reason = oversampling(np.sin(2 * np.pi * t) + 0.5 * np.sin(2 * np.pi * math.sqrt(3) * t))
    assert k > 5 and "mutual information" in reason


def test_noise_is_not_regular_and_determinism():
    """The test separates regular from irregular motion: white noise gives K near 1."""
    x = np.random.default_rng(3).normal(size=5000)
    a = chaos01(x, random_state=7)
    b = chaos01(x, random_state=7)
    assert a.K > 0.9 and np.array_equal(a.K_per_c, b.K_per_c)
    assert chaos01(3 * x + 1, random_state=7).K == pytest.approx(a.K, abs=1e-2)


def test_errors():
    with pytest.raises(ValueError, match="constant"):
        chaos01(np.ones(500))
    with pytest.raises(ValueError, match="needs at least 100"):
        chaos01(np.random.default_rng(0).normal(size=500), subsample=6)
    with pytest.raises(ValueError, match="subsample must be"):
        chaos01(np.arange(500.0), subsample="always")
    with pytest.raises(ValueError, match="n_cut must be"):
        chaos01(np.random.default_rng(0).normal(size=500), n_cut=5)


def test_result_round_trip_and_plot():
    import matplotlib

    matplotlib.use("Agg")
    r = chaos01(logistic(3000, r=3.97, random_state=4), n_freq=30)
    back = Chaos01Result.from_dict(json.loads(json.dumps(r.to_dict(), allow_nan=False)))
    assert back.K == pytest.approx(r.K) and back.K_per_c.shape == (30,)
    assert not r.K_per_c.flags.writeable
    assert len(repr(r)) < 300 and repr(r).startswith("Chaos01Result(K=")
    assert plot_chaos01(r).get_title().startswith("0-1 test")


LORENZ = os.path.join(DATA, "lorenz.csv")


def test_cli_json_keys(capsys, tmp_path):
    png = tmp_path / "c.png"
    code = main(["chaos01", LORENZ, "--column", "x", "--json", "--n-freq", "30"])
    env = json.loads(capsys.readouterr()[0])
    assert code == 0
    d = env["result"]
    for key in ("K", "K_per_c", "warnings", "params", "subsample", "suggested_subsample"):
        assert key in d
    assert len(d["K_per_c"]) == 30 and any("oversampled" in w for w in env["warnings"])
    assert set(Chaos01Result.__dataclass_fields__) == set(d)  # result.to_dict()
    code = main(["chaos01", LORENZ, "--column", "x", "--subsample", "auto", "--plot", str(png)])
    out = capsys.readouterr()[0]
    assert code == 0 and "(chaotic)" in out and png.stat().st_size > 1000


@pytest.mark.parametrize("argv,msg", [
    (["--subsample", "0"], "subsample must be >= 1"),
    (["--n-freq", "0"], "n_freq must be >= 1"),
    (["--subsample", "500"], "needs at least 100"),
])
def test_cli_bad_input_exit_2(capsys, tmp_path, argv, msg):
    png = tmp_path / "never.png"
    code = main(["chaos01", LORENZ, "--column", "x", "--plot", str(png)] + argv)
    err = capsys.readouterr()[1]
    assert code == 2 and msg in err and err.startswith("nolds-sc: error:")
    assert not png.exists()

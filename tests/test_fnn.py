"""Dimension selection: naive twins, known systems (Kennel 1992, Cao 1997), noise, bad input."""
import numpy as np
import pytest

from nolds_sc import datasets
from nolds_sc.fnn import cao, false_nearest_neighbors, select_dimension
from nolds_sc.results import EstimateWarning
from nolds_sc.selection import choose_embedding
from tests import naive


def test_fnn_equals_naive_twin():
    x = datasets.henon(800, random_state=2)[:, 0]
    res = false_nearest_neighbors(x, tau=1, dims=[1, 2, 3], theiler=2)
    # the kernel embeds the first n - (max(dims)+1-1)*tau rows for every m; so does the twin
    n_rows = x.size - 3
    for k, m in enumerate([1, 2, 3]):
        f1, _, _ = naive.false_nearest_fractions(x[: n_rows + m], 1, m, 2, 10.0, 2.0)
        assert res.fraction_rtol[k] == pytest.approx(f1, abs=1e-12)
        # criterion 2 uses the standard deviation of the whole series
        pts = np.column_stack([x[j : j + n_rows] for j in range(m)])
        nn, dist = naive.nearest_neighbors(pts, 2)
        ok = (nn >= 0) & (dist > 0)
        i, j = np.flatnonzero(ok), nn[ok]
        added = np.abs(x[i + m] - x[j + m])
        c2 = np.sqrt(dist[ok] ** 2 + added**2) / x.std() > 2.0
        assert res.fraction_atol[k] == pytest.approx(c2.mean(), abs=1e-12)


def test_cao_equals_naive_twin():
    x = datasets.henon(800, random_state=2)[:, 0]
    res = cao(x, tau=1, dims=[1, 2, 3], theiler=2)
    n_rows = x.size - 4 * 1
    E = {d: naive.cao_E(x, 1, d, 2, n_rows) for d in range(1, 5)}
    for k, d in enumerate([1, 2, 3]):
        assert res.E1[k] == pytest.approx(E[d + 1][0] / E[d][0], rel=1e-12)
        assert res.E2[k] == pytest.approx(E[d + 1][1] / E[d][1], rel=1e-12)


def test_henon_fnn_vanishes_at_dimension_2():
    x = datasets.henon(10_000, random_state=1)[:, 0]
    res = false_nearest_neighbors(x, tau=1, dims=range(1, 6))
    assert res.fraction[1] < 0.01 and res.fraction[0] > 0.5
    assert select_dimension(res).dim == 2


def test_lorenz_fnn_vanishes_at_dimension_3():
    """Kennel et al. (1992): Lorenz needs 3 dimensions; tau = 17 (first minimum of the MI)."""
    x = datasets.lorenz(50_000, random_state=1)[:, 0]
    res = false_nearest_neighbors(x, tau=17, dims=range(1, 7))
    assert res.fraction[2] < 0.01 and res.fraction[1] > 0.01
    assert select_dimension(res).dim == 3


def test_white_noise_keeps_many_false_neighbours(rng):
    res = false_nearest_neighbors(rng.normal(size=10_000), tau=1, dims=range(1, 9))
    assert np.all(res.fraction > 0.1)
    with pytest.warns(EstimateWarning, match="never falls"):
        choice = select_dimension(res)
    assert choice.fallback


def test_cao_e2_near_one_for_noise_and_not_for_henon(rng):
    noise = cao(rng.normal(size=10_000), tau=1, dims=range(1, 8))
    assert np.all(np.abs(noise.E2 - 1) < 0.05)
    with pytest.warns(EstimateWarning, match="stochastic"):
        select_dimension(noise)
    henon = cao(datasets.henon(10_000, random_state=1)[:, 0], tau=1, dims=range(1, 8))
    assert henon.E2.min() < 0.5  # Cao (1997), Fig. 1: deterministic data have E2 far from 1
    assert select_dimension(henon).dim == 2


def test_multivariate_input():
    X = datasets.lorenz(20_000, random_state=3)
    res = false_nearest_neighbors(X, tau=10, dims=[1, 2])
    assert res.params["channels"] == 3
    assert res.fraction[0] < 0.05  # (x, y, z) is already an embedding


def test_choose_embedding_on_reference_systems():
    e = choose_embedding(datasets.henon(10_000, random_state=1)[:, 0])
    assert (e.tau, e.dim) == (1, 2) and set(e.auto) == {"tau", "dim", "theiler"}
    e = choose_embedding(datasets.lorenz(50_000, random_state=1)[:, 0])
    assert 15 <= e.tau <= 19 and e.dim == 3 and e.theiler >= 50


def test_bad_inputs():
    with pytest.raises(ValueError, match="needs at least"):
        false_nearest_neighbors(np.random.default_rng(0).normal(size=60), tau=5, dims=range(1, 11))
    with pytest.raises(ValueError, match="constant"):
        cao(np.ones(500), tau=1, dims=[1, 2])
    with pytest.raises(ValueError, match="dims is empty"):
        false_nearest_neighbors(np.arange(100.0), dims=[])
    with pytest.raises(TypeError, match="FNNResult or a CaoResult"):
        select_dimension(object())


def test_the_dimension_of_a_long_record_is_chosen_on_its_first_samples(monkeypatch):
    """Above DIM_MAX_SAMPLES the false-nearest-neighbour search reads only the first ones (its
    cost grows with N); the choice is then that of the shortened record, and says so."""
    from nolds_sc import selection

    x = datasets.henon(6000, random_state=3)[:, 0]
    monkeypatch.setattr(selection, "DIM_MAX_SAMPLES", 2500)
    long_ = choose_embedding(x)
    short = choose_embedding(x[:2500], theiler=long_.theiler, tau=long_.tau)
    assert long_.dim == short.dim == 2  # Hénon: two dimensions
    assert long_.dimension.rule.endswith("on the first 2,500 of 6,000 samples")
    np.testing.assert_array_equal(long_.dimension.values, short.dimension.values)


def test_stopping_early_keeps_the_fractions_and_the_choice():
    # false_nearest_neighbors(stop_below=): the dimensions it computes have the fractions of the
    # full run, and select_dimension chooses the same dimension from the shorter curve
    from nolds_sc import datasets
    from nolds_sc.fnn import FNN_THRESHOLD, STOP_EXTRA_DIMS, false_nearest_neighbors, select_dimension

    x = datasets.henon(5000, random_state=2)[:, 0]
    full = false_nearest_neighbors(x, tau=1, dims=range(1, 9), theiler=4)
    short = false_nearest_neighbors(x, tau=1, dims=range(1, 9), theiler=4, stop_below=FNN_THRESHOLD)
    k = len(short.dims)
    chosen = select_dimension(full, threshold=FNN_THRESHOLD).dim
    assert k == chosen + STOP_EXTRA_DIMS < len(full.dims)
    assert list(short.fraction) == list(full.fraction[:k])
    assert select_dimension(short, threshold=FNN_THRESHOLD).dim == chosen


def _holmes_duffing_map(n, a=2.75, b=0.2):
    """x of Holmes' Duffing map (Holmes 1979; parameters of Sprott 2003, Appendix A):
    x' = y, y' = -b x + a y - y^3. x_{n+2} is a function of x_n and x_{n+1}, so (tau 1 or 2,
    dim 2-3) delay vectors unfold it exactly."""
    x, y = 0.1, 0.1
    out = np.empty(n)
    for i in range(n + 1000):
        x, y = y, -b * x + a * y - y ** 3
        if i >= 1000:
            out[i - 1000] = x
    return out


def test_a_delay_that_does_not_unfold_is_halved_once():
    # the map's x oscillates slowly (mean period ~30 iterates): the mutual information has no
    # minimum and its 1/e fallback gives tau=4, at which the false-neighbour fraction never
    # reaches 1 % up to m=10; at tau=2 it does (at m=3, where an exact embedding exists)
    with pytest.warns(EstimateWarning, match="at half that delay it does at m=3, so tau=2"):
        e = choose_embedding(_holmes_duffing_map(10_000))
    assert (e.tau, e.dim) == (2, 3)
    assert e.delay.tau == 2 and e.delay.rule.endswith("halved")
    assert not e.dimension.fallback and "half" in e.dimension.rule
    assert any("tau=4" in w for w in e.warnings)


def test_halving_is_not_kept_when_it_does_not_unfold_either(rng):
    # two incommensurate sines under noise of the same size: no delay unfolds it, so the
    # fallback and its warning stand at the mutual-information delay
    t = np.arange(10_000)
    x = np.sin(2 * np.pi * t / 40) + np.sin(2 * np.pi * t / (40 * 1.618)) + rng.standard_normal(t.size)
    with pytest.warns(EstimateWarning, match="never falls to 0.01"):
        e = choose_embedding(x)
    assert e.dimension.fallback and not e.delay.rule.endswith("halved")
    assert not any("half that delay" in w for w in e.warnings)


def test_a_given_delay_is_never_halved():
    with pytest.warns(EstimateWarning, match="never falls to 0.01"):
        e = choose_embedding(_holmes_duffing_map(10_000), tau=4)
    assert e.tau == 4 and e.dimension.fallback


def test_two_channels_with_the_same_delay_are_halved_together():
    # (x_n, y_n = x_{n+1}) of the same map: both channels get the mutual-information delay 4,
    # which check_tau stores as one int; the halving must still give one delay per channel
    x = _holmes_duffing_map(10_001)
    with pytest.warns(EstimateWarning, match="at half that delay"):
        e = choose_embedding(np.column_stack([x[:-1], x[1:]]))
    assert e.tau == 2 and [d.tau for d in e.delays] == [2, 2]
    assert all(d.rule.endswith("halved") for d in e.delays) and not e.dimension.fallback


def test_the_dim_command_draws_the_curve_at_the_delay_lyap_uses(tmp_path, capsys):
    import json

    from nolds_sc.cli import main

    src = tmp_path / "duffing.csv"
    src.write_text("x\n" + "".join(f"{float(v)!r}\n" for v in _holmes_duffing_map(10_000)))
    assert main(["dim", str(src), "--column", "x", "--json"]) == 0
    env = json.loads(capsys.readouterr().out)
    out = env["result"]
    assert (env["selection"]["embedding"]["tau"], out["dim"]) == (2, 3) and not out["fallback"]
    assert out["curve"]["params"]["tau"] == 2
    assert any("at half that delay" in w for w in env["warnings"])

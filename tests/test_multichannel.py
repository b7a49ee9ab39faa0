"""Tier 2: several channels embedded together, each with its own delay (issue #15 item 2):
the false-neighbour test against a brute-force twin, the estimators' invariances, the
automatic choice and the command line end to end."""
import json
import warnings

import numpy as np
import pytest

from nolds_sc import (choose_embedding, datasets, embed_multivariate, false_nearest_neighbors,
                      lyap_kantz, lyap_rosenstein, lyap_spectrum)
from nolds_sc.cli import main
from nolds_sc.results import EstimateWarning
from tests import naive

#: Largest Lyapunov exponent of the Lorenz system (sigma 10, rho 28, beta 8/3), Sprott (2003),
#: "Chaos and Time-Series Analysis", table A.1 (docs/references.md).
LORENZ_LAMBDA1 = 0.9056


@pytest.fixture(scope="module")
def lorenz_xy():
    return datasets.lorenz(12_000, random_state=3)[:, :2].copy()


def test_fnn_with_one_delay_per_channel_equals_brute_force(rng):
    ch = rng.normal(size=(900, 2)).cumsum(axis=0)
    taus, theiler, rtol, atol = (3, 5), 4, 10.0, 2.0
    res = false_nearest_neighbors(ch, tau=taus, dims=[1, 2, 3], theiler=theiler, rtol=rtol,
                                  atol=atol)
    n_rows = ch.shape[0] - 3 * max(taus)
    r_a = np.sqrt(np.mean(ch.var(axis=0)))
    for m, got in zip([1, 2, 3], res.fraction):
        pts = embed_multivariate(ch, dims=m, taus=taus)[:n_rows]
        nn, dist = naive.nearest_neighbors(pts, theiler)
        ok = (nn >= 0) & (dist > 0)
        i, j = np.flatnonzero(ok), nn[ok]
        added = np.max([np.abs(ch[i + m * t, c] - ch[j + m * t, c]) for c, t in enumerate(taus)],
                       axis=0)
        false = (added / dist[ok] > rtol) | (np.sqrt(dist[ok] ** 2 + added**2) / r_a > atol)
        assert got == pytest.approx(false.mean(), abs=1e-15)


def test_equal_delays_are_the_single_delay(lorenz_xy):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        a = lyap_rosenstein(lorenz_xy, dim=2, tau=(10, 10), dt=0.01)
        b = lyap_rosenstein(lorenz_xy, dim=2, tau=10, dt=0.01)
    assert a.exponent == b.exponent and a.params["tau"] == b.params["tau"] == 10


def test_swapping_the_channels_and_their_delays_changes_nothing(lorenz_xy):
    # the same delay vectors with their coordinates permuted: the same Euclidean distances.
    # (max_steps and Kantz's radii are given: their defaults read the first channel)
    swapped = np.ascontiguousarray(lorenz_xy[:, ::-1])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        for fn, kw in ((lyap_rosenstein, {}), (lyap_kantz, {"radii": [0.5, 1.0, 2.0]})):
            a = fn(lorenz_xy, dim=2, tau=(10, 14), dt=0.01, theiler=100, max_steps=600, **kw)
            b = fn(swapped, dim=2, tau=(14, 10), dt=0.01, theiler=100, max_steps=600, **kw)
            assert a.params["tau"] == [10, 14] and b.params["tau"] == [14, 10]
            np.testing.assert_allclose(a.exponent, b.exponent, rtol=1e-9)


def test_wrong_number_of_delays_is_refused(lorenz_xy):
    with pytest.raises(ValueError, match="tau has 3 delays for 2 channel"):
        lyap_rosenstein(lorenz_xy, dim=2, tau=(10, 12, 14))
    with pytest.raises(ValueError, match="tau has 2 delays for 1 channel"):
        lyap_rosenstein(lorenz_xy[:, 0], dim=2, tau=(10, 12))


def test_spectrum_of_two_channels_has_dim_times_two_exponents(lorenz_xy):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        res = lyap_spectrum(lorenz_xy, dim=2, tau=(10, 14), dt=0.01)
    assert res.exponents.shape == (4,) and res.spurious.shape == (4,)
    assert res.ci95[0, 0] <= LORENZ_LAMBDA1 <= res.ci95[0, 1]


def test_automatic_choice_gives_each_channel_its_own_delay(lorenz_xy):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        both = choose_embedding(lorenz_xy)
        one = [choose_embedding(lorenz_xy[:, j]) for j in range(2)]
    assert [d.tau for d in both.delays] == [e.tau for e in one]
    assert both.tau == tuple(e.tau for e in one) or both.tau == one[0].tau == one[1].tau
    assert both.theiler == max(e.theiler for e in one)
    assert both.delay is None and both.dimension is not None
    assert json.loads(json.dumps(both.to_dict()))["delays"][0]["tau"] == one[0].tau


@pytest.fixture(scope="module")
def xy_csv(tmp_path_factory, lorenz_xy):
    path = tmp_path_factory.mktemp("xy") / "lorenz_xy.csv"
    t = np.arange(lorenz_xy.shape[0]) * 0.01
    np.savetxt(path, np.column_stack([t, lorenz_xy]), delimiter=",", header="t,x,y",
               comments="", fmt="%.10g")
    return str(path)


def test_cli_embeds_two_columns_with_their_own_delays(xy_csv, capsys):
    assert main(["lyap", xy_csv, "--column", "x,y", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["column"] == ["x", "y"]
    assert len(out["selection"]["embedding"]["delays"]) == 2
    lo, hi = out["result"]["ci95"]
    assert lo <= LORENZ_LAMBDA1 <= hi and "cross_check" in out["checks"]
    assert main(["lyap", xy_csv, "--column", "x,y"]) == 0
    text = capsys.readouterr().out
    assert "of columns 'x', 'y'" in text and "channel 1: tau=" in text


@pytest.mark.parametrize("argv, message", [
    (["--column", "x,x"], "names a column twice"),
    (["--column", "x,y", "--surrogates", "19"], "--surrogates takes one --column"),
    (["--column", "x", "--tau", "10,12"], "tau has 2 delays for 1 channel"),
    (["--column", "x,y", "--tau", "10,auto"], "one per channel"),
    (["--column", "x,nope"], "unknown column"),
])
def test_cli_refuses_bad_channel_lists(xy_csv, capsys, argv, message):
    try:
        rc = main(["lyap", xy_csv, *argv])
    except SystemExit as exc:  # argparse's own usage errors
        rc = exc.code
    assert rc == 2
    assert message in capsys.readouterr().err


def test_batch_of_files_with_two_columns_writes_one_row_each(xy_csv, tmp_path, capsys):
    second = tmp_path / "second.csv"
    second.write_bytes(open(xy_csv, "rb").read())
    table = tmp_path / "rows.csv"
    rc = main(["lyap", xy_csv, str(second), "--column", "x,y", "--table", str(table),
               "--workers", "1"])
    assert rc == 0
    import pandas as pd

    rows = pd.read_csv(table)
    assert len(rows) == 2 and rows["tau"].astype(str).str.contains(",").all()
    assert "error" not in capsys.readouterr().err

"""Every subcommand's --json is the one envelope of docs/cli.md, and its `result` is the
library's own ``to_dict()`` of the same computation (one test per subcommand).

The library call beside each command is made with the parameters the envelope reports (the
embedding in `selection`), so a CLI that passed a parameter wrongly, renamed a key or rebuilt
the result by hand fails here."""
from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

import nolds_sc as ns
from nolds_sc import datasets
from nolds_sc.cli import main
from nolds_sc.cli.output import ENVELOPE_KEYS, JSON_SCHEMA
from nolds_sc.results import EstimateWarning


@pytest.fixture(scope="module")
def henon_csv(tmp_path_factory):
    x = datasets.henon(3000, random_state=0)[:, 0]
    p = tmp_path_factory.mktemp("json") / "henon.csv"
    p.write_text("x\n" + "".join(f"{float(v)!r}\n" for v in x))
    return str(p), np.loadtxt(p, skiprows=1)


@pytest.fixture(scope="module")
def duffing_csv(tmp_path_factory):
    X = datasets.duffing(6000, gamma=0.2, random_state=1)
    p = tmp_path_factory.mktemp("json") / "duffing.csv"
    p.write_text("t,x,v,phase\n" + "".join(f"{t:.6f},{x:.9g},{v:.9g},{1.2 * t:.9g}\n"
                                            for x, v, t in X))
    return str(p)


def _envelope(argv, capsys, command, column="x"):
    code = main(argv + ["--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    env = json.loads(out)  # strict JSON: no NaN or Infinity
    assert tuple(env) == ENVELOPE_KEYS
    assert env["schema"] == JSON_SCHEMA == 2 and env["command"] == command
    assert env["file"] == argv[1] and env["column"] == column
    assert set(env["selection"]) >= {"dt", "dt_source", "n_samples", "embedding"}
    assert isinstance(env["checks"], dict)
    assert isinstance(env["warnings"], list) and all(isinstance(w, str) for w in env["warnings"])
    return env


def _plain(result) -> dict:
    """The library result as --json prints it."""
    return json.loads(json.dumps(result.to_dict(), allow_nan=False))


def _quiet(fn, *a, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        return fn(*a, **kw)


def _emb(env):
    e = env["selection"]["embedding"]
    return dict(dim=e["dim"], tau=e["tau"], theiler=e["theiler"])


def test_lyap_default_is_rosenstein_with_its_cross_check(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["lyap", path], capsys, "lyap")
    assert env["result"] == _plain(_quiet(ns.lyap_rosenstein, x, **_emb(env)))
    chk = env["checks"]["cross_check"]
    assert chk["method"] == "consensus" and chk["agree"] is True
    assert [m["name"] for m in chk["members"]][:2] == ["rosenstein", "kantz"]
    # every warning of the estimate and of the embedding is in the envelope's list
    assert set(env["result"]["warnings"]) <= set(env["warnings"])
    assert set(env["selection"]["embedding"]["warnings"]) <= set(env["warnings"])


def test_lyap_kantz(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["lyap", path, "--method", "kantz", "--dim", "2", "--tau", "1"], capsys, "lyap")
    assert env["result"] == _plain(_quiet(ns.lyap_kantz, x, **_emb(env)))
    assert env["selection"]["embedding"]["auto"] == ["theiler"]
    # the default's cross-check, Kantz's number beside Rosenstein's and the spectrum's
    chk = env["checks"]["cross_check"]
    assert [m["name"] for m in chk["members"]] == ["rosenstein", "spectrum"] and chk["agree"] is True


def test_lyap_wolf_with_surrogates(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["lyap", path, "--method", "wolf", "--dim", "2", "--tau", "1",
                     "--surrogates", "5"], capsys, "lyap")
    assert env["result"] == _plain(_quiet(ns.lyap_wolf, x, **_emb(env)))
    s = env["checks"]["surrogates"]
    assert s["n"] == 5 and s["statistic"] == "exponent"
    assert s["statistic_data"] == pytest.approx(env["result"]["exponent"])


def test_lyap_consensus(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["lyap", path, "--method", "consensus"], capsys, "lyap")
    assert env["result"] == _plain(_quiet(ns.lyap_consensus, x, **_emb(env)))


def test_lyapspec(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["lyapspec", path, "--dim", "2", "--tau", "1"], capsys, "lyapspec")
    assert env["result"] == _plain(_quiet(ns.lyap_spectrum, x, **_emb(env)))


def test_delay(henon_csv, capsys):
    from nolds_sc.delay import mutual_information, select_delay
    from nolds_sc.selection import default_max_lag

    path, x = henon_csv
    env = _envelope(["delay", path], capsys, "delay")
    assert env["selection"]["embedding"] is None
    choice = _quiet(select_delay, mutual_information(x, max_lag=default_max_lag(x)))
    assert env["result"] == _plain(choice)


def test_dim(henon_csv, capsys):
    from nolds_sc.fnn import false_nearest_neighbors, select_dimension

    path, x = henon_csv
    env = _envelope(["dim", path, "--tau", "1"], capsys, "dim")
    fnn = _quiet(false_nearest_neighbors, x, tau=1, dims=range(1, 11),
                 theiler=env["selection"]["embedding"]["theiler"])
    # the choice, with the FNN result it was read from under "curve"
    assert env["result"] == {**_plain(_quiet(select_dimension, fnn)), "curve": _plain(fnn)}
    assert env["result"]["dim"] == 2  # Hénon


def test_spectrum(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["spectrum", path], capsys, "spectrum")
    assert env["result"] == _plain(ns.power_spectrum(x))


def test_poincare(duffing_csv, capsys):
    from nolds_sc.io import read_series
    from nolds_sc.poincare import stroboscopic_section

    env = _envelope(["poincare", duffing_csv, "--columns", "x,v", "--phase-column", "phase"],
                    capsys, "poincare", column=["x", "v"])
    ts = read_series(duffing_csv, column=["x", "v", "phase"], time_as_data=False)
    data = ts.data.reshape(len(ts), -1)
    res = stroboscopic_section(ts.time, data[:, :2], phase=data[:, 2])
    assert env["result"] == _plain(res) and env["selection"]["phase_column"] == "phase"


def test_entropy(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["entropy", path, "--tolerance-sd", "0.2"], capsys, "entropy")
    r = 0.2 * float(np.std(x, ddof=1))
    assert env["result"] == _plain(_quiet(ns.sample_entropy, x, dim=2, tolerance=r))
    assert env["selection"]["tolerance"] == {"sd": 0.2, "value": pytest.approx(r)}


@pytest.mark.parametrize("command", ["hurst", "dfa"])
def test_hurst_and_dfa(henon_csv, capsys, command):
    path, x = henon_csv
    env = _envelope([command, path], capsys, command)
    fn = ns.hurst_rs if command == "hurst" else ns.dfa
    assert env["result"] == _plain(_quiet(fn, x))


def test_chaos01(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["chaos01", path, "--n-freq", "20"], capsys, "chaos01")
    assert env["result"] == _plain(_quiet(ns.chaos01, x, n_freq=20))


def test_corrdim(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["corrdim", path, "--dims", "1-4", "--tau", "1"], capsys, "corrdim")
    res = _quiet(ns.correlation_dimension, x, dims=range(1, 5), tau=1)
    assert env["result"] == _plain(res)


def test_rqa(henon_csv, capsys):
    path, x = henon_csv
    env = _envelope(["rqa", path, "--dim", "2", "--tau", "1", "--theiler", "1"], capsys, "rqa")
    assert env["result"] == _plain(_quiet(ns.rqa, x, rate=0.01, dim=2, tau=1, theiler=1))


def test_denoise(henon_csv, capsys, tmp_path):
    path, x = henon_csv
    env = _envelope(["denoise", path, "-o", str(tmp_path / "clean.csv")], capsys, "denoise",
                    column=["x"])
    # one result per filtered column
    assert env["result"] == {"x": _plain(_quiet(ns.denoise, x))}
    assert env["selection"]["time_column"] is None


def test_every_json_command_has_a_test_here():
    from nolds_sc.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    with_json = sorted(name for name, p in sub.choices.items()
                       if any("--json" in a.option_strings for a in p._actions))
    tested = {"lyap", "lyapspec", "delay", "dim", "spectrum", "poincare", "entropy", "hurst",
              "dfa", "chaos01", "corrdim", "rqa", "denoise"}
    assert set(with_json) == tested

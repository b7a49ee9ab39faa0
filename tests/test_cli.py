"""CLI through main([...]): exit 0 and valid JSON on data/ samples; exit 2 and a message on bad input."""
import hashlib
import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from nolds_sc.cli import main
from tests.conftest import DATA

LORENZ = os.path.join(DATA, "lorenz.csv")
HENON = os.path.join(DATA, "henon.txt")


def run(argv, capsys):
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def test_lyap_json_has_the_documented_keys(capsys):
    code, out, err = run(["lyap", LORENZ, "--column", "x", "--dim", "5", "--tau", "10", "--json"], capsys)
    assert code == 0, err
    env = json.loads(out)
    assert env["column"] == "x" and env["selection"]["dt"] == pytest.approx(0.01)
    d = env["result"]
    for key in ("exponent", "exponent_per_sample", "exponent_bits", "ci95", "method", "params",
                "fit", "n_references", "warnings"):
        assert key in d
    for key in ("dim", "tau", "theiler", "dt", "max_steps"):
        assert key in d["params"]
    assert d["params"]["dt"] == pytest.approx(0.01)
    assert set(d["fit"]) >= {"fit_range", "r2"}
    assert d["method"] == "rosenstein"
    assert d["exponent"] == pytest.approx(d["exponent_per_sample"] / 0.01)
    assert d["exponent_bits"] == pytest.approx(d["exponent"] / math.log(2))
    lo, hi = d["ci95"]
    assert lo <= d["exponent"] <= hi
    # Lorenz 0.9056 (Sprott 2003); N = 2e4 Rosenstein: within 10 % (interval ~ +-5 %)
    assert abs(d["exponent"] / 0.9056 - 1) < 0.10
    assert isinstance(env["warnings"], list)


def test_lyap_text_output(capsys):
    code, out, _ = run(["lyap", HENON, "--column", "0", "--dim", "2"], capsys)
    assert code == 0
    assert "nats per time unit" in out and "95 % interval" in out and "theiler=" in out
    assert "scaling region yes" in out


def test_no_exponent_for_noise_in_text_and_json(tmp_path, capsys):
    p = tmp_path / "noise.csv"
    x = np.random.default_rng(0).normal(size=5000)
    p.write_text("x\n" + "\n".join(f"{v:.8f}" for v in x) + "\n")
    code, out, _ = run(["lyap", str(p), "--dim", "4", "--json"], capsys)
    assert code == 0
    env = json.loads(out)
    assert env["result"]["exponent"] is None and env["result"]["divergence"] == "immediate"
    assert any("no scaling region" in w for w in env["warnings"])
    code, out, _ = run(["lyap", str(p), "--dim", "4"], capsys)
    assert "exponent   none" in out
    # what a longer record would give (verdicts.neighbour_gain): white noise in 4 coordinates
    # is 4-dimensional, so its neighbours come only ln(10)/4 nats closer per decade
    gain = env["checks"]["longer_record"]
    assert gain["coordinates"] == 4 and gain["noise_like"] and 3.4 <= gain["dimension"] <= 4.6
    assert "as noise fills them: a longer record helps least" in out


def test_no_number_says_what_a_longer_record_gives(capsys):
    """The shipped aluminium 30 link-5 record gives no number; the answer says how much closer a
    ten times longer record brings the neighbours, measured on the record's own quarter, half
    and whole (not noise-like: the link-5 motion is of lower dimension than its embedding).
    A record that gives a number (Lorenz) gets no such line."""
    sim = os.path.join(DATA, "sim_aluminum_w30.csv")
    code, out, err = run(["lyap", sim, "--column", "x_c5_m", "--json"], capsys)
    assert code == 0, err
    env = json.loads(out)
    gain = env["checks"]["longer_record"]
    assert env["result"]["exponent"] is None and gain["per_decade"] > 0 and not gain["noise_like"]
    assert gain["lengths"][2] == env["result"]["n_samples"] - 4 * env["result"]["params"]["tau"]
    code, out, _ = run(["lyap", LORENZ, "--column", "x", "--json"], capsys)
    assert "longer_record" not in json.loads(out)["checks"]


def test_longer_record_when_neighbours_come_no_closer(capsys, monkeypatch):
    """A record whose neighbours come no closer in its longer parts (gain NaN or <= 0, dimension
    NaN) is told that a longer record will not help, and its JSON stays valid (NaN -> null)."""
    from nolds_sc import verdicts

    sim = os.path.join(DATA, "sim_aluminum_w30.csv")
    for per in (float("nan"), -0.1):
        monkeypatch.setattr(verdicts, "neighbour_gain", lambda *a, per=per, **k: dict(
            per_decade=per, dimension=float("nan"), lengths=[1, 2, 4],
            mean_ln_distance=[0.0, 0.0, per], coordinates=5, noise_like=False))
        code, out, err = run(["lyap", sim, "--column", "x_c5_m", "--json", "--no-cross-check"],
                             capsys)
        assert code == 0, err
        gain = json.loads(out)["checks"]["longer_record"]
        assert gain["dimension"] is None and (gain["per_decade"] is None) == (per != per)
        code, out, _ = run(["lyap", sim, "--column", "x_c5_m", "--no-cross-check"], capsys)
        assert "come no closer in longer parts of the record" in out


def test_curve_and_plot_outputs(tmp_path, capsys):
    curve = tmp_path / "curve.csv"
    png = tmp_path / "fig.png"
    code, _, err = run(["lyap", HENON, "--column", "0", "--dim", "2", "--curve", str(curve),
                        "--plot", str(png), "--fit", "1:10"], capsys)
    assert code == 0, err
    lines = curve.read_text().splitlines()
    assert lines[0] == "k,t,log_divergence,n_pairs,in_fit"
    assert sum(int(line.split(",")[-1]) for line in lines[1:]) == 10
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10_000
    assert not [f for f in os.listdir(tmp_path) if f.startswith(".nolds-sc-")]


def _bad(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


@pytest.mark.parametrize(
    "name, text, extra, message",
    [
        ("empty.csv", "", [], "empty"),
        ("a.csv", "t,x\n0,1\n1,2\n", ["--column", "nope"], "unknown column 'nope'; available columns: 't', 'x'"),
        ("a.csv", "t,x\n0,1\n1,oops\n", ["--column", "x"], "'oops' is not a number"),
        ("a.csv", "t,x\n0,1\n1,nan\n2,3\n", ["--column", "x"], "NaN or infinite"),
        ("a.csv", "t,x\n0,1\n1,2\n3,3\n4,4\n", ["--column", "x"], "not uniformly sampled"),
        ("a.csv", "t,x\n" + "".join(f"{i},{np.sin(i)}\n" for i in range(40)), ["--column", "x", "--dim", "5", "--tau", "1"],
         r"series has 40 samples; dim=5, tau=1, max_steps=\d+ \(automatic\), theiler=\d+ needs at least \d+"),
        ("a.csv", "t,x\n" + "".join(f"{i},{np.sin(i)}\n" for i in range(40)), ["--column", "x"],
         r"choosing the embedding dimension automatically failed: series has 40 samples; .* needs at least \d+; .*--dim"),
    ],
)
def test_bad_input_exits_2_with_message_and_no_output(tmp_path, capsys, name, text, extra, message):
    import re

    path = _bad(tmp_path, name, text)
    before = hashlib.sha256(open(path, "rb").read()).hexdigest()
    curve = tmp_path / "out_curve.csv"
    code, out, err = run(["lyap", path, *extra, "--curve", str(curve), "--plot",
                          str(tmp_path / "out.png")], capsys)
    assert code == 2
    assert err.startswith("nolds-sc: error: ")
    assert re.search(message, err), err
    assert "Traceback" not in err and out == ""
    assert not curve.exists() and not (tmp_path / "out.png").exists()
    assert hashlib.sha256(open(path, "rb").read()).hexdigest() == before


def test_missing_file_exits_2(capsys):
    code, _, err = run(["lyap", "/nonexistent/data.csv"], capsys)
    assert code == 2 and "no such file" in err


def test_bad_fit_syntax_and_unknown_metric_exit_2(capsys):
    code, _, err = run(["lyap", HENON, "--fit", "3-9"], capsys)
    assert code == 2 and "K0:K1" in err
    code, _, err = run(["lyap", HENON, "--metric", "manhattan"], capsys)
    assert code == 2 and "invalid choice" in err


def test_output_into_missing_directory_exits_2(capsys):
    code, _, err = run(["lyap", HENON, "--dim", "2", "--curve", "/nonexistent/dir/c.csv"], capsys)
    assert code == 2 and "does not exist" in err


def test_console_script_runs_without_traceback(tmp_path):
    p = _bad(tmp_path, "empty.csv", "")
    proc = subprocess.run([sys.executable, "-m", "nolds_sc", "lyap", p], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.startswith("nolds-sc: error:") and "Traceback" not in proc.stderr


def test_lyap_is_fully_automatic_and_says_what_it_chose(capsys):
    code, out, err = run(["lyap", LORENZ, "--column", "x", "--json"], capsys)
    assert code == 0, err
    env = json.loads(out)
    d, emb = env["result"], env["selection"]["embedding"]
    assert {"dim", "tau", "theiler"} <= set(emb["auto"]) and "max_steps" in d["params"]["auto"]
    assert d["params"]["dim"] == emb["dim"] == 3
    assert 15 <= d["params"]["tau"] == emb["tau"] <= 19
    assert abs(d["exponent"] / 0.9056 - 1) < 0.10


def test_delay_json(capsys):
    code, out, err = run(["delay", LORENZ, "--column", "x", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)["result"]
    assert set(d) >= {"tau", "rule", "fallback", "curve", "warnings"}
    assert d["curve"]["kind"] == "mutual_information"
    assert len(d["curve"]["lags"]) == len(d["curve"]["values"])
    code, out, _ = run(["delay", LORENZ, "--column", "x", "--method", "acf", "--rule", "1/e", "--json"], capsys)
    assert json.loads(out)["result"]["rule"] == "1/e"


@pytest.mark.parametrize("method", ["fnn", "cao"])
def test_dim_json_and_plot(tmp_path, capsys, method):
    png = tmp_path / "dim.png"
    code, out, err = run(["dim", HENON, "--column", "0", "--method", method, "--json",
                          "--plot", str(png)], capsys)
    assert code == 0, err
    d = json.loads(out)["result"]
    assert set(d) >= {"dim", "method", "dims", "values", "curve", "warnings"} and d["dim"] == 2
    assert d["method"] == method and d["curve"]["dims"] == d["dims"]
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_delay_and_dim_bad_input(tmp_path, capsys):
    p = _bad(tmp_path, "c.csv", "x\n" + "1\n" * 200)
    code, _, err = run(["delay", p], capsys)
    assert code == 2 and "constant" in err
    code, _, err = run(["dim", p, "--tau", "1"], capsys)
    assert code == 2 and "constant" in err
    code, _, err = run(["dim", HENON, "--max-dim", "0"], capsys)
    assert code == 2 and "--max-dim" in err


def test_lyap_method_kantz(capsys):
    code, out, err = run(["lyap", HENON, "--column", "0", "--method", "kantz", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)["result"]
    assert d["method"] == "kantz" and len(d["by_radius"]) == 5
    assert abs(d["exponent"] / 0.41922 - 1) < 0.05  # N = 5000


def test_lyap_aggregate_and_subsample_switches(capsys):
    base = ["lyap", LORENZ, "--column", "x", "--dim", "5", "--tau", "10", "--json"]
    code, out, err = run(base, capsys)
    assert code == 0, err
    auto = json.loads(out)["result"]["params"]
    assert auto["subsample"] is True and {"aggregate", "subsample"} <= set(auto["auto"])
    code, out, err = run(base + ["--aggregate", "median", "--subsample", "off"], capsys)
    assert code == 0, err
    p = json.loads(out)["result"]["params"]
    assert p["aggregate"] == "median" and p["subsample"] is False
    assert not {"aggregate", "subsample"} & set(p["auto"])
    code, out, _ = run(base[:-1] + ["--aggregate", "mean", "--subsample", "on"], capsys)
    assert code == 0 and "mean of ln d" in out and "closest approach" in out
    for method in ("kantz", "wolf"):
        code, _, err = run(["lyap", HENON, "--method", method, "--aggregate", "mean"], capsys)
        assert code == 2 and "--aggregate applies to --method rosenstein only" in err


def test_lyap_surrogates_json(capsys):
    code, out, err = run(["lyap", HENON, "--column", "0", "--surrogates", "19", "--json"], capsys)
    assert code == 0, err
    s = json.loads(out)["checks"]["surrogates"]
    assert set(s) >= {"n", "p_value", "statistic_data", "statistic_surrogates"}
    assert s["statistic"] == "exponent" and s["kind"] == "iaaft"
    assert s["n"] == 19 and len(s["statistic_surrogates"]) == 19
    assert s["p_value"] == pytest.approx(0.05) and s["reject"]


def test_lyap_method_wolf(tmp_path, capsys):
    png = tmp_path / "w.png"
    code, out, err = run(["lyap", HENON, "--column", "0", "--method", "wolf", "--json",
                          "--plot", str(png)], capsys)
    assert code == 0, err
    d = json.loads(out)["result"]
    assert d["method"] == "wolf" and {"n_replacements", "running", "exponent_bits"} <= set(d)
    assert abs(d["exponent"] / 0.41922 - 1) < 0.05
    assert png.exists()
    code, _, err = run(["lyap", HENON, "--method", "wolf", "--fit", "1:5"], capsys)
    assert code == 2 and "does not apply" in err


def test_lyapspec_json(tmp_path, capsys):
    png = tmp_path / "s.png"
    code, out, err = run(["lyapspec", HENON, "--column", "0", "--json", "--plot", str(png)], capsys)
    assert code == 0, err
    d = json.loads(out)["result"]
    assert set(d) >= {"exponents", "ci95", "spurious", "kaplan_yorke", "params", "warnings"}
    assert len(d["exponents"]) == len(d["ci95"]) == len(d["spurious"]) == d["params"]["dim"] == 2
    assert abs(d["exponents"][0] / 0.41922 - 1) < 0.05 and png.exists()


def test_spectrum_json(tmp_path, capsys):
    png = tmp_path / "psd.png"
    code, out, err = run(["spectrum", LORENZ, "--column", "x", "--json", "--plot", str(png)], capsys)
    assert code == 0, err
    d = json.loads(out)["result"]
    assert set(d) >= {"frequency", "power", "peaks", "broadband"}
    assert len(d["frequency"]) == len(d["power"]) and d["peaks"]
    assert set(d["peaks"][0]) >= {"frequency", "power"}
    assert d["broadband"]["class"] == "broadband" and png.exists()


def _duffing_csv(tmp_path, gamma):
    from nolds_sc import datasets

    X = datasets.duffing(12_000, gamma=gamma, random_state=1)
    p = tmp_path / f"duffing_{gamma}.csv"
    p.write_text("t,x,v,phase\n" + "".join(f"{t:.6f},{x:.9g},{v:.9g},{1.2 * t:.9g}\n" for x, v, t in X))
    return str(p)


def test_poincare_json_by_phase_period_and_plane(tmp_path, capsys):
    path = _duffing_csv(tmp_path, 0.2)  # period-1: one point per forcing period
    code, out, err = run(["poincare", path, "--columns", "x,v", "--phase-column", "phase", "--json"], capsys)
    assert code == 0, err
    env = json.loads(out)
    assert env["column"] == ["x", "v"] and env["selection"]["phase_column"] == "phase"
    d = env["result"]
    assert set(d) >= {"times", "points"} and len(d["points"]) == len(d["times"]) > 50
    pts = np.array(d["points"])
    assert np.ptp(pts, axis=0).max() < 1e-4
    code, out, _ = run(["poincare", path, "--columns", "x,v", "--period", str(2 * math.pi / 1.2), "--json"], capsys)
    assert len(json.loads(out)["result"]["points"]) > 50
    code, out, _ = run(["poincare", path, "--columns", "x,v", "--plane", "1:0", "--json"], capsys)
    assert code == 0 and json.loads(out)["result"]["kind"] == "plane"


def test_poincare_bad_plane(tmp_path, capsys):
    path = _duffing_csv(tmp_path, 0.2)
    code, _, err = run(["poincare", path, "--plane", "x=0"], capsys)
    assert code == 2 and "J:VALUE" in err


def test_default_lyap_reports_its_cross_check(capsys):
    code, out, err = run(["lyap", HENON, "--column", "0", "--json"], capsys)
    assert code == 0, err
    env = json.loads(out)
    d = env["result"]
    assert d["method"] == "rosenstein"
    chk = env["checks"]["cross_check"]
    assert "rosenstein" not in chk  # its Rosenstein member is `result` itself
    assert [m["name"] for m in chk["members"]] == ["rosenstein", "kantz", "spectrum",
                                                   "rosenstein_dim+1"]
    assert chk["members"][0]["exponent"] == pytest.approx(d["exponent"])  # the same estimate
    assert chk["agree"] is True and chk["ci95"][0] <= 0.41922 <= chk["ci95"][1]  # Sprott (2003)
    code, out, _ = run(["lyap", HENON, "--column", "0", "--json", "--no-cross-check"], capsys)
    assert json.loads(out)["checks"] == {}
    assert json.loads(out)["result"]["exponent"] == pytest.approx(d["exponent"])


def test_default_lyap_declines_a_contradicted_number(capsys, monkeypatch):
    """When the cross-check's intervals exclude Rosenstein's (consensus.contradiction), the
    default call reports no exponent (JSON null), says why, and keeps the curve and the fit."""
    from nolds_sc import consensus

    monkeypatch.setattr(consensus, "contradiction", lambda *a, **k: "not determined: test reason")
    code, out, err = run(["lyap", HENON, "--column", "0", "--json"], capsys)
    assert code == 0, err
    env = json.loads(out)
    assert env["result"]["exponent"] is None and env["result"]["divergence"] == "contradicted"
    assert "not determined: test reason" in env["warnings"]
    assert env["checks"]["cross_check"]["members"][0]["exponent"] > 0  # Rosenstein's number is still shown there
    code, out, _ = run(["lyap", HENON, "--column", "0"], capsys)
    assert "not determined: the other methods' intervals exclude" in out


def test_method_wolf_and_kantz_are_cross_checked(capsys):
    """`--method wolf` and `--method kantz` run the default's cross-check (consensus.declined).
    On the Lorenz sample it confirms them and both intervals hold the published 0.9056
    (Sprott 2003); on the shipped aluminium 30 link-5 record, whose divergence curves have no
    straight part, Wolf's stretching rate is "not determined (unsupported)", JSON null, with the
    reason; --no-cross-check gives the number as before."""
    for method in ("wolf", "kantz"):
        code, out, err = run(["lyap", LORENZ, "--column", "x", "--method", method, "--json"], capsys)
        assert code == 0, err
        env = json.loads(out)
        lo, hi = env["result"]["ci95"]
        assert lo <= 0.9056 <= hi and env["checks"]["cross_check"]["agree"] is True
    sim = os.path.join(DATA, "sim_aluminum_w30.csv")
    code, out, err = run(["lyap", sim, "--column", "x_c5_m", "--method", "wolf", "--json"], capsys)
    assert code == 0, err
    env = json.loads(out)
    assert env["result"]["exponent"] is None and env["checks"]["cross_check"]["agree"] is False
    assert "measures a divergence the record does not show" in env["warnings"][0]
    code, out, _ = run(["lyap", sim, "--column", "x_c5_m", "--method", "wolf"], capsys)
    assert "not determined (unsupported)" in out and "check      rosenstein none" in out
    code, out, _ = run(["lyap", sim, "--column", "x_c5_m", "--method", "wolf", "--json",
                        "--no-cross-check"], capsys)
    env = json.loads(out)
    assert env["result"]["exponent"] > 0 and "cross_check" not in env["checks"]


def test_lyapspec_is_cross_checked(capsys):
    """`nolds-sc lyapspec` checks lambda_1 against Rosenstein's and Kantz's curves at the same
    embedding (consensus.checked). Lorenz: confirmed, lambda_1's interval holds the published
    0.9056 (Sprott 2003). The shipped aluminium 30 y_C5 record, whose curves have no straight
    part: the whole spectrum is not determined (JSON nulls, the reason first among the
    warnings), where unchecked lambda_1 read 6.6 [2.6, 10.7] for a model exponent of 1.34 and
    lambda_2 a positive 1.6; --no-cross-check gives the unchecked spectrum."""
    code, out, err = run(["lyapspec", LORENZ, "--column", "x", "--json"], capsys)
    assert code == 0, err
    env = json.loads(out)
    lo, hi = env["result"]["ci95"][0]
    assert lo <= 0.9056 <= hi and env["checks"]["cross_check"]["agree"] is True
    sim = os.path.join(DATA, "sim_aluminum_w30.csv")
    code, out, err = run(["lyapspec", sim, "--column", "y_c5_m", "--json"], capsys)
    assert code == 0, err
    env = json.loads(out)
    assert all(v is None for v in env["result"]["exponents"])
    assert env["result"]["kaplan_yorke_kind"] == "not determined"
    assert env["checks"]["cross_check"]["agree"] is False
    assert "measures a divergence the record does not show" in env["warnings"][0]
    code, out, _ = run(["lyapspec", sim, "--column", "y_c5_m"], capsys)
    assert "exponents  not determined (unsupported" in out and "  lambda_1  " not in out
    code, out, _ = run(["lyapspec", sim, "--column", "y_c5_m", "--json", "--no-cross-check"], capsys)
    env = json.loads(out)
    assert env["result"]["exponents"][0] > 0 and "cross_check" not in env["checks"]


def test_lyap_method_consensus(capsys):
    code, out, err = run(["lyap", HENON, "--column", "0", "--method", "consensus", "--json"],
                         capsys)
    assert code == 0, err
    d = json.loads(out)["result"]
    assert d["method"] == "consensus" and d["determined"] is True
    assert d["ci95"][0] <= 0.41922 <= d["ci95"][1]  # Hénon, Sprott (2003)
    assert len(d["members"]) == 5 and "curve" in d["rosenstein"]
    code, out, _ = run(["lyap", HENON, "--column", "0", "--method", "consensus"], capsys)
    assert code == 0 and "member     kantz" in out
    code, _, err = run(["lyap", HENON, "--method", "consensus", "--fit", "1:5"], capsys)
    assert code == 2 and "--fit does not apply to --method consensus" in err


def test_lyap_method_consensus_too_short_exits_2(tmp_path, capsys):
    f = tmp_path / "s.csv"
    f.write_text("t,x\n" + "".join(f"{i},{math.sin(i)}\n" for i in range(40)))
    out = tmp_path / "c.csv"
    code, _, err = run(["lyap", str(f), "--column", "x", "--dim", "5", "--method", "consensus",
                        "--curve", str(out)], capsys)
    assert code == 2 and "series has 40 samples" in err and not out.exists()


def test_every_option_of_both_command_lines_has_a_help_text():
    # issue #18: options without help (--metric, plot --kind, poincare --phase0, ...) left the
    # user guessing; argparse prints nothing for them
    import argparse

    from nolds_sc.cli import build_parser
    from sim.cli import _build as sim_parser

    missing = []

    def walk(p, name):
        for a in p._actions:
            if isinstance(a, argparse._SubParsersAction):
                for n, sp in a.choices.items():
                    walk(sp, f"{name} {n}")
            elif not a.help:
                missing.append(f"{name} {'/'.join(a.option_strings) or a.dest}")

    walk(build_parser(), "nolds-sc")
    walk(sim_parser(), "sc-sim")
    assert not missing, missing


def test_version_of_both_command_lines(capsys):
    from nolds_sc import __version__
    from sim.cli import main as sim_main

    assert main(["--version"]) == 0  # both mains return argparse's exit code
    assert sim_main(["--version"]) == 0
    out = capsys.readouterr().out
    assert f"nolds-sc {__version__}" in out and "sc-sim " in out


def test_lyap_prints_progress_on_stderr_for_long_records_only(capsys, monkeypatch):
    # issue #18 item 4: a long record showed nothing for tens of seconds
    import nolds_sc.cli.lyap as cli_lyap

    monkeypatch.setattr(cli_lyap, "PROGRESS_MIN_SAMPLES", 20_000)  # data/lorenz.csv has 20,000
    assert main(["lyap", "data/lorenz.csv", "--column", "x"]) == 0
    err = capsys.readouterr().err
    stages = [ln for ln in err.splitlines() if ln.startswith("nolds-sc lyap: ")]
    assert stages[0].startswith("nolds-sc lyap: choosing the embedding of 20,000 samples")
    assert any("cross-check" in ln for ln in stages) and stages[-1].startswith("nolds-sc lyap: done")
    assert main(["lyap", "data/henon.txt", "--column", "0"]) == 0  # 5,000 samples: quiet
    assert "nolds-sc lyap: " not in capsys.readouterr().err


def test_two_columns_for_a_one_column_command_say_where_several_go(capsys):
    # lyap and lyapspec embed several columns together (tests/test_multichannel.py); the
    # one-column commands name them
    assert main(["spectrum", "data/lorenz.csv", "--column", "x,y"]) == 2
    err = capsys.readouterr().err
    assert "unknown column 'x,y'" in err and "analyses one column" in err
    assert "`lyap` and `lyapspec` embed several" in err


def test_ctrl_c_swallowed_by_a_callback_is_still_an_interrupt(monkeypatch, capsys):
    # CI, cold numba cache: SIGINT landed in llvmlite's ctypes cache callback, which swallowed the
    # KeyboardInterrupt; numba then failed with "RuntimeError: no compiled object yet" and the
    # CLI printed that traceback and exited 1
    import os
    import signal
    import time

    import nolds_sc.cli.lyap as cli_lyap

    def command(args):
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1.0)
        except KeyboardInterrupt:
            pass  # what the ctypes callback does with it
        raise RuntimeError("no compiled object yet for <Library 'kdtree_build'>")

    monkeypatch.setattr(cli_lyap, "_cmd_lyap", command)
    assert main(["lyap", "data/lorenz.csv", "--column", "x"]) == 130
    assert "nolds-sc: interrupted" in capsys.readouterr().err
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # handler restored

    def failing(args):
        raise RuntimeError("a real error")

    monkeypatch.setattr(cli_lyap, "_cmd_lyap", failing)
    with pytest.raises(RuntimeError, match="a real error"):  # not an interrupt: not hidden
        main(["lyap", "data/lorenz.csv", "--column", "x"])


def test_start_up_imports_only_what_a_command_needs():
    # issue #18 item 5: the CLI's start-up cost is the imports; the package's names load on
    # first use, so parsing the arguments imports neither numba nor pandas nor matplotlib
    code = ("import sys, nolds_sc, nolds_sc.cli; "
            "from nolds_sc.cli import build_parser; build_parser(); "
            "print(sorted(m for m in ('numba', 'pandas', 'matplotlib', 'scipy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    # ... and every public name is still there, loaded when asked for
    import nolds_sc

    for name in nolds_sc.__all__:
        assert getattr(nolds_sc, name) is not None, name
    assert set(nolds_sc.__all__) <= set(dir(nolds_sc))


def test_outputs_follow_the_umask(tmp_path, capsys):
    # issue #17: outputs were created 0600 (mkstemp's mode) whatever the umask
    src = os.path.join(DATA, "henon.txt")
    old = os.umask(0o022)
    try:
        curve = tmp_path / "curve.csv"
        assert main(["lyap", src, "--dim", "2", "--tau", "1", "--no-cross-check",
                     "--curve", str(curve)]) == 0
        assert oct(os.stat(curve).st_mode & 0o777) == oct(0o644)
        os.umask(0o027)
        again = tmp_path / "again.csv"
        assert main(["lyap", src, "--dim", "2", "--tau", "1", "--no-cross-check",
                     "--curve", str(again)]) == 0
        assert oct(os.stat(again).st_mode & 0o777) == oct(0o640)
    finally:
        os.umask(old)
    # sim's tables and figures (and its records, sim.io) go through the same writer
    from sim.io import atomic_write
    from sim.table import write_all

    old = os.umask(0o022)
    try:
        write_all({str(tmp_path / "fig.png"): b"x"})
        assert oct(os.stat(tmp_path / "fig.png").st_mode & 0o777) == oct(0o644)
        os.umask(0o027)
        atomic_write(tmp_path / "rec.csv", lambda fh: fh.write("t_s\n"))
        assert oct(os.stat(tmp_path / "rec.csv").st_mode & 0o777) == oct(0o640)
    finally:
        os.umask(old)


def test_ctrl_c_inside_llvm_is_deferred_not_raised():
    # a fresh-clone CI run (2026-12-21): SIGINT while numba compiled a kernel was raised inside
    # llvmlite's C++ callback and the process died of SIGSEGV (exit -11) instead of exiting 130;
    # the handler now only records it there, and the command stops at its next check
    import types

    from nolds_sc import executor

    def frames(*files):
        f = None
        for name in files:
            f = types.SimpleNamespace(f_code=types.SimpleNamespace(co_filename=name), f_back=f)
        return f

    previous = executor.watch_interrupts()
    try:
        inside = frames("/x/nolds_sc/cli/__init__.py", "/x/numba/core/compiler.py",
                        "/x/llvmlite/binding/executionengine.py")
        executor._on_sigint(2, inside)  # no exception
        assert executor.seen_interrupt()
        with pytest.raises(KeyboardInterrupt):
            executor.check_interrupt()  # at the command's next check
        with pytest.raises(KeyboardInterrupt):  # elsewhere (a running kernel, Python code)
            executor._on_sigint(2, frames("/x/nolds_sc/rosenstein.py"))
    finally:
        executor.restore_interrupts(previous)

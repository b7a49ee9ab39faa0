"""CSV contract, parameter validation and the sc-sim command line (through main([...]))."""
import json
import math
import os

import numpy as np
import pytest

import sim
from sim.cli import main


@pytest.fixture(scope="module")
def short_record():
    return sim.simulate(sim.aluminum(30.0), t_end=1.5, dt_out=2e-3, transient=0.5)


def test_csv_header_and_uniform_time(short_record, tmp_path):
    path = tmp_path / "r.csv"
    sim.write_csv(short_record, path)
    with open(path) as fh:
        header = fh.readline().strip().split(",")
    assert header == list(sim.CSV_COLUMNS)
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    assert a.shape == (len(short_record), len(sim.CSV_COLUMNS))
    dt = np.diff(a[:, 0])
    np.testing.assert_allclose(dt, 2e-3, rtol=0, atol=1e-12)
    np.testing.assert_allclose(a[:, 1], short_record.x_c5_m, rtol=1e-6)
    assert not [f for f in os.listdir(tmp_path) if f.startswith(".tmp_")]


def test_csv_fixed_decimals_and_subset(short_record, tmp_path):
    path = tmp_path / "r.csv"
    sim.write_csv(short_record, path, columns=("t_s", "x_c5_m", "y_c5_m"), decimals=6)
    lines = open(path).read().splitlines()
    assert lines[0] == "t_s,x_c5_m,y_c5_m"
    assert all(len(c.split(".")[1]) == 6 for c in lines[1].split(",")[1:])
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_allclose(a[:, 2], short_record.y_c5_m, atol=5.1e-7)


def test_csv_round_trip_through_nolds_sc(short_record, tmp_path):
    # the one test that imports both packages: the CSV schema is their contract
    io = pytest.importorskip("nolds_sc.io")
    path = tmp_path / "r.csv"
    sim.write_csv(short_record, path)
    ts = io.read_series(path, column="x_c5_m")
    assert ts.time_column == "t_s"
    assert ts.dt == pytest.approx(2e-3, rel=1e-9)
    np.testing.assert_allclose(ts.data, short_record.x_c5_m, rtol=1e-6)


def test_validation_messages():
    with pytest.raises(ValueError, match="e_restitution"):
        sim.validate(sim.aluminum(e_restitution=1.2))
    with pytest.raises(ValueError, match="m_slider_kg"):
        sim.validate(sim.aluminum(m_slider_kg=-0.1))
    with pytest.raises(ValueError, match="sphere_mass_kg"):
        sim.validate(sim.aluminum(sphere_mass_kg=-1.0))
    with pytest.raises(ValueError, match="misses the rod"):
        sim.validate(sim.aluminum(impact_link=7, impact_distance_m=0.04))
    with pytest.raises(ValueError, match="schedule"):
        sim.validate(sim.aluminum(schedule="sometimes"))
    sim.validate(sim.steel(25.0))


def test_cli_run_writes_csv(tmp_path, capsys):
    out = tmp_path / "o.csv"
    rc = main(["run", "--material", "steel", "--omega0", "25", "--t-end", "1.2",
               "--transient", "0.2", "--dt-out", "0.004", "-o", str(out), "--quiet"])
    assert rc == 0
    a = np.loadtxt(out, delimiter=",", skiprows=1)
    assert a[0, 0] == pytest.approx(0.2) and a[-1, 0] == pytest.approx(1.2)
    assert a.shape[1] == len(sim.CSV_COLUMNS)


@pytest.mark.parametrize("args, msg", [
    (["--e", "1.5"], "e_restitution"),
    (["--slider-mass", "-1"], "m_slider_kg"),
    (["--impact-link", "2", "--impact-distance", "0"], "misses the rod"),
])
def test_cli_rejects_impossible_parameters(tmp_path, capsys, args, msg):
    out = tmp_path / "o.csv"
    rc = main(["run", "--t-end", "1", "--transient", "0.1", "-o", str(out), "--quiet"] + args)
    err = capsys.readouterr().err
    assert rc == 2
    assert err.startswith("sc-sim: error: ") and msg in err and "Traceback" not in err
    assert not out.exists()


def test_cli_help_lists_units_and_defaults(capsys):
    assert main(["run", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())   # undo argparse's line wrapping
    for item in ("[rad/s]", "[N m]", "[kg]", "[m]", "--kt-rule", "--sphere-model",
                 "--schedule", "--mu", "--zeta", "--reimpact", "default: 5.0"):
        assert item in text, item


def test_cli_lyap_json(capsys):
    rc = main(["lyap", "--omega0", "30", "--revolutions", "12", "--transient-revolutions", "2",
               "--json", "--quiet"])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    for key in ("exponent", "exponent_bits", "exponent_per_revolution", "spread", "params"):
        assert key in d
    assert d["exponent_bits"] == pytest.approx(d["exponent"] / math.log(2))
    assert d["params"]["omega0_rad_s"] == 30.0


def test_ctrl_c_swallowed_by_a_callback_is_still_an_interrupt(monkeypatch, tmp_path, capsys):
    # issue #18: with numba's cache cold, SIGINT can land in llvmlite's ctypes callback, which
    # swallows the KeyboardInterrupt; numba then fails with "RuntimeError: no compiled object
    # yet", which sc-sim took for the integrator giving up ("sc-sim: error: ..., exit 2"). The
    # shared hook (nolds_sc.executor.watch_interrupts) remembers it: exit 130, nothing written.
    import signal
    import time

    import sim.cli as cli

    def command(ns):
        try:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(1.0)
        except KeyboardInterrupt:
            pass  # what the ctypes callback does with it
        raise RuntimeError("no compiled object yet for <Library 'integrate'>")

    out = tmp_path / "r.csv"
    monkeypatch.setattr(cli, "_cmd_run", command)
    assert main(["run", "-o", str(out), "--t-end", "0.1"]) == 130
    err = capsys.readouterr().err
    assert "sc-sim: interrupted" in err and "error" not in err
    assert not out.exists()
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # handler restored

    def failing(ns):  # the integrator giving up, no Ctrl-C: still the usage error
        raise RuntimeError("step size underflow")

    monkeypatch.setattr(cli, "_cmd_run", failing)
    assert main(["run", "-o", str(out), "--t-end", "0.1"]) == 2
    assert "sc-sim: error: step size underflow" in capsys.readouterr().err

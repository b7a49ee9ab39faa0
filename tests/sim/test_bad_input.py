"""Bad input through ``sc-sim`` (issue #18 item 2): one row per case, exit 2, a message that names
the problem, no traceback, no output or temporary file, inputs unchanged, and nothing simulated
(the simulation entry points are replaced by a function that fails the test if it is reached).
Also: the parameter flags that used to crash now work, and SIGINT/SIGTERM stop a sweep with its
workers ended and its journal intact (slow: a real two-worker sweep)."""
import hashlib
import json
import os
import signal
import subprocess
import sys
import time

import pytest

import sim
from sim.cli import main

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _unwritable_dir(tmp_path):
    """A directory no file can be created in: chmod 555 (not for root), else /proc."""
    if os.geteuid() != 0:
        d = tmp_path / "ro"
        d.mkdir()
        d.chmod(0o555)
        return str(d)
    return "/proc"


@pytest.fixture
def no_compute(monkeypatch):
    """Fail the test if a case reaches the simulator: every check must come first."""
    def reached(*a, **k):
        raise AssertionError("the simulation started before the input was checked")

    import sim.lyapunov
    import sim.simulate
    import sim.sweep  # noqa: F401 (imported so that sys.modules holds it to patch)

    monkeypatch.setattr(sys.modules["sim.simulate"], "simulate", reached)
    monkeypatch.setattr(sys.modules["sim.lyapunov"], "lyapunov", reached)
    monkeypatch.setattr(sys.modules["sim.sweep"], "sweep", reached)


RUN = ["run", "--t-end", "0.3", "--transient", "0.1", "--quiet"]
LYAP = ["lyap", "--renormalisations", "12", "--transient-revolutions", "2", "--quiet"]
SWEEP = ["sweep", "--renormalisations", "30", "--min-renormalisations", "20", "--transient-revolutions",
         "2", "--workers", "1", "--quiet"]

# (id, argv with {out} = an output path in tmp_path, {dir} = tmp_path, {ro} = an unwritable
#  directory, {csv} = an existing input-like file, message regex)
CASES = [
    # outputs: checked before simulating (were tracebacks after the whole run)
    ("run -o DIR", RUN + ["-o", "{dir}"], r"-o .* is a directory; give a file name"),
    ("run -o missing dir", RUN + ["-o", "{dir}/no/such/o.csv"], r"does not exist; create it"),
    ("run -o read-only", RUN + ["-o", "{ro}/o.csv"], r"cannot write in the directory"),
    ("run --impacts DIR", RUN + ["-o", "{out}", "--impacts", "{dir}"],
     r"--impacts .* is a directory"),
    ("run --impacts = -o", RUN + ["-o", "{out}", "--impacts", "{out}"], r"the same file"),
    ("lyap --curve DIR", LYAP + ["--curve", "{dir}"], r"--curve .* is a directory"),
    ("lyap --curve missing", LYAP + ["--curve", "{dir}/no/c.csv"], r"does not exist"),
    ("lyap --curve read-only", LYAP + ["--curve", "{ro}/c.csv"], r"cannot write in the directory"),
    ("sweep -o DIR", SWEEP + ["-o", "{dir}"], r"-o .* is a directory"),
    ("sweep -o read-only", SWEEP + ["-o", "{ro}/s.csv"], r"cannot write in the directory"),
    ("sweep -o .txt", SWEEP + ["-o", "{dir}/s.txt"], r"\.csv or \.parquet"),
    ("sweep --plot DIR", SWEEP + ["-o", "{out}", "--plot", "{dir}"], r"--plot .* is a directory"),
    ("sweep --plot missing", SWEEP + ["-o", "{out}", "--plot", "{dir}/no/f.png"], r"does not exist"),
    ("sweep --plot .xyz", SWEEP + ["-o", "{out}", "--plot", "{dir}/f.xyz"], r"written as PNG"),
    ("sweep --records-dir missing", SWEEP + ["-o", "{out}", "--records-dir", "{dir}/no"],
     r"--records-dir .* does not exist"),
    # --grid values (were "could not convert string to float" from inside the sweep)
    ("grid omega0=abc", SWEEP + ["-o", "{out}", "--grid", "omega0=abc"],
     r"omega0 = 'abc' is not a number"),
    ("grid omega0=1:2", SWEEP + ["-o", "{out}", "--grid", "omega0=1:2"],
     r"a range is START:STOP:NUM"),
    ("grid omega0=1:2:x", SWEEP + ["-o", "{out}", "--grid", "omega0=1:2:x"],
     r"a range is START:STOP:NUM"),
    ("grid unknown name", SWEEP + ["-o", "{out}", "--grid", "bogus=1"],
     r"unknown sweep parameter 'bogus'"),
    ("grid int field 5.5", SWEEP + ["-o", "{out}", "--grid", "n_segments=5.5"],
     r"n_segments = '5.5' is not an integer"),
    ("grid E_Pa=abc", SWEEP + ["-o", "{out}", "--grid", "E_Pa=1e9,abc"],
     r"E_Pa = 'abc' is not a number"),
    ("grid no =", SWEEP + ["-o", "{out}", "--grid", "omega0"], r"expected NAME=VALUES"),
    ("grid bad material", SWEEP + ["-o", "{out}", "--grid", "material=gold"],
     r"unknown material 'gold'"),
    ("grid impossible value", SWEEP + ["-o", "{out}", "--grid", "e=0.5,1.5"], r"e_restitution"),
    # sweep settings (a bad --min-renormalisations was a failed point, exit 1)
    ("sweep --min-renormalisations 5", SWEEP + ["-o", "{out}", "--min-renormalisations", "5"],
     r"--min-renormalisations 5: need an integer >= 20"),
    ("sweep --min > --revolutions", ["sweep", "--renormalisations", "30", "--min-renormalisations", "40",
                                     "-o", "{out}", "--quiet"],
     r"--min-renormalisations 40 exceeds --renormalisations 30"),
    ("sweep --renormalisations 10", ["sweep", "--renormalisations", "10", "-o", "{out}", "--quiet"],
     r"--renormalisations 10: need an integer >= 20"),
    ("sweep --target-spread 2", SWEEP + ["-o", "{out}", "--target-spread", "2"],
     r"--target-spread 2.0: need a fraction below 1"),
    ("sweep --delta0 1", SWEEP + ["-o", "{out}", "--delta0", "1"], r"--delta0 1.0: need 0 < delta0"),
    ("sweep --transient-revolutions -1", SWEEP + ["-o", "{out}", "--transient-revolutions", "-1"],
     r"--transient-revolutions -1: need an integer >= 0"),
    ("sweep --workers 0", SWEEP + ["-o", "{out}", "--workers", "0"], r"--workers 0: need an integer >= 1"),
    # sim runs no analysis (#17 item 5): the removed options say how to analyse the records
    ("sweep --analyze rosenstein", SWEEP + ["-o", "{out}", "--analyze", "rosenstein"],
     r"--analyze was removed: sc-sim no longer runs nolds-sc.*--records-dir DIR.*nolds-sc lyap"),
    ("sweep --analyze-columns x_c5_m", SWEEP + ["-o", "{out}", "--analyze-columns", "x_c5_m"],
     r"--analyze-columns was removed"),
    ("sweep --surrogates 19", SWEEP + ["-o", "{out}", "--surrogates", "19"], r"--surrogates was removed"),
    ("sweep --record-columns zz", SWEEP + ["-o", "{out}", "--records-dir", "{dir}",
                                          "--record-columns", "zz"], r"unknown record column"),
    ("sweep --dt-out 0", SWEEP + ["-o", "{out}", "--dt-out", "0"], r"--dt-out 0.0: need a finite"),
    ("sweep --time-limit -1", SWEEP + ["-o", "{out}", "--time-limit", "-1"], r"--time-limit"),
    # run settings (--digits was checked after the simulation)
    ("run --digits 1", RUN + ["-o", "{out}", "--digits", "1"], r"--digits 1: need an integer in \[3, 17\]"),
    ("run --decimals 99", RUN + ["-o", "{out}", "--decimals", "99"], r"--decimals 99"),
    ("run --dt-out 0", RUN + ["-o", "{out}", "--dt-out", "0"], r"--dt-out 0.0: need a finite"),
    ("run --t-end nan", ["run", "--t-end", "nan", "-o", "{out}"], r"--t-end nan"),
    ("run --transient -1", RUN[:3] + ["--transient", "-1", "-o", "{out}"], r"--transient -1.0"),
    ("run t-end below transient", ["run", "--t-end", "1", "--transient", "2", "-o", "{out}"],
     r"must exceed the transient"),
    ("run --columns bogus", RUN + ["-o", "{out}", "--columns", "t_s,bogus"], r"unknown column"),
    # parameters (from tests/sim/test_io_cli.py, and the same through sweep and lyap)
    ("run --e 1.5", RUN + ["-o", "{out}", "--e", "1.5"], r"e_restitution"),
    ("run --slider-mass -1", RUN + ["-o", "{out}", "--slider-mass", "-1"], r"m_slider_kg"),
    ("run impact misses", RUN + ["-o", "{out}", "--impact-link", "2", "--impact-distance", "0"],
     r"misses the rod"),
    ("run --E -1", RUN + ["-o", "{out}", "--E", "-1"], r"E_Pa"),
    ("lyap --rho 0", LYAP + ["--rho", "0"], r"rho_kg_m3"),
    ("lyap --renormalisations 5", LYAP + ["--renormalisations", "5"], r"--renormalisations 5: need an integer >= 10"),
    ("lyap --delta0 1", LYAP + ["--delta0", "1"], r"delta0"),
    ("lyap --reimpact", LYAP + ["--reimpact"], r"--reimpact does not apply"),
    ("bad --material", RUN + ["-o", "{out}", "--material", "gold"], r"invalid choice: 'gold'"),
    ("--omega0 text", RUN + ["-o", "{out}", "--omega0", "fast"], r"invalid float value: 'fast'"),
]


def _files(d):
    return sorted(os.listdir(d))


@pytest.mark.parametrize("case, argv, message", CASES, ids=[c[0] for c in CASES])
def test_bad_input_exits_2_before_simulating(tmp_path, capsys, no_compute, case, argv, message):
    import re

    work = tmp_path / "work"
    work.mkdir()
    keep = work / "keep.csv"  # an existing file: must stay as it is
    keep.write_text("t_s,x\n0,1\n")
    before = hashlib.sha256(keep.read_bytes()).hexdigest()
    subs = {"{out}": str(work / "out.csv"), "{dir}": str(work), "{ro}": _unwritable_dir(tmp_path)}
    args = []
    for a in argv:
        for k, v in subs.items():
            a = a.replace(k, v)
        args.append(a)
    code = main(args)
    out, err = capsys.readouterr()
    assert code == 2, (case, err)
    assert "sc-sim: error: " in err and re.search(message, err), err
    assert "Traceback" not in err and out == ""
    assert _files(work) == ["keep.csv"], _files(work)  # no output, no temporary file
    assert hashlib.sha256(keep.read_bytes()).hexdigest() == before


# ---- the flags that crashed with "SimParams() got multiple values for keyword argument"

def test_presets_take_E_and_rho():
    p = sim.aluminum(25.0, E_Pa=60e9, rho_kg_m3=2000.0)
    assert (p.material, p.E_Pa, p.rho_kg_m3, p.omega0_rad_s) == ("aluminum", 60e9, 2000.0, 25.0)
    q = sim.steel(E_Pa=190e9)
    assert (q.material, q.E_Pa, q.rho_kg_m3) == ("steel", 190e9, 7850.0)
    assert sim.preset("steel", rho_kg_m3=8000.0).rho_kg_m3 == 8000.0


def test_run_with_E_and_rho(tmp_path, capsys):
    out = tmp_path / "o.csv"
    assert main(["run", "--E", "60e9", "--rho", "2500", "--t-end", "0.3", "--transient", "0.1",
                 "--dt-out", "0.01", "-o", str(out), "--quiet"]) == 0, capsys.readouterr().err
    assert out.read_text().startswith("t_s,")


def test_lyap_json_reports_the_given_E(capsys):
    assert main(["lyap", "--material", "steel", "--E", "190e9", "--rho", "7800",
                 "--renormalisations", "12", "--transient-revolutions", "2", "--json", "--quiet"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["params"]["E_Pa"] == 190e9 and d["params"]["rho_kg_m3"] == 7800.0


def test_sweep_grid_over_E_Pa(tmp_path, capsys):
    out = tmp_path / "s.csv"
    rc = main(SWEEP + ["--grid", "E_Pa=60e9,70e9", "--grid", "n_segments=7", "--E", "70e9",
                       "-o", str(out)])
    assert rc == 0, capsys.readouterr().err
    from sim.sweep import read_table

    rows = read_table(str(out))
    assert [r["E_Pa"] for r in rows] == [60e9, 70e9] and all(r["status"] == "ok" for r in rows)
    assert all(r["n_segments"] == 7 and isinstance(r["n_segments"], int) for r in rows)


# ---- errors raised during the work: no traceback either

def test_runtime_and_os_errors_exit_2(monkeypatch, tmp_path, capsys):
    import sim.simulate  # noqa: F401 (imported so that sys.modules holds it to patch)

    def fail(*a, **k):
        raise RuntimeError("integrator: step size underflow at t = 0.1 s")
    monkeypatch.setattr(sys.modules["sim.simulate"], "simulate", fail)
    assert main(RUN + ["-o", str(tmp_path / "o.csv")]) == 2
    err = capsys.readouterr().err
    assert "step size underflow" in err and "Traceback" not in err

    def gone(*a, **k):
        raise OSError(28, "No space left on device", str(tmp_path / "o.csv"))
    monkeypatch.setattr(sys.modules["sim.simulate"], "simulate", gone)
    assert main(RUN + ["-o", str(tmp_path / "o.csv")]) == 2
    err = capsys.readouterr().err
    assert "cannot write" in err and "No space left" in err and "Traceback" not in err


def test_atomic_write_names_the_target_not_the_temporary_file(tmp_path):
    from sim.io import atomic_write

    target = tmp_path / "adir"
    target.mkdir()
    with pytest.raises(OSError) as info:
        atomic_write(target, lambda fh: fh.write("x"))
    assert info.value.filename == str(target) and ".tmp_" not in str(info.value)
    assert _files(tmp_path) == ["adir"]


def test_interrupt_inside_a_kernel_is_recognised():
    from nolds_sc.executor import from_interrupt as _from_interrupt  # what sc-sim uses

    try:  # what CPython raises when a C function returns with a pending KeyboardInterrupt
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as ki:
            raise SystemError("CPUDispatcher(<function f>) returned a result with an exception "
                              "set") from ki
    except SystemError as exc:
        assert _from_interrupt(exc)
    assert not _from_interrupt(SystemError("unrelated"))


# ---- signals: a real two-worker sweep, the signal sent to the main process only

def _children(pid):
    out = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                stat = open(f"/proc/{name}/stat", "rb").read()
            except OSError:
                continue
            fields = stat[stat.rfind(b")") + 2:].split()
            if int(fields[1]) == pid:
                out.append((int(name), (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")))
    return out


def _alive(pid):
    try:
        stat = open(f"/proc/{pid}/stat", "rb").read()
    except FileNotFoundError:
        return False
    return stat[stat.rfind(b")") + 2:][:1] != b"Z"


@pytest.mark.slow
@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux /proc")
@pytest.mark.parametrize("sig, code, word", [(signal.SIGINT, 130, "interrupted"),
                                             (signal.SIGTERM, 143, "terminated")])
def test_signal_stops_a_sweep_and_its_workers(tmp_path, sig, code, word):
    from sim.sweep import SweepSettings, point_key

    out = tmp_path / "s.csv"
    journal = tmp_path / "s.csv.journal.jsonl"
    settings = SweepSettings(renormalisations=100000, min_renormalisations=100000, transient_revolutions=2)
    # one point finished by an earlier run: the journal must keep it
    done = {"key": point_key({"material": "aluminum", "omega0_rad_s": 25.0}, settings),
            "material": "aluminum", "omega0_rad_s": 25.0, "status": "ok", "error": "",
            "gt_exponent_nats_s": 1.0}
    journal.write_text(json.dumps(done) + "\n")
    cmd = [sys.executable, "-c", "import sys; from sim.cli import main; sys.exit(main())",
           "sweep", "--grid", "omega0=25,30,35", "--renormalisations", "100000", "--min-renormalisations",
           "100000", "--transient-revolutions", "2", "--workers", "2", "-o", str(out), "--quiet"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        deadline = time.monotonic() + 120
        workers = []
        while time.monotonic() < deadline:  # both workers past their imports and computing
            kids = [(p, cpu) for p, cpu in _children(proc.pid)
                    if b"spawn_main" in open(f"/proc/{p}/cmdline", "rb").read()]
            if len(kids) == 2 and all(cpu > 3.0 for _, cpu in kids):
                workers = [p for p, _ in kids]
                break
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.2)
        assert len(workers) == 2, "the workers did not start computing"
        t0 = time.monotonic()
        os.kill(proc.pid, sig)  # the process, not its group
        _, err = proc.communicate(timeout=30)
        took = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert took < 10, took
    assert proc.returncode == code, err
    assert word in err and "Traceback" not in err, err
    time.sleep(0.2)
    assert not [p for p in workers if _alive(p)], "workers left running"
    lines = journal.read_text().splitlines()  # intact: kept, every line whole
    assert [json.loads(x) for x in lines][0] == done
    assert "resumes" in err and not out.exists()

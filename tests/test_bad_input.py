"""Bad input through ``nolds-sc`` (issue #18 item 2): one row per case, exit 2, a message that
names the problem, no traceback, inputs unchanged, no output or temporary file left, and (for
every row marked so) nothing computed: the estimators are replaced by a function that fails the
test if it is reached, so each check provably comes first. Legitimate inputs the issue found
refused (tab-separated, gzip-compressed, Latin-1 tables) are read; Ctrl-C exits 130."""
import gzip
import hashlib
import json
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from nolds_sc.cli import main
from nolds_sc.io import read_series

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: The computations a bad-input row must never reach.
HEAVY = [("nolds_sc.selection", "choose_embedding"), ("nolds_sc.spectrum", "power_spectrum"),
         ("nolds_sc.report", "build_report"), ("nolds_sc.rosenstein", "lyap_rosenstein"),
         ("nolds_sc.kantz", "lyap_kantz"), ("nolds_sc.wolf", "lyap_wolf"),
         ("nolds_sc.consensus", "lyap_consensus"), ("nolds_sc.spectrum_lyap", "lyap_spectrum"),
         ("nolds_sc.poincare", "poincare_section"), ("nolds_sc.poincare", "stroboscopic_section"),
         ("nolds_sc.delay", "mutual_information"), ("nolds_sc.delay", "autocorrelation"),
         ("nolds_sc.fnn", "false_nearest_neighbors"), ("nolds_sc.fnn", "cao"),
         ("nolds_sc.engine", "map_ordered")]


def _stub_heavy(monkeypatch):
    """Fail the test if a case reaches an analysis: every check must come first."""
    import importlib

    def reached(*a, **k):
        raise AssertionError("the analysis started before the input was checked")

    for mod, name in HEAVY:
        monkeypatch.setattr(importlib.import_module(mod), name, reached)


def _series(n=400):
    t = np.arange(n) * 0.01
    return t, np.sin(7 * t) + 0.1 * np.cos(31 * t)


def _table(t, x, sep=","):
    return f"t{sep}x\n" + "".join(f"{a:.2f}{sep}{float(b)!r}\n" for a, b in zip(t, x))


def _inputs(d):
    """The files the rows read, written into directory d; returns {name: path}."""
    t, x = _series()
    files = {
        "ok.csv": _table(t, x).encode(),
        "binary.csv": bytes(range(256)) * 8,
        "text.npy": _table(t, x).encode(),
        "junk.npy": b"\x00\x01\x02garbage" * 20,
        "huge.csv": _table(t, x * 1e308).encode(),
        "tiny.csv": _table(t, x * 1e-200).encode(),
        "empty.csv": b"",
        "header.csv": b"t,x\n",
        "word.csv": b"t,x\n0,1\n1,oops\n",
        "nan.csv": b"t,x\n0,1\n1,nan\n2,3\n",
        "uneven.csv": b"t,x\n0,1\n1,2\n3,3\n4,4\n",
        "short.csv": _table(np.arange(40.0), np.sin(np.arange(40.0))).encode(),
        "ragged.csv": b"t,x\n0,1\n1,2,3,4\n2,3\n",
        "zip.csv": b"PK\x03\x04" + b"\x14" * 100,
    }
    out = {}
    for name, data in files.items():
        p = os.path.join(d, name)
        with open(p, "wb") as fh:
            fh.write(data)
        out[name] = p
    os.mkdir(os.path.join(d, "adir"))
    os.mkdir(os.path.join(d, "adir.csv"))
    return out


def _unwritable_dir(tmp_path):
    """A directory no file can be created in: chmod 555 (not for root), else /proc."""
    if os.geteuid() != 0:
        d = tmp_path / "ro"
        d.mkdir()
        d.chmod(0o555)
        return str(d)
    return "/proc"


OK = "{d}/ok.csv"
X = ["--column", "x"]
# (id, argv; {d} = the input directory, {out} = a directory for outputs, {ro} = unwritable,
#  message regex, whether the computations are stubbed out)
CASES = [
    # files whose message named no problem
    ("binary .csv", ["spectrum", "{d}/binary.csv", *X], r"not a text table: the file holds binary data", True),
    ("text named .npy", ["spectrum", "{d}/text.npy"], r"not a NumPy \.npy file but a text file; rename it", True),
    ("junk .npy", ["spectrum", "{d}/junk.npy"], r"not a NumPy \.npy file", True),
    ("zip named .csv", ["spectrum", "{d}/zip.csv"], r"zip archive, not a text table", True),
    ("values near 1e308", ["lyap", "{d}/huge.csv", *X], r"values up to 1\.1e\+308 in magnitude: their squares and sums overflow float64 .*; rescale the column", True),
    ("values near 1e-200", ["lyap", "{d}/tiny.csv", *X], r"no value larger than 1\.1e-200 .* squares underflow float64 .*; rescale the column", True),
    ("--column t (time as data)", ["lyap", OK, "--column", "t"], r"column 't' is the time column .*not a signal; choose a data column \('x'\)", True),
    ("--time-column = --column", ["spectrum", OK, "--column", "x", "--time-column", "x"], r"given both as the time column and as a data column", True),
    ("plot --columns with time", ["plot", OK, "--columns", "t,x", "-o", "{out}/f.png"], r"'t' is the time column", True),
    ("poincare --columns with time", ["poincare", OK, "--columns", "t,x", "--plane", "0:0"], r"'t' is the time column", True),
    ("--fit 0:99999", ["lyap", OK, *X, "--fit", "0:99999"], r"--fit 0:99999 ends at step 99,999, but the record has only 400 samples", True),
    ("--fit 5:3", ["lyap", OK, *X, "--fit", "5:3"], r"0 <= K0 < K1", True),
    ("--fit 3-9", ["lyap", OK, *X, "--fit", "3-9"], r"expected K0:K1", True),
    # accepted silently before
    ("dim --rtol -1", ["dim", OK, *X, "--rtol", "-1"], r"--rtol: expected a finite number > 0, got '-1'", True),
    ("dim --atol 0", ["dim", OK, *X, "--atol", "0"], r"--atol: expected a finite number > 0", True),
    ("dim --max-dim 0", ["dim", OK, *X, "--max-dim", "0"], r"--max-dim: expected an integer >= 1", True),
    ("spectrum --peaks -1", ["spectrum", OK, *X, "--peaks", "-1"], r"--peaks: expected an integer >= 0, got '-1'", True),
    ("--nperseg > N", ["spectrum", OK, *X, "--nperseg", "5000"], r"--nperseg 5,000 exceeds the record's 400 samples", True),
    ("--nperseg 1", ["spectrum", OK, *X, "--nperseg", "1"], r"--nperseg: expected an integer >= 2", True),
    ("--nperseg with periodogram", ["spectrum", OK, *X, "--method", "periodogram", "--nperseg", "64"], r"--nperseg applies to --method welch only", True),
    ("--plot fig.xyz", ["spectrum", OK, *X, "--plot", "{out}/fig.xyz"], r"extension \.xyz is not an image format matplotlib writes", True),
    ("--plot no extension", ["lyap", OK, *X, "--plot", "{out}/fig"], r"no extension is not an image format", True),
    ("plot -o x.foo", ["plot", OK, *X, "-o", "{out}/x.foo"], r"extension \.foo is not an image format", True),
    # output paths, checked before reading (were found after the analysis)
    ("--plot DIR", ["spectrum", OK, *X, "--plot", "{out}"], r"--plot .* is a directory; give a file name", True),
    ("--curve DIR", ["lyap", OK, *X, "--curve", "{d}/adir.csv"], r"--curve .*adir\.csv is a directory", True),
    ("--curve missing dir", ["lyap", OK, *X, "--curve", "/nonexistent/dir/c.csv"], r"the directory /nonexistent/dir does not exist", True),
    ("--plot missing dir", ["dim", OK, *X, "--plot", "{out}/no/f.png"], r"does not exist; create it first", True),
    ("--plot read-only", ["delay", OK, *X, "--plot", "{ro}/f.png"], r"cannot write in the directory", True),
    ("--curve read-only", ["lyap", OK, *X, "--curve", "{ro}/c.csv"], r"cannot write in the directory", True),
    ("--table DIR", ["lyap", OK, OK, *X, "--table", "{out}"], r"--table .* is a directory", True),
    ("--table missing dir", ["lyap", OK, *X, "--table", "{out}/no/t.csv"], r"does not exist", True),
    ("--table read-only", ["lyap", OK, *X, "--table", "{ro}/t.csv"], r"cannot write in the directory", True),
    ("--table = input", ["lyap", OK, *X, "--table", OK], r"is the input file", True),
    ("--curve = input", ["lyap", OK, *X, "--curve", OK], r"--curve .* is the input file", True),
    ("--curve = --plot", ["lyap", OK, *X, "--curve", "{out}/a.png", "--plot", "{out}/a.png"], r"name the same file", True),
    ("plot -o = input", ["plot", OK, "-o", OK], r"-o .* is the input file", True),
    ("plot -o DIR", ["plot", OK, *X, "-o", "{out}"], r"-o .* is a directory", True),
    ("report -o FILE", ["report", OK, *X, "-o", OK], r"-o .* exists and is not a directory", True),
    ("report -o read-only", ["report", OK, *X, "-o", "{ro}/rep"], r"cannot write in the directory", True),
    ("report -o under a file", ["report", OK, *X, "-o", "{d}/ok.csv/rep"], r"is a file, not a directory", True),
    ("report several -o FILE", ["report", OK, "{d}/short.csv", *X, "-o", OK], r"exists and is not a directory", True),
    # numeric options (parsed with a range)
    ("--surrogates -1", ["lyap", OK, *X, "--surrogates", "-1"], r"--surrogates: expected an integer >= 0", True),
    ("report --surrogates -1", ["report", OK, *X, "-o", "{out}/r", "--surrogates", "-1"], r"--surrogates: expected an integer >= 0", True),
    ("--dim 0", ["lyap", OK, *X, "--dim", "0"], r"--dim: expected an integer >= 1 or 'auto'", True),
    ("--tau 0", ["lyapspec", OK, *X, "--tau", "0"], r"--tau: expected an integer >= 1", True),
    # nolds' tau is the sampling interval: the message says it goes in --dt
    ("--tau 0.01 (nolds' tau)", ["lyap", OK, *X, "--tau", "0.01"],
     r"--tau: expected a delay in samples .*a sampling interval goes in --dt 0.01", True),
    ("--theiler -1", ["lyap", OK, *X, "--theiler", "-1"], r"--theiler: expected an integer >= 0", True),
    ("--dim abc", ["lyap", OK, *X, "--dim", "abc"], r"expected an integer or 'auto', got 'abc'", True),
    ("--max-steps 1", ["lyap", OK, *X, "--max-steps", "1"], r"--max-steps: expected an integer >= 2", True),
    ("--workers 0", ["lyap", OK, OK, *X, "--workers", "0"], r"--workers: expected an integer >= 1", True),
    ("lyapspec --neighbors 0", ["lyapspec", OK, *X, "--neighbors", "0"], r"--neighbors: expected an integer >= 1", True),
    ("delay --max-lag 10000", ["delay", OK, *X, "--max-lag", "10000"], r"--max-lag 10,000 needs a record of more than twice", True),
    ("delay --bins 1", ["delay", OK, *X, "--bins", "1"], r"--bins: expected an integer >= 2", True),
    ("--dt 0", ["spectrum", OK, *X, "--dt", "0"], r"dt must be a positive number", True),
    ("--dt nan", ["spectrum", OK, *X, "--dt", "nan"], r"dt must be a positive number", True),
    ("--metric manhattan", ["lyap", OK, *X, "--metric", "manhattan"], r"invalid choice: 'manhattan'", True),
    ("--aggregate with kantz", ["lyap", OK, *X, "--method", "kantz", "--aggregate", "mean"], r"--aggregate applies to --method rosenstein only", True),
    ("consensus --fit", ["lyap", OK, *X, "--method", "consensus", "--fit", "1:5"], r"--fit does not apply to --method consensus", True),
    ("wolf --curve", ["lyap", OK, *X, "--method", "wolf", "--curve", "{out}/c.csv"], r"--curve does not apply to --method wolf", True),
    ("poincare --plane x=0", ["poincare", OK, "--columns", "x", "--plane", "x=0"], r"J:VALUE", True),
    ("poincare --plane 5:0", ["poincare", OK, "--columns", "x", "--plane", "5:0"], r"J = 5 is not an index", True),
    ("poincare --plane 0:nan", ["poincare", OK, "--columns", "x", "--plane", "0:nan"], r"VALUE must be a finite number", True),
    ("glob matching nothing", ["lyap", "{d}/nothing_*.csv", *X], r"no file matches", True),
    # from tests/test_cli.py
    ("missing file", ["lyap", "/nonexistent/data.csv"], r"no such file", True),
    ("input is a directory", ["lyap", "{d}/adir"], r"is a directory, not a data file", True),
    ("empty file", ["lyap", "{d}/empty.csv"], r"empty", True),
    ("header only", ["lyap", "{d}/header.csv"], r"header but no data rows", True),
    ("unknown column", ["lyap", OK, "--column", "nope"], r"unknown column 'nope'; available columns: 't', 'x'", True),
    ("column index out of range", ["lyap", OK, "--column", "7"], r"index 7 is out of range", True),
    ("text in a number column", ["lyap", "{d}/word.csv", *X], r"'oops' is not a number", True),
    ("NaN", ["lyap", "{d}/nan.csv", *X], r"NaN or infinite", True),
    ("non-uniform time", ["lyap", "{d}/uneven.csv", *X], r"not uniformly sampled", True),
    ("ragged rows", ["lyap", "{d}/ragged.csv", *X], r"could not parse the file as a table", True),
    # these fail inside the estimator's own length check (40 samples: nothing heavy to stub)
    ("too short, dim given", ["lyap", "{d}/short.csv", *X, "--dim", "5", "--tau", "1"],
     r"series has 40 samples; dim=5, tau=1, max_steps=\d+ \(automatic\), theiler=\d+ needs at least \d+", False),
    ("too short, automatic", ["lyap", "{d}/short.csv", *X],
     r"choosing the embedding dimension automatically failed: series has 40 samples; .* needs at least \d+; .*--dim", False),
    ("too short, consensus", ["lyap", "{d}/short.csv", *X, "--dim", "5", "--method", "consensus"],
     r"series has 40 samples", False),
    ("--fit beyond the embedded record", ["lyap", OK, *X, "--dim", "4", "--tau", "8", "--fit", "0:370"],
     r"--fit 0:370: following neighbours for 370 steps with dim=4, tau=8, theiler=\d+ needs [\d,]+ samples, the record has 400; end the fit range at step \d+ or below", False),
]


def _digest(d):
    out = {}
    for root, _, names in os.walk(d):
        for n in names:
            p = os.path.join(root, n)
            out[os.path.relpath(p, d)] = hashlib.sha256(open(p, "rb").read()).hexdigest()
    return out


@pytest.mark.parametrize("case, argv, message, stub", CASES, ids=[c[0] for c in CASES])
def test_bad_input_exits_2_with_message_before_computing(tmp_path, capsys, monkeypatch, case, argv,
                                                         message, stub):
    d = tmp_path / "in"
    d.mkdir()
    _inputs(str(d))
    outdir = tmp_path / "out"
    outdir.mkdir()
    if stub:
        _stub_heavy(monkeypatch)
    before = _digest(d)
    subs = {"{d}": str(d), "{out}": str(outdir), "{ro}": _unwritable_dir(tmp_path)}
    args = []
    for a in argv:
        for k, v in subs.items():
            a = a.replace(k, v)
        args.append(a)
    code = main(args)
    out, err = capsys.readouterr()
    assert code == 2, (case, out, err)
    assert "error: " in err and re.search(message, err), err
    assert "Traceback" not in err and out == ""
    assert ".nolds-sc-" not in err  # never a temporary file's name
    assert _digest(d) == before  # inputs unchanged, nothing added beside them
    assert os.listdir(outdir) == []  # no output, no temporary file


# ---- legitimate inputs the issue found refused: read like the plain CSV

@pytest.fixture
def plain(tmp_path):
    t, x = _series()
    p = tmp_path / "plain.csv"
    p.write_text(_table(t, x))
    return read_series(p, column="x")


@pytest.mark.parametrize("name, data", [
    ("tab.csv", lambda t, x: _table(t, x, "\t").encode()),
    ("gzip_disguised.csv", lambda t, x: gzip.compress(_table(t, x).encode())),
    ("real.csv.gz", lambda t, x: gzip.compress(_table(t, x).encode())),
    ("tab.txt", lambda t, x: _table(t, x, "\t").encode()),
    ("bom.csv", lambda t, x: b"\xef\xbb\xbf" + _table(t, x).encode()),
    ("utf16.csv", lambda t, x: _table(t, x).encode("utf-16")),
    ("semicolon_tab_decimal_comma.tsv",
     lambda t, x: _table(t, x, "\t").replace(".", ",").encode()),
])
def test_other_encodings_and_separators_read_the_same(tmp_path, plain, name, data):
    t, x = _series()
    p = tmp_path / name
    p.write_bytes(data(t, x))
    ts = read_series(p, column="x")
    np.testing.assert_array_equal(ts.data, plain.data)
    assert ts.dt == pytest.approx(0.01) and ts.time_column == "t"


def test_latin1_is_read_with_a_note(tmp_path, capsys):
    t, x = _series()
    p = tmp_path / "latin.csv"
    p.write_bytes(_table(t, x).replace("t,x", "t,x (\u00b5m)").encode("latin-1"))
    before = p.read_bytes()
    ts = read_series(p, column="x (\u00b5m)")
    assert ts.columns == ("x (\u00b5m)",) and ts.data.size == 400
    assert any("not UTF-8" in n and "Latin-1" in n for n in ts.notes)
    assert main(["spectrum", str(p), "--column", "x (\u00b5m)", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert any("Latin-1" in w for w in d["warnings"])
    assert p.read_bytes() == before


def test_latin1_byte_after_the_sniffed_head_is_read(tmp_path):
    # the first 64 KiB are ASCII, a Latin-1 byte comes later (pandas' decode error is caught)
    t, x = _series(6000)
    text = _table(t, x)
    p = tmp_path / "late.csv"
    p.write_bytes(text.encode() + b"# caf\xe9\n")
    ts = read_series(p, column="x")
    assert ts.data.size == 6000 and any("Latin-1" in n for n in ts.notes)


def test_tab_separated_csv_through_the_cli(tmp_path, capsys):
    t, x = _series()
    p = tmp_path / "tab.csv"
    p.write_text(_table(t, x, "\t"))
    assert main(["spectrum", str(p), "--column", "x", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["column"] == "x" and d["result"]["params"]["dt"] == pytest.approx(0.01)


def test_library_may_still_read_the_time_column(tmp_path):
    # nolds-sc denoise keeps the time column by reading every column: only the CLI refuses it
    t, x = _series()
    p = tmp_path / "a.csv"
    p.write_text(_table(t, x))
    ts = read_series(p, column=["t", "x"])
    np.testing.assert_allclose(ts.data[:, 0], np.round(t, 2))
    with pytest.raises(ValueError, match="is the time column"):
        read_series(p, column="t", time_as_data=False)
    assert read_series(p, column="t", dt=0.5, time_as_data=False).dt == 0.5


# ---- figures in the format of their extension

@pytest.mark.parametrize("ext, magic", [(".svg", b"<?xml"), (".pdf", b"%PDF"), (".png", b"\x89PNG")])
def test_plot_is_written_in_the_format_of_its_extension(tmp_path, capsys, ext, magic):
    t, x = _series()
    p = tmp_path / "a.csv"
    p.write_text(_table(t, x))
    fig = tmp_path / f"fig{ext}"
    assert main(["spectrum", str(p), "--column", "x", "--plot", str(fig)]) == 0
    assert fig.read_bytes().startswith(magic)
    fig2 = tmp_path / f"series{ext}"
    assert main(["plot", str(p), "--column", "x", "--kind", "series", "-o", str(fig2)]) == 0
    assert fig2.read_bytes().startswith(magic)
    assert not [n for n in os.listdir(tmp_path) if n.startswith(".nolds-sc-")]


# ---- a write that fails late names the output, never the temporary file

def test_late_write_failure_names_the_output(tmp_path, monkeypatch):
    from nolds_sc.cli import CLIError, _write_all

    target = tmp_path / "adir.csv"
    target.mkdir()
    with pytest.raises(CLIError) as info:
        _write_all({str(target): b"x"})
    assert ".nolds-sc-" not in str(info.value) and "adir.csv" in str(info.value)

    def refuse(src, dst):
        raise PermissionError(13, "Permission denied", src, dst)
    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(CLIError) as info:
        _write_all({str(tmp_path / "a.png"): b"x", str(tmp_path / "b.csv"): b"y"})
    assert str(info.value).endswith("Permission denied") and ".nolds-sc-" not in str(info.value)
    assert sorted(os.listdir(tmp_path)) == ["adir.csv"]  # the staged files are gone


# ---- the README's example: --surrogates works with every single-estimator method

def test_surrogates_with_wolf(tmp_path, capsys):
    from nolds_sc import datasets

    x = datasets.henon(1500, random_state=0)[:, 0]
    p = tmp_path / "h.csv"
    p.write_text("x\n" + "".join(f"{float(v)!r}\n" for v in x))
    code = main(["lyap", str(p), "--method", "wolf", "--dim", "2", "--tau", "1",
                 "--surrogates", "5", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    env = json.loads(out)
    d, s = env["result"], env["checks"]["surrogates"]
    assert d["method"] == "wolf" and s["n"] == 5 and len(s["statistic_surrogates"]) == 5
    # the p-value of a rank test with 5 surrogates: (1 + number at least as large) / 6; a
    # surrogate without an exponent (None) counts as not chaotic
    data = s["statistic_data"]
    assert data == pytest.approx(d["exponent"])
    ge = sum(v is not None and v >= data for v in s["statistic_surrogates"])
    assert s["p_value"] == pytest.approx((1 + ge) / 6)


# ---- Ctrl-C

def test_interrupt_inside_a_kernel_is_recognised():
    from nolds_sc.cli import _from_interrupt

    try:  # what CPython raises when numba's dispatcher returns with a KeyboardInterrupt pending
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as ki:
            raise SystemError("CPUDispatcher(<function f>) returned a result with an exception "
                              "set") from ki
    except SystemError as exc:
        assert _from_interrupt(exc)
    assert not _from_interrupt(SystemError("unrelated"))


def _cpu_seconds(pid):
    stat = open(f"/proc/{pid}/stat", "rb").read()
    f = stat[stat.rfind(b")") + 2:].split()
    return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")


@pytest.mark.slow
@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux /proc")
@pytest.mark.parametrize("after_s", [3.0, 6.0])
def test_ctrl_c_during_the_analysis_exits_130(tmp_path, after_s):
    # 10^6 Lorenz samples keep the kernels busy for longer than the signal takes to arrive
    # (10^5 finished in 2.8 s on 2 cores, before 6 s of CPU, in one CI run; 3x10^5 in 3.1 s
    # once the warm-up below compiled every kernel it uses); an interrupt inside a numba kernel
    # used to print a SystemError traceback and exit 1
    from nolds_sc import datasets

    x = datasets.lorenz(1_000_000, random_state=0)[:, 0]
    # the kernels compiled first (a cold numba cache in CI): Ctrl-C while numba compiles can be
    # swallowed by llvmlite's ctypes callback and then only takes effect at the command's next
    # check (tests/test_cli.py::test_ctrl_c_swallowed_by_a_callback_is_still_an_interrupt);
    # this test is about an interrupt inside a running kernel
    # (2x10^4 samples: with 3,000 the cross-check's spectrum was too short to run, so its
    # kernels were compiled during the timed run, where the signal could land)
    warm = tmp_path / "warm" / "w.npy"
    warm.parent.mkdir()
    np.save(warm, x[:20_000])
    subprocess.run([sys.executable, "-m", "nolds_sc", "lyap", str(warm), "--dim", "3", "--tau",
                    "10"], cwd=ROOT, capture_output=True, check=True, timeout=600)
    p = tmp_path / "l.npy"
    np.save(p, x)
    curve = tmp_path / "c.csv"
    proc = subprocess.Popen([sys.executable, "-m", "nolds_sc", "lyap", str(p), "--dim", "3",
                             "--tau", "10", "--curve", str(curve)], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while _cpu_seconds(proc.pid) < after_s and time.monotonic() < deadline:
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.1)
        os.kill(proc.pid, signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert "nolds-sc: interrupted" in err and "Traceback" not in err and "SystemError" not in err
    assert not curve.exists() and sorted(os.listdir(tmp_path)) == ["l.npy", "warm"]


def _children(pid):
    out = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                stat = open(f"/proc/{name}/stat", "rb").read()
            except OSError:
                continue
            if int(stat[stat.rfind(b")") + 2:].split()[1]) == pid:
                out.append(int(name))
    return out


def _alive(pid):
    try:
        stat = open(f"/proc/{pid}/stat", "rb").read()
    except FileNotFoundError:
        return False
    return stat[stat.rfind(b")") + 2:][:1] != b"Z"


@pytest.mark.slow
@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux /proc")
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_ends_a_parallel_batch_and_its_workers(tmp_path, sig, code):
    from nolds_sc import datasets

    # eight records (about 1-2 s each on an idle machine), so that the batch is still running
    # when both workers have started computing, however fast the machine is
    files = []
    for k in range(8):
        p = tmp_path / f"l{k}.npy"
        np.save(p, datasets.lorenz(100_000, random_state=k)[:, 0])
        files.append(str(p))
    table = tmp_path / "t.csv"
    proc = subprocess.Popen([sys.executable, "-m", "nolds_sc", "lyap", *files, "--workers", "2",
                             "--table", str(table)], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 90
        workers = []
        while time.monotonic() < deadline:
            kids = [c for c in _children(proc.pid)
                    if b"spawn_main" in open(f"/proc/{c}/cmdline", "rb").read()]
            if len(kids) == 2 and all(_cpu_seconds(c) > 1.0 for c in kids):
                workers = kids
                break
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.2)
        assert len(workers) == 2, "the workers did not start computing"
        t0 = time.monotonic()
        os.kill(proc.pid, sig)
        _, err = proc.communicate(timeout=30)
        took = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert took < 10 and proc.returncode == code, (took, err)
    assert "Traceback" not in err
    time.sleep(0.2)
    assert not [w for w in workers if _alive(w)], "workers left running"
    assert not table.exists()

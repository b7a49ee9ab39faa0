"""First-run compilation: the cold-cache check, the CLI's one-line notice, `nolds-sc warmup`."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from nolds_sc import warmup
from nolds_sc.cli import main

ROOT = Path(__file__).resolve().parents[1]
HENON = str(ROOT / "data" / "henon.txt")

_PROBE = """
import sys
from nolds_sc import warmup, _kernels
cold = set(warmup.cold_kernels(("_kernels",)))
if sys.argv[1] == "compile":
    import numpy as np
    pts = np.random.default_rng(0).normal(size=(50, 2))
    _kernels.kdtree_build(pts, 16)
print("kdtree_build cold" if "_kernels.kdtree_build" in cold else "kdtree_build warm", len(cold))
"""


def _probe(cache_dir, mode):
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache_dir))
    out = subprocess.run([sys.executable, "-c", _PROBE, mode], env=env, cwd=ROOT,
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    return out.stdout.split()


@pytest.mark.slow  # compiles a kernel into an empty cache in a fresh process (8 s)
def test_an_empty_cache_is_cold_and_a_compiled_kernel_is_warm_afterwards(tmp_path):
    # a fresh NUMBA_CACHE_DIR holds nothing: every cached kernel of _kernels is cold
    first = _probe(tmp_path, "compile")
    assert first[:2] == ["kdtree_build", "cold"] and int(first[2]) > 10
    # the next process finds the kernel it compiled (and only that one) in the cache
    second = _probe(tmp_path, "check")
    assert second[:2] == ["kdtree_build", "warm"] and int(second[2]) == int(first[2]) - 1


def test_the_cli_prints_one_line_before_compiling(capsys, monkeypatch):
    # two of the entropy command's kernels cold, and one it never calls (Wolf's)
    cold = ["_kernels.kdtree_build", "_kernels.entropy.template_points", "_kernels.wolf_fet"]
    monkeypatch.setattr(warmup, "cold_kernels", lambda modules=("_kernels",): cold)
    assert main(["entropy", HENON, "--column", "0", "--json"]) == 0
    err = capsys.readouterr().err
    assert err.count("nolds-sc: compiling 2 numerical kernels (first run") == 1
    assert "about 5 s" in err  # 2 x KERNEL_SECONDS, rounded to 5 s
    assert "compiling 2 numerical kernels" in warmup.first_run_notice("lyap")  # kd-tree, Wolf
    for command in ("plot", "spectrum", "poincare"):  # draw or use numpy only: nothing to compile
        assert warmup.first_run_notice(command) is None


_LOADED = """
import contextlib, io, sys
from nolds_sc import warmup
from nolds_sc.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    main(sys.argv[1:])
names = {}
# the names cold_kernels gives: the package's own (re-exported) kernels, and those of the
# modules a command imports on its own; a kernel another module imports (knn_query,
# radius_query) has a name in each, joined by "|"
for mod in warmup.KERNEL_MODULES:
    if "nolds_sc." + mod in sys.modules:
        for name, disp in warmup._dispatchers(sys.modules["nolds_sc." + mod]):
            if disp.signatures:
                names.setdefault(id(disp), []).append(mod + "." + name)
print(" ".join(sorted("|".join(sorted(v)) for v in names.values())))
"""


@pytest.mark.slow  # one process per command (about 40 s)
@pytest.mark.parametrize("argv", [
    ["lyap"], ["lyap", "--method", "wolf"], ["lyapspec"], ["spectrum"], ["poincare", "--period", "1"],
    ["delay"], ["dim"], ["dim", "--method", "cao"], ["entropy"], ["entropy", "--kind", "permutation"],
    ["hurst"], ["dfa"], ["chaos01"], ["corrdim"], ["rqa"], ["denoise", "-o", "CLEAN"]])
def test_each_command_loads_only_the_kernels_it_lists(argv, tmp_path):
    """The notice counts a command's kernels from COMMAND_KERNELS: every kernel the command
    loads is listed there under one of its names (on a cold cache a kernel that another calls
    compiles too, and gets its signature)."""
    cmd = [a.replace("CLEAN", str(tmp_path / "clean.csv")) for a in argv]
    cmd[1:1] = [str(ROOT / "data" / "lorenz.csv"), "--column", "x"]
    out = subprocess.run([sys.executable, "-c", _LOADED] + cmd, cwd=ROOT, capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-500:]
    _, patterns = warmup.command_kernels(argv[0])
    loaded = out.stdout.split()
    assert [k for k in loaded if not any(warmup._selected(n, patterns) for n in k.split("|"))] == []
    if argv[0] in ("spectrum", "poincare"):
        assert loaded == [] and patterns == ()


def test_no_notice_on_a_warm_cache(capsys, monkeypatch):
    monkeypatch.setattr(warmup, "cold_kernels", lambda modules=("_kernels",): [])
    assert main(["entropy", HENON, "--column", "0", "--json"]) == 0
    assert "compiling" not in capsys.readouterr().err


def test_a_failing_check_never_stops_a_command(capsys, monkeypatch):
    def broken(modules=("_kernels",)):
        raise RuntimeError("numba changed its cache layout")

    monkeypatch.setattr(warmup, "cold_kernels", broken)
    assert warmup.first_run_notice("lyap") is None


@pytest.mark.slow
def test_warmup_compiles_everything_it_lists(capsys):
    assert main(["warmup"]) == 0
    out = capsys.readouterr().out
    assert "Rosenstein (flow, median and mean)" in out and "noise reduction" in out
    assert out.strip().splitlines()[-1].endswith(", 0 after")  # no kernel left to compile

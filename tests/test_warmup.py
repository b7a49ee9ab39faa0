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
    monkeypatch.setattr(warmup, "cold_kernels", lambda modules=("_kernels",): ["_kernels.a", "_kernels.b"])
    assert main(["entropy", HENON, "--column", "0", "--json"]) == 0
    err = capsys.readouterr().err
    assert err.count("nolds-sc: compiling 2 numerical kernels (first run") == 1
    assert warmup.first_run_notice("plot") is None  # draws, compiles nothing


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

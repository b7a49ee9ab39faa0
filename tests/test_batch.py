"""Several files at once: `nolds-sc lyap A B ...` / a glob, and `nolds-sc report A B -o DIR`.

Each file's row must equal what the single-file command gives (the batch only distributes the
same work), a bad file gives an error row and exit code 2 without stopping the others, and the
Dask path (a LocalCluster's scheduler address) gives the same rows as local processes.
"""
import csv
import json
import os

import numpy as np
import pytest

from nolds_sc.cli import main
from nolds_sc.datasets import henon, logistic
from nolds_sc.engine import expand_paths, map_ordered


@pytest.fixture
def records(tmp_path):
    paths = []
    for name, x in (("henon", henon(3000, random_state=1)[:, 0]), ("logistic", logistic(3000, random_state=2))):
        p = tmp_path / f"{name}.csv"
        np.savetxt(p, x, header="x", comments="", fmt="%.12g")
        paths.append(str(p))
    return paths


def _single(path, capsys):
    assert main(["lyap", path, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_rows_equal_the_single_file_results_and_keep_the_order(records, tmp_path, capsys):
    singles = [_single(p, capsys) for p in records]
    table = tmp_path / "rows.csv"
    code = main(["lyap", *records, "--json", "--workers", "2", "--table", str(table)])
    out = capsys.readouterr()
    assert code == 0, out.err
    d = json.loads(out.out)
    assert d["schema"] == 2 and d["command"] == "lyap"
    assert d["n_files"] == 2 and d["n_failed"] == 0
    for s, b in zip(singles, d["files"]):
        assert b == s  # each file's entry is the envelope a single-file call prints
    with open(table) as fh:
        rows = list(csv.DictReader(fh))
    assert [r["file"] for r in rows] == records
    assert [float(r["exponent"]) for r in rows] == [s["result"]["exponent"] for s in singles]


def test_a_glob_expands_sorted_and_a_bad_file_is_an_error_row(records, tmp_path, capsys):
    (tmp_path / "zbad.csv").write_text("x\n1\nfoo\n3\n")
    pattern = str(tmp_path / "*.csv")
    assert expand_paths([pattern]) == sorted(records + [str(tmp_path / "zbad.csv")])
    code = main(["lyap", pattern, "--workers", "1"])
    out = capsys.readouterr()
    assert code == 2
    assert "zbad.csv" in out.out and "error:" in out.out  # its row says what went wrong
    assert "row 2" in out.err and "nolds-sc: error:" in out.err
    assert out.out.count("exponential") >= 2  # the good files were analysed
    with pytest.raises(ValueError, match="no file matches"):
        expand_paths([str(tmp_path / "nothing*.csv")])
    assert main(["lyap", str(tmp_path / "nothing*.csv")]) == 2


def test_figures_and_curves_are_refused_for_several_files(records, tmp_path, capsys):
    assert main(["lyap", *records, "--plot", str(tmp_path / "p.png")]) == 2
    assert "--plot takes one FILE" in capsys.readouterr().err
    assert not (tmp_path / "p.png").exists()


def test_dask_scheduler_gives_the_same_rows_as_local_processes(records, capsys):
    distributed = pytest.importorskip("dask.distributed")
    assert main(["lyap", *records, "--json", "--workers", "1"]) == 0
    local = json.loads(capsys.readouterr().out)
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        assert main(["lyap", *records, "--json", "--scheduler", cluster.scheduler_address]) == 0
    remote = json.loads(capsys.readouterr().out)
    assert [f["result"]["exponent"] for f in remote["files"]] == \
        [f["result"]["exponent"] for f in local["files"]]


def test_map_ordered_returns_exceptions_in_place():
    out = map_ordered(_inverse, [1, 0, 4], workers=1)
    assert out[0] == 1.0 and isinstance(out[1], ZeroDivisionError) and out[2] == 0.25


def _inverse(v):
    return 1 / v


@pytest.mark.slow  # two whole reports in worker processes (9 s)
def test_report_of_several_files_writes_one_directory_each_and_a_summary(records, tmp_path,
                                                                        capsys):
    out = tmp_path / "reports"
    code = main(["report", *records, "-o", str(out), "--surrogates", "0", "--workers", "2"])
    res = capsys.readouterr()
    assert code == 0, res.err
    for name in ("henon", "logistic"):
        assert (out / name / "index.html").exists() and (out / name / "summary.json").exists()
        summary = json.loads((out / name / "summary.json").read_text())
        assert summary["file"].endswith(f"{name}.csv")
    with open(out / "summary.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [os.path.basename(r["file"]) for r in rows] == ["henon.csv", "logistic.csv"]
    one = json.loads((out / "henon" / "summary.json").read_text())
    assert float(rows[0]["rosenstein_exponent"]) == pytest.approx(
        one["exponents"]["rosenstein"]["exponent"], rel=1e-12)
    assert 'href="henon/index.html"' in (out / "index.html").read_text()

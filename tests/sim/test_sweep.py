"""Sweeps: grid expansion, resume, error rows, the table, and the Dask path on a LocalCluster.

The ground-truth numbers themselves are tested in test_lyapunov.py; here the points are short
(20-30 renormalisations after 2 transient revolutions) because only the machinery is checked.
"""
import json
import os

import pytest

from sim import sweep as sw

FAST = sw.SweepSettings(renormalisations=30, min_renormalisations=20, transient_revolutions=2)


def test_expand_grid_is_the_cartesian_product_with_canonical_names():
    pts = sw.expand_grid({"material": ["aluminum", "steel"], "omega0": [25.0, 30.0, 35.0]})
    assert len(pts) == 6
    assert pts[0] == {"material": "aluminum", "omega0_rad_s": 25.0}
    assert pts[-1] == {"material": "steel", "omega0_rad_s": 35.0}
    with pytest.raises(ValueError, match="unknown sweep parameter 'omega'"):
        sw.expand_grid({"omega": [1.0]})
    with pytest.raises(ValueError, match="appears twice"):
        sw.expand_grid({"omega0": [1.0], "omega0_rad_s": [2.0]})


def test_point_key_depends_on_parameters_and_ground_truth_settings_only():
    p = {"material": "steel", "omega0": 30.0}
    k = sw.point_key(p, FAST)
    assert k == sw.point_key({"omega0_rad_s": 30.0, "material": "steel"}, FAST)
    assert k != sw.point_key({"material": "steel", "omega0": 31.0}, FAST)
    assert k != sw.point_key(p, sw.SweepSettings(renormalisations=31, min_renormalisations=20,
                                                 transient_revolutions=2))
    assert k == sw.point_key(p, sw.SweepSettings(renormalisations=30, min_renormalisations=20,
                                                 transient_revolutions=2, records_dir="/tmp"))


def test_a_failing_point_is_recorded_and_the_sweep_goes_on(tmp_path, monkeypatch):
    import sys

    out = str(tmp_path / "t.csv")
    good = {"material": "aluminum", "omega0": 30.0}
    # impossible parameters (the drop line misses the rod) are refused before anything runs
    with pytest.raises(ValueError, match="impact_distance"):
        sw.sweep([good, {**good, "impact_distance_m": 10.0}], out, FAST, workers=1)
    assert not os.path.exists(out)
    # a point that fails while it runs gives an error row; the others are computed
    module = sys.modules["sim.lyapunov"]
    real = module.lyapunov

    def flaky(params, **kw):
        if params.omega0_rad_s == 31.0:
            raise RuntimeError("no impact within 2.03 s")
        return real(params, **kw)

    monkeypatch.setattr(module, "lyapunov", flaky)
    rows = sw.sweep([good, {**good, "omega0": 31.0}, {**good, "omega0": 32.0}], out, FAST,
                    workers=1)
    assert [r["status"] for r in rows] == ["ok", "error", "ok"]
    assert rows[1]["error"].startswith("RuntimeError: no impact within 2.03 s")
    table = sw.read_table(out)
    assert [r["status"] for r in table] == ["ok", "error", "ok"]
    assert table[0]["gt_exponent_nats_s"] == pytest.approx(rows[0]["gt_exponent_nats_s"],
                                                           rel=1e-12)
    # the failed point is retried on the next run, the finished ones are reused
    monkeypatch.setattr(module, "lyapunov", real)
    again = sw.sweep([good, {**good, "omega0": 31.0}, {**good, "omega0": 32.0}], out, FAST,
                     workers=1)
    assert [r["status"] for r in again] == ["ok", "ok", "ok"]
    assert again[0]["wall_s"] == pytest.approx(rows[0]["wall_s"])


def test_resume_reuses_finished_points_and_runs_only_the_rest(tmp_path):
    out = str(tmp_path / "r.csv")
    first = sw.expand_grid({"material": ["aluminum"], "omega0": [30.0]})
    rows1 = sw.sweep(first, out, FAST, workers=1)
    # an interrupted run left one finished point in the journal, nothing in the table
    os.rename(out, out + ".old")
    with open(sw._journal_path(out), "w") as fh:
        fh.write(json.dumps(rows1[0]) + "\n")
        fh.write('{"key": "cut-off line')  # a line cut by the interruption is ignored
    calls = []
    both = sw.expand_grid({"material": ["aluminum"], "omega0": [30.0, 35.0]})
    rows2 = sw.sweep(both, out, FAST, workers=1, progress=lambda d, n, r: calls.append(r))
    assert rows2[0]["wall_s"] == rows1[0]["wall_s"]  # reused, not recomputed
    assert rows2[1]["omega0_rad_s"] == 35.0 and rows2[1]["status"] == "ok"
    assert not os.path.exists(sw._journal_path(out))
    # a third run finds everything in the table and computes nothing
    rows3 = sw.sweep(both, out, FAST, workers=1)
    assert [r["wall_s"] for r in rows3] == pytest.approx([r["wall_s"] for r in rows2])


@pytest.mark.slow  # a Dask cluster (10 s); the batch analysis's Dask path stays in the default tier
def test_local_processes_and_dask_cluster_give_the_same_rows(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    pts = sw.expand_grid({"material": ["aluminum", "steel"], "omega0": [30.0]})
    local = sw.sweep(pts, str(tmp_path / "local.csv"), FAST, workers=2)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = sw.sweep(pts, str(tmp_path / "dask.csv"), FAST,
                          scheduler=cluster.scheduler_address)
    for a, b in zip(local, remote):
        assert a["key"] == b["key"]
        assert a["gt_exponent_nats_s"] == b["gt_exponent_nats_s"]  # deterministic model


def test_cli_sweep_writes_the_table_and_the_figure(tmp_path):
    from sim.cli import main

    out, png = tmp_path / "s.csv", tmp_path / "s.png"
    rc = main(["sweep", "--grid", "omega0=25:35:2", "--renormalisations", "30",
               "--min-renormalisations", "20", "--transient-revolutions", "2", "--workers", "1",
               "--quiet", "-o", str(out), "--plot", str(png)])
    assert rc == 0
    rows = sw.read_table(str(out))
    assert [r["omega0_rad_s"] for r in rows] == [25.0, 35.0]
    assert png.stat().st_size > 10_000
    assert main(["sweep", "--grid", "omega=1,2", "-o", str(out)]) == 2


def test_parquet_table_round_trips_or_says_what_it_needs(tmp_path):
    out = str(tmp_path / "t.parquet")
    pts = [{"material": "aluminum", "omega0": 30.0}]
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        with pytest.raises(ValueError, match="pyarrow"):
            sw.sweep(pts, out, FAST, workers=1)
        return
    rows = sw.sweep(pts, out, FAST, workers=1)
    back = sw.read_table(out)
    assert back[0]["gt_exponent_nats_s"] == rows[0]["gt_exponent_nats_s"]


@pytest.mark.slow  # two sweeps in worker processes (13 s)
def test_time_limit_leaves_the_rest_for_the_next_run(tmp_path):
    out = str(tmp_path / "limit.csv")
    pts = sw.expand_grid({"material": ["aluminum"], "omega0": [26.0, 28.0, 30.0, 32.0, 34.0,
                                                               36.0]})
    rows = sw.sweep(pts, out, FAST, workers=2, time_limit_s=0.01)
    status = [r["status"] for r in rows]
    assert "not run" in status and "ok" in status  # running points finish, queued ones wait
    assert all(s in ("ok", "not run") for s in status)
    assert [r["status"] for r in sw.read_table(out)] == status
    again = sw.sweep(pts, out, FAST, workers=2)
    assert [r["status"] for r in again] == ["ok"] * 6
    for a, b in zip(rows, again):
        if a["status"] == "ok":
            assert b["wall_s"] == pytest.approx(a["wall_s"])  # reused


def test_time_limit_holds_with_one_worker(tmp_path, monkeypatch):
    """One worker runs the points inline; they used to run inside submit, all of them before
    the time limit's timer started, so --time-limit stopped nothing with --workers 1."""
    import time

    real = sw.run_point

    def slow(point, settings):
        time.sleep(1.0)  # the 0.25 s limit passes while the first point runs
        return real(point, settings)

    monkeypatch.setattr(sw, "run_point", slow)
    out = str(tmp_path / "one.csv")
    pts = sw.expand_grid({"material": ["aluminum"], "omega0": [26.0, 30.0, 34.0]})
    # a limit of 0.01 s could pass before the first point started on a loaded machine (the
    # timer runs on its own thread), leaving all three "not run"; 0.25 s leaves room for that
    rows = sw.sweep(pts, out, FAST, workers=1, time_limit_s=0.25)
    assert [r["status"] for r in rows] == ["ok", "not run", "not run"]
    assert [r["status"] for r in sw.read_table(out)] == ["ok", "not run", "not run"]


def test_records_are_written_for_the_analysis_outside_sim(tmp_path):
    """#17 item 5: a sweep writes each point's record (the CSV contract) and runs no analysis;
    `nolds-sc lyap 'DIR/*.csv' --table` (or the reproduction script) analyses them."""
    import csv

    settings = sw.SweepSettings(renormalisations=30, min_renormalisations=20, transient_revolutions=2,
                                record_columns=("x_c5_m", "y_c5_m"), record_revolutions=2,
                                records_dir=str(tmp_path))
    rows = sw.sweep([{"material": "aluminum", "omega0": 30.0}], str(tmp_path / "t.csv"), settings,
                    workers=1)
    assert rows[0]["status"] == "ok", rows[0]["error"]
    path = rows[0]["record"]
    assert os.path.dirname(path) == str(tmp_path) and rows[0]["key"] in os.path.basename(path)
    with open(path) as fh:
        assert next(csv.reader(fh)) == ["t_s", "x_c5_m", "y_c5_m"]
    assert not any(k.startswith(("x_c5_m_", "y_c5_m_")) for k in rows[0])  # no estimates here
    with pytest.raises(ValueError, match="record_columns needs records_dir"):
        sw.SweepSettings(record_columns=("y_c5_m",))


def test_a_key_of_decimal_digits_is_read_back_as_text(tmp_path):
    # a point key is 12 hex digits: "410166581154" (all decimal) or "12e456789abc" came back from
    # the CSV as a number, so the point was not found in the table and was computed again (the
    # batch-and-sweeps tutorial's resumed sweep recomputed one of its four points)
    rows = [{"key": "410166581154", "status": "ok", "x": 1.5},
            {"key": "12e456789012", "status": "ok", "x": 2.0}]
    path = str(tmp_path / "t.csv")
    sw.write_table(rows, path)
    back = sw.read_table(path)
    assert [r["key"] for r in back] == ["410166581154", "12e456789012"]
    assert [r["x"] for r in back] == [1.5, 2.0]
    assert set(sw._load_done(path)) == {"410166581154", "12e456789012"}

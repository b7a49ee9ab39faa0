"""The one executor (nolds_sc.executor) and the one file writer (nolds_sc.atomic) that the
analysis side and the simulator share (issue #17 item 5): the inline executor runs a task only
when it is asked for, a caller's Dask client is used and left open, there is one `Terminated`,
a write is whole or absent, and ``sim`` imports nothing of nolds_sc but these two modules."""
import concurrent.futures as cf
import os
import subprocess
import sys
import threading
import types

import pytest

from nolds_sc import atomic, executor

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _python(code):
    """stdout of `code` in a fresh interpreter on this source tree."""
    env = {**os.environ, "PYTHONPATH": ROOT + os.pathsep + os.environ.get("PYTHONPATH", "")}
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, check=True,
                          capture_output=True, text=True).stdout


def test_inline_executor_runs_a_task_only_when_it_is_asked_for():
    # the old inline executor ran each task inside submit: a time limit (which cancels the
    # tasks not yet started) could never stop anything with one worker
    ran = []
    ex, close = executor.open_executor(1)
    futures = [ex.submit(ran.append, k) for k in range(4)]
    assert ran == [] and not any(f.done() for f in futures)
    assert futures[2].result() is None and ran == [2]  # result() runs it
    assert futures[3].cancel()  # not started: cancelled, never run
    assert [f for f in executor.as_completed(futures)] == futures  # in submission order
    assert ran == [2, 0, 1] and futures[3].cancelled()
    ex.submit(ran.append, 9)
    close()  # cancels what was never asked for
    assert ran == [2, 0, 1]
    with pytest.raises(RuntimeError, match="after shutdown"):
        ex.submit(ran.append, 10)


def test_inline_executor_honours_a_cancel_from_another_thread_while_a_task_runs():
    """What a sweep's --time-limit does: a timer thread cancels every future while the first
    one runs; the running one finishes, the others come out cancelled without running."""
    started = threading.Event()
    ran = []

    def task(k):
        ran.append(k)
        if k == 0:
            started.set()
            release.wait(5)
        return k

    release = threading.Event()
    ex, close = executor.open_executor(1)
    futures = [ex.submit(task, k) for k in range(3)]

    def stop_new():
        started.wait(5)
        for f in futures:
            f.cancel()
        release.set()

    threading.Thread(target=stop_new, daemon=True).start()
    out = [(f.cancelled() or f.result()) for f in executor.as_completed(futures)]
    close()
    assert ran == [0] and out == [0, True, True]


def test_a_task_error_comes_back_through_its_future_and_ctrl_c_stops_at_once():
    ex, close = executor.open_executor(1)
    f = ex.submit(int, "x")
    assert isinstance(f.exception(), ValueError)
    with pytest.raises(ValueError):
        f.result()

    def interrupt():
        raise KeyboardInterrupt

    ran = []
    futures = [ex.submit(interrupt), ex.submit(ran.append, 1)]
    with pytest.raises(KeyboardInterrupt):
        for fut in executor.as_completed(futures):
            fut.result()
    close()
    assert ran == [] and futures[1].cancelled()


def test_map_ordered_with_one_worker_and_with_a_callers_client():
    assert executor.map_ordered(abs, [-1, 2, -3], workers=1) == [1, 2, 3]

    class Client:  # a dask.distributed.Client's part that the executor uses
        closed = False

        def get_executor(self):
            return cf.ThreadPoolExecutor(2)

        def close(self):
            self.closed = True

    client = Client()
    assert executor.map_ordered(abs, [-4, 5], client=client) == [4, 5]
    assert not client.closed  # the caller's client is the caller's to close
    ex, close = executor.open_executor(client=client)
    close()
    assert not client.closed


def test_a_scheduler_address_makes_a_client_that_close_closes(monkeypatch):
    made = []

    class Client:
        def __init__(self, address, **kw):
            self.address, self.closed = address, False
            made.append(self)

        def get_executor(self):
            return cf.ThreadPoolExecutor(1)

        def close(self):
            self.closed = True

    monkeypatch.setitem(sys.modules, "dask.distributed", types.SimpleNamespace(Client=Client))
    ex, close = executor.open_executor(scheduler="tcp://host:8786")
    assert made[0].address == "tcp://host:8786" and not made[0].closed
    close()
    assert made[0].closed


def test_one_terminated_class_under_every_old_name():
    import nolds_sc.engine
    import sim.executor
    import sim.sweep

    assert (nolds_sc.engine.Terminated is sim.executor.Terminated is sim.sweep.Terminated
            is executor.Terminated)
    assert issubclass(executor.Terminated, KeyboardInterrupt)  # ends a command as Ctrl-C does
    assert nolds_sc.engine.open_executor is sim.executor.open_executor is executor.open_executor


def test_the_shared_modules_import_neither_numpy_nor_numba():
    out = _python("import sys, nolds_sc.executor, nolds_sc.atomic, nolds_sc.renames; "
                  "print(sorted(m for m in ('numpy', 'numba') if m in sys.modules))")
    assert out.strip() == "[]"


def test_sim_imports_only_the_shared_modules_of_nolds_sc():
    """sim and nolds_sc keep apart (the CSV is their contract); the exceptions are the
    dependency-free executor and writer (#17 item 5) and the table of renamed names with its
    deprecation helpers (#17 item 6): importing sim.sweep, or running
    ``sc-sim --help``, loads no estimator and none of nolds_sc's numba kernels."""
    out = _python("import sys, sim, sim.sweep, sim.table, sim.io\n"
                  "from sim.cli import main\n"
                  "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
                  "print('MODULES', sorted(m for m in sys.modules if m.startswith('nolds_sc')))")
    line = out.splitlines()[-1]
    assert line == ("MODULES ['nolds_sc', 'nolds_sc.atomic', 'nolds_sc.executor', "
                    "'nolds_sc.renames']"), line


# ---- the writer

def test_atomic_write_is_whole_or_absent(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old\n")

    def half(fh):
        fh.write("new, partial")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic.atomic_write(target, half)
    assert target.read_text() == "old\n" and os.listdir(tmp_path) == ["out.csv"]
    atomic.atomic_write(target, lambda fh: fh.write("new\n"))
    assert target.read_text() == "new\n" and os.listdir(tmp_path) == ["out.csv"]
    with pytest.raises(OSError) as info:
        atomic.atomic_write(tmp_path / "missing" / "x.csv", lambda fh: fh.write("x"))
    assert info.value.filename == str(tmp_path / "missing" / "x.csv")


def test_write_all_stages_everything_before_renaming(tmp_path, monkeypatch):
    (tmp_path / "a.png").write_bytes(b"old")
    (tmp_path / "adir").mkdir()
    with pytest.raises(OSError) as info:  # the second cannot be renamed onto a directory
        atomic.write_all({tmp_path / "b.csv": b"b", tmp_path / "adir": b"x"}, prefix=".p-")
    assert info.value.filename == str(tmp_path / "adir") and ".p-" not in str(info.value)
    assert sorted(os.listdir(tmp_path)) == ["a.png", "adir", "b.csv"]  # b.csv was renamed
    real = atomic._stage

    def fail_second(path, write, **kw):
        if path.endswith("c.csv"):
            raise OSError(28, "No space left on device", path)
        return real(path, write, **kw)

    monkeypatch.setattr(atomic, "_stage", fail_second)
    with pytest.raises(OSError, match="No space"):
        atomic.write_all({tmp_path / "a.png": b"new", tmp_path / "c.csv": b"c"})
    assert (tmp_path / "a.png").read_bytes() == b"old"  # staged, never renamed, removed
    assert sorted(os.listdir(tmp_path)) == ["a.png", "adir", "b.csv"]

"""The executor of a sweep: local processes, one inline worker, or a Dask cluster, and how its
workers are ended on Ctrl-C or SIGTERM (moved out of sim.sweep).

open_executor(workers, scheduler) -> (executor, close)
Terminated        SIGTERM arrived while the workers ran (they have been ended)
_end_workers(ex)  SIGTERM, then SIGKILL, every worker process and its children

Standard library only (dask.distributed when a scheduler address is given). nolds_sc.engine has
the analysis side's own executor: sim does not import nolds_sc.
"""
from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import os
import signal
import time

__all__ = ["open_executor", "Terminated"]


class _Inline:
    """A one-worker executor that runs each task when its result is asked for (no pickling)."""

    def __init__(self):
        self.futures = []

    def submit(self, fn, *args):
        f = cf.Future()
        f.set_running_or_notify_cancel()
        try:
            f.set_result(fn(*args))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller via the future
            f.set_exception(exc)
        return f

    def shutdown(self, wait=True, cancel_futures=False):
        pass


def open_executor(workers: int | None = None, scheduler: str | None = None):
    """(executor, close) for local processes, one inline worker, or a Dask scheduler address."""
    if scheduler is not None:
        try:
            from dask.distributed import Client
        except ImportError:
            raise ValueError("a scheduler address needs dask.distributed: "
                             "pip install 'dask[distributed]'") from None
        client = Client(scheduler, set_as_default=False, timeout="30s")
        return client.get_executor(), client.close
    n = os.cpu_count() or 1 if workers is None else int(workers)
    if n < 1:
        raise ValueError(f"workers = {workers!r}; need at least 1")
    if n == 1:
        ex = _Inline()
        return ex, ex.shutdown
    ex = cf.ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                                initializer=_worker_init)
    return ex, lambda: ex.shutdown(wait=True, cancel_futures=True)


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived while a sweep's worker processes ran (they have been ended)."""


def _worker_init() -> None:
    """Pool workers leave Ctrl-C to the main process, which ends them (see _end_workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _raise_terminated(signum, frame):
    raise Terminated(f"signal {signum}")


def _children(pids: set[int]) -> set[int]:
    """Processes whose parent is in `pids` (Linux /proc; empty elsewhere)."""
    out = set()
    try:
        names = os.listdir("/proc")
    except OSError:
        return out
    for name in names:
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", "rb") as fh:
                stat = fh.read()
        except OSError:
            continue
        fields = stat[stat.rfind(b")") + 2:].split()
        if len(fields) > 1 and int(fields[1]) in pids:
            out.add(int(name))
    return out


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            stat = fh.read()
        return stat[stat.rfind(b")") + 2:][:1] != b"Z"
    except FileNotFoundError:
        return False
    except OSError:
        pass
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    return True


def _end_workers(executor, grace_s: float = 3.0) -> None:
    """SIGTERM every worker process of `executor` and their children (the ``nolds-sc``
    analyses), SIGKILL what is left after `grace_s`; then shut the executor down without
    waiting. The default shutdown waits for the running points, which can take minutes."""
    procs = list((getattr(executor, "_processes", None) or {}).values())
    tree = {p.pid for p in procs if p.pid}
    frontier = set(tree)
    while frontier:
        frontier = _children(frontier) - tree
        tree |= frontier
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for pid in tree:
            try:
                os.kill(pid, sig)
            except OSError:
                pass
        deadline = time.monotonic() + grace_s
        for p in procs:
            p.join(max(0.0, deadline - time.monotonic()))
        while any(_alive(pid) for pid in tree) and time.monotonic() < deadline:
            time.sleep(0.05)
        tree = {pid for pid in tree if _alive(pid)}
        if not tree:
            break
    executor.shutdown(wait=False, cancel_futures=True)

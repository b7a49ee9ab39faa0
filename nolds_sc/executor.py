"""Where batch work runs: local processes, one inline worker, or a Dask cluster, behind one
concurrent.futures-style interface, and how its workers are ended on Ctrl-C or SIGTERM.

Index
-----
open_executor(workers, scheduler, client)  (executor, close)
executing(workers, scheduler, client)      the same as a context manager that ends the workers
                                           at once on an exception and installs the SIGTERM
                                           handler while a process pool runs
as_completed(futures)                      futures as they finish (runs inline ones in turn)
map_ordered(fn, items, ...)                fn(item) for every item; results in input order
Terminated                                 SIGTERM arrived while worker processes ran
watch_interrupts, restore_interrupts       a command's SIGINT handler and unraisable hook, so
                                           that a Ctrl-C a callback swallowed is not lost
seen_interrupt, check_interrupt            whether one came (raise KeyboardInterrupt if so)
from_interrupt(exc)                        whether an exception was caused by a Ctrl-C

Standard library only (dask.distributed only when a scheduler address is given): one of the
three modules of ``nolds_sc`` that ``sim`` imports (with ``nolds_sc.atomic`` and
``nolds_sc.renames``). ``nolds_sc.engine``
(the analysis side) and ``sim.executor`` (the simulator's sweeps) re-export it.

Engines: ``workers`` local processes (default: all cores; 1 runs inline in this process,
nothing pickled); ``scheduler``, the address of a dask.distributed scheduler
(``tcp://host:8786``), whose ``Client.get_executor()`` is a concurrent.futures executor, so the
code that submits work is the same for one laptop and for a cluster; or ``client``, a
``dask.distributed.Client`` the caller already has (as stumpy's ``stumped(client, ...)``),
used as it is and left open.

The inline executor runs a task only when it is asked for (``as_completed`` below, or the
future's ``result()``), never inside ``submit``: a task cancelled before its turn (a time limit)
does not run. ``concurrent.futures.as_completed`` and ``wait`` do not run its tasks; use this
module's ``as_completed``.

Signals: local worker processes ignore Ctrl-C; when the main process is interrupted (SIGINT, or
SIGTERM, which raises `Terminated` while a pool runs) it ends the workers and their children at
once instead of waiting for the items they are computing.
"""
from __future__ import annotations

import concurrent.futures as cf
import contextlib
import multiprocessing
import os
import signal
import sys
import threading
import time
from typing import Callable, Iterable, Sequence

__all__ = ["open_executor", "executing", "as_completed", "map_ordered", "Terminated",
           "watch_interrupts", "restore_interrupts", "seen_interrupt", "check_interrupt",
           "from_interrupt"]


class Terminated(KeyboardInterrupt):
    """SIGTERM arrived while worker processes ran (they have been ended)."""


def _worker_init() -> None:
    """Pool workers leave Ctrl-C to the main process, which ends them (see _end_workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _raise_terminated(signum, frame):
    raise Terminated(f"signal {signum}")


class _InlineFuture(cf.Future):
    """A future whose task runs in this process, in the thread that first asks for it."""

    def __init__(self, fn, args, kwargs):
        super().__init__()
        self._task = (fn, args, kwargs)

    def _run(self) -> None:
        task, self._task = self._task, None
        if task is None or not self.set_running_or_notify_cancel():
            return  # already run, or cancelled before its turn
        fn, args, kwargs = task
        try:
            value = fn(*args, **kwargs)
        except BaseException as exc:  # noqa: BLE001 - handed over through the future
            self.set_exception(exc)
            if not isinstance(exc, Exception):
                raise  # Ctrl-C stops the run here, not after the remaining tasks
        else:
            self.set_result(value)

    def result(self, timeout=None):
        self._run()
        return super().result(timeout)

    def exception(self, timeout=None):
        self._run()
        return super().exception(timeout)


class _Inline:
    """One worker in this process: each task runs when its result is asked for (nothing is
    pickled), in submission order through `as_completed`."""

    def __init__(self):
        self._futures: list[_InlineFuture] = []
        self._shut = False

    def submit(self, fn, /, *args, **kwargs):
        if self._shut:
            raise RuntimeError("cannot schedule new futures after shutdown")
        f = _InlineFuture(fn, args, kwargs)
        self._futures.append(f)
        return f

    def shutdown(self, wait=True, cancel_futures=False):
        """Cancel the tasks not yet run (`cancel_futures`), or run them (`wait`)."""
        self._shut = True
        futures, self._futures = self._futures, []
        for f in futures:
            if cancel_futures:
                f.cancel()
            elif wait:
                f._run()


def as_completed(futures: Iterable[cf.Future]):
    """The futures as they finish, like ``concurrent.futures.as_completed``; the inline
    executor's are run one after the other, in the order given, each when the previous one has
    been handed over (one cancelled meanwhile comes out cancelled, not run)."""
    fs = list(dict.fromkeys(futures))
    if not any(isinstance(f, _InlineFuture) for f in fs):
        yield from cf.as_completed(fs)
        return
    for f in fs:
        if isinstance(f, _InlineFuture):
            f._run()
        else:
            f.exception()  # waits for it (a mixed set: only in order)
        yield f


def open_executor(workers: int | None = None, scheduler: str | None = None, client=None):
    """(executor, close): a Dask cluster's executor, one inline worker, or local processes.

    workers : int, optional
        Local processes (default: all cores); 1 runs inline. Ignored with ``scheduler`` or
        ``client``.
    scheduler : str, optional
        dask.distributed scheduler address; a client is made for it, which ``close`` closes.
    client : dask.distributed.Client, optional
        The caller's own client: its executor is used, and ``close`` leaves the client open.
    """
    if client is not None:
        return client.get_executor(), lambda: None
    if scheduler is not None:
        try:
            from dask.distributed import Client
        except ImportError:
            raise ValueError("a scheduler address (--scheduler) needs dask.distributed: "
                             "pip install 'dask[distributed]'") from None
        client = Client(scheduler, set_as_default=False, timeout="30s")
        return client.get_executor(), client.close
    n = (os.cpu_count() or 1) if workers is None else int(workers)
    if n < 1:
        raise ValueError(f"workers = {workers!r}; need at least 1")
    if n == 1:
        ex = _Inline()
        return ex, lambda: ex.shutdown(wait=True, cancel_futures=True)
    ex = cf.ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                                initializer=_worker_init)
    return ex, lambda: ex.shutdown(wait=True, cancel_futures=True)


@contextlib.contextmanager
def executing(workers: int | None = None, scheduler: str | None = None, client=None):
    """``with executing(...) as executor:`` the executor of `open_executor`, closed at the end.

    While a local process pool runs in the main thread, SIGTERM raises `Terminated` (the
    default would end this process and leave the workers computing). An exception in the block
    (Ctrl-C, SIGTERM, a failure) ends the pool's workers and their children at once instead of
    waiting for the items they are computing; other executors are closed. `workers`,
    `scheduler` and `client` choose the engine as in `open_executor`."""
    executor, close = open_executor(workers, scheduler, client)
    pool = isinstance(executor, cf.ProcessPoolExecutor)
    old_term = None
    if pool and threading.current_thread() is threading.main_thread():
        old_term = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield executor
    except BaseException:
        if pool:
            _end_workers(executor)
        else:
            close()
        raise
    else:
        close()
    finally:
        if old_term is not None:
            signal.signal(signal.SIGTERM, old_term)


def map_ordered(fn: Callable, items: Sequence, *, workers: int | None = None,
                scheduler: str | None = None, client=None,
                progress: Callable[[int, int, object], None] | None = None) -> list:
    """[fn(item) for item in items], computed on the chosen engine (see `open_executor`).

    An exception raised by ``fn`` (or a worker that dies) is returned in its place, not raised,
    so one bad item does not stop the rest. ``progress(done, total, result)`` is called as each
    item finishes. `workers`, `scheduler` and `client` choose the engine as in `open_executor`,
    except that with none of them given, `workers` is min(len(items), all cores).
    """
    items = list(items)
    if not items:
        return []
    if workers is None and scheduler is None and client is None:
        workers = min(len(items), os.cpu_count() or 1)
    results: list = [None] * len(items)
    with executing(workers, scheduler, client) as executor:
        futures = {executor.submit(fn, item): i for i, item in enumerate(items)}
        for done, fut in enumerate(as_completed(futures), 1):
            i = futures[fut]
            try:
                results[i] = fut.result()
            except Exception as exc:  # the item failed or its worker died
                results[i] = exc
            if progress is not None:
                progress(done, len(items), results[i])
    return results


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
    """Whether `pid` runs (a zombie does not)."""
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
    """SIGTERM every worker process of `executor` and their children (a sweep's ``nolds-sc``
    analyses), SIGKILL what is left after `grace_s`; then shut the executor down without
    waiting. The default shutdown waits for the running items, which can take minutes."""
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


# ---------------------------------------------------------------- a command's own Ctrl-C
# Both command lines (nolds-sc, sc-sim) install these for one `main` call. With numba's cache
# cold, a SIGINT can land in llvmlite's ctypes callback while a kernel compiles; the callback
# swallows the KeyboardInterrupt ("Exception ignored on calling ctypes callback") and numba then
# fails with an unrelated error ("RuntimeError: no compiled object yet"). The hook remembers it,
# so that the command still ends as interrupted (exit 130), not with that error.

#: Whether SIGINT arrived during the current `main` call (set by `_on_sigint`).
_STATE = {"seen": False}


def check_interrupt() -> None:
    """Raise KeyboardInterrupt when a Ctrl-C was swallowed by a callback since `main` began
    (called before outputs are written and between stages)."""
    if _STATE["seen"]:
        raise KeyboardInterrupt


def _in_llvm(frame) -> bool:
    """Whether the interrupted Python code runs inside llvmlite (numba compiling a kernel: a
    callback from LLVM's C++ code), where an exception cannot unwind safely."""
    while frame is not None:
        if "llvmlite" in frame.f_code.co_filename:
            return True
        frame = frame.f_back
    return False


def _on_sigint(signum, frame):
    _STATE["seen"] = True
    if _in_llvm(frame):
        # raising here is swallowed by the ctypes callback or, in a fresh-clone CI run, crashed
        # the process (SIGSEGV, exit -11) while the first run compiled its kernels: remember
        # it; the command stops at its next check (`check_interrupt`) and writes nothing
        return
    raise KeyboardInterrupt


def watch_interrupts():
    """Install `_on_sigint` for SIGINT (Python's own behaviour, plus a record that it came), and
    an unraisable-exception hook for a KeyboardInterrupt that a callback swallowed ("Exception
    ignored on calling ctypes callback", while numba compiles): no traceback, and the interrupt
    is remembered instead of being lost. Returns what to restore: (previous SIGINT handler or
    None where it cannot be set, previous hook)."""
    import signal

    _STATE["seen"] = False
    hook = sys.unraisablehook

    def unraisable(info):
        if info.exc_type is not None and issubclass(info.exc_type, KeyboardInterrupt):
            # swallowed inside a callback (delivering it again there crashed LLVM in tests):
            # remember it; the command stops at its next check (`check_interrupt`) and writes
            # nothing
            _STATE["seen"] = True
            return
        hook(info)

    sys.unraisablehook = unraisable
    try:
        return signal.signal(signal.SIGINT, _on_sigint), hook
    except ValueError:  # not the main thread
        return None, hook


def restore_interrupts(previous) -> None:
    """Undo `watch_interrupts`: `previous` is what it returned, (SIGINT handler or None,
    unraisable hook). The hook is put back, and the handler when there is one (not outside the
    main thread, where it cannot be set)."""
    import signal

    handler, hook = previous
    sys.unraisablehook = hook
    if handler is not None:
        try:
            signal.signal(signal.SIGINT, handler)
        except ValueError:
            pass


def seen_interrupt() -> bool:
    """Whether SIGINT arrived since `watch_interrupts`."""
    return _STATE["seen"]


def from_interrupt(exc: BaseException) -> bool:
    """Whether `exc` was caused by a KeyboardInterrupt (numba's "CPUDispatcher(...) returned a
    result with an exception set")."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return True
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return False

"""The executor of a sweep: local processes, one inline worker, or a Dask cluster, and how its
workers are ended on Ctrl-C or SIGTERM. It lives in ``nolds_sc.executor``, shared with the
analysis side's batches; this module re-exports it under its old names.

open_executor(workers, scheduler, client) -> (executor, close)
executing(workers, scheduler, client)      the same as a context manager (ends the workers on
                                           an exception)
as_completed(futures)                      futures as they finish (inline ones run in turn)
Terminated        SIGTERM arrived while the workers ran (they have been ended)
_end_workers(ex)  SIGTERM, then SIGKILL, every worker process and its children

``nolds_sc.executor`` is standard library only (dask.distributed when a scheduler address is
given) and imports nothing else of ``nolds_sc``: it, ``nolds_sc.atomic`` (the file writer) and
``nolds_sc.renames`` (renamed names) are the only modules of ``nolds_sc`` that ``sim`` imports.
"""
from __future__ import annotations

from nolds_sc.executor import (Terminated, _alive, _children, _end_workers, _Inline,  # noqa: F401
                               _raise_terminated, _worker_init, as_completed, executing,
                               open_executor)

__all__ = ["open_executor", "executing", "as_completed", "Terminated"]

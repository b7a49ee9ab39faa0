"""Where batch work runs: local processes, inline, or a Dask cluster, behind one interface.

Index
-----
expand_paths(patterns)                    files from names and glob patterns, in order, without
                                          repeats
open_executor(workers, scheduler, client) (executor, close): concurrent.futures-style
map_ordered(fn, items, ...)               fn(item) for every item on the executor; results in
                                          input order

The executor itself (and `Terminated`, which SIGTERM raises while a pool runs) lives in
``nolds_sc.executor``, shared with ``sim.sweep``; it is re-exported here under its old names.
``scheduler`` is the address of a dask.distributed scheduler (``tcp://host:8786``), ``client``
a dask.distributed Client of the caller's own (used as it is, left open).

Signals: local worker processes ignore Ctrl-C; when the main process is interrupted (SIGINT,
or SIGTERM, which raises `Terminated` while a pool runs) it ends the workers at once instead
of waiting for the items they are computing.
"""
from __future__ import annotations

import glob
import os
from typing import Iterable

from .executor import (Terminated, _alive, _end_workers, _Inline,  # noqa: F401
                       _raise_terminated, _worker_init, map_ordered, open_executor)

__all__ = ["expand_paths", "open_executor", "map_ordered", "Terminated"]


def expand_paths(patterns: Iterable[str]) -> list[str]:
    """The file names of `patterns`: existing names as given; other names with ``* ? [``
    expanded by glob (sorted); a name given or matched twice is kept once, where it first came.

    Raises ValueError for a pattern that matches nothing (a plain missing name is kept, so the
    reader reports it as a missing file).
    """
    out: list[str] = []
    for pat in patterns:
        if os.path.exists(pat) or not glob.has_magic(pat):
            out.append(pat)
            continue
        hits = sorted(glob.glob(pat))
        if not hits:
            raise ValueError(f"no file matches {pat!r}")
        out.extend(hits)
    return list(dict.fromkeys(out))

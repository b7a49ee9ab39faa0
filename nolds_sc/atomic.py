"""Files written whole or not at all: the one writer of ``nolds_sc`` (its command line) and of
``sim`` (records, tables, figures).

atomic_write(path, write, ...)   `write(fh)` fills a temporary file beside `path`, which then
                                 replaces it
write_all({path: bytes}, ...)    several files: all staged first, then renamed into place
current_umask()                  the process umask

Every output is first written to a temporary file in its own directory (``prefix`` + random
name, created by ``tempfile.mkstemp``) and moved into place with ``os.replace``, so a reader
never sees a partial file; the file gets the mode any tool would give it (0666 less the umask,
not mkstemp's 0600). On any error, Ctrl-C included, the temporary files are removed and the
outputs are left as they were; an OSError names the output (``filename``), never the
temporary file.

Standard library only and importing nothing else of ``nolds_sc``: ``sim`` imports it.
"""
from __future__ import annotations

import os
import tempfile
from typing import Callable, Mapping

__all__ = ["atomic_write", "write_all", "current_umask"]


def current_umask() -> int:
    """The process umask (read without changing it for longer than the call)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _named(exc: OSError, path: str) -> OSError:
    """`exc` with the output's name instead of the temporary file's (errno and strerror kept)."""
    return OSError(exc.errno, exc.strerror or str(exc), path)


def _remove(tmp: str) -> None:
    try:
        os.unlink(tmp)
    except OSError:
        pass


def _stage(path: str, write: Callable, *, binary: bool, suffix: str, prefix: str,
           mask: int) -> str:
    """A temporary file beside `path`, filled by `write(fh)`, with the umask's mode; its name.
    Nothing is left behind if this raises."""
    directory = os.path.dirname(os.path.abspath(path))
    try:
        fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=suffix, dir=directory)
    except OSError as exc:
        raise _named(exc, path) from None
    try:
        os.chmod(tmp, 0o666 & ~mask)
        with (os.fdopen(fd, "wb") if binary else
              os.fdopen(fd, "w", encoding="utf-8", newline="\n")) as fh:
            write(fh)
    except BaseException as exc:
        _remove(tmp)
        if isinstance(exc, OSError):
            raise _named(exc, path) from None
        raise
    return tmp


def atomic_write(path, write: Callable, *, suffix: str = "", binary: bool = False,
                 prefix: str = ".tmp_") -> None:
    """Write `path` whole or not at all: `write(fh)` fills a temporary file beside it (text,
    UTF-8 with ``\\n`` line ends, or bytes with `binary`), which then replaces `path`. The
    temporary file's name is `prefix` (default ``".tmp_"``), a random part and `suffix`
    (default none)."""
    path = os.fspath(path)
    tmp = _stage(path, write, binary=binary, suffix=suffix, prefix=prefix, mask=current_umask())
    try:
        os.replace(tmp, path)
    except BaseException as exc:
        _remove(tmp)
        if isinstance(exc, OSError):
            raise _named(exc, path) from None
        raise


def write_all(outputs: Mapping, *, prefix: str = ".tmp_") -> None:
    """Write every ``{path: bytes}`` of `outputs` whole: all are staged beside their paths
    first, then renamed into place, so a failure while writing leaves none of them changed (one
    in the renaming leaves those before it written). `prefix` (default ``".tmp_"``) begins the
    temporary files' names."""
    mask = current_umask()
    staged: list[tuple[str, str]] = []
    try:
        for path, content in outputs.items():
            path = os.fspath(path)
            staged.append((_stage(path, lambda fh, c=content: fh.write(c), binary=True,
                                  suffix="", prefix=prefix, mask=mask), path))
        while staged:
            tmp, path = staged[0]
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise _named(exc, path) from None
            staged.pop(0)
    finally:
        for tmp, _ in staged:
            _remove(tmp)

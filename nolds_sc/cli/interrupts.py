"""Ctrl-C and SIGTERM in the command line: one exit path, whatever the interrupt hit.

watch_interrupts    install the SIGINT handler and the unraisable hook for one `main` call
restore_interrupts  put the previous ones back
check_interrupt     raise KeyboardInterrupt if a swallowed Ctrl-C is pending (before writing)
seen_interrupt      whether SIGINT arrived during this call
from_interrupt      whether an exception was caused by a KeyboardInterrupt
interrupted         print "interrupted" / "terminated" and return 130 / 143
"""
from __future__ import annotations

import sys

#: Whether SIGINT arrived during the current `main` call (set by `_on_sigint`).
_STATE = {"seen": False}


def check_interrupt() -> None:
    """Raise KeyboardInterrupt when a Ctrl-C was swallowed by a callback since `main` began
    (called before outputs are written and between stages)."""
    if _STATE["seen"]:
        raise KeyboardInterrupt


def _on_sigint(signum, frame):
    _STATE["seen"] = True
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


def interrupted(exc) -> int:
    from ..engine import Terminated

    term = isinstance(exc, Terminated)
    print(f"nolds-sc: {'terminated' if term else 'interrupted'}; nothing was written",
          file=sys.stderr)
    return 143 if term else 130

"""Ctrl-C and SIGTERM in the command line: one exit path, whatever the interrupt hit.

All but `interrupted` are nolds_sc.executor's (shared with sc-sim), re-exported here.

watch_interrupts    install the SIGINT handler and the unraisable hook for one `main` call
restore_interrupts  put the previous ones back
check_interrupt     raise KeyboardInterrupt if a swallowed Ctrl-C is pending (before writing)
seen_interrupt      whether SIGINT arrived during this call
from_interrupt      whether an exception was caused by a KeyboardInterrupt
interrupted         print "interrupted" / "terminated" and return 130 / 143
"""
from __future__ import annotations

import sys

# the process-wide part lives in nolds_sc.executor, which sc-sim shares (one copy)
from ..executor import (check_interrupt, from_interrupt, restore_interrupts,  # noqa: F401
                        seen_interrupt, watch_interrupts)


def interrupted(exc) -> int:
    from ..executor import Terminated

    term = isinstance(exc, Terminated)
    print(f"nolds-sc: {'terminated' if term else 'interrupted'}; nothing was written",
          file=sys.stderr)
    return 143 if term else 130

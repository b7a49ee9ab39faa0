"""`nolds-sc warmup`: compile every numerical kernel now, so that no later command waits."""
from __future__ import annotations

import sys
import time


def register(sub) -> None:
    p = sub.add_parser(
        "warmup", help="compile all numerical kernels now (first run after installing)",
        description="Run every analysis once on small built-in records so that numba compiles "
                    "and caches all kernels; later commands load them from the cache. Useful "
                    "right after installing (the first command would otherwise compile what it "
                    "needs, silently apart from one line). Prints each step's time.")
    p.set_defaults(func=_cmd_warmup)


def _cmd_warmup(args) -> int:
    from ..warmup import KERNEL_MODULES as modules
    from ..warmup import cold_kernels, warmup

    before = len(cold_kernels(modules))
    t0 = time.perf_counter()

    def progress(step):
        print(f"  {step} ...", file=sys.stderr, flush=True)

    print(f"nolds-sc: warming up ({before} kernels not in the cache)", file=sys.stderr, flush=True)
    steps = warmup(progress)
    for name, secs in steps:
        print(f"{name:48s} {secs:7.2f} s")
    after = cold_kernels(modules)
    print(f"{'total':48s} {time.perf_counter() - t0:7.2f} s; kernels not in the cache: "
          f"{before} before, {len(after)} after")
    return 0

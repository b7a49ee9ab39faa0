"""Benchmark of nolds_sc.recurrence and nolds_sc.noise_reduction (run by hand, from the repository root).

    python benchmarks/bench_rqa_denoise.py [--n 100000]

RQA of n samples of Lorenz x (dim 3, tau 10, theiler 10) at RR = 1 %; GHKSS and lazy on n
samples of Hénon x with 3 % noise. Each measurement runs in a fresh process (cold: numba's cache
as found; the first run compiles) and then again in the same process (warm); peak memory is
the process's maximum resident set (resource.getrusage).
"""
from __future__ import annotations

import argparse
import subprocess
import sys

CHILD = r"""
import json, resource, sys, time
import numpy as np
from nolds_sc import datasets
n, what = int(sys.argv[1]), sys.argv[2]
if what == "rqa":
    from nolds_sc.recurrence import rqa
    x = datasets.lorenz(n, random_state=1)[:, 0]
    run = lambda: rqa(x, rate=0.01, dim=3, tau=10, theiler=10)
else:
    from nolds_sc.noise_reduction import denoise
    c = datasets.henon(n, random_state=1)[:, 0]
    y = c + 0.03 * c.std() * np.random.default_rng(0).normal(size=n)
    run = lambda: denoise(y, method=what)
t = time.perf_counter(); c0 = time.process_time(); r = run()
cold, cold_cpu = time.perf_counter() - t, time.process_time() - c0
t = time.perf_counter(); c0 = time.process_time(); r = run()
warm, warm_cpu = time.perf_counter() - t, time.process_time() - c0
extra = {"RR": r.RR, "DET": r.DET} if what == "rqa" else {"error_over_noise": float(np.std(r.cleaned - c) / (0.03 * c.std()))}
print(json.dumps({"what": what, "n": n, "cold_s": cold, "warm_s": warm, "cold_cpu_s": cold_cpu,
                  "warm_cpu_s": warm_cpu,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, **extra}))
"""


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=100_000)
    ap.add_argument("--what", nargs="+", default=["rqa", "ghkss", "lazy"])
    args = ap.parse_args()
    with open("/proc/loadavg") as fh:
        print("load average at start:", fh.read().split()[:3], file=sys.stderr)
    for what in args.what:
        out = subprocess.run([sys.executable, "-c", CHILD, str(args.n), what], check=True,
                             capture_output=True, text=True).stdout
        print(out.strip())


if __name__ == "__main__":
    main()

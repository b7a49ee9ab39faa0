"""Benchmark correlation_dimension: speed and peak memory (issue #16 targets), accuracy.

Run by hand (not part of the tests):

    python benchmarks/bench_corrdim.py speed       # Lorenz x, dims 1-8: N = 1e5 cold and warm
    python benchmarks/bench_corrdim.py big         # N = 1e6 once (about a minute)
    python benchmarks/bench_corrdim.py accuracy    # Hénon 2e4 (seeds 1-5), Lorenz 1e5 (seeds 1-4)
    python benchmarks/bench_corrdim.py noise       # white noise 1e4: not determined, time
    python benchmarks/bench_corrdim.py all

Targets (issue #16): correlation dimension of 1e5 Lorenz samples, dims 1-8, <= 5 s warm and
< 500 MB; 1e6 in <= 60 s. Every measurement runs in its own subprocess, so its peak RSS
(ru_maxrss) is its own; "cold" uses an empty NUMBA_CACHE_DIR (compilation included), "warm"
the filled cache (a fresh process that loads the kernels). Data: nolds_sc.datasets.lorenz(N,
dt=0.01, random_state=seed)[:, 0], default parameters (tau, theiler and radii automatic).
Published values: Hénon 1.21 +- 0.01, Lorenz 2.05 +- 0.01 (Grassberger & Procaccia 1983).
"""
from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def _peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def worker(system, n, seed, repeats, dims_max):
    import warnings

    import numpy as np

    from nolds_sc import datasets

    if system == "noise":
        x = np.random.default_rng(seed).normal(size=n)
    else:
        data = getattr(datasets, system)(n, random_state=seed)
        x = data[:, 0]
    base = _peak_mb()
    t0 = time.perf_counter()
    from nolds_sc.corrdim import correlation_dimension

    t_import = time.perf_counter() - t0
    times, cpu = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        c0 = time.process_time()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = correlation_dimension(x, dims=range(1, dims_max + 1))
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return dict(times_s=times, cpu_s=cpu, import_s=t_import, load=os.getloadavg()[0], peak_mb=_peak_mb(), base_mb=base,
                dimension=res.dimension, ci95=res.ci95, takens=res.takens_dimension,
                takens_ci95=res.takens_ci95, saturation_dim=res.saturation_dim,
                reason=res.reason, n_references=res.n_references, tau=res.params["tau"],
                theiler=res.params["theiler"], slopes=[float(v) for v in res.slopes])


def _spawn(*args, env=None):
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", *map(str, args)]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=ROOT)
    if out.returncode != 0:
        raise RuntimeError(out.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


def bench_speed():
    n = 100_000
    print(f"## Lorenz x, N = {n:,}, dims 1-8 (targets: <= 5 s warm, < 500 MB)")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold = _spawn("lorenz", n, 1, 1, 8, env=env)
        warm = _spawn("lorenz", n, 1, 3, 8, env=env)
    print("| run | wall s | CPU s | peak RSS MB (data alone) | estimate | n_references | load avg |")
    print("|---|---|---|---|---|---|---|")
    print(f"| cold (empty numba cache) | {cold['times_s'][0]:.2f} | {cold['cpu_s'][0]:.2f} | "
          f"{cold['peak_mb']:.0f} ({cold['base_mb']:.0f}) | {cold['dimension']:.4f} | "
          f"{cold['n_references']} | {cold['load']:.1f} |")
    print(f"| warm, min of 3 (median {sorted(warm['times_s'])[1]:.2f}) | {min(warm['times_s']):.2f} | "
          f"{min(warm['cpu_s']):.2f} | {warm['peak_mb']:.0f} ({warm['base_mb']:.0f}) | "
          f"{warm['dimension']:.4f} | {warm['n_references']} | {warm['load']:.1f} |")


def bench_big():
    n = 1_000_000
    _spawn("lorenz", 20_000, 1, 1, 8)  # fill the cache
    r = _spawn("lorenz", n, 1, 1, 8)
    print(f"## Lorenz x, N = {n:,}, dims 1-8 (target <= 60 s): {r['times_s'][0]:.1f} s wall, "
          f"{r['cpu_s'][0]:.1f} s CPU (load average {r['load']:.1f}), peak RSS "
          f"{r['peak_mb']:.0f} MB (data alone {r['base_mb']:.0f}); D = {r['dimension']:.4f} "
          f"[{r['ci95'][0]:.4f}, {r['ci95'][1]:.4f}], Takens {r['takens']:.4f}, n_references {r['n_references']}")


def bench_accuracy():
    print("## accuracy (GP 1983: Hénon 1.21 +- 0.01, Lorenz 2.05 +- 0.01)")
    print("| system | N | seed | GP [95 %] | Takens-Theiler [95 %] | saturates at m | truth in GP ci | time s |")
    print("|---|---|---|---|---|---|---|---|")
    for system, n, seeds, dims, truth in (("henon", 20_000, range(1, 6), 6, 1.21),
                                          ("lorenz", 100_000, range(1, 5), 8, 2.05)):
        est = []
        for seed in seeds:
            r = _spawn(system, n, seed, 1, dims)
            lo, hi = r["ci95"]
            est.append(r["dimension"])
            print(f"| {system} | {n:,} | {seed} | {r['dimension']:.4f} [{lo:.4f}, {hi:.4f}] | "
                  f"{r['takens']:.4f} [{r['takens_ci95'][0]:.4f}, {r['takens_ci95'][1]:.4f}] | "
                  f"{r['saturation_dim']} | {lo <= truth <= hi} | {r['times_s'][0]:.1f} |")
        print(f"| {system} | mean | | {sum(est) / len(est):.4f} | | | | |")


def bench_noise():
    for n in (10_000,):
        r = _spawn("noise", n, 1, 1, 8)
        print(f"## white noise N = {n:,}: dimension {r['dimension']}, reason: {r['reason']}; "
              f"slopes {', '.join(f'{v:.2f}' for v in r['slopes'])}; {r['times_s'][0]:.1f} s, "
              f"n_references {r['n_references']}")


def main(argv):
    if argv and argv[0] == "--worker":
        system, n, seed, repeats, dims = argv[1], *map(int, argv[2:6])
        print(json.dumps(worker(system, n, seed, repeats, dims)))
        return 0
    what = argv[0] if argv else "speed"
    table = {"speed": bench_speed, "big": bench_big, "accuracy": bench_accuracy,
             "noise": bench_noise}
    for name in (table if what == "all" else [what]):
        table[name]()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

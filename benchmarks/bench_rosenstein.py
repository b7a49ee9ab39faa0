"""Benchmark lyap_rosenstein: agreement with nolds lyap_r, speed and peak memory, accuracy.

Run by hand (not part of the tests); results go into docs/performance.md:

    pip install nolds==0.6.3 --no-deps      # only for the comparison; sklearn not needed
    python benchmarks/bench_rosenstein.py all          # everything (about 5 minutes)
    python benchmarks/bench_rosenstein.py nolds        # agreement + speed/memory vs nolds, N = 1e4
    python benchmarks/bench_rosenstein.py speed        # N = 1e4, 1e5, 1e6: cold and warm numba cache
    python benchmarks/bench_rosenstein.py accuracy     # automatic fit range on the reference systems

Every measurement runs in its own subprocess so that its peak RSS (ru_maxrss) is its own.
nolds 0.6.3 does not import on Python 3.11 (its datasets module calls importlib.resources.files
on a module), so its measures.py is loaded as a standalone module instead of `import nolds`.
Lorenz data: nolds_sc.datasets.lorenz(N, dt=0.01, random_state=1)[:, 0]; parameters dim 5,
tau 10, theiler 100, 500 steps (nolds: emb_dim=5, lag=10, min_tsep=100, trajectory_len=501).
"""
from __future__ import annotations

import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PARAMS = dict(dim=5, tau=10, theiler=100, max_steps=500)


def _lorenz(n):
    from nolds_sc import datasets

    return datasets.lorenz(n, dt=0.01, random_state=1)[:, 0]


def _nolds_measures():
    import importlib.util

    spec = importlib.util.find_spec("nolds")
    if spec is None:
        raise SystemExit("nolds is not installed: pip install nolds==0.6.3 --no-deps")
    path = os.path.join(os.path.dirname(spec.origin), "measures.py")
    mspec = importlib.util.spec_from_file_location("nolds_measures", path)
    mod = importlib.util.module_from_spec(mspec)
    mspec.loader.exec_module(mod)
    return mod


def _peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


# ------------------------------------------------------------------ workers (one per process)
def worker_nolds(n, repeats=1):
    import numpy as np

    x = _lorenz(n)
    base = _peak_mb()
    m = _nolds_measures()
    times = []
    for _ in range(int(repeats)):
        t0 = time.perf_counter()
        le, (ks, curve, poly) = m.lyap_r(x, emb_dim=PARAMS["dim"], lag=PARAMS["tau"],
                                         min_tsep=PARAMS["theiler"],
                                         trajectory_len=PARAMS["max_steps"] + 1, tau=0.01,
                                         fit="poly", debug_data=True)
        times.append(time.perf_counter() - t0)
    return dict(times_s=times, peak_mb=_peak_mb(), base_mb=base, whole_curve_fit=float(le),
                curve=np.asarray(curve).tolist(), ks=np.asarray(ks).tolist())


def worker_ours(n, repeats=1):
    import numpy as np

    x = _lorenz(n)
    base = _peak_mb()
    from nolds_sc import lyap_rosenstein

    times = []
    t_fast = []
    for _ in range(int(repeats)):
        t0 = time.perf_counter()
        res = lyap_rosenstein(x, dt=0.01, **PARAMS)
        times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        lyap_rosenstein(x, dt=0.01, check_halves=False, n_boot=0, **PARAMS)
        t_fast.append(time.perf_counter() - t0)
    # nolds' definition for the curve comparison: mean of ln d, neighbours followed from the
    # nearest sample (the default follows them from their closest approach on flows)
    same = lyap_rosenstein(x, dt=0.01, aggregate="mean", subsample=False, check_halves=False,
                           n_boot=0, **PARAMS)
    return dict(times_s=times, time_curve_only_s=t_fast, peak_mb=_peak_mb(), base_mb=base,
                exponent=res.exponent, fit=same.fit.fit_range, ci95=res.ci95,
                curve=np.asarray(same.curve.log_divergence).tolist())


def worker_accuracy(system, n, seed, dim, tau, dt):
    from nolds_sc import datasets, lyap_rosenstein

    gen = getattr(datasets, system)
    data = gen(n, random_state=seed)
    x = data if data.ndim == 1 else data[:, 0]
    t0 = time.perf_counter()
    res = lyap_rosenstein(x, dim=dim, tau=tau, dt=dt)
    return dict(exponent=res.exponent, ci95=res.ci95, fit=res.fit.fit_range, time_s=time.perf_counter() - t0,
                divergence=res.divergence, theiler=res.params["theiler"],
                max_steps=res.params["max_steps"])


def _spawn(kind, *args, env=None):
    cmd = [sys.executable, os.path.abspath(__file__), "--worker", kind, *map(str, args)]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=ROOT)
    if out.returncode != 0:
        raise RuntimeError(out.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


# ------------------------------------------------------------------ reports
def bench_nolds():
    import numpy as np

    from nolds_sc.fit import linear_fit

    n = 10_000
    # a first process fills numba's cache if it is cold (compiling would count LLVM's own
    # memory in the peak and its time in the first run); the measured process loads the
    # kernels from the cache, as every run after the first does
    _spawn("ours", n, 1)
    # the same number of timed runs for both, best and median reported
    ours = _spawn("ours", n, 3)
    theirs = _spawn("nolds", n, 3)
    a, b = ours["fit"]
    y_ours = np.array(ours["curve"])
    y_nolds = np.array(theirs["curve"])
    k = np.arange(a, b + 1)
    s_ours = linear_fit(k, y_ours[a : b + 1])[0] / 0.01
    s_nolds = linear_fit(k, y_nolds[a : b + 1])[0] / 0.01
    print(f"## nolds lyap_r vs nolds_sc.lyap_rosenstein, Lorenz x N={n:,}, {PARAMS}")
    print(f"- max |curve difference|: {np.nanmax(np.abs(y_ours - y_nolds)):.3g} nats")
    print(f"- slope over the same fit range k={a}..{b}: nolds {s_nolds:.5f}, ours {s_ours:.5f} "
          f"(relative difference {abs(s_ours / s_nolds - 1):.2e}); ours reported {ours['exponent']:.5f} "
          "by default (closest approach, automatic fit range)")
    print(f"- nolds' own fit over the whole curve (its default use): {theirs['whole_curve_fit']:.4f}")
    for label, pick in (("best of 3", min), ("median of 3", lambda v: float(np.median(v)))):
        t_n, t_o, t_f = pick(theirs["times_s"]), pick(ours["times_s"]), pick(ours["time_curve_only_s"])
        print(f"- time, {label}: nolds {t_n:.2f} s, ours {t_o:.3f} s with interval and halves "
              f"({t_n / t_o:.0f}x), {t_f:.3f} s curve + fit only ({t_n / t_f:.0f}x)")
    d_n = theirs["peak_mb"] - theirs["base_mb"]
    d_o = ours["peak_mb"] - ours["base_mb"]
    print(f"- peak RSS: nolds {theirs['peak_mb']:.0f} MB (+{d_n:.0f} MB over the data), ours "
          f"{ours['peak_mb']:.0f} MB (+{d_o:.1f} MB); ratio of increments {d_n / max(d_o, 0.1):.0f}x")


def bench_speed():
    print(f"## speed and memory, Lorenz x, {PARAMS}")
    print("| N | cold (compile + run) s | warm run s (min of 3) | curve only s | peak RSS MB |")
    print("|---|---|---|---|---|")
    for n in (10_000, 100_000, 1_000_000):
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            cold = _spawn("ours", n, 1, env=env)
            warm = _spawn("ours", n, 3, env=env)
        print(f"| {n:,} | {cold['times_s'][0]:.2f} | {min(warm['times_s']):.2f} | "
              f"{min(warm['time_curve_only_s']):.2f} | {warm['peak_mb']:.0f} |")


def bench_accuracy():
    cases = [
        ("henon", 10_000, 2, 1, 1.0, 0.41922),
        ("logistic", 10_000, 1, 1, 1.0, math.log(2)),
        ("lorenz", 10_000, 5, 10, 0.01, 0.9056),
        ("lorenz", 100_000, 5, 10, 0.01, 0.9056),
        ("rossler", 100_000, 4, 15, 0.1, 0.0714),
    ]
    print("## accuracy with the automatic fit range (seeds 1-5)")
    print("| system | N | dim, tau | mean error | errors by seed | truth in ci95 | mean time s |")
    print("|---|---|---|---|---|---|---|")
    for system, n, dim, tau, dt, truth in cases:
        errs, cover, times = [], 0, []
        for seed in range(1, 6):
            r = _spawn("accuracy", system, n, seed, dim, tau, dt)
            errs.append(100 * (r["exponent"] / truth - 1))
            cover += r["ci95"][0] <= truth <= r["ci95"][1]
            times.append(r["time_s"])
        print(f"| {system} | {n:,} | {dim}, {tau} | {sum(errs) / len(errs):+.1f} % | "
              f"{', '.join(f'{e:+.1f}' for e in errs)} | {cover}/5 | {sum(times) / len(times):.2f} |")


def main(argv):
    if argv and argv[0] == "--worker":
        kind, args = argv[1], argv[2:]
        if kind == "nolds":
            out = worker_nolds(int(args[0]), int(args[1]) if len(args) > 1 else 1)
        elif kind == "ours":
            out = worker_ours(int(args[0]), int(args[1]))
        else:
            out = worker_accuracy(args[0], int(args[1]), int(args[2]), int(args[3]), int(args[4]),
                                  float(args[5]))
        print(json.dumps(out))
        return 0
    what = argv[0] if argv else "all"
    if what in ("nolds", "all"):
        bench_nolds()
    if what in ("speed", "all"):
        bench_speed()
    if what in ("accuracy", "all"):
        bench_accuracy()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

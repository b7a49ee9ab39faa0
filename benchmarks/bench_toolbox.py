"""Benchmark the 0-1 test, the entropies and the fluctuation analyses (issue #16 items 2-4).

Run by hand (not part of the tests):

    pip install nolds --no-deps                  # only for the side-by-side timing
    python benchmarks/bench_toolbox.py all       # everything below (about 10 minutes)
    python benchmarks/bench_toolbox.py chaos01   # 0-1 test, N = 1e5, 100 frequencies (target <= 2 s)
    python benchmarks/bench_toolbox.py sampen    # ours and nolds at N = 1e4; ours at 1e5, 1e6 (<= 10 s)
    python benchmarks/bench_toolbox.py entropies # approximate and permutation entropy at 1e6
    python benchmarks/bench_toolbox.py fluct     # hurst_rs and dfa at N = 1e6
    python benchmarks/bench_toolbox.py coverage  # 95 % interval coverage on 30 seeded fGn per H
    python benchmarks/bench_toolbox.py fitmin    # local slopes against n (the FIT_MIN table)
    python benchmarks/bench_toolbox.py rsbias    # mean bias of corrected R/S on exact fGn per
                                                 # (H, N): the table of nolds_sc/rs_bias.py
    python benchmarks/bench_toolbox.py rscoverage  # R/S interval coverage with and without it

Wall and CPU seconds are both reported (CPU = all threads of the process: on a loaded machine,
CPU seconds / cores approximates the wall time on an idle one). Every timing runs in its own
subprocess, so that its peak RSS (ru_maxrss) is its own: "cold" is
the first call in a fresh process (numba functions loaded from the on-disk cache, or compiled if
the cache is empty), "warm" the best of the next calls. Data: logistic map r = 3.97
(nolds_sc.datasets.logistic, seed 1) for the 0-1 test; Gaussian white noise (seed 1) and the
logistic map for sample entropy (white noise is the worst case of the tree counts); exact fGn
H = 0.7 (nolds_sc.datasets.fgn, seed 1) for R/S and DFA.
"""
from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def _peak_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _cpu():
    """CPU seconds of this process, all threads (user + system): on a machine shared with other
    jobs this, divided by the cores the kernels can use, is what the wall time would be alone."""
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def _nolds_measures():
    import importlib.util

    spec = importlib.util.find_spec("nolds")
    if spec is None:
        return None
    path = os.path.join(os.path.dirname(spec.origin), "measures.py")
    mspec = importlib.util.spec_from_file_location("nolds_measures", path)
    mod = importlib.util.module_from_spec(mspec)
    mspec.loader.exec_module(mod)
    return mod


def _data(kind, n):
    import numpy as np

    from nolds_sc import datasets

    if kind == "noise":
        return np.random.default_rng(1).normal(size=n)
    if kind == "logistic":
        return datasets.logistic(n, r=3.97, random_state=1)
    if kind == "fgn":
        return datasets.fgn(n, hurst=0.7, random_state=1)
    raise ValueError(kind)


def _call(what, x):
    if what == "chaos01":
        from nolds_sc.zero_one import chaos01

        r = chaos01(x, n_freq=100)
        return {"K": r.K}
    if what == "sampen":
        from nolds_sc.entropy import sample_entropy

        r = sample_entropy(x, definition="nolds")
        return {"value": r.value, "A": r.counts["A"], "B": r.counts["B"]}
    if what == "apen":
        from nolds_sc.entropy import approximate_entropy

        return {"value": approximate_entropy(x).value}
    if what == "permen":
        from nolds_sc.entropy import permutation_entropy

        return {"value": permutation_entropy(x, dim=5, normalize=True).value}
    if what == "hurst":
        from nolds_sc.fluctuation import hurst_rs

        r = hurst_rs(x)
        return {"hurst": r.hurst, "ci95": r.ci95}
    if what == "dfa":
        from nolds_sc.fluctuation import dfa

        r = dfa(x)
        return {"alpha": r.alpha, "ci95": r.ci95}
    if what == "nolds_sampen":
        return {"value": float(_nolds_measures().sampen(x))}
    raise ValueError(what)


def worker(what, kind, n, repeats):
    import warnings

    warnings.simplefilter("ignore")
    x = _data(kind, n)
    before = _peak_mb()  # the data (and its generator's temporaries) alone
    t = time.perf_counter()
    c = _cpu()
    out = _call(what, x)
    cold = time.perf_counter() - t
    cold_cpu = _cpu() - c
    warm = []
    warm_cpu = []
    for _ in range(repeats):
        t = time.perf_counter()
        c = _cpu()
        _call(what, x)
        warm.append(time.perf_counter() - t)
        warm_cpu.append(_cpu() - c)
    out.update(what=what, kind=kind, n=n, cold_s=cold, warm_s=min(warm) if warm else None,
               cold_cpu_s=cold_cpu, warm_cpu_s=min(warm_cpu) if warm_cpu else None,
               peak_mb=_peak_mb(), peak_before_call_mb=before)
    print(json.dumps(out))


def run(what, kind, n, repeats=2):
    env = dict(os.environ, PYTHONPATH=ROOT)
    res = subprocess.run([sys.executable, __file__, "_worker", what, kind, str(n), str(repeats)],
                         capture_output=True, text=True, env=env, cwd=ROOT)
    if res.returncode:
        raise SystemExit(res.stderr)
    d = json.loads(res.stdout.strip().splitlines()[-1])
    print(json.dumps(d), flush=True)
    return d


def bench_chaos01():
    run("chaos01", "logistic", 10**4, 1)  # fills the numba cache
    run("chaos01", "logistic", 10**5, 2)


def bench_sampen():
    run("sampen", "noise", 10**3, 0)  # fills the numba cache
    ours = run("sampen", "noise", 10**4, 3)
    if _nolds_measures() is not None:
        ref = run("nolds_sampen", "noise", 10**4, 0)
        print(json.dumps({"nolds_over_ours_warm": ref["cold_s"] / ours["warm_s"],
                          "difference": abs(ref["value"] - ours["value"])}))
    for n in (10**5, 10**6):
        run("sampen", "noise", n, 0)
        run("sampen", "logistic", n, 0)


def bench_entropies():
    run("apen", "noise", 10**3, 0)
    run("permen", "noise", 10**3, 0)
    run("apen", "noise", 10**5, 0)
    run("permen", "noise", 10**6, 1)


def bench_fluct():
    run("hurst", "fgn", 10**4, 0)
    run("dfa", "fgn", 10**4, 0)
    run("hurst", "fgn", 10**6, 1)
    run("dfa", "fgn", 10**6, 1)


def bench_coverage(n=2**14, seeds=30):
    import warnings

    import numpy as np

    from nolds_sc.datasets import fgn
    from nolds_sc.fluctuation import dfa, hurst_rs

    warnings.simplefilter("ignore")
    for h in (0.3, 0.5, 0.8):
        rows = {"rs": [], "dfa1": [], "dfa2": []}
        for s in range(seeds):
            x = fgn(n, hurst=h, random_state=1000 + s)
            for key, r in (("rs", hurst_rs(x)), ("dfa1", dfa(x)), ("dfa2", dfa(x, order=2))):
                est = r.hurst if key == "rs" else r.alpha
                rows[key].append((est, r.ci95[0] <= h <= r.ci95[1], r.ci95[1] - r.ci95[0]))
        for key, v in rows.items():
            v = np.array(v, float)
            print(json.dumps({"H": h, "estimator": key, "N": n, "seeds": seeds,
                              "mean": round(v[:, 0].mean(), 4), "sd": round(v[:, 0].std(), 4),
                              "max_abs_error": round(np.abs(v[:, 0] - h).max(), 4),
                              "coverage": round(v[:, 1].mean(), 3),
                              "mean_width": round(v[:, 2].mean(), 4)}), flush=True)


def bench_fitmin(n=2**16, seeds=8):
    import warnings

    import numpy as np

    from nolds_sc.datasets import fgn
    from nolds_sc.fluctuation import dfa, hurst_rs, scale_grid

    warnings.simplefilter("ignore")
    sc = scale_grid(4, n // 8, per_octave=2)
    for h in (0.3, 0.5, 0.8):
        acc = {"rs": [], "dfa1": [], "dfa2": []}
        for s in range(seeds):
            x = fgn(n, hurst=h, random_state=s)
            for key, r in (("rs", hurst_rs(x, scales=sc[sc >= 8])), ("dfa1", dfa(x, scales=sc)),
                           ("dfa2", dfa(x, order=2, scales=sc[sc >= 5]))):
                y = np.asarray(r.log_fluctuation)
                lx = np.asarray(r.log_scales)
                acc[key].append((np.asarray(r.scales)[1:],
                                 np.diff(y) / np.diff(lx) + (0.5 if key == "rs" else 0.0)))
        for key, v in acc.items():
            m = np.mean([s for _, s in v], axis=0)
            print(json.dumps({"H": h, "estimator": key,
                              "local_slope": {int(k): round(float(s), 3) for k, s in zip(v[0][0], m)}}))


#: the grid of the R/S bias table (nolds_sc.rs_bias): Hurst exponents, record lengths, seeds
RS_BIAS_H = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
RS_BIAS_N = (2560, 2**12, 2**13, 2**14, 2**15, 2**16, 2**17, 2**18, 2**19, 2**20)
RS_BIAS_SEEDS = range(50_000, 50_024)  # disjoint from every test's and `coverage`'s seeds


def bench_rsbias():
    """Mean of hurst_rs (corrected, default scales and fit range) on exact fGn over 24 seeds at
    each (H, N) of the grid: the table of nolds_sc/rs_bias.py (printed as Python)."""
    import warnings

    import numpy as np

    from nolds_sc.datasets import fgn
    from nolds_sc.fluctuation import hurst_rs

    warnings.simplefilter("ignore")
    t0 = time.perf_counter()
    rows = {}
    for h in RS_BIAS_H:
        means, ses = [], []
        for n in RS_BIAS_N:
            est = np.array([hurst_rs(fgn(n, hurst=h, random_state=s)).hurst
                            for s in RS_BIAS_SEEDS])
            means.append(round(float(est.mean()) - h, 4))
            ses.append(round(float(est.std(ddof=1) / np.sqrt(est.size)), 4))
        rows[h] = (means, ses)
        print(f"# H = {h}: bias {means}, standard error {ses}", flush=True)
    print(f"# {time.perf_counter() - t0:.0f} s")
    print("BIAS = {")
    for h, (means, _) in rows.items():
        print(f"    {h}: ({', '.join(f'{m:+.4f}' for m in means)}),")
    print("}")


def bench_rscoverage(seeds=30):
    """Mean estimate and coverage of hurst_rs's 95 % interval in each of its fgn_bias modes
    ("none": the fit alone; "widen": the interval widened by the fGn bias of nolds_sc.rs_bias;
    "subtract", the default: estimate and interval moved by it) on exact fGn, seeds 1000-1029
    (not the table's 50000-50023), per (N, H)."""
    import warnings

    import numpy as np

    from nolds_sc.datasets import fgn
    from nolds_sc.fluctuation import FGN_BIAS_MODES, hurst_rs

    warnings.simplefilter("ignore")
    for n in (2**12, 2**14, 2**16):
        for h in (0.2, 0.3, 0.5, 0.65, 0.8, 0.9):
            xs = [fgn(n, hurst=h, random_state=1000 + s) for s in range(seeds)]
            row = {"N": n, "H": h}
            for mode in FGN_BIAS_MODES:
                rs = [hurst_rs(x, fgn_bias=mode) for x in xs]
                est = np.array([r.hurst for r in rs])
                row[mode] = {"mean": round(float(est.mean()), 3),
                             "within_0.05": round(float(np.mean(abs(est - h) <= 0.05)), 2),
                             "coverage": round(float(np.mean([r.ci95[0] <= h <= r.ci95[1] for r in rs])), 2),
                             "width": round(float(np.mean([r.ci95[1] - r.ci95[0] for r in rs])), 3)}
            print(json.dumps(row), flush=True)


def main(argv):
    if argv and argv[0] == "_worker":
        worker(argv[1], argv[2], int(argv[3]), int(argv[4]))
        return
    what = argv[0] if argv else "all"
    table = {"chaos01": bench_chaos01, "sampen": bench_sampen, "entropies": bench_entropies,
             "fluct": bench_fluct, "coverage": bench_coverage, "fitmin": bench_fitmin,
             "rsbias": bench_rsbias, "rscoverage": bench_rscoverage}
    if what == "all":
        for fn in table.values():
            fn()
    elif what in table:
        table[what]()
    else:
        raise SystemExit(f"unknown benchmark {what!r}; choose all or one of {', '.join(table)}")


if __name__ == "__main__":
    main(sys.argv[1:])

"""Benchmark the embedding choice, Kantz, Wolf, the spectrum and the surrogate test.

Run by hand; results go into docs/performance.md:

    python benchmarks/bench_methods.py all        # about 5-10 minutes on 2 cores
    python benchmarks/bench_methods.py embedding  # FNN at 1e5, mutual information at 1e6
    python benchmarks/bench_methods.py auto       # fully automatic Rosenstein (as `nolds-sc lyap`)
    python benchmarks/bench_methods.py kantz | wolf | spectrum | surrogates

Times are warm (each function is called once before timing, so numba's compile and cache load
are excluded) and are the minimum of 3 runs. Accuracy rows use seeds 1-5 of nolds_sc.datasets.
"""
from __future__ import annotations

import math
import sys
import time
import warnings

import numpy as np

warnings.simplefilter("ignore")

from nolds_sc import (  # noqa: E402
    choose_embedding,
    datasets,
    false_nearest_neighbors,
    lyap_kantz,
    lyap_rosenstein,
    lyap_spectrum,
    lyap_wolf,
    mutual_information,
    surrogate_test,
)

TRUTH = {"henon": 0.41922, "lorenz": 0.9056, "rossler": 0.0714, "logistic": math.log(2)}
DT = {"henon": 1.0, "logistic": 1.0, "lorenz": 0.01, "rossler": 0.1}


def series(system, n, seed):
    d = getattr(datasets, system)(n, random_state=seed)
    return d if d.ndim == 1 else d[:, 0]


def timed(fn, repeats=3):
    fn()
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def row(*cells):
    print("| " + " | ".join(str(c) for c in cells) + " |")


def bench_embedding():
    print("## embedding choice (warm, min of 3)")
    row("task", "time s", "result")
    row("---", "---", "---")
    x = series("lorenz", 100_000, 1)
    t, res = timed(lambda: false_nearest_neighbors(x, tau=17, dims=range(1, 11)))
    row("false nearest neighbours, dims 1-10, N = 1e5 (Lorenz x, tau 17)", f"{t:.2f}",
        "fractions " + ", ".join(f"{v:.3g}" for v in res.fraction[:4]) + ", ...")
    x6 = series("lorenz", 1_000_000, 1)
    t, res = timed(lambda: mutual_information(x6, max_lag=100))
    row("mutual information, lags 0-100, N = 1e6 (16 bins)", f"{t:.2f}", f"I(0) = {res.values[0]:.3f} nats")
    t, emb = timed(lambda: choose_embedding(x), repeats=1)
    row("choose_embedding (MI + FNN + Theiler), N = 1e5", f"{t:.2f}", f"tau {emb.tau}, dim {emb.dim}, theiler {emb.theiler}")


def _accuracy(name, fn, cases):
    print(f"## {name}: accuracy (seeds 1-5)")
    row("system", "N", "mean error", "errors by seed (%)", "truth in ci95", "mean time s")
    row("---", "---", "---", "---", "---", "---")
    for system, n, kw in cases:
        errs, cover, times = [], 0, []
        for seed in range(1, 6):
            x = series(system, n, seed)
            t0 = time.perf_counter()
            res = fn(x, system, kw)
            times.append(time.perf_counter() - t0)
            lam = res.exponent if hasattr(res, "exponent") else res
            errs.append(100 * (lam / TRUTH[system] - 1))
            ci = getattr(res, "ci95", (np.nan, np.nan))
            cover += bool(ci[0] <= TRUTH[system] <= ci[1])
        row(system, f"{n:,}", f"{np.mean(errs):+.1f} %", ", ".join(f"{e:+.1f}" for e in errs),
            f"{cover}/5", f"{np.mean(times):.2f}")


def bench_auto():
    def fn(x, system, kw):
        emb = choose_embedding(x)
        return lyap_rosenstein(x, dim=emb.dim, tau=emb.tau, theiler=emb.theiler, dt=DT[system])
    _accuracy("fully automatic Rosenstein (choose_embedding + lyap_rosenstein, as nolds-sc lyap)",
              fn, [("henon", 10_000, {}), ("lorenz", 100_000, {}), ("rossler", 100_000, {})])


def bench_kantz():
    _accuracy("Kantz (5 radii, median)", lambda x, s, kw: lyap_kantz(x, dt=DT[s], **kw),
              [("henon", 10_000, dict(dim=2)), ("lorenz", 100_000, dict(dim=5, tau=10)),
               ("rossler", 100_000, dict(dim=4, tau=15))])
    x = series("lorenz", 100_000, 1)
    t, _ = timed(lambda: lyap_kantz(x, dim=5, tau=10, dt=0.01))
    print(f"\nKantz, Lorenz N = 1e5, dim 5, tau 10 (with interval): {t:.2f} s warm")


def bench_wolf():
    _accuracy("Wolf (fixed evolution time = one mean period)", lambda x, s, kw: lyap_wolf(x, dt=DT[s], **kw),
              [("henon", 10_000, dict(dim=2)), ("lorenz", 100_000, dict(dim=3, tau=17)),
               ("rossler", 100_000, dict(dim=3, tau=15))])


def bench_spectrum():
    print("## spectrum (local linear maps + QR)")
    row("system", "N", "exponents (mean over seeds 1-5)", "reference", "flagged", "time s (seed 1, warm)")
    row("---", "---", "---", "---", "---", "---")
    cases = [("henon", 10_000, dict(dim=2), "0.41922, -1.62319"),
             ("logistic", 10_000, dict(dim=2), "0.6931 (one exponent)"),
             ("lorenz", 100_000, dict(dim=3, tau=10), "0.9056, 0, -14.5723"),
             ("rossler", 100_000, dict(dim=3, tau=15), "0.0714, 0, -5.3943")]
    for system, n, kw, ref in cases:
        ex, flags = [], []
        for seed in range(1, 6):
            res = lyap_spectrum(series(system, n, seed), dt=DT[system], **kw)
            ex.append(res.exponents)
            flags.append("".join("S" if s else "." for s in res.spurious))
        x = series(system, n, 1)
        t, _ = timed(lambda: lyap_spectrum(x, dt=DT[system], **kw), repeats=1)
        row(system, f"{n:,}", ", ".join(f"{v:+.4g}" for v in np.mean(ex, axis=0)), ref,
            " ".join(flags), f"{t:.2f}")


def bench_surrogates():
    print("## surrogate test (19 IAAFT surrogates, alpha 0.05): rejections out of 20 records")
    row("data", "statistic", "rejections / 20")
    row("---", "---", "---")
    rng = np.random.default_rng(0)
    cases = [
        ("white noise, N = 2000", lambda s: rng.normal(size=2000), dict(dim=3, tau=1)),
        ("AR(1) phi 0.9, N = 2000", lambda s: datasets.ar1(2000, phi=0.9, random_state=s), dict(dim=3, tau=1)),
        ("Hénon x, N = 2000", lambda s: series("henon", 2000, s), dict(dim=2, tau=1)),
        ("Lorenz x, N = 5000", lambda s: series("lorenz", 5000, s), dict(dim=3, tau=18)),
    ]
    for name, make, kw in cases:
        for stat in ("prediction_error", "exponent"):
            extra = dict(kw, dt=DT["lorenz"]) if (stat == "exponent" and "Lorenz" in name) else kw
            n_rej = sum(surrogate_test(make(s), statistic=stat, random_state=s, **extra).reject for s in range(20))
            row(name, stat, n_rej)


def main(argv):
    what = argv[0] if argv else "all"
    for name, fn in (("embedding", bench_embedding), ("auto", bench_auto), ("kantz", bench_kantz),
                     ("wolf", bench_wolf), ("spectrum", bench_spectrum),
                     ("surrogates", bench_surrogates)):
        if what in (name, "all"):
            fn()
            print(flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

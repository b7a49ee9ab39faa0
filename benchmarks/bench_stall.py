"""How far each corpus divergence curve rises after its fitted straight part (the stall rule,
`nolds_sc.divergence.STALL_FRACTION`), by hand:

    python benchmarks/bench_stall.py 40000 0.0 rosenstein     # ~10 min on one worker
    python benchmarks/bench_stall.py 40000 0.0 kantz          # ~13 min
    python benchmarks/bench_stall.py --table                  # the stored rows -> a summary

Each record of benchmarks/corpus/results.csv for which the method gave a number is drawn again
(same system, length, rate, noise, seed) and the method run again with the stored automatic
embedding, exactly as the corpus run did; the rule is turned off for the measurement
(`stall_features` reads the curve before `stalled` would). Rows are appended to
benchmarks/corpus/stall.csv:

    gap_end    nats from the end of the straight part to the saturation level
    room_ratio slope x (steps after the fit) / gap_end: >= 1 means the curve was followed far
               enough for its slope to reach saturation
    ratio      rise after the fit / gap_end (the rule judges rows with gap_end >= 1 and
               room_ratio >= 1, and declines those below STALL_FRACTION)
"""
from __future__ import annotations

import csv
import math
import os
import sys
import warnings
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
STALL = ROOT / "benchmarks" / "corpus" / "stall.csv"
FIELDS = ("system", "n", "noise", "method", "truth", "exponent", "lo", "hi", "gap_end",
          "room_ratio", "ratio")


def stall_features(result) -> dict:
    """gap_end, room_ratio and ratio of an automatically fitted result (see the module doc)."""
    import numpy as np

    y = np.asarray(result.curve.log_divergence, dtype=float)
    sat, slope = float(result.curve.saturation_level), float(result.fit.slope)
    b = int(result.fit.fit_range[1])
    gap = sat - y[b]
    room = y.size - 1 - b
    after = float(np.nanmax(y[b:]) - y[b])
    return dict(gap_end=gap, room_ratio=slope * room / gap if gap > 0 else math.nan,
                ratio=after / gap if gap > 0 else math.nan)


def _one(task):
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    from unittest import mock

    from benchmarks.bench_corpus import _system_from_reference
    from nolds_sc import kantz, lyap_kantz, lyap_rosenstein, rosenstein

    row, ref, method = task
    s = _system_from_reference(row["system"], ref)
    x, _ = s.record(row["n"], samples_per_period=row["spp"], noise=row["noise"], seed=row["seed"])
    fn = lyap_kantz if method == "kantz" else lyap_rosenstein
    with warnings.catch_warnings(), mock.patch.object(rosenstein, "stalled", lambda r: r), \
            mock.patch.object(kantz, "stalled", lambda r: r):
        warnings.simplefilter("ignore")
        r = fn(x, dim=row["dim"], tau=row["tau"], dt=row["dt"], theiler=row["theiler"])
    out = dict(system=row["system"], n=row["n"], noise=row["noise"], method=method,
               truth=row["truth"], exponent=float(r.exponent), lo=float(r.ci95[0]),
               hi=float(r.ci95[1]))
    if r.divergence == "exponential" and r.fit.fit_range is not None:
        out.update(stall_features(r))
    return out


def run(n, noise, method, workers=1):
    from benchmarks.bench_corpus import load_reference, read_results

    ref = load_reference()
    rows = [r for r in read_results() if r["method"] == method and r["n"] == n
            and r["noise"] == noise and r["dim"] > 0 and math.isfinite(r["exponent"])]
    with ProcessPoolExecutor(workers) as pool:
        res = list(pool.map(_one, [(r, ref[r["system"]], method) for r in rows]))
    new = not STALL.exists()
    with open(STALL, "a", newline="") as fh:
        w = csv.DictWriter(fh, FIELDS, extrasaction="ignore")
        if new:
            w.writeheader()
        w.writerows(res)
    print(f"{len(res)} rows -> {STALL}")


def table():
    import pandas as pd

    from nolds_sc.divergence import STALL_FRACTION, STALL_MIN_GAP

    d = pd.read_csv(STALL)
    d = d[(d.gap_end >= STALL_MIN_GAP) & (d.room_ratio >= 1)]
    for (method, n, noise), g in d.groupby(["method", "n", "noise"]):
        low = g.sort_values("ratio").iloc[0]
        hit = g[g.ratio < STALL_FRACTION]
        print(f"{method:10s} n={n:6d} noise={noise:.2f}: {len(g):2d} judged, smallest ratio "
              f"{low.ratio:.3f} ({low.system}), declined: "
              f"{', '.join(f'{r.system} ({r.exponent:.3g} vs {r.truth:.3g})' for r in hit.itertuples()) or 'none'}")


if __name__ == "__main__":
    if sys.argv[1:] == ["--table"]:
        table()
    else:
        run(int(sys.argv[1]), float(sys.argv[2]), sys.argv[3],
            int(sys.argv[4]) if len(sys.argv) > 4 else 1)

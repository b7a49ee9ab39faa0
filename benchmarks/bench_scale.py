"""Whole-process timings of `nolds-sc lyap` on long records, and TISEAN `lyap_r` beside it
(issue #18 items 4 and 5).

Run by hand (not part of the tests), on an otherwise idle machine:

    python benchmarks/bench_scale.py data        # write the records to $BENCH_DIR (/tmp/nolds-sc-scale)
    python benchmarks/bench_scale.py auto        # fully automatic `nolds-sc lyap` on 10^6 and 10^7 samples
    python benchmarks/bench_scale.py tisean PATH # PATH = a TISEAN lyap_r binary: it, our CLI and our call
                                                 # on the same Lorenz files with the same embedding

Records: Hénon x (nolds_sc.datasets.henon, seed 1) of 10^6 and 10^7 samples as .npy; Lorenz x
(nolds_sc.datasets.lorenz, dt = 0.01, seed 1) of 10^5 and 10^6 samples as .npy and as one-column
text (`%.10g`, what lyap_r reads). Every command runs in its own process; wall time from
`time.perf_counter`, peak RSS from `os.wait4` (that process alone). "best of 3" repeats a
command three times. The numba cache must be warm (`nolds-sc warmup`): a cold first run is
measured separately (docs/performance.md).

TISEAN side by side: m = 5, d = 10, Theiler window 100 samples, 500 steps, as `lyap_r -m5 -d10
-t100 -s500` and `nolds-sc lyap FILE --dt 0.01 --dim 5 --tau 10 --theiler 100 --max-steps 500`
(no cross-check when max_steps is given). The two programs do not compute the same thing:
lyap_r follows the nearest neighbour found by a box search of growing radius, averages ln d over
all reference points and leaves the fit to the user; ours is the exact nearest neighbour with
the closest-approach start, a median curve, the automatic fit with a bootstrap interval and the
same estimate on each half of the record (three passes), single-threaded against two threads.
"""
from __future__ import annotations

import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DIR = os.environ.get("BENCH_DIR", "/tmp/nolds-sc-scale")


def _path(name):
    return os.path.join(DIR, name)


def make_data():
    import numpy as np

    from nolds_sc import datasets

    os.makedirs(DIR, exist_ok=True)
    for n in (10**6, 10**7):
        np.save(_path(f"henon{n:.0e}.npy".replace("+0", "")), datasets.henon(n, random_state=1)[:, 0])
    x = datasets.lorenz(10**6, random_state=1)[:, 0]
    for n in (10**5, 10**6):
        tag = f"{n:.0e}".replace("+0", "")
        np.save(_path(f"lorenz{tag}.npy"), x[:n])
        np.savetxt(_path(f"lorenz{tag}.txt"), x[:n], fmt="%.10g")
    print(f"records written to {DIR}")


def run_rusage(cmd):
    """(wall seconds, peak RSS in MB of that process alone (`os.wait4`), stdout)."""
    t0 = time.perf_counter()
    with open(os.devnull, "w") as devnull:
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=devnull, text=True)
        out = p.stdout.read()
        _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    if os.waitstatus_to_exitcode(status):
        raise RuntimeError(f"{' '.join(cmd)} failed: {out[-2000:]}")
    return wall, usage.ru_maxrss / 1024, out


def _line(out, key):
    for line in out.splitlines():
        if line.strip().startswith(key):
            return line.strip()
    return ""


def auto():
    for name, extra in (("henon1e6.npy", []), ("henon1e7.npy", []),
                        ("lorenz1e6.npy", ["--dt", "0.01"])):
        wall, rss, out = run_rusage(["nolds-sc", "lyap", _path(name), *extra])
        print(f"| `nolds-sc lyap {name} {' '.join(extra)}` | {wall:.1f} s | {rss:.0f} MB | "
              f"{_line(out, 'exponent')} |", flush=True)


CALL = """
import sys, time, warnings
import numpy as np
from nolds_sc import lyap_rosenstein
warnings.simplefilter("ignore")
x = np.load(sys.argv[1])
lyap_rosenstein(x[:20000], dim=5, tau=10, theiler=100, dt=0.01, max_steps=500)
best = float("inf")
for _ in range(3):
    t = time.perf_counter()
    r = lyap_rosenstein(x, dim=5, tau=10, theiler=100, dt=0.01, max_steps=500)
    best = min(best, time.perf_counter() - t)
print(best, r.exponent)
"""


def tisean(lyap_r):
    import numpy as np

    for tag in ("1e5", "1e6"):
        txt, npy = _path(f"lorenz{tag}.txt"), _path(f"lorenz{tag}.npy")
        ros = _path(f"lorenz{tag}.ros")
        t_tisean = min(run_rusage([lyap_r, txt, "-m5", "-d10", "-t100", "-s500", "-V0",
                                   "-o", ros])[0] for _ in range(3))
        curve = np.loadtxt(ros)
        k, y = curve[:, 0], curve[:, 1]
        fit = (k >= 88) & (k <= 458)  # our automatic fit range on the 10^5 record
        slope = np.polyfit(k[fit], y[fit], 1)[0] / 0.01
        cli = [run_rusage(["nolds-sc", "lyap", txt, "--dt", "0.01", "--dim", "5", "--tau", "10",
                           "--theiler", "100", "--max-steps", "500"]) for _ in range(3)]
        t_cli = min(c[0] for c in cli)
        wall, rss, out = run_rusage([sys.executable, "-c", CALL, npy])
        t_call, exponent = (float(v) for v in out.split())
        print(f"| Lorenz {tag} | lyap_r {t_tisean:.2f} s (slope over k = 88..458: {slope:.4f}) | "
              f"our CLI {t_cli:.2f} s ({_line(cli[0][2], 'exponent')}) | our call {t_call:.2f} s "
              f"({exponent:.4f}) | lyap_r / call {t_tisean / t_call:.1f}x |", flush=True)


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "auto"
    if what == "data":
        make_data()
    elif what == "auto":
        auto()
    elif what == "tisean" and len(sys.argv) > 2:
        tisean(sys.argv[2])
    else:
        sys.exit(__doc__)

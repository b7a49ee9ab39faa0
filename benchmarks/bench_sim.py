"""Benchmark of the simulator: simulated seconds per wall second.

Usage::

    NUMBA_NUM_THREADS=1 python benchmarks/bench_sim.py [--t-end 30] [--material aluminum]
        [--omega0 30] [--kt-rule paper] [--dt-out 0.001] [--repeat 3]

Target (issue 6): >= 4 simulated s per wall s for the aluminium preset at omega0 = 30 rad/s with
the paper's k_t, default tolerances (rtol 1e-9, atol 1e-11) and 1 kHz output. The first call
compiles (or loads the numba cache); it is timed separately and not counted.
"""
import argparse
import os
import sys
import time

os.environ.setdefault("NUMBA_NUM_THREADS", "1")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import sim  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=30.0, help="simulated seconds per repeat")
    ap.add_argument("--material", default="aluminum")
    ap.add_argument("--omega0", type=float, default=30.0)
    ap.add_argument("--kt-rule", default="paper")
    ap.add_argument("--dt-out", type=float, default=1e-3)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args(argv)
    p = sim.preset(a.material, a.omega0, kt_rule=a.kt_rule)
    t0 = time.perf_counter()
    sim.simulate(p, t_end=0.05, dt_out=a.dt_out)
    warm = time.perf_counter() - t0
    print(f"first call (compile or cache load + 0.05 s simulated): {warm:.2f} s")
    rates = []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        r = sim.simulate(p, t_end=a.t_end, dt_out=a.dt_out)
        wall = time.perf_counter() - t0
        rates.append(a.t_end / wall)
        print(f"{a.material} omega0={a.omega0:g} kt_rule={a.kt_rule}: {a.t_end:g} s simulated in "
              f"{wall:.2f} s wall -> {a.t_end / wall:.2f} sim s/wall s; "
              f"{r.nfev / a.t_end:.3g} RHS evaluations per simulated s; {len(r.impacts)} impacts")
    print(f"best {max(rates):.2f}, median {sorted(rates)[len(rates) // 2]:.2f} simulated s per wall s")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""The per-revolution section of aluminium at 25 rad/s, analysed as a map, against its length:
10^3 to 10^5 revolutions (issue #15, docs/reproduction.md, "What record determines the
exponent").

    python docs/reproduction/section_length.py [CACHE.npz]
        # the simulation: about 1.5 h on one core for 10^5 revolutions (5x10^4 took 48.5 min
        # beside other jobs); a CACHE written by an earlier run, or by an interrupted one, is
        # read instead and analysed up to its length; then 24 analyses, about 5 min
        # -> section_length.json, table_section_length.md

The clock schedule drops a sphere every T = 2 pi / omega0, so the state sampled once per T at a
fixed phase of the drops is a stroboscopic Poincare section: the motion as a map, one point per
revolution. The first 104 T (about 26 s, as the shipped records) are left out. Sections of four
observables a rig could record at the drop instants are analysed, each by the default
`nolds-sc lyap --json` with --dt T, so the exponent is in nats per second, against the ground
truth 1.124 nats/s (ground_truth_8000.csv): x_C5 (link 5's position: at a fixed clock phase it
carries the crank's slowly drifting phase), the bending at link 5 (`bend_c5_rad`, a strain
gauge), the crank rate omega_1 (an encoder), and x_C5 with y_C5 together (two channels).
"""
from __future__ import annotations

import json
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)
from strain import default_lyap  # noqa: E402 (docs/reproduction/strain.py, beside this script)
TRUTH = 1.124  # nats/s, ground_truth_8000.csv
LENGTHS = (1000, 2000, 5000, 10_000, 20_000, 50_000, 100_000)
CHUNK = 2000


def simulate_section(n_rev: int, cache: str | None = None):
    """(states, T): the state once per drop period over n_rev revolutions (saved to `cache`
    after every CHUNK revolutions, so an interrupted run keeps what it computed)."""
    import sim
    from sim import _kernels as kn
    from sim.integrator import Trajectory

    p = sim.preset("aluminum", 25.0)
    T = p.drop_period_s
    transient = 104 * T
    tr = Trajectory(p)
    tr.cnt[kn.CNT_ISAMP] = 0
    states, done, t0 = [], 0, time.time()
    while done < n_rev:
        k = min(CHUNK, n_rev - done)
        _, _, smp = tr.advance(transient + (done + k) * T, samp_t0=transient, samp_dt=T,
                               n_samples=k + (1 if done == 0 else 0))
        states.append(smp.copy())
        done += k
        if cache:
            np.savez(cache, states=np.concatenate(states), T=T, transient=transient)
        print(f"{done} revolutions, {time.time() - t0:.0f} s", flush=True)
    return np.concatenate(states), T


def observables(states, p=None):
    """The section's observables from the states: x_C5, y_C5, the bending at link 5 (as
    `sim.simulate`'s bend_c5_rad) and the crank rate omega_1; `p` the SimParams (default
    aluminium at 25 rad/s; also used by convergence.py)."""
    import sim
    from sim.model import link_cm

    p = sim.preset("aluminum", 25.0) if p is None else p
    N = p.n_segments + 1
    q = states[:, :N]
    x5, y5 = link_cm(p, q, 5)
    k = 4  # link 5, python index 4: its end joints' spring angles
    bend = 0.5 * (q[:, k + 1] - q[:, k - 1])
    return dict(x_c5_m=x5, y_c5_m=y5, bend_c5_rad=bend, omega1_rad_s=states[:, N])


def _row(label, n, env, err, secs):
    if err is not None:
        return dict(record=label, revolutions=n, error=err, seconds=round(secs, 1))
    r = env["result"]
    return dict(record=label, revolutions=n, exponent=r.get("exponent"), ci95=r.get("ci95"),
                divergence=r.get("divergence"), dim=r["params"].get("dim"),
                tau=r["params"].get("tau"), warnings=[w[:240] for w in env.get("warnings", [])][:3],
                seconds=round(secs, 1))


def main(cache=None):
    if cache and os.path.exists(cache):
        d = np.load(cache)
        states, T = d["states"], float(d["T"])
    else:
        states, T = simulate_section(LENGTHS[-1], cache)
    obs = observables(states)
    rows = []
    # an interrupted simulation's cache: its whole length too
    lengths = sorted({n for n in LENGTHS if n <= states.shape[0] - 1} | {states.shape[0] - 1})
    for n in lengths:
        for label, names in (("x_C5", ("x_c5_m",)), ("bending at link 5", ("bend_c5_rad",)),
                             ("omega_1", ("omega1_rad_s",)),
                             ("x_C5 and y_C5", ("x_c5_m", "y_c5_m"))):
            rows.append(_row(label, n, *default_lyap({c: obs[c][:n] for c in names}, T,
                                                     fmt="%.12g")))
            r = rows[-1]
            print(f"{label:14s} {n:7d}: {r.get('exponent')} {r.get('ci95')} {r.get('divergence')} "
                  f"dim {r.get('dim')} ({r['seconds']} s)", flush=True)
    with open(os.path.join(HERE, "section_length.json"), "w") as fh:
        json.dump(dict(truth=TRUTH, T=T, rows=rows), fh, indent=1)
    lines = ["| section of | revolutions | default `nolds-sc lyap` (nats/s) | 95 % interval | "
             "verdict | dim, tau | truth inside |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['record']} | {r['revolutions']:,} | error: {r['error'][:80]} | | | | |")
            continue
        ex, ci = r["exponent"], r["ci95"]
        num = "none" if ex is None else f"{ex:.3g} ({ex / TRUTH - 1:+.0%})"
        ci_t = "" if ex is None or ci is None or None in ci else f"[{ci[0]:.3g}, {ci[1]:.3g}]"
        inside = "" if not ci_t else ("yes" if ci[0] <= TRUTH <= ci[1] else "no")
        lines.append(f"| {r['record']} | {r['revolutions']:,} | {num} | {ci_t} | {r['divergence']} | "
                     f"{r['dim']}, {r['tau']} | {inside} |")
    with open(os.path.join(HERE, "table_section_length.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)

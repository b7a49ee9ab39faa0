"""How the answer on an x_C5 record changes with its length: aluminium at 25 rad/s (the paper
point with the lowest attractor dimension), 10^3 to 10^4 revolutions at 125 Hz (issue #15,
docs/reproduction.md, "What record determines the exponent").

    python docs/reproduction/convergence.py    # ~15 min on 2 cores -> convergence.json,
                                               # table_convergence.md, fig9_convergence_aluminum25.png

One simulation of 10^4 revolutions (`sim.simulate(sim.preset("aluminum", 25), t_end=2626,
dt_out=0.002, transient=26)`, about 6 min), decimated to 125 Hz; its first 1000, 2000, 5000
and 10,000 revolutions are each analysed by the default `nolds-sc lyap --json`. Beside the
answer, the "room": ln(deflection / NN distance), how many nats a separation of nearest
neighbours can grow before it reaches the size of the chaotic part (the deflection: x_C5
minus its regression on 12 harmonics of the crank angle theta1, as the page defines it; the
NN distance: the divergence curve's first point, e^y0 / sqrt(dim), per coordinate; with the
mean statistic that noise-free records get it is the geometric mean of the nearest-neighbour
distances, 0.114 mm at 10^3 revolutions where the page's table of the six points, from the
median curve, has 0.119 mm).
"""
from __future__ import annotations

import json
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)
TRUTH = 1.124  # nats/s, ground_truth_8000.csv
D_FLOW = 3.2  # D_KY + 1 at aluminium 25 (table_spectrum.md)
REVOLUTIONS = (1000, 2000, 5000, 10_000)
HARMONICS = 12


def _record(cache=None):
    if cache and os.path.exists(cache):
        d = np.load(cache)
        return d["t"], d["x"], d["theta1"]
    import sim

    rec = sim.simulate(sim.preset("aluminum", 25.0), t_end=2626.0, dt_out=0.002, transient=26.0)
    t, x, th = (np.asarray(a)[::4] for a in (rec.t_s, rec.x_c5_m, rec.theta1_rad))
    if cache:
        np.savez(cache, t=t, x=x, theta1=th)
    return t, x, th


def _deflection(x, theta):
    cols = [np.ones_like(theta)]
    for k in range(1, HARMONICS + 1):
        cols += [np.cos(k * theta), np.sin(k * theta)]
    a = np.column_stack(cols)
    coef, *_ = np.linalg.lstsq(a, x, rcond=None)
    return float(np.std(x - a @ coef))


def _lyap(x, dt):
    from strain import default_lyap  # docs/reproduction/strain.py, beside this script

    env, err, secs = default_lyap(x, dt, "x_c5_m", fmt="%.9g")
    if err is not None:
        raise RuntimeError(f"nolds-sc lyap failed: {err}")
    return env, secs


def main(cache=None):
    t, x, th = _record(cache)
    dt = float(t[1] - t[0])
    per_rev = (th[-1] - th[0]) / (2 * np.pi) / (t[-1] - t[0])  # revolutions per second
    rows = []
    for revs in REVOLUTIONS:
        n = min(x.size, int(round(revs / per_rev / dt)))
        env, secs = _lyap(x[:n], dt)
        r = env["result"]
        dim = r["params"]["dim"]
        nn = math.exp(r["curve"]["log_divergence"][0]) / math.sqrt(dim)
        defl = _deflection(x[:n], th[:n])
        rows.append(dict(revolutions=revs, samples=n, exponent=r["exponent"], ci95=r["ci95"],
                         divergence=r["divergence"], dim=dim, tau=r["params"]["tau"],
                         aggregate=r["params"].get("aggregate"), nn_distance_m=nn,
                         deflection_m=defl, room_nats=math.log(defl / nn), seconds=round(secs, 1),
                         warnings=[w[:200] for w in env.get("warnings", [])][:3]))
        print(json.dumps(rows[-1])[:300], flush=True)
    with open(os.path.join(HERE, "convergence.json"), "w", encoding="utf-8") as fh:
        json.dump(rows, fh, indent=1)
    lines = ["| revolutions | samples | default `nolds-sc lyap` | dim, tau | NN distance (mm) | "
             "deflection (mm) | room (nats) | seconds |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        res = (f"{r['exponent']:.3g} [{r['ci95'][0]:.3g}, {r['ci95'][1]:.3g}]"
               if r["exponent"] is not None else f"none ({r['divergence']})")
        lines.append(f"| {r['revolutions']:,} | {r['samples']:,} | {res} | {r['dim']}, {r['tau']} | "
                     f"{1e3 * r['nn_distance_m']:.3f} | {1e3 * r['deflection_m']:.3f} | "
                     f"{r['room_nats']:.2f} | {r['seconds']} |")
    with open(os.path.join(HERE, "table_convergence.md"), "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")
    _figure(rows)


def _figure(rows):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    revs = np.array([r["revolutions"] for r in rows], float)
    room = np.array([r["room_nats"] for r in rows])
    fig, ax = plt.subplots(figsize=(7, 4.2), layout="constrained")
    ax.semilogx(revs, room, "o-", label="measured room, x_C5 at 125 Hz")
    slope, icpt = np.polyfit(np.log10(revs), room, 1)
    ext = np.logspace(3, 6, 50)
    ax.semilogx(ext, icpt + slope * np.log10(ext), "--", color="C0", alpha=0.6,
                label=f"fit: {slope:.2f} nats per decade")
    ax.semilogx(ext, room[0] + math.log(10) / D_FLOW * np.log10(ext / revs[0]), ":", color="C1",
                label=f"N^(-1/D), D = {D_FLOW} (the model's spectrum)")
    ax.axhline(3.0, color="0.5", lw=0.8)
    ax.text(1.1e3, 3.05, "about 3 nats: a straight part of ~2 nats after the transient", fontsize=8)
    for r in rows:
        ax.annotate("none" if r["exponent"] is None else f"{r['exponent']:.2f}",
                    (r["revolutions"], r["room_nats"]), textcoords="offset points",
                    xytext=(0, -14), ha="center", fontsize=8)
    ax.set_xlabel("record length [crank revolutions]")
    ax.set_ylabel("room: ln(deflection / NN distance) [nats]")
    ax.set_title(f"aluminium, omega0 = 25 rad/s: default nolds-sc lyap on x_C5 (model {TRUTH} nats/s)",
                 fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="lower right")
    fig.savefig(os.path.join(HERE, "fig9_convergence_aluminum25.png"), dpi=110)
    print("wrote convergence.json, table_convergence.md, fig9_convergence_aluminum25.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)

"""How the answer on a link-5 record changes with its length, at the paper's points (aluminium
and steel, omega0 = 25, 30, 35 rad/s): 10^3 to 10^5 revolutions at 125 Hz (issue #15,
docs/reproduction.md, "What record determines the exponent").

    python docs/reproduction/convergence.py [CACHE.npz] [--point aluminum:30] [--lengths-only]
                                            [--revolutions 50000]
        # the simulation: 34-51 min on one core for 10^5 revolutions (resumable from CACHE);
        # then 7 lengths (about 6 min) and 4 other observables of the whole record (about 12
        # min) through the default `nolds-sc lyap --json`; --revolutions stops at a shorter
        # record (the lengths of REVOLUTIONS up to it)
        # -> convergence*.json, table_convergence*.md, fig9_convergence_*.png,
        #    long_record*.json, table_long_record*.md

One continuous record of 10^5 revolutions after the 26 s transient, sampled at 125 Hz
(`simulate_record`, chunks of CHUNK revolutions); its first 1000, 2000, ... 10^5 revolutions are
each analysed by the default `nolds-sc lyap --json`. Beside the answer, the "room":
ln(deflection / NN distance), how many nats a separation of nearest neighbours can grow before
it reaches the size of the chaotic part (the deflection: x_C5 minus its regression on 12
harmonics of the crank angle theta1, as the page defines it; the NN distance: the divergence
curve's first point, e^y0 / sqrt(dim), per coordinate; with the mean statistic that noise-free
records get it is the geometric mean of the nearest-neighbour distances). Then the whole record
as other observables (`_other_observables`). The 2026-12-20 version of this script simulated
10^4 revolutions with `sim.simulate` (another trajectory of the same attractor: its table
differed from this one's first rows by up to 0.01 mm in the NN distance).
"""
from __future__ import annotations

import json
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)
#: The points analysed: the model's exponent (nats/s, ground_truth_8000.csv), the flow attractor's
#: dimension D_KY + 1 (table_spectrum.md) and the suffix of the output files.
POINTS = {("aluminum", 25.0): dict(truth=1.124, d_flow=3.2, suffix=""),
          ("aluminum", 30.0): dict(truth=1.339, d_flow=3.6, suffix="_aluminum30"),
          ("aluminum", 35.0): dict(truth=2.620, d_flow=5.0, suffix="_aluminum35"),
          ("steel", 25.0): dict(truth=1.574, d_flow=4.5, suffix="_steel25"),
          ("steel", 30.0): dict(truth=2.500, d_flow=5.8, suffix="_steel30"),
          ("steel", 35.0): dict(truth=3.654, d_flow=7.3, suffix="_steel35")}
POINT = dict(material="aluminum", omega0=25.0, **POINTS[("aluminum", 25.0)])  # set by main
REVOLUTIONS = (1000, 2000, 5000, 10_000, 20_000, 50_000, 100_000)
CHUNK = 2000  # revolutions per simulated chunk (the cache is written after each)
HARMONICS = 12


def simulate_record(n_rev: int, cache: str | None = None):
    """(t, samples) at 125 Hz, samples the columns x_C5, y_C5, theta1, bending at link 5, over `n_rev` revolutions after the 26 s transient, simulated
    in chunks of CHUNK revolutions. With a `cache` (.npz) the samples and the integrator's state
    are saved after every chunk, and an interrupted run resumes from it; a cache that is long
    enough is read instead of simulating."""
    import sim
    from sim import _kernels as kn
    from sim.integrator import Trajectory

    p = sim.preset(POINT["material"], POINT["omega0"])
    t0, dt, t_rev = 26.0, 0.008, 2 * math.pi / POINT["omega0"]  # the drop period: one nominal revolution
    n_total = int(round(n_rev * t_rev / dt))
    tr, parts, state = Trajectory(p), [], None
    if cache and os.path.exists(cache):
        d = np.load(cache)
        parts = [d["samples"]]
        state = {k[6:]: d[k] for k in d.files if k.startswith("state_")}
    if parts and parts[0].shape[0] >= n_total:
        s = parts[0][:n_total]
    else:
        if state:
            for k, v in state.items():
                setattr(tr, k, np.array(v))
        else:
            tr.cnt[kn.CNT_ISAMP] = 0
        start = time.time()
        done = sum(a.shape[0] for a in parts)
        while done < n_total:
            k = min(int(round(CHUNK * t_rev / dt)), n_total - done)
            _, _, smp = tr.advance(t0 + (done + k - 0.5) * dt, samp_t0=t0, samp_dt=dt,
                                   n_samples=k)
            parts.append(_observables(p, smp))
            done += smp.shape[0]
            if cache:
                np.savez(cache + ".tmp.npz", samples=np.concatenate(parts),
                         **{f"state_{a}": getattr(tr, a) for a in ("y", "fst", "cnt", "sph", "fp", "ip")})
                os.replace(cache + ".tmp.npz", cache)
            print(f"{done * dt / t_rev:.0f} revolutions, {time.time() - start:.0f} s", flush=True)
        s = np.concatenate(parts)[:n_total]
    t = t0 + dt * np.arange(s.shape[0])
    return t, s


def _observables(p, smp):
    """x_C5, y_C5, theta1 and the bending at link 5 of sampled states (section_length's
    observables, the columns of `sim.simulate`)."""
    from section_length import observables  # beside this script

    obs = observables(smp, p)
    return np.column_stack([obs["x_c5_m"], obs["y_c5_m"], smp[:, 0], obs["bend_c5_rad"]])


def _harmonic_residual(x, theta):
    """x minus its least-squares fit on 1, cos(k theta), sin(k theta), k = 1..HARMONICS: the
    rod's bending, what is left of link 5's position after the rigid-body kinematics."""
    cols = [np.ones_like(theta)]
    for k in range(1, HARMONICS + 1):
        cols += [np.cos(k * theta), np.sin(k * theta)]
    a = np.column_stack(cols)
    return x - a @ np.linalg.lstsq(a, x, rcond=None)[0]


def _deflection(x, theta):
    return float(np.std(_harmonic_residual(x, theta)))


def _lyap(x, dt):
    from strain import default_lyap  # docs/reproduction/strain.py, beside this script

    env, err, secs = default_lyap(x, dt, "x_c5_m", fmt="%.9g")
    if err is not None:
        raise RuntimeError(f"nolds-sc lyap failed: {err}")
    return env, secs


def main(cache=None, point=("aluminum", 25.0), others=True, longest=REVOLUTIONS[-1]):
    POINT.update(material=point[0], omega0=point[1], **POINTS[point])
    lengths = [r for r in REVOLUTIONS if r <= longest]
    t, s = simulate_record(lengths[-1], cache)
    x, th = s[:, 0], s[:, 2]
    dt = float(t[1] - t[0])
    per_rev = (th[-1] - th[0]) / (2 * np.pi) / (t[-1] - t[0])  # revolutions per second
    rows = []
    for revs in lengths:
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
                         warnings=[w[:200] for w in env.get("warnings", [])][:3],
                         members=(env.get("checks") or {}).get("cross_check", {}).get("members")))
        print(json.dumps(rows[-1])[:300], flush=True)
    with open(os.path.join(HERE, f"convergence{POINT['suffix']}.json"), "w", encoding="utf-8") as fh:
        json.dump(rows, fh, indent=1)
    _table(rows)
    _figure(rows)
    if others:
        _other_observables(t, s, lengths[-1])


def _answer(r):
    """The default call's answer in a row: the number and interval, or none with the verdict; a
    declined number ("contradicted") with the two intervals that disagreed."""
    import re

    if r.get("error"):
        return f"error: {r['error'][:80]}"
    if r["exponent"] is not None:
        return f"{r['exponent']:.3g} [{r['ci95'][0]:.3g}, {r['ci95'][1]:.3g}]"
    why = re.search(r"intervals of (.*?)'s (\S+ \[.*?\]) and of (.*)'s (\S+ \[.*?\]) do not "
                    r"overlap", " ".join(r["warnings"]))
    if why:
        return f"none ({r['divergence']}: {why[1]} {why[2]} against {why[3]} {why[4]})"
    return f"none ({r['divergence']})"


def _table(rows):
    """table_convergence*.md from the rows of convergence*.json."""
    lines = ["| revolutions | samples | default `nolds-sc lyap` (nats/s) | dim, tau | NN distance "
             "(mm) | deflection (mm) | room (nats) | seconds |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['revolutions']:,} | {r['samples']:,} | {_answer(r)} | {r['dim']}, {r['tau']} | "
                     f"{1e3 * r['nn_distance_m']:.3f} | {1e3 * r['deflection_m']:.3f} | "
                     f"{r['room_nats']:.2f} | {r['seconds']} |")
    with open(os.path.join(HERE, f"table_convergence{POINT['suffix']}.md"), "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")


def _other_observables(t, s, revolutions):
    """The whole record through the default `nolds-sc lyap` as other observables a rig could
    record: x_C5 and y_C5 together; the deflection (x_C5 minus its 12 theta1 harmonics, what an
    encoder beside the position record gives); and once per crank revolution (theta1 crossing
    0.3 rad mod 2 pi, cubic interpolation), x_C5 and x_C5 with y_C5, as maps with dt the mean
    revolution period -> table_long_record.md, labelled with the record's `revolutions`."""
    from nolds_sc.poincare import stroboscopic_section
    from strain import default_lyap

    dt = float(t[1] - t[0])
    x, y, th = s[:, 0], s[:, 1], s[:, 2]
    defl = _harmonic_residual(x, th)
    sec = stroboscopic_section(t, np.column_stack([x, y]), phase=th, phase0=0.3)
    period = float(np.mean(np.diff(sec.times)))
    jobs = [("x_C5 and y_C5, 125 Hz", {"x_c5_m": x, "y_c5_m": y}, dt),
            ("deflection of x_C5, 125 Hz", {"defl_m": defl}, dt),
            ("x_C5 once per revolution", {"x_c5_m": sec.points[:, 0]}, period),
            ("x_C5 and y_C5 once per revolution", {"x_c5_m": sec.points[:, 0],
                                                  "y_c5_m": sec.points[:, 1]}, period)]
    rows = []
    for label, values, step in jobs:
        env, err, secs = default_lyap(values, step, fmt="%.10g")
        r = {} if err else env["result"]
        rows.append(dict(record=label, samples=len(next(iter(values.values()))), error=err,
                         exponent=r.get("exponent"), ci95=r.get("ci95"),
                         divergence=r.get("divergence"), dim=r.get("params", {}).get("dim"),
                         tau=r.get("params", {}).get("tau"), seconds=round(secs, 1),
                         warnings=[] if err else [w[:200] for w in env.get("warnings", [])][:3]))
        print(json.dumps(rows[-1])[:300], flush=True)
    with open(os.path.join(HERE, f"long_record{POINT['suffix']}.json"), "w", encoding="utf-8") as fh:
        json.dump(dict(truth=POINT["truth"], revolution_period=period, rows=rows), fh, indent=1)
    _long_table(rows, revolutions)


def _long_table(rows, revolutions):
    """table_long_record*.md from the rows of long_record*.json."""
    lines = [f"| observable ({revolutions:,.0f} revolutions) | samples | default `nolds-sc lyap` (nats/s) | "
             "dim, tau | seconds |", "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['record']} | {r['samples']:,} | {_answer(r)} | {r['dim']}, {r['tau']} | "
                     f"{r['seconds']} |")
    with open(os.path.join(HERE, f"table_long_record{POINT['suffix']}.md"), "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")


def _figure(rows):
    """Left: the room against the record length; right: what the default call's members
    (Rosenstein, Kantz, the spectrum's lambda_1, Rosenstein one dimension higher) gave, each with
    its 95 % interval, against the model's exponent (the default call reported none of them)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    revs = np.array([r["revolutions"] for r in rows], float)
    room = np.array([r["room_nats"] for r in rows])
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.4), layout="constrained")
    ax.semilogx(revs, room, "o-", label="measured room, x_C5 at 125 Hz")
    slope, icpt = np.polyfit(np.log10(revs), room, 1)
    ext = np.logspace(3, 6, 50)
    ax.semilogx(ext, icpt + slope * np.log10(ext), "--", color="C0", alpha=0.6,
                label=f"fit: {slope:.2f} nats per decade")
    d_flow = POINT["d_flow"]
    ax.semilogx(ext, room[0] + math.log(10) / d_flow * np.log10(ext / revs[0]), ":", color="C1",
                label=f"N^(-1/D), D = {d_flow} (the model's spectrum)")
    ax.axhline(3.0, color="0.5", lw=0.8)
    ax.text(1.1e3, 3.05, "about 3 nats: a straight part of ~2 nats after the transient", fontsize=8)
    for r in rows:
        ax.annotate("none" if r["exponent"] is None else f"{r['exponent']:.2f}",
                    (r["revolutions"], r["room_nats"]), textcoords="offset points",
                    xytext=(0, -14), ha="center", fontsize=8)
    ax.set_xlabel("record length [crank revolutions]")
    ax.set_ylabel("room: ln(deflection / NN distance) [nats]")
    ax.set_title("how far a separation can grow (the default answer below each point)", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, loc="lower right")
    shift = {"rosenstein": 0.94, "kantz": 0.98, "spectrum": 1.02, "rosenstein_dim+1": 1.06}
    for k, (name, f) in enumerate(shift.items()):
        pts = [(r["revolutions"] * f, m["exponent"], m["ci95"]) for r in rows
               for m in (r.get("members") or []) if m["name"] == name and m["exponent"] is not None]
        if pts:
            xs, ys, cis = zip(*pts)
            lo = [y - (c[0] if c[0] is not None else y) for y, c in zip(ys, cis)]
            hi = [(c[1] if c[1] is not None else y) - y for y, c in zip(ys, cis)]
            bx.errorbar(xs, ys, yerr=[lo, hi], fmt="os^v"[k], color=f"C{k}", capsize=3, label=name)
    bx.axhline(POINT["truth"], color="k", lw=1, label=f"model {POINT['truth']} nats/s (sc-sim lyap)")
    bx.set_xscale("log")
    bx.set_xlabel("record length [crank revolutions]")
    bx.set_ylabel("exponent [nats/s], 95 % interval")
    bx.set_title("what the default call's members gave (it reported none); Kantz and the "
                 "spectrum\nread the first 2x10^5 samples (CROSS_CHECK_MAX_SAMPLES)", fontsize=9)
    bx.grid(alpha=0.3, which="both")
    bx.legend(fontsize=8)
    name = {"aluminum": "aluminium", "steel": "steel"}[POINT["material"]]
    fig.suptitle(f"{name}, omega0 = {POINT['omega0']:g} rad/s: default nolds-sc lyap on x_C5 "
                 f"at 125 Hz against the record length", fontsize=10)
    tag = f"{POINT['material']}{POINT['omega0']:g}"
    fig.savefig(os.path.join(HERE, f"fig9_convergence_{tag}.png"), dpi=110)
    print(f"wrote convergence{POINT['suffix']}.json, table_convergence{POINT['suffix']}.md, "
          f"fig9_convergence_{tag}.png")


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cache", nargs="?", help=".npz cache of the simulated record (resumable)")
    ap.add_argument("--point", default="aluminum:25", choices=[f"{m}:{w:g}" for m, w in POINTS])
    ap.add_argument("--revolutions", type=int, default=REVOLUTIONS[-1],
                    help="the longest record (default 10^5 revolutions)")
    ap.add_argument("--lengths-only", action="store_true",
                    help="skip the other observables of the whole record (table_long_record*.md)")
    a = ap.parse_args()
    m, w = a.point.split(":")
    main(a.cache, (m, float(w)), others=not a.lengths_only, longest=a.revolutions)

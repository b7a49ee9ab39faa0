"""Does a strain-gauge record of link 5 determine the model's exponent? (docs/reproduction.md,
"What record determines the exponent"; issue #15.)

    python docs/reproduction/strain.py        # ~15 min on 2 cores -> strain.json, table_strain.md

The simulator's `bend_c5_rad` column is the bending of link 5 (the mean spring angle at its two
end joints), what a strain gauge on the link would record up to a constant factor. Records:
steel and aluminium at omega0 = 25 rad/s (aluminium 25 has the lowest attractor dimension of
the six paper points), 1000 revolutions at 1 kHz, and aluminium 25 over 10^4 revolutions at
500 Hz. Each is analysed as a rig would: sampled at 125-500 Hz, raw or after an anti-alias
low-pass (8th-order Butterworth, zero phase; the second bending mode at 251 Hz otherwise
aliases), and once per crank revolution (theta1 = 0.3 rad mod 2 pi, the low-passed bending
interpolated at the crossing, analysed as a map). Every analysis is the default
`nolds-sc lyap FILE --column C --json`, run as a user would run it.
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, ROOT)
#: the model's exponent at these points (docs/reproduction/ground_truth_8000.csv, 8000 revolutions)
TRUTH = {("steel", 25.0): 1.574, ("aluminum", 25.0): 1.124}
SECTION_PHASE = 0.3


def _simulate(material, omega, revolutions, dt_out):
    import sim

    p = sim.preset(material, omega)
    period = 2 * math.pi / omega
    transient = math.ceil(100 * period / dt_out) * dt_out
    t_end = transient + revolutions * 1.04 * period  # the crank runs a few % below omega0
    t0 = time.perf_counter()
    rec = sim.simulate(p, t_end=t_end, dt_out=dt_out, transient=transient)
    return rec, time.perf_counter() - t0


def _lowpass(x, fc, fs):
    from scipy.signal import butter, sosfiltfilt

    return sosfiltfilt(butter(8, fc, fs=fs, output="sos"), x)


def _section(theta, x, t):
    """x interpolated where theta passes SECTION_PHASE + 2 pi k, and the mean time between."""
    k = np.floor((theta - SECTION_PHASE) / (2 * np.pi))
    i = np.flatnonzero(np.diff(k) > 0)
    frac = ((k[i + 1] * 2 * np.pi + SECTION_PHASE) - theta[i]) / (theta[i + 1] - theta[i])
    return x[i] + frac * (x[i + 1] - x[i]), float(np.mean(np.diff(t[i] + frac * (t[i + 1] - t[i]))))


def default_lyap(values, dt, column=None, fmt="%.10g"):
    """The default `nolds-sc lyap --json` on a record, run as a user runs it -> (envelope or
    None, stderr tail or None, seconds): `values` one column named `column`, or a dict of
    columns analysed together. Also used by convergence.py and section_length.py."""
    cols = values if isinstance(values, dict) else {column: values}
    names = list(cols)
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "record.csv")
        np.savetxt(path, np.column_stack([np.asarray(cols[c]) for c in names]), fmt=fmt,
                   delimiter=",", header=",".join(names), comments="")
        t0 = time.perf_counter()
        out = subprocess.run([sys.executable, "-m", "nolds_sc", "lyap", path, "--column",
                              ",".join(names), "--dt", repr(dt), "--json"], capture_output=True,
                             text=True, cwd=ROOT)
        secs = time.perf_counter() - t0
    if out.returncode != 0:
        return None, out.stderr.strip()[-300:], secs
    return json.loads(out.stdout), None, secs


def _lyap(values, dt, label):
    """`default_lyap` on the bending record -> summary dict."""
    env, err, secs = default_lyap(values, dt, "bend")
    if err is not None:
        return dict(record=label, n=len(values), error=err, seconds=secs)
    r = env["result"]
    ex = r.get("exponent")
    return dict(record=label, n=len(values), dt=dt, exponent=ex, ci95=r.get("ci95"),
                divergence=r.get("divergence"), dim=r["params"].get("dim"),
                tau=r["params"].get("tau"), aggregate=r["params"].get("aggregate"),
                noise=r["params"].get("noise_fraction"),
                warnings=[w[:200] for w in env.get("warnings", [])][:3], seconds=round(secs, 1))


def main():
    rows = []
    for material, revs, dt_out in (("steel", 1000, 1e-3), ("aluminum", 1000, 1e-3),
                                   ("aluminum", 10_000, 2e-3)):
        rec, wall = _simulate(material, 25.0, revs, dt_out)
        fs = 1.0 / dt_out
        b = np.asarray(rec.bend_c5_rad)
        tag = f"{material} 25, {revs} rev"
        print(f"{tag}: simulated {len(b)} samples in {wall:.0f} s", flush=True)
        jobs = []
        if revs == 1000:
            for rate in (125, 250, 500):
                step = int(round(fs / rate))
                jobs.append((b[::step], step * dt_out, f"{tag}, raw, {rate} Hz"))
            step = int(round(fs / 250))
            jobs.append((_lowpass(b, 60, fs)[::step], step * dt_out, f"{tag}, low-pass 60 Hz, 250 Hz"))
        else:
            step = int(round(fs / 125))
            jobs.append((_lowpass(b, 40, fs)[::step], step * dt_out, f"{tag}, low-pass 40 Hz, 125 Hz"))
            sec, period = _section(np.asarray(rec.theta1_rad), _lowpass(b, 60, fs), np.asarray(rec.t_s))
            jobs.append((sec, period, f"{tag}, once per revolution (theta1 = {SECTION_PHASE} rad)"))
        for values, dt, label in jobs:
            row = _lyap(values, dt, label)
            row.update(material=material, truth=TRUTH[(material, 25.0)], simulated_s=round(wall))
            rows.append(row)
            print(json.dumps(row)[:400], flush=True)
    with open(os.path.join(HERE, "strain.json"), "w", encoding="utf-8") as fh:
        json.dump(rows, fh, indent=1)
    lines = ["| record | samples | default `nolds-sc lyap` | dim, tau | noise estimate | model (nats/s) | seconds |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            res = "error: " + r["error"]
        elif r["exponent"] is not None:
            res = f"{r['exponent']:.3g} [{r['ci95'][0]:.3g}, {r['ci95'][1]:.3g}] nats/s"
        else:
            res = f"none ({r['divergence']})"
        noise = "" if r.get("noise") is None else f"{100 * r['noise']:.1f} %"
        lines.append(f"| {r['record']} | {r['n']:,} | {res} | {r.get('dim')}, {r.get('tau')} | "
                     f"{noise} | {r['truth']} | {r['seconds']} |")
    with open(os.path.join(HERE, "table_strain.md"), "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")
    print("wrote strain.json, table_strain.md")


if __name__ == "__main__":
    main()

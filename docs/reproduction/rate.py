"""The sampling rate at every paper point (issue #15 item 2): one 1000-revolution record of x_C5
at 1 kHz per point, decimated exactly to 500, 250 and 125 Hz, each through the default
`nolds-sc lyap --json`.

    python docs/reproduction/rate.py [--point MATERIAL:OMEGA0 ...]   # about 4 min per point

Steel 25 was measured first, by hand (docs/reproduction.md, "A first measurement of the record
design"); this script repeats that design at any point. Writes rate.json and table_rate.md next
to this file; the records go to a temporary directory and are deleted.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
POINTS = [("aluminum", 25.0), ("aluminum", 30.0), ("aluminum", 35.0), ("steel", 25.0),
          ("steel", 30.0), ("steel", 35.0)]
#: the model's largest exponent (nats/s, `sc-sim lyap --renormalisations 8000`, data/README.md)
TRUTH = {("aluminum", 25.0): 1.124, ("aluminum", 30.0): 1.339, ("aluminum", 35.0): 2.620,
         ("steel", 25.0): 1.574, ("steel", 30.0): 2.500, ("steel", 35.0): 3.654}
TRANSIENT = {25.0: 26.0, 30.0: 21.0, 35.0: 18.0}  # s, as the shipped records (data/README.md)
DECIMATE = (1, 2, 4, 8)  # 1 kHz, 500, 250, 125 Hz


def _run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout


def point(material, omega0, tmp):
    t_end = TRANSIENT[omega0] + 1000 * 2 * math.pi / omega0
    src = os.path.join(tmp, f"{material}{omega0:g}.csv")
    t0 = time.perf_counter()
    _run(["sc-sim", "run", "--material", material, "--omega0", f"{omega0:g}", "--transient",
          f"{TRANSIENT[omega0]:g}", "--t-end", f"{t_end:.3f}", "--dt-out", "0.001", "--quiet",
          "--columns", "t_s,x_c5_m", "-o", src])
    sim_s = time.perf_counter() - t0
    with open(src, encoding="utf-8") as fh:
        head, *lines = fh.read().splitlines()
    rows = []
    for k in DECIMATE:
        path = os.path.join(tmp, f"{material}{omega0:g}_{k}.csv")
        with open(path, "w", encoding="utf-8") as fh:
            fh.write("\n".join([head] + lines[::k]) + "\n")
        t0 = time.perf_counter()
        env = json.loads(_run([sys.executable, "-m", "nolds_sc", "lyap", path, "--column",
                               "x_c5_m", "--json"]))
        r = env["result"]
        members = {m["name"]: m for m in (env["checks"].get("cross_check") or {}).get("members", [])}
        rows.append(dict(material=material, omega0=omega0, rate_hz=round(1000 / k),
                         samples=len(lines[::k]), exponent=r["exponent"], ci95=r["ci95"],
                         divergence=r["divergence"], dim=r["params"]["dim"],
                         tau=r["params"]["tau"], members=members, truth=TRUTH[(material, omega0)],
                         simulation_s=round(sim_s, 1), seconds=round(time.perf_counter() - t0, 1),
                         first_warning=(env["warnings"] or [None])[0]))
        print(json.dumps({k: v for k, v in rows[-1].items() if k != "members"})[:300], flush=True)
    return rows


def _cell(m):
    if m is None:
        return "not run"
    if m.get("exponent") is None:
        return f"none ({m.get('status')})"
    lo, hi = m["ci95"]
    return f"{m['exponent']:.2f} [{lo:.2f}, {hi:.2f}]"


def table(rows):
    lines = ["| point (model, nats/s) | rate | samples | default `nolds-sc lyap` | dim, tau | "
             "Kantz | spectrum lambda_1 | seconds |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ans = (f"{r['exponent']:.3g} [{r['ci95'][0]:.3g}, {r['ci95'][1]:.3g}]"
               if r["exponent"] is not None else f"none ({r['divergence']})")
        ms = r["members"]
        lines.append(f"| {r['material']} {r['omega0']:g} ({r['truth']:.3f}) | {r['rate_hz']} Hz | "
                     f"{r['samples']:,} | {ans} | {r['dim']}, {r['tau']} | "
                     f"{_cell(ms.get('kantz'))} | {_cell(ms.get('spectrum'))} | {r['seconds']} |")
    with open(os.path.join(HERE, "table_rate.md"), "w", encoding="utf-8") as fh:
        fh.write("\n".join(lines) + "\n")


def main(points):
    path = os.path.join(HERE, "rate.json")
    done = json.load(open(path, encoding="utf-8")) if os.path.exists(path) else []
    with tempfile.TemporaryDirectory() as tmp:
        for material, omega0 in points:
            done = [r for r in done if (r["material"], r["omega0"]) != (material, omega0)]
            done += point(material, omega0, tmp)
            done.sort(key=lambda r: (POINTS.index((r["material"], r["omega0"])), -r["rate_hz"]))
            with open(path, "w", encoding="utf-8") as fh:
                json.dump(done, fh, indent=1)
            table(done)
    print("wrote rate.json, table_rate.md")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--point", action="append", help="MATERIAL:OMEGA0 (default: all six)")
    a = ap.parse_args()
    pts = ([(p.split(":")[0], float(p.split(":")[1])) for p in a.point] if a.point else POINTS)
    main(pts)

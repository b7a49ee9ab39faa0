"""Kantz and Wolf as `nolds-sc lyap --method kantz|wolf` reports them, and the spectrum's lambda_1
as `nolds-sc lyapspec` does (the cross-check, `nolds_sc.consensus.declined`), replayed on the
stored validation corpus, by hand:

    python benchmarks/bench_checked.py            # ~10 s: a markdown table on stdout

No estimator runs again: the rows of benchmarks/corpus/results.csv are taken as the package
reports them (`page.recalibrate`: the calibrated systematic terms, the record-span rule), and
for each record the Kantz, the Wolf and the spectrum's number is passed, with the same record's
Rosenstein, Kantz and spectrum rows, to the function the CLI calls. The corpus ran every method on the
whole record of at most 10^5 samples on one automatic embedding, as the CLI's cross-check does
for records up to CROSS_CHECK_MAX_SAMPLES, so the replay is what the CLI gives.

Columns, per record length and noise level: the chaotic systems' numbers and the share whose
95 % interval holds the reference exponent, without the check and with it; the non-chaotic
systems' numbers with the interval above zero (a positive exponent the truth denies).
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

#: corpus method name -> the member name the consensus uses
_MEMBER = {"rosenstein": "rosenstein", "kantz": "kantz", "spectrum": "spectrum", "wolf": "wolf"}


def replay():
    """{(method, n, noise): [(chaotic, holds, positive, declined verdict or None)]}."""
    from benchmarks.corpus.page import chaotic, load_reference, read_results, recalibrate
    from nolds_sc.calibration import SYSTEMATIC
    from nolds_sc.consensus import declined

    ref = load_reference()
    raw = read_results()
    for r in raw:
        r["chaotic"] = chaotic(ref[r["system"]])
    groups = {}
    for r in recalibrate(raw, SYSTEMATIC):
        groups.setdefault((r["system"], r["n"], r["noise"], r["seed"]), {})[r["method"]] = r
    out = {}
    for (_, n, noise, _), rows in groups.items():
        members = [dict(name=_MEMBER[k], dim=v["dim"], exponent=v["exponent"],
                        ci95=(v["lo"], v["hi"]), status=v["divergence"] or "exponential")
                   for k, v in rows.items() if k in _MEMBER]
        for method in ("kantz", "wolf", "spectrum"):
            r = rows.get(method)
            if r is None or not math.isfinite(r["exponent"]):
                continue
            got = declined(members, name=method)
            out.setdefault((method, n, noise), []).append(
                (r["chaotic"], r["lo"] <= r["truth"] <= r["hi"], r["lo"] > 0,
                 got[0] if got else None))
    return out


def table(out) -> str:
    lines = ["| method | samples | noise | chaotic: numbers, interval holds the reference "
             "(no check) | with the check | declined of those that held / missed | "
             "non-chaotic: positive numbers (no check) | with the check |",
             "|---|---|---|---|---|---|---|---|"]
    total = {}
    for (method, n, noise), rows in sorted(out.items()):
        ch = [r for r in rows if r[0]]
        kept = [r for r in ch if r[3] is None]
        pos = [r for r in rows if not r[0] and r[2]]
        t = total.setdefault(method, [0, 0, 0, 0, 0, 0])
        t[0] += len(ch)
        t[1] += sum(r[1] for r in ch)
        t[2] += len(kept)
        t[3] += sum(r[1] for r in kept)
        t[4] += len(pos)
        t[5] += sum(r[3] is None for r in pos)
        lines.append(
            f"| {method} | {n:,} | {noise:.0%} | {len(ch)}, {_pct(ch)} | {len(kept)}, {_pct(kept)} "
            f"| {sum(r[1] for r in ch if r[3])} / {sum(not r[1] for r in ch if r[3])} | {len(pos)} "
            f"| {sum(r[3] is None for r in pos)} |")
    for method, t in total.items():
        lines.append(f"| {method}, all | | | {t[0]}, {t[1] / t[0]:.0%} | {t[2]}, {t[3] / t[2]:.0%} "
                     f"| {t[1] - t[3]} / {(t[0] - t[1]) - (t[2] - t[3])} | {t[4]} | {t[5]} |")
    return "\n".join(lines)


def _pct(rows):
    return f"{sum(r[1] for r in rows) / len(rows):.0%}" if rows else "-"


if __name__ == "__main__":
    print(table(replay()))

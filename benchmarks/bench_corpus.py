"""The validation corpus: reference exponents, the estimators on every record, docs/validation.md.

Run by hand (2 worker processes; the machine has 2 cores):

    python benchmarks/bench_corpus.py reference   # reference spectra -> benchmarks/corpus/reference.json (~15 min)
    python benchmarks/bench_corpus.py escapes     # mark systems whose long records escape (~3 min)
    python benchmarks/bench_corpus.py run         # every record x method -> benchmarks/corpus/results.csv
    python benchmarks/bench_corpus.py page        # tables -> docs/validation.md
    python benchmarks/bench_corpus.py run --only rosenstein --lengths 40000 --noise 0

Records (benchmarks/corpus/systems.py, System.record): the first coordinate; 10^4, 4x10^4 and
10^5 samples; flows at 25, 35, 50, 70 or 100 samples per mean period (assigned to the systems in
turn, the same for every length and noise level), maps every iterate; noise-free and with 1 %
and 5 % Gaussian white measurement noise (of the record's standard deviation).
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
CORPUS = ROOT / "benchmarks" / "corpus"
REFERENCE = CORPUS / "reference.json"
RESULTS = CORPUS / "results.csv"
SPP_CYCLE = (25, 35, 50, 70, 100)
LENGTHS = (10_000, 40_000, 100_000)
NOISE = (0.0, 0.01, 0.05)
#: a system counts as chaotic when its reference lambda_1 exceeds this many nats per mean
#: period (maps: per iteration) and its two halves agreed (converged)
CHAOS_MIN_PER_PERIOD = 0.01


def _reference_one(name):
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    from benchmarks.corpus.reference import reference_spectrum
    from benchmarks.corpus.systems import all_systems

    (s,) = all_systems([name])
    t0 = time.perf_counter()
    s.prepare()
    r = reference_spectrum(s)
    r.update(dim=int(s.x0.size), params=dict(zip(s.param_names, s.p.tolist())),
             x0=s.x0.tolist(), step=s.step, step_deviation=s.step_deviation,
             mean_period=s.mean_period, state=s.state.tolist(), time=s.time, scale=s.scale,
             citation=s.citation, total_seconds=round(time.perf_counter() - t0, 1))
    return r


def _escapes(name, r):
    """True when the longest record of the system (10^5 samples) leaves every bound from each of
    the first three starts: the equations have no bounded attractor there (HyperLu)."""
    import numpy as np

    s = _system_from_reference(name, r)
    flows = sorted(n for n, v in load_reference().items() if v["kind"] == "flow")
    spp = SPP_CYCLE[flows.index(name) % len(SPP_CYCLE)] if r["kind"] == "flow" else 1
    return all(not np.all(np.isfinite(s.record(max(LENGTHS), samples_per_period=spp,
                                                seed=seed)[0])) for seed in (1, 2, 3))


def cmd_escapes(args):
    """Mark the systems whose records escape to infinity (`escapes` in reference.json)."""
    ref = load_reference()
    for name, r in sorted(ref.items()):
        r["escapes"] = bool(_escapes(name, r))
        if r["escapes"]:
            print(f"{name}: records escape to infinity; not scored")
    REFERENCE.write_text(json.dumps(ref, indent=1, sort_keys=True))


def cmd_reference(args):
    from benchmarks.corpus.systems import all_systems

    old = json.loads(REFERENCE.read_text()) if REFERENCE.exists() else {}
    names = args.systems or [s.name for s in all_systems() if args.redo or s.name not in old]
    with ProcessPoolExecutor(args.workers) as pool:
        for r in pool.map(_reference_one, names):
            old[r["name"]] = r
            print(f"{r['name']:24s} lambda1 {r['exponents'][0]:+.5g} halves "
                  f"{r['first_half'][0]:+.4g}/{r['second_half'][0]:+.4g} "
                  f"periods {r['periods']} conv {r['converged']} KY {r['kaplan_yorke']:.3f} "
                  f"{r['total_seconds']} s", flush=True)
            REFERENCE.write_text(json.dumps(old, indent=1, sort_keys=True))


def load_reference():
    return json.loads(REFERENCE.read_text())


def chaotic(ref):
    per = ref["lambda_per_period"]
    return bool(ref["converged"] and per > CHAOS_MIN_PER_PERIOD and not ref.get("escapes"))


def _system_from_reference(name, ref):
    import numpy as np

    from benchmarks.corpus.systems import all_systems

    (s,) = all_systems([name])
    s.step, s.mean_period = ref["step"], ref["mean_period"]
    s.state, s.time, s.scale = np.array(ref["state"]), ref["time"], ref["scale"]
    return s


def records(ref, lengths, noises):
    """(name, n, spp, noise, seed) of every record, the main condition (4x10^4 samples, no
    noise) first, then the shorter, the noisy and the longer records, so that an interrupted
    run has the most important conditions complete."""
    # the rate of a flow is fixed by its place among all the corpus flows, whichever are run
    flows = sorted(n for n, r in load_reference().items() if r["kind"] == "flow")
    priority = [(40_000, 0.0), (10_000, 0.0), (40_000, 0.01), (40_000, 0.05), (100_000, 0.0)]
    conditions = sorted(((n, nz) for n in lengths for nz in noises),
                        key=lambda c: (priority.index(c) if c in priority else len(priority),
                                       c[0], c[1]))
    out = []
    for n, noise in conditions:
        for name, r in sorted(ref.items()):
            spp = SPP_CYCLE[flows.index(name) % len(SPP_CYCLE)] if r["kind"] == "flow" else 1
            out.append((name, n, spp, noise, 1))
    return out


def _run_one(task):
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    import numpy as np

    from benchmarks.corpus.evaluate import estimate, estimate_consensus

    (name, n, spp, noise, seed), methods, ref, shipped = task
    if not shipped:
        # raw intervals: the page adds the shipped systematic terms (`recalibrate`), so that
        # they can be measured from, and re-applied to, the same run
        from nolds_sc import calibration

        calibration.SYSTEMATIC.update({k: 0.0 for k in calibration.SYSTEMATIC})
    s = _system_from_reference(name, ref)
    # a few flows (HyperLu) escape to infinity from rare points of their attractor: such a
    # record is drawn again from the next start (97 mean periods later; recorded in `seed`)
    for attempt in range(20):
        x, dt = s.record(n, samples_per_period=spp, noise=noise, seed=seed)
        if np.all(np.isfinite(x)):
            break
        seed += 1
    rows, emb = [], None
    for m in methods:
        if m == "consensus":
            new, emb = estimate_consensus(x, dt, emb)
        else:
            row, emb = estimate(x, dt, m, emb)
            new = [row]
        for row in new:
            row.update(system=name, n=n, spp=spp, noise=noise, seed=seed, dt=dt,
                       truth=ref["exponents"][0], chaotic=chaotic(ref))
        rows.extend(new)
    return rows


METHOD_ORDER = ("consensus", "rosenstein", "kantz", "wolf", "spectrum", "rosenstein_d1", "kantz_d1")
FIELDS = ("system", "n", "spp", "noise", "seed", "dt", "method", "truth", "chaotic", "exponent",
          "lo", "hi", "divergence", "dim", "tau", "theiler", "n_warnings", "seconds", "reason")


def cmd_run(args):
    ref = load_reference()
    if args.systems:
        ref = {k: v for k, v in ref.items() if k in args.systems}
    # the consensus call also gives the rows of its members (Rosenstein, Kantz, the spectrum,
    # Rosenstein and Kantz one dimension higher)
    methods = args.only or ["consensus", "wolf"]
    tasks = [(rec, methods, ref[rec[0]], args.shipped)
             for rec in records(ref, args.lengths, args.noise)]
    out = Path(args.out)
    done = set()
    if args.resume and out.exists():
        done = {(r["system"], r["n"], r["noise"], r["seed"]) for r in read_results(out)}
        tasks = [t for t in tasks if (t[0][0], t[0][1], t[0][3], t[0][4]) not in done]
    t0 = time.perf_counter()
    with open(out, "a" if done else "w", newline="") as fh, ProcessPoolExecutor(args.workers) as pool:
        w = csv.DictWriter(fh, FIELDS, extrasaction="ignore")
        if not done:
            w.writeheader()
        for i, rows in enumerate(pool.map(_run_one, tasks, chunksize=1)):
            for row in rows:
                w.writerow(row)
            fh.flush()
            if (i + 1) % 20 == 0:
                print(f"{i + 1}/{len(tasks)} records, {time.perf_counter() - t0:.0f} s", flush=True)
    print(f"{len(tasks)} records in {time.perf_counter() - t0:.0f} s -> {out}")


def read_results(path=RESULTS):
    rows = []
    with open(path) as fh:
        for r in csv.DictReader(fh):
            for k in ("n", "spp", "seed", "dim", "tau", "theiler", "n_warnings"):
                r[k] = int(r[k])
            for k in ("noise", "dt", "truth", "exponent", "lo", "hi", "seconds"):
                r[k] = float(r[k]) if r[k] not in ("", "nan") else math.nan
            r["chaotic"] = r["chaotic"] == "True"
            rows.append(r)
    return rows


def summary_table(rows, methods, lengths, noises):
    from benchmarks.corpus.evaluate import score

    lines = ["| method | N | noise | chaotic records | with a number | median abs. error | within 10 % | "
             "within 25 % | off > 2x | truth in ci95 |", "|---|---|---|---|---|---|---|---|---|---|"]
    for m in methods:
        for n in lengths:
            for nz in noises:
                sel = [r for r in rows if r["method"] == m and r["n"] == n and r["noise"] == nz
                       and r["chaotic"]]
                if not sel:
                    continue
                s = score(sel)
                if s["numbers"] == 0:
                    lines.append(f"| {m} | {n:,} | {nz:.0%} | {s['records']} | 0 | | | | | |")
                    continue
                lines.append(
                    f"| {m} | {n:,} | {nz:.0%} | {s['records']} | {s['numbers']} "
                    f"({s['numbers'] / s['records']:.0%}) | {s['median_abs_error']:.1%} | "
                    f"{s['within10']:.0%} | {s['within25']:.0%} | {s['off2x']:.0%} | "
                    f"{s['coverage']:.0%} |")
    return "\n".join(lines)


def calibration_table(rows, methods):
    """Coverage of the intervals scaled to other nominal levels (half-widths x z_p / 1.96), per
    method and condition."""
    levels = ((0.5, 0.674), (0.8, 1.282), (0.95, 1.96))
    lines = ["| method | N | noise | records with a number | "
             + " | ".join(f"nominal {p:.0%}" for p, _ in levels) + " |",
             "|---|---|---|---|" + "---|" * len(levels)]
    conds = sorted({(r["n"], r["noise"]) for r in rows})
    for m in methods:
        for n, nz in conds:
            sel = [r for r in rows if r["method"] == m and r["chaotic"] and r["n"] == n
                   and r["noise"] == nz and all(math.isfinite(r[k]) for k in ("exponent", "lo", "hi"))]
            if not sel:
                continue
            cells = []
            for _, z in levels:
                f = z / 1.96
                hit = [r["exponent"] - f * (r["exponent"] - r["lo"]) <= r["truth"]
                       <= r["exponent"] + f * (r["hi"] - r["exponent"]) for r in sel]
                cells.append(f"{sum(hit) / len(hit):.0%}")
            lines.append(f"| {m} | {n:,} | {nz:.0%} | {len(sel)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _fmt(v, digits=3):
    return "–" if not math.isfinite(v) else f"{v:.{digits}g}"


def reference_table(ref):
    lines = ["| system | kind | dim | lambda_1 | lambda_2 | Kaplan-Yorke | mean period | "
             "lambda_1 per mean period | halves | run (periods) | chaotic |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in sorted(ref.items(), key=lambda kv: (kv[1]["kind"], kv[0])):
        lam = r["exponents"]
        lines.append(
            f"| {name} | {r['kind']} | {r['dim']} | {lam[0]:.4g} | "
            f"{_fmt(lam[1], 3) if len(lam) > 1 else '–'} | {r['kaplan_yorke']:.3f} | "
            f"{r['mean_period']:.4g} | {r['lambda_per_period']:.3g} | "
            f"{r['first_half'][0]:.4g} / {r['second_half'][0]:.4g} | {r['periods']} | "
            f"{'yes' if chaotic(r) else 'no (escapes)' if r.get('escapes') else 'no' if r['converged'] else 'no (not converged)'} |")
    return "\n".join(lines)


def per_system_table(rows, methods, n, noise):
    by = {}
    for r in rows:
        if r["n"] == n and r["noise"] == noise:
            by.setdefault(r["system"], {})[r["method"]] = r
    lines = ["| system | truth | dim, tau | " + " | ".join(methods) + " |",
             "|---|---|---|" + "---|" * len(methods)]
    for name in sorted(by):
        rs = by[name]
        any_r = next(iter(rs.values()))
        cells = []
        for m in methods:
            r = rs.get(m)
            if r is None:
                cells.append("")
            elif not math.isfinite(r["exponent"]):
                why = r["divergence"] or r["reason"].split(":")[0][:30]
                cells.append(f"n.d. ({why})")
            elif not r["chaotic"]:  # a negative control: no relative error to a ~0 reference
                cells.append(f"{r['exponent']:.3g} [{r['lo']:.3g}, {r['hi']:.3g}]")
            else:
                inside = r["lo"] <= r["truth"] <= r["hi"]
                err = (r["exponent"] - r["truth"]) / r["truth"] if r["truth"] else math.nan
                cells.append(f"{r['exponent']:.3g} [{r['lo']:.3g}, {r['hi']:.3g}] "
                             f"{err:+.0%}{'' if inside else ' **x**'}")
        tag = "" if any_r["chaotic"] else " (not scored)"
        lines.append(f"| {name}{tag} | {any_r['truth']:.3g} | {any_r['dim']}, {any_r['tau']} | "
                     + " | ".join(cells) + " |")
    return "\n".join(lines)


def moved_table(before, after, methods):
    """Per method, on the records both runs hold: numbers, median error, coverage before/after."""
    from benchmarks.corpus.evaluate import score

    key = lambda r: (r["system"], r["n"], r["noise"], r["method"])  # noqa: E731
    b = {key(r): r for r in before if r["chaotic"]}
    a = {key(r): r for r in after if r["chaotic"]}
    common = sorted(set(a) & set(b))
    lines = ["| method | records | numbers before -> after | median abs. error | within 10 % | "
             "truth in ci95 |", "|---|---|---|---|---|---|"]
    for m in methods:
        ks = [k for k in common if k[3] == m]
        if not ks:
            continue
        sb, sa = score([b[k] for k in ks]), score([a[k] for k in ks])
        f = lambda s, k, p=True: (f"{s[k]:.0%}" if p else str(s[k])) if k in s else "–"  # noqa: E731
        lines.append(f"| {m} | {len(ks)} | {sb['numbers']} -> {sa['numbers']} | "
                     f"{f(sb, 'median_abs_error')} -> {f(sa, 'median_abs_error')} | "
                     f"{f(sb, 'within10')} -> {f(sa, 'within10')} | "
                     f"{f(sb, 'coverage')} -> {f(sa, 'coverage')} |")
    return "\n".join(lines)


PAGE_HEAD = """# Validation on published systems the estimators were never tuned on

<!-- generated by `python benchmarks/bench_corpus.py page`; edit benchmarks/bench_corpus.py or
benchmarks/corpus/validation_tail.md instead -->

Every accuracy figure before this page came from four classical systems (Hénon, logistic,
Lorenz, Rössler), the ones the estimators were developed on. This page measures them on
{n_sys} other systems ({n_flows} flows, {n_maps} maps), {n_chaotic} of them chaotic, as a user
would meet them: one coordinate, recorded at an arbitrary rate, everything chosen
automatically (`nolds-sc lyap FILE --column x [--method M]`).

**The corpus** (`benchmarks/corpus/`). Flows: the equations and parameters of the dysts
collection (W. Gilpin, "Chaos as an interpretable benchmark for forecasting and data-driven
modelling", NeurIPS Datasets and Benchmarks 2021), only the systems at even 0-based positions of
its alphabetically sorted names (the odd positions are held out for an independent check of
this work; the four delay equations among the even ones are left out); equations written anew
in `flows.py` and checked against the collection's own vector fields at 44 states per system (largest relative difference 7e-14). Maps
(`maps.py`): Hénon, Lozi, Ikeda, Tinkerbell, Holmes' Duffing map, Burgers, delayed logistic,
logistic (r = 4 and 3.9), sine and tent maps at the parameters of J. C. Sprott, *Chaos and
Time-Series Analysis* (2003), Appendix A.

**The reference exponents** are computed here from the equations (`reference.py`), not taken
from the collection's metadata: Benettin/QR on the variational equations (directional
derivatives by central differences), RK4 with the step at which one mean period integrated with
h and h/2 agrees to 1e-6 of the attractor size, run on the attractor and doubled until the two
halves' lambda_1 agree within 2 % (or 2e-3 nats per mean period). Checks (tests/test_corpus.py):
the tent map's ln 1.99 and the logistic map's ln 2 exactly, Hénon 0.4193 (Sprott 0.41922) with
exponent sum ln 0.3, Lorenz 0.905 (Sprott 0.9056) with exponent sum -(sigma + 1 + beta).

**The records**: the first coordinate, 10^4, 4x10^4 and 10^5 samples; flows at 25, 35, 50, 70
or 100 samples per mean period (the power-weighted mean period of the first coordinate,
`nolds_sc.theiler.mean_period`; assigned to the flows in turn), maps every iterate; noise-free
and with 1 % and 5 % Gaussian white measurement noise (of the record's standard deviation).

**The methods**: `consensus` (`nolds-sc lyap --method consensus`, `nolds_sc.lyap_consensus`),
and its members, each as it runs alone: `rosenstein` (the `nolds-sc lyap` default), `kantz`,
`spectrum` (lambda_1 of `nolds-sc lyapspec`, NaN when flagged spurious), `rosenstein_d1` and
`kantz_d1` (the same one embedding dimension higher); `wolf` (`--method wolf`). "n.d." means
the estimator reported NaN (not determined) and says why. The systematic terms of
`nolds_sc/calibration.py` in force: {systematic}.
"""

MOVED_TEXT = """Before: the estimators as they were before this work (the same records, run with the
previous commit); after: the scaling region searched only after the embedding window, flat
curves shorter than 20 mean periods not determined, before the systematic term (which only
widens intervals).
"""

PER_SYSTEM_TEXT = """Each cell: estimate [95 % interval] and its error against the reference;
**x** marks an interval that misses the reference; n.d. (reason) a NaN. Systems marked "not
scored" are not chaotic, escape, or have no converged reference (see the last table): their
cells show the estimate and interval only.
"""

REFERENCE_TEXT = """`halves`: lambda_1 of the two halves of the run; `chaotic`: converged and
lambda_1 above 0.01 nats per mean period (maps: per iteration), and its records stay bounded.
Systems that are not chaotic, whose reference did not converge within the time budget, or whose
records escape to infinity are not scored: what the estimators report for them is listed in the
per-system tables (for the non-chaotic ones, a negative control).
"""

_BASE = {"rosenstein_d1": "rosenstein", "kantz_d1": "kantz"}


def robust_spread(rows, method):
    """(1.4826 x median |ln(estimate / reference)|, count) over the chaotic records with a
    positive number: the relative systematic error that `nolds_sc.calibration` holds."""
    import numpy as np

    v = [math.log(r["exponent"] / r["truth"]) for r in rows
         if r["method"] == method and r["chaotic"] and math.isfinite(r["exponent"])
         and r["exponent"] > 0]
    return (1.4826 * float(np.median(np.abs(v))) if v else math.nan), len(v)


def recalibrate(rows, systematic):
    """The rows as the package reports them with the systematic terms `systematic` (a dict like
    `nolds_sc.calibration.SYSTEMATIC`): member intervals widened (`calibration.widen`'s formula),
    and the consensus decided again from the widened members (`consensus._decide`). The raw
    rows must come from a run with the terms at zero (`results.csv` records which)."""
    from nolds_sc.consensus import CONSENSUS_RTOL, _decide

    from benchmarks.corpus.evaluate import MEMBER_METHOD

    inv = {v: k for k, v in MEMBER_METHOD.items()}
    out, groups = [], {}
    for r in rows:
        rel = systematic.get(_BASE.get(r["method"], r["method"]), 0.0)
        r = dict(r)
        if rel > 0 and all(math.isfinite(r[k]) for k in ("exponent", "lo", "hi")):
            add = 1.96 * rel * abs(r["exponent"])
            r["lo"] = r["exponent"] - math.hypot(max(r["exponent"] - r["lo"], 0.0), add)
            r["hi"] = r["exponent"] + math.hypot(max(r["hi"] - r["exponent"], 0.0), add)
        if r["method"] != "consensus":
            out.append(r)
        groups.setdefault((r["system"], r["n"], r["noise"], r["seed"]), {})[r["method"]] = r
    for key, m in groups.items():
        if "consensus" not in m:
            continue
        members = {inv[k]: dict(name=inv[k], dim=v["dim"], exponent=v["exponent"],
                                ci95=(v["lo"], v["hi"]), status=v["divergence"])
                   for k, v in m.items() if k in inv}
        est, (lo, hi), reason, _ = _decide(members, CONSENSUS_RTOL)
        out.append(dict(m["consensus"], exponent=est, lo=lo, hi=hi,
                        divergence="determined" if math.isfinite(est) else "not determined",
                        reason=reason[:300]))
    return out


def split_coverage(rows, methods):
    """Out-of-sample check of the calibration: the systems split in two (alternately in
    alphabetical order); each half's records are scored with the spreads measured on the other."""
    names = sorted({r["system"] for r in rows})
    half = {n: i % 2 for i, n in enumerate(names)}
    scored = []
    for h in (0, 1):
        # measured as the shipped terms are: on the other half's noise-free 10^4 and 4x10^4 records
        train = [r for r in rows if half[r["system"]] != h and r["noise"] == 0
                 and r["n"] in (10_000, 40_000)]
        test = [r for r in rows if half[r["system"]] == h]
        sys_ = {m: robust_spread(train, m)[0] for m in ("rosenstein", "kantz", "wolf", "spectrum")}
        scored += recalibrate(test, sys_)
    return scored


def cmd_calibrate(args):
    rows = read_results(args.results)
    for m in ("rosenstein", "kantz", "wolf", "spectrum"):
        s, n = robust_spread(rows, m)
        print(f"    {m!r}: {s:.3f},  # {n} records")


def cmd_page(args):
    from nolds_sc.calibration import SYSTEMATIC

    ref = load_reference()
    raw = read_results(args.results)
    for r in raw:  # the flags of the current table (e.g. `escapes`), not those at run time
        r["chaotic"] = chaotic(ref[r["system"]])
    rows = recalibrate(raw, SYSTEMATIC)
    methods = [m for m in METHOD_ORDER if any(r["method"] == m for r in rows)]
    lengths = sorted({r["n"] for r in rows})
    noises = sorted({r["noise"] for r in rows})
    parts = [PAGE_HEAD.format(n_sys=len(ref), n_chaotic=sum(chaotic(r) for r in ref.values()),
                              n_flows=sum(r["kind"] == "flow" for r in ref.values()),
                              n_maps=sum(r["kind"] == "map" for r in ref.values()),
                              systematic=", ".join(f"{k} {v:.3f}" for k, v in SYSTEMATIC.items())),
             "## Summary: every method, every condition\n",
             "Chaotic systems only (reference converged, lambda_1 above 0.01 nats per mean period). "
             "Intervals as the package reports them (with the calibrated systematic term).\n",
             summary_table(rows, methods, lengths, noises),
             "\n## Calibration: coverage against nominal\n",
             "The 95 % intervals scaled to 50 % and 80 % (half-widths x z_p / 1.96). With the "
             "shipped systematic terms (measured on the noise-free records of 10^4 and 4x10^4 "
             "samples of all the systems here, so in-sample for those two conditions):\n",
             calibration_table(rows, methods),
             "\nOut of sample (the systems split alternately in alphabetical order; each half "
             "scored with the terms measured on the other half's noise-free 10^4 and 4x10^4 "
             "records):\n",
             calibration_table(split_coverage(raw, methods), methods),
             "\nWithout the systematic term (the estimators' own intervals):\n",
             calibration_table(recalibrate(raw, {}), methods)]
    if args.before:
        before = read_results(args.before)
        for r in before:
            r["chaotic"] = chaotic(ref[r["system"]])
        parts += ["\n## What moved\n", MOVED_TEXT,
                  moved_table(before, recalibrate(raw, {}), methods)]
    for n in lengths:
        for nz in noises:
            if any(r["n"] == n and r["noise"] == nz for r in rows):
                parts += [f"\n## Per system: {n:,} samples, {nz:.0%} noise\n", PER_SYSTEM_TEXT,
                          per_system_table(rows, methods, n, nz)]
    parts += ["\n## The reference exponents\n", REFERENCE_TEXT, reference_table(ref)]
    out = ROOT / "docs" / "validation.md"
    tail = (ROOT / "benchmarks" / "corpus" / "validation_tail.md").read_text()
    out.write_text("\n".join(parts) + "\n\n" + tail)
    print(f"wrote {out}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    a = sub.add_parser("reference")
    a.add_argument("--systems", nargs="*")
    a.add_argument("--workers", type=int, default=2)
    a.add_argument("--redo", action="store_true", help="recompute systems already in the table")
    b = sub.add_parser("run")
    b.add_argument("--systems", nargs="*")
    b.add_argument("--only", nargs="*")
    b.add_argument("--lengths", nargs="*", type=int, default=list(LENGTHS))
    b.add_argument("--noise", nargs="*", type=float, default=list(NOISE))
    b.add_argument("--workers", type=int, default=2)
    b.add_argument("--out", default=str(RESULTS))
    b.add_argument("--shipped", action="store_true",
                   help="keep the package's systematic terms in the intervals (default: raw "
                        "intervals, to which `page` adds them)")
    b.add_argument("--resume", action="store_true",
                   help="append to --out, skipping the records it already holds")
    c = sub.add_parser("page")
    c.add_argument("--results", default=str(RESULTS))
    c.add_argument("--before", default=None,
                   help="results of an earlier run, for the 'what moved' table")
    sub.add_parser("escapes", help="mark the systems whose records escape to infinity")
    d = sub.add_parser("calibrate", help="print the systematic spreads for nolds_sc/calibration.py")
    d.add_argument("--results", default=str(RESULTS))
    args = ap.parse_args(argv)
    {"reference": cmd_reference, "run": cmd_run, "page": cmd_page, "calibrate": cmd_calibrate,
     "escapes": cmd_escapes}[args.cmd](args)


if __name__ == "__main__":
    main()

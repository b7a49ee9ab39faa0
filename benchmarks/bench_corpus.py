"""The validation corpus: reference exponents, the estimators on every record, docs/validation.md.

Run by hand (2 worker processes; the machine has 2 cores):

    python benchmarks/bench_corpus.py reference   # reference spectra -> benchmarks/corpus/reference.json (~15 min)
    python benchmarks/bench_corpus.py escapes     # mark systems whose long records escape (~3 min)
    python benchmarks/bench_corpus.py run         # every record x method -> benchmarks/corpus/results.csv
    python benchmarks/bench_corpus.py page        # tables -> docs/validation.md
    python benchmarks/bench_corpus.py run --only rosenstein --lengths 40000 --noise 0
    python benchmarks/bench_corpus.py annotate    # add the records' noise estimates to a table
                                                  # written before the estimators made them (~6 min)
    python benchmarks/bench_corpus.py rerun       # after a change to the automatic embedding: re-run
                                                  # only the records whose embedding changed (~14 min)
    python benchmarks/bench_corpus.py rerun --noise-below 0.01 --lengths 10000 40000
                                                  # after a change that acts only on records with a
                                                  # noise estimate below 1 % (Rosenstein's aggregate)
    python benchmarks/bench_corpus.py merge --from other.csv
                                                  # add a run of the methods a condition lacked
                                                  # (compared where the results hold a row)
    python benchmarks/bench_corpus.py rerun --errors
                                                  # after a change that acts only where an
                                                  # estimator raised (a row "error")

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

        calibration.SYSTEMATIC.update({k: (0.0, 0.0, 0.0) for k in calibration.SYSTEMATIC})
    s = _system_from_reference(name, ref)
    # a few flows (HyperLu) escape to infinity from rare points of their attractor: such a
    # record is drawn again from the next start (97 mean periods later; recorded in `seed`)
    for attempt in range(20):
        x, dt = s.record(n, samples_per_period=spp, noise=noise, seed=seed)
        if np.all(np.isfinite(x)):
            break
        seed += 1
    rows, emb = [], None
    noise_est = math.nan
    for m in methods:
        if m == "consensus":
            new, emb = estimate_consensus(x, dt, emb)
        else:
            row, emb = estimate(x, dt, m, emb)
            new = [row]
        if emb is not None and not math.isfinite(noise_est):
            noise_est = _noise_estimate(x, emb.theiler)
        for row in new:
            row.update(system=name, n=n, spp=spp, noise=noise, seed=seed, dt=dt,
                       truth=ref["exponents"][0], chaotic=chaotic(ref), noise_est=noise_est)
        rows.extend(new)
    return rows


def _noise_estimate(x, theiler):
    """The record's noise estimate as every estimator computes it (with the Theiler window of
    the automatic embedding, which the corpus passes to all of them)."""
    from nolds_sc.calibration import record_noise

    return record_noise(x, theiler)[0]


def _annotate_one(task):
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    import numpy as np

    (name, n, spp, noise, seed, theiler), ref = task
    s = _system_from_reference(name, ref)
    x, _ = s.record(n, samples_per_period=spp, noise=noise, seed=seed)
    return _noise_estimate(x, theiler) if np.all(np.isfinite(x)) and theiler >= 0 else math.nan


def cmd_annotate(args):
    """Add (or recompute) the `noise_est` column of a results table: each record drawn again
    (same system, length, rate, noise and seed) and its noise estimate computed with the Theiler
    window the run used."""
    ref = load_reference()
    path = Path(args.results)
    rows = read_results(path)
    keys = sorted({(r["system"], r["n"], r["spp"], r["noise"], r["seed"], r["theiler"])
                   for r in rows if r["dim"] > 0})
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        est = dict(zip(keys, pool.map(_annotate_one, [(k, ref[k[0]]) for k in keys], chunksize=4)))
    for r in rows:
        r["noise_est"] = est.get((r["system"], r["n"], r["spp"], r["noise"], r["seed"], r["theiler"]),
                                 math.nan)
    tmp = path.with_suffix(".tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    tmp.replace(path)
    print(f"{len(keys)} records annotated in {time.perf_counter() - t0:.0f} s -> {path}")


METHOD_ORDER = ("consensus", "default", "rosenstein", "kantz", "wolf", "spectrum", "rosenstein_d1", "kantz_d1")
FIELDS = ("system", "n", "spp", "noise", "seed", "dt", "method", "truth", "chaotic", "exponent",
          "lo", "hi", "divergence", "dim", "tau", "theiler", "n_warnings", "seconds", "reason",
          "noise_est")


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


def _embedding_of(key):
    """(key, (tau, dim)) of the automatic embedding of one record ((0, 0) when it fails)."""
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    import warnings

    from nolds_sc import choose_embedding

    name, n, spp, noise, seed = key
    s = _system_from_reference(name, load_reference()[name])
    x, _ = s.record(n, samples_per_period=spp, noise=noise, seed=seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            e = choose_embedding(x)
        except ValueError:
            return key, (0, 0)
    tau = e.tau if isinstance(e.tau, int) else max(e.tau)
    return key, (tau, e.dim)


def _write_results(path, *parts):
    """Write the row lists `parts` (dicts of FIELDS, in order) to the results table `path`, whole
    or not at all (a temporary file beside it, then a rename)."""
    tmp = Path(path).with_suffix(".tmp")
    with open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, FIELDS, extrasaction="ignore")
        w.writeheader()
        for rows in parts:
            w.writerows(rows)
    os.replace(tmp, path)


def cmd_rerun(args):
    """Re-run the records whose automatic embedding is no longer the one their rows in the table
    were computed with, and replace those rows (every other row stands: the estimators get the
    same input). Each record gets the methods its condition was run with."""
    rows = read_results(args.results)
    # a record's embedding as its rows hold it (the dim+1 rows hold one dimension more); a record
    # whose members failed may have only its consensus and Wolf rows
    stored = {}
    for r in rows:
        if not r["method"].endswith("_d1"):
            stored.setdefault((r["system"], r["n"], r["spp"], r["noise"], r["seed"]),
                              (r["tau"], r["dim"]))
    methods = {}
    for r in rows:
        methods.setdefault((r["n"], r["noise"]), set()).add(r["method"])
    if args.lengths:
        stored = {k: v for k, v in stored.items() if k[1] in args.lengths}
    if args.noise:
        stored = {k: v for k, v in stored.items() if k[3] in args.noise}
    if args.errors or args.divergence:
        # a change that acts only where an estimator raised before (the record's rows say
        # "error"), or only on curves of one verdict (e.g. "bounded"): every other record's rows
        # stand
        labels = set(args.divergence or ()) | ({"error"} if args.errors else set())
        bad = {(r["system"], r["n"], r["spp"], r["noise"], r["seed"]) for r in rows
               if r["divergence"] in labels}
        changed = [k for k in sorted(stored) if k in bad]
        print(f"{len(changed)} of {len(stored)} records have a row with divergence "
              f"{' or '.join(sorted(labels))}", flush=True)
    elif args.noise_below is not None:
        # a change that acts only on records whose noise estimate is below a level (Rosenstein's
        # aggregate="auto"): the estimate stored with the rows is the one the estimators compute
        est = {(r["system"], r["n"], r["spp"], r["noise"], r["seed"]): r["noise_est"] for r in rows}
        changed = [k for k in sorted(stored) if not est[k] >= args.noise_below]
        print(f"{len(changed)} of {len(stored)} records have a noise estimate below "
              f"{args.noise_below} (or none)", flush=True)
    else:
        with ProcessPoolExecutor(args.workers) as pool:
            changed = [key for key, emb in pool.map(_embedding_of, sorted(stored), chunksize=1)
                       if emb != stored[key]]
        print(f"{len(changed)} of {len(stored)} records have a new embedding", flush=True)
    ref = load_reference()
    tasks = []
    for name, n, spp, noise, _ in changed:
        got = methods[(n, noise)]
        run = ["consensus", "wolf"] if "consensus" in got else sorted(got - {"default"})
        # seed 1, as `run` draws it (it redraws an escaping record itself)
        tasks.append(((name, n, spp, noise, 1), run, ref[name], False))
    new = []
    with ProcessPoolExecutor(args.workers) as pool:
        for out in pool.map(_run_one, tasks, chunksize=1):
            new.extend(out)
            print(f"{out[0]['system']} {out[0]['n']} {out[0]['noise']}", flush=True)
    done = {(r["system"], r["n"], r["noise"]) for r in new}
    with open(args.results) as fh:
        old = [r for r in csv.DictReader(fh)
               if (r["system"], int(r["n"]), float(r["noise"])) not in done]
    _write_results(args.results, old, new)
    print(f"{len(changed)} records re-run: {len(old)} rows kept, {len(new)} new -> {args.results}")


def cmd_merge(args):
    """Add the rows of another run (`--from`, e.g. the methods a condition lacked, run into a
    file of their own) to the results: a (record, method) row the results lack is added; one
    they hold is kept, and compared with the new run's: any difference in the estimate, the
    interval or the verdict is listed (the same code on the same record must give the same
    row, so a difference is drift)."""
    rows = read_results(args.results)
    new = read_results(args.source)

    def key(r):
        return (r["system"], r["n"], r["noise"], r["seed"], r["method"])

    def differ(a, b, rtol):
        if isinstance(a, float) and isinstance(b, float):
            if math.isnan(a) or math.isnan(b):
                return not (math.isnan(a) and math.isnan(b))
            return abs(a - b) > rtol * max(abs(a), abs(b))
        return a != b

    have = {key(r): r for r in rows}
    added, same, rounding, drift = [], 0, 0, []
    fields = ("exponent", "lo", "hi", "divergence", "dim", "tau", "theiler")
    for r in new:
        old = have.get(key(r))
        if old is None:
            added.append(r)
        elif not any(differ(old[f], r[f], 0.0) for f in fields):
            same += 1
        elif not any(differ(old[f], r[f], 1e-9) for f in fields):
            rounding += 1  # the last digits of a floating-point sum (BLAS threads, order)
        else:
            drift.append((key(r), {f: (old[f], r[f]) for f in fields if differ(old[f], r[f], 1e-9)}))
    print(f"{len(new)} rows in {args.source}: {len(added)} added; of those already held, {same} "
          f"identical, {rounding} within 1e-9 relative (rounding), {len(drift)} different")
    for k, d in drift:
        print("  differs:", k, d)
    if args.dry_run:
        return
    with open(args.results) as fh:
        old_text = list(csv.DictReader(fh))
    with open(args.source) as fh:
        add_keys = {key(r) for r in added}
        add_text = [r for r, parsed in zip(csv.DictReader(fh), new) if key(parsed) in add_keys]
    _write_results(args.results, old_text, add_text)
    print(f"-> {args.results}: {len(old_text)} rows kept, {len(add_text)} added")


def read_results(path=RESULTS):
    rows = []
    with open(path) as fh:
        for r in csv.DictReader(fh):
            for k in ("n", "spp", "seed", "dim", "tau", "theiler", "n_warnings"):
                r[k] = int(r[k])
            for k in ("noise", "dt", "truth", "exponent", "lo", "hi", "seconds", "noise_est"):
                v = r.get(k)
                r[k] = float(v) if v not in (None, "", "nan") else math.nan
            r["chaotic"] = r["chaotic"] == "True"
            rows.append(r)
    return rows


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
    e = sub.add_parser("annotate", help="add the records' noise estimates to a results table")
    e.add_argument("--results", default=str(RESULTS))
    e.add_argument("--workers", type=int, default=2)
    d = sub.add_parser("calibrate", help="print the systematic spreads for nolds_sc/calibration.py")
    d.add_argument("--results", default=str(RESULTS))
    f = sub.add_parser("rerun", help="re-run the records whose automatic embedding changed "
                       "(or, with --noise-below, whose noise estimate is below a level)")
    f.add_argument("--results", default=str(RESULTS))
    f.add_argument("--workers", type=int, default=2)
    f.add_argument("--lengths", nargs="*", type=int, default=None,
                   help="only records of these lengths")
    f.add_argument("--noise", nargs="*", type=float, default=None,
                   help="only records of these noise levels")
    f.add_argument("--noise-below", type=float, default=None,
                   help="re-run the records whose stored noise estimate is below this (or "
                   "missing) instead of those with a new embedding")
    f.add_argument("--errors", action="store_true",
                   help="re-run the records with a row that raised (divergence 'error') instead "
                   "of those with a new embedding")
    f.add_argument("--divergence", nargs="*", default=None, metavar="LABEL",
                   help="re-run the records with a row of one of these verdicts (e.g. bounded: "
                   "after a change to what a bounded curve reports) instead of those with a new "
                   "embedding")
    g = sub.add_parser("merge", help="add another run's rows (methods a condition lacked) to "
                       "the results; rows already held are compared, not replaced")
    g.add_argument("--results", default=str(RESULTS))
    g.add_argument("--from", dest="source", required=True, help="the other run's table")
    g.add_argument("--dry-run", action="store_true", help="compare and count, write nothing")
    args = ap.parse_args(argv)
    from benchmarks.corpus import page  # the tables and the page

    {"reference": cmd_reference, "run": cmd_run, "page": page.cmd_page,
     "calibrate": page.cmd_calibrate, "escapes": cmd_escapes, "annotate": cmd_annotate,
     "rerun": cmd_rerun, "merge": cmd_merge}[args.cmd](args)


if __name__ == "__main__":
    main()

"""Several files in one command: the parallel runner, the table rows, the CSV/HTML tables."""
from __future__ import annotations

import argparse
import io as _io
import json
import os
import sys

from .common import CLIError, _fmt, _tau_text
from .output import _write_all


def _batch_one(args):
    """Run one file's command in a worker; a user-facing error becomes {"file", "error"}."""
    try:
        return args.func(args)
    except (CLIError, ValueError, TypeError, OSError) as exc:
        return {"file": args.file, "error": str(exc) or exc.__class__.__name__}


def _lyap_row(path, env) -> dict:
    """One file's table row, from its --json envelope (docs/cli.md)."""
    r, sel = env["result"], env["selection"]
    emb = sel.get("embedding") or {}
    lo, hi = r.get("ci95") or (None, None)
    # the consensus has no curve of its own: its Rosenstein member's curve and fit
    curve = (r.get("rosenstein") or {}) if r.get("method") == "consensus" else r
    row = {"file": path, "method": r.get("method"), "exponent": r.get("exponent"),
           "ci95_low": lo, "ci95_high": hi, "exponent_bits": r.get("exponent_bits"),
           "exponent_per_sample": r.get("exponent_per_sample"), "dim": emb.get("dim"),
           "tau": _tau_text(emb.get("tau")), "theiler": emb.get("theiler"), "dt": sel.get("dt"),
           "divergence": curve.get("divergence"), "r2": (curve.get("fit") or {}).get("r2"),
           "n_references": curve.get("n_references"), "n_evolutions": curve.get("n_evolutions"),
           "n_warnings": len(env["warnings"]),
           "warnings": " | ".join(env["warnings"])}
    if "surrogates" in env["checks"]:
        row["surrogate_p"] = env["checks"]["surrogates"]["p_value"]
        row["surrogate_reject"] = env["checks"]["surrogates"]["reject"]
    return row


def _report_row(path, d) -> dict:
    ex = d.get("exponents", {})
    spec = d.get("spectrum", {})
    row = {"file": path, "output": d.get("output"), "column": d.get("column"),
           "n_samples": d.get("n_samples"), "dim": d.get("embedding", {}).get("dim"),
           "tau": d.get("embedding", {}).get("tau")}
    for m in ("rosenstein", "kantz", "wolf"):
        row[f"{m}_exponent"] = ex.get(m, {}).get("exponent")
        lo, hi = ex.get(m, {}).get("ci95") or (None, None)
        row[f"{m}_ci95_low"], row[f"{m}_ci95_high"] = lo, hi
    row["spectrum_lambda1"] = (spec.get("exponents") or [None])[0]
    row["spectrum_zero_index"] = spec.get("zero")
    row["broadband"] = d.get("power_spectrum", {}).get("broadband")
    row["surrogate_reject"] = d.get("surrogates", {}).get("reject")
    return row


def _table_csv(rows) -> bytes:
    import csv

    cols = list(dict.fromkeys(c for r in rows for c in r))
    buf = _io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({c: "" if r.get(c) is None else r.get(c) for c in cols})
    return buf.getvalue().encode()


def _run_batch(args, files) -> int:
    from ..engine import map_ordered

    for opt in ("curve", "plot"):
        if getattr(args, opt, None):
            raise CLIError(f"--{opt} takes one FILE, not {len(files)}; `nolds-sc report` draws "
                           "the figures of several files")
    table = getattr(args, "table", None)
    if table:
        for f in files:
            if os.path.exists(f) and os.path.exists(table) and os.path.samefile(f, table):
                raise CLIError(f"--table {table} is an input file; choose another output path")
    report = args.command == "report"
    if report:
        if os.path.exists(args.output) and not os.path.isdir(args.output):
            raise CLIError(f"-o {args.output} exists and is not a directory")
        os.makedirs(args.output, exist_ok=True)
    jobs, names = [], set()
    for f in files:
        a = argparse.Namespace(**vars(args))
        a.file, a.capture = f, True
        if report:
            stem = os.path.splitext(os.path.basename(f))[0]
            name, k = stem, 2
            while name in names:
                name, k = f"{stem}-{k}", k + 1
            names.add(name)
            a.output, a.quiet = os.path.join(args.output, name), True
        jobs.append(a)

    def progress(done, total, result):
        bad = not isinstance(result, dict) or "error" in result
        print(f"nolds-sc {args.command}: [{done}/{total}] "
              f"{'failed' if bad else 'done'}", file=sys.stderr, flush=True)

    results = map_ordered(_batch_one, jobs, workers=args.workers, scheduler=args.scheduler,
                          progress=progress)
    rows, payloads = [], []
    for f, r in zip(files, results):
        if not isinstance(r, dict):  # an unexpected failure inside the worker
            r = {"file": f, "error": f"{type(r).__name__}: {r}"}
        payloads.append(r)
        rows.append({"file": f, "error": r["error"]} if "error" in r else args.batch(f, r))
    failed = [r for r in rows if r.get("error")]
    outputs = {}
    if table:
        outputs[table] = _table_csv(rows)
    if report:
        outputs[os.path.join(args.output, "summary.csv")] = _table_csv(rows)
        outputs[os.path.join(args.output, "index.html")] = _batch_html(rows, args.output).encode()
    _write_all(outputs)
    if getattr(args, "json", False):
        # one envelope per file (an {"file", "error"} object for a file that failed)
        from .output import JSON_SCHEMA

        print(json.dumps({"schema": JSON_SCHEMA, "command": args.command, "files": payloads,
                          "n_files": len(files), "n_failed": len(failed)},
                         allow_nan=False, default=str))
    else:
        print(_batch_text(rows, report))
    for r in failed:
        msg = r["error"] if r["file"] in r["error"] else f"{r['file']}: {r['error']}"
        print(f"nolds-sc: error: {msg}", file=sys.stderr)
    return 2 if failed else 0


def _batch_text(rows, report) -> str:
    if report:
        head = f"{'file':<34} {'rosenstein':>11} {'kantz':>9} {'wolf':>9} {'lambda1':>9}  output"
        lines = [head]
        for r in rows:
            if r.get("error"):
                lines.append(f"{r['file']:<34} error: {r['error']}")
                continue
            lines.append(f"{r['file']:<34} {_fmt(r['rosenstein_exponent']):>11} "
                         f"{_fmt(r['kantz_exponent']):>9} {_fmt(r['wolf_exponent']):>9} "
                         f"{_fmt(r['spectrum_lambda1']):>9}  {r['output']}")
        return "\n".join(lines)
    lines = [f"{'file':<34} {'exponent':>9} {'95 % interval':>21} {'dim':>3} {'tau':>3} "
             f"{'theiler':>7}  {'divergence':<15} warnings"]
    for r in rows:
        if r.get("error"):
            lines.append(f"{r['file']:<34} error: {r['error']}")
            continue
        ci = f"[{_fmt(r['ci95_low'])}, {_fmt(r['ci95_high'])}]"
        lines.append(f"{r['file']:<34} {_fmt(r['exponent']):>9} {ci:>21} {r['dim']:>3} "
                     f"{str(r['tau']):>3} {r['theiler']:>7}  {str(r['divergence'] or '-'):<15} "
                     f"{r['n_warnings']}")
    lines.append("exponents in nats per time unit of each file; warnings: count (see --json or "
                 "--table for the text)")
    return "\n".join(lines)


def _batch_html(rows, out_dir) -> str:
    import html

    cells = []
    for r in rows:
        if r.get("error"):
            cells.append(f"<tr><td>{html.escape(r['file'])}</td><td colspan=5>error: "
                         f"{html.escape(r['error'])}</td></tr>")
            continue
        link = os.path.relpath(os.path.join(r["output"], "index.html"), out_dir)
        cells.append("<tr><td><a href=\"{}\">{}</a></td>{}</tr>".format(
            html.escape(link), html.escape(r["file"]),
            "".join(f"<td>{_fmt(r[c])}</td>" for c in ("rosenstein_exponent", "kantz_exponent",
                                                       "wolf_exponent", "spectrum_lambda1"))
            + f"<td>{html.escape(str(r['broadband']))}</td>"))
    return ("<!doctype html><meta charset=utf-8><title>nolds-sc reports</title>"
            "<h1>nolds-sc reports</h1><table border=1 cellpadding=4><tr><th>file</th>"
            "<th>Rosenstein</th><th>Kantz</th><th>Wolf</th><th>&lambda;<sub>1</sub></th>"
            "<th>spectrum class</th></tr>" + "".join(cells) + "</table>"
            "<p>Exponents in nats per time unit of each file; summary.csv has every column.</p>")

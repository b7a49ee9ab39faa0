"""Command-line interface: ``nolds-sc SUBCOMMAND FILE [options]``.

main        main(argv=None) -> int: parse, run, print; the only place that prints or exits
lyap        largest Lyapunov exponent (Rosenstein) of one column of a record

Errors in the input or the parameters print ``nolds-sc: error: <message>`` on stderr and return
exit code 2, with no traceback. Input files are only read. Output files (--curve, --plot, ...)
are first written to temporary files beside their targets and renamed only when everything
succeeded, so they are written whole or not at all.
"""
from __future__ import annotations

import argparse
import io as _io
import json
import math
import os
import sys
import tempfile
import warnings

__all__ = ["main", "build_parser"]

DEFAULT_DIM = 5
DEFAULT_TAU = 1

EPILOG = """\
defaults: --dim {dim} and --tau {tau} are fixed values until automatic selection lands; choose
them for your data (for a flow sampled finely, tau of about a quarter of the mean period).
--theiler defaults to the larger of the mean period and the 1/e autocorrelation time of the
column (safe for flows); --max-steps doubles until the divergence curve saturates; the fit
range is chosen by a scaling-region detector unless --fit is given.
exit codes: 0 success, 2 bad input or parameters.
""".format(dim=DEFAULT_DIM, tau=DEFAULT_TAU)


class CLIError(Exception):
    """A user-facing error raised inside a subcommand."""


def _fit_range(text: str):
    try:
        a, b = text.split(":")
        return int(a), int(b)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected K0:K1 (two integers), got {text!r}") from None


def _column(text: str):
    return int(text) if text.lstrip("-").isdigit() else text


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="nolds-sc", description="Nonlinear time-series analysis of recorded signals.")
    parser.add_argument("--version", action="version", version="nolds-sc 0.1.0")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    p = sub.add_parser(
        "lyap", help="largest Lyapunov exponent (Rosenstein et al. 1993)",
        description="Largest Lyapunov exponent of one column of FILE, with its divergence curve, "
                    "an automatically chosen fit range, a 95 % interval and warnings.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", metavar="FILE", help="CSV, whitespace text (.txt/.dat) or .npy record")
    p.add_argument("--column", type=_column, default=None,
                   help="column name or 0-based index (default: first non-time column)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--time-column", type=_column, default=None,
                   help="time column (default: one named t, time, time_s or t_s, if any)")
    g.add_argument("--dt", type=float, default=None,
                   help="sampling interval in time units (default: from the time column, else 1)")
    p.add_argument("--dim", type=int, default=DEFAULT_DIM, help=f"embedding dimension (default {DEFAULT_DIM})")
    p.add_argument("--tau", type=int, default=DEFAULT_TAU, help=f"delay in samples (default {DEFAULT_TAU})")
    p.add_argument("--theiler", type=int, default=None,
                   help="Theiler window in samples (default: from the data, see below)")
    p.add_argument("--max-steps", type=int, default=None,
                   help="steps to follow neighbours (default: until the curve saturates)")
    p.add_argument("--fit", type=_fit_range, default=None, metavar="K0:K1",
                   help="fit range in steps, inclusive (default: automatic scaling region)")
    p.add_argument("--metric", choices=("euclidean", "chebyshev"), default="euclidean")
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.add_argument("--curve", metavar="OUT.csv", default=None,
                   help="write the divergence curve (k, t, mean log divergence, pairs, in_fit)")
    p.add_argument("--plot", metavar="OUT.png", default=None, help="write a figure of the curve and fit")
    p.set_defaults(func=_cmd_lyap)
    return parser


def _fmt(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{digits}g}"


def _lyap_json(res, ts) -> dict:
    d = res.to_dict()
    params = dict(d["params"])
    params["column"] = ts.columns[0]
    params["dt_source"] = ts.dt_source
    out = {
        "file": ts.path,
        "method": d["method"],
        "exponent": d["exponent"],
        "exponent_per_sample": d["exponent_per_sample"],
        "exponent_bits": d["exponent_bits"],
        "ci95": d["ci95"],
        "ci95_per_sample": [None if v is None else v * res.params["dt"] for v in d["ci95"]],
        "divergence": d["divergence"],
        "params": params,
        "fit": d["fit"],
        "n_points": d["n_points"],
        "n_samples": d["n_samples"],
        "curve": {"k": d["curve"]["steps"], "t": d["curve"]["time"],
                  "mean_log_divergence": d["curve"]["mean_log_divergence"],
                  "counts": d["curve"]["counts"],
                  "saturation_level": d["curve"]["saturation_level"]},
        "warnings": list(ts.notes) + list(d["warnings"]),
    }
    return out


def _lyap_text(res, ts) -> str:
    p = res.params
    auto = set(p.get("auto", []))
    lines = [f"Largest Lyapunov exponent (Rosenstein 1993) of column {ts.columns[0]!r} in {ts.path}"]
    if math.isfinite(res.exponent):
        lo, hi = res.ci95
        lines.append(f"  exponent   {_fmt(res.exponent)} nats per time unit   "
                     f"95 % interval [{_fmt(lo)}, {_fmt(hi)}]")
        lines.append(f"             {_fmt(res.exponent_per_sample)} nats per sample, "
                     f"{_fmt(res.exponent_bits)} bits per time unit")
    else:
        lines.append("  exponent   none: the divergence curve has no scaling region "
                     f"({res.divergence} divergence); see the warnings")
    if res.fit.range is not None:
        a, b = res.fit.range
        lines.append(f"  fit        k = {a}..{b} (t = {_fmt(a * p['dt'])}..{_fmt(b * p['dt'])}), "
                     f"r2 = {res.fit.r2:.4f}, chosen {res.fit.chosen}, "
                     f"scaling region {'yes' if res.fit.scaling_region else 'NO'}")
    else:
        lines.append("  fit        none")
    def tag(name):
        return " (auto)" if name in auto else ""
    lines.append(f"  params     dim={p['dim']} tau={p['tau']} theiler={p['theiler']}{tag('theiler')} "
                 f"dt={_fmt(p['dt'], 6)} ({ts.dt_source}) max_steps={p['max_steps']}{tag('max_steps')} "
                 f"metric={p['metric']}")
    lines.append(f"  points     {res.n_points:,} reference points from {res.n_samples:,} samples")
    notes = list(ts.notes) + list(res.warnings)
    if notes:
        lines.append("  warnings")
        lines.extend(f"    - {w}" for w in notes)
    else:
        lines.append("  warnings   none")
    return "\n".join(lines)


def _curve_csv(res) -> bytes:
    buf = _io.StringIO()
    buf.write("k,t,mean_log_divergence,n_pairs,in_fit\n")
    a, b = res.fit.range if res.fit.range is not None else (-1, -2)
    c = res.curve
    for k, t, y, n in zip(c.steps, c.time, c.mean_log_divergence, c.counts):
        ys = "" if not math.isfinite(y) else repr(float(y))
        buf.write(f"{int(k)},{float(t)!r},{ys},{int(n)},{int(a <= k <= b)}\n")
    return buf.getvalue().encode()


def _figure_png(res) -> bytes:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from .plots import plot

    fig, ax = plt.subplots(figsize=(7.5, 4.8), layout="constrained")
    plot(res, ax)
    buf = _io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    plt.close(fig)
    return buf.getvalue()


def _write_all(outputs: dict[str, bytes]) -> None:
    """Write every output to a temporary file beside it, then rename them all."""
    staged = []
    try:
        for path, content in outputs.items():
            directory = os.path.dirname(os.path.abspath(path))
            if not os.path.isdir(directory):
                raise CLIError(f"cannot write {path}: directory {directory} does not exist")
            fd, tmp = tempfile.mkstemp(prefix=".nolds-sc-", dir=directory)
            with os.fdopen(fd, "wb") as fh:
                fh.write(content)
            staged.append((tmp, path))
        for tmp, path in staged:
            os.replace(tmp, path)
        staged = []
    finally:
        for tmp, _ in staged:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def _check_outputs(args, inputs):
    for opt in ("curve", "plot"):
        path = getattr(args, opt, None)
        if path is None:
            continue
        if any(os.path.exists(i) and os.path.samefile(path, i) for i in inputs if os.path.exists(path)):
            raise CLIError(f"--{opt} {path} is the input file; choose another output path")


def _cmd_lyap(args) -> int:
    from .io import read_series
    from .results import EstimateWarning
    from .rosenstein import lyap_rosenstein

    _check_outputs(args, [args.file])
    ts = read_series(args.file, column=args.column, time_column=args.time_column, dt=args.dt)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        res = lyap_rosenstein(ts.data, dim=args.dim, tau=args.tau, dt=ts.dt, theiler=args.theiler,
                              max_steps=args.max_steps, fit_range=args.fit, metric=args.metric)
    outputs = {}
    if args.curve:
        outputs[args.curve] = _curve_csv(res)
    if args.plot:
        outputs[args.plot] = _figure_png(res)
    text = (json.dumps(_lyap_json(res, ts), allow_nan=False) if args.json else _lyap_text(res, ts))
    _write_all(outputs)
    print(text)
    return 0


def main(argv=None) -> int:
    """Run the CLI with `argv` (default sys.argv[1:]) and return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse prints its own message
        return int(exc.code) if isinstance(exc.code, int) else 2
    try:
        return args.func(args)
    except (CLIError, ValueError, TypeError, OSError) as exc:
        msg = str(exc) or exc.__class__.__name__
        print(f"nolds-sc: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("nolds-sc: interrupted", file=sys.stderr)
        return 130


def main_entry() -> None:  # console-script entry point
    sys.exit(main())

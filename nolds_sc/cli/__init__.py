"""Command-line interface: ``nolds-sc SUBCOMMAND FILE [options]``.

main        main(argv=None) -> int: parse, run, print; the only place that prints or exits
lyap        largest Lyapunov exponent (Rosenstein or Kantz) of one column, embedding chosen
            automatically
delay       the delay from the mutual information (or the autocorrelation), with its curve
dim         the embedding dimension from false nearest neighbours (or Cao's method)
lyapspec    the Lyapunov spectrum, with spurious exponents flagged
spectrum    power spectrum, peaks, broad-band class
poincare    Poincaré (plane) or stroboscopic (period, phase column) section
report      the whole analysis as figures, summary.json and index.html
plot        one figure of a record (phase portrait, series, spectrum, section)

``lyap`` and ``report`` also take several files or a quoted glob: each file gets the same
analysis, in parallel (``--workers``, or ``--scheduler`` for a Dask cluster; nolds_sc.engine),
and one row of a table; a file that fails gets an error row and the exit code becomes 2.

Errors in the input or the parameters print ``nolds-sc: error: <message>`` on stderr and return
exit code 2, with no traceback. Input files are only read. Output paths (--curve, --plot,
--table, -o) are checked before anything is read or computed (directory exists and is writable,
the path is not a directory nor an input, --plot has an image extension matplotlib writes: the
figure is written in that format). Output files are first written to temporary files beside
their targets and renamed only when everything succeeded, so they are written whole or not at
all. Ctrl-C prints ``nolds-sc: interrupted`` and returns 130 (SIGTERM during a parallel batch:
``terminated``, 143), with the worker processes ended.
"""
from __future__ import annotations

import argparse
import importlib
import io as _io
import json
import math
import os
import sys
import tempfile
import time
import warnings

import numpy as np

from .interrupts import (check_interrupt as _check_interrupt, from_interrupt as _from_interrupt,
                         interrupted as _interrupted, restore_interrupts as _restore_interrupts,
                         seen_interrupt as _seen_interrupt, watch_interrupts as _watch_interrupts)

__all__ = ["main", "build_parser"]

EPILOG = """\
defaults: --dim, --tau and --theiler are chosen from the data ("auto"): tau = 1 when the
autocorrelation falls below 1/e within 2 samples (maps), else the first minimum of the mutual
information; dim = the smallest with at most 1 % false nearest neighbours at that tau; theiler =
the larger of the mean period and the 1/e autocorrelation time (safe for flows). --max-steps
doubles until the divergence curve saturates; the fit range is chosen by a scaling-region
detector unless --fit is given. Give numbers to override any of them.
exit codes: 0 success, 2 bad input or parameters.
"""


# modules of this package that add subcommands: each has register(subparsers), which adds its
# parsers with set_defaults(func=...); a func returns the exit code through _emit
COMMAND_MODULES: tuple[str, ...] = (
    "entropy",
    "fluctuation",
    "chaos01",
    "corrdim",
    "rqa",
    "denoise",
    "warmup",
)


class CLIError(Exception):
    """A user-facing error raised inside a subcommand."""


def _fit_range(text: str):
    try:
        a, b = text.split(":")
        a, b = int(a), int(b)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected K0:K1 (two integers), got {text!r}") from None
    if not 0 <= a < b:
        raise argparse.ArgumentTypeError(f"expected K0:K1 with 0 <= K0 < K1 (steps), got {text!r}")
    return a, b


def _auto_int(text: str, minimum: int | None = None):
    if text == "auto":
        return None
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer or 'auto', got {text!r}") from None
    if minimum is not None and value < minimum:
        raise argparse.ArgumentTypeError(f"expected an integer >= {minimum} or 'auto', got {text!r}")
    return value


def _int_at_least(minimum: int):
    """argparse type: an integer >= minimum."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"expected an integer >= {minimum}, got {text!r}")
        return value
    return parse


def _positive_float(text: str) -> float:
    """argparse type: a finite number > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a finite number > 0, got {text!r}")
    return value


def _column(text: str):
    return int(text) if text.lstrip("-").isdigit() else text


def _add_input(p, many=False, several=False):
    if many:
        p.add_argument("file", metavar="FILE", nargs="+",
                       help="CSV, whitespace text (.txt/.dat) or .npy record; several files or a "
                            "quoted glob ('data/sim_*.csv') are analysed in parallel, one row each")
    else:
        p.add_argument("file", metavar="FILE",
                       help="CSV, whitespace text (.txt/.dat) or .npy record")
    p.add_argument("--column", type=_column, default=None,
                   help="column name or 0-based index (default: first non-time column)"
                        + ("; several, comma-separated (--column x,y), are embedded together, "
                           "each with its own delay" if several else ""))
    g = p.add_mutually_exclusive_group()
    g.add_argument("--time-column", type=_column, default=None,
                   help="time column (default: one named t, time, time_s or t_s, if any)")
    g.add_argument("--dt", type=float, default=None,
                   help="sampling interval in time units (default: from the time column, else 1)")


def _auto_taus(text: str):
    """--tau of a command that embeds several channels: T, T1,T2,... (one per channel) or auto."""
    if "," not in text:
        return _auto_int(text, 1)
    parts = [_auto_int(t.strip(), 1) for t in text.split(",")]
    if None in parts:
        raise argparse.ArgumentTypeError(f"expected integers >= 1 (one per channel), got {text!r}")
    return tuple(parts)


def _add_embedding(p, names=("dim", "tau", "theiler"), several=False):
    """--dim / --tau / --theiler, each an integer or "auto" (the default: chosen from the data).
    `several`: the command embeds several channels (--column a,b), and --tau may give one delay
    per channel."""
    helps = {"dim": ("M|auto", "embedding dimension (default: auto, false nearest neighbours)"
                               + ("; with several channels, delays per channel" if several else "")),
             "tau": ("T|auto", "delay in samples (default: auto, mutual information)"),
             "theiler": ("W|auto", "Theiler window in samples (default: auto, the larger of the "
                                   "mean period and the 1/e autocorrelation time)")}
    if several:
        helps["tau"] = ("T|T1,T2|auto", "delay in samples, or one per channel of --column a,b "
                                        "(default: auto, mutual information, each channel's own)")
    minimum = {"dim": 1, "tau": 1, "theiler": 0}
    for name in names:
        metavar, text = helps[name]
        kind = (_auto_taus if several and name == "tau"
                else (lambda v, m=minimum[name]: _auto_int(v, m)))
        p.add_argument(f"--{name}", type=kind, default=None, metavar=metavar, help=text)


def _add_batch(p, table=True):
    g = p.add_argument_group("several files")
    g.add_argument("--workers", type=_int_at_least(1), default=None,
                   help="parallel processes when several files are given (default: all cores)")
    g.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the files on this dask.distributed scheduler (tcp://host:8786) "
                        "instead of local processes")
    if table:
        g.add_argument("--table", default=None, metavar="OUT.csv",
                       help="also write the one-row-per-file table as CSV")


def _add_output(p, plot_help):
    p.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    p.add_argument("--plot", metavar="OUT.png", default=None, help=plot_help)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="nolds-sc", description="Nonlinear time-series analysis of recorded signals.")
    from .. import __version__

    parser.add_argument("--version", action="version", version=f"nolds-sc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    p = sub.add_parser(
        "lyap", help="largest Lyapunov exponent (Rosenstein et al. 1993)",
        description="Largest Lyapunov exponent of one column of FILE (or of several embedded "
                    "together, --column x,y), with its divergence curve, "
                    "an automatically chosen fit range, a 95 % interval and warnings.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    _add_input(p, many=True, several=True)
    _add_embedding(p, several=True)
    p.add_argument("--max-steps", type=_int_at_least(2), default=None,
                   help="steps to follow neighbours (default: until the curve saturates)")
    p.add_argument("--fit", type=_fit_range, default=None, metavar="K0:K1",
                   help="fit range in steps, inclusive (default: automatic scaling region)")
    p.add_argument("--metric", choices=("euclidean", "chebyshev"), default="euclidean",
                   help="distance between delay vectors: euclidean (default) or chebyshev (maximum norm, as TISEAN)")
    p.add_argument("--method", choices=("rosenstein", "kantz", "wolf", "consensus"),
                   default="rosenstein",
                   help="Rosenstein et al. 1993 (nearest neighbour, default), Kantz 1994 "
                        "(epsilon-neighbourhoods over 5 radii), Wolf et al. 1985 (fixed "
                        "evolution time with replacement, the paper's method) or consensus "
                        "(Rosenstein, Kantz and the spectrum's lambda_1, checked one dimension "
                        "higher too: a number only where they agree; see docs/validation.md)")
    p.add_argument("--statistic", choices=("auto", "mean", "median"), default="auto",
                   help="Rosenstein: the curve as the mean of ln d (Rosenstein 1993, nolds, "
                        "TISEAN) or its median (not bent by the pairs that saturate first); "
                        "auto (default): the median when there are at least 500 reference "
                        "points per Theiler window, else the mean")
    p.add_argument("--subsample", choices=("auto", "on", "off"), default="auto",
                   help="Rosenstein: follow each neighbour from its closest approach between "
                        "samples (on) or from the nearest sample (off, as nolds and TISEAN); "
                        "auto (default): on for smooth (finely sampled flow) records")
    p.add_argument("--surrogates", type=_int_at_least(0), default=0, metavar="N",
                   help="also test against N IAAFT surrogates (linear-noise null; 19 for 5 %%; "
                        "rosenstein, kantz and wolf)")
    p.add_argument("--no-cross-check", action="store_true",
                   help="Rosenstein: skip the cross-check against Kantz and the spectrum's "
                        "lambda_1 that the default call runs (about half of its time)")
    p.add_argument("--curve", metavar="OUT.csv", default=None,
                   help="write the divergence curve (k, t, log divergence, pairs, in_fit)")
    _add_output(p, "write a figure of the curve and fit")
    _add_batch(p)
    p.set_defaults(func=_cmd_lyap, batch=_lyap_row)

    p = sub.add_parser(
        "lyapspec", help="the Lyapunov spectrum (local linear maps, QR), spurious ones flagged",
        description="All exponents of an m-dimensional delay embedding from local linear maps "
                    "(Eckmann et al. 1986, Sano & Sawada 1985), each with a 95 % interval, a "
                    "spurious-exponent screen (time reversal and regularisation), the zero "
                    "exponent of a flow and the Kaplan-Yorke dimension.")
    _add_input(p, several=True)
    _add_embedding(p, several=True)
    p.add_argument("--neighbors", type=_int_at_least(1), default=None,
                   help="neighbours per local fit")
    p.add_argument("--evolve", type=_int_at_least(1), default=None,
                   help="samples per local map (default tau)")
    _add_output(p, "write a figure of the spectrum with its intervals")
    p.set_defaults(func=_cmd_lyapspec)

    p = sub.add_parser(
        "report", help="the whole analysis: figures, summary.json and index.html in a directory",
        description="Embedding choice, Rosenstein, Kantz and Wolf exponents with intervals, the "
                    "Lyapunov spectrum, a surrogate test, the power spectrum, a Poincaré section "
                    "and the phase portrait of one column, written to DIR as PNG figures, "
                    "summary.json and index.html. Progress goes to stderr. With several "
                    "files, each gets DIR/<name>/ and DIR gets summary.csv and index.html.")
    _add_input(p, many=True)
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output directory")
    sec = p.add_mutually_exclusive_group()
    sec.add_argument("--phase-column", type=_column, default=None,
                     help="angle column (radians) for a stroboscopic section, e.g. the crank angle")
    sec.add_argument("--period", type=float, default=None,
                     help="forcing period (time units) for a stroboscopic section")
    p.add_argument("--surrogates", type=_int_at_least(0), default=19, metavar="N",
                   help="IAAFT surrogates for the nonlinearity test (0 to skip; default 19)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    _add_batch(p, table=False)
    p.set_defaults(func=_cmd_report, batch=_report_row)

    p = sub.add_parser(
        "plot", help="a figure of a record: phase portrait, time series, spectrum, section",
        description="Draw one figure of FILE: a 3-D or 2-D phase portrait (delay coordinates of "
                    "--column, or up to three --columns), the time series, its power spectrum "
                    "or a Poincaré section through the mean of the first coordinate.")
    p.add_argument("file", metavar="FILE", help="CSV, whitespace text (.txt/.dat) or .npy record")
    p.add_argument("--kind", choices=("phase3d", "phase2d", "series", "spectrum", "section"),
                   default="phase3d",
                   help="phase3d (default) / phase2d: phase portrait; series: the record against "
                        "time; spectrum: power spectral density; section: Poincaré section")
    p.add_argument("--column", type=_column, default=None,
                   help="column name or 0-based index (default: first non-time column)")
    p.add_argument("--columns", default=None, help="comma-separated columns for a phase portrait")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--time-column", type=_column, default=None,
                   help="time column (default: one named t, time, time_s or t_s, if any)")
    g.add_argument("--dt", type=float, default=None,
                   help="sampling interval in time units (default: from the time column, else 1)")
    _add_embedding(p, ("tau",))
    p.add_argument("-o", "--output", required=True, metavar="OUT.png",
                   help="figure file (.png, .pdf or .svg)")
    p.set_defaults(func=_cmd_plot)

    p = sub.add_parser(
        "spectrum", help="power spectrum with peaks and a broad-band measure",
        description="One-sided power spectral density of one column (Welch or periodogram), its "
                    "largest peaks, and whether it is periodic, quasi-periodic or broad-band.")
    _add_input(p)
    p.add_argument("--method", choices=("welch", "periodogram"), default="welch",
                   help="welch (default: averaged over overlapping segments, less variance) or "
                        "periodogram (one segment, finest resolution)")
    p.add_argument("--nperseg", type=_int_at_least(2), default=None,
                   help="Welch segment length (samples, at most the record's length)")
    p.add_argument("--peaks", type=_int_at_least(0), default=10,
                   help="number of peaks listed (default 10)")
    _add_output(p, "write a figure of the spectrum with its peaks")
    p.set_defaults(func=_cmd_spectrum)

    p = sub.add_parser(
        "poincare", help="Poincaré or stroboscopic section",
        description="Points where the trajectory of the chosen columns crosses a section: a "
                    "plane through one coordinate (--plane J:VALUE), once per period "
                    "(--period P), or at the crossings of an angle column (--phase-column C).")
    p.add_argument("file", metavar="FILE", help="CSV, whitespace text (.txt/.dat) or .npy record")
    p.add_argument("--columns", default=None,
                   help="comma-separated state columns (default: every non-time column)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--time-column", type=_column, default=None,
                   help="time column (default: one named t, time, time_s or t_s, if any)")
    g.add_argument("--dt", type=float, default=None,
                   help="sampling interval in time units (default: from the time column, else 1)")
    how = p.add_mutually_exclusive_group(required=True)
    how.add_argument("--plane", default=None, metavar="J:VALUE",
                     help="section p_J = VALUE (J = 0-based index into --columns)")
    how.add_argument("--period", type=float, default=None, help="stroboscopic, every P time units")
    how.add_argument("--phase-column", type=_column, default=None,
                     help="stroboscopic, where this angle column (radians) passes --phase0 + 2 pi k")
    p.add_argument("--phase0", type=float, default=0.0,
                   help="with --period: the first sample time after the record's start (time "
                        "units); with --phase-column: the section angle (radians); default 0")
    p.add_argument("--direction", type=int, choices=(1, -1, 0), default=1,
                   help="--plane: keep crossings upwards (1, default), downwards (-1) or both (0)")
    p.add_argument("--interpolation", choices=("cubic", "linear"), default="cubic",
                   help="how the state at a crossing is interpolated between samples (default cubic)")
    _add_output(p, "write a figure of the section")
    p.set_defaults(func=_cmd_poincare)

    p = sub.add_parser(
        "delay", help="choose the delay (mutual information or autocorrelation)",
        description="Average mutual information (Fraser & Swinney 1986) or autocorrelation of one "
                    "column against the lag, and the delay a rule chooses from it.")
    _add_input(p)
    p.add_argument("--method", choices=("mi", "acf"), default="mi",
                   help="mutual information (default) or autocorrelation")
    p.add_argument("--rule", default=None,
                   help="mi: first_minimum (default); acf: first_zero (default) or 1/e")
    p.add_argument("--max-lag", type=_int_at_least(1), default=None,
                   help="largest lag in samples (default: max(50, 2 x mean period))")
    p.add_argument("--bins", type=_int_at_least(2), default=16,
                   help="histogram bins for the mutual information")
    _add_output(p, "write a figure of the curve with the chosen delay")
    p.set_defaults(func=_cmd_delay)

    p = sub.add_parser(
        "dim", help="choose the embedding dimension (false nearest neighbours or Cao)",
        description="False nearest neighbours (Kennel et al. 1992) or Cao's E1/E2 (1997) of one "
                    "column against the embedding dimension, and the dimension chosen.")
    _add_input(p)
    p.add_argument("--method", choices=("fnn", "cao"), default="fnn",
                   help="fnn: false nearest neighbours, Kennel et al. 1992 (default); cao: Cao 1997")
    _add_embedding(p, ("tau", "theiler"))
    p.add_argument("--max-dim", type=_int_at_least(1), default=10,
                   help="largest dimension tested (default 10)")
    p.add_argument("--rtol", type=_positive_float, default=10.0,
                   help="FNN criterion 1, a distance ratio > 0 (default 10)")
    p.add_argument("--atol", type=_positive_float, default=2.0,
                   help="FNN criterion 2, in attractor sizes > 0 (default 2)")
    _add_output(p, "write a figure of the curve with the chosen dimension")
    p.set_defaults(func=_cmd_dim)
    for name in COMMAND_MODULES:  # command families that live in modules of their own
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


def _fmt(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{digits}g}"


def _lyap_json(res, ts, emb) -> dict:
    d = res.to_dict()
    params = dict(d["params"])
    params["column"] = _column_param(ts)
    params["dt_source"] = ts.dt_source
    params["auto"] = list(emb.auto) + [a for a in params["auto"] if a not in emb.auto]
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
                  "log_divergence": d["curve"]["log_divergence"],
                  "counts": d["curve"]["counts"],
                  "saturation_level": d["curve"]["saturation_level"]},
        "selection": emb.to_dict(),
        **({"by_radius": d["by_radius"]} if d["method"] == "kantz" else {}),
        "warnings": list(ts.notes) + list(emb.warnings) + list(d["warnings"]),
    }
    return out


def _embedding_lines(emb) -> list:
    """How the delay and the dimension were chosen (none when both were given)."""
    lines = []
    if emb.delay is not None:
        lines.append(f"  delay      tau={emb.tau} by {emb.delay.rule}")
    for j, d in enumerate(emb.delays):  # several channels, one delay each
        lines.append(f"  delay      channel {j}: tau={d.tau} by {d.rule}")
    if emb.dimension is not None:
        lines.append(f"  dimension  dim={emb.dim} by {emb.dimension.method}: {emb.dimension.rule}")
    return lines


def _lyap_text(res, ts, emb, extra=(), surr_line=None) -> str:
    p = res.params
    auto = set(p.get("auto", [])) | set(emb.auto)
    title = "Rosenstein 1993" if res.method == "rosenstein" else "Kantz 1994"
    lines = [f"Largest Lyapunov exponent ({title}) of {_columns_label(ts)} in {ts.path}"]
    if math.isfinite(res.exponent):
        lo, hi = res.ci95
        lines.append(f"  exponent   {_fmt(res.exponent)} nats per time unit   "
                     f"95 % interval [{_fmt(lo)}, {_fmt(hi)}]")
        lines.append(f"             {_fmt(res.exponent_per_sample)} nats per sample, "
                     f"{_fmt(res.exponent_bits)} bits per time unit")
    elif res.divergence == "short-record":
        lines.append("  exponent   not determined: the record is too short for the exponent its curve "
                     "shows; see the warnings")
    elif res.divergence == "stalled":
        lines.append("  exponent   not determined: the curve stalls far below saturation after its straight "
                     "part; see the warnings")
    elif res.divergence == "contradicted":
        lines.append("  exponent   not determined: the other methods' intervals exclude this estimate's; "
                     "see the warnings")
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
    lines.append(f"  params     dim={p['dim']}{tag('dim')} tau={_tau_text(p['tau'])}{tag('tau')} "
                 f"theiler={p['theiler']}{tag('theiler')} "
                 f"dt={_fmt(p['dt'], 6)} ({ts.dt_source}) max_steps={p['max_steps']}{tag('max_steps')} "
                 f"metric={p['metric']}")
    if "subsample" in p:  # Rosenstein: how ln d is averaged, where neighbours are followed from
        lines.append(f"  curve      {p['statistic']} of ln d{tag('statistic')}; neighbours followed "
                     f"from {'their closest approach' if p['subsample'] else 'the nearest sample'}"
                     f"{tag('subsample')}")
    lines.append(f"  points     {res.n_points:,} reference points from {res.n_samples:,} samples")
    for r in res.by_radius:
        lines.append(f"  radius     {r['radius']:.4g}: {_fmt(r['exponent'])} per time unit"
                     f"{'' if r['scaling_region'] else ' (no scaling region)'}")
    lines.extend(_embedding_lines(emb))
    if surr_line:
        lines.append(surr_line)
    notes = list(ts.notes) + list(emb.warnings) + list(res.warnings) + list(extra)
    if notes:
        lines.append("  warnings")
        lines.extend(f"    - {w}" for w in notes)
    else:
        lines.append("  warnings   none")
    return "\n".join(lines)


def _curve_csv(res) -> bytes:
    buf = _io.StringIO()
    buf.write("k,t,log_divergence,n_pairs,in_fit\n")
    a, b = res.fit.range if res.fit.range is not None else (-1, -2)
    c = res.curve
    for k, t, y, n in zip(c.steps, c.time, c.log_divergence, c.counts):
        ys = "" if not math.isfinite(y) else repr(float(y))
        buf.write(f"{int(k)},{float(t)!r},{ys},{int(n)},{int(a <= k <= b)}\n")
    return buf.getvalue().encode()


def _render(res, **kwargs) -> bytes:
    """PNG bytes of plot(res)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from ..plots import plot

    fig, ax = plt.subplots(figsize=(7.5, 4.8), layout="constrained")
    plot(res, ax, **kwargs)
    buf = _io.BytesIO()
    fig.savefig(buf, format=_FIG_FORMAT, dpi=120)
    plt.close(fig)
    return buf.getvalue()


def _write_all(outputs: dict[str, bytes]) -> None:
    """Write every output to a temporary file beside it, then rename them all.

    A failure names the output (never the temporary file) and leaves nothing behind."""
    _check_interrupt()
    staged = []
    path = None
    mask = os.umask(0)
    os.umask(mask)
    try:
        for path, content in outputs.items():
            directory = os.path.dirname(os.path.abspath(path))
            if not os.path.isdir(directory):
                raise CLIError(f"cannot write {path}: directory {directory} does not exist")
            if os.path.isdir(path):
                raise CLIError(f"cannot write {path}: it is a directory; give a file name")
            fd, tmp = tempfile.mkstemp(prefix=".nolds-sc-", dir=directory)
            staged.append((tmp, path))
            os.chmod(tmp, 0o666 & ~mask)  # mkstemp makes 0600: follow the umask as any tool does
            with os.fdopen(fd, "wb") as fh:
                fh.write(content)
        for tmp, path in staged:
            os.replace(tmp, path)
        staged = []
    except OSError as exc:
        raise CLIError(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        for tmp, _ in staged:
            try:
                os.unlink(tmp)
            except OSError:
                pass


#: What `-o` names, per command (commands not listed check their own -o).
_OUTPUT_KIND = {"report": "directory", "plot": "figure", "denoise": "file"}
#: Figure formats --plot and `plot -o` accept (matplotlib's, but pgf, which needs LaTeX).
_FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff",
                   "webp", "raw", "rgba")
#: The format figures are rendered in (set from the --plot / plot -o extension).
_FIG_FORMAT = "png"


def _figure_format(flag: str, path: str) -> str:
    ext = os.path.splitext(path)[1].lower().lstrip(".")
    if ext not in _FIGURE_FORMATS:
        what = f"extension .{ext}" if ext else "no extension"
        raise CLIError(f"{flag} {path}: {what} is not an image format matplotlib writes; use "
                       f"one of {', '.join('.' + e for e in _FIGURE_FORMATS)} (e.g. fig.png)")
    return "jpeg" if ext == "jpg" else "tiff" if ext == "tif" else ext


def _writable_dir(flag: str, path: str, directory: str) -> None:
    try:  # a probe file says more than os.access (root, read-only mounts, ACLs)
        fd, probe = tempfile.mkstemp(prefix=".nolds-sc-probe-", dir=directory)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise CLIError(f"{flag} {path}: cannot write in the directory {directory} "
                       f"({exc.strerror or exc}); choose another path") from None


def _check_target(flag: str, path: str, inputs, kind: str = "file") -> None:
    """Refuse an output path that cannot be written, before anything is read or computed."""
    if not path:
        raise CLIError(f"{flag}: the output path is empty")
    full = os.path.abspath(path)
    if kind == "directory":
        if os.path.exists(full) and not os.path.isdir(full):
            raise CLIError(f"{flag} {path} exists and is not a directory; give a directory")
        parent = full
        while not os.path.exists(parent):  # the nearest existing ancestor is created from
            parent = os.path.dirname(parent)
        if not os.path.isdir(parent):
            raise CLIError(f"{flag} {path}: {parent} is a file, not a directory")
        _writable_dir(flag, path, parent)
        return
    directory = os.path.dirname(full)
    if not os.path.isdir(directory):
        raise CLIError(f"{flag} {path}: the directory {directory} does not exist; create it "
                       "first or choose another path")
    if os.path.isdir(full):
        raise CLIError(f"{flag} {path} is a directory; give a file name")
    if os.path.exists(full):
        for i in inputs:
            if os.path.exists(i) and os.path.samefile(full, i):
                raise CLIError(f"{flag} {path} is the input file; choose another output path")
    if kind == "figure":
        global _FIG_FORMAT
        _FIG_FORMAT = _figure_format(flag, path)
    _writable_dir(flag, path, directory)


def _check_outputs(args, inputs):
    """Check every output path of `args` (--curve, --plot, --table, -o) against `inputs`."""
    seen = {}
    for opt in ("curve", "plot", "table"):
        path = getattr(args, opt, None)
        if path is not None:
            _check_target(f"--{opt}", path, inputs, "figure" if opt == "plot" else "file")
            seen[f"--{opt}"] = path
    kind = _OUTPUT_KIND.get(getattr(args, "command", None))
    if kind is not None and getattr(args, "output", None) is not None:
        _check_target("-o", args.output, inputs, kind)
        seen["-o"] = args.output
    flags = list(seen)
    for a in range(len(flags)):
        for b in range(a + 1, len(flags)):
            if os.path.abspath(seen[flags[a]]) == os.path.abspath(seen[flags[b]]):
                raise CLIError(f"{flags[a]} and {flags[b]} name the same file {seen[flags[a]]}; "
                               "give each output its own path")


def _read(args, several=False):
    """The record of `args.file`. `several`: the command embeds several channels together, and
    --column takes a comma-separated list of them (`--column x,y`)."""
    from ..io import read_series

    if isinstance(args.column, list):
        raise CLIError("give one --column")
    column = args.column
    if several and isinstance(column, str) and "," in column:
        column = [_column(c.strip()) for c in column.split(",")]
        if len(set(column)) < len(column):
            raise CLIError(f"--column {args.column} names a column twice; give each channel once")
    try:
        return read_series(args.file, column=column, time_column=args.time_column,
                           dt=args.dt, time_as_data=False)
    except ValueError as exc:
        if isinstance(column, str) and "," in column and "unknown column" in str(exc):
            raise CLIError(
                f"{exc}. This command analyses one column (`lyap` and `lyapspec` embed several "
                "together: --column a,b)") from None
        raise


def _columns_label(ts) -> str:
    """"column 'x'" or "columns 'x', 'y'" for the text output's first line."""
    if len(ts.columns) == 1:
        return f"column {ts.columns[0]!r}"
    return "columns " + ", ".join(repr(c) for c in ts.columns)


def _column_param(ts):
    """The params entry "column": the name, or the list of names of several channels."""
    return ts.columns[0] if len(ts.columns) == 1 else list(ts.columns)


def _tau_text(tau):
    """A delay for text and tables: "18", or "18,16" for one per channel (None stays None)."""
    if tau is None:
        return None
    return ",".join(str(t) for t in tau) if isinstance(tau, (tuple, list)) else str(tau)


def _emit(args, payload: dict, text: str, outputs: dict):
    if getattr(args, "capture", False):  # one file of a batch: hand the payload back
        return payload
    out = json.dumps(payload, allow_nan=False) if args.json else text
    _write_all(outputs)
    print(out)
    return 0


def _cmd_lyap(args) -> int:
    from ..kantz import lyap_kantz
    from ..results import EstimateWarning
    from ..rosenstein import lyap_rosenstein
    from ..selection import choose_embedding

    _check_outputs(args, [args.file])
    options = {}  # Rosenstein's own switches
    for opt in ("statistic", "subsample"):
        if getattr(args, opt) != "auto":
            if args.method != "rosenstein":
                raise CLIError(f"--{opt} applies to --method rosenstein only, not "
                               f"{args.method}; leave it out")
            options[opt] = {"on": True, "off": False}.get(getattr(args, opt), getattr(args, opt))
    ts = _read(args, several=True)
    if args.surrogates and ts.data.ndim == 2:
        raise CLIError("--surrogates takes one --column: the surrogates (IAAFT) are made one "
                       "channel at a time, which would break the channels' cross-correlation")
    _check_fit(args, len(ts))
    if args.method == "wolf":
        return _cmd_wolf(args, ts)
    if args.method == "consensus":
        return _cmd_consensus(args, ts)
    cross = (args.method == "rosenstein" and not args.no_cross_check and not options
             and args.fit is None and args.max_steps is None and args.metric == "euclidean")
    check = res = None
    stage = _progress("lyap", len(ts))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        stage(f"choosing the embedding of {len(ts):,} samples")
        emb = choose_embedding(ts.data, tau=args.tau, dim=args.dim, theiler=args.theiler)
        _check_fit(args, len(ts), emb)
        estimator = lyap_kantz if args.method == "kantz" else lyap_rosenstein
        stage(f"dim={emb.dim}, tau={_tau_text(emb.tau)}; " + (
            "Rosenstein, then the cross-check (Kantz, the spectrum, one dimension higher)"
            if cross else f"{args.method.capitalize()}"))
        if cross:  # the same Rosenstein estimate, with Kantz and the spectrum beside it
            from ..consensus import contradiction, lyap_consensus
            from ..divergence import not_determined

            check = lyap_consensus(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt,
                                   theiler=emb.theiler, members=CROSS_CHECK_MEMBERS,
                                   others_max_samples=CROSS_CHECK_MAX_SAMPLES)
            res = check.rosenstein
            why = contradiction(check.members) if res is not None else None
            if why:  # a number the other methods' intervals exclude is not reported
                res = not_determined(res, why, "contradicted")
        if res is None:  # no cross-check, or Rosenstein itself failed: its error speaks
            check = None
            res = estimator(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler,
                            max_steps=args.max_steps, fit_range=args.fit, metric=args.metric,
                            **options)
    surr = None
    if args.surrogates:
        from ..surrogates import surrogate_test

        def exponent(v):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", EstimateWarning)
                return estimator(v, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler,
                                 max_steps=res.params["max_steps"], fit_range=args.fit,
                                 metric=args.metric, n_boot=0, **options).exponent

        stage(f"{args.surrogates} surrogates")
        surr = surrogate_test(ts.data, exponent, n_surrogates=args.surrogates, random_state=0)
    stage("done")
    outputs = {}
    if args.curve:
        outputs[args.curve] = _curve_csv(res)
    if args.plot:
        outputs[args.plot] = _render(res)
    payload = _lyap_json(res, ts, emb)
    extra, surr_line = [], None
    if check is not None:
        verdict, note = _cross_check(res, check)
        payload["cross_check"] = dict(
            agree=note is None, consensus=_json_float(check.exponent),
            ci95=[_json_float(v) for v in check.ci95], reason=check.reason,
            trusted=list(check.trusted),
            members=[{k: (_json_float(v) if isinstance(v, float) else
                          [_json_float(u) for u in v] if isinstance(v, tuple) else v)
                      for k, v in m.items()} for m in check.members])
        if note:
            extra.append(note)
        payload["warnings"].extend(extra)
        surr_line = verdict
    if surr is not None:
        payload["surrogates"], line, notes = _surrogate_report(surr)
        surr_line = line if check is None else surr_line + "\n" + line
        extra.extend(notes)
        payload["warnings"].extend(notes)
    text = _lyap_text(res, ts, emb, extra, surr_line)
    return _emit(args, payload, text, outputs)


def _surrogate_report(surr):
    """(payload entry, text line, warnings) of a surrogate test with the exponent as statistic."""
    entry = {
        "n": surr.n, "kind": surr.kind, "statistic": "exponent", "p_value": surr.p_value,
        "statistic_data": surr.statistic_data if math.isfinite(surr.statistic_data) else None,
        "statistic_surrogates": [v if math.isfinite(v) else None
                                 for v in surr.statistic_surrogates.tolist()],
        "alpha": surr.alpha, "reject": surr.reject, "warnings": list(surr.warnings)}
    beaten = surr.n - (int(round(surr.p_value * (surr.n + 1))) - 1)
    verdict = (f"rejected at {surr.alpha:g}: the exponent exceeds those of {beaten} of the "
               f"{surr.n} surrogates" if surr.reject else f"not rejected at {surr.alpha:g}")
    line = (f"  surrogates {surr.n} IAAFT (linear-noise null), statistic = exponent: "
            f"p = {surr.p_value:.3g}, {verdict}")
    notes = []
    if not surr.reject:
        notes.append(f"surrogate test (n={surr.n}, p={surr.p_value:.3g}): the exponent cannot be "
                     "told apart from that of linear noise with the same spectrum and "
                     "amplitude distribution")
    notes.extend(surr.warnings)
    return entry, line, notes


def _check_fit(args, n, emb=None):
    """Refuse a --fit range the record cannot hold: up front against its length, then (given
    the embedding) against the estimator's minimum length with max_steps = K1."""
    if args.fit is None:
        return
    a, b = args.fit
    if emb is None:
        from ..rosenstein import MIN_REFERENCES

        if b > n - 2 - MIN_REFERENCES:
            raise CLIError(f"--fit {a}:{b} ends at step {b:,}, but the record has only {n:,} "
                           f"samples (a fit range must end below {n - 2 - MIN_REFERENCES:,} steps, "
                           "less the embedding and Theiler windows); lower K1")
        return
    if args.method == "kantz":
        from ..kantz import kantz_min_length as min_length
    elif args.method == "rosenstein":
        from ..rosenstein import rosenstein_min_length as min_length
    else:
        return
    need = min_length(dim=emb.dim, tau=emb.tau, theiler=emb.theiler, max_steps=b)
    if need > n:
        raise CLIError(f"--fit {a}:{b}: following neighbours for {b:,} steps with dim={emb.dim}, "
                       f"tau={_tau_text(emb.tau)}, theiler={emb.theiler} needs {need:,} samples, the record "
                       f"has {n:,}; end the fit range at step {max(b - (need - n), 0):,} or below "
                       "(or lower dim, tau or theiler)")


#: The default `lyap` (Rosenstein) runs beside it what the consensus needs, except Kantz one
#: dimension higher (the slowest member), and reports their agreement.
CROSS_CHECK_MEMBERS = ("rosenstein", "kantz", "spectrum", "rosenstein_dim+1")
#: ... and on at most this many (the first) samples: the check of a 10^6-sample record takes
#: seconds instead of half a minute; records up to 2x10^5 samples (the whole validation corpus)
#: are checked on all of them.
CROSS_CHECK_MAX_SAMPLES = 200_000


#: Records of at least this many samples get a progress line on stderr at each stage of
#: `lyap` (the fully automatic call on 10^5 samples takes a few seconds; numba kernels hold the
#: interpreter, so a timer could not print while one runs).
PROGRESS_MIN_SAMPLES = 100_000


def _progress(command: str, n: int):
    """A function stage(text) that prints "nolds-sc COMMAND: text (elapsed s)" on stderr for a
    record of n >= PROGRESS_MIN_SAMPLES samples, and does nothing for a shorter one."""
    t0 = time.perf_counter()
    if n < PROGRESS_MIN_SAMPLES:
        return lambda text: None

    def stage(text):
        _check_interrupt()
        print(f"nolds-sc {command}: {text} ({time.perf_counter() - t0:.1f} s)", file=sys.stderr,
              flush=True)
    return stage


def _json_float(v):
    return float(v) if math.isfinite(v) else None


def _cross_check(res, check):
    """(the text line, a warning or None) of the default call's cross-check."""
    def show(m):
        return _fmt(m["exponent"]) if math.isfinite(m["exponent"]) else f"none ({m['status']})"

    others = ", ".join(f"{m['name'].replace('_dim+1', ' at dim+1')} {show(m)}"
                       for m in check.members if m["name"] != "rosenstein")
    if not math.isfinite(res.exponent):
        return f"  check      {others}", None
    if check.determined and "rosenstein" in check.trusted:
        return (f"  check      agrees with {others}: consensus {_fmt(check.exponent)} "
                f"[{_fmt(check.ci95[0])}, {_fmt(check.ci95[1])}] (--method consensus also "
                "checks Kantz one dimension higher)"), None
    if check.determined:
        return (f"  check      {others}: they agree on {_fmt(check.exponent)} without Rosenstein",
                f"cross-check: Rosenstein ({_fmt(res.exponent)}) disagrees with the other methods, "
                f"which agree on {_fmt(check.exponent)} [{_fmt(check.ci95[0])}, "
                f"{_fmt(check.ci95[1])}] ({', '.join(check.trusted)}); trust neither number alone: "
                "on the validation corpus an estimate the others contradict was often far off "
                "(docs/validation.md)")
    return (f"  check      {others}: {check.reason}",
            f"cross-check: the exponent is not confirmed by a second method: {check.reason}; "
            "the number above rests on Rosenstein alone (its 95 % interval held the reference "
            "on most but not all of the validation corpus, docs/validation.md)")


def _cmd_wolf(args, ts) -> int:
    from ..results import EstimateWarning
    from ..selection import choose_embedding
    from ..wolf import lyap_wolf

    for opt in ("fit", "curve", "max_steps"):
        if getattr(args, opt):
            raise CLIError(f"--{opt.replace('_', '-')} does not apply to --method wolf (it has a "
                           "running estimate, not a divergence curve); --plot draws that")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        emb = choose_embedding(ts.data, tau=args.tau, dim=args.dim, theiler=args.theiler)
        res = lyap_wolf(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler,
                        metric=args.metric)
    surr = None
    if args.surrogates:
        from ..surrogates import surrogate_test

        def exponent(v):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", EstimateWarning)
                return lyap_wolf(v, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler,
                                 evolve=res.params["evolve"], metric=args.metric).exponent

        surr = surrogate_test(ts.data, exponent, n_surrogates=args.surrogates, random_state=0)
    d = res.to_dict()
    params = dict(d["params"], column=_column_param(ts), dt_source=ts.dt_source,
                  auto=list(emb.auto) + list(d["params"]["auto"]))
    payload = {
        "file": ts.path, "method": "wolf", "exponent": d["exponent"],
        "exponent_per_sample": d["exponent_per_sample"], "exponent_bits": d["exponent_bits"],
        "ci95": d["ci95"], "params": params, "fit": {"range": None, "r2": None},
        "n_points": d["n_points"], "n_samples": d["n_samples"],
        "n_replacements": d["n_replacements"], "n_kept": d["n_kept"], "n_failed": d["n_failed"],
        "memory": d["memory"], "running": {"t": d["times"], "exponent": d["running"]},
        "selection": emb.to_dict(),
        "warnings": list(ts.notes) + list(emb.warnings) + list(d["warnings"]),
    }
    surr_line = None
    if surr is not None:
        payload["surrogates"], surr_line, notes = _surrogate_report(surr)
        payload["warnings"].extend(notes)
    p = res.params
    lines = [f"Largest Lyapunov exponent (Wolf et al. 1985) of {_columns_label(ts)} in {ts.path}"]
    if math.isfinite(res.exponent):
        lines.append(f"  exponent   {_fmt(res.exponent)} nats per time unit   95 % interval "
                     f"[{_fmt(res.ci95[0])}, {_fmt(res.ci95[1])}]")
        lines.append(f"             {_fmt(res.exponent_bits)} bits per time unit")
    else:
        lines.append("  exponent   none: no exponential divergence or too short a record (see the "
                     "warnings)")
    lines.append(f"  steps      {res.n_points:,} evolutions of {p['evolve']} samples: "
                 f"{res.n_replacements:,} replaced, {res.n_kept:,} kept, {res.n_failed:,} failed; "
                 f"memory {res.memory:.2f}")
    lines.append(f"  params     dim={p['dim']} tau={_tau_text(p['tau'])} theiler={p['theiler']} dt={_fmt(p['dt'], 6)} "
                 f"scales [{p['scale_min']:.3g}, {p['scale_max']:.3g}] max_angle={p['max_angle']:g}")
    if surr_line:
        lines.append(surr_line)
    notes = payload["warnings"]
    lines.append("  warnings" + ("" if notes else "   none"))
    lines.extend(f"    - {w}" for w in notes)
    outputs = {args.plot: _render(res)} if args.plot else {}
    return _emit(args, payload, "\n".join(lines), outputs)


def _cmd_consensus(args, ts) -> int:
    from ..consensus import lyap_consensus
    from ..results import EstimateWarning
    from ..selection import choose_embedding

    for opt in ("fit", "max_steps", "surrogates"):
        if getattr(args, opt):
            raise CLIError(f"--{opt.replace('_', '-')} does not apply to --method consensus (its "
                           "members choose their own); use --method rosenstein or kantz for it")
    if args.metric != "euclidean":
        raise CLIError("--metric applies to one estimator, not to --method consensus; leave it out")
    stage = _progress("lyap", len(ts))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        stage(f"choosing the embedding of {len(ts):,} samples")
        emb = choose_embedding(ts.data, tau=args.tau, dim=args.dim, theiler=args.theiler)
        stage(f"dim={emb.dim}, tau={_tau_text(emb.tau)}; the consensus members (Rosenstein, Kantz, the "
              "spectrum, each one dimension higher too)")
        res = lyap_consensus(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler)
    stage("done")
    ros = res.rosenstein
    outputs = {}
    if ros is not None and args.curve:
        outputs[args.curve] = _curve_csv(ros)
    if ros is not None and args.plot:
        outputs[args.plot] = _render(ros)
    payload = _lyap_json(ros, ts, emb) if ros is not None else {
        "file": ts.path, "selection": emb.to_dict(), "warnings": list(ts.notes) + list(emb.warnings)}
    d = res.to_dict()
    payload.update(
        method="consensus", exponent=d["exponent"], exponent_per_sample=d["exponent_per_sample"],
        exponent_bits=d["exponent_bits"], ci95=d["ci95"],
        ci95_per_sample=[None if v is None else v * ts.dt for v in d["ci95"]],
        consensus={k: d[k] for k in ("determined", "reason", "trusted", "members", "params")})
    payload["warnings"] = list(payload.get("warnings", [])) + list(res.warnings)
    lines = [f"Largest Lyapunov exponent (consensus of Rosenstein, Kantz and the spectrum) of "
             f"{_columns_label(ts)} in {ts.path}"]
    if res.determined:
        lines.append(f"  exponent   {_fmt(res.exponent)} nats per time unit   95 % interval "
                     f"[{_fmt(res.ci95[0])}, {_fmt(res.ci95[1])}]")
        lines.append(f"             {_fmt(res.exponent_per_sample)} nats per sample, "
                     f"{_fmt(res.exponent_bits)} bits per time unit")
        lines.append(f"  trusted    the median of {', '.join(n for n in res.trusted if 'dim+' not in n)}"
                     " (they agree within "
                     f"{res.params['rtol']:.0%}; the interval spans every member's)")
    else:
        lines.append(f"  exponent   not determined: {res.reason}")
    for m in res.members:
        val = (f"{_fmt(m['exponent'])} [{_fmt(m['ci95'][0])}, {_fmt(m['ci95'][1])}]"
               if math.isfinite(m["exponent"]) else "none")
        lines.append(f"  member     {m['name']:<17} dim={m['dim']}  {val}  ({m['status']})")
    lines.append(f"  params     dim={emb.dim} tau={_tau_text(emb.tau)} theiler={res.params['theiler']} "
                 f"dt={_fmt(ts.dt, 6)} ({ts.dt_source})")
    lines.extend(_embedding_lines(emb))
    notes = payload["warnings"]
    lines.append("  warnings" + ("" if notes else "   none"))
    lines.extend(f"    - {w}" for w in notes)
    return _emit(args, payload, "\n".join(lines), outputs)


def _cmd_lyapspec(args) -> int:
    from ..results import EstimateWarning
    from ..selection import choose_embedding
    from ..spectrum_lyap import lyap_spectrum

    _check_outputs(args, [args.file])
    ts = _read(args, several=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        emb = choose_embedding(ts.data, tau=args.tau, dim=args.dim, theiler=args.theiler)
        res = lyap_spectrum(ts.data, dim=emb.dim, tau=emb.tau, dt=ts.dt, theiler=emb.theiler,
                            n_neighbors=args.neighbors, evolve=args.evolve)
    d = res.to_dict()
    params = dict(d["params"], column=_column_param(ts), dt_source=ts.dt_source,
                  auto=list(emb.auto) + list(d["params"]["auto"]))
    payload = {
        "file": ts.path, "method": "local-linear-qr", "exponents": d["exponents"],
        "ci95": d["ci95"], "exponents_bits": d["exponents_bits"], "spurious": d["spurious"],
        "ridge_sensitivity": d["ridge_sensitivity"], "exponents_reversed": d["exponents_reversed"],
        "zero": d["zero"], "kaplan_yorke": d["kaplan_yorke"],
        "kaplan_yorke_kind": d["kaplan_yorke_kind"], "params": params,
        "n_points": d["n_points"], "selection": emb.to_dict(),
        "warnings": list(ts.notes) + list(emb.warnings) + list(d["warnings"]),
    }
    lines = [f"Lyapunov spectrum of {_columns_label(ts)} in {ts.path} "
             f"(dim={emb.dim}, tau={_tau_text(emb.tau)}, evolve={res.params['evolve']})"]
    for a, (lam, (lo, hi)) in enumerate(zip(res.exponents, res.ci95)):
        tags = []
        if res.spurious[a]:
            tags.append("SPURIOUS / not determined")
        if res.zero == a:
            tags.append("zero exponent (flow direction)")
        lines.append(f"  lambda_{a + 1}  {lam:+.4g} per time unit  [{lo:+.4g}, {hi:+.4g}]"
                     + (f"  {'; '.join(tags)}" if tags else ""))
    from ..spectrum_lyap import kaplan_yorke_text

    lines.append(f"  Kaplan-Yorke dimension {kaplan_yorke_text(res.kaplan_yorke, res.kaplan_yorke_kind)}")
    notes = payload["warnings"]
    lines.append("  warnings" + ("" if notes else "   none"))
    lines.extend(f"    - {w}" for w in notes)
    outputs = {args.plot: _render(res)} if args.plot else {}
    return _emit(args, payload, "\n".join(lines), outputs)


def _cmd_report(args) -> int:
    import time

    from ..io import read_series
    from ..report import STAGES, build_report

    out_dir = args.output
    if not getattr(args, "capture", False):  # a batch checked its directory once
        _check_outputs(args, [args.file])
    ts = _read(args)
    phase = None
    if args.phase_column is not None:
        phase = read_series(args.file, column=args.phase_column, time_column=args.time_column,
                            dt=args.dt, time_as_data=False).data
    t0 = time.perf_counter()
    import matplotlib

    matplotlib.use("Agg", force=True)  # the command draws off screen (the library keeps the backend)

    def progress(stage):
        if not args.quiet:
            k = STAGES.index(stage) + 1 if stage in STAGES else 0
            print(f"nolds-sc report: [{k}/{len(STAGES)}] {stage} "
                  f"({time.perf_counter() - t0:.1f} s)", file=sys.stderr, flush=True)

    files, summary = build_report(ts, phase=phase, period=args.period, surrogates=args.surrogates,
                                  progress=progress)
    os.makedirs(out_dir, exist_ok=True)
    _write_all({os.path.join(out_dir, name): data for name, data in files.items()})
    if getattr(args, "capture", False):
        return dict(summary, output=out_dir)
    if not args.quiet:
        print(f"nolds-sc report: done in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    ros = summary["exponents"]["rosenstein"]
    print(f"wrote {len(files)} files to {out_dir}/ (open {os.path.join(out_dir, 'index.html')}); "
          f"Rosenstein exponent {_fmt(ros['exponent'])} per time unit")
    return 0


def _cmd_plot(args) -> int:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    from .. import plots
    from ..io import read_series

    _check_outputs(args, [args.file])
    cols = [_column(c.strip()) for c in args.columns.split(",")] if args.columns else None
    ts = read_series(args.file, column=cols if cols else args.column,
                     time_column=args.time_column, dt=args.dt, time_as_data=False)
    x = ts.data
    tau = args.tau
    if tau is None and x.ndim == 1 and args.kind in ("phase3d", "phase2d", "section"):
        from ..selection import choose_embedding

        tau = choose_embedding(x, dim=3).tau
    if args.kind in ("phase3d", "phase2d"):
        ax = plots.plot_phase_portrait(x, dim=3 if args.kind == "phase3d" else 2, tau=tau or 1,
                                       labels=list(ts.columns) if x.ndim == 2 else None)
        data = _png_of(ax.figure)
    elif args.kind == "series":
        if x.ndim != 1:
            raise CLIError("--kind series takes one --column")
        data = _render_fn(plots.plot_series, ts.time, x, ylabel=ts.columns[0])
    elif args.kind == "spectrum":
        from ..spectrum import power_spectrum

        data = _render(power_spectrum(x if x.ndim == 1 else x[:, 0], dt=ts.dt))
    else:
        from ..embed import delay_embed
        from ..poincare import poincare_section

        if x.ndim == 2:
            pts, labels = x, list(ts.columns)
        else:  # three delay coordinates: the plane through the first leaves a 2-D picture
            t_ = tau or 1
            pts = np.asarray(delay_embed(x, 3, t_))
            c = ts.columns[0]
            labels = [f"{c}(t)", f"{c}(t + {t_} dt)", f"{c}(t + {2 * t_} dt)"]
        data = _render(poincare_section(pts, plane=(0, float(pts[:, 0].mean())), dt=ts.dt),
                       labels=labels)
    plt.close("all")
    _write_all({args.output: data})
    print(f"wrote {args.output}")
    return 0


def _png_of(fig) -> bytes:
    """The figure's bytes in the format of the --plot path (PNG by default)."""
    buf = _io.BytesIO()
    fig.savefig(buf, format=_FIG_FORMAT, dpi=110)
    return buf.getvalue()


def _render_fn(fn, *a, **kw) -> bytes:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 4.8), layout="constrained")
    try:
        fn(*a, ax=ax, **kw)
        return _png_of(fig)
    finally:
        plt.close(fig)  # a batch renders many figures in one process


def _cmd_spectrum(args) -> int:
    from ..spectrum import power_spectrum

    _check_outputs(args, [args.file])
    if args.nperseg is not None and args.method != "welch":
        raise CLIError(f"--nperseg applies to --method welch only, not {args.method}; leave it out")
    ts = _read(args)
    if args.nperseg is not None and args.nperseg > len(ts):
        raise CLIError(f"--nperseg {args.nperseg:,} exceeds the record's {len(ts):,} samples; give "
                       f"at most {len(ts):,} (or leave it out: the default is chosen from the length)")
    res = power_spectrum(ts.data, dt=ts.dt, method=args.method, nperseg=args.nperseg,
                         n_peaks=args.peaks)
    d = res.to_dict()
    payload = {"file": ts.path, "column": ts.columns[0], "method": res.method,
               "frequency": d["frequency"], "power": d["power"],
               "peaks": [{"frequency": q["frequency"], "power": q["power"],
                          "fraction": q["fraction"], "line": q["line"]} for q in res.peaks],
               "broadband": d["broadband"], "params": {**d["params"], "dt_source": ts.dt_source},
               "warnings": list(ts.notes) + list(d["warnings"])}
    b = res.broadband
    lines = [f"Power spectrum of column {ts.columns[0]!r} in {ts.path} ({res.method}, "
             f"resolution {res.params['resolution']:.4g} cycles per time unit)",
             f"  class      {b['class']}: {100 * b['fraction_outside_lines']:.1f} % of the power "
             f"outside spectral lines, flatness {b['flatness']:.3g}"]
    for q in res.peaks[:args.peaks]:
        lines.append(f"  peak       {q['frequency']:.5g} cycles per time unit, {100 * q['fraction']:.1f} % "
                     f"of the power{' (line)' if q['line'] else ''}")
    outputs = {args.plot: _render(res)} if args.plot else {}
    return _emit(args, payload, "\n".join(lines), outputs)


def _cmd_poincare(args) -> int:
    from ..io import list_columns, read_series
    from ..poincare import poincare_section, stroboscopic_section

    _check_outputs(args, [args.file])
    plane = None
    if args.plane:
        try:
            j, value = args.plane.split(":")
            plane = int(j), float(value)
        except ValueError:
            raise CLIError(f"--plane expects J:VALUE (index and number), got {args.plane!r}") from None
        if not math.isfinite(plane[1]):
            raise CLIError(f"--plane {args.plane}: VALUE must be a finite number")
    if args.columns:
        cols = [_column(c.strip()) for c in args.columns.split(",") if c.strip()]
    else:
        names, tcol = list_columns(args.file)
        exclude = {tcol, args.time_column, args.phase_column} - {None}
        cols = [n for n in names if n not in exclude] or names
    extra = [] if args.phase_column is None else [args.phase_column]
    ts = read_series(args.file, column=cols + extra, time_column=args.time_column, dt=args.dt,
                     time_as_data=False)
    if plane is not None and not 0 <= plane[0] < len(cols):
        raise CLIError(f"--plane {args.plane}: J = {plane[0]} is not an index into the "
                       f"{len(cols)} state column(s) {', '.join(map(str, cols))} (0-based)")
    data = ts.data.reshape(len(ts), -1)
    pts, ph = data[:, : len(cols)], data[:, len(cols)] if extra else None
    columns = ts.columns[: len(cols)]
    if plane is not None:
        res = poincare_section(pts, plane=plane, direction=args.direction, dt=ts.dt,
                               t0=ts.t0, interpolation=args.interpolation)
    elif args.period is not None:
        res = stroboscopic_section(ts.time, pts, period=args.period, phase0=args.phase0,
                                   interpolation=args.interpolation)
    else:
        res = stroboscopic_section(ts.time, pts, phase=ph, phase0=args.phase0,
                                   interpolation=args.interpolation)
    payload = {"file": ts.path, "columns": list(columns), "kind": res.kind,
               "n_points": res.n_points, "times": res.times.tolist(), "points": res.points.tolist(),
               "params": res.params, "warnings": list(ts.notes) + list(res.warnings)}
    lines = [f"{res.kind.capitalize()} section of {', '.join(columns)} in {ts.path}: "
             f"{res.n_points} points"]
    if res.n_points:
        pts_ = res.points.reshape(res.n_points, -1)
        lines.append("  range      " + ", ".join(
            f"{c} [{_fmt(float(pts_[:, j].min()))}, {_fmt(float(pts_[:, j].max()))}]"
            for j, c in enumerate(columns)))
        if res.n_points > 1:
            gaps = np.diff(res.times)
            lines.append(f"  times      {_fmt(float(res.times[0]))} .. {_fmt(float(res.times[-1]))}, "
                         f"mean return time {_fmt(float(gaps.mean()))} "
                         f"(min {_fmt(float(gaps.min()))}, max {_fmt(float(gaps.max()))})")
        lines.append("  points     --json lists them all; --plot draws them in the section's "
                     "own coordinates")
    text = "\n".join(lines) + "".join(f"\n  warning    {w}" for w in payload["warnings"])
    outputs = {args.plot: _render(res, labels=list(columns))} if args.plot else {}
    return _emit(args, payload, text, outputs)


def _cmd_delay(args) -> int:
    from ..delay import autocorrelation, mutual_information, select_delay
    from ..results import EstimateWarning
    from ..selection import default_max_lag

    _check_outputs(args, [args.file])
    ts = _read(args)
    if args.max_lag is not None and args.max_lag >= len(ts) // 2:
        raise CLIError(f"--max-lag {args.max_lag:,} needs a record of more than twice as many "
                       f"samples, this one has {len(ts):,}; give at most {len(ts) // 2 - 1:,}")
    max_lag = default_max_lag(ts.data) if args.max_lag is None else args.max_lag
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        if args.method == "mi":
            curve = mutual_information(ts.data, max_lag, bins=args.bins)
        else:
            curve = autocorrelation(ts.data, max_lag)
        choice = select_delay(curve, rule=args.rule)
    payload = {
        "file": ts.path, "column": ts.columns[0], "method": curve.kind, "tau": choice.tau,
        "tau_time": choice.tau * ts.dt, "dt": ts.dt, "rule": choice.rule,
        "fallback": choice.fallback,
        "curve": {"lags": curve.lags.tolist(), "values": curve.values.tolist()},
        "params": curve.params, "warnings": list(ts.notes) + list(choice.warnings),
    }
    unit = "nats" if curve.kind == "mutual_information" else ""
    text = "\n".join(
        [f"Delay for column {ts.columns[0]!r} in {ts.path} ({curve.kind.replace('_', ' ')})",
         f"  tau        {choice.tau} samples = {_fmt(choice.tau * ts.dt, 6)} time units",
         f"  rule       {choice.rule}",
         f"  curve      lag 0..{curve.lags[-1]}: {_fmt(curve.values[0])} {unit} at lag 0, "
         f"{_fmt(curve.values[choice.tau])} {unit} at tau"]
        + [f"  warning    {w}" for w in payload["warnings"]])
    outputs = {args.plot: _render(choice, dt=ts.dt)} if args.plot else {}
    return _emit(args, payload, text, outputs)


def _cmd_dim(args) -> int:
    from ..results import EstimateWarning
    from ..selection import choose_embedding

    _check_outputs(args, [args.file])
    ts = _read(args)
    from ..fnn import cao, false_nearest_neighbors, select_dimension

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", EstimateWarning)
        emb = choose_embedding(ts.data, tau=args.tau, dim=1, theiler=args.theiler)
        dims = range(1, args.max_dim + 1)
        if args.method == "fnn":
            res = false_nearest_neighbors(ts.data, tau=emb.tau, dims=dims, rtol=args.rtol,
                                          atol=args.atol, theiler=emb.theiler)
        else:
            res = cao(ts.data, tau=emb.tau, dims=dims, theiler=emb.theiler)
        choice = select_dimension(res)
    curve = {"dims": res.dims.tolist(), "values": choice.values.tolist()}
    if args.method == "fnn":
        curve.update(fraction_rtol=res.fraction_rtol.tolist(), fraction_atol=res.fraction_atol.tolist())
    else:
        curve.update(E1=res.E1.tolist(), E2=res.E2.tolist())
    payload = {
        "file": ts.path, "column": ts.columns[0], "method": args.method, "dim": choice.dim,
        "rule": choice.rule, "fallback": choice.fallback, "curve": curve,
        "params": {**res.params, "tau": emb.tau, "theiler": emb.theiler,
                   "auto": [a for a in emb.auto if a != "dim"]},
        "warnings": list(ts.notes) + list(emb.warnings) + list(choice.warnings),
    }
    vals = ", ".join(f"{d}:{v:.3g}" for d, v in zip(res.dims, choice.values))
    text = "\n".join(
        [f"Embedding dimension for column {ts.columns[0]!r} in {ts.path} ({args.method})",
         f"  dim        {choice.dim}   ({choice.rule})",
         f"  tau        {emb.tau}{' (auto)' if 'tau' in emb.auto else ''}   theiler {emb.theiler}"
         f"{' (auto)' if 'theiler' in emb.auto else ''}",
         f"  curve      {vals}"]
        + [f"  warning    {w}" for w in payload["warnings"]])
    outputs = {args.plot: _render(res)} if args.plot else {}
    return _emit(args, payload, text, outputs)


# ---- several files: one row each, on local processes or a Dask cluster ----

def _batch_one(args):
    """Run one file's command in a worker; a user-facing error becomes {"file", "error"}."""
    try:
        return args.func(args)
    except (CLIError, ValueError, TypeError, OSError) as exc:
        return {"file": args.file, "error": str(exc) or exc.__class__.__name__}


def _lyap_row(path, d) -> dict:
    p = d.get("params", {})
    lo, hi = d.get("ci95") or (None, None)
    row = {"file": path, "method": d.get("method"), "exponent": d.get("exponent"),
           "ci95_low": lo, "ci95_high": hi, "exponent_bits": d.get("exponent_bits"),
           "exponent_per_sample": d.get("exponent_per_sample"), "dim": p.get("dim"),
           "tau": _tau_text(p.get("tau")), "theiler": p.get("theiler"), "dt": p.get("dt"),
           "divergence": d.get("divergence"), "r2": (d.get("fit") or {}).get("r2"),
           "n_points": d.get("n_points"), "n_warnings": len(d.get("warnings", [])),
           "warnings": " | ".join(d.get("warnings", []))}
    if "surrogates" in d:
        row["surrogate_p"] = d["surrogates"]["p_value"]
        row["surrogate_reject"] = d["surrogates"]["reject"]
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
        print(json.dumps({"files": payloads, "n_files": len(files), "n_failed": len(failed)},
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


def main(argv=None) -> int:
    """Run the CLI with `argv` (default sys.argv[1:]) and return the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse prints its own message
        return int(exc.code) if isinstance(exc.code, int) else 2
    global _FIG_FORMAT
    _FIG_FORMAT = "png"
    previous = _watch_interrupts()
    try:
        files = [args.file] if isinstance(getattr(args, "file", None), str) else \
            list(getattr(args, "file", None) or [])
        if getattr(args, "batch", None) is not None:
            from ..engine import expand_paths

            files = expand_paths(args.file)
        _check_outputs(args, files)  # every output path, before anything is read
        _first_run_notice(args)
        if getattr(args, "batch", None) is not None:
            if len(files) > 1 or getattr(args, "table", None):
                return _run_batch(args, files)
            args.file = files[0]
        return args.func(args)
    except BrokenPipeError:  # output piped into e.g. `head`, which closed early
        sys.stderr.close()
        return 0
    except (CLIError, ValueError, TypeError, OSError) as exc:
        msg = str(exc) or exc.__class__.__name__
        print(f"nolds-sc: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        return _interrupted(exc)
    except SystemError as exc:  # Ctrl-C inside a numba kernel surfaces as a SystemError
        if _from_interrupt(exc) or _seen_interrupt():
            return _interrupted(exc)
        raise
    except Exception as exc:
        # Ctrl-C while numba compiles can land in a ctypes callback, which swallows the
        # KeyboardInterrupt ("Exception ignored on calling ctypes callback") and leaves numba to
        # fail with an unrelated error (RuntimeError: no compiled object yet): it is still the
        # user's interrupt
        if _seen_interrupt():
            return _interrupted(KeyboardInterrupt())
        raise
    finally:
        _restore_interrupts(previous)


def _first_run_notice(args) -> None:
    """One line on stderr when the command's kernels are not in numba's cache yet."""
    from ..warmup import first_run_notice

    command = getattr(args, "command", None) or getattr(args, "cmd", None)
    if command is None:
        return
    msg = first_run_notice(command)
    if msg:
        print(msg, file=sys.stderr, flush=True)


def main_entry() -> None:  # console-script entry point
    sys.exit(main())

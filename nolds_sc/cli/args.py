"""Argument types and the option groups the subcommands share (input, embedding, batch, output)."""
from __future__ import annotations

import argparse
import math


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


def _auto_tau(text: str):
    """--tau: a delay in samples or auto; a non-integral number is most likely a sampling
    interval given as nolds' `tau`, and the message says where it goes."""
    try:
        return _auto_int(text, 1)
    except argparse.ArgumentTypeError:
        try:
            value = float(text)
        except ValueError:
            value = None
        if value is not None and value > 0 and not value.is_integer():
            raise argparse.ArgumentTypeError(
                f"expected a delay in samples (an integer) or 'auto', got {text!r}; a sampling "
                f"interval goes in --dt {text} (nolds' `tau` is --dt here)") from None
        raise


def _auto_taus(text: str):
    """--tau of a command that embeds several channels: T, T1,T2,... (one per channel) or auto."""
    if "," not in text:
        return _auto_tau(text)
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
        kind = (_auto_taus if several and name == "tau" else _auto_tau if name == "tau"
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

"""What every command needs: the error type, number formatting, reading the input column(s)."""
from __future__ import annotations

import math

from .args import _column


class CLIError(Exception):
    """A user-facing error raised inside a subcommand."""


def _fmt(v, digits=4):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{digits}g}"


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

"""Reading records (with nolds_sc.io_text, its file formats, the only modules that import pandas).

read_series    read one or several columns of a CSV, whitespace text (.txt/.dat) or .npy file
list_columns   the column names of a file and which one is the time column
TimeSeries     what read_series returns: the values, their column names and the sampling interval
TIME_COLUMN_NAMES  names recognised as a time column when none is given

Formats. ``.npy``: a 1-D or 2-D array (columns are named "0", "1", ...). Text tables: the
separator is sniffed from the first data line: comma, semicolon (a semicolon or tab file may use
decimal commas), tab, else whitespace (``.txt``, ``.dat``, TISEAN output); lines starting with
``#`` are comments, header optional. Without a header the columns are named "0", "1", ... A text
table may be gzip-, bz2- or xz-compressed whatever its name (recognised by its first bytes), and
UTF-8 (with or without a byte-order mark), UTF-16 with a byte-order mark, or else Latin-1 (a
note says so). A binary file, or a text file named ``.npy``, is refused with a message saying so.
Values so large (or so small) that their squares overflow (or underflow) float64 are refused:
rescale the column.

Every error names the file, the column and the data row (1-based, counting data rows after
the header) and, where it can, the line of the file, and says how to fix it.
"""
from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field

import numpy as np

from .io_text import _check_npy, _file_line_of_row, _read_table

__all__ = ["read_series", "list_columns", "TimeSeries", "TIME_COLUMN_NAMES"]

#: Column names (case-insensitive, units in brackets ignored) taken as the time column.
TIME_COLUMN_NAMES = ("t", "time", "time_s", "t_s")
#: Relative tolerance on the time step (allows for rounding of printed times).
TIME_STEP_RTOL = 1e-3


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class TimeSeries:
    """A record read from a file.

    Attributes
    ----------
    data : ndarray, shape (n,) for one column or (n, c) for several
        float64 values, read-only.
    columns : tuple of str
        Names of the returned columns, in order.
    dt : float
        Sampling interval in time units (1.0 when neither a time column nor `dt` was given).
    dt_source : str
        Where `dt` came from: ``"time column 't'"``, ``"given"`` or ``"default (no time column)"``.
    time_column : str or None
        The time column used, if any.
    t0 : float
        First time stamp (0.0 without a time column).
    path : str
        The file that was read.
    notes : tuple of str
        Choices made on the user's behalf (for example which column was taken).
    """

    data: np.ndarray
    columns: tuple[str, ...]
    dt: float
    dt_source: str
    time_column: str | None
    t0: float
    path: str
    notes: tuple[str, ...] = field(default=())

    def __post_init__(self):
        arr = np.array(self.data, dtype=np.float64, copy=True)
        arr.setflags(write=False)
        object.__setattr__(self, "data", arr)

    def __len__(self) -> int:
        return int(self.data.shape[0])

    @property
    def time(self) -> np.ndarray:
        """Time stamps t0 + i * dt."""
        return self.t0 + self.dt * np.arange(len(self))


def _norm(name: str) -> str:
    name = re.sub(r"[\[(].*?[\])]", "", str(name)).strip().lower()
    return name




def _resolve(spec, names: list[str], what: str, path: str) -> int:
    """Index of column `spec` (name, case-insensitive name, or 0-based index)."""
    avail = ", ".join(repr(n) for n in names)
    if isinstance(spec, (int, np.integer)) and not isinstance(spec, bool):
        if 0 <= spec < len(names):
            return int(spec)
        raise ValueError(f"{path}: {what} index {spec} is out of range: the file has {len(names)} "
                         f"column(s) ({avail}); indices are 0-based")
    spec = str(spec)
    if spec in names:
        return names.index(spec)
    lowered = [n.lower() for n in names]
    if spec.lower() in lowered:
        return lowered.index(spec.lower())
    if spec.isdigit() and int(spec) < len(names):
        return int(spec)
    raise ValueError(f"{path}: unknown {what} {spec!r}; available columns: {avail}")


def _numeric_column(df, idx: int, name: str, path: str, header: bool) -> np.ndarray:
    import pandas as pd

    col = df.iloc[:, idx]
    if not pd.api.types.is_numeric_dtype(col):
        conv = pd.to_numeric(col, errors="coerce")
        bad = conv.isna() & col.notna()
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0]) + 1
            line = _file_line_of_row(path, header, row)
            where = f"data row {row}" + (f" (line {line} of the file)" if line else "")
            raise ValueError(
                f"{path}: column {name!r}, {where}: {str(col.iloc[row - 1])!r} is not a number; "
                "fix or remove that row (only numeric values are allowed)"
            )
        col = conv
    values = col.to_numpy(dtype=np.float64, na_value=np.nan)
    _check_finite(values, name, path, header)
    return values


def _check_scale(values: np.ndarray, name: str, path: str) -> None:
    """Refuse values whose squares (distances, variances) overflow or underflow float64."""
    n = max(values.size, 1)
    big = float(np.max(np.abs(values))) if values.size else 0.0
    high = math.sqrt(np.finfo(np.float64).max / (100.0 * n))
    low = math.sqrt(np.finfo(np.float64).tiny) * 1e4
    if big > high:
        k = math.ceil(math.log10(big / high)) + 1
        raise ValueError(
            f"{path}: column {name!r} has values up to {big:.3g} in magnitude: their squares and "
            f"sums overflow float64 (at most about {high:.1g} for {n:,} samples); rescale the "
            f"column first (divide it by 1e{k} or more)")
    if 0.0 < big < low:
        k = math.ceil(math.log10(low / big)) + 1
        raise ValueError(
            f"{path}: column {name!r} has no value larger than {big:.3g} in magnitude: their "
            f"squares underflow float64 (below about {low:.1g}); rescale the column first "
            f"(multiply it by 1e{k} or more)")


def _check_finite(values: np.ndarray, name: str, path: str, header: bool | None) -> None:
    bad = ~np.isfinite(values)
    if bad.any():
        row = int(np.flatnonzero(bad)[0]) + 1
        line = _file_line_of_row(path, header, row) if header is not None else None
        where = f"data row {row}" + (f" (line {line} of the file)" if line else "")
        raise ValueError(
            f"{path}: column {name!r} has {int(bad.sum()):,} missing, NaN or infinite value(s), "
            f"the first at {where}; remove or interpolate them before the analysis"
        )


def _time_step(t: np.ndarray, name: str, path: str) -> float:
    if t.size < 2:
        raise ValueError(f"{path}: time column {name!r} has fewer than 2 samples; cannot derive dt")
    steps = np.diff(t)
    if np.any(steps <= 0):
        row = int(np.flatnonzero(steps <= 0)[0]) + 2
        raise ValueError(
            f"{path}: time column {name!r} is not strictly increasing (at data row {row}); "
            "sort the record and remove duplicate time stamps"
        )
    dt = (t[-1] - t[0]) / (t.size - 1)
    dev = np.abs(steps - dt)
    tol = TIME_STEP_RTOL * dt
    if np.any(dev > tol):
        k = int(np.argmax(dev > tol))
        raise ValueError(
            f"{path}: time column {name!r} is not uniformly sampled: the step from data row {k + 1} "
            f"to {k + 2} is {steps[k]:.6g}, the mean step is {dt:.6g} (tolerance {TIME_STEP_RTOL:.1%}); "
            "resample the record onto a uniform grid first (for example numpy.interp or "
            "pandas' resample/interpolate)"
        )
    return float(dt)




def read_series(path, *, column=None, time_column=None, dt=None,
                time_as_data: bool = True) -> TimeSeries:
    """Read one or several numeric columns of a record.

    Parameters
    ----------
    path : str or path-like
        A ``.csv``, whitespace-separated text (``.txt``, ``.dat``, ...) or ``.npy`` file.
    column : str, int, sequence of those, or None
        Column name (exact, else case-insensitive) or 0-based index; a list gives an (n, c)
        array for multivariate work. None takes the first column that is not the time column.
    time_column : str, int or None
        Column holding the time stamps. None looks for a column named t, time, time_s or t_s
        (case-insensitive, units in brackets ignored). It must be uniformly sampled; it gives dt.
    dt : float or None
        Sampling interval in time units; overrides the time column. Default 1.0 (per sample)
        when neither is available.
    time_as_data : bool
        False refuses to return the time column (given or detected by its name) as a data
        column unless `dt` is given (the command line's rule: time stamps are not a signal).
        A `time_column` that is also in `column` is always refused.

    Returns
    -------
    TimeSeries

    Raises
    ------
    FileNotFoundError
        The file does not exist.
    ValueError
        Empty file, unknown column, text in a numeric column, NaN or inf, non-uniform or
        non-increasing time column, or a non-positive dt. The message names the file, the
        column and the row.
    """
    path = _check_path(os.fspath(path), empty=True)
    if dt is not None:
        if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a positive number of time units, got {dt!r}")
        dt = float(dt)
    notes = []
    names, getcol = _open_record(path, notes)
    idxs, single, t_idx = _choose_columns(path, names, column, time_column, time_as_data, dt,
                                          notes)
    cols = [getcol(i) for i in idxs]
    for i, v in zip(idxs, cols):
        _check_scale(v, names[i], path)
    t0, tname = 0.0, None
    if t_idx is not None and t_idx not in idxs:
        t = getcol(t_idx)
        step = _time_step(t, names[t_idx], path)
        t0, tname = float(t[0]), names[t_idx]
        if dt is None:
            dt, source = step, f"time column {tname!r}"
        else:
            source = "given"
            if abs(step - dt) > TIME_STEP_RTOL * dt:
                notes.append(f"dt={dt:g} was given but time column {tname!r} has step "
                             f"{step:.6g}; using the given dt")
    elif dt is None:
        dt, source = 1.0, "default (no time column)"
    else:
        source = "given"
    data = cols[0] if single else np.column_stack(cols)
    return TimeSeries(data=data, columns=tuple(names[i] for i in idxs), dt=float(dt),
                      dt_source=source, time_column=tname, t0=t0, path=path, notes=tuple(notes))


def _check_path(path: str, empty: bool = False) -> str:
    """The path, if it names a file (and, with `empty`, a non-empty one)."""
    if not os.path.exists(path):
        raise FileNotFoundError(f"{path}: no such file")
    if os.path.isdir(path):
        raise ValueError(f"{path}: is a directory, not a data file")
    if empty and os.path.getsize(path) == 0:
        raise ValueError(f"{path}: the file is empty (0 bytes)")
    return path


def _open_record(path: str, notes: list):
    """(column names, getcol(i) -> the i-th column as float64, checked) of a .npy or text file."""
    if not path.lower().endswith(".npy"):
        df, header = _read_table(path, notes)
        names = list(df.columns) if header else [str(i) for i in range(df.shape[1])]
        df.columns = names
        return names, lambda i: _numeric_column(df, i, names[i], path, header)
    _check_npy(path)
    try:
        arr = np.load(path, allow_pickle=False)
    except Exception as exc:
        raise ValueError(f"{path}: not a readable .npy file ({exc})") from None
    if arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    if arr.ndim != 2 or arr.shape[0] == 0:
        raise ValueError(f"{path}: expected a non-empty 1-D or 2-D array, got shape {arr.shape}")
    if not np.issubdtype(arr.dtype, np.number):
        raise ValueError(f"{path}: array dtype {arr.dtype} is not numeric")
    names = [str(i) for i in range(arr.shape[1])]

    def getcol(i):
        if np.issubdtype(arr.dtype, np.complexfloating):
            raise ValueError(f"{path}: the array is complex ({arr.dtype}); save its real "
                             "part, modulus or phase as a real array")
        with np.errstate(over="ignore"):
            v = arr[:, i].astype(np.float64)
        _check_finite(v, names[i], path, None)
        return v

    return names, getcol


def _choose_columns(path, names, column, time_column, time_as_data, dt, notes):
    """(indices of the data columns, whether one column was asked for, index of the time
    column or None), with the refusals of read_series."""
    t_idx = None
    if time_column is not None:
        t_idx = _resolve(time_column, names, "time column", path)
    else:
        t_idx = next((i for i, n in enumerate(names) if _norm(n) in TIME_COLUMN_NAMES), None)
    if column is None:
        candidates = [i for i in range(len(names)) if i != t_idx]
        if not candidates:
            raise ValueError(f"{path}: the only column is the time column {names[t_idx]!r}; "
                             "there is no data column to analyse")
        idxs = [candidates[0]]
        if len(candidates) > 1:
            notes.append(f"no column given: using {names[idxs[0]]!r} "
                         f"(columns: {', '.join(names)}); choose one with column=/--column")
        single = True
    elif isinstance(column, (list, tuple)):
        if not column:
            raise ValueError("column list is empty; name at least one column")
        idxs = [_resolve(c, names, "column", path) for c in column]
        single = False
    else:
        idxs = [_resolve(column, names, "column", path)]
        single = True
    if t_idx is not None and t_idx in idxs:
        if time_column is not None:
            raise ValueError(f"{path}: column {names[t_idx]!r} is given both as the time column "
                             "and as a data column; give the time stamps to --time-column "
                             "(time_column=) and the signal to --column (column=), two "
                             "different columns")
        if not time_as_data and dt is None:
            others = ", ".join(repr(n) for i, n in enumerate(names) if i != t_idx) or "none"
            raise ValueError(f"{path}: column {names[t_idx]!r} is the time column (recognised by "
                             f"its name), not a signal; choose a data column ({others})")
    return idxs, single, t_idx


def list_columns(path) -> tuple[list[str], str | None]:
    """(names of the columns of `path`, name of the detected time column or None)."""
    path = _check_path(os.fspath(path))
    if path.lower().endswith(".npy"):
        _check_npy(path)
        try:
            arr = np.load(path, mmap_mode="r", allow_pickle=False)
        except Exception as exc:
            raise ValueError(f"{path}: not a readable .npy file ({exc})") from None
        names = [str(i) for i in range(1 if arr.ndim == 1 else arr.shape[1])]
    else:
        df, header = _read_table(path)
        names = list(df.columns) if header else [str(i) for i in range(df.shape[1])]
    tcol = next((n for n in names if _norm(n) in TIME_COLUMN_NAMES), None)
    return names, tcol

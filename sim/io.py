"""CSV output: the contract between ``sim`` and the analysis package.

Index
-----
write_csv(record, path, ...)   plain CSV, one header row, first column t_s (uniform), atomic write
write_impacts_csv(log, path)   the impact log as CSV (one row per impact), atomic write
CSV_COLUMNS                    default columns with their units in the names

Format: comma-separated, one header row, no comment lines; ``t_s`` first and uniformly
sampled; other columns in SI units named ``<quantity>_<unit>``. ``x_c5_m``/``y_c5_m`` are the
mass centre of the recorded link (link 5 unless ``record.link`` says otherwise).
"""
from __future__ import annotations

import numpy as np

from nolds_sc.atomic import atomic_write, current_umask  # noqa: F401 (sim's writer is nolds_sc's)

from .results import ImpactLog, SimRecord

__all__ = ["write_csv", "write_impacts_csv", "CSV_COLUMNS"]

#: The columns a record can write: each is the SimRecord field of the same name.
CSV_COLUMNS = ("t_s", "x_c5_m", "y_c5_m", "theta1_rad", "omega1_rad_s", "x_slider_m",
               "bend_c5_rad")


def _time_decimals(dt: float) -> int:
    for d in range(0, 10):
        if abs(round(dt, d) - dt) < 1e-12:
            return d
    return 10


def write_csv(record: SimRecord, path, *, columns=CSV_COLUMNS, digits: int = 7,
              decimals: int | None = None) -> None:
    """Write ``record`` as CSV to ``path``, whole or not at all.

    Parameters
    ----------
    record : SimRecord
    path : str or os.PathLike
    columns : sequence of str
        Subset of :data:`CSV_COLUMNS`; ``t_s`` is always written first.
    digits : int
        Significant digits of the data columns (``t_s`` gets as many decimals as ``dt_s`` and
        the first sample time need, so the printed times stay exactly uniform).
    decimals : int, optional
        Fixed number of decimals for the data columns instead of ``digits`` (smaller files:
        6 decimals is 1 micrometre for the ``_m`` columns).

    Notes
    -----
    The file is written to a temporary file in the same directory and moved into place with
    ``os.replace``, so a reader never sees a partial file.
    """
    cols = ["t_s"] + [c for c in columns if c != "t_s"]
    for c in cols:
        if c not in CSV_COLUMNS:
            raise ValueError(f"unknown column {c!r}; choose from {CSV_COLUMNS}")
    if not (isinstance(digits, int) and 3 <= digits <= 17):
        raise ValueError(f"digits = {digits!r}; need an integer in [3, 17]")
    if decimals is not None and not (isinstance(decimals, int) and 0 <= decimals <= 15):
        raise ValueError(f"decimals = {decimals!r}; need an integer in [0, 15] or None")
    data = np.column_stack([getattr(record, c) for c in cols])
    t0 = float(record.t_s[0]) if len(record) else 0.0
    dec = max(_time_decimals(record.dt_s), _time_decimals(t0))
    body = f"%.{decimals}f" if decimals is not None else f"%.{digits}g"
    fmt = [f"%.{dec}f"] + [body] * (len(cols) - 1)
    _atomic_savetxt(path, cols, data, fmt)


def _atomic_savetxt(path, cols, data, fmt) -> None:
    def write(fh):
        fh.write(",".join(cols) + "\n")
        np.savetxt(fh, data, fmt=fmt, delimiter=",")

    atomic_write(path, write, suffix=".csv")


def write_impacts_csv(log: ImpactLog, path) -> None:
    """Write the :class:`~sim.results.ImpactLog` `log` as CSV (columns named with their units)
    to the file `path`, whole or not at all (`atomic_write`)."""
    cols = list(log.__dataclass_fields__)
    if len(log):
        data = np.column_stack([getattr(log, c) for c in cols])
    else:
        data = np.zeros((0, len(cols)))
    _atomic_savetxt(path, cols, data, "%.12g")

"""Sweep tables and figures: CSV (or Parquet) written whole, read back with numbers parsed, and
the ground truth against a parameter (moved out of sim.sweep, which re-exports them).

write_table(rows, path)   CSV, or Parquet when the path ends in .parquet (needs pyarrow)
read_table(path)          the rows back (numbers parsed, empty cells None)
plot_sweep(rows, path)    the ground-truth exponent against omega0 (or another parameter)
"""
from __future__ import annotations

import io
import math
from typing import Sequence

from nolds_sc.atomic import atomic_write, write_all

__all__ = ["write_table", "read_table", "plot_sweep"]


def _columns(rows: Sequence[dict]) -> list[str]:
    return list(dict.fromkeys(c for r in rows for c in r))


def write_table(rows: Sequence[dict], path: str) -> None:
    """Write rows (dicts) as one tidy table: CSV, or Parquet for a ``.parquet`` path."""
    cols = _columns(rows)
    if path.endswith(".parquet"):
        import pandas as pd

        buf = io.BytesIO()
        pd.DataFrame(rows, columns=cols).to_parquet(buf, index=False)
        write_all({path: buf.getvalue()})
        return
    import csv

    def emit(fh):
        w = csv.DictWriter(fh, fieldnames=cols, lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({c: _cell(r.get(c, "")) for c in cols})
    atomic_write(path, emit)


def _cell(v):
    if isinstance(v, float):  # numpy floats too
        return "" if math.isnan(v) else repr(float(v))
    return v


#: Columns that hold text whatever they look like: a point key is 12 hex digits, which can be all
#: decimal digits ("410166581154") or read as a float ("1e5..."), and must come back as written.
TEXT_COLUMNS = ("key", "error", "record", "material")


def read_table(path: str) -> list[dict]:
    """Rows of a table written by ``write_table`` (numbers parsed, empty cells None, the
    TEXT_COLUMNS kept as text); `path` is its file, CSV or, ending in ``.parquet``, Parquet (read
    with pandas)."""
    if path.endswith(".parquet"):
        import pandas as pd

        return pd.read_parquet(path).to_dict("records")
    import csv

    with open(path, newline="", encoding="utf-8") as fh:
        return [{k: (v or None) if k in TEXT_COLUMNS else _parse(v) for k, v in r.items()}
                for r in csv.DictReader(fh)]


def _parse(v: str):
    if v == "":
        return None
    if v in ("True", "False"):
        return v == "True"
    try:
        f = float(v)
    except ValueError:
        return v
    return int(f) if f.is_integer() and "." not in v and "e" not in v.lower() else f


# ---- figure ----

def plot_sweep(rows: Sequence[dict], path: str, *, x: str = "omega0_rad_s",
               y: str = "gt_exponent_nats_s") -> None:
    """Ground truth (+- 2 batch-means standard errors) against ``x``, one line per combination
    of the other varied parameters; points that did not converge are drawn hollow.

    `rows` are the sweep's rows (`sim.sweep.run_point`, `read_table`): those with status "ok"
    and a value of `y` are drawn, the others counted as failed in the title. `y` is the column
    plotted (default the ground-truth exponent, nats/s; the error bars are ``gt_stderr_nats_s``
    whatever `y` is). The figure is written as a PNG (120 dpi) to `path`, whole or not at all.
    """
    from matplotlib.figure import Figure  # no pyplot: the caller's backend is left alone

    ok = [r for r in rows if r.get("status") == "ok" and r.get(y) is not None]
    varied = [c for c in _columns(rows) if c not in (x, "key", "status", "error")
              and not c.startswith(("gt_", "wall_s", "mean_revolution", "record"))
              and "_exponent" not in c and not c.startswith(("y_c5", "x_c5"))
              and len({str(r.get(c)) for r in rows}) > 1]
    groups: dict[tuple, list[dict]] = {}
    for r in ok:
        groups.setdefault(tuple(str(r.get(c)) for c in varied), []).append(r)
    fig = Figure(figsize=(7.5, 4.8), layout="constrained")
    ax = fig.subplots()
    for g, rs in sorted(groups.items()):
        rs = sorted(rs, key=lambda r: float(r[x]))
        xs = [float(r[x]) for r in rs]
        ys = [float(r[y]) for r in rs]
        es = [2 * float(r.get("gt_stderr_nats_s") or 0.0) for r in rs]
        label = ", ".join(f"{c}={v}" for c, v in zip(varied, g)) or "ground truth"
        line = ax.errorbar(xs, ys, yerr=es, marker="o", ms=4, capsize=2, label=label)
        hollow = [(a, b) for a, b, r in zip(xs, ys, rs) if not r.get("gt_converged")]
        if hollow:
            ax.plot(*zip(*hollow), "o", ms=7, mfc="white", color=line[0].get_color())
    failed = len(rows) - len(ok)
    ax.set_xlabel("omega0 [rad/s]" if x == "omega0_rad_s" else x)
    ax.set_ylabel("largest Lyapunov exponent [nats/s]" if y == "gt_exponent_nats_s" else y)
    ax.set_title("model's own largest exponent (two-trajectory, +-2 s.e.; hollow: not "
                 "converged to the target)" + (f"; {failed} failed" if failed else ""),
                 fontsize=9)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=120)
    write_all({path: buf.getvalue()})

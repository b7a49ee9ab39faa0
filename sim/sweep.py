"""Parameter sweeps of the simulator: ground truth (and optional data-based estimates) per point.

Index
-----
expand_grid(spec)                    the Cartesian product of {parameter: values} as a list of points
SweepSettings                        ground-truth and record settings (frozen)
point_key(point, settings)           stable identifier of a point under given settings (for resume)
run_point(point, settings) -> dict   one table row; never raises (a failure is a row with its error)
sweep(points, out, settings, ...)    run all points on local processes or a Dask cluster, resumable
write_table(rows, path)              CSV (or Parquet, if pyarrow is installed), written whole
plot_sweep(rows, path)               ground truth against omega0 (or another parameter)
                                     (these two and read_table live in sim.table; the
                                     executor and the ending of its workers in
                                     nolds_sc.executor, re-exported by sim.executor)

A point is a dict of SimParams fields (``omega0_rad_s``, ``kt_rule``, ...) plus ``material`` (the
preset, default aluminum); short names ``omega0`` and ``M0`` are accepted. Each point's ground
truth is ``sim.lyapunov`` run until its spread over the last half is at most
``target_spread`` (5 % by default, the convergence of spec 4.1) or ``renormalisations`` is reached.

Engine: ``workers`` local processes (default: all cores), or, given ``scheduler`` (a
dask.distributed address such as ``tcp://10.0.0.5:8786``), the cluster's workers through
``Client.get_executor()``: the same concurrent.futures interface, so nothing else changes.

Resume: every finished point is appended (by this process, one JSON line) to
``<out>.journal.jsonl`` as it arrives. Re-running the same sweep reads the journal and the
finished table, reuses every point whose key (parameters + ground-truth settings) is there with
status ``ok``, and runs the rest (failed points are retried). The table is written only at the
end, whole; the journal is then removed.

Records (``record_columns``): each point can also write a record of link 5 (``sim.write_csv``,
the CSV contract) into ``records_dir``; the row holds its path. ``sim`` neither imports nor runs
the analysis: "simulate then analyse" is orchestrated where both are allowed, by
``nolds-sc lyap 'DIR/*.csv' --column y_c5_m --table estimates.csv`` on the records, or by the
reproduction script (docs/reproduction/reproduce.py). ``sim`` imports only ``nolds_sc``'s
standard-library executor, file writer and table of renamed names.
"""
from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import os
import threading
import time
import traceback
from dataclasses import dataclass
from typing import Callable, Iterable, Mapping, Sequence

from nolds_sc.renames import renamed_keywords

from .executor import Terminated, as_completed, executing, open_executor  # noqa: F401
from .params import SimParams
from .table import plot_sweep, read_table, write_table  # noqa: F401 (part of this module's API)

__all__ = ["expand_grid", "SweepSettings", "point_key", "run_point", "sweep", "write_table",
           "read_table", "plot_sweep", "ALIASES"]

ALIASES = {"omega0": "omega0_rad_s", "M0": "M0_N_m", "E": "E_Pa", "rho": "rho_kg_m3",
           "e": "e_restitution", "kt": "kt_rule", "sphere": "sphere_model"}
_FIELDS = {f.name: f for f in dataclasses.fields(SimParams)}


def _canonical(name: str) -> str:
    name = ALIASES.get(name, name.replace("-", "_"))
    if name != "material" and name not in _FIELDS:
        raise ValueError(f"unknown sweep parameter {name!r}; use a SimParams field "
                         f"({', '.join(sorted(_FIELDS))}) or one of {sorted(ALIASES)}")
    return name


def expand_grid(spec: Mapping[str, Sequence]) -> list[dict]:
    """Every combination of the values in ``spec`` ({name: values}), in row-major order."""
    names = [_canonical(k) for k in spec]
    if len(set(names)) != len(names):
        raise ValueError(f"a parameter appears twice in the grid: {list(spec)}")
    values = []
    for k, v in spec.items():
        v = list(v) if not isinstance(v, (str, bytes)) else [v]
        if not v:
            raise ValueError(f"grid parameter {k!r} has no values")
        values.append(v)
    return [dict(zip(names, combo)) for combo in itertools.product(*values)]


@dataclass(frozen=True, slots=True, kw_only=True)
class SweepSettings:
    """How each point is computed. Every field but `records_dir` enters the point key
    (``point_key``): a point computed with other settings is not reused.

    renormalisations, min_renormalisations, target_spread : maximum and minimum
        renormalisations, and the relative spread (half range over the last half) at which a
        point stops early (schema 1: ``revolutions``, ``min_revolutions``).
    transient_revolutions, delta0, rtol, atol, random_state : as in ``sim.lyapunov``
        (schema 1: ``seed``).
    record_columns : record columns written per point into `records_dir` ((): no record).
    record_revolutions, dt_out : length (nominal revolutions after 100 transient ones) and
        sampling interval (s) of the record.
    records_dir : the directory the records are written to (needed with record_columns).
    """

    renormalisations: int = 8000
    min_renormalisations: int = 2000
    target_spread: float | None = 0.05
    transient_revolutions: int = 100
    delta0: float = 1e-6
    rtol: float = 1e-9
    atol: float = 1e-11
    random_state: int = 0
    record_columns: tuple[str, ...] = ()
    record_revolutions: int = 500
    dt_out: float = 0.008
    records_dir: str | None = None

    def __post_init__(self):
        from .io import CSV_COLUMNS

        object.__setattr__(self, "record_columns", tuple(self.record_columns))
        bad = [c for c in self.record_columns if c not in CSV_COLUMNS or c == "t_s"]
        if bad:
            raise ValueError(f"unknown record column(s) {bad}; choose from "
                             f"{', '.join(c for c in CSV_COLUMNS if c != 't_s')}")
        if self.record_columns and self.records_dir is None:
            raise ValueError("record_columns needs records_dir, the directory the records are "
                             "written to")
        # the checks sim.lyapunov and the record would make inside every point, made once here
        for name, low in (("renormalisations", 20), ("min_renormalisations", 20),
                          ("transient_revolutions", 0), ("record_revolutions", 1)):
            v = getattr(self, name)
            if not (isinstance(v, int) and not isinstance(v, bool) and v >= low):
                raise ValueError(f"{name} = {v!r}; need an integer >= {low}")
        if self.min_renormalisations > self.renormalisations:
            raise ValueError(f"min_renormalisations {self.min_renormalisations} > "
                             f"renormalisations {self.renormalisations}; lower "
                             "min_renormalisations or raise renormalisations")
        if self.target_spread is not None and not 0 < self.target_spread < 1:
            raise ValueError(f"target_spread = {self.target_spread!r}; need 0 < target_spread "
                             "< 1 (a fraction of the exponent), or None to run every revolution")
        if not 0 < self.delta0 < 1e-3:
            raise ValueError(f"delta0 = {self.delta0!r}; need 0 < delta0 < 1e-3")
        for name in ("rtol", "atol", "dt_out"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"{name} = {v!r}; need a finite number > 0")

    def key_fields(self) -> dict:
        """The fields that enter the point key, under their schema-1 names (``revolutions``,
        ``min_revolutions``, ``seed``), so that a point computed before the renames keeps
        its key and is reused."""
        d = dataclasses.asdict(self)
        d.pop("records_dir")
        d["record_columns"] = list(d["record_columns"])
        return {_KEY_NAMES.get(k, k): v for k, v in d.items()}


#: SweepSettings fields renamed in schema 2 -> the names the point keys were computed with
_KEY_NAMES = {"renormalisations": "revolutions", "min_renormalisations": "min_revolutions",
              "random_state": "seed"}
# the old keywords still construct the settings (with a DeprecationWarning)
SweepSettings.__init__ = renamed_keywords(**{v: k for k, v in _KEY_NAMES.items()})(
    SweepSettings.__init__)


_TRUE, _FALSE = ("1", "true", "yes", "on"), ("0", "false", "no", "off")


def coerce_value(name: str, value):
    """`value` as the type of parameter `name` (text from a command line or a CSV is parsed);
    ValueError naming the parameter if it is not of that type."""
    field = _canonical(name)
    typ = "str" if field == "material" else _FIELDS[field].type
    if typ in ("float", "float | None"):
        if value is None and typ == "float | None":
            return None
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{name} = {value!r} is not a number; give {name} a number "
                             "(SI units, e.g. 30 or 2.5e-3)") from None
        if not math.isfinite(v):
            raise ValueError(f"{name} = {value!r}; it must be finite")
        return v
    if typ == "int":
        try:
            v = float(value)
        except (TypeError, ValueError):
            v = math.nan
        if not (math.isfinite(v) and v.is_integer()):
            raise ValueError(f"{name} = {value!r} is not an integer; give {name} a whole number")
        return int(v)
    if typ == "bool":
        if isinstance(value, bool):
            return value
        text = str(value).strip().lower()
        if text not in _TRUE + _FALSE:
            raise ValueError(f"{name} = {value!r}; use true or false")
        return text in _TRUE
    return value if isinstance(value, str) else str(value)


def params_of(point: Mapping) -> SimParams:
    """The SimParams of a point (preset ``material`` with the other entries changed)."""
    from .params import preset, validate

    changes = {_canonical(k): coerce_value(k, v) for k, v in point.items()}
    material = changes.pop("material", "aluminum")
    omega0 = changes.pop("omega0_rad_s", 30.0)
    p = preset(material, omega0, **changes)
    validate(p)
    return p


def point_key(point: Mapping, settings: SweepSettings) -> str:
    """12 hex digits identifying the point's parameters and the settings it was computed with."""
    p = params_of(point).to_dict()
    blob = json.dumps({"params": p, "settings": settings.key_fields()}, sort_keys=True,
                      default=str)
    return hashlib.sha1(blob.encode()).hexdigest()[:12]


def run_point(point: Mapping, settings: SweepSettings) -> dict:
    """Compute one point: a dict of its parameters, ground truth, estimates and status.

    `point` maps parameter names (SimParams fields, ``material`` or the ALIASES) to values, as
    `params_of` reads them; `settings` (a SweepSettings) says how the ground truth is computed
    and whether a record is written (its path in ``record``). Never raises for a failing point:
    ``status`` is "error" and ``error`` holds the message.
    """
    from .lyapunov import lyapunov

    t_wall = time.perf_counter()
    row: dict = {"key": "", **{_canonical(k): v for k, v in point.items()},
                 "status": "ok", "error": ""}
    try:
        row["key"] = point_key(point, settings)
        p = params_of(point)
        res = lyapunov(p, renormalisations=settings.renormalisations,
                       min_renormalisations=settings.min_renormalisations,
                       target_spread=settings.target_spread,
                       transient_revolutions=settings.transient_revolutions,
                       delta0=settings.delta0, rtol=settings.rtol, atol=settings.atol,
                       random_state=settings.random_state)
        row.update(gt_exponent_nats_s=res.exponent, gt_exponent_bits_s=res.exponent_bits,
                   gt_exponent_per_revolution=res.exponent_per_revolution,
                   gt_spread_nats_s=res.spread,
                   gt_spread_rel=res.spread / abs(res.exponent) if res.exponent else math.inf,
                   gt_stderr_nats_s=res.stderr, gt_converged=res.converged,
                   gt_renormalisations=res.n_renormalisations, gt_skipped=res.skipped,
                   mean_revolution_s=res.mean_revolution_s, gt_wall_s=res.wall_s)
        if settings.record_columns:
            row["record"] = _write_record(p, row["key"], settings)
    except Exception as exc:  # one failing point must not stop the sweep
        row["status"] = "error"
        tb = traceback.extract_tb(exc.__traceback__)
        where = f" ({os.path.basename(tb[-1].filename)}:{tb[-1].lineno})" if tb else ""
        row["error"] = f"{type(exc).__name__}: {exc}{where}"
    row["wall_s"] = time.perf_counter() - t_wall
    return row


def _write_record(p: SimParams, key: str, settings: SweepSettings) -> str:
    """The point's record (100 transient revolutions left out) in settings.records_dir; its path."""
    from .io import write_csv
    from .simulate import simulate

    T = p.drop_period_s
    transient = math.ceil(100 * T / settings.dt_out) * settings.dt_out
    rec = simulate(p, t_end=transient + settings.record_revolutions * T,
                   dt_out=settings.dt_out, transient=transient)
    path = os.path.join(settings.records_dir, f"{p.material}_w{p.omega0_rad_s:g}_{key}.csv")
    write_csv(rec, path, columns=("t_s",) + tuple(settings.record_columns))
    return path


def _journal_path(out: str) -> str:
    return out + ".journal.jsonl"


def _load_done(out: str) -> dict[str, dict]:
    done: dict[str, dict] = {}
    if os.path.exists(out):
        try:
            for r in read_table(out):
                if r.get("status") == "ok" and r.get("key"):
                    done[r["key"]] = r
        except (OSError, ValueError):
            pass  # an unreadable old table: recompute
    jp = _journal_path(out)
    if os.path.exists(jp):
        with open(jp, encoding="utf-8") as fh:
            for line in fh:
                try:
                    r = json.loads(line)
                except json.JSONDecodeError:  # a line cut by an interruption
                    continue
                if r.get("status") == "ok" and r.get("key"):
                    done[r["key"]] = r
    return done


def sweep(points: Iterable[Mapping], out: str, settings: SweepSettings = SweepSettings(), *,
          workers: int | None = None, scheduler: str | None = None, client=None,
          progress: Callable[[int, int, dict], None] | None = None,
          time_limit_s: float | None = None) -> list[dict]:
    """Run every point (resuming from ``out``), write the table to ``out`` and return its rows.

    Parameters
    ----------
    points : iterable of dict
        From ``expand_grid`` or any list of parameter dicts.
    out : str
        Table path, ``.csv`` or ``.parquet``; its journal is ``out + ".journal.jsonl"``.
    settings : SweepSettings
    workers : int, optional
        Local processes (default: all cores; 1 runs inline). Ignored with ``scheduler`` or
        ``client``.
    scheduler : str, optional
        Address of a dask.distributed scheduler: run the points on its workers.
    client : dask.distributed.Client, optional
        A client of the caller's own: run the points on its cluster (it is left open).
    progress : callable, optional
        ``progress(done, total, row)`` after each point (reused points count as done at once).
    time_limit_s : float, optional
        Start no new point after this many seconds; points already running are finished, the
        others get status "not run" (a later run of the same sweep computes them).

    Returns
    -------
    list of dict
        One row per point, in the order of ``points``; failing points have status "error".
        The table at ``out`` is rewritten with exactly these rows: rows of an earlier sweep
        into the same file that are not points of this one are reused when they match and
        otherwise dropped (use another file for another grid).
    """
    points = [dict(p) for p in points]
    if not points:
        raise ValueError("the sweep has no points")
    out = os.fspath(out)
    directory = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(directory):
        raise ValueError(f"output directory {directory!r} does not exist")
    if out.endswith(".parquet"):
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise ValueError("a .parquet table needs pyarrow (pip install pyarrow); "
                             "or write .csv") from None
    if settings.records_dir is not None and not os.path.isdir(settings.records_dir):
        raise ValueError(f"records directory {settings.records_dir!r} does not exist")
    keys = [point_key(p, settings) for p in points]  # also validates every point up front
    done = _load_done(out)
    rows: dict[str, dict] = {k: done[k] for k in keys if k in done}
    todo = [(k, p) for k, p in zip(keys, points) if k not in rows]
    point_of = dict(zip(keys, points))

    def bare_row(k, status, error):
        return {"key": k, **{_canonical(a): v for a, v in point_of[k].items()},
                "status": status, "error": error}
    total = len(set(keys))
    if progress is not None:
        for r in rows.values():
            progress(len(rows), total, r)
    if todo:
        # Ctrl-C, SIGTERM or a failure in here ends the workers at once (nolds_sc.executor)
        with executing(workers, scheduler, client) as executor, \
                open(_journal_path(out), "a", encoding="utf-8") as journal:
            futures = {}
            for k, p in todo:
                if k not in futures.values():
                    futures[executor.submit(run_point, p, settings)] = k
            t_start = time.perf_counter()
            timer = None
            if time_limit_s is not None:
                def _stop_new():
                    for f in futures:
                        f.cancel()  # only points not yet started can be cancelled
                timer = threading.Timer(time_limit_s, _stop_new)
                timer.daemon = True
                timer.start()
            for fut in as_completed(futures):
                k = futures[fut]
                if fut.cancelled():
                    rows[k] = bare_row(k, "not run",
                                       f"time limit of {time_limit_s:g} s reached after "
                                       f"{time.perf_counter() - t_start:.0f} s")
                    continue
                try:
                    row = fut.result()
                except Exception as exc:  # the worker itself died
                    row = bare_row(k, "error", f"{type(exc).__name__}: {exc}")
                rows[k] = row
                journal.write(json.dumps(row, default=_json_default) + "\n")
                journal.flush()
                if progress is not None:
                    progress(len(rows), total, row)
            if timer is not None:
                timer.cancel()
    ordered = [rows[k] for k in dict.fromkeys(keys)]
    write_table(ordered, out)
    try:
        os.remove(_journal_path(out))
    except FileNotFoundError:
        pass
    return ordered


def _json_default(v):
    if hasattr(v, "item"):
        return v.item()
    return str(v)

"""``report``, ``plot``, ``spectrum`` and ``poincare``: the commands that show a record."""
from __future__ import annotations

import math
import os
import sys

import numpy as np

from .args import _column
from .common import CLIError, _fmt, _read
from .output import _check_outputs, _emit, _png_of, _render, _render_fn, _write_all, envelope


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
            pts = np.asarray(delay_embed(x, dim=3, tau=t_))
            c = ts.columns[0]
            labels = [f"{c}(t)", f"{c}(t + {t_} dt)", f"{c}(t + {2 * t_} dt)"]
        data = _render(poincare_section(pts, plane=(0, float(pts[:, 0].mean())), dt=ts.dt),
                       labels=labels)
    plt.close("all")
    _write_all({args.output: data})
    print(f"wrote {args.output}")
    return 0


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
    payload = envelope(args, ts, res, warnings=list(ts.notes) + list(res.warnings))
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
    payload = envelope(args, ts, res, warnings=list(ts.notes) + list(res.warnings))
    payload["column"] = list(columns)  # the state columns (ts holds the phase column too)
    if extra:
        payload["selection"]["phase_column"] = ts.columns[-1]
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

"""Command-line interface ``sc-sim`` (the only module of ``sim`` that prints or exits).

Index
-----
main(argv=None) -> int    ``sc-sim run ...`` (simulate, write CSV), ``sc-sim lyap ...`` (ground
                          truth) and ``sc-sim sweep ...`` (both over a grid, see sim.sweep)

Errors in the parameters end with ``sc-sim: error: <message>`` on stderr and exit code 2;
output files are written whole or not at all.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

from nolds_sc.renames import deprecated_option

from .cli_args import (_PARAM_FLAGS, _Bar, _Error, _Parser, _add_params, _check_float,
                       _check_int, _check_out_dir, _params)

__all__ = ["main"]



def _cmd_run(ns) -> int:
    from .io import CSV_COLUMNS, write_csv, write_impacts_csv
    from .simulate import simulate

    p = _params(ns)
    from .params import validate
    validate(p)
    _check_out_dir(ns.output)
    if ns.impacts:
        _check_out_dir(ns.impacts, "--impacts")
        if os.path.abspath(ns.impacts) == os.path.abspath(ns.output):
            raise _Error("--impacts and -o name the same file; give two paths")
    _check_int(ns, "--digits", 3, 17)
    _check_int(ns, "--decimals", 0, 15)
    for flag in ("--t-end", "--dt-out"):
        _check_float(ns, flag)
    _check_float(ns, "--transient", allow_zero=True)
    transient = (ns.transient if ns.transient is not None
                 else math.ceil(100 * p.drop_period_s / ns.dt_out) * ns.dt_out)
    if not (ns.t_end > transient):
        raise _Error(f"--t-end {ns.t_end} s must exceed the transient {transient:.4g} s "
                     "(set --transient)")
    cols = CSV_COLUMNS if ns.columns is None else tuple(ns.columns.split(","))
    bad = [c for c in cols if c not in CSV_COLUMNS]
    if bad:
        raise _Error(f"unknown column(s) {bad}; choose from {','.join(CSV_COLUMNS)}")
    bar = _Bar("sc-sim run", not ns.quiet and ns.t_end >= 20.0)
    rec = simulate(p, t_end=ns.t_end, dt_out=ns.dt_out, transient=transient, rtol=ns.rtol,
                   atol=ns.atol, progress=bar)
    write_csv(rec, ns.output, columns=cols, digits=ns.digits, decimals=ns.decimals)
    if ns.impacts:
        write_impacts_csv(rec.impacts, ns.impacts)
    if not ns.quiet:
        sys.stderr.write(f"sc-sim: wrote {len(rec)} samples "
                         f"({rec.t_s[0]:.4g}..{rec.t_s[-1]:.4g} s) "
                         f"to {ns.output}; {len(rec.impacts)} impacts; "
                         f"{(ns.t_end) / rec.wall_s:.2f} simulated s per wall s\n")
    return 0


def _cmd_lyap(ns) -> int:
    from .lyapunov import lyapunov
    from .params import validate

    p = _params(ns)
    validate(p)
    if ns.curve:
        _check_out_dir(ns.curve, "--curve")
    if p.allow_reimpact:
        raise _Error("--reimpact does not apply to sc-sim lyap (the flying spheres would have to "
                     "be part of the perturbation); leave it out")
    _check_int(ns, "--renormalisations", 10)
    _check_int(ns, "--transient-revolutions", 0)
    if not 0 < ns.delta0 < 1e-3:
        raise _Error(f"--delta0 {ns.delta0}: need 0 < delta0 < 1e-3")
    if ns.spectrum is not None:
        return _cmd_lyap_spectrum(ns, p)
    bar = _Bar("sc-sim lyap", not ns.quiet and ns.renormalisations >= 100)
    try:
        res = lyapunov(p, renormalisations=ns.renormalisations,
                       transient_revolutions=ns.transient_revolutions, delta0=ns.delta0,
                       rtol=ns.rtol, atol=ns.atol, random_state=ns.random_state, progress=bar)
    except RuntimeError as exc:
        raise _Error(str(exc)) from None
    if ns.curve:
        from .io import atomic_write

        lines = ["t_s,running_exponent_nats_s,log_stretch"] + [
            f"{t:.9g},{r:.9g},{s:.9g}" for t, r, s in zip(res.t_s, res.running, res.log_stretch)]
        atomic_write(ns.curve, lambda fh: fh.write("\n".join(lines) + "\n"))
    if ns.json:
        sys.stdout.write(json.dumps(res.to_dict(), indent=2) + "\n")
    else:
        sys.stdout.write(
            f"material {p.material}, omega0 {p.omega0_rad_s:g} rad/s, schedule {p.schedule}, "
            f"kt_rule {p.kt_rule}, sphere {p.sphere_model}\n"
            f"largest exponent  {res.exponent:.4f} nats/s  = {res.exponent_bits:.4f} bits/s  "
            f"= {res.exponent_per_revolution:.4f} nats/revolution\n"
            f"spread (half range, last half) {res.spread:.4f} nats/s "
            f"({100 * res.spread / abs(res.exponent) if res.exponent else math.inf:.1f} %); "
            f"std {res.spread_std:.4f}; batch-means standard error {res.stderr:.4f}; "
            f"converged to 5 %: {res.converged}\n"
            f"{res.n_renormalisations} renormalisations, {res.skipped} skipped, mean revolution "
            f"{res.mean_revolution_s:.5f} s, {res.wall_s:.1f} s wall\n")
    return 0


def _cmd_lyap_spectrum(ns, p) -> int:
    """``sc-sim lyap --spectrum K``: the leading K exponents and the Kaplan-Yorke dimension."""
    from .spectrum import lyapunov_spectrum

    _check_int(ns, "--spectrum", 1, 2 * p.n_segments)
    if p.schedule != "clock":
        raise _Error("--spectrum needs the clock schedule (with --schedule crank the release "
                     "times of the spheres in flight join the state); leave out --schedule or "
                     "use sc-sim lyap without --spectrum")
    bar = _Bar("sc-sim lyap --spectrum", not ns.quiet and ns.renormalisations >= 20)
    try:
        res = lyapunov_spectrum(p, k=ns.spectrum, renormalisations=ns.renormalisations,
                                transient_revolutions=ns.transient_revolutions,
                                delta0=ns.delta0, rtol=ns.rtol, atol=ns.atol,
                                random_state=ns.random_state, progress=bar)
    except RuntimeError as exc:
        raise _Error(str(exc)) from None
    if ns.curve:
        from .io import atomic_write

        head = ",".join(["t_s"] + [f"running_lambda{i + 1}_nats_s" for i in range(res.k)])
        lines = [head] + [",".join(f"{v:.9g}" for v in (t, *row))
                          for t, row in zip(res.t_s, res.running)]
        atomic_write(ns.curve, lambda fh: fh.write("\n".join(lines) + "\n"))
    if ns.json:
        sys.stdout.write(json.dumps(res.to_dict(), indent=2) + "\n")
        return 0
    out = [f"material {p.material}, omega0 {p.omega0_rad_s:g} rad/s, schedule {p.schedule}, "
           f"kt_rule {p.kt_rule}, sphere {p.sphere_model}",
           f"leading {res.k} Lyapunov exponents (nats/s, +- batch-means standard error):"]
    def pm(e):  # the batch-means error needs >= 20 impact renormalisations
        return f"+- {e:.4f}" if e == e else "+- n/a"

    for i, (v, e) in enumerate(zip(res.exponents, res.stderr)):
        out.append(f"  lambda{i + 1:<2d} {v:10.4f} {pm(e)}   ({v / math.log(2):.4f} bits/s, "
                   f"{res.exponents_per_revolution[i]:.4f} nats/revolution)")
    if res.kaplan_yorke_complete:
        out.append(f"Kaplan-Yorke dimension {res.kaplan_yorke:.3f} {pm(res.kaplan_yorke_stderr)}")
    else:
        out.append(f"Kaplan-Yorke dimension > {res.k} (the {res.k} exponents sum to "
                   f"{res.sum_exponents:.4f} >= 0; ask for more with --spectrum)")
    out.append(f"sum of the {res.k} exponents {res.sum_exponents:.4f} nats/s; phase-space "
               f"contraction along the reference {res.contraction_rate:.4f} nats/s "
               f"(equal when K = {2 * p.n_segments})")
    out.append(f"{res.n_renormalisations} impact renormalisations "
               f"(+ {res.n_substep_renormalisations} between impacts), {res.skipped} skipped, "
               f"mean revolution {res.mean_revolution_s:.5f} s, {res.wall_s:.1f} s wall")
    out += [f"warning: {w}" for w in res.warnings]
    sys.stdout.write("\n".join(out) + "\n")
    return 0


def _grid_values(text: str):
    """``name=a,b,c`` or ``name=start:stop:num`` (num values, both ends included)."""
    name, sep, values = text.partition("=")
    if not sep or not name or not values:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUES, got {text!r}")
    from .sweep import coerce_value

    try:
        coerce_value(name, 0 if name != "material" else "aluminum")  # a known parameter?
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    if ":" in values:
        parts = values.split(":")
        try:
            if len(parts) != 3 or "," in values:
                raise ValueError
            a, b, num = float(parts[0]), float(parts[1]), int(parts[2])
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"{text!r}: a range is START:STOP:NUM (two numbers and a count, e.g. "
                f"{name}=20:40:21); a list is a,b,c") from None
        if num < 1:
            raise argparse.ArgumentTypeError(f"NUM must be >= 1 in {text!r}")
        vals = [a + (b - a) * i / (num - 1) for i in range(num)] if num > 1 else [a]
        vals = [round(v, 12) for v in vals]
    else:
        vals = [v.strip() for v in values.split(",")]
    try:
        return name, [coerce_value(name, v) for v in vals]
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"{text!r}: {exc}") from None


def _cmd_sweep(ns) -> int:
    from .sweep import SweepSettings, expand_grid, params_of, plot_sweep, sweep

    base = {"material": ns.material, "omega0_rad_s": ns.omega0}
    base.update({f: getattr(ns, f) for _, f, *_ in _PARAM_FLAGS if getattr(ns, f) is not None})
    grid = dict(ns.grid or [])
    points = [{**base, **pt} for pt in expand_grid(grid)] if grid else [base]
    for pt in points:  # every point's parameters, before anything runs
        params_of(pt)
    if ns.plot:
        _check_out_dir(ns.plot, "--plot")
        if os.path.splitext(ns.plot)[1].lower() != ".png":
            raise _Error(f"--plot {ns.plot}: the figure is written as PNG; give a .png path")
    _check_out_dir(ns.output)
    if not ns.output.endswith((".csv", ".parquet")):
        raise _Error(f"-o {ns.output}: the table is .csv or .parquet; give one of those")
    for gone in ("analyze", "analyze_columns", "surrogates"):
        if getattr(ns, gone) is not None:
            flag = "--" + gone.replace("_", "-")
            raise _Error(f"{flag} was removed: sc-sim no longer runs nolds-sc. Keep each point's "
                         "record with --records-dir DIR (and --record-columns), then analyse them "
                         "with `nolds-sc lyap 'DIR/*.csv' --column y_c5_m --method M --table "
                         "estimates.csv` (the row's `record` column names each point's file)")
    if ns.records_dir is not None and not os.path.isdir(ns.records_dir):
        raise _Error(f"--records-dir {ns.records_dir} does not exist; create it first")
    for flag in ("--renormalisations", "--min-renormalisations"):
        _check_int(ns, flag, 20)
    if ns.min_renormalisations > ns.renormalisations:
        raise _Error(f"--min-renormalisations {ns.min_renormalisations} exceeds "
                     f"--renormalisations {ns.renormalisations}; lower it or raise "
                     "--renormalisations")
    _check_int(ns, "--transient-revolutions", 0)
    _check_int(ns, "--record-revolutions", 1)
    _check_int(ns, "--workers", 1)
    if not (math.isfinite(ns.target_spread) and ns.target_spread < 1):
        raise _Error(f"--target-spread {ns.target_spread}: need a fraction below 1 (0: always "
                     "run --renormalisations)")
    if not 0 < ns.delta0 < 1e-3:
        raise _Error(f"--delta0 {ns.delta0}: need 0 < delta0 < 1e-3")
    _check_float(ns, "--dt-out")
    if ns.time_limit is not None:
        _check_float(ns, "--time-limit")
    columns = tuple(c for c in ns.record_columns.split(",") if c) if ns.records_dir else ()
    settings = SweepSettings(
        renormalisations=ns.renormalisations, min_renormalisations=ns.min_renormalisations,
        target_spread=None if ns.target_spread <= 0 else ns.target_spread,
        transient_revolutions=ns.transient_revolutions, delta0=ns.delta0, rtol=ns.rtol,
        atol=ns.atol, random_state=ns.random_state, record_columns=columns,
        record_revolutions=ns.record_revolutions, dt_out=ns.dt_out, records_dir=ns.records_dir)
    bar = _Bar(f"sc-sim sweep ({len(points)} points)", not ns.quiet)
    failed = []

    def progress(done, total, row):
        if row.get("status") != "ok":
            failed.append(row)
            if not ns.quiet:
                sys.stderr.write(f"\nsc-sim sweep: point {row.get('key')} failed: "
                                 f"{row.get('error')}\n")
        bar(done / total)

    t0 = time.perf_counter()
    rows = sweep(points, ns.output, settings, workers=ns.workers, scheduler=ns.scheduler,
                 progress=progress, time_limit_s=ns.time_limit)
    if ns.plot:
        plot_sweep(rows, ns.plot)
    n_ok = sum(r.get("status") == "ok" for r in rows)
    n_later = sum(r.get("status") == "not run" for r in rows)
    n_conv = sum(bool(r.get("gt_converged")) for r in rows)
    sys.stdout.write(f"sc-sim sweep: {len(rows)} points, {n_ok} ok, "
                     f"{len(rows) - n_ok - n_later} failed, {n_later} not run (time limit), "
                     f"{n_conv} converged to the target; table {ns.output}"
                     + (f", figure {ns.plot}" if ns.plot else "")
                     + f"; {time.perf_counter() - t0:.1f} s wall\n")
    return 0 if n_ok + n_later == len(rows) else 1


def _version() -> str:
    """The installed distribution's version: sim ships in nolds-sc (pyproject.toml) but imports
    only nolds_sc's executor and file writer, not its version."""
    from importlib import metadata

    try:
        return metadata.version("nolds-sc")
    except metadata.PackageNotFoundError:  # run from a source tree that was never installed
        return "unknown (not installed)"


def _build() -> argparse.ArgumentParser:
    ap = _Parser(prog="sc-sim", description="Flexible slider-crank hit by falling elastic "
                 "spheres (model-spec.md): simulate link-5 records and the model's own "
                 "Lyapunov exponent. SI units throughout.")
    ap.add_argument("--version", action="version", version=f"sc-sim {_version()}")
    sub = ap.add_subparsers(dest="cmd", required=True, parser_class=_Parser)
    run = sub.add_parser("run", help="simulate and write a CSV record",
                         description="Simulate and write t_s, x_c5_m, y_c5_m, ... as CSV.")
    _add_params(run)
    run.add_argument("--t-end", type=float, required=True, metavar="S",
                     help="end time [s], from t = 0 (the record covers transient..t_end)")
    run.add_argument("--dt-out", type=float, default=1e-3, metavar="S",
                     help="sampling interval [s] (default: 0.001)")
    run.add_argument("--transient", type=float, default=None, metavar="S",
                     help="discarded initial time [s] (default: 100 revolutions, 200 pi/omega0, "
                     "rounded up to a multiple of --dt-out)")
    run.add_argument("-o", "--output", required=True, help="output CSV path")
    run.add_argument("--columns", default=None,
                     help="comma-separated columns (default: all: t_s,x_c5_m,y_c5_m,"
                     "theta1_rad,omega1_rad_s,x_slider_m,bend_c5_rad)")
    run.add_argument("--digits", type=int, default=7,
                     help="significant digits of the data columns (default: 7)")
    run.add_argument("--decimals", type=int, default=None,
                     help="fixed decimals of the data columns instead of --digits "
                     "(e.g. 6 = 1 micrometre in m columns)")
    run.add_argument("--impacts", default=None, metavar="PATH",
                     help="also write the impact log (recorded window) as CSV")
    run.set_defaults(func=_cmd_run)
    ly = sub.add_parser("lyap", help="the model's own largest Lyapunov exponent",
                        description="Two-trajectory Benettin estimate (model-spec 5.5).")
    _add_params(ly)
    ly.add_argument("--renormalisations", type=int, default=2000,
                    help="renormalisations, one per impact (default: 2000)")
    deprecated_option(ly, "--revolutions", "--renormalisations", type=int)
    ly.add_argument("--transient-revolutions", type=int, default=100,
                    help="nominal revolutions discarded first (default: 100)")
    ly.add_argument("--delta0", type=float, default=1e-6,
                    help="separation in (q, qdot/omega0) [rad] (default: 1e-6)")
    ly.add_argument("--random-state", type=int, default=0,
                    help="seed of the initial direction (default: 0)")
    deprecated_option(ly, "--seed", "--random-state", type=int)
    ly.add_argument("--spectrum", type=int, default=None, metavar="K",
                    help="the leading K exponents (1..2n, 14 for n = 7) by K perturbed "
                    "trajectories with QR, and the Kaplan-Yorke dimension")
    ly.add_argument("--json", action="store_true", help="print the result as JSON")
    ly.add_argument("--curve", default=None, metavar="PATH",
                    help="write the convergence curve (running estimate) as CSV")
    ly.set_defaults(func=_cmd_lyap)
    _add_sweep_parser(sub)
    return ap


def _add_sweep_parser(sub) -> None:
    """The ``sc-sim sweep`` subcommand and its options."""
    sw = sub.add_parser(
        "sweep", help="ground truth (and estimates from the records) over a parameter grid",
        description="Run sim.lyapunov (and optionally nolds-sc on each point's record) over a "
        "grid, on all local cores or a Dask cluster, writing one tidy table. Re-running the "
        "same command resumes: finished points are reused, failed ones retried. Exit code 1 "
        "if any point failed (its row holds the error).",
        epilog="example: sc-sim sweep --grid material=aluminum,steel --grid omega0=20:40:21 "
        "-o sweep.csv --plot sweep.png")
    _add_params(sw)
    sw.add_argument("--grid", action="append", type=_grid_values, metavar="NAME=VALUES",
                    help="a varied parameter: NAME=a,b,c or NAME=START:STOP:NUM (repeatable; "
                    "NAME is a SimParams field, material, omega0 or M0); the other parameters "
                    "come from the options above")
    sw.add_argument("-o", "--output", required=True, help="table path (.csv or .parquet)")
    sw.add_argument("--plot", default=None, metavar="PNG",
                    help="also draw the ground truth against omega0")
    sw.add_argument("--renormalisations", type=int, default=8000,
                    help="maximum renormalisations per point (default: 8000)")
    deprecated_option(sw, "--revolutions", "--renormalisations", type=int)
    sw.add_argument("--min-renormalisations", type=int, default=2000,
                    help="renormalisations before a point may stop (default: 2000)")
    deprecated_option(sw, "--min-revolutions", "--min-renormalisations", type=int)
    sw.add_argument("--target-spread", type=float, default=0.05,
                    help="stop a point when its spread over the last half is at most this "
                    "fraction of the exponent (default: 0.05; 0: always run "
                    "--renormalisations)")
    sw.add_argument("--transient-revolutions", type=int, default=100,
                    help="nominal revolutions discarded first (default: 100)")
    sw.add_argument("--delta0", type=float, default=1e-6,
                    help="separation in (q, qdot/omega0) [rad] (default: 1e-6)")
    sw.add_argument("--random-state", type=int, default=0,
                    help="seed of the initial direction (default: 0)")
    deprecated_option(sw, "--seed", "--random-state", type=int)
    sw.add_argument("--workers", type=int, default=None,
                    help="local worker processes (default: all cores)")
    sw.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="dask.distributed scheduler address (e.g. tcp://host:8786): run the "
                    "points on that cluster instead of local processes")
    sw.add_argument("--time-limit", type=float, default=None, metavar="S",
                    help="start no new point after S seconds; the rest are marked 'not run' "
                    "and the same command computes them later (default: no limit)")
    sw.add_argument("--records-dir", default=None, metavar="DIR",
                    help="also simulate a record of each point and write it to DIR (its path in "
                    "the row's `record` column), for `nolds-sc lyap 'DIR/*.csv' --table ...` "
                    "(default: no records)")
    sw.add_argument("--record-columns", default="y_c5_m", metavar="COLS",
                    help="columns of the records, comma-separated (default: y_c5_m)")
    sw.add_argument("--record-revolutions", type=int, default=500,
                    help="length of the records in revolutions (default: 500)")
    sw.add_argument("--dt-out", type=float, default=0.008, metavar="S",
                    help="sampling interval of the records [s] (default: 0.008)")
    # removed in favour of analysing the records with nolds-sc (a usage error that says how)
    for gone in ("--analyze", "--analyze-columns", "--surrogates"):
        sw.add_argument(gone, default=None, help=argparse.SUPPRESS)
    sw.set_defaults(func=_cmd_sweep)


def main(argv=None) -> int:
    """Entry point of ``sc-sim``; returns the exit code. `argv` is the argument list (None:
    ``sys.argv[1:]``, as argparse reads it)."""
    ap = _build()
    try:
        ns = ap.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2, message already printed)
        return int(exc.code or 0)
    from nolds_sc.executor import (from_interrupt, restore_interrupts, seen_interrupt,
                                   watch_interrupts)

    previous = watch_interrupts()  # a Ctrl-C that a callback swallows is remembered
    try:
        return ns.func(ns)
    except (ValueError, _Error) as exc:
        if seen_interrupt():
            return _interrupted(ns, KeyboardInterrupt())
        sys.stderr.write(f"sc-sim: error: {exc}\n")
        return 2
    except RuntimeError as exc:  # the integrator gave up (or numba, after a swallowed Ctrl-C)
        if seen_interrupt():
            return _interrupted(ns, KeyboardInterrupt())
        sys.stderr.write(f"sc-sim: error: {exc}; try other parameters, a looser --rtol/--atol "
                         "or a shorter run\n")
        return 2
    except OSError as exc:  # writing an output failed after all (disk full, removed directory)
        where = f" {exc.filename}" if exc.filename else ""
        sys.stderr.write(f"sc-sim: error: cannot write{where}: {exc.strerror or exc}\n")
        return 2
    except KeyboardInterrupt as exc:
        return _interrupted(ns, exc)
    except SystemError as exc:  # Ctrl-C inside a numba kernel surfaces as a SystemError
        if from_interrupt(exc) or seen_interrupt():
            return _interrupted(ns, exc)
        raise
    except Exception:
        if seen_interrupt():  # a swallowed Ctrl-C, then an unrelated failure (cold compile)
            return _interrupted(ns, KeyboardInterrupt())
        raise
    finally:
        restore_interrupts(previous)


def _interrupted(ns, exc) -> int:
    from .executor import Terminated

    term = isinstance(exc, Terminated)
    tail = ""
    if ns.cmd == "sweep" and os.path.exists(ns.output + ".journal.jsonl"):
        tail = (f"; finished points are kept in {ns.output}.journal.jsonl and the same command "
                "resumes from them")
    sys.stderr.write(f"\nsc-sim: {'terminated' if term else 'interrupted'}{tail}\n")
    return 143 if term else 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

"""Command-line interface ``sc-sim`` (the only module of ``sim`` that prints or exits).

Index
-----
main(argv=None) -> int    ``sc-sim run ...`` (simulate, write CSV) and ``sc-sim lyap ...``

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

from .params import SimParams, preset

__all__ = ["main"]

_D = SimParams()
# flag, field, type, unit, help, default text
_PARAM_FLAGS = [
    ("--M0", "M0_N_m", float, "N m", "motor stall torque; torque M0 (1 - omega1/omega0)",
     _D.M0_N_m),
    ("--E", "E_Pa", float, "Pa", "Young's modulus", "70e9 (aluminum) / 200e9 (steel)"),
    ("--rho", "rho_kg_m3", float, "kg/m^3", "density", "2700 (aluminum) / 7850 (steel)"),
    ("--n-segments", "n_segments", int, "-", "number n of rigid rod segments", _D.n_segments),
    ("--l", "l_m", float, "m", "segment length", _D.l_m),
    ("--L1", "L1_m", float, "m", "crank length", _D.L1_m),
    ("--h", "h_m", float, "m", "in-plane bar thickness (bending direction)", _D.h_m),
    ("--b", "b_m", float, "m", "out-of-plane bar width", _D.b_m),
    ("--crank-mass", "crank_mass_kg", float, "kg", "crank mass", "same bar, rho*b*h*L1"),
    ("--slider-mass", "m_slider_kg", float, "kg", "slider mass", _D.m_slider_kg),
    ("--J-motor", "J_motor_kg_m2", float, "kg m^2", "motor rotor inertia", _D.J_motor_kg_m2),
    ("--kt-rule", "kt_rule", str, "-", "joint stiffness rule: paper EI/(n l) or beam EI/l",
     _D.kt_rule),
    ("--kt-scale", "kt_scale", float, "-", "extra factor on k_t", _D.kt_scale),
    ("--zeta", "zeta", float, "-", "joint damping ratio of bending mode 1", _D.zeta),
    ("--g", "g_m_s2", float, "m/s^2", "gravity", _D.g_m_s2),
    ("--e", "e_restitution", float, "-", "coefficient of restitution, in [0, 1]",
     _D.e_restitution),
    ("--mu", "mu_friction", float, "-", "Coulomb friction coefficient at impact",
     _D.mu_friction),
    ("--sphere-mass", "sphere_mass_kg", float, "kg", "sphere mass M", _D.sphere_mass_kg),
    ("--sphere-particles", "sphere_particles", int, "-", "particles q on the sphere ring",
     _D.sphere_particles),
    ("--sphere-radius", "sphere_radius_m", float, "m", "sphere ring radius", _D.sphere_radius_m),
    ("--sphere-k", "sphere_k_N_m", float, "N/m", "sphere cross-spring constant",
     _D.sphere_k_N_m),
    ("--sphere-model", "sphere_model", str, "-", "impact mass: rigid (S1) or lumped ring (S2)",
     _D.sphere_model),
    ("--schedule", "schedule", str, "-", "drop schedule: clock (every 2 pi/omega0) or crank "
     "(when theta1 crosses theta1*)", _D.schedule),
    ("--impact-link", "impact_link", int, "-", "nominally impacted link s (2..n+1)",
     _D.impact_link),
    ("--impact-distance", "impact_distance_m", float, "m", "nominal distance d from node A_s",
     "l/2"),
    ("--impact-theta1", "impact_theta1_rad", float, "rad", "crank angle theta1* of the nominal "
     "impact", round(_D.impact_theta1_rad, 6)),
    ("--contact-offset", "contact_offset_m", float, "m", "contact height above the rod "
     "centreline", _D.contact_offset_m),
    ("--t-first-impact", "t_first_impact_s", float, "s", "nominal time of the first impact",
     _D.t_first_impact_s),
]
_CHOICES = {"kt_rule": ("paper", "beam"), "sphere_model": ("rigid", "lumped"),
            "schedule": ("clock", "crank")}


class _Error(Exception):
    pass


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse's own errors: same format, exit 2
        self.print_usage(sys.stderr)
        self.exit(2, f"sc-sim: error: {message}\n")


def _add_params(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--material", choices=("aluminum", "steel"), default="aluminum",
                    help="material preset (default: aluminum)")
    ap.add_argument("--omega0", type=float, default=30.0, metavar="RAD_S",
                    help="no-load motor speed omega0 [rad/s] (default: 30)")
    g = ap.add_argument_group("model parameters (SI units; defaults from model-spec.md)")
    for flag, field, typ, unit, text, default in _PARAM_FLAGS:
        kw = dict(type=typ, default=None, dest=field,
                  help=f"{text} [{unit}] (default: {default})")
        if field in _CHOICES:
            kw["choices"] = _CHOICES[field]
        g.add_argument(flag, **kw)
    g.add_argument("--reimpact", action="store_true", dest="allow_reimpact",
                   help="let a sphere keep flying and hit again (rigid sphere only) "
                   "(default: off, one impact per sphere)")
    ap.add_argument("--rtol", type=float, default=1e-9, help="integrator rtol (default: 1e-9)")
    ap.add_argument("--atol", type=float, default=1e-11,
                    help="integrator atol [rad, rad/s] (default: 1e-11)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")


def _params(ns) -> SimParams:
    changes = {f: getattr(ns, f) for _, f, *_ in _PARAM_FLAGS if getattr(ns, f) is not None}
    if ns.allow_reimpact:
        changes["allow_reimpact"] = True
    return preset(ns.material, ns.omega0, **changes)


class _Bar:
    def __init__(self, label: str, enabled: bool):
        self.label = label
        self.enabled = enabled
        self.t0 = time.perf_counter()
        self.last = -1.0

    def __call__(self, frac: float) -> None:
        if not self.enabled or (frac - self.last < 0.01 and frac < 1.0):
            return
        self.last = frac
        n = int(30 * frac)
        el = time.perf_counter() - self.t0
        eta = el * (1 - frac) / frac if frac > 0 else float("nan")
        sys.stderr.write(f"\r{self.label} [{'#' * n}{'.' * (30 - n)}] {100 * frac:5.1f}% "
                         f"{el:6.1f} s elapsed, {eta:6.1f} s left")
        if frac >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()


def _check_out_dir(path: str) -> None:
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise _Error(f"output directory {d!r} does not exist")


def _cmd_run(ns) -> int:
    from .io import CSV_COLUMNS, write_csv, write_impacts_csv
    from .simulate import simulate

    p = _params(ns)
    from .params import validate
    validate(p)
    _check_out_dir(ns.output)
    if ns.impacts:
        _check_out_dir(ns.impacts)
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
        _check_out_dir(ns.curve)
    bar = _Bar("sc-sim lyap", not ns.quiet and ns.revolutions >= 100)
    try:
        res = lyapunov(p, revolutions=ns.revolutions,
                       transient_revolutions=ns.transient_revolutions, delta0=ns.delta0,
                       rtol=ns.rtol, atol=ns.atol, seed=ns.seed, progress=bar)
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


def _build() -> argparse.ArgumentParser:
    ap = _Parser(prog="sc-sim", description="Flexible slider-crank hit by falling elastic "
                 "spheres (model-spec.md): simulate link-5 records and the model's own "
                 "Lyapunov exponent. SI units throughout.")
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
                     "theta1_rad,omega1_rad_s,x_slider_m)")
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
    ly.add_argument("--revolutions", type=int, default=2000,
                    help="renormalisations, one per impact (default: 2000)")
    ly.add_argument("--transient-revolutions", type=int, default=100,
                    help="nominal revolutions discarded first (default: 100)")
    ly.add_argument("--delta0", type=float, default=1e-6,
                    help="separation in (q, qdot/omega0) [rad] (default: 1e-6)")
    ly.add_argument("--seed", type=int, default=0,
                    help="seed of the initial direction (default: 0)")
    ly.add_argument("--json", action="store_true", help="print the result as JSON")
    ly.add_argument("--curve", default=None, metavar="PATH",
                    help="write the convergence curve (running estimate) as CSV")
    ly.set_defaults(func=_cmd_lyap)
    return ap


def main(argv=None) -> int:
    """Entry point of ``sc-sim``; returns the exit code."""
    ap = _build()
    try:
        ns = ap.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a usage error (2, message already printed)
        return int(exc.code or 0)
    try:
        return ns.func(ns)
    except (ValueError, _Error) as exc:
        sys.stderr.write(f"sc-sim: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("sc-sim: interrupted\n")
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

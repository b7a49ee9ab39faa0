"""The arguments of ``sc-sim``: the model-parameter flags with their units and defaults, the
parser that reports its own errors with exit code 2, the checks of numbers and output paths,
and the progress bar (used by sim.cli).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time

from .params import SimParams, preset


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


def _check_out_dir(path: str, flag: str = "-o") -> None:
    """Refuse an output path that cannot be written, before anything is computed."""
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise _Error(f"{flag} {path}: output directory {d!r} does not exist; create it first "
                     "or choose another path")
    if os.path.isdir(path):
        raise _Error(f"{flag} {path} is a directory; give a file name (e.g. {os.path.join(path, 'out.csv')})")
    try:  # a probe file says more than os.access (root, read-only mounts, ACLs)
        fd, probe = tempfile.mkstemp(prefix=".sc-sim-probe-", dir=d)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise _Error(f"{flag} {path}: cannot write in the directory {d!r} ({exc.strerror}); "
                     "choose another path") from None


def _check_int(ns, flag: str, low: int, high: int | None = None) -> None:
    v = getattr(ns, flag.lstrip("-").replace("-", "_"))
    if v is None:
        return
    if v < low or (high is not None and v > high):
        need = f"in [{low}, {high}]" if high is not None else f">= {low}"
        raise _Error(f"{flag} {v}: need an integer {need}")


def _check_float(ns, flag: str, *, low: float = 0.0, allow_zero: bool = False) -> None:
    v = getattr(ns, flag.lstrip("-").replace("-", "_"))
    if v is None:
        return
    if not (math.isfinite(v) and (v > low or (allow_zero and v == low))):
        raise _Error(f"{flag} {v}: need a finite number {'>=' if allow_zero else '>'} {low:g}")

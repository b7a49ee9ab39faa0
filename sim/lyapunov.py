"""Ground truth: the model's own largest Lyapunov exponent (model-spec section 5.5).

Index
-----
lyapunov(params, ...)   two-trajectory Benettin estimate with renormalisation away from impacts

Method: a reference and a perturbed trajectory, each with its own event detection, separated by
delta0 in the normalised independent coordinates z = (theta1..theta_n, thetadot1..thetadot_n /
omega0) (the last rod angle is fixed by the slider constraint). In the crank-triggered schedule
the release times of the spheres in flight, times omega0, are part of z. Once per impact the
two trajectories are synchronised: both are advanced past their own k-th impact, then to the
common time t_m = (later of the two impact times) + margin * 2 pi/omega0, with no further
impact in between; there the distance d_k is measured and the perturbed state is pulled back to
distance delta0 along the same direction. lambda = sum ln(d_k/delta0) / (t_K - t_0).
Renormalising at equal times after both jumps avoids the spike of the equal-time distance
between the two impact instants.
"""
from __future__ import annotations

import math
import time
from typing import Callable

import numpy as np

from . import _kernels as kn
from .integrator import Trajectory
from .params import SimParams
from .results import GroundTruthResult

from nolds_sc.renames import renamed_keywords

__all__ = ["lyapunov"]


def _z(tr: Trajectory, n: int, omega0: float) -> np.ndarray:
    N = n + 1
    y = tr.y
    return np.concatenate([y[:n], y[N:N + n] / omega0])


def _sphere_times(tr: Trajectory) -> dict[int, float]:
    s = tr.sph
    return {int(s[j, kn.SP_ID]): float(s[j, kn.SP_T0]) for j in range(s.shape[0])
            if s[j, kn.SP_STATUS] != 0.0}


def _set_from_z(tr: Trajectory, z: np.ndarray, n: int, omega0: float) -> None:
    """Put independent coordinates z into tr.y and complete theta_{n+1} and its rate."""
    p = tr.params
    N = n + 1
    y = tr.y
    y[:n] = z[:n]
    y[N:N + n] = z[n:2 * n] * omega0
    s = (p.L1_m * math.sin(y[0]) - p.l_m * np.sum(np.sin(y[1:n]))) / p.l_m
    y[n] = math.asin(s)
    G = tr.model.aC * tr.model.sig * np.cos(y[:N])
    y[N + n] = -np.dot(G[:n], y[N:N + n]) / G[n]
    tr.project()


def _next_impact(tr: Trajectory, horizon: float):
    st, imp, _ = tr.advance(tr.t + horizon, stop_at_impact=True)
    if st != "impact":
        raise RuntimeError(f"no impact within {horizon:.3g} s after t = {tr.t:.6g} s; the "
                           "two-trajectory estimate needs one impact per revolution")
    return imp[-1]


@renamed_keywords(revolutions="renormalisations", min_revolutions="min_renormalisations",
                  seed="random_state")
def lyapunov(params: SimParams, *, renormalisations: int = 2000,
             transient_revolutions: int = 100, delta0: float = 1e-6, margin: float = 0.05,
             discard: int | None = None, rtol: float = 1e-9, atol: float = 1e-11,
             random_state: int = 0, progress: Callable[[float], None] | None = None,
             target_spread: float | None = None,
             min_renormalisations: int = 2000) -> GroundTruthResult:
    """Largest Lyapunov exponent of the simulated model, by two trajectories (spec 5.5).

    Parameters
    ----------
    params : SimParams
        Parameter set; ``allow_reimpact`` must be False (one impact per sphere).
    renormalisations : int
        Number of renormalisations (one per impact, i.e. about one per revolution; schema 1
        called it ``revolutions``). Spec 4.1:
        >= 2000 for a +-5 % estimate.
    transient_revolutions : int
        Nominal revolutions (2 pi/omega0 each) integrated before the pair is started.
    delta0 : float
        Separation in z = (q_ind, qdot_ind/omega0) (rad), restored after each renormalisation.
        Default 1e-6, not the spec's 1e-8: at rtol = 1e-9 the two trajectories' independent
        integration errors reach a few 1e-8 per revolution, so delta0 = 1e-8 measures
        integrator noise (it gave 2.5 instead of 1.6 nats/s for aluminium at 30 rad/s), while
        1e-6 and 1e-5 give the same per-revolution stretches (linear regime).
    discard : int, optional
        Renormalisations at the start that only align the separation with the leading
        direction; they are done but left out of the estimate (and of the curve).
        Default ``min(10, renormalisations // 4)``; the value used is in ``settings``.
    margin : float
        Renormalise ``margin * 2 pi/omega0`` seconds after the later of the two impacts.
    rtol, atol : float
        Integrator tolerances for both trajectories.
    random_state : int
        Seed of the initial perturbation direction (``numpy.random.default_rng``).
    progress : callable, optional
        Called with the completed fraction (of ``renormalisations``, the maximum when stopping
        early).
    target_spread : float, optional
        Stop early, as soon as the spread over the last half of the running estimate is at
        most ``target_spread * |exponent|`` (0.05 is the +-5 % convergence of spec 4.1);
        checked every 100 renormalisations from ``min_renormalisations`` on.
        ``renormalisations`` is then the maximum; ``converged`` says whether the target was reached. None (default):
        always run ``renormalisations``.
    min_renormalisations : int
        Renormalisations before an early stop may happen (default 2000, spec 4.1's minimum).

    Returns
    -------
    GroundTruthResult
        ``exponent`` (nats/s), ``exponent_bits`` (bits/s), ``exponent_per_revolution``
        (nats per mean revolution), ``spread`` (half range of the running estimate over the
        last half of the renormalisations), ``stderr`` (batch means over 10 blocks), the
        running-estimate curve and the settings (``stderr`` is nan below 20 renormalisations).
    """
    discard = _check_arguments(params, renormalisations, transient_revolutions, delta0,
                               discard, target_spread, min_renormalisations, margin)
    t_wall = time.perf_counter()
    n = params.n_segments
    w0 = params.omega0_rad_s
    T = params.drop_period_s
    horizon = 10 * T
    crank = params.schedule == "crank"
    ref = Trajectory(params, rtol=rtol, atol=atol)
    ref.advance(transient_revolutions * T)
    start_after_impact(ref, horizon, margin * T)
    pert = ref.copy()
    rng = np.random.default_rng(random_state)
    u = rng.standard_normal(2 * n + (1 if crank else 0))
    u *= delta0 / np.linalg.norm(u)
    _set_from_z(pert, _z(ref, n, w0) + u[:2 * n], n, w0)
    if crank:
        _shift_newest_sphere(pert, ref, u[2 * n] / w0)
    t0 = ref.t
    th0 = ref.y[0]
    times, logs = [], []
    skipped = 0
    for k in range(renormalisations):
        mismatch = _synchronise(ref, pert, horizon, margin * T)
        zr = _z(ref, n, w0)
        dz, mismatch = _separation(ref, pert, zr, n, w0, crank, mismatch)
        d = float(np.linalg.norm(dz))
        if mismatch or not np.isfinite(d) or d == 0.0:
            # the pair lost its one-to-one impact correspondence: restart it along a fresh
            # direction without counting this interval
            skipped += 1
            pert = ref.copy()
            u = rng.standard_normal(2 * n)
            u *= delta0 / np.linalg.norm(u)
            _set_from_z(pert, zr + u, n, w0)
            continue
        if k >= discard:
            times.append(ref.t)
            logs.append(math.log(d / delta0))
        else:
            t0 = ref.t
            th0 = ref.y[0]
        _renormalise(ref, pert, zr, dz, delta0 / d, n, w0, crank)
        if progress is not None and k % 10 == 0:
            progress(k / renormalisations)
        if target_spread is not None and k + 1 >= min_renormalisations and (k + 1) % 100 == 0:
            lam_k, spread_k = _spread(times, logs, t0)
            if spread_k <= target_spread * abs(lam_k):
                break
    if progress is not None:
        progress(1.0)
    settings = dict(renormalisations=renormalisations,
                    transient_revolutions=transient_revolutions, delta0=delta0, margin=margin,
                    discard=discard, rtol=rtol, atol=atol, random_state=random_state,
                    target_spread=target_spread, min_renormalisations=min_renormalisations,
                    coordinates="z = (theta1..theta_n, thetadot1..thetadot_n / omega0)"
                    + (" + omega0 * sphere release times" if crank else ""))
    t_rev = 2 * math.pi * (ref.t - t0) / (ref.y[0] - th0)
    return _result(params, times, logs, t0, t_rev, skipped, delta0, target_spread, settings,
                   t_wall)


def _check_arguments(params, renormalisations, transient_revolutions, delta0, discard,
                     target_spread, min_renormalisations, margin) -> int:
    """Refuse what `lyapunov` cannot do; returns `discard` (its default filled in)."""
    if params.allow_reimpact:
        raise ValueError("lyapunov needs allow_reimpact=False (the sphere states would have to "
                         "be part of the perturbation)")
    discard = check_renormalisation(renormalisations, transient_revolutions, delta0, discard,
                                    margin)
    if target_spread is not None and not (0 < target_spread < 1):
        raise ValueError(f"target_spread = {target_spread!r}; need 0 < target_spread < 1")
    if not (isinstance(min_renormalisations, int) and min_renormalisations >= 20):
        raise ValueError(f"min_renormalisations = {min_renormalisations!r}; need an integer "
                         ">= 20")
    return discard


def check_renormalisation(renormalisations, transient_revolutions, delta0, discard,
                          margin) -> int:
    """The checks `lyapunov` and `sim.spectrum.lyapunov_spectrum` share; returns `discard`
    (default min(10, renormalisations // 4))."""
    if not (isinstance(renormalisations, int) and renormalisations >= 10):
        raise ValueError(f"renormalisations = {renormalisations!r}; need an integer >= 10")
    if not (isinstance(transient_revolutions, int) and transient_revolutions >= 0):
        raise ValueError(f"transient_revolutions = {transient_revolutions!r}; need an integer >= 0")
    if not (0 < delta0 < 1e-3):
        raise ValueError(f"delta0 = {delta0!r}; need 0 < delta0 < 1e-3")
    if discard is None:
        discard = min(10, renormalisations // 4)
    if not (isinstance(discard, int) and 0 <= discard < renormalisations // 2):
        raise ValueError(f"discard = {discard!r}; need an integer in [0, renormalisations/2)")
    if not (0 < margin < 0.5):
        raise ValueError(f"margin = {margin!r}; need 0 < margin < 0.5 (fraction of a revolution)")
    return discard


def start_after_impact(ref: Trajectory, horizon: float, margin_s: float) -> None:
    """Advance `ref` to `margin_s` after its next impact, at an impact-free instant (the start
    of every renormalisation scheme here; `sim.spectrum` too)."""
    while True:
        row = _next_impact(ref, horizon)
        st, _, _ = ref.advance(row[kn.L_T] + margin_s, stop_at_impact=True)
        if st == "done":
            return


def _synchronise(ref: Trajectory, pert: Trajectory, horizon: float, margin_s: float) -> bool:
    """Advance both past their next impact, then to the common time `margin_s` after the later
    of their last impacts, with as many impacts each; returns whether the first impacts were of
    different spheres (the pair lost its one-to-one correspondence)."""
    ra = _next_impact(ref, horizon)
    pa = _next_impact(pert, horizon)
    last_r, last_p = ra[kn.L_T], pa[kn.L_T]
    cr = cp = 1
    mismatch = int(ra[kn.L_SID]) != int(pa[kn.L_SID])
    for _ in range(50):
        t_m = max(last_r, last_p) + margin_s
        if ref.t < t_m:
            st, imp, _ = ref.advance(t_m, stop_at_impact=True)
            if st == "impact":
                cr += 1
                last_r = imp[-1, kn.L_T]
        if pert.t < t_m:
            st, imp, _ = pert.advance(t_m, stop_at_impact=True)
            if st == "impact":
                cp += 1
                last_p = imp[-1, kn.L_T]
        if cr > cp:
            row = _next_impact(pert, horizon)
            cp += 1
            last_p = row[kn.L_T]
            continue
        if cp > cr:
            row = _next_impact(ref, horizon)
            cr += 1
            last_r = row[kn.L_T]
            continue
        if ref.t == t_m and pert.t == t_m:
            return mismatch
    raise RuntimeError("could not synchronise the two trajectories between impacts")


def _separation(ref, pert, zr, n, w0, crank, mismatch):
    """(dz, mismatch): the pair's separation in z (with the spheres' release times in the crank
    schedule; a sphere in flight in only one of them is a mismatch)."""
    dz = _z(pert, n, w0) - zr
    if crank:
        sr, sp = _sphere_times(ref), _sphere_times(pert)
        common = sorted(set(sr) & set(sp))
        if set(sr) != set(sp):
            mismatch = True
        dts = np.array([(sp[i] - sr[i]) * w0 for i in common])
        dz = np.concatenate([dz, dts])
    return dz, mismatch


def _renormalise(ref, pert, zr, dz, scale, n, w0, crank) -> None:
    """Pull `pert` back towards `ref` along dz, scaled by `scale` (= delta0 / d): the spheres'
    states copied from `ref` and, in the crank schedule, their release-time offsets scaled the
    same way."""
    pert.y[2 * n + 2:] = ref.y[2 * n + 2:]
    _set_from_z(pert, zr + dz[:2 * n] * scale, n, w0)
    if crank:
        sr = _sphere_times(ref)
        for j in range(pert.sph.shape[0]):
            if pert.sph[j, kn.SP_STATUS] != 0.0:
                sid = int(pert.sph[j, kn.SP_ID])
                off = pert.sph[j, kn.SP_T0] - sr[sid]
                pert.sph[j, kn.SP_T0] = sr[sid] + off * scale


def _result(params, times, logs, t0, t_rev, skipped, delta0, target_spread, settings,
            t_wall) -> GroundTruthResult:
    """The estimate, its spread and batch-means standard error, from the renormalisations."""
    t_arr = np.asarray(times)
    l_arr = np.asarray(logs)
    if t_arr.size < 4:
        raise RuntimeError("fewer than 4 valid renormalisations; cannot estimate an exponent")
    running = np.cumsum(l_arr) / (t_arr - t0)
    lam = float(running[-1])
    half = running[running.size // 2:]
    spread = 0.5 * float(half.max() - half.min())
    # batch-means standard error: 10 consecutive blocks of renormalisations
    stderr = math.nan
    if t_arr.size >= 20:
        edges = np.linspace(0, t_arr.size, 11).astype(int)
        t_prev = np.concatenate([[t0], t_arr])
        blocks = np.array([l_arr[a:b].sum() / (t_prev[b] - t_prev[a]) for a, b in
                           zip(edges[:-1], edges[1:])])
        stderr = float(np.std(blocks, ddof=1) / np.sqrt(blocks.size))
    for a in (t_arr, l_arr, running):
        a.setflags(write=False)
    return GroundTruthResult(
        exponent=lam, exponent_bits=lam / math.log(2.0), exponent_per_revolution=lam * t_rev,
        spread=spread, spread_std=float(np.std(half)), stderr=stderr,
        converged=bool(spread <= (target_spread or 0.05) * abs(lam)), t_s=t_arr, log_stretch=l_arr,
        running=running, mean_revolution_s=float(t_rev), n_renormalisations=int(t_arr.size),
        skipped=skipped, delta0=delta0, params=params, settings=settings,
        wall_s=time.perf_counter() - t_wall)


def _spread(times: list, logs: list, t0: float) -> tuple[float, float]:
    """(running estimate at the end, half range of the running estimate over the last half)."""
    running = np.cumsum(logs) / (np.asarray(times) - t0)
    half = running[running.size // 2:]
    return float(running[-1]), 0.5 * float(half.max() - half.min())


def _shift_newest_sphere(pert: Trajectory, ref: Trajectory, dt: float) -> None:
    s = pert.sph
    live = [j for j in range(s.shape[0]) if s[j, kn.SP_STATUS] != 0.0]
    if live:
        j = max(live, key=lambda i: s[i, kn.SP_ID])
        s[j, kn.SP_T0] += dt

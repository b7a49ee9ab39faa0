"""The public simulation entry point.

Index
-----
simulate(params, *, t_end, dt_out, transient, ...)   uniformly sampled record plus impact log
"""
from __future__ import annotations

import math
import time
from typing import Callable

import numpy as np

from . import _kernels as kn
from .integrator import Trajectory
from .model import link_cm
from .params import SimParams
from .results import ImpactLog, SimRecord

__all__ = ["simulate"]


def simulate(params: SimParams, *, t_end: float, dt_out: float = 1e-3, transient: float = 0.0,
             link: int = 5, all_states: bool = False, rtol: float = 1e-9, atol: float = 1e-11,
             drop_spheres: bool = True, y0: np.ndarray | None = None,
             progress: Callable[[float], None] | None = None,
             chunk_s: float = 5.0) -> SimRecord:
    """Simulate the flexible slider-crank hit by falling spheres.

    Parameters
    ----------
    params : SimParams
        Parameter set (see :mod:`sim.params`).
    t_end : float
        End time (s), measured from t = 0; the record covers [transient, t_end].
    dt_out : float
        Output sampling interval (s); samples come from the DOP853 dense output.
    transient : float
        Initial time (s) that is integrated but not recorded. Spec 4.1 advises 100 revolutions.
    link : int
        Rod link (paper numbering 2..n+1) whose mass centre is recorded as x_c5_m, y_c5_m
        and whose bending (the spring angles at its two end joints) as bend_c5_rad.
    all_states : bool
        Also keep the full state (q, qdot) at every sample in ``record.states``.
    rtol, atol : float
        Integrator tolerances (spec 4.1: 1e-9, 1e-11).
    drop_spheres : bool
        False gives the free mechanism (no impacts; for checks).
    y0 : array, optional
        Initial state (q, qdot); default: the undeformed rigid state of spec 3.6.
    progress : callable, optional
        Called with the completed fraction in [0, 1] after every chunk.
    chunk_s : float
        Simulated seconds per compiled call (granularity of ``progress``).

    Returns
    -------
    SimRecord
        Frozen record; ``record.impacts`` holds the impacts inside the recorded window,
        ``record.impacts_all`` every impact since t = 0.
    """
    if not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end = {t_end!r} s; it must be finite and > 0")
    if not (math.isfinite(dt_out) and 0 < dt_out <= t_end):
        raise ValueError(f"dt_out = {dt_out!r} s; it must lie in (0, t_end]")
    if not (math.isfinite(transient) and 0 <= transient < t_end):
        raise ValueError(f"transient = {transient!r} s; it must lie in [0, t_end = {t_end}) s")
    if not (2 <= link <= params.n_segments + 1):
        raise ValueError(f"link = {link!r}; rod links are numbered 2..{params.n_segments + 1}")
    t_wall = time.perf_counter()
    tr = Trajectory(params, rtol=rtol, atol=atol, y0=y0, spheres=drop_spheres)
    n_total = int(math.floor((t_end - transient) / dt_out + 1e-9)) + 1
    ny = tr.y.shape[0]
    out = np.empty((n_total, ny))
    logs = []
    filled = 0
    tr.cnt[kn.CNT_ISAMP] = 0
    t_chunk = 0.0
    while tr.t < t_end:
        t_chunk = min(t_end, tr.t + chunk_s)
        i_hi = min(n_total, int(math.floor((t_chunk - transient) / dt_out + 1e-9)) + 1)
        n_here = max(0, i_hi - filled)
        _, imp, smp = tr.advance(t_chunk, samp_t0=transient, samp_dt=dt_out, n_samples=n_here)
        out[filled:filled + smp.shape[0]] = smp
        filled += smp.shape[0]
        logs.append(imp)
        if progress is not None:
            progress(min(1.0, tr.t / t_end))
    out = out[:filled]
    imp_all = np.concatenate(logs) if logs else np.zeros((0, kn.N_LOG))
    N = tr.model.N
    q = out[:, :N]
    x5, y5 = link_cm(params, q, link)
    xs = np.cos(q) @ tr.model.aC
    # python index k = link - 1; the end joints of a link at the rod's ends (2 or n+1) are pins
    # without a spring (model-spec E2), whose side counts as straight
    k = link - 1
    lo = q[:, k - 1] if k >= 2 else q[:, k]
    hi = q[:, k + 1] if k + 1 <= N - 1 else q[:, k]
    bend = 0.5 * (hi - lo)
    t_s = transient + dt_out * np.arange(filled)
    log_all = ImpactLog.from_array(imp_all, kn.LOG_NAMES)
    log_win = ImpactLog.from_array(imp_all[imp_all[:, kn.L_T] >= transient], kn.LOG_NAMES)
    states = None
    if all_states:
        states = out[:, :2 * N].copy()
        states.setflags(write=False)

    def ro(a):
        a = np.ascontiguousarray(a, dtype=np.float64)
        a.setflags(write=False)
        return a

    return SimRecord(t_s=ro(t_s), x_c5_m=ro(x5), y_c5_m=ro(y5), theta1_rad=ro(q[:, 0]),
                     omega1_rad_s=ro(out[:, N]), x_slider_m=ro(xs), bend_c5_rad=ro(bend),
                     work_motor_J=ro(out[:, 2 * N]), work_damping_J=ro(out[:, 2 * N + 1]),
                     states=states, impacts=log_win, impacts_all=log_all, params=params,
                     link=link, dt_s=float(dt_out), transient_s=float(transient), rtol=rtol,
                     atol=atol, nfev=tr.nfev, wall_s=time.perf_counter() - t_wall)

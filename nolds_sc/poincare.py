"""Poincaré sections and return maps.

poincare_section      crossings of a hyperplane by a trajectory, interpolated (linear or cubic)
stroboscopic_section  the state once per period, or at the crossings of a phase (e.g. the crank
                      angle) through a value, interpolated
return_map            (v[i], v[i+lag]) pairs of a sequence of section values

A trajectory is an (n, d) array of states in time order: several measured channels, or delay
vectors (`delay_embed`). The section is the hyperplane normal . p = offset; `direction` +1 keeps
crossings where normal . p increases, -1 where it decreases, 0 both. Between the two samples that
straddle the plane, "linear" interpolates the crossing time and the state linearly (error of
order dt^2); "cubic" fits a cubic through four samples around the crossing and finds its root by
bisection (error of order dt^4), so coarse sampling still gives sharp sections.
"""
from __future__ import annotations

import numpy as np

from ._validation import as_points, as_series, check_positive
from .results import PoincareResult

__all__ = ["poincare_section", "stroboscopic_section", "return_map"]


def _cubic_weights(u):
    """Lagrange weights of samples at -1, 0, 1, 2 for the position u in [0, 1]."""
    return np.array([-u * (u - 1) * (u - 2) / 6.0, (u + 1) * (u - 1) * (u - 2) / 2.0,
                     -(u + 1) * u * (u - 2) / 2.0, (u + 1) * u * (u - 1) / 6.0])


def _locate(s, i, interpolation):
    """Fraction u in [0, 1] of the zero of the signed distance s between samples i and i + 1."""
    lin = s[i] / (s[i] - s[i + 1])
    if interpolation == "linear" or i == 0 or i + 2 >= s.size:
        return lin
    c = s[i - 1 : i + 3]
    lo, hi = 0.0, 1.0
    flo = s[i]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        fm = float(_cubic_weights(mid) @ c)
        if (fm > 0) == (flo > 0):
            lo, flo = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi)


def _interp(points, i, u, interpolation):
    if interpolation == "linear" or i == 0 or i + 2 >= points.shape[0]:
        return points[i] + u * (points[i + 1] - points[i])
    return _cubic_weights(u) @ points[i - 1 : i + 3]


def _check_interp(interpolation):
    if interpolation not in ("linear", "cubic"):
        raise ValueError(f"unknown interpolation {interpolation!r}; use 'linear' or 'cubic'")


def poincare_section(points, *, plane, direction: int = 1, dt: float = 1.0, t0: float = 0.0,
                     interpolation: str = "cubic") -> PoincareResult:
    """Crossings of the hyperplane `plane` by the trajectory `points`.

    Parameters
    ----------
    points : array_like, shape (n, d)
        States in time order, sampled every `dt` from `t0`.
    plane : (int, float) or (array_like, float)
        ``(j, value)`` for the plane p_j = value, or ``(normal, offset)`` for normal . p = offset.
    direction : {1, -1, 0}
        Keep upward (+1), downward (-1) or all crossings.
    dt, t0 : float
        Sampling interval and first time (time units).
    interpolation : {"cubic", "linear"}

    Returns
    -------
    PoincareResult
        ``kind="plane"``; times and states at the crossings.
    """
    pts = as_points(points)
    dt = check_positive(dt, "dt")
    _check_interp(interpolation)
    normal, offset = plane
    if np.isscalar(normal):
        j = int(normal)
        if not 0 <= j < pts.shape[1]:
            raise ValueError(f"plane index {j} is out of range for {pts.shape[1]} coordinates")
        normal = np.zeros(pts.shape[1])
        normal[j] = 1.0
    normal = np.asarray(normal, float)
    if normal.shape != (pts.shape[1],) or not np.any(normal):
        raise ValueError(f"plane normal must be a nonzero vector of length {pts.shape[1]}")
    if direction not in (1, -1, 0):
        raise ValueError(f"direction must be 1, -1 or 0, got {direction!r}")
    s = pts @ normal - float(offset)
    up = (s[:-1] < 0) & (s[1:] >= 0)
    down = (s[:-1] > 0) & (s[1:] <= 0)
    mask = up if direction == 1 else down if direction == -1 else (up | down)
    idx = np.flatnonzero(mask)
    times, out = [], []
    for i in idx:
        u = _locate(s, i, interpolation)
        times.append(t0 + (i + u) * dt)
        out.append(_interp(pts, i, u, interpolation))
    warn = [] if idx.size else ["the trajectory never crosses the plane in the requested direction"]
    return PoincareResult(times=np.array(times), points=np.array(out).reshape(-1, pts.shape[1]),
                          kind="plane", params=dict(normal=normal.tolist(), offset=float(offset),
                                                    direction=direction, dt=dt,
                                                    interpolation=interpolation),
                          warnings=tuple(warn))


def stroboscopic_section(t, points, *, period: float | None = None, phase=None,
                         phase0: float = 0.0, interpolation: str = "cubic") -> PoincareResult:
    """The state once per forcing period, for periodically driven systems.

    Parameters
    ----------
    t : array_like, shape (n,)
        Uniformly spaced sample times.
    points : array_like, shape (n, d) or (n,)
    period : float or None
        Sample at t[0] + phase0 + k * period (time units).
    phase : array_like, shape (n,) or None
        Or: an angle in radians (e.g. the crank angle theta1); sample where its unwrapped value
        crosses phase0 + 2 pi k upwards.
    phase0 : float
        Offset (time units with `period`, radians with `phase`).
    interpolation : {"cubic", "linear"}

    Returns
    -------
    PoincareResult
        ``kind="stroboscopic"``.
    """
    t = as_series(t, name="t")
    pts = as_points(points)
    _check_interp(interpolation)
    if pts.shape[0] != t.size:
        raise ValueError(f"t has {t.size} samples but points has {pts.shape[0]}")
    if (period is None) == (phase is None):
        raise ValueError("give exactly one of period= or phase=")
    dt = (t[-1] - t[0]) / (t.size - 1)
    if period is not None:
        period = check_positive(period, "period")
        targets = np.arange(t[0] + phase0, t[-1], period)
        u_all = (targets - t[0]) / dt
        i_all = np.minimum(np.floor(u_all).astype(int), t.size - 2)
        times, out = [], []
        for i, u in zip(i_all, u_all - i_all):
            times.append(t[0] + (i + u) * dt)
            out.append(_interp(pts, i, u, interpolation))
        params = dict(period=period, phase0=phase0, interpolation=interpolation)
        res_times, res_pts = np.array(times), np.array(out).reshape(-1, pts.shape[1])
    else:
        ph = np.unwrap(as_series(phase, name="phase"))
        if ph.size != t.size:
            raise ValueError(f"phase has {ph.size} samples but t has {t.size}")
        k = np.floor((ph - phase0) / (2 * np.pi))
        # section where the cycle count k increases: phase crosses phase0 + 2 pi k
        cross = np.flatnonzero(np.diff(k) > 0)
        times, out = [], []
        for i in cross:
            level = phase0 + 2 * np.pi * k[i + 1]
            s = ph - level
            u = _locate(s, i, interpolation)
            times.append(t[0] + (i + u) * dt)
            out.append(_interp(pts, i, u, interpolation))
        params = dict(phase0=phase0, interpolation=interpolation, by="phase")
        res_times, res_pts = np.array(times), np.array(out).reshape(-1, pts.shape[1])
    warn = [] if res_times.size else ["no section points: the record is shorter than one period"]
    return PoincareResult(times=res_times, points=res_pts, kind="stroboscopic", params=params,
                          warnings=tuple(warn))


def return_map(values, *, lag: int = 1):
    """First-return map of a sequence `values` v (1-D, e.g. one coordinate of a section):
    (v[:-lag], v[lag:]), `lag` between 1 and len(v) - 1."""
    v = as_series(values, name="values")
    if not 1 <= lag < v.size:
        raise ValueError(f"lag must be between 1 and {v.size - 1}, got {lag}")
    return v[:-lag], v[lag:]

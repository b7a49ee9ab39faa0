"""Straight-line diagnostics of every window of a curve (the scaling-region detector, fit.py).

window_scan             slope, rise, residual and drift of each window of a grid
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _line_slope(y, a, b):
    """Least-squares line through (k, y[k]) for k = a..b: (slope, intercept)."""
    ysum = 0.0
    for k in range(a, b + 1):
        ysum += y[k]
    return _line_slope_given_sum(y, a, b, ysum)


@njit(cache=True, inline="always")
def _line_slope_given_sum(y, a, b, ysum):
    """_line_slope when ysum = y[a] + ... + y[b] (added in that order) is already known."""
    n = b - a + 1
    km = 0.5 * (a + b)
    ym = ysum / n
    sxy = 0.0
    for k in range(a, b + 1):
        sxy += (k - km) * (y[k] - ym)
    # sum of (k - km)^2 in closed form: the terms are multiples of 1/4, so the sum, and this
    # expression, are exact in floating point
    sxx = (n * (n * n - 1)) / 12.0
    slope = sxy / sxx
    return slope, ym - slope * km


@njit(cache=True)
def _line_sse(y, a, b, slope, intercept):
    """Sum of squared residuals of y[a..b] about the line."""
    sse = 0.0
    for k in range(a, b + 1):
        r = y[k] - (intercept + slope * k)
        sse += r * r
    return sse


@njit(cache=True)
def window_scan(y, grid, min_points, min_rise, max_residual):
    """Straight-line diagnostics of the windows [grid[i], grid[j]], i < j (see fit.window_stats)
    that can be scaling regions.

    Returns (a, b, slope, rise, residual, drift) arrays over the windows with at least
    `min_points` points, only finite values, slope > 0, rise >= min_rise and residual <=
    max_residual; the others are dropped as soon as one test fails (the slope drift, the
    costliest number, is computed only for the survivors).
    """
    g = grid.shape[0]
    cap = g * (g - 1) // 2
    A = np.empty(cap, np.int64)
    B = np.empty(cap, np.int64)
    S = np.empty(cap)
    R = np.empty(cap)
    RES = np.empty(cap)
    D = np.empty(cap)
    finite_upto = np.empty(y.shape[0], np.int64)  # index of the next non-finite value
    nxt = y.shape[0]
    for k in range(y.shape[0] - 1, -1, -1):
        if not np.isfinite(y[k]):
            nxt = k
        finite_upto[k] = nxt
    sub = np.empty(4)
    m = 0
    for i in range(g):
        a = grid[i]
        ysum = 0.0  # y[a] + ... + y[b], added in order as b moves along the grid
        k_next = a
        for j in range(i + 1, g):
            b = grid[j]
            n = b - a + 1
            if finite_upto[a] <= b:
                break
            while k_next <= b:
                ysum += y[k_next]
                k_next += 1
            if n < min_points or n < 3:
                continue
            slope, intercept = _line_slope_given_sum(y, a, b, ysum)
            rise = slope * (b - a)
            if not (slope > 0.0 and rise >= min_rise):
                continue
            rms = math.sqrt(_line_sse(y, a, b, slope, intercept) / n)
            residual = rms / abs(rise) if rise != 0.0 else np.inf
            if not residual <= max_residual:
                continue
            parts = 4 if n >= 12 else 2
            for p in range(parts):
                e0 = a + int(np.round(p * (n - 1) / parts))
                e1 = a + int(np.round((p + 1) * (n - 1) / parts))
                sub[p] = _line_slope(y, e0, e1)[0]
            lo = sub[0]
            hi = sub[0]
            for p in range(1, parts):
                lo = min(lo, sub[p])
                hi = max(hi, sub[p])
            drift = (hi - lo) / abs(slope) if slope != 0.0 else np.inf
            A[m] = a
            B[m] = b
            S[m] = slope
            R[m] = rise
            RES[m] = residual
            D[m] = drift
            m += 1
    return A[:m], B[:m], S[:m], R[:m], RES[:m], D[:m]

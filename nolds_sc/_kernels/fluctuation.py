"""numba kernels of the fluctuation analyses (private; nolds_sc.fluctuation validates).

dfa_windows   mean squared residual of a polynomial trend (order 1 or 2) in each window
rs_windows    rescaled range R/S of each non-overlapping window (NaN where R = 0)

Both loop over independent windows (prange) and write one value per window, so the results
are the same for any number of threads.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(parallel=True, cache=True)
def dfa_windows(profile, n, starts, order):
    """F^2 of every window profile[s : s + n], s in `starts`: the mean squared residual of the
    least-squares polynomial of degree `order` (1 or 2), fitted with the discrete orthogonal
    polynomials 1, u, u^2 - (n^2 - 1)/12 (u = t - (n - 1)/2) so that no normal equations are
    solved and the profile's offset cancels before squaring."""
    out = np.empty(starts.shape[0])
    c = 0.5 * (n - 1)
    k2 = (n * n - 1.0) / 12.0
    s11 = 0.0
    s22 = 0.0
    for t in range(n):
        u = t - c
        s11 += u * u
        s22 += (u * u - k2) ** 2
    for w in prange(starts.shape[0]):
        s = starts[w]
        mean = 0.0
        for t in range(n):
            mean += profile[s + t]
        mean /= n
        b1 = 0.0
        b2 = 0.0
        for t in range(n):
            u = t - c
            y = profile[s + t] - mean
            b1 += y * u
            b2 += y * (u * u - k2)
        c1 = b1 / s11
        c2 = b2 / s22 if order >= 2 else 0.0
        acc = 0.0
        for t in range(n):
            u = t - c
            e = profile[s + t] - mean - c1 * u - c2 * (u * u - k2)
            acc += e * e
        out[w] = acc / n
    return out


@njit(parallel=True, cache=True)
def rs_windows(x, n, m):
    """(R/S) of the m windows x[w n : (w + 1) n]: R = range of the cumulated deviations from
    the window mean, S = standard deviation with ddof = 1 (as nolds and Weron 2002). NaN where
    R = 0 (a constant window)."""
    out = np.empty(m)
    for w in prange(m):
        s = w * n
        mean = 0.0
        for t in range(n):
            mean += x[s + t]
        mean /= n
        y = 0.0
        ymax = -np.inf
        ymin = np.inf
        ss = 0.0
        for t in range(n):
            d = x[s + t] - mean
            y += d
            ss += d * d
            if y > ymax:
                ymax = y
            if y < ymin:
                ymin = y
        r = ymax - ymin
        out[w] = r / np.sqrt(ss / (n - 1)) if r != 0.0 else np.nan
    return out

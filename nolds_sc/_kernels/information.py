"""Average mutual information against the lag (delay.py).

mutual_information_lags histogram mutual information of x(t) and x(t + lag), lag = 0..max_lag
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


@njit(parallel=True, cache=True)
def mutual_information_lags(codes, n_bins, max_lag):
    """Average mutual information (nats) between codes[i] and codes[i + lag], lag = 0..max_lag.

    `codes` are bin indices 0..n_bins-1. For each lag the joint histogram of the overlapping
    n - lag pairs gives I = sum p_ab ln(p_ab / (p_a p_b)), marginals taken from the same pairs.
    """
    n = codes.shape[0]
    out = np.empty(max_lag + 1)
    for lag in prange(max_lag + 1):
        joint = np.zeros((n_bins, n_bins), np.int64)
        m = n - lag
        for i in range(m):
            joint[codes[i], codes[i + lag]] += 1
        pa = np.zeros(n_bins)
        pb = np.zeros(n_bins)
        for a in range(n_bins):
            for b in range(n_bins):
                pa[a] += joint[a, b]
                pb[b] += joint[a, b]
        mi = 0.0
        for a in range(n_bins):
            for b in range(n_bins):
                c = joint[a, b]
                if c > 0:
                    mi += c * math.log(c * m / (pa[a] * pb[b]))
        out[lag] = mi / m
    return out

"""Wolf's fixed-evolution-time kernel.

wolf_fet                follow one neighbour, replace it when it strays or turns (Wolf 1985)
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .divergence import _pair_acc
from .kdtree import EUCLIDEAN, knn_query


@njit(cache=True)
def _dist(points, a, b, metric):
    acc = _pair_acc(points, a, b, metric)
    return math.sqrt(acc) if metric == EUCLIDEAN else acc


@njit(cache=True)
def wolf_fet(points, n_usable, perm, start, end, left, right, lo, hi, pp, theiler, metric,
             evolve, scale_min, scale_max, max_angle, n_candidates):
    """Wolf et al. (1985) fixed-evolution-time loop.

    The tree holds points[:n_usable] (points that can still be evolved). Returns (log_ratio,
    flag, ref, dist0): per evolution step the log stretching ln(L1/L0), how the next neighbour
    was chosen (0 replaced within max_angle, 1 kept the evolved neighbour, 2 replaced by the
    best angle above max_angle, 3 no neighbour in range: nearest taken), the reference index and
    the starting distance.
    """
    n_steps = (n_usable - 1) // evolve
    log_ratio = np.full(n_steps, np.nan)
    flag = np.zeros(n_steps, np.int64)
    refs = np.zeros(n_steps, np.int64)
    d0s = np.zeros(n_steps)
    k = n_candidates
    stack = np.empty(256, np.int64)
    bounds = np.empty(256)
    hd = np.empty(k)
    hj = np.empty(k, np.int64)
    ci = np.empty(k, np.int64)
    cd = np.empty(k)
    big = np.inf
    # first neighbour: nearest with distance >= scale_min
    i = 0
    cnt = knn_query(points, i, perm, start, end, left, right, lo, hi, pp, theiler, metric, k,
                    big, stack, bounds, hd, hj, ci, cd)
    j = -1
    for s in range(cnt):
        if cd[s] >= scale_min:
            j = ci[s]
            break
    if j < 0 and cnt > 0:
        j = ci[0]
    step = 0
    while step < n_steps and j >= 0:
        L0 = _dist(points, i, j, metric)
        i1 = i + evolve
        j1 = j + evolve
        if i1 >= n_usable or j1 >= points.shape[0]:
            break
        L1 = _dist(points, i1, j1, metric)
        refs[step] = i
        d0s[step] = L0
        if L0 > 0 and L1 > 0:
            log_ratio[step] = math.log(L1 / L0)
        # choose the neighbour of i1 for the next step
        bound = scale_max * scale_max if metric == EUCLIDEAN else scale_max
        cnt = knn_query(points, i1, perm, start, end, left, right, lo, hi, pp, theiler, metric,
                        k, bound, stack, bounds, hd, hj, ci, cd)
        best = -1
        best_angle = np.inf
        for s in range(cnt):
            c = ci[s]
            if cd[s] < scale_min or c == j1:
                continue
            # angle between (X_c - X_i1) and (X_j1 - X_i1)
            dot = 0.0
            n1 = 0.0
            n2 = 0.0
            for t in range(points.shape[1]):
                u = points[c, t] - points[i1, t]
                v = points[j1, t] - points[i1, t]
                dot += u * v
                n1 += u * u
                n2 += v * v
            if n1 == 0.0 or n2 == 0.0:
                continue
            cosang = dot / math.sqrt(n1 * n2)
            if cosang > 1.0:
                cosang = 1.0
            elif cosang < -1.0:
                cosang = -1.0
            ang = math.acos(cosang)
            if ang < best_angle:
                best_angle = ang
                best = c
        if best >= 0 and best_angle <= max_angle:
            j = best
            flag[step] = 0
        elif L1 <= scale_max and L1 >= scale_min and j1 < n_usable:
            j = j1
            flag[step] = 1
        elif best >= 0:
            j = best
            flag[step] = 2
        else:
            cnt = knn_query(points, i1, perm, start, end, left, right, lo, hi, pp, theiler,
                            metric, k, big, stack, bounds, hd, hj, ci, cd)
            j = ci[0] if cnt > 0 else -1
            flag[step] = 3
        i = i1
        step += 1
    return log_ratio[:step], flag[:step], refs[:step], d0s[:step]

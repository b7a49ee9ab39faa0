"""numba kernels of the nonlinear noise reduction (private; callers validate).

lazy_pass      Schreiber's simple filter: the centre coordinate of each delay vector replaced
               by its mean over the vector's radius neighbourhood (one pass)
ghkss_pass     locally projective correction (Grassberger et al. 1993) of every delay vector:
               the projection of (neighbourhood mean - vector) onto the directions of least
               local variance, in the weighted metric R (first and last coordinates heavy)

Metric codes as in _kernels: 0 Euclidean (squared bounds), 1 maximum norm. Parallel loops run
over independent delay vectors and write disjoint rows, so the results do not depend on the
number of threads.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from .kdtree import knn_query
from .recurrence import radius_query


@njit(parallel=True, cache=True)
def lazy_pass(points, perm, start, end, left, right, lo, hi, pp, theiler, metric, bound, centre,
              n_chunks):
    """New centre coordinates (mean over neighbours j, the vector itself included, with
    acc(i, j) <= bound and |i - j| > theiler) and neighbourhood sizes of every vector."""
    n = points.shape[0]
    out = np.empty(n)
    sizes = np.zeros(n, np.int64)
    chunk = (n + n_chunks - 1) // n_chunks
    for c in prange(n_chunks):
        stack = np.empty(256, np.int64)
        bounds = np.empty(256)
        cap = 256
        buf = np.empty(cap, np.int64)
        for i in range(c * chunk, min(n, (c + 1) * chunk)):
            cnt = radius_query(points, i, perm, start, end, left, right, lo, hi, pp, theiler,
                               metric, bound, stack, bounds, buf, 0, cap)
            if cnt > cap:
                cap = 2 * cnt
                buf = np.empty(cap, np.int64)
                cnt = radius_query(points, i, perm, start, end, left, right, lo, hi, pp,
                                   theiler, metric, bound, stack, bounds, buf, 0, cap)
            s = points[i, centre]
            for t in range(cnt):
                s += points[buf[t], centre]
            out[i] = s / (cnt + 1)
            sizes[i] = cnt + 1
    return out, sizes


@njit(parallel=True, cache=True)
def ghkss_pass(points, perm, start, end, left, right, lo, hi, pp, theiler, metric, bound,
               min_neighbors, q, weights, n_chunks):
    """Correction vector of every delay vector and its neighbourhood size.

    Neighbourhood: the vector and every j with acc <= bound, |i - j| > theiler; when fewer than
    `min_neighbors` qualify, the `min_neighbors` nearest instead. With mean m and the
    covariance C of R (s_j - m) (R = diag(weights)), the correction is
    R^-1 sum_a e_a e_a^T R (m - s_i) over the dim - q eigenvectors e_a of least variance.
    """
    n, d = points.shape
    corr = np.zeros((n, d))
    sizes = np.zeros(n, np.int64)
    chunk = (n + n_chunks - 1) // n_chunks
    k = min_neighbors
    for c in prange(n_chunks):
        stack = np.empty(256, np.int64)
        bounds = np.empty(256)
        cap = max(256, k)  # the k-nearest fallback writes k indices into buf
        buf = np.empty(cap, np.int64)
        hd = np.empty(k)
        hj = np.empty(k, np.int64)
        kidx = np.empty(k, np.int64)
        kdist = np.empty(k)
        mean = np.empty(d)
        cov = np.empty((d, d))
        u = np.empty(d)
        for i in range(c * chunk, min(n, (c + 1) * chunk)):
            cnt = radius_query(points, i, perm, start, end, left, right, lo, hi, pp, theiler,
                               metric, bound, stack, bounds, buf, 0, cap)
            if cnt > cap:
                cap = 2 * cnt
                buf = np.empty(cap, np.int64)
                cnt = radius_query(points, i, perm, start, end, left, right, lo, hi, pp,
                                   theiler, metric, bound, stack, bounds, buf, 0, cap)
            if cnt < k:
                cnt = knn_query(points, i, perm, start, end, left, right, lo, hi, pp, theiler,
                                metric, k, np.inf, stack, bounds, hd, hj, kidx, kdist)
                for t in range(cnt):
                    buf[t] = kidx[t]
            m = cnt + 1
            sizes[i] = m
            if m <= q + 1:
                continue
            for a in range(d):
                s = points[i, a]
                for t in range(cnt):
                    s += points[buf[t], a]
                mean[a] = s / m
            for a in range(d):
                for b in range(d):
                    cov[a, b] = 0.0
            for t in range(-1, cnt):
                j = i if t < 0 else buf[t]
                for a in range(d):
                    u[a] = weights[a] * (points[j, a] - mean[a])
                for a in range(d):
                    for b in range(a, d):
                        cov[a, b] += u[a] * u[b]
            for a in range(d):
                for b in range(a, d):
                    cov[a, b] /= m
                    cov[b, a] = cov[a, b]
            _, vecs = np.linalg.eigh(cov)  # ascending eigenvalues
            for a in range(d):
                u[a] = weights[a] * (mean[a] - points[i, a])
            for e in range(d - q):
                dot = 0.0
                for a in range(d):
                    dot += vecs[a, e] * u[a]
                for a in range(d):
                    corr[i, a] += vecs[a, e] * dot / weights[a]
    return corr, sizes

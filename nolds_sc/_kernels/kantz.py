"""Kantz's divergence kernel.

kantz_blocks            per-block sums of ln(mean distance in an epsilon-neighbourhood)
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .kdtree import EUCLIDEAN


@njit(parallel=True, cache=True)
def kantz_blocks(points, refs, idx, dist, max_steps, metric, radii, block_edges):
    """Kantz (1994) per-block sums: for each radius r, each reference refs[q] whose neighbour set
    U(r) = {idx[q, s] : dist[q, s] <= r} is not empty contributes ln(mean_j d(i+k, j+k)).

    Block b holds the references block_edges[b] <= q < block_edges[b+1]. Returns (sums, counts)
    of shape (n_radii, n_blocks, max_steps + 1).
    """
    n_blocks = block_edges.shape[0] - 1
    n_r = radii.shape[0]
    kmax = idx.shape[1]
    d = points.shape[1]
    sums = np.zeros((n_r, n_blocks, max_steps + 1))
    counts = np.zeros((n_r, n_blocks, max_steps + 1), np.int64)
    for b in prange(n_blocks):
        acc = np.empty(kmax)
        for qi in range(block_edges[b], block_edges[b + 1]):
            i = refs[qi]
            for k in range(max_steps + 1):
                for s in range(kmax):
                    j = idx[qi, s]
                    if j < 0:
                        break
                    tot = 0.0
                    for c in range(d):
                        t = points[i + k, c] - points[j + k, c]
                        if metric == EUCLIDEAN:
                            tot += t * t
                        else:
                            t = abs(t)
                            if t > tot:
                                tot = t
                    acc[s] = math.sqrt(tot) if metric == EUCLIDEAN else tot
                for r in range(n_r):
                    total = 0.0
                    m = 0
                    for s in range(kmax):
                        if idx[qi, s] < 0 or dist[qi, s] > radii[r]:
                            break
                        total += acc[s]
                        m += 1
                    if m > 0 and total > 0.0:
                        sums[r, b, k] += math.log(total / m)
                        counts[r, b, k] += 1
    return sums, counts

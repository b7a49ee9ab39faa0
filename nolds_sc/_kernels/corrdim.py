"""numba kernels of the correlation dimension (private; callers validate the inputs).

node_time_ranges    smallest and largest time index in each kd-tree node
pair_count_blocks   per-block histograms of the pair distances of reference points against
                    every point, within a set of radii, the Theiler window excluded

Metric codes as in `nolds_sc._kernels` (0 = Euclidean, squared distances internally; 1 =
Chebyshev). The parallel loop runs over blocks of reference points, each writing its own row,
so the counts are identical for any number of threads.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from .kdtree import EUCLIDEAN, _box_distance, _point_distance  # noqa: F401


@njit(cache=True, inline="always")
def _first_at_least(r2, dd, lo, hi):
    """Smallest k in [lo, hi] with r2[k] >= dd (r2 ascending; the caller ensures r2[hi] >= dd)."""
    while lo < hi:
        mid = (lo + hi) >> 1
        if r2[mid] >= dd:
            hi = mid
        else:
            lo = mid + 1
    return lo


@njit(cache=True)
def _box_far(q, lo, hi, node, metric):
    """Largest distance (squared for Euclidean) from q to the box of `node`.

    Computed like `_point_distance` (the same differences, in the same order), so by the
    monotonicity of IEEE rounding every point of the box has a computed distance between
    `_box_distance` and this value.
    """
    acc = 0.0
    for k in range(q.shape[0]):
        v = q[k]
        a = v - lo[node, k]
        b = hi[node, k] - v
        t = a if a > b else b
        if metric == EUCLIDEAN:
            acc += t * t
        elif t > acc:
            acc = t
    return acc


@njit(cache=True)
def node_time_ranges(perm, start, end, left):
    """Smallest and largest row index (time) held by each node of a kd-tree."""
    n_nodes = start.shape[0]
    tmin = np.empty(n_nodes, np.int64)
    tmax = np.empty(n_nodes, np.int64)
    for node in range(n_nodes):
        a = perm[start[node]]
        b = a
        for p in range(start[node], end[node]):
            j = perm[p]
            if j < a:
                a = j
            if j > b:
                b = j
        tmin[node] = a
        tmax[node] = b
    return tmin, tmax


TABLE_BITS = 5  # table cells per factor 2 of r2: 2**5


@njit(cache=True)
def _bin_table(r2):
    """Lookup table from the leading bits of a positive float64 v in [r2[0], r2[-1]] to the
    smallest k with r2[k] >= (the smallest float with those bits): the bin of v is then at most
    a few steps above. Order of positive floats equals the order of their bit patterns."""
    shift = 52 - TABLE_BITS
    fb = np.empty(1)
    ib = fb.view(np.int64)
    fb[0] = r2[0]
    key0 = ib[0] >> shift
    fb[0] = r2[r2.shape[0] - 1]
    key1 = ib[0] >> shift
    size = key1 - key0 + 1
    table = np.empty(size, np.int64)
    k = 0
    for c in range(size):
        ib[0] = (key0 + c) << shift  # the smallest float of this cell
        v = fb[0]
        while k < r2.shape[0] - 1 and r2[k] < v:
            k += 1
        table[c] = k
    return table, key0, shift


@njit(parallel=True, cache=True)
def pair_count_blocks(points, perm, start, end, left, right, lo, hi, pp, tmin, tmax, refs,
                      block_edges, r2, theiler, metric):
    """Histogram of the distances from each reference point to every other point.

    For reference rows i = refs[t] (t in block b = block_edges[b] .. block_edges[b+1] - 1) and
    every row j of `points` with |i - j| > theiler, the pair adds 1 to ``out[b, k]`` for the
    smallest k with dist(i, j) <= r[k] (pairs farther than r[-1] are not counted). `r2` holds
    r**2 for the Euclidean metric, r for Chebyshev. The cumulative sum over k is the number of
    pairs within r[k]. A kd-tree range search at r[-1] (the tree from `kdtree_build`, `tmin` and
    `tmax` from `node_time_ranges`): a node whose box lies inside one bin adds all its points
    (less those in the Theiler window) without their distances; no distance matrix, O(1) work
    memory per thread.
    """
    d = points.shape[1]
    n_blocks = block_edges.shape[0] - 1
    n_r = r2.shape[0]
    rmax = r2[n_r - 1]
    out = np.zeros((n_blocks, n_r), np.int64)
    table, key0, shift = _bin_table(r2)
    for b in prange(n_blocks):
        stack = np.empty(256, np.int64)
        q = np.empty(d)
        fb = np.empty(1)
        ib = fb.view(np.int64)
        for t in range(block_edges[b], block_edges[b + 1]):
            i = refs[t]
            for k in range(d):
                q[k] = points[i, k]
            top = 0
            stack[0] = 0
            while top >= 0:
                node = stack[top]
                top -= 1
                near = _box_distance(q, lo, hi, node, metric)
                if near > rmax:
                    continue
                far = _box_far(q, lo, hi, node, metric)
                k_lo = _first_at_least(r2, near, 0, n_r - 1)
                if far <= rmax:
                    k_hi = _first_at_least(r2, far, k_lo, n_r - 1)
                else:
                    k_hi = n_r - 1
                if k_lo == k_hi and far <= rmax:  # the whole box lies in one bin
                    cnt = end[node] - start[node]
                    if tmax[node] >= i - theiler and tmin[node] <= i + theiler:
                        for p in range(start[node], end[node]):
                            if abs(perm[p] - i) <= theiler:
                                cnt -= 1
                    out[b, k_lo] += cnt
                elif left[node] < 0:
                    for p in range(start[node], end[node]):
                        j = perm[p]
                        if abs(j - i) <= theiler:
                            continue
                        dd = _point_distance(q, pp, p, rmax, metric)
                        if dd <= rmax:
                            if dd <= r2[0]:
                                k = 0
                            else:
                                fb[0] = dd
                                k = table[(ib[0] >> shift) - key0]
                                while r2[k] < dd:
                                    k += 1
                            out[b, k] += 1
                else:
                    stack[top + 1] = right[node]
                    stack[top + 2] = left[node]
                    top += 2
    return out

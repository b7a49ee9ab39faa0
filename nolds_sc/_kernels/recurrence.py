"""numba kernels of recurrence quantification and the neighbourhood filters (private).

radius_rows_capped every neighbour j of a batch of rows i with d(i, j) <= radius, |i - j| > theiler,
                   up to a cap per row (kd-tree; nodes wholly inside are taken without a test)
radius_rows_pack   those rows packed into one array, the rows over the cap queried again
rqa_merge          one sequential sweep over those rows: diagonal run lengths, vertical runs,
                   recurrence counts and the downsampled picture, with O(N) state
pair_bounds        (squared, for Euclidean) distances of given pairs (rate -> radius)

The bound is in the kernel's units: the squared radius for the Euclidean metric (code 0), the
radius for the maximum norm (code 1), so that the test "recurrent" is exactly ``acc <= bound``
with acc accumulated coordinate by coordinate, in the same order as a brute-force twin.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange

from .kdtree import EUCLIDEAN, _push_children


@njit(cache=True, inline="always")
def _box_far(q, lo, hi, node, metric):
    """Largest distance (squared for Euclidean) from q to any point of the node's box."""
    acc = 0.0
    for k in range(q.shape[0]):
        a = abs(q[k] - lo[node, k])
        b = abs(hi[node, k] - q[k])
        t = a if a > b else b
        if metric == EUCLIDEAN:
            acc += t * t
        elif t > acc:
            acc = t
    return acc


@njit(cache=True)
def radius_query(points, i, perm, start, end, left, right, lo, hi, pp, theiler, metric, bound,
                 stack, bounds, out, pos, limit):
    """Neighbours j of row i with acc(i, j) <= bound and |i - j| > theiler, written to out
    from `pos` on while below `limit` (tree order, not sorted), counted beyond it. Returns the
    position after the last neighbour (pos + the count)."""
    q = points[i]
    d = points.shape[1]
    top = 0
    stack[0] = 0
    bounds[0] = 0.0
    while top >= 0:
        node = stack[top]
        bnd = bounds[top]
        top -= 1
        if bnd > bound:
            continue
        if _box_far(q, lo, hi, node, metric) <= bound:  # the whole box lies in the ball
            for p in range(start[node], end[node]):
                j = perm[p]
                if abs(j - i) > theiler:
                    if pos < limit:
                        out[pos] = j
                    pos += 1
            continue
        if left[node] < 0:
            for p in range(start[node], end[node]):
                j = perm[p]
                if abs(j - i) <= theiler:
                    continue
                acc = 0.0
                for t in range(d):
                    u = pp[p, t] - q[t]
                    if metric == EUCLIDEAN:
                        acc += u * u
                    else:
                        u = abs(u)
                        if u > acc:
                            acc = u
                    if acc > bound:
                        break
                if acc <= bound:
                    if pos < limit:
                        out[pos] = j
                    pos += 1
        else:
            top = _push_children(q, lo, hi, left, right, node, stack, bounds, top, metric)
    return pos


@njit(parallel=True, cache=True)
def radius_rows_capped(points, i0, i1, perm, start, end, left, right, lo, hi, pp, theiler,
                       metric, bound, cap):
    """Neighbour lists of rows i0 <= i < i1, at most `cap` each, in a (m, cap) array, and the
    true number of neighbours of every row (a row with more than `cap` is incomplete)."""
    m = i1 - i0
    out = np.empty((m, cap), np.int64)
    counts = np.zeros(m, np.int64)
    for r in prange(m):
        stack = np.empty(256, np.int64)
        bounds = np.empty(256)
        row = out[r]
        counts[r] = radius_query(points, i0 + r, perm, start, end, left, right, lo, hi, pp,
                                 theiler, metric, bound, stack, bounds, row, 0, cap)
    return out, counts


@njit(parallel=True, cache=True)
def radius_rows_pack(points, i0, i1, perm, start, end, left, right, lo, hi, pp, theiler,
                     metric, bound, capped, offsets):
    """The rows of radius_rows_capped in one array, row r in offsets[r]:offsets[r + 1]; rows
    that did not fit their cap are queried again."""
    m = i1 - i0
    cap = capped.shape[1]
    out = np.empty(offsets[m], np.int64)
    for r in prange(m):
        a = offsets[r]
        c = offsets[r + 1] - a
        if c <= cap:
            for t in range(c):
                out[a + t] = capped[r, t]
        else:
            stack = np.empty(256, np.int64)
            bounds = np.empty(256)
            radius_query(points, i0 + r, perm, start, end, left, right, lo, hi, pp, theiler,
                         metric, bound, stack, bounds, out, a, a + c)
    return out


@njit(cache=True)
def rqa_merge(i0, i1, rows, offsets, theiler, stamps, lens, diag_at, vert_hist, image, pix):
    """Fold rows i0 <= i < i1 (in order, each after row i - 1) into the running counts.

    stamps[i % 2, j] == i marks j as a neighbour of row i; lens[i % 2, j] is the length of the
    diagonal run (upper triangle, j > i + theiler) ending at (i, j). diag_at[L] counts points of
    the upper triangle whose run so far has length exactly L: lines of length >= L number
    diag_at[L] (each line has one point at every length up to its own). vert_hist[v] counts
    the vertical lines of length v (runs of consecutive j in a row, which by symmetry are the
    vertical lines of the column). image[pix[i], pix[j]] counts recurrences per pixel.
    """
    n = stamps.shape[1]
    for i in range(i0, i1):
        s = i & 1
        p = s ^ 1
        a = offsets[i - i0]
        b = offsets[i - i0 + 1]
        for t in range(a, b):
            stamps[s, rows[t]] = i
        img = image[pix[i]]
        for t in range(a, b):
            j = rows[t]
            img[pix[j]] += 1
            if j > i + theiler:
                if i >= 1 and stamps[p, j - 1] == i - 1:
                    length = lens[p, j - 1] + 1
                else:
                    length = 1
                lens[s, j] = length
                diag_at[length] += 1
            if j == 0 or stamps[s, j - 1] != i:  # a vertical line starts at (i, j)
                v = 1
                while j + v < n and stamps[s, j + v] == i:
                    v += 1
                vert_hist[v] += 1


@njit(parallel=True, cache=True)
def pair_bounds(points, ii, jj, metric):
    """acc(ii[k], jj[k]) for every k: squared Euclidean distance or maximum norm."""
    m = ii.shape[0]
    d = points.shape[1]
    out = np.empty(m)
    for k in prange(m):
        acc = 0.0
        a = ii[k]
        b = jj[k]
        for t in range(d):
            u = points[b, t] - points[a, t]
            if metric == EUCLIDEAN:
                acc += u * u
            else:
                u = abs(u)
                if u > acc:
                    acc = u
        out[k] = acc
    return out

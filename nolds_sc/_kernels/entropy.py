"""numba kernels of the entropies (private; nolds_sc.entropy validates and passes float64 arrays).

template_points     the (n, m) matrix of delay templates x[i], x[i+lag], ..., x[i+(m-1)lag]
dual_range_counts   per point, how many points lie within Chebyshev distance r (itself
                    included), by a dual-tree traversal of a kd-tree (`_kernels.kdtree_build`):
                    a pair of nodes wholly within r adds the size of one to the other without
                    visiting their points
dual_pair_total     the number of unordered pairs within r (symmetric dual tree, totals only)
sweep_counts_2d     per-point counts for 2-D points in O(N log N): sweep + Fenwick tree
sorted_counts_1d    per-point counts for 1-D points: binary searches
ordinal_codes       Lehmer code (0 .. m! - 1) of the ordinal pattern of every template

Exactness. A pair of nodes is taken whole only when the far corners of their bounding boxes are
within r in every coordinate, and skipped only when the near corners are not; rounded
subtraction is monotone in both arguments, so every pair of points inside the boxes passes
(fails) the test a brute-force loop would apply to it. The sweep and the binary searches rely on
the same monotonicity. The counts are therefore exactly those of the naive double loop (the
tests compare them), and so is every entropy computed from them.
"""
from __future__ import annotations

import numpy as np
from numba import njit, prange


@njit(cache=True)
def template_points(x, m, lag, n):
    out = np.empty((n, m))
    for i in range(n):
        for k in range(m):
            out[i, k] = x[i + k * lag]
    return out


@njit(cache=True, inline="always")
def _within(t, r, closed):
    if closed:
        return t <= r
    return t < r


@njit(cache=True)
def ordinal_codes(x, m, lag, n):
    """Lehmer code of the ordinal pattern of x[i], x[i+lag], ..., x[i+(m-1)lag], i < n.

    Ranks break ties by position (the earlier of two equal values ranks lower), as Bandt &
    Pompe (2002) prescribe; the code of the rank vector is sum_k c_k (m-1-k)!, with c_k the
    number of later positions of lower rank.
    """
    codes = np.empty(n, np.int64)
    rank = np.empty(m, np.int64)
    fact = np.ones(m, np.int64)
    for k in range(m - 2, -1, -1):
        fact[k] = fact[k + 1] * (m - 1 - k)
    for i in range(n):
        for k in range(m):
            v = x[i + k * lag]
            rk = 0
            for l in range(m):
                w = x[i + l * lag]
                if w < v or (w == v and l < k):
                    rk += 1
            rank[k] = rk
        code = 0
        for k in range(m):
            ck = 0
            for l in range(k + 1, m):
                if rank[l] < rank[k]:
                    ck += 1
            code += ck * fact[k]
        codes[i] = code
    return codes


@njit(cache=True, inline="always")
def _box_pair(lo, hi, a, b, r, closed):
    """0: no pair of points of nodes a, b within r; 2: every pair within r; 1: undecided."""
    every = True
    for k in range(lo.shape[1]):
        gap1 = lo[b, k] - hi[a, k]
        gap2 = lo[a, k] - hi[b, k]
        if gap1 > 0.0 and not _within(gap1, r, closed):
            return 0
        if gap2 > 0.0 and not _within(gap2, r, closed):
            return 0
        if every:
            if not (_within(hi[b, k] - lo[a, k], r, closed) and _within(hi[a, k] - lo[b, k], r, closed)):
                every = False
    return 2 if every else 1


@njit(parallel=True, cache=True)
def dual_range_counts(perm, start, end, left, right, lo, hi, pp, r, closed, roots):
    """range_counts by a dual-tree traversal: query nodes against reference nodes, a pair of
    nodes wholly within r adding the reference size to the query node (pushed down to its
    points at the end). `roots` are disjoint query subtrees covering every point (prange runs
    over them: each writes only its own nodes and points)."""
    n, d = pp.shape
    n_nodes = start.shape[0]
    acc = np.zeros(n_nodes, np.int64)
    cnt = np.zeros(n, np.int64)
    for c in prange(roots.shape[0]):
        sq = np.empty(512, np.int64)
        sr = np.empty(512, np.int64)
        top = 0
        sq[0] = roots[c]
        sr[0] = 0
        while top >= 0:
            a = sq[top]
            b = sr[top]
            top -= 1
            rel = _box_pair(lo, hi, a, b, r, closed)
            if rel == 0:
                continue
            if rel == 2:
                acc[a] += end[b] - start[b]
                continue
            la = left[a] < 0
            lb = left[b] < 0
            if la and lb:
                for p in range(start[a], end[a]):
                    tot = 0
                    for q in range(start[b], end[b]):
                        ok = True
                        for k in range(d):
                            if not _within(abs(pp[q, k] - pp[p, k]), r, closed):
                                ok = False
                                break
                        if ok:
                            tot += 1
                    cnt[p] += tot
                continue
            if lb or (not la and end[a] - start[a] >= end[b] - start[b]):
                sq[top + 1] = right[a]
                sr[top + 1] = b
                sq[top + 2] = left[a]
                sr[top + 2] = b
            else:
                sq[top + 1] = a
                sr[top + 1] = right[b]
                sq[top + 2] = a
                sr[top + 2] = left[b]
            top += 2
    for node in range(n_nodes):  # children have larger indices than their parent
        if left[node] >= 0:
            acc[left[node]] += acc[node]
            acc[right[node]] += acc[node]
        else:
            for p in range(start[node], end[node]):
                cnt[p] += acc[node]
    counts = np.empty(n, np.int64)
    for p in range(n):
        counts[perm[p]] = cnt[p]
    return counts


@njit(cache=True, inline="always")
def _first_not_below(s, v, r, closed):
    """First k of the sorted array s with s[k] >= v or |s[k] - v| within r."""
    a = 0
    b = s.shape[0]
    while a < b:
        mid = (a + b) >> 1
        if s[mid] < v and not _within(v - s[mid], r, closed):
            a = mid + 1
        else:
            b = mid
    return a


@njit(cache=True, inline="always")
def _first_above(s, v, r, closed):
    """First k of the sorted array s with s[k] > v and |s[k] - v| not within r."""
    a = 0
    b = s.shape[0]
    while a < b:
        mid = (a + b) >> 1
        if s[mid] > v and not _within(s[mid] - v, r, closed):
            b = mid
        else:
            a = mid + 1
    return a


@njit(cache=True)
def sweep_counts_2d(points, order1, sorted2, rank2, r, closed):
    """range_counts for 2-D points in O(N log N): a sweep along coordinate 0 (rows in the order
    `order1`, the window of rows within r kept by two pointers) with a Fenwick tree over the
    ranks `rank2` of coordinate 1 (`sorted2` = its sorted values). Rounded subtraction is
    monotone, so 'within r' selects contiguous runs of the sorted values and the counts equal
    the brute-force ones exactly."""
    n = points.shape[0]
    tree = np.zeros(n + 1, np.int64)
    counts = np.zeros(n, np.int64)
    lo = 0
    hi = 0
    for t in range(n):
        i = order1[t]
        v = points[i, 0]
        while hi < n and (points[order1[hi], 0] <= v or _within(points[order1[hi], 0] - v, r, closed)):
            k = rank2[order1[hi]] + 1
            while k <= n:
                tree[k] += 1
                k += k & (-k)
            hi += 1
        while points[order1[lo], 0] < v and not _within(v - points[order1[lo], 0], r, closed):
            k = rank2[order1[lo]] + 1
            while k <= n:
                tree[k] -= 1
                k += k & (-k)
            lo += 1
        w = points[i, 1]
        a = _first_not_below(sorted2, w, r, closed)
        b = _first_above(sorted2, w, r, closed)
        tot = 0
        k = b
        while k > 0:
            tot += tree[k]
            k -= k & (-k)
        k = a
        while k > 0:
            tot -= tree[k]
            k -= k & (-k)
        counts[i] = tot
    return counts


@njit(cache=True)
def sorted_counts_1d(values, sorted_values, r, closed):
    """range_counts for 1-D points: two binary searches per point."""
    n = values.shape[0]
    counts = np.empty(n, np.int64)
    for i in range(n):
        v = values[i]
        counts[i] = _first_above(sorted_values, v, r, closed) - _first_not_below(sorted_values, v, r, closed)
    return counts


@njit(parallel=True, cache=True)
def dual_pair_total(start, end, left, right, lo, hi, pp, r, closed, pa, pb):
    """Number of unordered pairs of distinct rows within r, by a symmetric dual-tree traversal
    started from the node pairs (pa[c], pb[c]) (pa == pb: the pairs inside one node). Every
    unordered pair of rows must lie in exactly one start pair; prange runs over them and the
    integer totals are summed, so the result is the same for any number of threads."""
    d = pp.shape[1]
    totals = np.zeros(pa.shape[0], np.int64)
    for c in prange(pa.shape[0]):
        sa = np.empty(1024, np.int64)
        sb = np.empty(1024, np.int64)
        top = 0
        sa[0] = pa[c]
        sb[0] = pb[c]
        tot = 0
        while top >= 0:
            a = sa[top]
            b = sb[top]
            top -= 1
            if a == b:
                if left[a] < 0:
                    for p in range(start[a], end[a]):
                        for q in range(p + 1, end[a]):
                            ok = True
                            for k in range(d):
                                if not _within(abs(pp[q, k] - pp[p, k]), r, closed):
                                    ok = False
                                    break
                            if ok:
                                tot += 1
                else:
                    la = left[a]
                    ra = right[a]
                    sa[top + 1] = la
                    sb[top + 1] = ra
                    sa[top + 2] = ra
                    sb[top + 2] = ra
                    sa[top + 3] = la
                    sb[top + 3] = la
                    top += 3
                continue
            rel = _box_pair(lo, hi, a, b, r, closed)
            if rel == 0:
                continue
            if rel == 2:
                tot += (end[a] - start[a]) * (end[b] - start[b])
                continue
            la = left[a] < 0
            lb = left[b] < 0
            if la and lb:
                for p in range(start[a], end[a]):
                    for q in range(start[b], end[b]):
                        ok = True
                        for k in range(d):
                            if not _within(abs(pp[q, k] - pp[p, k]), r, closed):
                                ok = False
                                break
                        if ok:
                            tot += 1
                continue
            if lb or (not la and end[a] - start[a] >= end[b] - start[b]):
                sa[top + 1] = right[a]
                sb[top + 1] = b
                sa[top + 2] = left[a]
                sb[top + 2] = b
            else:
                sa[top + 1] = a
                sb[top + 1] = right[b]
                sa[top + 2] = a
                sb[top + 2] = left[b]
            top += 2
        totals[c] = tot
    return totals

"""kd-tree kernels: build, exact nearest neighbour and k nearest neighbours with a Theiler window.

kdtree_build            balanced kd-tree (median splits, bounding boxes per node)
kdtree_nearest_theiler  exact nearest neighbour of every point, excluding |i - j| <= theiler
kdtree_knn_theiler      the k nearest neighbours within a radius, same exclusion
knn_query               one point's k nearest neighbours (Wolf's replacement search)

Metric codes: EUCLIDEAN = 0 (squared distances internally), CHEBYSHEV = 1 (maximum norm).
Ties are broken towards the smaller index, so results equal a brute-force argmin exactly.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


EUCLIDEAN = 0


CHEBYSHEV = 1


@njit(cache=True)
def _select_rows(work, perm, dim, left, right, k):
    """Reorder rows left..right (inclusive) of `work` (and perm with them) so that row k holds
    the k-th smallest work[:, dim] (quickselect, median-of-three pivot)."""
    d = work.shape[1]
    while right > left:
        mid = (left + right) >> 1
        a = work[left, dim]
        b = work[mid, dim]
        c = work[right, dim]
        if a < b:
            if b < c:
                pivot = b
            elif a < c:
                pivot = c
            else:
                pivot = a
        else:
            if a < c:
                pivot = a
            elif b < c:
                pivot = c
            else:
                pivot = b
        i = left
        j = right
        while i <= j:
            while work[i, dim] < pivot:
                i += 1
            while work[j, dim] > pivot:
                j -= 1
            if i <= j:
                t = perm[i]
                perm[i] = perm[j]
                perm[j] = t
                for c2 in range(d):
                    v = work[i, c2]
                    work[i, c2] = work[j, c2]
                    work[j, c2] = v
                i += 1
                j -= 1
        if k <= j:
            right = j
        elif k >= i:
            left = i
        else:
            return


@njit(cache=True)
def _build_from(work, perm, leaf_size, root, first_free, start, end, left, right, lo, hi,
                defer_size, deferred):
    """Split node `root` (rows start[root]..end[root] of work/perm) down to leaves, numbering
    new nodes from `first_free`; a node of at most `defer_size` rows is left unsplit and its id
    appended to `deferred` (deferred[0] counts them). Returns the next free node id."""
    d = work.shape[1]
    stack = np.empty(256, np.int64)
    n_nodes = first_free
    top = 0
    stack[0] = root
    while top >= 0:
        node = stack[top]
        top -= 1
        s = start[node]
        e = end[node]
        if e - s <= defer_size and node != root:
            deferred[0] += 1
            deferred[deferred[0]] = node
            continue
        for k in range(d):
            lo[node, k] = np.inf
            hi[node, k] = -np.inf
        for p in range(s, e):
            for k in range(d):
                v = work[p, k]
                if v < lo[node, k]:
                    lo[node, k] = v
                if v > hi[node, k]:
                    hi[node, k] = v
        if e - s <= leaf_size:
            continue
        split = 0
        width = -1.0
        for k in range(d):
            w = hi[node, k] - lo[node, k]
            if w > width:
                width = w
                split = k
        if width <= 0.0:
            continue  # all points identical: keep as one (large) leaf
        mid = (s + e) >> 1
        _select_rows(work, perm, split, s, e - 1, mid)
        lc = n_nodes
        rc = n_nodes + 1
        n_nodes += 2
        start[lc] = s
        end[lc] = mid
        start[rc] = mid
        end[rc] = e
        left[node] = lc
        right[node] = rc
        stack[top + 1] = rc
        stack[top + 2] = lc
        top += 2
    return n_nodes


@njit(cache=True)
def _max_nodes(n, leaf_size):
    """An upper bound on the nodes of a tree over n rows (every leaf holds >= (leaf+1)//2)."""
    return 2 * (n // max(1, (leaf_size + 1) // 2)) + 3


@njit(cache=True)
def _node_arrays(count, d):
    """start, end, left, right (-1: none), lo, hi for `count` nodes of a d-dimensional tree."""
    return (np.empty(count, np.int64), np.empty(count, np.int64), np.full(count, -1, np.int64),
            np.full(count, -1, np.int64), np.empty((count, d)), np.empty((count, d)))


@njit(parallel=True, cache=True)
def kdtree_build(points, leaf_size):
    """Build a kd-tree over the rows of `points` (n, d).

    Returns (perm, start, end, left, right, lo, hi, pp): the permutation of the rows, per node
    the slice [start, end) of perm it owns, its children (-1 for a leaf), its bounding box, and
    pp = points[perm] (rows in tree order, for cache-friendly leaf scans).

    Each node splits at the median of its widest coordinate. The rows are reordered in a
    working copy (sequential scans); the top of the tree is split serially and the subtrees
    below about n/16 rows are built in parallel, then the nodes are renumbered in the order of
    a serial depth-first build (children after their parent, the left child's subtree first),
    so the result is the same for any number of threads.
    """
    n, d = points.shape
    perm = np.arange(n)
    work = points.copy()
    # the top of the tree, serially; subtrees of <= n/16 rows deferred. Each deferred subtree
    # has more than defer_size / 2 rows (its parent had more than defer_size), so there are
    # fewer than 2 n / defer_size + 1 of them, and the slots below hold the top nodes plus every
    # subtree's own bound (_max_nodes of its rows)
    defer_size = max(n // 16, 4 * leaf_size)
    max_deferred = 2 * n // defer_size + 2
    max_nodes = _max_nodes(n, leaf_size) + 5 * max_deferred
    start, end, left, right, lo, hi = _node_arrays(max_nodes, d)
    start[0] = 0
    end[0] = n
    deferred = np.zeros(max_nodes + 1, np.int64)
    n_top = _build_from(work, perm, leaf_size, 0, 1, start, end, left, right, lo, hi,
                        defer_size, deferred)
    n_def = deferred[0]
    roots = deferred[1:n_def + 1].copy()
    # each deferred subtree numbers its nodes in a private range of slots
    base = np.empty(n_def + 1, np.int64)
    base[0] = n_top
    for t in range(n_def):
        base[t + 1] = base[t] + _max_nodes(end[roots[t]] - start[roots[t]], leaf_size)
    if base[n_def] > max_nodes:
        raise RuntimeError("kdtree_build: node bound exceeded")  # cannot happen (see above)
    used = np.empty(n_def, np.int64)
    for t in prange(n_def):
        no_defer = np.zeros(1, np.int64)
        used[t] = _build_from(work, perm, leaf_size, roots[t], base[t], start, end, left,
                              right, lo, hi, -1, no_defer)
    # renumber in the order a serial depth-first build allocates: children pairs in the
    # order their parents are visited (the left subtree first)
    n_nodes = 1
    for t in range(n_def):
        n_nodes += used[t] - base[t]
    n_nodes += n_top - 1
    new_start, new_end, new_left, new_right, new_lo, new_hi = _node_arrays(n_nodes, d)
    old_of = np.empty(256, np.int64)
    new_of = np.empty(256, np.int64)
    top = 0
    old_of[0] = 0
    new_of[0] = 0
    count = 1
    while top >= 0:
        old = old_of[top]
        nid = new_of[top]
        top -= 1
        new_start[nid] = start[old]
        new_end[nid] = end[old]
        for k in range(d):
            new_lo[nid, k] = lo[old, k]
            new_hi[nid, k] = hi[old, k]
        if left[old] >= 0:
            new_left[nid] = count
            new_right[nid] = count + 1
            old_of[top + 1] = right[old]
            new_of[top + 1] = count + 1
            old_of[top + 2] = left[old]
            new_of[top + 2] = count
            top += 2
            count += 2
    return perm, new_start, new_end, new_left, new_right, new_lo, new_hi, work


@njit(cache=True)
def _box_distance(q, lo, hi, node, metric):
    acc = 0.0
    for k in range(q.shape[0]):
        v = q[k]
        t = 0.0
        if v < lo[node, k]:
            t = lo[node, k] - v
        elif v > hi[node, k]:
            t = v - hi[node, k]
        if metric == EUCLIDEAN:
            acc += t * t
        elif t > acc:
            acc = t
    return acc


@njit(cache=True, inline="always")
def _metric_add(acc, t, metric):
    """Fold the coordinate difference t into acc: acc + t^2 (Euclidean, squared distance) or
    max(acc, |t|) (Chebyshev)."""
    if metric == EUCLIDEAN:
        return acc + t * t
    t = abs(t)
    return t if t > acc else acc


@njit(cache=True)
def _point_distance(q, pts, row, bound, metric):
    """Distance (squared for Euclidean) from q to pts[row]; stops early once above `bound`."""
    acc = 0.0
    for k in range(q.shape[0]):
        t = pts[row, k] - q[k]
        acc = _metric_add(acc, t, metric)
        if acc > bound:
            return acc
    return acc


@njit(cache=True, inline="always")
def _push_children(q, lo, hi, left, right, node, stack, bounds, top, metric):
    """Push both children of `node` with their box distances, the nearer one on top."""
    lc = left[node]
    rc = right[node]
    bl = _box_distance(q, lo, hi, lc, metric)
    br = _box_distance(q, lo, hi, rc, metric)
    if bl <= br:
        stack[top + 1] = rc
        bounds[top + 1] = br
        stack[top + 2] = lc
        bounds[top + 2] = bl
    else:
        stack[top + 1] = lc
        bounds[top + 1] = bl
        stack[top + 2] = rc
        bounds[top + 2] = br
    return top + 2


@njit(parallel=True, cache=True)
def kdtree_nearest_theiler(points, perm, start, end, left, right, lo, hi, pp, theiler, metric,
                           n_chunks):
    """Exact nearest neighbour j != i of every row i of `points` with |i - j| > theiler.

    Returns (nn, dist): index of the neighbour (-1 if none exists) and its distance (the true
    distance, not squared). Ties go to the smallest j.
    """
    n, d = points.shape
    nn = np.full(n, -1, np.int64)
    dist = np.full(n, np.inf)
    chunk = (n + n_chunks - 1) // n_chunks
    for c in prange(n_chunks):
        stack = np.empty(256, np.int64)
        bounds = np.empty(256)
        q = np.empty(d)
        i0 = c * chunk
        i1 = min(n, i0 + chunk)
        for i in range(i0, i1):
            for k in range(d):
                q[k] = points[i, k]
            best = np.inf
            bestj = -1
            # warm start: the successor of the previous point's neighbour is usually close
            if i > i0 and nn[i - 1] >= 0:
                j0 = nn[i - 1] + 1
                if j0 < n and abs(j0 - i) > theiler:
                    best = _point_distance(q, points, j0, np.inf, metric)
                    bestj = j0
            top = 0
            stack[0] = 0
            bounds[0] = 0.0
            while top >= 0:
                node = stack[top]
                bnd = bounds[top]
                top -= 1
                if bnd > best:
                    continue
                if left[node] < 0:
                    for p in range(start[node], end[node]):
                        j = perm[p]
                        if abs(j - i) <= theiler:
                            continue
                        dd = _point_distance(q, pp, p, best, metric)
                        if dd < best or (dd == best and j < bestj):
                            best = dd
                            bestj = j
                else:
                    top = _push_children(q, lo, hi, left, right, node, stack, bounds, top, metric)
            nn[i] = bestj
            if bestj >= 0:
                dist[i] = math.sqrt(best) if metric == EUCLIDEAN else best
    return nn, dist


@njit(cache=True)
def _heap_push(hd, hi, size, d, j):
    """Insert (d, j) into a max-heap of the `size` smallest (ties: larger j is 'larger')."""
    pos = size
    hd[pos] = d
    hi[pos] = j
    while pos > 0:
        parent = (pos - 1) >> 1
        if hd[parent] < hd[pos] or (hd[parent] == hd[pos] and hi[parent] < hi[pos]):
            hd[parent], hd[pos] = hd[pos], hd[parent]
            hi[parent], hi[pos] = hi[pos], hi[parent]
            pos = parent
        else:
            break


@njit(cache=True)
def _heap_replace_top(hd, hi, size, d, j):
    hd[0] = d
    hi[0] = j
    pos = 0
    while True:
        l = 2 * pos + 1
        r = l + 1
        big = pos
        if l < size and (hd[l] > hd[big] or (hd[l] == hd[big] and hi[l] > hi[big])):
            big = l
        if r < size and (hd[r] > hd[big] or (hd[r] == hd[big] and hi[r] > hi[big])):
            big = r
        if big == pos:
            break
        hd[big], hd[pos] = hd[pos], hd[big]
        hi[big], hi[pos] = hi[pos], hi[big]
        pos = big


@njit(cache=True)
def knn_query(points, i, perm, start, end, left, right, lo, hi, pp, theiler, metric, k, bound0,
              stack, bounds, hd, hj, out_idx, out_dist):
    """k nearest neighbours of points[i] with (squared for Euclidean) distance <= bound0 and
    |i - j| > theiler, sorted by distance then index, into out_idx / out_dist (true distances;
    -1 / inf where fewer exist). `stack`, `bounds`, `hd`, `hj` are work arrays. Returns the count.
    """
    d = points.shape[1]
    size = 0
    top = 0
    stack[0] = 0
    bounds[0] = 0.0
    while top >= 0:
        node = stack[top]
        bnd = bounds[top]
        top -= 1
        worst = hd[0] if size == k else bound0
        if bnd > worst:
            continue
        if left[node] < 0:
            for p in range(start[node], end[node]):
                j = perm[p]
                if abs(j - i) <= theiler:
                    continue
                worst = hd[0] if size == k else bound0
                acc = 0.0
                for t in range(d):
                    u = pp[p, t] - points[i, t]
                    if metric == EUCLIDEAN:
                        acc += u * u
                    else:
                        u = abs(u)
                        if u > acc:
                            acc = u
                    if acc > worst:
                        break
                if acc > bound0:
                    continue
                if size < k:
                    _heap_push(hd, hj, size, acc, j)
                    size += 1
                elif acc < hd[0] or (acc == hd[0] and j < hj[0]):
                    _heap_replace_top(hd, hj, size, acc, j)
        else:
            top = _push_children(points[i], lo, hi, left, right, node, stack, bounds, top, metric)
    for s in range(k):
        out_idx[s] = -1
        out_dist[s] = np.inf
    count = size
    m = size
    while m > 0:
        m -= 1
        out_dist[m] = math.sqrt(hd[0]) if metric == EUCLIDEAN else hd[0]
        out_idx[m] = hj[0]
        if m > 0:
            _heap_replace_top(hd, hj, m, hd[m], hj[m])
    return count


@njit(parallel=True, cache=True)
def kdtree_knn_theiler(points, queries, perm, start, end, left, right, lo, hi, pp, theiler,
                       metric, k, radius, n_chunks):
    """The k nearest neighbours within `radius` of the points `queries` (row indices of
    `points`, which the tree was built on), |i - j| > theiler excluded.

    Returns (idx, dist), each (len(queries), k), sorted by distance then index; missing entries
    are -1 and inf. `radius` is a true distance (not squared); inf means no bound. Ties go to the
    smaller j.
    """
    nq = queries.shape[0]
    idx = np.full((nq, k), -1, np.int64)
    dist = np.full((nq, k), np.inf)
    bound0 = radius * radius if metric == EUCLIDEAN else radius
    chunk = (nq + n_chunks - 1) // n_chunks
    for c in prange(n_chunks):
        stack = np.empty(256, np.int64)
        bounds = np.empty(256)
        hd = np.empty(k)
        hj = np.empty(k, np.int64)
        oi = np.empty(k, np.int64)
        od = np.empty(k)
        for qi in range(c * chunk, min(nq, (c + 1) * chunk)):
            knn_query(points, queries[qi], perm, start, end, left, right, lo, hi, pp, theiler,
                      metric, k, bound0, stack, bounds, hd, hj, oi, od)
            for s in range(k):
                idx[qi, s] = oi[s]
                dist[qi, s] = od[s]
    return idx, dist

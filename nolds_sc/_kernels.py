"""numba kernels (private; callers validate and pass float64 C-contiguous arrays).

kdtree_build            balanced kd-tree (median splits, bounding boxes per node)
kdtree_nearest_theiler  exact nearest neighbour of every point, excluding |i - j| <= theiler
kdtree_knn_theiler      the k nearest neighbours within a radius, same exclusion
closest_approach        sub-sample time at which a neighbour's trajectory passes closest (Rosenstein)
divergence_blocks       per-block sums of ln d(k) along neighbour pairs (Rosenstein, mean)
divergence_histograms   per-block histograms of ln d(k) (Rosenstein, median)
histogram_medians       interpolated medians of histogram rows
window_scan             straight-line diagnostics of every window of a curve (fit.py)
mutual_information_lags average mutual information against the lag (delay.py)
kantz_blocks            per-block sums of ln(mean distance in an epsilon-neighbourhood) (Kantz)

Metric codes: 0 = Euclidean (squared distances internally), 1 = Chebyshev (maximum norm).
Ties are broken towards the smaller index, so results equal a brute-force argmin exactly.
Parallel loops run over independent chunks of reference points and write disjoint outputs,
so results are identical for any number of threads.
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


@njit(cache=True, inline="always")
def _pair_acc(points, a, b, metric):
    """Squared Euclidean or Chebyshev distance between rows a and b of points."""
    acc = 0.0
    for c in range(points.shape[1]):
        t = points[a, c] - points[b, c]
        acc = _metric_add(acc, t, metric)
    return acc


@njit(cache=True)
def _cubic_weights(u):
    """Weights of rows j0-1, j0, j0+1, j0+2 in the cubic Lagrange interpolant at j0 + u."""
    return (-u * (u - 1.0) * (u - 2.0) / 6.0, 0.5 * (u + 1.0) * (u - 1.0) * (u - 2.0),
            -0.5 * (u + 1.0) * u * (u - 2.0), (u + 1.0) * u * (u - 1.0) / 6.0)


@njit(cache=True, inline="always")
def _pair_acc_at(points, a, j0, u, metric):
    """_pair_acc between row a and the trajectory interpolated at j0 + u (0 <= u < 1).

    u == 0 reads row j0 alone (bit for bit _pair_acc); otherwise rows j0-1..j0+2 are used.
    """
    if u == 0.0:
        return _pair_acc(points, a, j0, metric)
    w0, w1, w2, w3 = _cubic_weights(u)
    acc = 0.0
    for c in range(points.shape[1]):
        t = points[a, c] - (w0 * points[j0 - 1, c] + w1 * points[j0, c]
                            + w2 * points[j0 + 1, c] + w3 * points[j0 + 2, c])
        acc = _metric_add(acc, t, metric)
    return acc


@njit(cache=True)
def _acc_at_shift(points, i, j, s, metric):
    f = math.floor(s)
    return _pair_acc_at(points, i, j + int(f), s - f, metric)


@njit(cache=True)
def _interpolate_series(xs, start, u, ybuf):
    """ybuf[t] = the scalar series xs interpolated at start + t + u, t < len(ybuf): the same
    products summed in the same order as _pair_acc_at, hence the same values."""
    w0, w1, w2, w3 = _cubic_weights(u)
    n = ybuf.shape[0]
    x0 = xs[start - 1 : start - 1 + n]  # slices indexed from 0: the loop vectorises
    x1 = xs[start : start + n]
    x2 = xs[start + 1 : start + 1 + n]
    x3 = xs[start + 2 : start + 2 + n]
    for t in range(n):
        ybuf[t] = w0 * x0[t] + w1 * x1[t] + w2 * x2[t] + w3 * x3[t]


@njit(cache=True)
def _distance_polynomial(points, i, r):
    """Coefficients (d0..d6) of the squared Euclidean distance from row i to the cubic
    Lagrange interpolant of rows r-1..r+2 at r + u, as a polynomial in u (exact in u; the
    same curve as _pair_acc_at evaluates, up to rounding)."""
    d0 = d1 = d2 = d3 = d4 = d5 = d6 = 0.0
    for c in range(points.shape[1]):
        y0 = points[r - 1, c]
        y1 = points[r, c]
        y2 = points[r + 1, c]
        y3 = points[r + 2, c]
        # e(u) = e0 + e1 u + e2 u^2 + e3 u^3: interpolant minus the reference coordinate
        e0 = y1 - points[i, c]
        e1 = y2 - (y0 * (1.0 / 3.0) + 0.5 * y1 + y3 * (1.0 / 6.0))
        e2 = 0.5 * (y0 + y2) - y1
        e3 = 0.5 * (y1 - y2) + (y3 - y0) * (1.0 / 6.0)
        d0 += e0 * e0
        d1 += 2.0 * e0 * e1
        d2 += e1 * e1 + 2.0 * e0 * e2
        d3 += 2.0 * (e0 * e3 + e1 * e2)
        d4 += e2 * e2 + 2.0 * e1 * e3
        d5 += 2.0 * e2 * e3
        d6 += e3 * e3
    return d0, d1, d2, d3, d4, d5, d6


@njit(cache=True, inline="always")
def _poly6(d, u):
    return d[0] + u * (d[1] + u * (d[2] + u * (d[3] + u * (d[4] + u * (d[5] + u * d[6])))))


@njit(cache=True, inline="always")
def _shifted_distance(points, i, j, s, metric, left, right):
    """Distance (squared for Euclidean) from row i to the neighbour's trajectory at j + s,
    -1 <= s <= 1: from the polynomials `left` (s < 0) and `right` (s >= 0) for the Euclidean
    metric, by interpolating the rows otherwise."""
    if metric == EUCLIDEAN:
        return _poly6(left, s + 1.0) if s < 0.0 else _poly6(right, s)
    return _acc_at_shift(points, i, j, s, metric)


@njit(parallel=True, cache=True)
def closest_approach(points, nn, theiler, max_steps, metric):
    """Sub-sample time of closest approach of each neighbour's trajectory.

    For reference i and its neighbour j = nn[i], the neighbour's trajectory between the
    samples is the cubic Lagrange interpolant of the rows around it; s in [-1, 1] with
    |j + s - i| >= theiler + 1 (the shifted neighbour stays outside the Theiler window)
    minimises the distance from row i to that curve at time j + s (a grid of 41 values, then
    golden-section refinement around the best one). For the Euclidean metric the squared
    distance on each side of j is a polynomial of degree 6 in s (_distance_polynomial), which
    the search evaluates; the result is the best of s = 0, the best grid point and the refined
    point by the distance computed directly from the interpolated rows. Returns (base, frac,
    dist) with j + s = base + frac, 0 <= frac < 1, and the distance at s. Pairs within 3 rows
    of either end of the rows that can be followed for max_steps steps keep s = 0 (base = j,
    frac = 0), as do missing neighbours (j = -1).
    """
    n_ref = nn.shape[0]
    m = points.shape[0]
    base = nn.copy()
    frac = np.zeros(n_ref)
    dist = np.full(n_ref, np.inf)
    g = 0.5 * (math.sqrt(5.0) - 1.0)
    none = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    for i in prange(n_ref):
        j = nn[i]
        if j < 0:
            continue
        best = _pair_acc(points, i, j, metric)
        sb = 0.0
        lo = -1.0
        hi = 1.0
        if j > i:
            lo = max(lo, float(i + theiler + 1 - j))
        else:
            hi = min(hi, float(i - theiler - 1 - j))
        if j >= 2 and j + 3 + max_steps <= m - 1:
            left = right = none
            if metric == EUCLIDEAN:
                left = _distance_polynomial(points, i, j - 1)
                right = _distance_polynomial(points, i, j)
            fb = np.inf
            sg = 0.0
            for q in range(-20, 21):
                s = q / 20.0
                if s < lo or s > hi:
                    continue
                f = _shifted_distance(points, i, j, s, metric, left, right)
                if f < fb:
                    fb = f
                    sg = s
            a = max(sg - 0.05, lo)
            b = min(sg + 0.05, hi)
            c = b - g * (b - a)
            d = a + g * (b - a)
            fc = _shifted_distance(points, i, j, c, metric, left, right)
            fd = _shifted_distance(points, i, j, d, metric, left, right)
            for _ in range(30):  # last bracket 0.1 * 0.618**30: 5e-8 of a sample
                if fc < fd:
                    b = d
                    d = c
                    fd = fc
                    c = b - g * (b - a)
                    fc = _shifted_distance(points, i, j, c, metric, left, right)
                else:
                    a = c
                    c = d
                    fc = fd
                    d = a + g * (b - a)
                    fd = _shifted_distance(points, i, j, d, metric, left, right)
            # the choice among s = 0, the best grid point and the refined point rests on
            # distances computed directly from the interpolated rows
            for s in (sg, 0.5 * (a + b)):
                acc = _acc_at_shift(points, i, j, s, metric)
                if acc < best:
                    best = acc
                    sb = s
        f = math.floor(sb)
        base[i] = j + int(f)
        frac[i] = sb - f
        dist[i] = math.sqrt(best) if metric == EUCLIDEAN else best
    return base, frac, dist


@njit(cache=True)
def _pair_distances(points, i, j, u, n_steps, metric, xs, tau, row0, ybuf, acc):
    """acc[k] = squared Euclidean (or Chebyshev) distance at step k = 0..n_steps-1 between the
    reference row i + k and the neighbour's trajectory at time j + u + k (interpolated as in
    closest_approach when u != 0).

    For a scalar series (points[r, c] = xs[row0 + r + c * tau]) the neighbour's series is
    interpolated once into ybuf and both vectors are read from the series, coordinate by
    coordinate over all steps (contiguous loops the compiler vectorises); for several channels
    (empty xs) the rows are interpolated at every step. Every acc[k] is the same number either
    way: the coordinates are added in the same order.
    """
    dim = points.shape[1]
    if xs.size:
        ref = row0 + i
        if u != 0.0:
            _interpolate_series(xs, row0 + j, u, ybuf)
            nb = ybuf
            off = 0
        else:
            nb = xs
            off = row0 + j
        out = acc[:n_steps]
        out[:] = 0.0
        for c in range(dim):
            # slices, so that the loops index from 0 (no negative-index wraparound: they vectorise)
            xr = xs[ref + c * tau : ref + c * tau + n_steps]
            xn = nb[off + c * tau : off + c * tau + n_steps]
            if metric == EUCLIDEAN:
                for k in range(n_steps):
                    t = xr[k] - xn[k]
                    out[k] = out[k] + t * t
            else:
                for k in range(n_steps):
                    t = abs(xr[k] - xn[k])
                    out[k] = t if t > out[k] else out[k]
    else:
        for k in range(n_steps):
            acc[k] = _pair_acc_at(points, i + k, j + k, u, metric)


@njit(cache=True, inline="always")
def _pair_buffers(points, n_steps, xs, tau):
    """(ybuf, acc): the work arrays of _pair_distances for n_steps steps."""
    return (np.empty(n_steps + (points.shape[1] - 1) * tau if xs.size else 0),
            np.empty(n_steps))


#: distances (squared for the Euclidean metric) whose product with 7 others cannot over- or
#: underflow; the rare others get a logarithm of their own
_PRODUCT_SAFE_LO = 1e-37
_PRODUCT_SAFE_HI = 1e37
#: pairs whose distances at one step are multiplied before taking one logarithm
LOG_GROUP = 8


@njit(cache=True, inline="always")
def _product_safe(a):
    return a > _PRODUCT_SAFE_LO and a < _PRODUCT_SAFE_HI


@njit(cache=True, inline="always")
def _add_group_logs(sums, b, prod, half):
    """sums[b, k] += half ln prod[k], then prod = 1 for the next group."""
    for k in range(prod.shape[0]):
        sums[b, k] += half * math.log(prod[k])
        prod[k] = 1.0


@njit(parallel=True, cache=True)
def divergence_blocks(points, base, frac, n_ref, max_steps, metric, block_edges, xs, tau, row0):
    """Per-block sums of ln d(k) for reference points 0..n_ref-1 and their neighbours.

    The neighbour of i is the trajectory at time base[i] + frac[i] (frac = 0: the sample
    base[i]; otherwise interpolated as in closest_approach); base[i] = -1: none. Block b holds
    references block_edges[b] <= i < block_edges[b+1]. Pairs with d(k) = 0 are skipped at that
    k and not counted. Returns (sums, counts), each (n_blocks, max_steps + 1).

    xs, tau, row0: the scalar series of the delay vectors, or empty (see _pair_distances).
    The logarithm, the costliest part, is taken of the product of the distances of LOG_GROUP
    pairs at each step (ln of a product = sum of the ln; distances outside
    [_PRODUCT_SAFE_LO, _PRODUCT_SAFE_HI] are taken one at a time).
    """
    n_blocks = block_edges.shape[0] - 1
    n_k = max_steps + 1
    sums = np.zeros((n_blocks, n_k))
    counts = np.zeros((n_blocks, n_k), np.int64)
    half = 0.5 if metric == EUCLIDEAN else 1.0  # ln d = 0.5 ln(d^2) for the Euclidean metric
    for b in prange(n_blocks):
        ybuf, acc = _pair_buffers(points, n_k, xs, tau)
        prod = np.ones(n_k)
        in_group = 0
        for i in range(block_edges[b], block_edges[b + 1]):
            j = base[i]
            if j < 0:
                continue
            _pair_distances(points, i, j, frac[i], n_k, metric, xs, tau, row0, ybuf, acc)
            unsafe = 0
            for k in range(n_k):
                a = acc[k]
                ok = _product_safe(a)
                prod[k] *= a if ok else 1.0
                counts[b, k] += 1 if a > 0.0 else 0
                unsafe += 0 if ok else 1
            if unsafe:
                for k in range(n_k):
                    a = acc[k]
                    if a > 0.0 and not _product_safe(a):
                        sums[b, k] += half * math.log(a)
            in_group += 1
            if in_group == LOG_GROUP:
                _add_group_logs(sums, b, prod, half)
                in_group = 0
        if in_group:
            _add_group_logs(sums, b, prod, half)
    return sums, counts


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


@njit(parallel=True, cache=True)
def divergence_histograms(points, base, frac, n_ref, max_steps, metric, block_edges, lo, width,
                          n_bins, xs, tau, row0):
    """Per-block histograms of ln d(k) (for the median curve); pairs and xs, tau, row0 as in
    divergence_blocks.

    Bin q holds lo + q*width <= ln d < lo + (q+1)*width; values outside go to the edge bins;
    d = 0 is skipped. Returns hist of shape (n_blocks, n_bins, max_steps + 1), int32: k is the
    fastest index because ln d changes slowly along a pair, so consecutive writes are adjacent.
    For the same reason the bin is found by walking from the previous step's bin over the bin
    edges (as squared distances for the Euclidean metric), not by a logarithm per step.
    """
    n_blocks = block_edges.shape[0] - 1
    hist = np.zeros((n_blocks, n_bins, max_steps + 1), np.int32)
    p = 2.0 if metric == EUCLIDEAN else 1.0
    edge = np.empty(n_bins + 1)  # edge[q] = exp(p * (lo + q * width)), on the scale of acc
    for q in range(n_bins + 1):
        edge[q] = math.exp(p * (lo + q * width))
    n_k = max_steps + 1
    for b in prange(n_blocks):
        ybuf, accs = _pair_buffers(points, n_k, xs, tau)
        for i in range(block_edges[b], block_edges[b + 1]):
            j = base[i]
            if j < 0:
                continue
            _pair_distances(points, i, j, frac[i], n_k, metric, xs, tau, row0, ybuf, accs)
            q = -1
            for k in range(n_k):
                acc = accs[k]
                if acc > 0.0:
                    if q < 0:
                        q = int(math.floor((math.log(acc) / p - lo) / width))
                        q = min(max(q, 0), n_bins - 1)
                    while q > 0 and acc < edge[q]:
                        q -= 1
                    while q < n_bins - 1 and acc >= edge[q + 1]:
                        q += 1
                    hist[b, q, k] += 1
    return hist


@njit(cache=True)
def histogram_medians(hist, lo, width):
    """Median of each row of hist (n_rows, n_bins), linearly interpolated inside its bin.

    NaN for empty rows.
    """
    n_rows, n_bins = hist.shape
    out = np.empty(n_rows)
    for r in range(n_rows):
        total = 0.0
        for q in range(n_bins):
            total += hist[r, q]
        if total == 0:
            out[r] = np.nan
            continue
        half = 0.5 * total
        cum = 0.0
        for q in range(n_bins):
            c = hist[r, q]
            if cum + c >= half and c > 0:
                out[r] = lo + width * (q + (half - cum) / c)
                break
            cum += c
    return out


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


@njit(cache=True)
def local_jacobians(points, refs, idx, evolve, ridge):
    """Least-squares Jacobians J_q with (X[j+e] - X[i+e]) ~ J_q (X[j] - X[i]) over the neighbours
    j = idx[q, :] (>= 0) of i = refs[q], e = evolve. Differences are centred on the neighbourhood
    means (an affine fit). A ridge of `ridge` times the trace/m of the normal matrix keeps
    degenerate neighbourhoods solvable. Returns (J, n_used): J of shape (n_refs, m, m).
    """
    nq = refs.shape[0]
    m = points.shape[1]
    k = idx.shape[1]
    J = np.zeros((nq, m, m))
    used = np.zeros(nq, np.int64)
    resid = np.full(nq, np.nan)
    dx = np.empty((k, m))
    dy = np.empty((k, m))
    for q in range(nq):
        i = refs[q]
        n = 0
        for s in range(k):
            j = idx[q, s]
            if j < 0:
                continue
            for c in range(m):
                dx[n, c] = points[j, c] - points[i, c]
                dy[n, c] = points[j + evolve, c] - points[i + evolve, c]
            n += 1
        used[q] = n
        if n < m + 1:
            continue
        mx = np.zeros(m)
        my = np.zeros(m)
        for r in range(n):
            for c in range(m):
                mx[c] += dx[r, c]
                my[c] += dy[r, c]
        mx /= n
        my /= n
        A = np.zeros((m, m))
        B = np.zeros((m, m))
        for r in range(n):
            for a in range(m):
                xa = dx[r, a] - mx[a]
                for b in range(m):
                    A[a, b] += xa * (dx[r, b] - mx[b])
                    B[a, b] += xa * (dy[r, b] - my[b])
        tr = 0.0
        for a in range(m):
            tr += A[a, a]
        for a in range(m):
            A[a, a] += ridge * tr / m
        Jt = np.linalg.solve(A, B)  # A Jt = B, J = Jt^T
        for a in range(m):
            for b in range(m):
                J[q, a, b] = Jt[b, a]
        # relative residual of the fit: |dY - J dX| / |dY| over the centred neighbourhood
        num = 0.0
        den = 0.0
        for r in range(n):
            for a in range(m):
                pred = 0.0
                for b in range(m):
                    pred += J[q, a, b] * (dx[r, b] - mx[b])
                e = (dy[r, a] - my[a]) - pred
                num += e * e
                den += (dy[r, a] - my[a]) ** 2
        if den > 0:
            resid[q] = math.sqrt(num / den)
    return J, used, resid


@njit(cache=True)
def qr_chain(J):
    """Accumulate ln|R_ii| of the QR decomposition along the product J[n-1] ... J[1] J[0].

    Returns logs of shape (n, m): per step the log stretching of each Gram-Schmidt direction.
    """
    n, m, _ = J.shape
    Q = np.eye(m)
    logs = np.zeros((n, m))
    for t in range(n):
        Z = J[t] @ Q
        Qn, R = np.linalg.qr(Z)
        for a in range(m):
            r = R[a, a]
            if r < 0:
                for b in range(m):
                    Qn[b, a] = -Qn[b, a]
                r = -r
            logs[t, a] = math.log(r) if r > 0 else -np.inf
        Q = np.ascontiguousarray(Qn)
    return logs

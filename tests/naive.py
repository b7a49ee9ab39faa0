"""Brute-force numpy twins of the numba kernels (slow, obviously correct; tests only)."""
import numpy as np


def nearest_neighbors(points, theiler, metric="euclidean"):
    """argmin over j with |i - j| > theiler; ties to the smallest j (np.argmin's rule)."""
    pts = np.asarray(points, float)
    n, d = pts.shape
    idx = np.full(n, -1)
    dist = np.full(n, np.inf)
    for i in range(n):
        acc = np.zeros(n)
        for k in range(d):  # same summation order as the kernel
            t = pts[:, k] - pts[i, k]
            acc = acc + t * t if metric == "euclidean" else np.maximum(acc, np.abs(t))
        acc[max(0, i - theiler) : i + theiler + 1] = np.inf
        if np.isfinite(acc).any():
            j = int(np.argmin(acc))
            idx[i] = j
            dist[i] = np.sqrt(acc[j]) if metric == "euclidean" else acc[j]
    return idx, dist


def rosenstein_curve(x, dim, tau, theiler, max_steps, metric="euclidean", aggregate="mean",
                     subsample=False, stride=1):
    """ln-divergence curve as Rosenstein et al. (1993) / nolds define it (mean), or its median.

    subsample=True follows each neighbour from its closest approach (closest_approach below);
    stride follows reference points 0, stride, 2 stride, ... only.
    """
    x = np.asarray(x, float)
    m = len(x) - (dim - 1) * tau
    pts = np.column_stack([x[k * tau : k * tau + m] for k in range(dim)])
    n_ref = m - max_steps
    nn, _ = nearest_neighbors(pts[:n_ref], theiler, metric)
    y = np.empty(max_steps + 1)
    counts = np.empty(max_steps + 1, int)
    ok = (nn >= 0) & (np.arange(n_ref) % stride == 0)
    i = np.arange(n_ref)[ok]
    j = nn[ok]
    shift = np.zeros(i.size)
    if subsample:
        shift = np.array([closest_approach(pts, a, b, theiler, max_steps, metric)[0]
                          for a, b in zip(i, j)])
    diff = np.stack([pts[a : a + max_steps + 1] - _trajectory_at(pts, b, s, max_steps + 1)
                     for a, b, s in zip(i, j, shift)], axis=1)
    for k in range(max_steps + 1):
        d = np.sqrt((diff[k] ** 2).sum(1)) if metric == "euclidean" else np.abs(diff[k]).max(1)
        d = d[d > 0]
        counts[k] = d.size
        stat = np.mean if aggregate == "mean" else np.median
        y[k] = stat(np.log(d)) if d.size else np.nan
    return y, counts


def _lagrange_weights(u):
    """Weights of the samples at -1, 0, 1, 2 in the cubic through them, at the points u:
    the solution of the Vandermonde system (numpy.linalg), shape (len(u), 4)."""
    nodes = np.array([-1.0, 0.0, 1.0, 2.0])
    vander = np.vander(nodes, 4, increasing=True)  # vander[m, p] = nodes[m] ** p
    powers = np.vander(np.atleast_1d(u), 4, increasing=True)
    return np.linalg.solve(vander.T, powers.T).T


def _trajectory_at(pts, j, s, length=1):
    """Rows j + s, j + 1 + s, ... (length of them): the cubic through the 4 samples around
    each, or the samples themselves when s = 0."""
    if s == 0.0:
        return pts[j : j + length]
    f = int(np.floor(s))
    w = _lagrange_weights(s - f)[0]
    start = j + f - 1
    return sum(w[m] * pts[start + m : start + m + length] for m in range(4))


def closest_approach(pts, i, j, theiler, max_steps, metric="euclidean"):
    """(s, distance): the shift in [-1, 1], with |j + s - i| >= theiler + 1, of the neighbour j
    whose interpolated trajectory passes closest to row i, by a 4001-point grid and a bounded scalar minimisation around its
    best point; s = 0 near the ends (j < 2 or j + 3 + max_steps > len(pts) - 1), as in the
    kernel."""
    from scipy.optimize import minimize_scalar

    def norm(diff):
        return np.sqrt((diff**2).sum(-1)) if metric == "euclidean" else np.abs(diff).max(-1)

    def dist(s):
        return float(norm(pts[i] - _trajectory_at(pts, j, s)[0]))

    if j < 2 or j + 3 + max_steps > len(pts) - 1:
        return 0.0, dist(0.0)
    grid = np.linspace(-1.0, 1.0, 4001)
    grid = grid[np.abs(j + grid - i) >= theiler + 1]
    f = np.floor(grid).astype(int)
    w = _lagrange_weights(grid - f)
    curve = sum(w[:, m : m + 1] * pts[j + f - 1 + m] for m in range(4))
    vals = norm(pts[i] - curve)
    q = int(np.argmin(vals))
    lo, hi = grid[max(q - 1, 0)], grid[min(q + 1, grid.size - 1)]
    best = minimize_scalar(dist, bounds=(lo, hi), method="bounded", options={"xatol": 1e-11})
    s = best.x if best.fun < vals[q] else grid[q]
    return float(s), float(min(best.fun, vals[q]))


def mutual_information(codes, n_bins, lag):
    """Histogram mutual information (nats) of codes[i] and codes[i+lag] with numpy."""
    a = codes[: codes.size - lag]
    b = codes[lag:]
    joint, _, _ = np.histogram2d(a, b, bins=n_bins, range=[[0, n_bins], [0, n_bins]])
    p = joint / joint.sum()
    pa = p.sum(axis=1, keepdims=True)
    pb = p.sum(axis=0, keepdims=True)
    nz = p > 0
    return float((p[nz] * np.log(p[nz] / (pa @ pb)[nz])).sum())


def false_nearest_fractions(x, tau, m, theiler, rtol, atol):
    """Kennel et al. (1992) false-neighbour fractions at dimension m, brute force."""
    x = np.asarray(x, float)
    n_rows = x.size - m * tau
    pts = np.column_stack([x[k * tau : k * tau + n_rows] for k in range(m)])
    nn, dist = nearest_neighbors(pts, theiler)
    ok = (nn >= 0) & (dist > 0)
    i = np.flatnonzero(ok)
    j = nn[ok]
    added = np.abs(x[i + m * tau] - x[j + m * tau])
    c1 = added / dist[ok] > rtol
    c2 = np.sqrt(dist[ok] ** 2 + added**2) / x.std() > atol
    return c1.mean(), c2.mean(), (c1 | c2).mean()


def cao_E(x, tau, d, theiler, n_rows):
    """Cao's E(d) and E*(d) (maximum norm) over the first n_rows delay vectors, brute force."""
    x = np.asarray(x, float)
    pts = np.column_stack([x[k * tau : k * tau + n_rows] for k in range(d)])
    nn, dist = nearest_neighbors(pts, theiler, "chebyshev")
    ok = (nn >= 0) & (dist > 0)
    i = np.flatnonzero(ok)
    j = nn[ok]
    added = np.abs(x[i + d * tau] - x[j + d * tau])
    return np.mean(np.maximum(dist[ok], added) / dist[ok]), np.mean(added)


def knn_within(points, theiler, k, radius, metric="euclidean"):
    """The k nearest neighbours within `radius` (ties to the smaller index), brute force."""
    pts = np.asarray(points, float)
    n = pts.shape[0]
    out = []
    for i in range(n):
        diff = pts - pts[i]
        d = np.sqrt((diff**2).sum(1)) if metric == "euclidean" else np.abs(diff).max(1)
        d[max(0, i - theiler) : i + theiler + 1] = np.inf
        order = np.lexsort((np.arange(n), d))
        out.append([int(j) for j in order[:k] if d[j] <= radius])
    return out


def kantz_curve(x, dim, tau, theiler, max_steps, radius, k):
    """Kantz's S(k) with the k nearest neighbours within `radius`, every reference, brute force."""
    x = np.asarray(x, float)
    m = len(x) - (dim - 1) * tau
    pts = np.column_stack([x[j * tau : j * tau + m] for j in range(dim)])
    n_ref = m - max_steps
    nbrs = knn_within(pts[:n_ref], theiler, k, radius)
    y = np.zeros(max_steps + 1)
    cnt = np.zeros(max_steps + 1, int)
    for i, U in enumerate(nbrs):
        if not U:
            continue
        for s in range(max_steps + 1):
            mean = np.mean([np.linalg.norm(pts[i + s] - pts[j + s]) for j in U])
            if mean > 0:
                y[s] += np.log(mean)
                cnt[s] += 1
    return y / cnt, cnt


def kdtree_build(points, leaf_size):
    """The kd-tree of `_kernels.kdtree_build`, built serially in plain Python: depth-first from
    the root, each node split at the median of its widest coordinate (quickselect with a
    median-of-three pivot on an index permutation), children numbered in pairs in the order
    their parents are visited. Returns the same 8 arrays."""
    points = np.asarray(points, dtype=float)
    n, d = points.shape
    perm = list(range(n))

    def select(dim, lo_, hi_, k):
        while hi_ > lo_:
            mid = (lo_ + hi_) >> 1
            a, b, c = (points[perm[t], dim] for t in (lo_, mid, hi_))
            pivot = sorted((a, b, c))[1]
            i, j = lo_, hi_
            while i <= j:
                while points[perm[i], dim] < pivot:
                    i += 1
                while points[perm[j], dim] > pivot:
                    j -= 1
                if i <= j:
                    perm[i], perm[j] = perm[j], perm[i]
                    i += 1
                    j -= 1
            if k <= j:
                hi_ = j
            elif k >= i:
                lo_ = i
            else:
                return

    nodes = [[0, n, -1, -1, None, None]]  # start, end, left, right, lo, hi
    stack = [0]
    while stack:
        node = stack.pop()
        s, e = nodes[node][0], nodes[node][1]
        rows = points[perm[s:e]]
        nodes[node][4], nodes[node][5] = rows.min(axis=0), rows.max(axis=0)
        if e - s <= leaf_size:
            continue
        width = nodes[node][5] - nodes[node][4]
        if width.max() <= 0:
            continue
        split = int(np.argmax(width))
        mid = (s + e) >> 1
        select(split, s, e - 1, mid)
        lc = len(nodes)
        nodes.append([s, mid, -1, -1, None, None])
        nodes.append([mid, e, -1, -1, None, None])
        nodes[node][2], nodes[node][3] = lc, lc + 1
        stack.extend([lc + 1, lc])
    perm = np.array(perm, dtype=np.int64)
    col = lambda k: np.array([nd[k] for nd in nodes], dtype=np.int64)  # noqa: E731
    return (perm, col(0), col(1), col(2), col(3), np.array([nd[4] for nd in nodes]),
            np.array([nd[5] for nd in nodes]), points[perm])

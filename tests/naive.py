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


def rosenstein_curve(x, dim, tau, theiler, max_steps, metric="euclidean"):
    """Mean ln-divergence curve exactly as Rosenstein et al. (1993) / nolds define it."""
    x = np.asarray(x, float)
    m = len(x) - (dim - 1) * tau
    pts = np.column_stack([x[k * tau : k * tau + m] for k in range(dim)])
    n_ref = m - max_steps
    nn, _ = nearest_neighbors(pts[:n_ref], theiler, metric)
    y = np.empty(max_steps + 1)
    counts = np.empty(max_steps + 1, int)
    ok = nn >= 0
    i = np.arange(n_ref)[ok]
    j = nn[ok]
    for k in range(max_steps + 1):
        diff = pts[i + k] - pts[j + k]
        d = np.sqrt((diff**2).sum(1)) if metric == "euclidean" else np.abs(diff).max(1)
        d = d[d > 0]
        counts[k] = d.size
        y[k] = np.log(d).mean() if d.size else np.nan
    return y, counts

"""Nearest neighbours with a Theiler window.

nearest_neighbors   exact nearest neighbour of every point, temporal neighbours excluded
METRICS             the metric names accepted everywhere ("euclidean", "chebyshev")

The search is a kd-tree (median splits, bounding boxes) compiled with numba: O(N) memory and
O(N log N) time on attractors of low dimension. Points are rows of a delay embedding (or any
(N, d) array whose row order is time order); neighbours j of i with |i - j| <= theiler are
excluded, as are the point itself. Ties are broken towards the smaller index j, so the result
equals a brute-force argmin exactly (tests/naive.py holds that twin).
"""
from __future__ import annotations


from . import _kernels
from ._validation import as_points, check_int

__all__ = ["nearest_neighbors", "METRICS", "metric_code"]

METRICS = {"euclidean": _kernels.EUCLIDEAN, "chebyshev": _kernels.CHEBYSHEV}


def metric_code(metric: str) -> int:
    """Kernel code of a metric name; raises ValueError listing the accepted names."""
    try:
        return METRICS[metric]
    except (KeyError, TypeError):
        raise ValueError(
            f"unknown metric {metric!r}; use one of {', '.join(METRICS)}"
        ) from None


def nearest_neighbors(points, *, theiler: int = 0, metric: str = "euclidean", leaf_size: int = 16):
    """Exact nearest neighbour of every point, excluding temporal neighbours.

    Parameters
    ----------
    points : array_like, shape (n, d)
        Points in time order (for example ``delay_embed(x, dim=dim, tau=tau)``).
    theiler : int
        Theiler window in samples: neighbours j with |i - j| <= theiler are excluded (the point
        itself always is). 0 excludes only the point itself.
    metric : {"euclidean", "chebyshev"}
        Distance between points.
    leaf_size : int
        Points per kd-tree leaf; affects speed only.

    Returns
    -------
    indices : ndarray of int64, shape (n,)
        Index of the nearest admissible neighbour, -1 where none exists (n <= 2*theiler + 1).
    distances : ndarray of float64, shape (n,)
        Its distance (inf where none exists).

    Notes
    -----
    Theiler (1986) showed that temporally close points on a flow are close in space for a
    trivial reason and bias dimension and exponent estimates; excluding them is essential.
    """
    pts = as_points(points)
    theiler = check_int(theiler, "theiler", minimum=0)
    leaf_size = check_int(leaf_size, "leaf_size", minimum=1)
    code = metric_code(metric)
    tree = _kernels.kdtree_build(pts, leaf_size)
    n_chunks = int(min(pts.shape[0], 256))
    return _kernels.kdtree_nearest_theiler(pts, *tree, theiler, code, n_chunks)

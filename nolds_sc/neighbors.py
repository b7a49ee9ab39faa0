"""Nearest neighbours with a Theiler window: the one place the estimators reach the kd-tree.

nearest_neighbors   exact nearest neighbour of every point, temporal neighbours excluded
METRICS             the metric names accepted everywhere ("euclidean", "chebyshev")
metric_code         a metric name -> the kernels' code
KDTree              the arrays of a built tree (a named tuple; `*tree` passes them to a kernel)
build_tree          the kd-tree of some points (leaf size LEAF_SIZE unless a caller needs another)
nearest_theiler     nearest neighbour of every point of a tree's points (kernel arrays in, out)
knn_theiler         the k nearest neighbours of some of a tree's points within a radius

The search is a kd-tree (median splits, bounding boxes) compiled with numba: O(N) memory and
O(N log N) time on attractors of low dimension. Points are rows of a delay embedding (or any
(N, d) array whose row order is time order); neighbours j of i with |i - j| <= theiler are
excluded, as are the point itself. Ties are broken towards the smaller index j, so the result
equals a brute-force argmin exactly (tests/naive.py holds that twin).
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _kernels
from ._validation import as_points, check_int

__all__ = ["nearest_neighbors", "METRICS", "metric_code", "KDTree", "build_tree", "nearest_theiler",
           "knn_theiler", "LEAF_SIZE"]

#: Points per kd-tree leaf unless a caller has measured a better one; affects speed only.
LEAF_SIZE = 16
#: The queries are split into at most this many chunks for the threads.
MAX_CHUNKS = 256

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
    return nearest_theiler(pts, theiler, code, build_tree(pts, leaf_size))


class KDTree(NamedTuple):
    """A kd-tree as `_kernels.kdtree_build` returns it: the row permutation, per node the slice
    [start, end) of perm, the children (-1 for a leaf), the bounding box, and pp = points[perm]."""

    perm: np.ndarray
    start: np.ndarray
    end: np.ndarray
    left: np.ndarray
    right: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    pp: np.ndarray


def build_tree(points: np.ndarray, leaf_size: int = LEAF_SIZE) -> KDTree:
    """The kd-tree of `points` (C-contiguous float64, rows in time order), with at most
    `leaf_size` points per leaf (LEAF_SIZE by default; affects speed only)."""
    return KDTree(*_kernels.kdtree_build(points, leaf_size))


def _chunks(n_queries: int) -> int:
    return int(min(n_queries, MAX_CHUNKS))


def nearest_theiler(points: np.ndarray, theiler: int, code: int, tree: KDTree | None = None):
    """(nn, dist): the nearest neighbour j of every row i of `points` with |i - j| > theiler
    (-1 and inf where none); `code` from `metric_code`; `tree` built on `points` (built here
    if None). Unchecked arguments: the estimators' inner path."""
    tree = build_tree(points) if tree is None else tree
    return _kernels.kdtree_nearest_theiler(points, *tree, theiler, code, _chunks(points.shape[0]))


def knn_theiler(points: np.ndarray, queries: np.ndarray, k: int, theiler: int, code: int, *,
                radius: float = np.inf, tree: KDTree | None = None):
    """(idx, dist), each (len(queries), k): the k nearest neighbours within `radius` of the rows
    `queries` of `points`, |i - j| > theiler excluded, sorted by distance (-1 and inf where
    missing); `code` from `metric_code`; `tree` built on `points` (built here if None)."""
    tree = build_tree(points) if tree is None else tree
    return _kernels.kdtree_knn_theiler(points, queries, *tree, theiler, code, k, radius,
                                       _chunks(queries.shape[0]))

"""Divergence-curve kernels (Rosenstein): closest approach and ln d(k) along neighbour pairs.

closest_approach        sub-sample time at which a neighbour's trajectory passes closest
divergence_blocks       per-block sums of ln d(k) along neighbour pairs (mean statistic)
divergence_histograms   per-block histograms of ln d(k) (median statistic)
histogram_medians       interpolated medians of histogram rows
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .kdtree import EUCLIDEAN, _metric_add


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

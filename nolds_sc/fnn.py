"""Choosing the embedding dimension.

false_nearest_neighbors   Kennel, Brown & Abarbanel (1992): both criteria and their union
cao                       Cao (1997): E1 (saturates at the embedding dimension) and E2 (noise test)
select_dimension          a dimension from either result by a documented rule

Both use the exact kd-tree neighbour search of `nolds_sc.neighbors` with the Theiler window.
Multivariate input (n, c): every channel is delay-embedded with m delays, all with the same tau
or each with its own (tau a sequence of one delay per channel); "dimension" then counts delays per channel, and the coordinate added when going from m
to m+1 is each channel's next delay (the largest added difference is used).

Rules (select_dimension). FNN: the smallest m whose combined false fraction is at most
`threshold` (default 0.01, i.e. 1 %); if none, the m with the smallest fraction, with a warning.
Cao: the smallest d with E1(d) >= `threshold` (default 0.9); if none, the largest d tested, with a
warning. Cao's E2 staying within 0.1 of 1 at every d marks the data as stochastic (warned).
"""
from __future__ import annotations

import warnings as _warnings

import numpy as np

from . import _kernels
from ._validation import (as_points, as_series, check_int, check_min_length, check_tau, tau_param,
                          tau_span)
from .embed import embed_multivariate
from .neighbors import nearest_theiler
from .results import EstimateWarning
from .results_embedding import CaoResult, DimensionChoice, FNNResult
from .theiler import default_theiler

__all__ = ["false_nearest_neighbors", "cao", "select_dimension", "fnn_min_length", "MIN_PAIRS"]

#: Delay vectors a record must give beyond the two Theiler windows, at the largest dimension.
MIN_PAIRS = 20


def fnn_min_length(*, max_dim: int, tau, theiler: int) -> int:
    """Shortest series `false_nearest_neighbors` accepts with dimensions up to max_dim (`cao`:
    up to max_dim - 1; each test looks one delay further): max_dim*tau + 2*(theiler+1) + MIN_PAIRS."""
    return max_dim * tau_span(tau) + 2 * (theiler + 1) + MIN_PAIRS


def _channels(x):
    arr = x.to_numpy() if hasattr(x, "to_numpy") else np.asarray(x)
    if arr.ndim == 2 and arr.shape[1] > 1:
        return as_points(arr, name="x")
    return as_series(x).reshape(-1, 1)


def _embed(ch, m, taus, n_rows):
    """(n_rows, m*c) delay vectors of every channel, m delays each (channel j's delay taus[j]),
    first n_rows times."""
    return np.ascontiguousarray(embed_multivariate(ch, dims=m, taus=list(taus))[:n_rows])


def _neighbors(points, theiler, metric):
    return nearest_theiler(points, theiler, metric)


def _pairs(ch, m, taus, n_rows, theiler, metric):
    """Nearest neighbours in m delays per channel: their distances (pairs at distance 0 left
    out) and the largest difference of the coordinate the next delay would add."""
    nn, dist = _neighbors(_embed(ch, m, taus, n_rows), theiler, metric)
    ok = (nn >= 0) & (dist > 0)
    i = np.flatnonzero(ok)
    j = nn[ok]
    added = np.abs(ch[i + m * taus[0], 0] - ch[j + m * taus[0], 0])
    for c in range(1, ch.shape[1]):
        added = np.maximum(added, np.abs(ch[i + m * taus[c], c] - ch[j + m * taus[c], c]))
    return dist[ok], added


def _prepare(x, tau, dims, theiler, extra):
    ch = _channels(x)
    tau = check_tau(tau, ch.shape[1])
    taus = list(tau) if isinstance(tau, tuple) else [tau] * ch.shape[1]
    dims = np.array(sorted({check_int(d, "dims", minimum=1) for d in dims}), dtype=int)
    if dims.size == 0:
        raise ValueError("dims is empty; give the dimensions to test, e.g. range(1, 11)")
    for j in range(ch.shape[1]):
        if np.ptp(ch[:, j]) == 0:
            raise ValueError("the series is constant: it has no dynamics to embed; check the column")
    auto = theiler is None
    theiler = default_theiler(ch[:, 0]) if auto else check_int(theiler, "theiler", minimum=0)
    top = int(dims.max()) + extra
    n_rows = ch.shape[0] - top * tau_span(tau)
    need = fnn_min_length(max_dim=top, tau=tau, theiler=theiler)
    check_min_length(ch.shape[0], need, f"dims up to {dims.max()} with tau={tau}, theiler={theiler}",
                     "lower the largest dimension, tau or theiler")
    return ch, tau, taus, dims, theiler, auto, n_rows


#: The default threshold of `select_dimension` on the false-neighbour fraction.
FNN_THRESHOLD = 0.01
#: `false_nearest_neighbors(stop_below=)` goes this many dimensions past the first one below the
#: threshold (they show the fraction staying down) before it stops.
STOP_EXTRA_DIMS = 2


def false_nearest_neighbors(x, *, tau: int = 1, dims=range(1, 11), rtol: float = 10.0,
                            atol: float = 2.0, theiler: int | None = None,
                            stop_below: float | None = None) -> FNNResult:
    """Fraction of false nearest neighbours against the embedding dimension.

    Parameters
    ----------
    x : array_like, shape (n,) or (n, c)
    tau : int or sequence of int
        Delay in samples (one per channel, or one for all).
    dims : iterable of int
        Dimensions m to test.
    rtol : float
        Criterion 1: a neighbour is false when the added coordinate's difference exceeds `rtol`
        times its m-dimensional distance (Kennel et al. use 10-15).
    atol : float
        Criterion 2: false when the (m+1)-dimensional distance exceeds `atol` times the standard
        deviation of the data (Kennel et al. use 2).
    theiler : int or None
        Theiler window in samples (None: `default_theiler`).
    stop_below : float or None
        Stop STOP_EXTRA_DIMS dimensions after the first whose combined fraction is at most this
        value (the larger dimensions are left out of the result; each fraction computed is the
        same as without stopping, so `select_dimension` with this threshold chooses the same
        dimension). None computes every dimension.

    Returns
    -------
    FNNResult
        Fractions per criterion and combined; pairs at zero distance (duplicates) are skipped.

    References
    ----------
    M. B. Kennel, R. Brown, H. D. I. Abarbanel, "Determining embedding dimension for phase-space
    reconstruction using a geometrical construction", Phys. Rev. A 45 (1992) 3403.
    """
    ch, tau, taus, dims, theiler, auto, n_rows = _prepare(x, tau, dims, theiler, extra=0)
    r_a = float(np.sqrt(np.mean(ch.var(axis=0))))
    f1, f2, fc, npairs = [], [], [], []
    hit = None
    for m in dims:
        if hit is not None and m > hit + STOP_EXTRA_DIMS:
            break
        r, added = _pairs(ch, m, taus, n_rows, theiler, _kernels.EUCLIDEAN)
        crit1 = added / r > rtol
        crit2 = np.sqrt(r * r + added * added) / r_a > atol
        n = max(r.size, 1)
        f1.append(crit1.sum() / n)
        f2.append(crit2.sum() / n)
        fc.append((crit1 | crit2).sum() / n)
        npairs.append(r.size)
        if hit is None and stop_below is not None and fc[-1] <= stop_below:
            hit = m
    dims = dims[:len(fc)]
    return FNNResult(dims=dims, fraction_rtol=f1, fraction_atol=f2, fraction=fc, n_pairs=npairs,
                     params=dict(tau=tau_param(tau), rtol=float(rtol), atol=float(atol), theiler=theiler,
                                 auto=["theiler"] if auto else [], n_samples=int(ch.shape[0]),
                                 channels=int(ch.shape[1])))


def cao(x, *, tau: int = 1, dims=range(1, 11), theiler: int | None = None) -> CaoResult:
    """Cao's E1(d) and E2(d) (maximum norm), d in `dims`.

    E(d) is the mean over points of the ratio of the (d+1)- to the d-dimensional distance to the
    d-dimensional nearest neighbour; E1(d) = E(d+1)/E(d). E*(d) is the mean distance of the
    (d+1)-th coordinates of the same pairs; E2(d) = E*(d+1)/E*(d).

    Parameters
    ----------
    x : array_like, shape (n,) or (n, c)
    tau : int or sequence of int
        Delay in samples (one per channel, or one for all).
    dims : iterable of int
        Dimensions d to test (each needs the embedding in d + 1 too).
    theiler : int or None
        Theiler window in samples for the nearest-neighbour search (None: `default_theiler`).

    Returns
    -------
    CaoResult
        E1 and E2 per dimension.

    References
    ----------
    L. Cao, "Practical method for determining the minimum embedding dimension of a scalar time
    series", Physica D 110 (1997) 43-50.
    """
    ch, tau, taus, dims, theiler, auto, n_rows = _prepare(x, tau, dims, theiler, extra=1)
    needed = sorted(set(dims.tolist()) | {d + 1 for d in dims.tolist()})
    E, Es = {}, {}
    for d in needed:
        r, added = _pairs(ch, d, taus, n_rows, theiler, _kernels.CHEBYSHEV)
        E[d] = float(np.mean(np.maximum(r, added) / r))
        Es[d] = float(np.mean(added))
    e1 = [E[d + 1] / E[d] for d in dims]
    e2 = [Es[d + 1] / Es[d] if Es[d] > 0 else np.nan for d in dims]
    return CaoResult(dims=dims, E1=e1, E2=e2,
                     params=dict(tau=tau_param(tau), theiler=theiler, auto=["theiler"] if auto else [],
                                 n_samples=int(ch.shape[0]), channels=int(ch.shape[1])))


def select_dimension(result, *, threshold: float | None = None) -> DimensionChoice:
    """Choose the embedding dimension from `result`, an FNNResult or a CaoResult (see the module
    notes). `threshold` is the rule's: the largest combined false fraction accepted for FNN
    (None: FNN_THRESHOLD = 0.01), the smallest E1 accepted for Cao (None: 0.9)."""
    warn = []
    if isinstance(result, FNNResult):
        thr = FNN_THRESHOLD if threshold is None else float(threshold)
        values = np.asarray(result.fraction)
        hit = np.flatnonzero(values <= thr)
        method = "fnn"
        if hit.size:
            dim, rule, fallback = int(result.dims[hit[0]]), f"fraction <= {thr:g}", False
        else:
            k = int(np.argmin(values))
            dim, rule, fallback = int(result.dims[k]), f"fraction <= {thr:g} (fallback: minimum)", True
            warn.append(f"the false-neighbour fraction never falls to {thr:g} (lowest {values[k]:.3f} at "
                        f"m={dim}): the data may be noisy or high-dimensional; using m={dim}")
    elif isinstance(result, CaoResult):
        thr = 0.9 if threshold is None else float(threshold)
        values = np.asarray(result.E1)
        hit = np.flatnonzero(values >= thr)
        method = "cao"
        if hit.size:
            dim, rule, fallback = int(result.dims[hit[0]]), f"E1 >= {thr:g}", False
        else:
            dim, rule, fallback = int(result.dims[-1]), f"E1 >= {thr:g} (fallback: largest d)", True
            warn.append(f"Cao's E1 never reaches {thr:g} within d <= {dim}: test larger dimensions")
        e2 = np.asarray(result.E2)
        if np.all(np.abs(e2[np.isfinite(e2)] - 1.0) < 0.1):
            warn.append("Cao's E2 stays within 0.1 of 1 at every dimension: the data look "
                        "stochastic (noise), and no embedding dimension is meaningful")
    else:
        raise TypeError(f"select_dimension takes an FNNResult or a CaoResult, got {type(result).__name__}")
    for w in warn:
        _warnings.warn(w, EstimateWarning, stacklevel=2)
    return DimensionChoice(dim=dim, method=method, rule=rule, fallback=fallback,
                           dims=result.dims, values=values, warnings=tuple(warn))

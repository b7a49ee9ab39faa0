"""Delay-coordinate embedding.

delay_embed            (n - (dim-1)*tau, dim) read-only strided view of a 1-D series
embed_multivariate     several channels, each with its own dim and tau, side by side (a copy)
embedding_length       number of delay vectors a series of n samples gives
min_length_for_embedding  smallest n that gives at least `n_vectors` delay vectors
embed_record           a record (one or several channels) -> Embedded(raw, points, first, series),
                       what every exponent estimator starts from

Row i of an embedding is (x[i], x[i+tau], ..., x[i+(dim-1)*tau]): forward delays, as in TISEAN
and nolds, so row i belongs to time index i.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ._validation import as_points, as_series, check_int, check_min_length

__all__ = ["delay_embed", "embed_multivariate", "embedding_length", "min_length_for_embedding",
           "Embedded", "embed_record"]


def embedding_length(n: int, dim: int, tau: int) -> int:
    """Number of delay vectors of dimension `dim` and delay `tau` (samples) of a series of `n`
    samples (0 if too short)."""
    return max(0, n - (dim - 1) * tau)


def min_length_for_embedding(dim: int, tau: int, n_vectors: int = 1) -> int:
    """Smallest series length that yields `n_vectors` delay vectors of dimension `dim`, delay `tau`."""
    return (dim - 1) * tau + n_vectors


def delay_embed(x, *, dim: int, tau: int = 1) -> np.ndarray:
    """Delay-embed a scalar series.

    Parameters
    ----------
    x : array_like, shape (n,)
        The series (any real dtype, list or pandas Series; converted to float64).
    dim : int
        Embedding dimension m >= 1.
    tau : int
        Delay in samples, >= 1.

    Returns
    -------
    ndarray, shape (n - (dim-1)*tau, dim)
        A read-only view on the float64 series (no copy of the samples when `x` is already a
        C-contiguous float64 array): row i is (x[i], x[i+tau], ..., x[i+(dim-1)*tau]).

    Raises
    ------
    ValueError
        If the series is shorter than (dim-1)*tau + 1.

    Examples
    --------
    >>> import numpy as np
    >>> delay_embed(np.arange(6.0), dim=3, tau=2)
    array([[0., 2., 4.],
           [1., 3., 5.]])
    """
    x = as_series(x)
    dim = check_int(dim, "dim", minimum=1)
    tau = check_int(tau, "tau", minimum=1)
    need = min_length_for_embedding(dim, tau)
    check_min_length(x.size, need, f"dim={dim}, tau={tau}", "lower dim or tau")
    window = np.lib.stride_tricks.sliding_window_view(x, (dim - 1) * tau + 1)
    return window[:, ::tau]


def embed_multivariate(data, *, dims, taus) -> np.ndarray:
    """Embed several channels at once and put their delay vectors side by side.

    Parameters
    ----------
    data : array_like, shape (n, c)
        c channels sampled at the same times (columns).
    dims : int or sequence of int
        Embedding dimension per channel (an int applies to every channel). 1 uses the channel as is.
    taus : int or sequence of int
        Delay per channel, in samples.

    Returns
    -------
    ndarray, shape (n - max_c (dims[c]-1)*taus[c], sum(dims))
        Columns are channel 0's delays 0, tau0, ..., then channel 1's, and so on. Rows are aligned
        on the same start time. This is a new array (channels with different delays cannot share
        one strided view).
    """
    pts = as_points(data, name="data")
    n, c = pts.shape
    dims = [dims] * c if np.isscalar(dims) else list(dims)
    taus = [taus] * c if np.isscalar(taus) else list(taus)
    if len(dims) != c or len(taus) != c:
        raise ValueError(f"data has {c} channels but {len(dims)} dims and {len(taus)} taus were given")
    dims = [check_int(d, "dims", minimum=1) for d in dims]
    taus = [check_int(t, "taus", minimum=1) for t in taus]
    span = max((d - 1) * t for d, t in zip(dims, taus))
    check_min_length(n, span + 1, f"dims={dims}, taus={taus}", "lower dims or taus")
    m = n - span
    out = np.empty((m, sum(dims)))
    col = 0
    for ch, (d, t) in enumerate(zip(dims, taus)):
        for k in range(d):
            out[:, col] = pts[k * t : k * t + m, ch]
            col += 1
    return out


class Embedded(NamedTuple):
    """A record and its delay vectors, as the exponent estimators use them.

    raw     the record as checked: (n,) for one channel, (n, c) for several
    points  the delay vectors, C-contiguous: `delay_embed` of one channel, `embed_multivariate`
            of several (dim and tau per channel)
    first   the first channel, (n,) (what Theiler window and mean period are measured on)
    series  the scalar series the delay vectors are made of, points[r, c] = series[r + c*tau]
            (the kernels interpolate between samples on it); empty for several channels
    """

    raw: np.ndarray
    points: np.ndarray
    first: np.ndarray
    series: np.ndarray


def embed_record(x, *, dim: int, tau) -> Embedded:
    """Check a record `x` (array, Series or DataFrame; one column or several) and delay-embed it:
    one channel with `dim` and `tau`, several with `dim` delays each and `tau` an int or one
    delay per channel."""
    arr = x.to_numpy() if hasattr(x, "to_numpy") else np.asarray(x)
    if arr.ndim == 2 and arr.shape[1] > 1:
        pts = as_points(arr, name="x")
        return Embedded(pts, embed_multivariate(pts, dims=dim, taus=tau), pts[:, 0], np.empty(0))
    xs = as_series(x)
    return Embedded(xs, np.ascontiguousarray(delay_embed(xs, dim=dim, tau=tau)), xs,
                    np.ascontiguousarray(xs))

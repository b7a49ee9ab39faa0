"""Default Theiler window from the data.

mean_period          power-weighted mean period of a series, in samples (Rosenstein et al. 1993)
decorrelation_time   first lag at which the autocorrelation drops below 1/e, in samples
default_theiler      the window every estimator uses when none is given
space_time_separation  the space-time separation plot, to check a Theiler window by eye

The Theiler window excludes neighbours that are close in space only because they are close in
time (Theiler 1986). For flows sampled finely this matters enormously: Rosenstein et al. (1993)
exclude neighbours closer than one mean period, which is what we do, taking the larger of the
mean period and the 1/e autocorrelation time so that slowly decorrelating (red) signals are
covered too. The window is capped at a quarter of the series so that neighbours remain.
"""
from __future__ import annotations

import math

import numpy as np

from ._validation import as_series

__all__ = ["mean_period", "decorrelation_time", "default_theiler", "space_time_separation"]


def _spectrum(x: np.ndarray) -> np.ndarray:
    x = x - x.mean()
    nfft = 1 << int(math.ceil(math.log2(2 * x.size - 1)))
    return np.fft.rfft(x, nfft), nfft


def mean_period(x) -> float:
    """Power-weighted mean period 1 / <f> of the series `x`, in samples (inf for a constant
    series).

    <f> = sum f P(f) / sum P(f) over the periodogram without the zero frequency; this is the
    "mean period" of Rosenstein et al. (1993), also used by nolds.
    """
    x = as_series(x)
    f, nfft = _spectrum(x)
    power = np.abs(f[1:]) ** 2
    freqs = np.fft.rfftfreq(nfft)[1:]
    total = power.sum()
    if total <= 0:
        return math.inf
    return float(total / (freqs * power).sum())


def decorrelation_time(x) -> int:
    """First lag (samples) at which the autocorrelation of `x` falls below 1/e.

    Returns len(x) if it never does (a trend or a constant series).
    """
    x = as_series(x)
    f, nfft = _spectrum(x)
    acf = np.fft.irfft(np.abs(f) ** 2, nfft)[: x.size]
    if acf[0] <= 0:
        return int(x.size)
    below = np.flatnonzero(acf / acf[0] < math.exp(-1.0))
    return int(below[0]) if below.size else int(x.size)


def default_theiler(x) -> int:
    """Theiler window (samples) used when none is given.

    ``max(ceil(mean_period(x)), decorrelation_time(x))``, at least 1 and at most len(x) // 4.
    For Lorenz x at dt = 0.01 this is about 70-100 samples (about one loop of the attractor);
    for the Hénon map, a few samples.
    """
    x = as_series(x)
    mp = mean_period(x)
    mp = x.size if not math.isfinite(mp) else int(math.ceil(mp))
    w = max(mp, decorrelation_time(x), 1)
    return int(min(w, max(1, x.size // 4)))


def space_time_separation(x, *, dim: int, tau: int = 1, max_lag: int | None = None,
                          n_lags: int = 60, fractions=(0.01, 0.1, 0.5), n_pairs: int = 2000,
                          metric: str = "euclidean", random_state=0):
    """Space-time separation plot (Provenzale, Smith, Vio & Murante 1992).

    For time separations Δ on a grid up to `max_lag`, the distance below which a fraction p of
    the delay-vector pairs (i, i + Δ) lie, for each p in `fractions`. Where the contours stop
    rising with Δ, pairs have forgotten their common past: a Theiler window should be at least
    that long.

    Parameters
    ----------
    x : array_like, shape (n,)
    dim, tau : int
        Embedding dimension and delay (samples).
    max_lag : int or None
        Largest Δ in samples (default: 4 x `default_theiler(x)`, at most n/4).
    n_lags : int
        Number of Δ values (integers, roughly evenly spaced, from 1).
    fractions : sequence of float in (0, 1)
    n_pairs : int
        Pairs sampled at random per Δ.
    metric : {"euclidean", "chebyshev"}
    random_state : None, int or Generator

    Returns
    -------
    SpaceTimeResult
    """
    from ._validation import as_rng, check_int
    from .embed import delay_embed
    from .neighbors import metric_code
    from .results_embedding import SpaceTimeResult

    x = as_series(x)
    pts = delay_embed(x, dim=dim, tau=tau)
    m = pts.shape[0]
    if max_lag is None:
        max_lag = min(4 * default_theiler(x), max(1, m // 4))
    max_lag = check_int(max_lag, "max_lag", minimum=1, maximum=m - 2)
    code = metric_code(metric)
    fractions = np.asarray(fractions, float)
    if np.any((fractions <= 0) | (fractions >= 1)):
        raise ValueError(f"fractions must lie strictly between 0 and 1, got {fractions.tolist()}")
    rng = as_rng(random_state)
    lags = np.unique(np.linspace(1, max_lag, n_lags).round().astype(int))
    out = np.empty((fractions.size, lags.size))
    for c, lag in enumerate(lags):
        i = rng.integers(0, m - lag, size=n_pairs)
        diff = pts[i] - pts[i + lag]
        d = np.sqrt((diff**2).sum(axis=1)) if code == 0 else np.abs(diff).max(axis=1)
        out[:, c] = np.quantile(d, fractions)
    return SpaceTimeResult(time_lags=lags, fractions=fractions, distances=out,
                           params=dict(dim=dim, tau=tau, max_lag=max_lag, n_pairs=n_pairs,
                                       metric=metric))

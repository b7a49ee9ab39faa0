"""Default Theiler window from the data.

mean_period          power-weighted mean period of a series, in samples (Rosenstein et al. 1993)
decorrelation_time   first lag at which the autocorrelation drops below 1/e, in samples
default_theiler      the window every estimator uses when none is given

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

__all__ = ["mean_period", "decorrelation_time", "default_theiler"]


def _spectrum(x: np.ndarray) -> np.ndarray:
    x = x - x.mean()
    nfft = 1 << int(math.ceil(math.log2(2 * x.size - 1)))
    return np.fft.rfft(x, nfft), nfft


def mean_period(x) -> float:
    """Power-weighted mean period 1 / <f> in samples (inf for a constant series).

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

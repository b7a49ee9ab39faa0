"""Choosing the delay.

autocorrelation      normalised autocorrelation against the lag (FFT), a DelayCurve
mutual_information   average mutual information in nats against the lag (Fraser & Swinney 1986)
select_delay         a delay from a curve by a rule, with a documented fallback

Rules. For the mutual information, ``"first_minimum"`` (Fraser & Swinney 1986): the first lag
whose value is below both neighbours and after which the curve rises again by more than the
estimator's noise (`mi_noise_depth`; dips on the floor of a decayed curve do not count). For the autocorrelation, ``"first_zero"`` and ``"1/e"``:
the first lag at which it falls below 0 or below 1/e. When a rule finds nothing within the
curve, the fallback is the first lag at which the curve has fallen to 1/e of its value at lag 0
(for the mutual information: the lag where the shared information has dropped to 37 %), else
the last lag; either way a warning says so and ``fallback`` is True.
"""
from __future__ import annotations

import math
import warnings as _warnings

import numpy as np

from . import _kernels
from ._validation import as_series, check_int, check_min_length
from .results import EstimateWarning
from .results_embedding import DelayChoice, DelayCurve

__all__ = ["autocorrelation", "mutual_information", "select_delay", "mi_noise_depth", "RULES"]

RULES = {
    "mutual_information": ("first_minimum",),
    "autocorrelation": ("first_zero", "1/e"),
}


def _max_lag(x, max_lag, name="max_lag"):
    max_lag = check_int(max_lag, name, minimum=1)
    check_min_length(x.size, max_lag + 2, f"max_lag={max_lag}", "lower max_lag")
    return max_lag


def _check_not_constant(x):
    if np.ptp(x) == 0:
        raise ValueError("the series is constant: it has no dynamics to embed; check the column")


def autocorrelation(x, *, max_lag: int = 100) -> DelayCurve:
    """Normalised autocorrelation r(k) = c(k) / c(0), k = 0..max_lag (biased estimator).

    Parameters
    ----------
    x : array_like, shape (n,)
    max_lag : int
        Largest lag in samples (at most n - 2).

    Returns
    -------
    DelayCurve
        ``kind="autocorrelation"``; values are dimensionless, r(0) = 1.
    """
    x = as_series(x)
    max_lag = _max_lag(x, max_lag)
    _check_not_constant(x)
    y = x - x.mean()
    nfft = 1 << int(math.ceil(math.log2(2 * y.size - 1)))
    f = np.fft.rfft(y, nfft)
    acf = np.fft.irfft(f * np.conj(f), nfft)[: max_lag + 1]
    return DelayCurve(kind="autocorrelation", lags=np.arange(max_lag + 1), values=acf / acf[0],
                      params=dict(max_lag=max_lag, n_samples=int(x.size)))


def _codes(x, bins, binning):
    if binning == "equal-width":
        lo, hi = x.min(), x.max()
        codes = np.floor((x - lo) / (hi - lo) * bins).astype(np.int64)
        return np.minimum(codes, bins - 1)
    if binning == "equiprobable":
        ranks = np.empty(x.size, np.int64)
        ranks[np.argsort(x, kind="stable")] = np.arange(x.size)
        return ranks * bins // x.size
    raise ValueError(f"unknown binning {binning!r}; use 'equal-width' or 'equiprobable'")


def mutual_information(x, *, max_lag: int = 100, bins: int = 16,
                       binning: str = "equal-width") -> DelayCurve:
    """Average mutual information between x(t) and x(t + k), k = 0..max_lag, in nats.

    Parameters
    ----------
    x : array_like, shape (n,)
    max_lag : int
        Largest lag in samples.
    bins : int
        Number of bins per axis of the joint histogram (16 as in TISEAN's ``mutual``).
    binning : {"equal-width", "equiprobable"}
        Equal-width bins over the range of x (TISEAN), or bins holding equal numbers of samples
        (ranks; then I(0) = ln(bins) exactly when bins divides n).

    Returns
    -------
    DelayCurve
        ``kind="mutual_information"``, values in nats.

    Notes
    -----
    The histogram estimate is biased upwards by about (bins - 1)^2 / (2 n) nats; with the
    default 16 bins that is 1e-3 nats at n = 1e5, negligible for locating the first minimum.

    References
    ----------
    A. M. Fraser, H. L. Swinney, "Independent coordinates for strange attractors from mutual
    information", Phys. Rev. A 33 (1986) 1134.
    """
    x = as_series(x)
    max_lag = _max_lag(x, max_lag)
    bins = check_int(bins, "bins", minimum=2)
    _check_not_constant(x)
    codes = _codes(x, bins, binning)
    mi = _kernels.mutual_information_lags(codes, bins, max_lag)
    return DelayCurve(kind="mutual_information", lags=np.arange(max_lag + 1), values=mi,
                      params=dict(max_lag=max_lag, bins=bins, binning=binning,
                                  n_samples=int(x.size)))


def _first_local_minimum(v, min_depth=0.0):
    """First k with v[k-1] > v[k] <= v[k+1] after which the curve rises by at least `min_depth`.

    A minimum that the curve never climbs out of by `min_depth` is estimation noise on a floor
    (the mutual information of a map, once it has decayed), not a minimum.
    """
    for k in range(1, v.size - 1):
        if v[k] < v[k - 1] and v[k] <= v[k + 1] and v[k:].max() - v[k] >= min_depth:
            return k
    return None


def mi_noise_depth(curve: DelayCurve) -> float:
    """Smallest dip of a mutual-information curve taken as a real minimum, in nats.

    max(0.01, 5 b) with b = (bins - 1)^2 / (2 n), the histogram estimator's bias (Roulston 1999),
    as a scale for its fluctuations.
    """
    bins = curve.params["bins"]
    n = curve.params["n_samples"]
    return max(0.01, 5.0 * (bins - 1) ** 2 / (2.0 * n))


def select_delay(curve: DelayCurve, *, rule: str | None = None) -> DelayChoice:
    """Choose a delay from a curve.

    Parameters
    ----------
    curve : DelayCurve
        From `mutual_information` or `autocorrelation`.
    rule : str or None
        ``"first_minimum"`` (default for the mutual information), ``"first_zero"`` (default for
        the autocorrelation) or ``"1/e"``.

    Returns
    -------
    DelayChoice
        ``tau`` in samples, the rule used, whether the fallback was needed, and warnings.
    """
    allowed = RULES.get(curve.kind)
    if allowed is None:
        raise ValueError(f"cannot select a delay from a curve of kind {curve.kind!r}")
    rule = allowed[0] if rule is None else rule
    if rule not in allowed:
        raise ValueError(f"rule {rule!r} does not apply to {curve.kind}; use one of {', '.join(allowed)}")
    v = np.asarray(curve.values)
    if rule == "first_minimum":
        tau = _first_local_minimum(v, mi_noise_depth(curve))
    elif rule == "first_zero":
        below = np.flatnonzero(v[1:] <= 0.0)
        tau = int(below[0]) + 1 if below.size else None
    else:
        below = np.flatnonzero(v[1:] < math.exp(-1.0) * v[0])
        tau = int(below[0]) + 1 if below.size else None
    warn = []
    fallback = tau is None
    if fallback:
        below = np.flatnonzero(v[1:] < math.exp(-1.0) * v[0])
        if below.size:
            tau = int(below[0]) + 1
            used = "1/e of lag 0"
        else:
            tau = int(curve.lags[-1])
            used = "max_lag"
        warn.append(
            f"rule {rule!r} found no delay within max_lag={int(curve.lags[-1])}; using the "
            f"fallback ({used}): tau={tau}. Raise max_lag, or check the data for trends or noise"
        )
        _warnings.warn(warn[-1], EstimateWarning, stacklevel=2)
        rule = f"{rule} (fallback: {used})"
    if tau == 0:
        tau = 1
    return DelayChoice(tau=int(tau), rule=rule, fallback=fallback, curve=curve, warnings=tuple(warn))

"""Scaling-region fit shared by every exponent estimator.

linear_fit              least-squares line with r^2
window_stats            slope, rise, RMS residual and slope drift of one window of a curve
find_scaling_region     the longest window over which a curve grows linearly (or None)
window_sensitivity      slopes over the window with both ends moved by about 10 %
MeanBlocks, MedianBlocks  per-block statistics of a divergence curve: the curve and its block
                        bootstrap (mean of ln d, or its median from histograms)
combine_interval        95 % interval from the bootstrap and window spreads

The detector. A divergence curve y(k) = <ln d(k)> of a chaotic record has three parts: a short
transient while neighbour separations turn into the unstable direction (often steeper), a
straight part of slope lambda (the scaling region), and saturation at the attractor size. Fitting
the whole curve, or a fixed range, mixes the three; that is the -5 % to -20 % bias of the
existing tools on flows. Here every window [a, b] on a grid of the curve is tested:

1. it rises by at least `min_rise` nats (default 1: growth by a factor e; noise, bounded and
   diffusive curves fail this, see below);
2. it is straight: the local slope, from a quadratic fit, changes by at most `max_drift`
   (default 0.25, i.e. 25 %) of the mean slope from one end to the other, and the RMS residual
   of the line is at most `max_residual` (default 3 %) of the rise;
3. it contains at least `min_points` curve points (default 4).

The longest admissible window wins (ties: the straighter one). Diffusive growth (red noise,
ln d ~ 0.5 ln k) and linear drift (quasi-periodic motion, ln d ~ ln(d0 + c k)) bend too much
to rise by a factor e with less than 25 % change of slope, so they have no scaling region;
nor do curves that jump to saturation in one step (white noise) or stay flat (periodic motion).
"""
from __future__ import annotations

import numpy as np

from . import _kernels
from .renames import renamed_keywords

__all__ = [
    "linear_fit",
    "window_stats",
    "find_scaling_region",
    "window_sensitivity",
    "MeanBlocks",
    "MedianBlocks",
    "combine_interval",
    "DETECTOR_DEFAULTS",
]

DETECTOR_DEFAULTS = {"min_rise": 1.0, "max_drift": 0.2, "max_residual": 0.03, "min_points": 4}


def linear_fit(k, y):
    """Least-squares line through (k, y): returns (slope, intercept, r2)."""
    k = np.asarray(k, float)
    y = np.asarray(y, float)
    km = k.mean()
    ym = y.mean()
    dk = k - km
    sxx = float(dk @ dk)
    if sxx == 0.0:
        return float("nan"), float(ym), float("nan")
    slope = float(dk @ (y - ym)) / sxx
    intercept = float(ym - slope * km)
    resid = y - (intercept + slope * k)
    syy = float(((y - ym) ** 2).sum())
    r2 = 1.0 - float(resid @ resid) / syy if syy > 0 else float("nan")
    return slope, intercept, r2


def window_stats(y, a: int, b: int):
    """Diagnostics of the window y[a..b] (inclusive) of a curve sampled at k = 0, 1, ...

    Returns (slope, intercept, r2, rise, residual, drift): `rise` = slope * (b - a) in the units
    of y, `residual` = RMS residual / |rise|, `drift` = |change of local slope from a to b| /
    |mean slope| from a quadratic fit. NaN entries in the window make every value NaN.
    """
    seg = np.asarray(y[a : b + 1], float)
    k = np.arange(a, b + 1, dtype=float)
    nan = float("nan")
    if seg.size < 3 or not np.all(np.isfinite(seg)):
        return nan, nan, nan, nan, nan, nan
    slope, intercept, r2 = linear_fit(k, seg)
    rise = slope * (b - a)
    resid = seg - (intercept + slope * k)
    rms = float(np.sqrt(np.mean(resid**2)))
    residual = rms / abs(rise) if rise != 0 else np.inf
    # straightness: slopes of the window's quarters (halves if short) must agree
    parts = 4 if seg.size >= 12 else 2
    edges = np.round(np.arange(parts + 1) * (seg.size - 1) / parts).astype(int)
    sub = [linear_fit(k[e0 : e1 + 1], seg[e0 : e1 + 1])[0] for e0, e1 in zip(edges[:-1], edges[1:])]
    drift = (max(sub) - min(sub)) / abs(slope) if slope != 0 else np.inf
    return slope, intercept, r2, rise, residual, float(drift)


def _grid(n: int, max_grid: int = 120) -> np.ndarray:
    if n <= max_grid:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, max_grid)).astype(int))


def find_scaling_region(y, *, min_rise: float | None = None, max_drift: float | None = None,
                        max_residual: float | None = None, min_points: int | None = None,
                        start: int = 0):
    """Longest window of `y` that is a scaling region (see the module notes).

    Parameters
    ----------
    y : array_like
        Curve sampled at k = 0, 1, ..., K (NaN allowed; windows containing NaN are skipped).
    min_rise, max_drift, max_residual, min_points
        Detector thresholds; None takes ``DETECTOR_DEFAULTS``.
    start : int
        Only windows that begin at k >= start are considered (the exponent estimators pass the
        embedding window, see `nolds_sc.divergence.assemble_result`).

    Returns
    -------
    (a, b) or None
        Inclusive step range of the chosen window, or None if no window qualifies.
    """
    cfg = dict(DETECTOR_DEFAULTS)
    for key, val in (("min_rise", min_rise), ("max_drift", max_drift),
                     ("max_residual", max_residual), ("min_points", min_points)):
        if val is not None:
            cfg[key] = val
    y = np.array(y, dtype=float)
    if start > 0:
        y[: min(int(start), y.size)] = np.nan
    if y.size < 3:
        return None
    grid = _grid(y.size).astype(np.int64)
    a, b, slope, rise, residual, drift = _kernels.window_scan(
        y, grid, int(cfg["min_points"]), float(cfg["min_rise"]), float(cfg["max_residual"]))
    ok = drift <= cfg["max_drift"]  # the scan returns only windows that passed the other tests
    if not ok.any():
        return None
    a, b, drift = a[ok], b[ok], drift[ok]
    score = (b - a) * (1.0 - drift / cfg["max_drift"])
    best = np.lexsort((drift, -score))[0]  # highest score, then the straighter window
    return int(a[best]), int(b[best])


def window_sensitivity(y, a: int, b: int, *, fraction: float = 0.1):
    """Slopes of y over [a +- s, b +- s] with s = max(1, round(fraction * (b - a))).

    Windows that leave the curve or have fewer than 3 points are skipped. Returns an array.
    """
    y = np.asarray(y, float)
    s = max(1, int(round(fraction * (b - a))))
    slopes = []
    for da in (-s, 0, s):
        for db in (-s, 0, s):
            a2, b2 = a + da, b + db
            if a2 < 0 or b2 >= y.size or b2 - a2 < 2:
                continue
            seg = y[a2 : b2 + 1]
            if not np.all(np.isfinite(seg)):
                continue
            slopes.append(linear_fit(np.arange(a2, b2 + 1), seg)[0])
    return np.asarray(slopes, float)


def _boot_weights(n_boot, n_blocks, rng):
    """How often each block is drawn in each of n_boot resamples (with replacement)."""
    picks = rng.integers(0, n_blocks, size=(n_boot, n_blocks))
    weights = np.zeros((n_boot, n_blocks))
    np.add.at(weights, (np.repeat(np.arange(n_boot), n_blocks), picks.ravel()), 1.0)
    return weights


def _slopes_of_rows(curves, k):
    curves = curves[np.all(np.isfinite(curves), axis=1)]
    dk = k - k.mean()
    return (curves - curves.mean(axis=1, keepdims=True)) @ dk / (dk @ dk)


class MeanBlocks:
    """Per-block sums and counts of ln d(k): the mean curve and its block bootstrap.

    Blocks are contiguous in time (longer than the Theiler window), so resampling them keeps
    the correlation between neighbouring reference points.
    """

    aggregate = "mean"

    def __init__(self, sums, counts):
        self.sums = sums
        self.counts = counts
        self.n_blocks = sums.shape[0]

    def curve(self):
        c = self.counts.sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            y = self.sums.sum(axis=0) / c
        y[c == 0] = np.nan
        return y, c

    def bootstrap(self, a, b, *, n_boot, rng):
        """Slopes over [a, b] of the mean curves of `n_boot` block resamples."""
        w = _boot_weights(n_boot, self.n_blocks, rng)
        with np.errstate(invalid="ignore", divide="ignore"):
            curves = (w @ self.sums[:, a : b + 1]) / (w @ self.counts[:, a : b + 1])
        return _slopes_of_rows(curves, np.arange(a, b + 1, dtype=float))


class MedianBlocks:
    """Per-block histograms of ln d(k): the median curve and its block bootstrap.

    `hist` has shape (n_blocks, n_bins, n_steps): bins of width `width` nats from `lo`; the
    median is interpolated inside its bin.
    """

    aggregate = "median"

    def __init__(self, hist, lo, width):
        self.hist = hist
        self.lo = float(lo)
        self.width = float(width)
        self.n_blocks = hist.shape[0]

    def curve(self):
        pooled = np.ascontiguousarray(self.hist.sum(axis=0, dtype=np.int64).T)  # (steps, bins)
        y = _kernels.histogram_medians(pooled.astype(np.float64), self.lo, self.width)
        return y, pooled.sum(axis=1)

    def bootstrap(self, a, b, *, n_boot, rng, chunk=64):
        """Slopes over [a, b] of the median curves of `n_boot` block resamples.

        Works through the fit range `chunk` steps at a time, so that no float copy of the whole
        histogram slice is made (it was the largest allocation: blocks x steps x bins doubles).
        Counts and resampling weights are integers, so the pooled histograms are exact.
        """
        w = _boot_weights(n_boot, self.n_blocks, rng)
        nb, nbins, _ = self.hist.shape
        L = b - a + 1
        curves = np.empty((n_boot, L))
        for j in range(0, L, chunk):
            part = self.hist[:, :, a + j : min(a + j + chunk, b + 1)]
            h = np.ascontiguousarray(part.transpose(0, 2, 1), dtype=np.float64)  # (nb, l, bins)
            n_steps = h.shape[1]
            pooled = (w @ h.reshape(nb, n_steps * nbins)).reshape(n_boot * n_steps, nbins)
            curves[:, j : j + n_steps] = _kernels.histogram_medians(
                pooled, self.lo, self.width).reshape(n_boot, n_steps)
        return _slopes_of_rows(curves, np.arange(a, b + 1, dtype=float))


@renamed_keywords(window="window_slopes")
def combine_interval(slope: float, boot, window_slopes) -> tuple[float, float]:
    """95 % interval around `slope` (same units as the inputs).

    The half-width on each side is the quadrature sum of the bootstrap half-width (2.5 / 97.5 %
    percentiles) and the fit-window half-width (the range of the sensitivity slopes). `boot`
    are the bootstrap slopes (fewer than 10 add no bootstrap term), `window_slopes` the slopes
    of `window_sensitivity` (none add no window term; schema 1 called it ``window``). (NaN,
    NaN) when `slope` is not finite.
    """
    boot = np.asarray(boot, float)
    window = np.asarray(window_slopes, float)
    if not np.isfinite(slope):
        return float("nan"), float("nan")
    b_lo, b_hi = (np.percentile(boot, [2.5, 97.5]) if boot.size >= 10 else (slope, slope))
    w_lo, w_hi = (window.min(), window.max()) if window.size else (slope, slope)
    lo = slope - np.hypot(max(slope - b_lo, 0.0), max(slope - w_lo, 0.0))
    hi = slope + np.hypot(max(b_hi - slope, 0.0), max(w_hi - slope, 0.0))
    return float(lo), float(hi)

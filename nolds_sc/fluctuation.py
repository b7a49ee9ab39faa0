"""Long-range correlation: the Hurst exponent by rescaled range and detrended fluctuation analysis.

hurst_rs          Hurst exponent from (R/S)_n with the Anis-Lloyd-Peters correction
dfa               DFA exponent alpha of order 1 or 2 (Peng et al. 1994)
expected_rs       Anis-Lloyd-Peters expected (R/S)_n of white noise (Weron 2002, eq. 5)
scale_grid        the default window sizes: integers spaced by 2^(1/4) between two bounds
hurst_min_length, dfa_min_length   fewest samples each accepts with the default scales
plot_fluctuation  log F(n) (or corrected R/S) against log n, fitted range and line
HurstResult, DFAResult, CrossoverWarning

Both estimators compute a fluctuation function on window sizes n (samples), fit a straight
line to its logarithm against ln n over a fit range, and report the slope, the curve, the fit
and a 95 % interval.

* R/S: the record is cut into floor(N / n) non-overlapping windows; in each, R is the range of
  the cumulated deviations from the window mean and S its standard deviation (ddof 1); (R/S)_n
  is their mean. With the Anis-Lloyd-Peters correction the fitted curve is
  ln (R/S)_n - ln E(R/S)_n and H = 0.5 + its slope, which removes the small-n bias of R/S for
  white noise (Weron 2002). Without it, H is the slope of ln (R/S)_n.
* DFA: the profile Y = cumsum(x - mean) is cut into windows of n samples (half-overlapping by
  default, as nolds: starts 0, n/2, n, ... < N - n; or non-overlapping), a polynomial of degree
  `order` is removed from each, and F(n) = sqrt(mean over windows of the mean squared
  residual). fGn with Hurst exponent H gives alpha = H; white noise 0.5; a random walk 1.5.

Automatic fit range. The default window sizes run from a lower bound below which the
estimator is biased to N / 10 (larger windows leave fewer than 10 per record; Hardstone et al.
2012 advise N / 10 for DFA). The lower bounds (`FIT_MIN`) were measured on exact fGn with
H = 0.3, 0.5, 0.8 at N = 2^16 (8 seeds): the local slope of DFA-1 is within 0.025 of H from
n = 16 on (0.01 from 32), DFA-2 from n = 32 (0.01 from 64). Corrected R/S converges slowly for
persistent series: at H = 0.8 its local slope is 0.67 at n = 16, 0.73 at 64 and 0.76 at 256
(Weron 2002 reports the same downward bias), so its fit starts at n = 64 and the fit still
under-estimates H = 0.8 by about 0.04 at N = 2^16: the default analysis subtracts that bias,
measured on exact fGn (`nolds_sc.rs_bias`); DFA needs no such term.
The curve itself is computed
from smaller n and shown. If the slopes of the lower and upper halves of the fit range differ by
more than twice their jackknife standard error and by more than 0.05, the result warns of a
crossover (CrossoverWarning) and reports both; pass `fit_range` to fit one side.

Interval. A delete-one-block jackknife: the record is cut into G = 10 contiguous blocks; for
each block, the windows that overlap it are left out at every scale (so that overlapping
neighbours do not carry the deleted data), the fluctuation function is recomputed from the
remaining windows and the line refitted. The jackknife standard error
sqrt((G-1)/G sum (h_b - h_mean)^2) accounts for the correlation between scales (they share the
data) and between neighbouring windows; the 95 % interval is the estimate +- the quadrature sum
of t(0.975, G-1) times it and the spread of the slopes with either end of the fit range moved
by one scale. R/S (default scales and fit range, corrected) subtracts its bias on fGn (above)
from the estimate and the interval (`nolds_sc.rs_bias`; `fgn_bias="widen"` only widens the
interval on the side of the truth). Coverage on 30 seeded fGn records of 2^14 samples per H
(benchmarks/bench_toolbox.py coverage, rscoverage): DFA-1 and DFA-2 0.93 at H = 0.3, 0.5 and
0.8; R/S 0.90, 0.87 and 0.90 (the fit alone 0.77, 0.93 and 0.67; widened 1.00, 0.93, 0.90).
Deleting only the windows centred in the block gave
0.87-0.90 for DFA.

References
----------
H. E. Hurst, Long-term storage capacity of reservoirs, Trans. Am. Soc. Civ. Eng. 116 (1951).
A. A. Anis, E. H. Lloyd, The expected value of the adjusted rescaled Hurst range of independent
normal summands, Biometrika 63 (1976) 111-116.
E. E. Peters, Fractal Market Analysis (1994).
R. Weron, Estimating long-range dependence: finite sample properties and confidence intervals,
Physica A 312 (2002) 285-299.
C.-K. Peng et al., Mosaic organization of DNA nucleotides, Phys. Rev. E 49 (1994) 1685-1689.
J. W. Kantelhardt et al., Detecting long-range correlations with detrended fluctuation
analysis, Physica A 295 (2001) 441-454.
R. Hardstone et al., Detrended fluctuation analysis: a scale-free view on neuronal
oscillations, Front. Physiol. 3 (2012) 450.
"""
from __future__ import annotations

import math
import warnings as _warnings

import numpy as np

from ._kernels import fluctuation as _kf
from ._validation import as_series, check_int, check_min_length
from .results_fluctuation import CrossoverWarning, DFAResult, HurstResult
from .rs_bias import rs_bias, widen_for_bias

__all__ = [
    "hurst_rs",
    "dfa",
    "expected_rs",
    "scale_grid",
    "hurst_min_length",
    "dfa_min_length",
    "plot_fluctuation",
    "HurstResult",
    "DFAResult",
    "CrossoverWarning",
    "FIT_MIN",
    "N_BLOCKS",
]

#: Smallest window of the default fit range (samples), per method; see the module notes.
FIT_MIN = {"rs": 64, "dfa1": 16, "dfa2": 32}
#: Blocks of the jackknife interval.
N_BLOCKS = 10
_T975 = 2.2621571627409915  # t quantile, 9 degrees of freedom


def expected_rs(n: int) -> float:
    """Anis-Lloyd-Peters expected (R/S)_n of i.i.d. normal data (Weron 2002, eq. 5).

    ((n - 1/2) / n) * Gamma((n-1)/2) / (sqrt(pi) Gamma(n/2)) * sum_{i=1}^{n-1} sqrt((n-i)/i),
    with the Gamma ratio replaced by 1 / sqrt(n pi / 2) for n > 340 (where Gamma overflows), as
    Weron does.
    """
    n = int(n)
    i = np.arange(1, n)
    back = float(np.sum(np.sqrt((n - i) / i)))
    if n <= 340:
        middle = math.gamma((n - 1) * 0.5) / math.sqrt(math.pi) / math.gamma(n * 0.5)
    else:
        middle = 1.0 / math.sqrt(n * math.pi * 0.5)
    return (n - 0.5) / n * middle * back


def scale_grid(lo: int, hi: int, *, per_octave: int = 4) -> np.ndarray:
    """Distinct integers from `lo` to `hi` spaced by about 2^(1/per_octave)."""
    lo = check_int(lo, "lo", minimum=2)
    hi = check_int(hi, "hi", minimum=lo)
    k = max(1, int(math.ceil(per_octave * math.log2(hi / lo))))
    return np.unique(np.round(np.geomspace(lo, hi, k + 1)).astype(np.int64))


def _fit_min(method, order=1):
    return FIT_MIN["rs"] if method == "rs" else FIT_MIN[f"dfa{order}"]


def hurst_min_length() -> int:
    """Fewest samples `hurst_rs` accepts with the default scales: the fit range [64, N/10] must
    span a factor 4 (2,560)."""
    return 40 * FIT_MIN["rs"]


def dfa_min_length(order: int = 1) -> int:
    """Fewest samples `dfa` accepts with the default scales (fit range [n_min, N/10] spanning a
    factor 4): 640 for order 1, 1,280 for order 2."""
    order = check_int(order, "order", minimum=1, maximum=2)
    return 40 * FIT_MIN[f"dfa{order}"]


def _line(lx, ly):
    xm = lx.mean()
    dx = lx - xm
    sxx = float(dx @ dx)
    slope = float(dx @ (ly - ly.mean())) / sxx
    return slope, float(ly.mean() - slope * xm)


def _scales_and_range(n_samples, scales, fit_range, method, order, curve_min):
    auto = scales is None
    if auto:
        lo_fit = _fit_min(method, order)
        hi_fit = n_samples // 10
        what = f"{'R/S' if method == 'rs' else f'DFA-{order}'} with the default scales"
        check_min_length(n_samples, 40 * lo_fit, what + f" (fit range [{lo_fit}, N/10])",
                         "give shorter scales explicitly, or use a longer record")
        scales = scale_grid(curve_min, n_samples // 4)
    else:
        raw = np.asarray(scales, dtype=float).reshape(-1)
        if raw.size and not np.all(np.isfinite(raw) & (raw == np.round(raw))):
            raise ValueError(f"scales must be whole numbers of samples, got {raw.tolist()}; "
                             "round them (for example np.unique(np.round(scales)))")
        scales = np.unique(raw.astype(np.int64))
        if scales.size < 2:
            raise ValueError(f"need at least two distinct scales, got {scales.tolist()}")
        if scales[0] < curve_min:
            raise ValueError(f"scales must be at least {curve_min} samples ({'R/S' if method == 'rs' else f'DFA-{order}'}), "
                             f"got {int(scales[0])}; drop the smaller ones")
        if scales[-1] >= n_samples:
            raise ValueError(f"the largest scale {int(scales[-1])} must be below the series "
                             f"length {n_samples}; drop it")
    if fit_range is None:
        if auto:
            lo_fit, hi_fit = _fit_min(method, order), n_samples // 10
        else:
            lo_fit, hi_fit = int(scales[0]), int(scales[-1])
        chosen = "auto"
    else:
        try:
            lo_fit, hi_fit = (check_int(v, "fit_range") for v in fit_range)
        except (TypeError, ValueError):
            raise ValueError(f"fit_range must be two integers (smallest, largest window in "
                             f"samples), got {fit_range!r}") from None
        if not 0 < lo_fit < hi_fit:
            raise ValueError(f"fit_range must satisfy 0 < smallest < largest, got {fit_range!r}")
        chosen = "user"
    inside = (scales >= lo_fit) & (scales <= hi_fit)
    if inside.sum() < 2:
        raise ValueError(f"the fit range [{lo_fit}, {hi_fit}] holds {int(inside.sum())} of the "
                         f"scales {scales.tolist()}; widen fit_range or give more scales")
    return scales, inside, chosen


def _jackknife_fit(lx, tot_num, tot_den, num, den, inside, transform):
    """Slope of transform(tot_num / tot_den) on ln n over `inside`, and its G leave-one-block-out
    values; num, den (n_scales, G): the sums leaving with each block (`_block_sums`)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        tot = transform(tot_num / tot_den)
    ok = inside & np.isfinite(tot)
    slope, intercept = _line(lx[ok], tot[ok])
    jk = np.empty(num.shape[1])
    for b in range(num.shape[1]):
        with np.errstate(invalid="ignore", divide="ignore"):
            yb = transform((tot_num - num[:, b]) / (tot_den - den[:, b]))
        okb = ok & np.isfinite(yb)
        jk[b] = _line(lx[okb], yb[okb])[0] if okb.sum() >= 2 else np.nan
    g = np.isfinite(jk).sum()
    se = float(np.sqrt((g - 1) / g * np.nansum((jk - np.nanmean(jk)) ** 2))) if g >= 2 else np.nan
    return tot, slope, intercept, jk, se


def _window_slopes(lx, y, inside):
    """Slopes over the fit range with each end moved by one scale (inward or outward)."""
    ok = np.flatnonzero(np.isfinite(y))
    idx = np.flatnonzero(inside & np.isfinite(y))
    out = []
    if idx.size < 2:
        return np.asarray(out)
    a0 = int(np.searchsorted(ok, idx[0]))
    b0 = int(np.searchsorted(ok, idx[-1]))
    for da in (-1, 0, 1):
        for db in (-1, 0, 1):
            a, b = a0 + da, b0 + db
            if a < 0 or b >= ok.size or b - a < 2:
                continue
            sel = ok[a : b + 1]
            out.append(_line(lx[sel], y[sel])[0])
    return np.asarray(out)


def _interval(est, se, window):
    """est +- the quadrature sum of t(0.975, G-1) * jackknife SE and the fit-window spread."""
    if not np.isfinite(se):
        return float("nan"), float("nan")
    w_lo = max(est - window.min(), 0.0) if window.size else 0.0
    w_hi = max(window.max() - est, 0.0) if window.size else 0.0
    return est - math.hypot(_T975 * se, w_lo), est + math.hypot(_T975 * se, w_hi)


def _fit_info(lx, y, inside, slope, intercept, se, jk_halves, chosen, scales):
    ok = inside & np.isfinite(y)
    resid = y[ok] - (intercept + slope * lx[ok])
    syy = float(((y[ok] - y[ok].mean()) ** 2).sum())
    r2 = 1.0 - float(resid @ resid) / syy if syy > 0 else float("nan")
    return dict(fit_range=[int(scales[ok][0]), int(scales[ok][-1])], n_scales=int(ok.sum()),
                slope=slope, intercept=intercept, r2=r2, se=se, halves=list(jk_halves),
                chosen=chosen)


def _halves(lx, y, inside, tot_num, tot_den, num, den, transform, shift=0.0):
    """Slopes (and jackknife SEs) of the lower and upper halves (in ln n) of the fit range."""
    ok = np.flatnonzero(inside & np.isfinite(y))
    if ok.size < 6:
        return None
    mid = 0.5 * (lx[ok[0]] + lx[ok[-1]])
    out = []
    for part in (ok[lx[ok] <= mid], ok[lx[ok] >= mid]):
        m = np.zeros_like(inside)
        m[part] = True
        _, s, _, _, se = _jackknife_fit(lx, tot_num, tot_den, num, den, m, transform)
        out.append((s + shift, se))
    return out


def _crossover(halves, msgs):
    if halves is None:
        return [float("nan"), float("nan")]
    (s1, e1), (s2, e2) = halves
    if abs(s2 - s1) > max(0.05, 2.0 * math.hypot(e1, e2)):
        msgs.append(f"the exponent changes inside the fit range: {s1:.3f} on its lower half, "
                    f"{s2:.3f} on its upper half (a crossover); pass fit_range to fit one side")
        _warnings.warn(msgs[-1], CrossoverWarning, stacklevel=3)
    return [s1, s2]


def _block_sums(starts, n, values, n_samples):
    """Per block b, the sum and number of the window values that leave the jackknife when b is
    deleted: every window that overlaps block b (windows straddling two blocks leave with
    either, so overlapping neighbours of a deleted block do not carry its data)."""
    G = N_BLOCKS
    first = (starts * G) // n_samples
    last = np.minimum(((starts + n - 1) * G) // n_samples, G - 1)
    s = np.zeros(G + 1)
    c = np.zeros(G + 1)
    np.add.at(s, first, values)
    np.add.at(s, last + 1, -values)
    np.add.at(c, first, 1.0)
    np.add.at(c, last + 1, -1.0)
    return np.cumsum(s)[:G], np.cumsum(c)[:G]


#: how hurst_rs's default analysis treats the bias of corrected R/S on fGn (nolds_sc.rs_bias)
FGN_BIAS_MODES = ("subtract", "widen", "none")


def hurst_rs(x, *, scales=None, fit_range=None, corrected: bool = True,
             fgn_bias: str = "subtract") -> HurstResult:
    """Hurst exponent by rescaled range (R/S) -> HurstResult.

    Parameters
    ----------
    x : array_like, shape (n,)
        The increments (a noise-like series; for a walk, pass its differences).
    scales : array_like of int or None
        Window sizes n in samples (default: 2^(1/4)-spaced from 8 to N/4).
    fit_range : (int, int) or None
        Smallest and largest n fitted (default: [64, N/10]; with explicit `scales`: all of
        them).
    corrected : bool
        Anis-Lloyd-Peters correction (H = 0.5 + slope of ln (R/S)_n - ln E(R/S)_n).
    fgn_bias : {"subtract", "widen", "none"}
        What the default analysis (default scales and fit range, corrected) does with the
        bias b of corrected R/S on fGn at this length (`nolds_sc.rs_bias`): "subtract" (the
        default) reports H = slope + 0.5 - b with the interval moved by -b; "widen" keeps the
        fitted value and widens the interval by b on the side of the truth; "none" reports the
        fit alone. With scales or a fit range of one's own, or uncorrected, no term in any mode.

    Returns
    -------
    HurstResult
        `params["fgn_bias_value"]` is b (NaN where no term applies), `params["hurst_fitted"]` the
        value before it (slope + 0.5, what `fit` and the plotted line describe).

    Notes
    -----
    With ``scales=nvals, fit_range=None, corrected=True`` the value equals nolds'
    ``hurst_rs(x, nvals=nvals, fit="poly", corrected=True, unbiased=True)`` (tests: 1e-10):
    explicit scales add no bias term.
    """
    if fgn_bias not in FGN_BIAS_MODES:
        raise ValueError(f"fgn_bias must be one of {', '.join(FGN_BIAS_MODES)}, got {fgn_bias!r}")
    x = as_series(x)
    if np.ptp(x) == 0:
        raise ValueError("the series is constant: its Hurst exponent is undefined; check the column")
    scales_rule = "auto" if scales is None else "user"
    scales, inside, chosen = _scales_and_range(x.size, scales, fit_range, "rs", 1, 8 if scales is None else 2)
    G = N_BLOCKS
    num = np.zeros((scales.size, G))
    den = np.zeros((scales.size, G))
    tot_num = np.zeros(scales.size)
    tot_den = np.zeros(scales.size)
    n_windows = np.zeros(scales.size, np.int64)
    for k, n in enumerate(scales):
        m = x.size // int(n)
        v = _kf.rs_windows(x, int(n), m)
        good = np.isfinite(v)
        tot_num[k], tot_den[k] = v[good].sum(), good.sum()
        num[k], den[k] = _block_sums((np.arange(m) * n)[good], int(n), v[good], x.size)
        n_windows[k] = int(good.sum())
    lx = np.log(scales.astype(float))
    expected = np.log([expected_rs(int(n)) for n in scales]) if corrected else np.zeros(scales.size)

    def transform(v):
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.log(v) - expected

    y, slope, intercept, jk, se = _jackknife_fit(lx, tot_num, tot_den, num, den, inside, transform)
    msgs = []
    shift = 0.5 if corrected else 0.0
    halves = _crossover(_halves(lx, y, inside, tot_num, tot_den, num, den, transform, shift), msgs)
    fit = _fit_info(lx, y, inside, slope, intercept, se, halves, chosen, scales)
    fitted = slope + shift
    fit["window_slopes"] = (_window_slopes(lx, y, inside) + shift).tolist()
    lo, hi = _interval(fitted, se, np.asarray(fit["window_slopes"]))
    interval = "jackknife over 10 blocks (t, 9 dof) + fit-window spread"
    h, bias, jk = fitted, float("nan"), jk + shift
    if corrected and scales_rule == "auto" and chosen == "auto" and fgn_bias != "none":
        # the bias of the default analysis on fGn (nolds_sc.rs_bias)
        if fgn_bias == "subtract":
            bias = rs_bias(fitted, int(x.size))
            if math.isfinite(bias):
                h, lo, hi, jk = fitted - bias, lo - bias, hi - bias, jk - bias
            interval += ", moved by the bias of corrected R/S on fGn (nolds_sc.rs_bias)"
        else:
            lo, hi, bias = widen_for_bias(fitted, lo, hi, int(x.size))
            interval += " + the bias of corrected R/S on fGn (nolds_sc.rs_bias)"
    return HurstResult(
        hurst=h, ci95=(lo, hi), scales=scales, log_scales=lx,
        log_fluctuation=y, expected=expected, n_windows=n_windows, fit=fit, jackknife=jk,
        params=dict(corrected=bool(corrected), correction="anis-lloyd-peters" if corrected else "none",
                    scales=scales_rule, n_samples=int(x.size), blocks=G, interval=interval,
                    fgn_bias=fgn_bias, fgn_bias_value=bias, hurst_fitted=fitted),
        warnings=tuple(msgs))


def dfa(x, *, order: int = 1, scales=None, fit_range=None, overlap: bool = True) -> DFAResult:
    """Detrended fluctuation analysis of order 1 or 2 -> DFAResult.

    Parameters
    ----------
    x : array_like, shape (n,)
        The series (its profile, the cumulative sum of x - mean, is analysed).
    order : {1, 2}
        Degree of the polynomial trend removed in each window (DFA-1, DFA-2).
    scales : array_like of int or None
        Window sizes n in samples (default: 2^(1/4)-spaced from order + 3 to N/4).
    fit_range : (int, int) or None
        Smallest and largest n fitted (default [16, N/10] for DFA-1, [32, N/10] for DFA-2;
        with explicit `scales`: all of them).
    overlap : bool
        Half-overlapping windows (starts 0, n/2, n, ... < N - n, as nolds) or non-overlapping
        ones (starts 0, n, 2n, ... while a whole window fits).

    Returns
    -------
    DFAResult

    Notes
    -----
    With ``scales=nvals, order, overlap`` equal, the value equals nolds'
    ``dfa(x, nvals=nvals, order=order, overlap=overlap, fit_trend="poly", fit_exp="poly")``
    (tests: 1e-10).
    """
    x = as_series(x)
    order = check_int(order, "order", minimum=1, maximum=2)
    if np.ptp(x) == 0:
        raise ValueError("the series is constant: its fluctuation function is zero; check the column")
    scales_rule = "auto" if scales is None else "user"
    scales, inside, chosen = _scales_and_range(x.size, scales, fit_range, "dfa", order, order + 2)
    profile = np.cumsum(x - np.mean(x))
    G = N_BLOCKS
    num = np.zeros((scales.size, G))
    den = np.zeros((scales.size, G))
    tot_num = np.zeros(scales.size)
    tot_den = np.zeros(scales.size)
    n_windows = np.zeros(scales.size, np.int64)
    for k, n in enumerate(scales):
        n = int(n)
        starts = (np.arange(0, x.size - n, n // 2) if overlap
                  else np.arange(x.size // n) * n).astype(np.int64)
        f2 = _kf.dfa_windows(profile, n, starts, order)
        tot_num[k], tot_den[k] = f2.sum(), f2.size
        num[k], den[k] = _block_sums(starts, n, f2, x.size)
        n_windows[k] = starts.size
    lx = np.log(scales.astype(float))

    def transform(v):
        with np.errstate(divide="ignore", invalid="ignore"):
            return 0.5 * np.log(np.where(v > 0, v, np.nan))

    y, slope, intercept, jk, se = _jackknife_fit(lx, tot_num, tot_den, num, den, inside, transform)
    msgs = []
    halves = _crossover(_halves(lx, y, inside, tot_num, tot_den, num, den, transform), msgs)
    fit = _fit_info(lx, y, inside, slope, intercept, se, halves, chosen, scales)
    fit["window_slopes"] = _window_slopes(lx, y, inside).tolist()
    return DFAResult(
        alpha=slope, ci95=_interval(slope, se, np.asarray(fit["window_slopes"])), scales=scales,
        log_scales=lx, log_fluctuation=y, n_windows=n_windows, fit=fit, jackknife=jk,
        params=dict(order=order, overlap=bool(overlap),
                    scales=scales_rule,
                    n_samples=int(x.size), blocks=G, interval="jackknife over 10 blocks (t, 9 dof) + fit-window spread"),
        warnings=tuple(msgs))


def plot_fluctuation(result, ax=None):
    """The fluctuation function against ln n with the fitted range and line. Returns the Axes.

    `result` is a `HurstResult` (`hurst_rs`) or a `DFAResult` (`dfa`); `ax` the matplotlib Axes
    to draw on (None makes a new 7 x 4.5 inch figure).
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7.0, 4.5), layout="constrained")
    is_rs = isinstance(result, HurstResult)
    lx = np.asarray(result.log_scales)
    y = np.asarray(result.log_fluctuation)
    a, b = result.fit["fit_range"]
    sel = (np.asarray(result.scales) >= a) & (np.asarray(result.scales) <= b)
    ax.plot(lx, y, "o", color="0.6", label="all scales")
    ax.plot(lx[sel], y[sel], "o", color="C0", label=f"fitted: n = {a}..{b}")
    xs = lx[sel][[0, -1]]
    est = result.hurst if is_rs else result.alpha
    lo, hi = result.ci95
    label = f"{'H' if is_rs else 'alpha'} = {est:.3f} [{lo:.3f}, {hi:.3f}]"
    b = result.params.get("fgn_bias_value", float("nan")) if is_rs else float("nan")
    if math.isfinite(b) and result.params.get("fgn_bias") == "subtract":
        label += f"\n(line: slope + 0.5 = {result.params['hurst_fitted']:.3f}, fGn bias {b:+.3f} subtracted)"
    ax.plot(xs, result.fit["intercept"] + result.fit["slope"] * xs, "-", color="C3", label=label)
    ax.set_xlabel("ln n (window size in samples)")
    if is_rs:
        ax.set_ylabel("ln (R/S)_n - ln E(R/S)_n" if result.params["corrected"] else "ln (R/S)_n")
        ax.set_title("rescaled range (Anis-Lloyd-Peters corrected)" if result.params["corrected"]
                     else "rescaled range")
    else:
        ax.set_ylabel("ln F(n)")
        ax.set_title(f"DFA-{result.params['order']}")
    ax.legend()
    return ax

"""Largest Lyapunov exponent by the method of Rosenstein, Collins & De Luca (1993).

lyap_rosenstein           exponent, divergence curve, automatic fit range, interval, warnings
rosenstein_min_length     the shortest series lyap_rosenstein accepts for given parameters
refit_rosenstein          a new result from the same curve with another fit range
smooth_trajectory         median cosine of successive steps (decides subsample="auto")

Algorithm. Delay-embed the series; for every reference vector i find its nearest neighbour j
with |i - j| > theiler (both among the first M - max_steps vectors, so that every pair can be
followed for max_steps steps); follow both for k = 0..max_steps steps and average ln ||X[i+k] -
X[j+k]|| over the pairs. On a smooth (flow) record the neighbour is followed from the
sub-sample time j + s of its closest approach instead (X[j+k+s] interpolated between samples). The curve rises with slope lambda (nats per sample) in its scaling
region, which `nolds_sc.fit.find_scaling_region` locates. The interval combines a block
bootstrap over the reference points (contiguous blocks, so correlated references are resampled
together) and the sensitivity of the slope to moving the ends of the fit window.

When the curve has no scaling region the exponent is NaN, never a slope of something else; the
`divergence` field says what the curve shows instead (bounded, immediate, non-exponential).
"""
from __future__ import annotations

import dataclasses

import numpy as np

from . import _kernels
from .calibration import NOISE_WARN, record_noise
from ._validation import (as_rng, check_int, check_positive,
                          check_tau, n_channels, tau_param, tau_span)
from .embed import embed_record
from .curve_windows import (MAX_AUTO_STEPS, MIN_REFERENCES, auto_steps_cap,  # noqa: F401
                            check_fit_range, curve_min_length, default_windows, fit_windows,
                            follow_until_saturated)
from .divergence import assemble_result, bounded_min_steps, saturation_level, still_rising
from .verdicts import short_record, stalled, too_short_for_windows
from .fit import MeanBlocks, MedianBlocks
from .neighbors import metric_code, nearest_theiler
from .renames import take_renamed
from .results import LyapunovResult
from .theiler import decorrelation_time

__all__ = ["lyap_rosenstein", "rosenstein_min_length", "refit_rosenstein", "smooth_trajectory",
           "reference_stride", "MIN_REFERENCES", "SMOOTH_MIN", "PAIR_STEP_BUDGET"]

#: aggregate="auto" takes the median from this many reference points per Theiler window on.
MEDIAN_MIN_INDEPENDENT = 500
#: subsample="auto" follows neighbours from their closest approach when the median cosine of
#: successive steps of the delay vectors is at least this (finely sampled flows: 0.97-1.00).
SMOOTH_MIN = 0.8


def rosenstein_min_length(*, dim: int, tau: int, theiler: int, max_steps: int) -> int:
    """Shortest series `lyap_rosenstein` accepts: (dim-1)*tau + max_steps + 2*(theiler+1) + MIN_REFERENCES."""
    return curve_min_length(dim=dim, tau=tau, theiler=theiler, max_steps=max_steps)


#: Bins of the ln d histograms behind the median curve, and their memory budget.
MEDIAN_BINS = 400
_HIST_BYTES = 256 * 2**20
#: Most pair-steps (reference points x steps k) one curve follows. A longer curve on a longer
#: record follows every s-th reference point only, s = ceil(n_ref * max_steps / budget), spread
#: evenly through the record (as Kantz's n_references are), so that the automatic max_steps
#: search on a curve that never saturates costs at most this per doubling instead of growing with
#: N x 20,000 steps. No record of the validation corpus (at most 10^5 samples, 20,000 steps:
#: at most 1.6x10^9 pair-steps) reaches it.
PAIR_STEP_BUDGET = 2_000_000_000


def _log_range(points, nn_dist, metric):
    """(lo, width) of the ln d histogram: from below the smallest neighbour distance to above
    the diameter of the point cloud."""
    span = points.max(axis=0) - points.min(axis=0)
    diam = float(np.sqrt((span**2).sum()) if metric == _kernels.EUCLIDEAN else span.max())
    d0 = nn_dist[np.isfinite(nn_dist) & (nn_dist > 0)]
    dmin = float(d0.min()) if d0.size else diam * 1e-12
    lo = np.log(dmin) - 2.0
    hi = np.log(max(diam, dmin)) + 0.5
    return lo, (hi - lo) / MEDIAN_BINS


def smooth_trajectory(points, *, max_rows=20_001) -> float:
    """Median cosine of the angle between successive steps X[i+1] - X[i] and X[i+2] - X[i+1] of
    the rows X of `points` (the delay vectors, in time order; over the first `max_rows` rows):
    near 1 for a finely sampled flow, at or below 0 for maps and noise (0 when no two
    successive steps have a length)."""
    d = np.diff(points[:max_rows], axis=0)
    num = (d[1:] * d[:-1]).sum(axis=1)
    den = np.sqrt((d[1:] ** 2).sum(axis=1) * (d[:-1] ** 2).sum(axis=1))
    ok = den > 0
    return float(np.median(num[ok] / den[ok])) if ok.any() else 0.0


def reference_stride(n_references: int, *, max_steps: int) -> int:
    """Every how many of `n_references` candidate reference points a curve of `max_steps`
    steps follows (1: all of them; see PAIR_STEP_BUDGET)."""
    return max(1, -(-n_references * max_steps // PAIR_STEP_BUDGET))


def _divergence(points, theiler, max_steps, metric, aggregate, subsample, xs, tau, row0=0,
                n_blocks_max=64, k_first=0, stride=None):
    """Neighbour search and per-block statistics (MeanBlocks or MedianBlocks) for max_steps.

    xs: the scalar series with points[r, c] = xs[row0 + r + c * tau], or empty. Only the steps
    k >= k_first of the curve are computed (the earlier ones come out NaN). Every `stride`-th
    reference point is followed (None: `reference_stride`). Returns (references followed,
    blocks, nearest neighbours of all candidates, stride)."""
    m = points.shape[0]
    n_ref = m - max_steps
    ref = points[:n_ref]
    nn, dist = nearest_theiler(ref, theiler, metric)
    stride = reference_stride(n_ref, max_steps=max_steps) if stride is None else stride
    followed = n_ref
    if stride > 1:
        keep = np.zeros(n_ref, bool)
        keep[::stride] = True
        nn, nn_all = np.where(keep, nn, -1), nn
        followed = int(keep.sum())
    else:
        nn_all = nn
    if subsample:
        base, frac, dist = _kernels.closest_approach(points, nn, theiler, max_steps, metric)
    else:
        base, frac = nn, np.zeros(n_ref)
    n_blocks = int(np.clip(n_ref // (10 * (theiler + 1)), 4, n_blocks_max))
    if aggregate == "median":
        n_blocks = min(n_blocks, max(2, _HIST_BYTES // ((max_steps + 1) * MEDIAN_BINS * 4)))
    n_blocks = min(n_blocks, n_ref)
    # steps k >= k_first only: the pair (i, j + s) at step k is the pair (i + k_first,
    # j + s + k_first) at step k - k_first, so the kernels run on the rows from k_first on
    # (the same numbers as the full run at those steps) and the earlier steps stay empty
    later = points[k_first:]
    if aggregate == "median":
        lo, width = _log_range(points, dist, metric)
        edges = np.linspace(0, n_ref, n_blocks + 1).round().astype(np.int64)
        hist = _kernels.divergence_histograms(later, base, frac, n_ref, max_steps - k_first,
                                              metric, edges, lo, width, MEDIAN_BINS, xs, tau,
                                              row0 + k_first)
        if k_first:
            hist = _pad_steps(hist, k_first)
        return followed, MedianBlocks(hist, lo, width), nn_all, stride
    # the kernel runs over 16 sub-blocks per block (load balance across threads); the bootstrap
    # resamples whole blocks (contiguous in time, longer than the Theiler window)
    sub = 16 if n_ref >= 16 * n_blocks else 1
    edges = np.linspace(0, n_ref, n_blocks * sub + 1).round().astype(np.int64)
    sums, counts = _kernels.divergence_blocks(later, base, frac, n_ref, max_steps - k_first,
                                              metric, edges, xs, tau, row0 + k_first)
    if k_first:
        sums, counts = _pad_steps(sums, k_first), _pad_steps(counts, k_first)
    sums = sums.reshape(n_blocks, sub, -1).sum(axis=1)
    counts = counts.reshape(n_blocks, sub, -1).sum(axis=1)
    return followed, MeanBlocks(sums, counts), nn_all, stride


def _pad_steps(a, k_first):
    """`a` (..., steps) with k_first empty (zero) steps in front."""
    out = np.zeros(a.shape[:-1] + (a.shape[-1] + k_first,), a.dtype)
    out[..., k_first:] = a
    return out


def lyap_rosenstein(x, *, dim: int, tau: int = 1, dt: float = 1.0, theiler: int | None = None,
                    max_steps: int | None = None, fit_range: tuple[int, int] | None = None,
                    metric: str = "euclidean", aggregate: str = "auto", subsample="auto",
                    n_boot: int = 200,
                    random_state=0, detector: dict | None = None,
                    check_halves: bool = True, **deprecated) -> LyapunovResult:
    """Largest Lyapunov exponent of a time series (Rosenstein et al. 1993).

    Parameters
    ----------
    x : array_like, shape (n,) or (n, c)
        The series, sampled every `dt`. With c > 1 columns every channel is delay-embedded with
        `dim` and `tau` and the delay vectors are put side by side.
    dim : int
        Embedding dimension (per channel).
    tau : int or sequence of int
        Delay in samples; with several channels, one delay each may be given.
    dt : float
        Sampling interval in time units; the exponent is reported per time unit (slope / dt).
    theiler : int or None
        Theiler window in samples; None uses `nolds_sc.theiler.default_theiler` (the larger of
        the mean period and the 1/e autocorrelation time), which is safe for flows.
    max_steps : int or None
        Number of steps k the neighbours are followed. None doubles from max(20, 5 * theiler,
        5 mean periods) until the curve saturates or stays flat (at most 20,000 steps or what the
        data allow). A record too short for that start (fewer than about 8 Theiler windows) is
        not an error: the curve is followed as far as the record allows and the result is "not
        determined" (``divergence="short-record"``) with the length that would do. A curve of
        more than `PAIR_STEP_BUDGET` = 2x10^9 pair-steps (reference points x steps; a long
        record followed for thousands of steps) follows every s-th reference point only, spread
        evenly through the record; `params["reference_stride"]` records s (1: all of them).
    fit_range : (int, int) or None
        Inclusive range of k to fit. None lets the scaling-region detector choose.
    metric : {"euclidean", "chebyshev"}
    aggregate : {"auto", "median", "mean"}
        How the ln-distances of the pairs are aggregated at each step (schema 1 called this
        ``statistic``). ``"mean"`` is Rosenstein et
        al.'s definition (and nolds'). ``"median"`` is robust to the pairs that saturate early:
        with the mean, the upper tail of ln d(k) reaches the attractor size long before the
        typical pair does and bends the whole curve (Lorenz x, N = 1e5, dim 5, tau 10: -2.4 %
        averaged over five records, -1.6 to -3.8 %; -5 % in the existing tools), while the
        median moves only once half of the pairs have saturated (+1.0 %, -0.6 to +4.6 %). The
        median is noisier, though: on short records (Lorenz 1e4-2e4) its curve wanders and
        single estimates can be far off; and its slope is not the mean stretching rate once the
        spread of the pairs' finite-time exponents grows along the curve (on the 60 chaotic
        systems of the validation corpus, 4x10^4 noise-free samples: within 10 % of the
        reference on 79 % of the numbers with the median, 95 % with the mean). With 1 %
        measurement noise the median is the better (median error 8.5 % against 14 %). ``"auto"``
        (default) takes the median when the record carries noise (`calibration.record_noise` at
        least ``calibration.NOISE_WARN`` = 1 %) and there are at least `MEDIAN_MIN_INDEPENDENT`
        = 500 reference points per Theiler window length (n_references / (theiler + 1), a count of
        nearly independent pairs), else the mean; and when the mean curve's only straight part
        lies within the embedding window (``"early"``: its upper tail bent it) and there are
        that many references, the median curve is tried and reported if it has a scaling region
        (a warning says so). `params["aggregate"]` records the aggregate of the reported curve.
        The median comes from per-block histograms of ln d (400 bins from below the smallest
        neighbour distance to the diameter of the data). See docs/performance.md for the
        measurements.
    subsample : {"auto", True, False}
        Follow each neighbour from the sub-sample time at which its trajectory passes closest
        to the reference point (cubic interpolation between the samples, shift within one
        sample either way) instead of from the nearest sample. On a sampled flow the nearest
        sample is off the closest point by up to half a step along the flow; that time shift is
        a perturbation along the neutral direction, which the growing part of the separation
        outgrows only at the rate lambda_1 - lambda_2 = lambda_1, so the curve's slope reaches
        lambda late (Rössler at dt = 0.1: -11 % at N = 1e5 from the nearest samples, -8 % from
        the closest approach; Lorenz unchanged, see docs/performance.md). ``"auto"`` (default)
        turns it on for smooth trajectories: median cosine of the angle between successive
        steps of the delay vectors at least `SMOOTH_MIN` = 0.8 (finely sampled flows 0.97-1.00;
        maps and noise at or below 0, where interpolating between samples means nothing);
        `params["subsample"]` records the choice.
    n_boot : int
        Block-bootstrap resamples for the interval.
    random_state : None, int or numpy Generator
        Seeds the bootstrap and the saturation-level sample (the exponent itself is exact).
    detector : dict or None
        Overrides of ``nolds_sc.fit.DETECTOR_DEFAULTS`` (min_rise, max_drift, max_residual,
        min_points).
    check_halves : bool
        Repeat the estimate, over the same fit range, on the first and on the second half of
        the record. The two halves' exponents are reported in `half_exponents`; their
        difference from the full-record value (the dependence on record length: Rosenstein
        estimates on flows converge slowly, from below) widens the interval on that side, and
        a large disagreement between the halves (non-stationarity) is warned about.
    **deprecated
        ``statistic``, the old name of `aggregate` (DeprecationWarning; `nolds_sc.renames`).

    Returns
    -------
    LyapunovResult
        `exponent` in nats per time unit (NaN when no scaling region exists), `ci95`, the
        `curve`, the `fit`, `params` (with ``auto``: the parameters chosen automatically),
        `divergence` and `warnings`.

    Raises
    ------
    ValueError
        Series too short (below `rosenstein_min_length`) for a max_steps, theiler or fit range
        given, NaN/inf in the data, bad parameters.

    Notes
    -----
    The curve of a flow is often steeper over its first time unit or so (the separation turns
    into the unstable direction) and always flattens at the attractor size; the detector keeps
    to the straight part. Noise gives a curve that jumps to saturation in one step: the existing
    tools fit that jump and report 0.14-0.18 per sample; here it is classified "immediate" and
    the exponent is NaN. A flow sampled finely needs a Theiler window of about a mean period.

    References
    ----------
    M. T. Rosenstein, J. J. Collins, C. J. De Luca, "A practical method for calculating largest
    Lyapunov exponents from small data sets", Physica D 65 (1993) 117-134.
    J. Theiler, "Spurious dimension from correlation algorithms applied to limited time-series
    data", Phys. Rev. A 34 (1986) 2427.

    Examples
    --------
    >>> from nolds_sc import datasets, lyap_rosenstein
    >>> x = datasets.henon(10_000, random_state=0)[:, 0]
    >>> res = lyap_rosenstein(x, dim=2, tau=1)
    >>> abs(res.exponent / 0.41922 - 1) < 0.03  # Hénon's 0.41922 (Sprott 2003)
    True
    >>> res.ci95[0] < 0.41922 < res.ci95[1]
    True
    """
    aggregate = take_renamed("lyap_rosenstein", deprecated, {"statistic": "aggregate"},
                             aggregate=(aggregate, "auto"))
    dim = check_int(dim, "dim", minimum=1)
    tau = check_tau(tau, n_channels(x))
    if aggregate not in ("auto", "median", "mean"):
        raise ValueError(f"unknown aggregate {aggregate!r}; use 'auto', 'median' or 'mean'")
    if not (isinstance(subsample, (bool, np.bool_)) or subsample == "auto"):
        raise ValueError(f"unknown subsample {subsample!r}; use 'auto', True or False")
    dt = check_positive(dt, "dt")
    code = metric_code(metric)
    n_boot = check_int(n_boot, "n_boot", minimum=0)
    rng = as_rng(random_state)
    raw, points, first, xs = embed_record(x, dim=dim, tau=tau)
    n = raw.shape[0]
    auto = []
    theiler, steps, min_steps = default_windows(first, n, theiler, max_steps, auto)
    fit_range, steps = check_fit_range(fit_range, steps, max_steps)
    what = (f"dim={dim}, tau={tau}, max_steps={steps}{' (automatic)' if 'max_steps' in auto else ''}, "
            f"theiler={theiler}{' (automatic)' if 'theiler' in auto else ''}")
    steps, too_short = fit_windows(n, points.shape[0], dim=dim, tau=tau, theiler=theiler,
                                   steps=steps, can_cut="max_steps" in auto and fit_range is None,
                                   what=what, fix="use a longer record or lower dim, tau, max_steps or theiler")
    noise, noise_msg = record_noise(raw, theiler)
    fallback = False
    if aggregate == "auto":
        auto.append("aggregate")
        n_ref_guess = points.shape[0] - steps
        many = n_ref_guess / (theiler + 1) >= MEDIAN_MIN_INDEPENDENT
        # the median for noisy records (noise at the warning level), the mean (Rosenstein's
        # definition) otherwise; a mean curve whose only straight part lies within the
        # embedding window is tried again as the median (see `aggregate` in the docstring)
        noisy = np.isfinite(noise) and noise >= NOISE_WARN
        aggregate = "median" if many and noisy else "mean"
        fallback = many and aggregate == "mean"
    if isinstance(subsample, str):
        auto.append("subsample")
        subsample = smooth_trajectory(points) >= SMOOTH_MIN
    subsample = bool(subsample)
    sat = saturation_level(points, theiler, code, rng)
    args = dict(points=points, raw=raw, first=first, xs=xs, dim=dim, tau=tau, theiler=theiler,
                steps=steps, code=code, subsample=subsample, sat=sat, auto=auto, dt=dt,
                fit_range=fit_range, n_boot=n_boot, rng=rng, detector=detector, metric=metric,
                check_halves=check_halves, n=n, noise=noise, noise_msg=noise_msg,
                min_steps=min_steps)
    result = _curve_and_fit(aggregate=aggregate, **args)
    if fallback and result.divergence == "early":
        again = _curve_and_fit(aggregate="median", **args)
        if np.isfinite(again.exponent):
            result = dataclasses.replace(again, warnings=(
                "the mean-of-ln-d curve's only straight part lies within the embedding window "
                "(the upper tail of the pairs saturates early and bends it); the median curve, "
                "robust to that, has a scaling region after it and gives the estimate",)
                + tuple(again.warnings))
    return too_short_for_windows(short_record(stalled(result)), too_short)


def _curve_and_fit(*, aggregate, points, raw, first, xs, dim, tau, theiler, steps, code, subsample,
                   sat, auto, dt, fit_range, n_boot, rng, detector, metric, check_halves, n,
                   noise, noise_msg, min_steps):
    """The divergence curve with one aggregate (the automatic max_steps search included), its
    half-record curves, and the assembled result (before the stall and short-record rules)."""
    cap = auto_steps_cap(points.shape[0], theiler)
    def compute(k):
        out = _divergence(points, theiler, k, code, aggregate, subsample, xs, tau_span(tau))
        return out + out[1].curve()

    (n_ref, blocks, nn, stride, y, cnt), steps = follow_until_saturated(
        compute, steps, cap=cap, automatic="max_steps" in auto,
        rising=lambda out: still_rising(out[4], sat, min_steps))
    notes = []
    near = _near_window_fraction(nn, theiler)
    if near > 0.2 and theiler < decorrelation_time(first):
        # (a window as long as the decorrelation time is not too small: neighbours one period
        # later on a periodic or oscillating record are genuine)
        notes.append(
            f"{near:.0%} of the nearest neighbours lie just outside the Theiler window "
            f"(|i - j| <= {2 * (theiler + 1)}): they are the same stretch of trajectory a few samples "
            "later, not independent neighbours; increase theiler (the space-time separation plot "
            "shows how far)"
        )
    halves = None
    if check_halves:
        if _half_curves(points, theiler, steps, code, aggregate, subsample, xs, tau_span(tau),
                        stride, dry_run=True) is None:
            notes.append("the record is too short to repeat the estimate on each half; the "
                         "interval does not include the dependence on the record length")
        else:
            def halves(first_step, last_step):
                return _half_curves(points, theiler, last_step, code, aggregate, subsample,
                                    xs, tau_span(tau), stride, k_first=first_step)
    if still_rising(y, sat):
        notes.append(
            f"the divergence curve has not saturated by max_steps={steps}: the scaling region may "
            "extend further; raise max_steps"
        )
    if noise_msg:
        notes.append(noise_msg)
    return assemble_result(
        y, cnt, sat, dt=dt, fit_range=fit_range, n_boot=n_boot, rng=rng, detector=detector,
        params=dict(dim=dim, tau=tau_param(tau), theiler=theiler, dt=dt, max_steps=steps, metric=metric,
                    aggregate=aggregate, subsample=subsample, n_blocks=int(blocks.n_blocks),
                    reference_stride=stride,
                    noise_fraction=noise, auto=auto), noise=noise,
        n_references=n_ref, n_samples=n, notes=notes, blocks=blocks, halves=halves,
        bounded_steps=bounded_min_steps(first),
    )


def _near_window_fraction(nn, theiler):
    """Fraction of neighbour pairs with theiler < |i - j| <= 2 (theiler + 1)."""
    i = np.flatnonzero(nn >= 0)
    if i.size == 0:
        return 0.0
    return float(np.mean(np.abs(nn[i] - i) <= 2 * (theiler + 1)))


def _half_curves(points, theiler, steps, code, aggregate, subsample, xs, tau, stride,
                 dry_run=False, k_first=0):
    """Divergence curves (k = k_first..steps; NaN before) of the first and the second half of
    the delay vectors (every `stride`-th reference point, as the whole record's curve), or None
    when a half is too short. `dry_run` only checks the length."""
    m = points.shape[0]
    h = m // 2
    if h - steps < 2 * (theiler + 1) + MIN_REFERENCES:
        return None
    if dry_run:
        return ()
    out = []
    for row0, part in ((0, points[:h]), (h, points[h:])):
        # only the curve is needed (no bootstrap), and it does not depend on the block split:
        # the fewest blocks keep the per-block histograms small
        _, blocks, _, _ = _divergence(np.ascontiguousarray(part), theiler, steps, code,
                                      aggregate, subsample, xs, tau, row0, n_blocks_max=4,
                                      k_first=k_first, stride=stride)
        out.append(blocks.curve()[0])
        blocks = None
    return out


def refit_rosenstein(result: LyapunovResult, *, fit_range: tuple[int, int]) -> LyapunovResult:
    """Return a new result with the exponent refitted over `fit_range` of the same curve.

    The older name of ``divergence.fit_divergence(result, fit_range=...)``, which it calls:
    works on a Kantz result too (its reported radius's curve; the method label is kept). The
    per-block sums are not kept in a result, so the new interval reflects only the sensitivity
    to the fit window.
    """
    from .divergence import fit_divergence

    return fit_divergence(result, fit_range=fit_range)

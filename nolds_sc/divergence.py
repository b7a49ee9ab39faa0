"""Divergence curves shared by the exponent estimators (Rosenstein, Kantz).

divergence_curve   the curve of a record alone (as lyap_rosenstein / lyap_kantz compute it)
fit_divergence     an exponent read from a curve or refitted from a result: the decision alone

saturation_level   mean ln distance of random pairs: where a divergence curve flattens
still_rising       whether following the neighbours longer would show more of the curve
classify_curve     what a curve without a scaling region shows (bounded, immediate, ...)
half_slopes        slopes of the two half-record curves over a fit range
assemble_result    fit range, fit, interval and warnings of a curve -> LyapunovResult

How far and from how many reference points a curve is followed (the shortest record, the
automatic max_steps and Theiler window, a user's fit range) is `nolds_sc.curve_windows`.

The rules that turn an estimate into "not determined" (short_record, stalled, not_determined,
too_short_for_windows) and what a flat curve earns (earn_bounded: "bounded" or "flat-short",
bounded_resolution) are in `nolds_sc.verdicts`, importable from here too.

The interval of `assemble_result` combines (in quadrature, per side) the block bootstrap over
reference points and the spread of slopes when the ends of the fit window move by about 10 %;
when the two halves of the record were analysed too, the difference between the full-record
slope and the mean of the halves (the dependence on record length) widens it on that side.
"""
from __future__ import annotations

import warnings as _warnings

import numpy as np

from . import _kernels
from ._validation import tau_span
from .calibration import widen
from .renames import renamed_keywords
from .fit import (
    DETECTOR_DEFAULTS,
    combine_interval,
    find_scaling_region,
    linear_fit,
    window_sensitivity,
    window_stats,
)
from .results import (
    LN2,
    DivergenceCurve,
    EstimateWarning,
    FitInfo,
    LyapunovResult,
    NoScalingRegionWarning,
)
# the windows of a curve and the verdicts, importable from here as before they had modules
# of their own
from .curve_windows import (MAX_AUTO_STEPS, MIN_AUTO_STEPS, MIN_REFERENCES,  # noqa: F401
                            auto_steps_cap, check_fit_range, curve_min_length, default_windows,
                            fit_windows)
from .verdicts import (BOUNDED_MIN_PERIODS, MIN_LYAPUNOV_TIMES,  # noqa: F401
                       STALL_FRACTION, STALL_MIN_GAP, bounded_min_steps, bounded_resolution,
                       earn_bounded, lyapunov_times, not_determined, short_record,
                       short_record_message, stall_message, stalled, too_short_for_windows)

#: A curve whose second half still rises by this much (nats) is followed further.
STILL_RISING_NATS = 0.1

__all__ = ["divergence_curve", "fit_divergence", "saturation_level", "still_rising",
           "classify_curve", "half_slopes", "assemble_result", "bounded_min_steps",
           "bounded_resolution",
           "BOUNDED_MIN_PERIODS"]


def saturation_level(points, theiler, metric, rng, n_pairs=4000):
    """Mean ln distance between random pairs of points more than `theiler` apart.

    `n_pairs` pairs of rows of `points` (the delay vectors) are drawn from `rng` (a numpy
    Generator), those within the Theiler window left out; `metric` is a kernel code
    (`nolds_sc.neighbors.metric_code`): Euclidean distance for ``_kernels.EUCLIDEAN``, else the
    maximum norm. NaN when no pair is at a positive distance.
    """
    m = points.shape[0]
    i = rng.integers(0, m, size=n_pairs)
    j = rng.integers(0, m, size=n_pairs)
    ok = np.abs(i - j) > theiler
    diff = points[i[ok]] - points[j[ok]]
    d = np.sqrt((diff**2).sum(axis=1)) if metric == _kernels.EUCLIDEAN else np.abs(diff).max(axis=1)
    d = d[d > 0]
    return float(np.mean(np.log(d))) if d.size else float("nan")


def still_rising(y, sat_level, min_steps=0):
    """True while the curve keeps climbing towards saturation: more steps would show more.

    The curve is done when its last fifth lies within 1 nat of the saturation level, or when its
    second half rises by less than `STILL_RISING_NATS` (flat or bounded curves never saturate;
    slowly diverging ones, such as a weakly chaotic mechanism sampled finely, need many steps,
    so no curve is called flat before `min_steps`). `y` is the ln-divergence curve (one value
    per step k, NaN where undefined; fewer than 8 finite values count as rising), `sat_level`
    its saturation level (`saturation_level`; NaN leaves only the second-half rule).
    """
    finite = y[np.isfinite(y)]
    if finite.size < 8:
        return True
    tail = finite[-max(4, finite.size // 5):]
    if np.isfinite(sat_level) and tail.mean() >= sat_level - 1.0:
        return False
    if y.size - 1 < min_steps:
        return True  # too early to call a curve flat: slow divergence needs time to show
    half = finite[finite.size // 2:]
    return bool(half.max() - half[0] >= STILL_RISING_NATS)


@renamed_keywords(window="embedding_window")
def classify_curve(y, sat, embedding_window):
    """What a curve without a scaling region shows: bounded, immediate or non-exponential.

    "immediate": once the embedding window (`embedding_window` = (dim-1)*tau + 1 steps
    (schema 1 called it ``window``), after which two
    delay vectors share no sample of their own past) has passed, the curve stays within half of
    its way to the saturation level: neighbours forget each other as fast as noise does.
    "bounded": the curve never rises by more than max(min_rise, half of its way to saturation):
    neighbours stay neighbours, as on a periodic orbit.
    "non-exponential": everything else (growth, but without a straight part).
    `y` is the ln-divergence curve (one value per step k; fewer than 2 finite values give
    "bounded"), `sat` its saturation level (`saturation_level`; with NaN, "immediate" is never
    returned).
    """
    finite = np.isfinite(y)
    if finite.sum() < 2:
        return "bounded"
    yk = y[finite]
    start = yk[0]
    later = yk[min(embedding_window, yk.size - 1):]
    span = (sat - start) if np.isfinite(sat) else np.nan
    if np.isfinite(span) and span > 0 and (later.min() - start) > 0.5 * span:
        return "immediate"
    if np.nanmax(later) - start < max(DETECTOR_DEFAULTS["min_rise"], 0.5 * span):
        return "bounded"
    return "non-exponential"


_NO_REGION_MESSAGES = {
    "bounded": (
        "no exponential divergence: the neighbour distances stay bounded (the exponent shown is "
        "the overall slope over k = 1..max_steps); consistent with periodic motion (largest "
        "exponent about 0 or negative), or with an embedding too small to unfold the dynamics "
        "(a high-dimensional system seen through one coordinate): try a larger dim"
    ),
    "immediate": (
        "no scaling region: neighbours separate to the attractor size as soon as their delay "
        "vectors stop sharing samples, as for noise or a badly undersampled record; no exponent "
        "can be estimated (NaN)"
    ),
    "non-exponential": (
        "no scaling region: the divergence grows, but not exponentially (the local slope keeps "
        "changing), as for red noise or quasi-periodic drift; no exponent can be estimated (NaN). "
        "Check the embedding, or give a fit range to force a fit"
    ),
}


#: The straight part of a curve that lies within the embedding window measures how the delay
#: vectors' shared samples move apart, not the exponent: on the validation corpus, fits there
#: over-estimated hyperchaotic flows 1.7-12x (docs/validation.md).
_EARLY_MESSAGE = (
    "no scaling region after the embedding window: the only straight part of the curve, k = "
    "{a}..{b}, lies within the first (dim-1)*tau = {w} steps, while the delay vectors of a pair "
    "still share samples; such a slope is not the exponent (NaN). A smaller delay, a lower "
    "dimension or a finer sampling moves the window earlier; --fit forces a range")


def half_slopes(halves, a, b):
    """Slopes over [a, b] of the two half-record curves. `halves` is None, a pair of curves, or
    a callable (a, b) -> pair of curves (computed only over the fit range, k = a..b)."""
    if callable(halves):
        halves = halves(a, b)
    if halves is None:
        return (float("nan"), float("nan"))
    k = np.arange(a, b + 1)
    return tuple(linear_fit(k, h[a : b + 1])[0] if np.all(np.isfinite(h[a : b + 1]))
                 else float("nan") for h in halves)


def _with_length_trend(slope, half, lo, hi, dt, warn):
    """(lo, hi) widened by the dependence on the record length (the full record's slope against
    the mean of its two halves' `half`), with a warning appended to `warn` when the halves differ
    by more than the interval is wide; unchanged without both halves."""
    if not all(np.isfinite(half)):
        return lo, hi
    trend = slope - 0.5 * (half[0] + half[1])
    lo, hi = (lo, hi + trend) if trend > 0 else (lo + trend, hi)
    if abs(half[0] - half[1]) > (hi - lo):
        warn.append(f"the two halves of the record give different exponents ({half[0] / dt:.4g} "
                    f"and {half[1] / dt:.4g} per time unit, further apart than the interval is "
                    "wide): the record may be non-stationary")
    return lo, hi


def assemble_result(y, cnt, sat, *, dt, fit_range, n_boot, rng, detector, params, n_references,
                    n_samples, notes, blocks, halves=None, method="rosenstein",
                    bounded_steps=0, noise=float("nan")):
    """Choose the fit range, fit, build the interval and the warnings, and return the result.

    Parameters
    ----------
    y, cnt : ndarray, shape (steps + 1,)
        The ln-divergence curve (k = 0..steps, in nats) and the pair count at each step.
    sat : float
        The curve's saturation level (`saturation_level`; NaN if unknown).
    dt : float
        Sampling interval: the exponent and its interval are the slopes per step / dt.
    fit_range : (int, int) or None
        The user's inclusive range of k to fit; None runs the scaling-region detector after
        the embedding window (dim - 1) * tau.
    n_boot : int
        Block-bootstrap resamples (`blocks.bootstrap`); 0 computes none.
    rng : numpy Generator
        Draws the bootstrap resamples.
    detector : dict or None
        Overrides of ``nolds_sc.fit.DETECTOR_DEFAULTS``: the detector's thresholds, which also
        decide whether a range given by the user counts as a scaling region.
    params : dict
        The result's `params` (returned as given); its "dim" and "tau" give the embedding
        window, its "aggregate" (default "mean") that of the curve.
    n_references, n_samples : int
        Reference points of the curve and samples of the record (the result's `n_references` and
        `n_samples`; the calibrated systematic term depends on `n_samples`).
    notes : sequence of str
        Warnings the caller collected: they come first in the result's `warnings` and are
        emitted as `EstimateWarning` after the ones found here.
    blocks : MeanBlocks, MedianBlocks or None
        The per-block data of the curve (`nolds_sc.fit`) for the bootstrap; None: no bootstrap.
    halves : None, pair of curves, or callable
        The half-record curves, as `half_slopes` takes them; None skips the check of the halves.
    method : {"rosenstein", "kantz"}
        The result's label; an automatic Rosenstein fit also gets the calibrated systematic
        term (`calibration.widen`), a Kantz one gets it from `lyap_kantz`.
    bounded_steps : int
        A curve without a scaling region that stays flat is reported as bounded (with its
        overall slope as the exponent) only when it spans at least this many steps
        (`bounded_min_steps`); a shorter flat curve is "not determined" (NaN).
    noise : float
        The record's noise estimate (`calibration.record_noise`), for the systematic term.

    Returns
    -------
    LyapunovResult
    """
    cfg = dict(DETECTOR_DEFAULTS)
    cfg.update(detector or {})
    warn = list(notes)
    resolution = float("nan")
    # 1. the fit range
    if fit_range is not None:
        a, b = int(fit_range[0]), int(fit_range[1])
        chosen, divergence = "user", "user-range"
    else:
        window = (params["dim"] - 1) * tau_span(params["tau"])
        found = find_scaling_region(y, start=window, **cfg)
        if found is not None:
            (a, b), chosen, divergence = found, "auto", "exponential"
        else:
            early = find_scaling_region(y, **cfg) if window > 0 else None
            if early is not None:
                divergence = "early"
                warn.append(_EARLY_MESSAGE.format(a=early[0], b=early[1], w=window))
            else:
                divergence = classify_curve(y, sat, window + 1)
                warn.append(_NO_REGION_MESSAGES[divergence])
            if divergence == "bounded":  # earned over enough steps, and what it bounds
                divergence, warn[-1], resolution = earn_bounded(
                    y, message=warn[-1], bounded_steps=bounded_steps, embedding_window=window, dt=dt)
            chosen = "none"
            a, b = (1, y.size - 1) if divergence == "bounded" else (None, None)
            _warnings.warn(warn[-1], NoScalingRegionWarning, stacklevel=4)
    # 2. the fit, its sensitivity and the interval
    nan = float("nan")
    slope = intercept = r2 = rise = residual = drift = lo = hi = nan
    wslopes = bslopes = np.array([])
    half = (nan, nan)
    region = False
    if a is not None:
        slope, intercept, r2, rise, residual, drift = window_stats(y, a, b)
        region = bool(np.isfinite(slope) and slope > 0 and rise >= cfg["min_rise"]
                      and drift <= cfg["max_drift"] and residual <= cfg["max_residual"])
        wslopes = window_sensitivity(y, a, b)
        if n_boot and blocks is not None:
            bslopes = blocks.bootstrap(a, b, n_boot=n_boot, rng=rng)
        lo, hi = combine_interval(slope, bslopes, wslopes)
        half = half_slopes(halves, a, b)
        lo, hi = _with_length_trend(slope, half, lo, hi, dt, warn)
        if divergence == "bounded" and np.isfinite(resolution):
            hi = max(hi, resolution)  # bounded_resolution: what the flat curve cannot exclude
        if chosen == "auto" and method == "rosenstein":
            # the estimator's bias, measured on the validation corpus (Kantz widens the
            # interval of its median over radii, in lyap_kantz)
            lo, hi = widen(slope, lo, hi, method, n_samples, noise=noise)
    if divergence == "bounded" and np.isfinite(lo) and lo > 0:
        # a slow rise that the interval says is real, but not straight: not "bounded" after all
        divergence = "non-exponential"
        at = next(i for i, w in enumerate(warn) if w.startswith(_NO_REGION_MESSAGES["bounded"]))
        warn[at] = _NO_REGION_MESSAGES["non-exponential"]
        slope = lo = hi = float("nan")
        region = False
    # 3. warnings about the quality of what was fitted
    if np.isfinite(sat) and np.isfinite(y[0]) and y[0] < sat - 25.0:
        warn.append(
            f"nearest neighbours start at rounding-error distance (e^{y[0] - sat:.0f} of the "
            "typical distance): the record repeats itself exactly (a period of a whole number of "
            "samples, or duplicated data); its divergence curve measures rounding, not dynamics"
        )
    if chosen == "user" and not region:
        warn.append(
            f"the given fit range {a}:{b} is not a scaling region (rise {rise:.2f} nats, "
            f"slope drift {drift:.0%}, residual {residual:.1%}); the slope may not be an exponent"
        )
    if region and r2 < 0.98:
        warn.append(f"fit quality is low (r2 = {r2:.3f}) over the scaling region")
    if region and np.isfinite(lo) and (hi - lo) > abs(slope):
        warn.append("the 95 % interval is wider than the estimate: the exponent is poorly determined")
    for msg in warn[len(notes):]:
        if "no scaling region" not in msg and "no exponential divergence" not in msg:
            _warnings.warn(msg, EstimateWarning, stacklevel=4)
    for msg in notes:
        _warnings.warn(msg, EstimateWarning, stacklevel=4)
    steps = np.arange(y.size)
    curve = DivergenceCurve(steps=steps, time=steps * dt, log_divergence=y, counts=cnt,
                            saturation_level=sat, aggregate=params.get("aggregate", "mean"))
    fit = FitInfo(fit_range=None if a is None else (a, b), slope=slope, intercept=intercept, r2=r2,
                  chosen=chosen, scaling_region=region, drift=drift, rise=rise,
                  residual=residual, window_slopes=wslopes, bootstrap_slopes=bslopes)
    return LyapunovResult(
        exponent=slope / dt, exponent_per_sample=slope, exponent_bits=slope / dt / LN2,
        ci95=(lo / dt, hi / dt), method=method, divergence=divergence, curve=curve,
        fit=fit, params=params, n_references=int(n_references), n_samples=int(n_samples),
        half_exponents=(half[0] / dt, half[1] / dt), warnings=tuple(warn),
    )


def divergence_curve(x, *, dim: int, tau=1, dt: float = 1.0, method: str = "rosenstein",
                     **options) -> DivergenceCurve:
    """The divergence curve of a record alone, without the decision read from it.

    The curve `lyap_rosenstein` (``method="rosenstein"``) or `lyap_kantz` (``"kantz"``: the
    curve of its median radius) computes with the same arguments (`options`: theiler,
    max_steps, metric, aggregate, subsample, radii, ...; the automatic max_steps search
    included); no bootstrap and no half-record curves are computed. `fit_divergence` reads an
    exponent from it (ChaosTools' split of `lyapunov_from_data` and `linear_region`).

    Parameters
    ----------
    x : array_like, shape (n,) or (n, c)
        The record, as the estimator takes it.
    dim, tau : int
        The embedding (dimension, delay in samples; `tau` may give one delay per channel).
    dt : float
        Sampling interval in time units (the curve's `time` is k * dt).
    method : {"rosenstein", "kantz"}
        Whose curve.
    **options
        Passed on to the estimator (``n_boot`` is 0 and, for Rosenstein, ``check_halves``
        defaults to False).

    Returns
    -------
    DivergenceCurve
        steps k, time k * dt, ln-divergence, pair counts, saturation level, aggregate.
    """
    import warnings

    if method == "rosenstein":
        from .rosenstein import lyap_rosenstein as est

        options.setdefault("check_halves", False)
    elif method == "kantz":
        from .kantz import lyap_kantz as est
    else:
        raise ValueError(f"unknown method {method!r}; use 'rosenstein' or 'kantz'")
    with warnings.catch_warnings():  # the warnings are about the fit, which is not returned
        warnings.simplefilter("ignore", EstimateWarning)
        res = est(x, dim=dim, tau=tau, dt=dt, n_boot=0, **options)
    return res.curve


def fit_divergence(curve, *, fit_range: tuple[int, int] | None = None, dt: float | None = None,
                   dim: int = 1, tau=1, n_samples: int | None = None, method: str = "rosenstein",
                   detector: dict | None = None) -> LyapunovResult:
    """An exponent read from a divergence curve: the decision, apart from the curve.

    Parameters
    ----------
    curve : DivergenceCurve or LyapunovResult
        A curve (`divergence_curve`, or any ``result.curve``), or a Rosenstein or Kantz result,
        whose curve, parameters and method label are used (the reported radius's curve for
        Kantz; `by_radius` is kept).
    fit_range : (int, int) or None
        Inclusive range of k to fit; None runs the scaling-region detector (the one the
        estimators use, with `detector` overrides) after the embedding window, and the
        "not determined" rules of `nolds_sc.verdicts` (stall; too few Lyapunov times, when the
        record length is known from a result).
    dt : float or None
        Sampling interval; None reads it from the curve (time / steps) or the result.
    dim, tau : int
        For a bare curve: the embedding of its delay vectors, whose window (dim - 1) * tau is
        where a straight part is not the exponent (a result supplies its own).
    n_samples : int or None
        For a bare curve: the length of the record it came from, which the calibrated
        systematic term and the Lyapunov-times rule depend on; None takes the curve's largest
        pair count (the reference points, fewer than the samples: a wider term, a stricter
        rule).
    method : {"rosenstein", "kantz"}
        The label of the result for a bare curve.
    detector : dict or None
        Overrides of ``nolds_sc.fit.DETECTOR_DEFAULTS`` (min_rise, max_drift, max_residual,
        min_points) for the scaling-region detector; they also decide whether a `fit_range`
        given counts as a scaling region.

    Returns
    -------
    LyapunovResult
        As the estimators return it. The per-block data of the curve are not kept in a curve or
        a result, so the interval reflects the sensitivity to the fit window only (plus, for an
        automatic Rosenstein fit, the calibrated systematic term), not the bootstrap over
        reference points.

    Examples
    --------
    >>> from nolds_sc import datasets, divergence_curve, fit_divergence, lyap_rosenstein
    >>> x = datasets.henon(10_000, random_state=7)[:, 0]
    >>> curve = divergence_curve(x, dim=2)
    >>> res = fit_divergence(curve, dim=2, n_samples=x.size)
    >>> res.exponent == lyap_rosenstein(x, dim=2).exponent  # the same decision
    True
    >>> whole = fit_divergence(res, fit_range=(0, curve.steps[-1]))  # into saturation
    >>> whole.exponent < res.exponent
    True
    """
    import dataclasses

    from ._validation import check_int, check_positive, check_tau

    by_radius = ()
    if isinstance(curve, LyapunovResult):
        res = curve
        c, params, n_references, n_samples = res.curve, dict(res.params), res.n_references, res.n_samples
        method, by_radius = res.method, res.by_radius
        noise = float(params.get("noise_fraction", float("nan")))
    elif isinstance(curve, DivergenceCurve):
        c, n_references, noise = curve, int(np.max(curve.counts, initial=0)), float("nan")
        n_samples = n_references if n_samples is None else check_int(n_samples, "n_samples", minimum=1)
        steps, time = np.asarray(c.steps), np.asarray(c.time)
        d = dt if dt is not None else (float(time[1] / steps[1]) if steps.size > 1 and steps[1] else 1.0)
        params = dict(dim=check_int(dim, "dim", minimum=1), tau=check_tau(tau, int(np.size(tau))), dt=d,
                      aggregate=c.aggregate, max_steps=int(steps[-1]) if steps.size else 0)
    else:
        raise TypeError(f"curve must be a DivergenceCurve or a LyapunovResult, not {type(curve).__name__}")
    if method not in ("rosenstein", "kantz"):
        raise ValueError(f"unknown method {method!r}; use 'rosenstein' or 'kantz'")
    if dt is not None:
        params["dt"] = check_positive(dt, "dt")
    y = np.array(c.log_divergence, dtype=float)
    if fit_range is not None:
        a, b = (check_int(v, "fit_range", minimum=0) for v in fit_range)
        if not a < b < y.size:
            raise ValueError(f"fit_range must satisfy 0 <= k0 < k1 <= {y.size - 1}, got {fit_range!r}")
        fit_range = (a, b)
    new = assemble_result(
        y, np.array(c.counts), c.saturation_level, dt=float(params["dt"]), fit_range=fit_range,
        n_boot=0, rng=np.random.default_rng(0), detector=detector, params=params,
        n_references=n_references, n_samples=n_samples, notes=[], blocks=None, method=method, noise=noise)
    new = dataclasses.replace(new, by_radius=by_radius)
    return new if fit_range is not None else short_record(stalled(new))

"""When a divergence estimate is "not determined": the rules that replace a number by NaN and
the reason, shared by Rosenstein, Kantz and Wolf.

earn_bounded           a flat curve is "bounded" only over BOUNDED_MIN_PERIODS mean periods
                       (else "flat-short"), and its interval reaches `bounded_resolution`
short_record           the record spans too few Lyapunov times of the estimate (MIN_LYAPUNOV_TIMES)
stalled                the curve stops rising far below saturation after its straight part
too_short_for_windows  the record is too short for its automatic windows (curve_windows.fit_windows)
not_determined         a result with its exponent NaN and the reason first among its warnings
                       (the three rules above, the CLI's contradicted cross-check)
spectrum_not_determined  a Lyapunov spectrum with every exponent (and its Kaplan-Yorke
                       dimension) NaN and the reason first among its warnings
neighbour_gain         how much closer the nearest neighbours come per decade of record length:
                       what a longer record would give a curve that found no straight part

Each rule keeps the curve, the fit and the parameters for the diagnosis, warns once (with the
estimator's caller as the warning's location) and records the reason in the result.
"""
from __future__ import annotations

import warnings as _warnings

import numpy as np

from .fit import DETECTOR_DEFAULTS
from .results import NoScalingRegionWarning

__all__ = ["short_record", "short_record_message", "stalled", "stall_message",
           "too_short_for_windows", "not_determined", "spectrum_not_determined", "lyapunov_times",
           "MIN_LYAPUNOV_TIMES",
           "STALL_FRACTION", "STALL_MIN_GAP", "earn_bounded", "bounded_min_steps",
           "bounded_resolution", "BOUNDED_MIN_PERIODS", "neighbour_gain", "GAIN_FRACTIONS",
           "NOISE_LIKE_SHARE"]

#: An exponent is reported only from a record that spans at least this many e-folding times
#: of the estimate (exponent x record duration). On the validation corpus every noise-free
#: Rosenstein estimate from a record of fewer than 30 such times was 0.4-0.7x the reference
#: (or from a system whose reference did not converge), every one from 50 or more within
#: 0.8-1.25x (docs/validation.md): a record that short holds too few close returns, and the
#: neighbours found are not close enough for the divergence to be followed.
MIN_LYAPUNOV_TIMES = 50

#: After its straight part an exponentially diverging curve goes on rising to the saturation
#: level. A curve that, with room to do so (at least STALL_MIN_GAP = 1 nat below saturation and
#: enough steps for its slope to get there), rises by less than this fraction of that way is
#: "stalled": what was fitted is the separation of a small
#: component that saturates at its own amplitude (a small chaotic oscillation riding on a large
#: regular motion, as the rod's bending on the crank kinematics of the slider-crank records), or
#: a transient, not the divergence of the motion. On the validation corpus (Rosenstein and Kantz
#: numbers from 10^4 and 4x10^4 noise-free samples and 4x10^4 with 5 % noise, those with room to
#: judge, benchmarks/bench_stall.py) two were below 0.3: Kantz's 0.010 on ForcedBrusselator, a
#: quasi-periodic flow (reference exponent 0), and Rosenstein's 0.022 on SprottK with 5 % noise
#: (reference 0.037); the next smallest were 0.34 (Rosenstein, ForcedBrusselator), 0.38 (with
#: noise) and 0.43 (noise-free, chaotic). On the shipped slider-crank records it is 0.12 and
#: 0.21, with Rosenstein numbers a tenth and a third of the model's exponent (docs/validation.md,
#: docs/reproduction.md).
STALL_FRACTION = 0.3
STALL_MIN_GAP = 1.0


def lyapunov_times(exponent: float, n_samples: int, dt: float) -> float:
    """How many e-folding times of `exponent` (per time unit) a record of `n_samples` samples
    taken every `dt` time units spans: exponent * n_samples * dt."""
    return float(exponent) * int(n_samples) * float(dt)


def short_record_message(exponent: float, lower: float, n_samples: int, dt: float) -> str | None:
    """The reason a positive exponent (95 % interval above `lower`) is not trusted from a record
    of `n_samples` samples taken every `dt` time units (`exponent` per time unit: the record
    spans fewer than MIN_LYAPUNOV_TIMES `lyapunov_times`), or None. An estimate whose interval
    reaches zero is left alone: it already says "consistent with no divergence" (a periodic
    record gives Wolf such an estimate)."""
    import math

    span = lyapunov_times(exponent, n_samples, dt)
    if not (math.isfinite(span) and 0 < span < MIN_LYAPUNOV_TIMES and lower > 0):
        return None
    return (f"the record spans only {span:.0f} Lyapunov times (e-folding times of the estimate "
            f"{exponent:.4g} per time unit); an exponent needs at least {MIN_LYAPUNOV_TIMES}: not "
            f"determined; a record about {math.ceil(MIN_LYAPUNOV_TIMES / span)}x longer (same "
            "sampling) would do")


def short_record(result):
    """`result` (a LyapunovResult or WolfResult) with its exponent NaN and the reason, when its
    record spans fewer than MIN_LYAPUNOV_TIMES e-folding times of the estimate and its interval
    excludes zero; else unchanged.
    Applies to automatically fitted estimates of exponential divergence only (a "bounded" curve
    has no e-folding time, a user's fit range is the user's)."""
    if getattr(result, "divergence", "exponential") != "exponential":
        return result
    if getattr(getattr(result, "fit", None), "chosen", "auto") == "user":
        return result
    msg = short_record_message(result.exponent, result.ci95[0], result.n_samples, result.params["dt"])
    if msg is None:
        return result
    _warnings.warn(msg, NoScalingRegionWarning, stacklevel=3)
    return not_determined(result, msg, "short-record")


def stall_message(result) -> str | None:
    """Why an automatically fitted exponential curve is not trusted because it stalls after its
    straight part (`STALL_FRACTION`), or None. `result` is a LyapunovResult (anything without a
    `fit` and a `curve`, or with a fit range not chosen automatically, gives None)."""
    fit, curve = getattr(result, "fit", None), getattr(result, "curve", None)
    if fit is None or curve is None or fit.fit_range is None or fit.chosen != "auto":
        return None
    y = np.asarray(curve.log_divergence, dtype=float)
    sat, slope = float(curve.saturation_level), float(fit.slope)
    b = int(fit.fit_range[1])
    if not (np.isfinite(sat) and np.isfinite(slope) and slope > 0 and b < y.size - 1
            and np.isfinite(y[b])):
        return None
    gap = sat - y[b]
    room = y.size - 1 - b
    if gap < STALL_MIN_GAP or slope * room < gap:
        return None  # near saturation already, or not followed far enough to tell
    after = float(np.nanmax(y[b:]) - y[b])
    if after >= STALL_FRACTION * gap:
        return None
    dt = float(result.params["dt"])
    return (f"the divergence curve stalls after its straight part (k = {fit.fit_range[0]}..{b}, slope "
            f"{slope / dt:.4g} per time unit): it ends {gap:.1f} nats below the saturation level, and "
            f"in the {room} steps after it, in which that slope would have reached saturation, it "
            f"rises by only {after:.2f} nats; the fitted part is the separation of a small component "
            "that saturates at its own amplitude (e.g. a small chaotic oscillation on a large regular "
            "motion) or a transient, not the divergence of the whole motion: not determined. A "
            "record of that component alone, or one whose neighbours are much closer (far longer), "
            "may determine it; --fit forces a fit")


def stalled(result):
    """`result` with its exponent NaN and the reason (divergence "stalled") when its curve stalls
    far below saturation after the automatically found straight part (`stall_message`); else
    unchanged. Applies to "exponential" curves only."""
    if getattr(result, "divergence", "exponential") != "exponential":
        return result
    msg = stall_message(result)
    if msg is None:
        return result
    _warnings.warn(msg, NoScalingRegionWarning, stacklevel=3)
    return not_determined(result, msg, "stalled")


def not_determined(result, reason: str, divergence: str):
    """`result` (a LyapunovResult or WolfResult) with its exponent and interval NaN, `reason`
    first among its warnings and (where it has one) its divergence label set to `divergence`;
    the curve, the fit and the parameters are kept for the diagnosis."""
    import dataclasses

    nan = float("nan")
    changes = dict(exponent=nan, exponent_per_sample=nan, exponent_bits=nan, ci95=(nan, nan),
                   warnings=(reason,) + tuple(result.warnings))
    if hasattr(result, "divergence"):
        changes["divergence"] = divergence
    return dataclasses.replace(result, **changes)


def spectrum_not_determined(result, *, reason: str):
    """`result` (a SpectrumResult) with every exponent, interval and value in bits NaN, the
    Kaplan-Yorke dimension "not determined", and `reason` first among its warnings: a spectrum
    whose lambda_1 the record does not support (`consensus.checked`) has no exponent to trust,
    a positive lambda_2 included. The spurious flags and the time-reversed spectrum are kept
    for the diagnosis."""
    import dataclasses

    nan = float("nan")
    ex, ci, bits = (np.full(np.shape(a), nan) for a in (result.exponents, result.ci95,
                                                       result.exponents_bits))
    return dataclasses.replace(result, exponents=ex, ci95=ci, exponents_bits=bits, zero=None,
                               kaplan_yorke=nan, kaplan_yorke_kind="not determined",
                               warnings=(reason,) + tuple(result.warnings))


def too_short_for_windows(result, reason: str | None):
    """`result` not determined ("short-record") with `reason` from `fit_windows`, warned once;
    unchanged when reason is None."""
    if reason is None:
        return result
    _warnings.warn(reason, NoScalingRegionWarning, stacklevel=3)
    return not_determined(result, reason, "short-record")


#: A flat ("bounded") curve earns its verdict, and its slope is reported as the exponent (about
#: 0), only when it was followed for at least this many mean periods: a slow divergence of
#: lambda ~ 1 / (a few periods) looks flat over a shorter curve.
BOUNDED_MIN_PERIODS = 20


def bounded_min_steps(first) -> int:
    """Steps a flat curve of the series `first` must span to be called bounded
    (`BOUNDED_MIN_PERIODS` mean periods; 0 when the mean period is undefined)."""
    import math

    from .theiler import mean_period

    mp = mean_period(first)
    return int(math.ceil(BOUNDED_MIN_PERIODS * mp)) if math.isfinite(mp) else 0


_SHORT_FLAT_MESSAGE = (
    "no exponential divergence over the {k} steps the neighbours could be followed, but that is "
    "shorter than {periods} mean periods ({need} steps): a slow divergence cannot be excluded, so "
    "neither an exponent nor \"bounded\" can be claimed (NaN); use a longer record")


_BOUNDED_BOUND_MESSAGE = {
    False: ("; but over the {k} steps the neighbours were followed, a positive exponent below "
            "{bound:.3g} per time unit would look as flat, so the interval reaches that far up "
            "(a longer record lowers the bound)"),
    True: ("; but the curve does rise by a factor e or more on its way (not along a straight "
           "line), as fast as {bound:.3g} per time unit, so a positive exponent up to that is "
           "not excluded and the interval reaches that far up"),
}


def earn_bounded(y, *, message: str, bounded_steps: int, embedding_window: int, dt: float):
    """(verdict, message, resolution) of a curve `y` that `classify_curve` called bounded, with
    its warning `message`: "flat-short" and the reason when it spans fewer than `bounded_steps`
    steps (`bounded_min_steps`), resolution NaN; else "bounded", `message` extended by how far up
    the interval reaches and why, and `bounded_resolution` (per step) over `embedding_window`;
    `dt` converts the bound in the message to per time unit."""
    if y.size - 1 < bounded_steps:
        return "flat-short", _SHORT_FLAT_MESSAGE.format(k=y.size - 1, need=bounded_steps,
                                                       periods=BOUNDED_MIN_PERIODS), float("nan")
    resolution, efold = _bounded_bound(y, embedding_window)
    if np.isfinite(resolution):
        message += _BOUNDED_BOUND_MESSAGE[efold].format(bound=resolution / dt, k=y.size - 1)
    return "bounded", message, resolution


def bounded_resolution(y, *, embedding_window):
    """The largest exponent (per step) that a curve called "bounded" cannot exclude.

    A curve that rises by a factor e (the detector's `min_rise`, 1 nat) or more above its value
    at k = 1 by some step k past the embedding window (`embedding_window` = w steps, after which
    the delay vectors of a pair share no sample), without a straight part, is consistent with
    any rate up to the steepest such average rise, max over those k of (y_k - y_1) / (k - 1).
    One that never rises that much over its K steps bounds the rate by min_rise / (K - w): an
    exponential divergence after the window at a faster rate would have risen by a factor e and
    given the detector its straight part. The rise is
    measured from k = 1, not 0: a nearest neighbour is picked partly for noise that happens to
    bring it close, and that part of the distance decorrelates in one step, so a noisy
    record's curve jumps at k = 1 without any divergence. A "bounded" result's interval reaches at least this far
    up, so that a slowly diverging chaotic record (IsothermalChemical, 10^4 samples, on the
    validation corpus: a curve that rises 1.5 nats and falls back) is not reported as
    confidently non-chaotic, and following the neighbours longer (a longer record) lowers the
    bound of a truly flat one. `y` is the ln-divergence curve (k = 0..K); NaN when it has no
    steps after the window.
    """
    return _bounded_bound(y, embedding_window)[0]


def _bounded_bound(y, embedding_window):
    """(bounded_resolution, whether it is the steepest e-fold rise rather than the flat bound)."""
    k = np.arange(y.size)
    w = max(int(embedding_window), 1)
    after = (k > w) & np.isfinite(y)
    if not after.any() or not np.isfinite(y[1]):
        return float("nan"), False
    # from k = 1: a noisy record's jump at the first step is not a divergence
    rise = y[after] - y[1]
    steps = k[after] - 1
    min_rise = DETECTOR_DEFAULTS["min_rise"]
    efold = rise >= min_rise
    slowest = min_rise / float(y.size - 1 - embedding_window)
    steepest = float(np.max(rise[efold] / steps[efold])) if efold.any() else 0.0
    return (steepest, True) if steepest > slowest else (slowest, False)


#: The leading fractions of a record on which `neighbour_gain` measures nearest-neighbour
#: distances.
GAIN_FRACTIONS = (0.25, 0.5, 1.0)
#: White noise embedded in m coordinates has nearest-neighbour dimension m (2.0, 2.9 and 5.2
#: measured for m = 2, 3, 5 from 4x10^4 samples), the Henon map 1.25 at m = 2 and 3, the Lorenz
#: flow 2.0 at m = 3 and 4 (tests/test_verdicts.py): a dimension above this share of the
#: coordinates is called noise-like.
NOISE_LIKE_SHARE = 0.8


def neighbour_gain(x, *, dim: int, tau=1, theiler: int = 0, metric: str = "euclidean",
                   n_queries: int = 2000, random_state=0) -> dict:
    """How many nats closer the nearest neighbours of a record's delay vectors come per decade
    of record length, measured on the record itself: what a longer record would give a
    divergence curve (its first point is the neighbours' mean ln distance, and it can rise only
    as far as saturation).

    Parameters
    ----------
    x : array_like
        The record: one series, or an (n, channels) array embedded with `dim` delays per channel
        (as the estimators take it).
    dim, tau : int
        The embedding (`tau` an int, or one delay per channel), in samples.
    theiler : int
        Neighbours closer in time than this many samples are excluded.
    metric : {"euclidean", "chebyshev"}
        Distance between delay vectors.
    n_queries : int
        How many reference points (drawn once from the first quarter of the record, so the same
        points are measured at every length) are used.
    random_state : int or numpy Generator
        Picks the reference points.

    Returns
    -------
    dict
        ``per_decade`` (nats: the fall of the mean ln nearest-neighbour distance per factor 10
        of record length, a least-squares slope over the GAIN_FRACTIONS of the record),
        ``dimension`` (ln 10 / per_decade, the nearest-neighbour scaling dimension; NaN when
        the neighbours come no closer), ``lengths`` (delay vectors in each leading part) and
        ``mean_ln_distance`` (the mean ln distance in each), ``coordinates`` (of a delay
        vector) and ``noise_like`` (the dimension is at least NOISE_LIKE_SHARE of the
        coordinates: the vectors fill the embedding as noise does, and a longer record gains
        least).

    Notes
    -----
    On an attractor of dimension D the distance to the nearest of N points scales as N^(-1/D)
    (Badii & Politi 1985, J. Stat. Phys. 40, 725), so a record ten times longer brings the
    neighbours ln(10)/D nats closer and gives the divergence curve that much more room below
    saturation; a record that fills its embedding like noise has D near the embedding's number
    of coordinates, and gains least. Only the distances of pairs more than `theiler` apart
    count; zero distances (repeated values) are left out. Memory O(N); three kd-trees are built.
    """
    import math

    from ._validation import as_rng, check_int
    from .embed import embed_record
    from .neighbors import build_tree, knn_theiler, metric_code

    points = embed_record(x, dim=dim, tau=tau).points
    theiler = check_int(theiler, "theiler", minimum=0)
    n_queries = check_int(n_queries, "n_queries", minimum=10)
    code = metric_code(metric)
    m = points.shape[0]
    lengths = [int(f * m) for f in GAIN_FRACTIONS]
    if lengths[0] < 2 * theiler + 12:
        raise ValueError(f"the record gives {m:,} delay vectors; measuring how neighbours come "
                         f"closer needs a first quarter of more than 2*theiler+12 = "
                         f"{2 * theiler + 12:,}; use a longer record or a smaller theiler")
    rng = as_rng(random_state)
    queries = np.sort(rng.choice(lengths[0], size=min(n_queries, lengths[0]), replace=False))
    queries = np.ascontiguousarray(queries, dtype=np.int64)
    means = []
    for n in lengths:
        part = np.ascontiguousarray(points[:n])
        _, dist = knn_theiler(part, queries, 1, theiler, code, tree=build_tree(part))
        d = dist[:, 0]
        d = d[np.isfinite(d) & (d > 0)]
        means.append(float(np.mean(np.log(d))) if d.size else math.nan)
    slope = -float(np.polyfit(np.log10(lengths), means, 1)[0]) if all(map(math.isfinite, means)) \
        else math.nan
    dimension = math.log(10) / slope if slope > 0 else math.nan
    return dict(per_decade=slope, dimension=dimension, lengths=lengths, mean_ln_distance=means,
                coordinates=int(points.shape[1]),
                noise_like=bool(dimension >= NOISE_LIKE_SHARE * points.shape[1]))

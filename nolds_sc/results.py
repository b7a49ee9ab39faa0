"""Result containers returned by the estimators (no numerics here).

EstimateWarning        base class of every warning the estimators emit (and record)
NoScalingRegionWarning the divergence curve has no linear region to fit
FitInfo                the straight-line fit of a divergence curve and its diagnostics
DivergenceCurve        mean log-divergence against the number of steps
LyapunovResult         a largest-Lyapunov-exponent estimate with its evidence (Rosenstein, Kantz)
WolfResult             Wolf et al.'s estimate with its running exponent
SpectrumResult         the Lyapunov spectrum from data
SurrogateResult        a surrogate-data test
PowerSpectrum          a power spectrum with its peaks and broad-band class
PoincareResult         a Poincaré or stroboscopic section
ConsensusResult        the exponent agreed by several estimators, or why it is not determined

The embedding choices' results (DelayCurve, DelayChoice, FNNResult, CaoResult,
DimensionChoice, SpaceTimeResult) are in nolds_sc.results_embedding and importable from here.

Every class is a frozen dataclass on the one base, nolds_sc._results_base.Result: the fields'
declared types drive the conversion (read-only arrays, float intervals, tuples), ``to_dict()``
(plain Python types, None for NaN, ready for ``json.dumps``), ``from_dict`` (the object back)
and a repr of one line (arrays by shape, nested results by name) with ``_repr_html_`` for
notebooks.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ._results_base import (EstimateWarning, NoScalingRegionWarning, Result, _nan,  # noqa: F401
                            _plain, _readonly)
# the embedding choices' results live in results_embedding; imported here too, where they were
from .results_embedding import (CaoResult, DelayChoice, DelayCurve, DimensionChoice,  # noqa: F401
                                FNNResult, SpaceTimeResult)

__all__ = [
    "EstimateWarning",
    "NoScalingRegionWarning",
    "FitInfo",
    "DivergenceCurve",
    "LyapunovResult",
    "ConsensusResult",
]

LN2 = math.log(2.0)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class FitInfo(Result):
    """Straight-line fit of a divergence curve.

    Attributes
    ----------
    fit_range : (int, int)
        First and last step k of the fitted points (inclusive), in samples (the `fit_range`
        argument's form; schema 1 called it ``range``).
    slope : float
        Fitted slope in nats per sample (NaN when nothing could be fitted).
    intercept : float
        Fitted value at k = 0, in nats.
    r2 : float
        Coefficient of determination of the fit over `fit_range`.
    chosen : str
        ``"auto"`` (scaling-region detector), ``"user"`` (fit_range given), ``"none"``, or
        ``"run"`` (Wolf: the whole run, through the origin).
    scaling_region : bool
        True when `fit_range` satisfies the detector's criteria of a scaling region.
    drift : float
        Relative change of the local slope across the range (from a quadratic fit): 0 for a
        straight line.
    rise : float
        Increase of the fitted line across the range, in nats.
    residual : float
        RMS residual of the linear fit divided by `rise`.
    window_slopes : ndarray
        Slopes (nats per sample) of the fits over the range with both ends moved by about 10 %:
        the sensitivity to the fit window.
    bootstrap_slopes : ndarray
        Slopes (nats per sample) over `fit_range` of block-bootstrap resamples of the reference points.
    """

    fit_range: tuple[int, int] | None
    slope: float
    intercept: float
    r2: float
    chosen: str
    scaling_region: bool
    drift: float
    rise: float
    residual: float
    window_slopes: np.ndarray = field(default_factory=lambda: _readonly([]))
    bootstrap_slopes: np.ndarray = field(default_factory=lambda: _readonly([]))

    _renamed = {"range": "fit_range"}


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class DivergenceCurve(Result):
    """Logarithmic divergence of neighbouring trajectories against the number of steps.

    Attributes
    ----------
    steps : ndarray of int
        k = 0, 1, ..., max_steps (samples).
    time : ndarray
        k * dt (time units).
    log_divergence : ndarray
        Median (or mean) of ln d(k) over reference points, in nats (NaN where every distance
        was zero).
    counts : ndarray of int
        Number of pairs with nonzero distance that entered each value.
    aggregate : str
        ``"median"`` or ``"mean"``: how ln d(k) was aggregated over the pairs (Wolf's curve:
        ``"sum"``; schema 1 called it ``statistic``).
    saturation_level : float
        Mean ln distance between random pairs of points: the level the curve saturates at.
    """

    steps: np.ndarray
    time: np.ndarray
    log_divergence: np.ndarray
    counts: np.ndarray
    saturation_level: float
    aggregate: str = "mean"

    _int_arrays = ("steps", "counts")
    _renamed = {"statistic": "aggregate"}


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class LyapunovResult(Result):
    """Largest Lyapunov exponent estimated from a divergence curve.

    Attributes
    ----------
    exponent : float
        Largest exponent in nats per time unit (slope / dt). NaN when the curve shows no
        exponential divergence that could be measured (see `divergence` and `warnings`).
    exponent_per_sample : float
        The same in nats per sample.
    exponent_bits : float
        The same in bits per time unit (nats / ln 2), the unit of Wolf et al. (1985).
    ci95 : (float, float)
        95 % interval in nats per time unit, combining the spread over reference points (block
        bootstrap) and the sensitivity to the fit window.
    method : str
        ``"rosenstein"`` or ``"kantz"``.
    divergence : str
        What the curve shows: ``"exponential"`` (a scaling region was found), ``"bounded"`` (the
        distances stay small: periodic motion, exponent <= 0; the exponent is the curve's
        overall slope and the interval reaches up to the rate the flat curve cannot exclude,
        `divergence.bounded_resolution`), ``"immediate"`` (neighbours separate
        to the attractor size within one step: noise or undersampling), ``"non-exponential"``
        (growth that is not exponential: red noise, quasi-periodic drift), ``"early"`` (the
        only straight part lies within the embedding window (dim-1)*tau, where the slope is not
        the exponent), ``"flat-short"`` (flat, but over fewer than 20 mean periods: neither an
        exponent nor "bounded" can be claimed), ``"short-record"`` (not determined: exponential, but
        the record spans fewer than `verdicts.MIN_LYAPUNOV_TIMES` e-folding times of the
        estimate; or the record is too short for the automatic windows, fewer than about 8
        Theiler windows, `curve_windows.fit_windows`), ``"stalled"`` (exponential, but after the straight part the curve stops rising far
        below saturation: the fit followed a small component, not the whole motion; not
        determined, `verdicts.STALL_FRACTION`), ``"contradicted"`` (the CLI's cross-check) or
        ``"user-range"``.
    curve : DivergenceCurve
        The diagnostic curve the exponent was read from.
    fit : FitInfo
        The fit, its range, quality and sensitivity.
    params : dict
        Parameters actually used (dim, tau, theiler, dt, max_steps, metric, ...) and ``auto``,
        the list of those chosen automatically.
    n_references : int
        Number of reference points (delay vectors whose neighbours were followed; schema 1
        called it ``n_points``).
    n_samples : int
        Length of the input series.
    half_exponents : (float, float)
        The exponent (nats per time unit) over the same fit range from the first and from the
        second half of the record alone (NaN when not computed).
    by_radius : tuple of dict
        Kantz only: per neighbourhood radius, ``radius``, ``exponent``, ``ci95``,
        ``scaling_region``, ``fit_range`` and ``n_references`` (references with neighbours).
    warnings : tuple of str
        Everything the user should know before trusting the number.
    """

    exponent: float
    exponent_per_sample: float
    exponent_bits: float
    ci95: tuple[float, float]
    method: str
    divergence: str
    curve: DivergenceCurve
    fit: FitInfo
    params: dict
    n_references: int
    n_samples: int
    half_exponents: tuple[float, float] = (float("nan"), float("nan"))
    by_radius: tuple[dict, ...] = ()
    warnings: tuple[str, ...] = ()

    _row_floats = ("exponent", "ci95")  # of the by_radius rows
    _renamed = {"n_points": "n_references"}
    _renamed_keys = {"params": {"statistic": "aggregate", "n_refs": "n_references"}}

    @property
    def ci95_per_sample(self) -> tuple[float, float]:
        dt = self.params["dt"]
        return (self.ci95[0] * dt, self.ci95[1] * dt)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class SurrogateResult(Result):
    """A surrogate-data test of the null hypothesis "linear Gaussian process, observed through a
    static monotone function" (IAAFT surrogates, Schreiber & Schmitz 1996).

    Attributes
    ----------
    n : int
        Number of surrogates.
    kind : str
        ``"iaaft"``.
    statistic : str
        ``"prediction_error"`` (smaller for determinism) or ``"exponent"`` (larger for chaos).
    statistic_data : float
        The statistic of the data (NaN when it could not be computed, e.g. no exponent).
    statistic_surrogates : ndarray
        The statistic of every surrogate.
    p_value : float
        One-sided rank p-value: (1 + #surrogates at least as extreme) / (n + 1). NaN (no
        exponent, no prediction) is the least extreme value, for data (p = 1) and surrogates.
    alpha : float
    reject : bool
        p_value <= alpha: the data are unlikely under the linear null.
    params : dict
    warnings : tuple of str
    """

    n: int
    kind: str
    statistic: str
    statistic_data: float
    statistic_surrogates: np.ndarray
    p_value: float
    alpha: float
    reject: bool
    params: dict
    warnings: tuple[str, ...] = ()

    

@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class WolfResult(Result):
    """Largest Lyapunov exponent by Wolf et al. (1985), fixed evolution time.

    Attributes
    ----------
    exponent : float
        Nats per time unit: sum of ln(L1/L0) over the run divided by the time evolved.
    exponent_per_sample, exponent_bits : float
        Nats per sample; bits per time unit (Wolf et al. report bits).
    ci95 : (float, float)
        95 % interval (nats per time unit) from the spread of contiguous blocks of the run and
        the change of the running estimate over its second half.
    method : str
        ``"wolf"``.
    times : ndarray
        Time (time units) at the end of each evolution step.
    running : ndarray
        The running estimate (nats per time unit) after each step: its convergence.
    n_replacements, n_kept, n_failed : int
        Steps whose next neighbour was a replacement within max_angle; steps that kept the
        evolved neighbour (still within the scales); steps where no candidate met the angle or
        the scales (the best available was taken).
    memory : float
        Slope of ln L1 against ln L0 over the steps: about 1 when the separations grow
        exponentially (the final separation remembers the initial one), about 0 for noise. Below
        0.5 the exponent is NaN.
    curve : DivergenceCurve
        The diagnostic curve the exponent is read from, in the form of the other estimators':
        the cumulative log-stretching sum ln(L1/L0) (nats, `log_divergence`, aggregate
        ``"sum"``) against the time evolved (k = evolve, 2 evolve, ... samples over the valid
        steps; one pair per step, no saturation level). Its slope is the exponent.
    fit : FitInfo
        Wolf's estimate as a fit of that curve: the line through the origin and the curve's end
        (slope = the exponent per sample, intercept 0, range the whole run, chosen ``"run"``),
        with its r2 and relative residual against the curve (a straight cumulative sum: a
        steady stretching rate) and the drift of the local slope across the run.
    params : dict
    n_evolutions : int
        Evolution steps of the run (schema 1 called it ``n_points``).
    n_samples : int
    warnings : tuple of str
    """

    exponent: float
    exponent_per_sample: float
    exponent_bits: float
    ci95: tuple[float, float]
    method: str
    times: np.ndarray
    running: np.ndarray
    n_replacements: int
    n_kept: int
    n_failed: int
    memory: float
    curve: DivergenceCurve
    fit: FitInfo
    params: dict
    n_evolutions: int
    n_samples: int
    warnings: tuple[str, ...] = ()

    _renamed = {"n_points": "n_evolutions"}
    _renamed_keys = {"params": {"n_candidates": "n_neighbors"}}


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class SpectrumResult(Result):
    """Lyapunov spectrum from local linear fits (Eckmann et al. 1986; Sano & Sawada 1985).

    Attributes
    ----------
    exponents : ndarray
        All m exponents, largest first, in nats per time unit.
    ci95 : ndarray, shape (m, 2)
        95 % interval per exponent (nats per time unit), from contiguous blocks of the QR chain.
    exponents_reversed : ndarray
        The spectrum of the time-reversed series (NaN when not computed).
    spurious : ndarray of bool
        True for exponents that fail both screens (no sign-reversed counterpart in the
        time-reversed spectrum, and set by the fit's regularisation rather than the data).
    ridge_sensitivity : ndarray
        Relative change of each exponent when the regularisation grows 100-fold.
    zero : int or None
        Index of the exponent identified as the zero exponent of a flow (its interval contains
        0 and it is the closest to 0), or None.
    kaplan_yorke : float
        Kaplan-Yorke dimension, read with `kaplan_yorke_kind`.
    kaplan_yorke_kind : str
        ``"value"`` (every exponent it needs is determined), ``"lower bound"`` (an exponent it
        needs is spurious, but the ones before it already sum to >= 0: D_KY >= kaplan_yorke) or
        ``"not determined"`` (lambda_1 is spurious; kaplan_yorke is NaN).
    exponents_bits : ndarray
        `exponents` in bits per time unit.
    params : dict
    n_evolutions : int
        Steps of the QR chain (schema 1 called it ``n_points``).
    warnings : tuple of str
    """

    exponents: np.ndarray
    ci95: np.ndarray
    exponents_reversed: np.ndarray
    spurious: np.ndarray
    ridge_sensitivity: np.ndarray
    zero: int | None
    kaplan_yorke: float
    kaplan_yorke_kind: str = "value"
    exponents_bits: np.ndarray
    params: dict
    n_evolutions: int
    warnings: tuple[str, ...] = ()

    _bool_arrays = ("spurious",)
    _renamed = {"n_points": "n_evolutions"}


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class PowerSpectrum(Result):
    """One-sided power spectral density of a record.

    Attributes
    ----------
    frequency : ndarray
        Frequencies in cycles per time unit (Hz for a time column in seconds).
    power : ndarray
        Power spectral density, (units of x)^2 per (cycle per time unit); its integral over
        frequency is the variance of x (Parseval).
    method : str
        ``"welch"`` or ``"periodogram"``.
    peaks : tuple of dict
        The largest spectral peaks, strongest first: ``frequency``, ``power``, ``fraction`` (the
        share of the total power within the peak's +- `peak_width` bins), ``contrast`` (peak over
        the median of its surroundings) and ``line`` (contrast >= 100).
    broadband : dict
        ``flatness`` (geometric / arithmetic mean of the PSD, 0 for a line spectrum, 1 for
        white noise), ``fraction_outside_lines`` (share of the power not in spectral lines),
        and ``class``: ``"periodic"``, ``"quasi-periodic"`` or ``"broadband"``.
    params : dict
    warnings : tuple of str
    """

    frequency: np.ndarray
    power: np.ndarray
    method: str
    peaks: tuple
    broadband: dict
    params: dict
    warnings: tuple[str, ...] = ()

    

@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class PoincareResult(Result):
    """Points where a trajectory crosses a section.

    Attributes
    ----------
    times : ndarray
        Crossing times (time units), interpolated between samples.
    points : ndarray, shape (n_points, d)
        The state at each crossing, interpolated.
    kind : str
        ``"plane"`` or ``"stroboscopic"``.
    params : dict
    warnings : tuple of str
    """

    times: np.ndarray
    points: np.ndarray
    kind: str
    params: dict
    warnings: tuple[str, ...] = ()

    
    @property
    def n_points(self) -> int:
        return int(self.times.size)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class ConsensusResult(Result):
    """Largest Lyapunov exponent agreed by several estimators (`nolds_sc.consensus`).

    Attributes
    ----------
    exponent : float
        Combined exponent in nats per time unit (the median of the agreeing estimates); NaN when
        not determined.
    exponent_per_sample, exponent_bits : float
        The same per sample and in bits per time unit.
    ci95 : (float, float)
        Hull of the members' 95 % intervals (nats per time unit): their statistical and their
        systematic spread.
    determined : bool
        False when a check failed; `reason` then says which and what to try.
    reason : str
    trusted : tuple of str
        The members the value rests on.
    members : tuple of dict
        Per member: ``name``, ``dim``, ``exponent``, ``ci95``, ``status`` (the divergence class
        of the curve, "spectrum", "spurious", or "failed: ...").
    rosenstein : LyapunovResult or None
        The Rosenstein estimate at the chosen dimension, with its curve and fit.
    params : dict
    warnings : tuple of str
    """

    exponent: float
    exponent_per_sample: float
    exponent_bits: float
    ci95: tuple[float, float]
    determined: bool
    reason: str
    trusted: tuple[str, ...]
    members: tuple[dict, ...]
    rosenstein: LyapunovResult | None
    params: dict
    warnings: tuple[str, ...] = ()
    method: str = "consensus"

    _row_floats = ("exponent", "ci95")  # of the member rows

    def __post_init__(self):
        Result.__post_init__(self)  # (zero-argument super() fails in a slotted dataclass)
        object.__setattr__(self, "members", tuple(
            {**m, "ci95": (float(m["ci95"][0]), float(m["ci95"][1]))} for m in self.members))

    def __repr__(self):
        state = (f"{self.exponent:.4g} [{self.ci95[0]:.4g}, {self.ci95[1]:.4g}]"
                 if self.determined else f"not determined: {self.reason[:60]}")
        return f"ConsensusResult({state}, trusted={list(self.trusted)})"

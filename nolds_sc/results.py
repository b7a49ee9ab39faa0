"""Result containers returned by the estimators (no numerics here).

EstimateWarning        base class of every warning the estimators emit (and record)
NoScalingRegionWarning the divergence curve has no linear region to fit
FitInfo                the straight-line fit of a divergence curve and its diagnostics
DivergenceCurve        mean log-divergence against the number of steps
LyapunovResult         a largest-Lyapunov-exponent estimate with its evidence
ConsensusResult        the exponent agreed by several estimators, or why it is not determined

All dataclasses are frozen; their arrays are made read-only. ``to_dict()`` gives plain Python
types (lists, floats, None for NaN) ready for ``json.dumps``; ``from_dict`` rebuilds the object.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "EstimateWarning",
    "NoScalingRegionWarning",
    "FitInfo",
    "DivergenceCurve",
    "LyapunovResult",
    "ConsensusResult",
]

LN2 = math.log(2.0)


class EstimateWarning(UserWarning):
    """An estimate was produced, but something about it needs the user's attention."""


class NoScalingRegionWarning(EstimateWarning):
    """The divergence curve has no region of exponential growth: no exponent can be read off it."""


def _readonly(arr, dtype=float) -> np.ndarray:
    a = np.array(arr, dtype=dtype, copy=True)
    a.setflags(write=False)
    return a


def _plain(value: Any) -> Any:
    """Convert numpy scalars/arrays and NaN to JSON-friendly Python values."""
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if math.isfinite(v) else None
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    if dataclasses.is_dataclass(value):
        return value.to_dict()
    return value


def _nan(v):
    return float("nan") if v is None else v


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class FitInfo:
    """Straight-line fit of a divergence curve.

    Attributes
    ----------
    range : (int, int)
        First and last step k of the fitted points (inclusive), in samples.
    slope : float
        Fitted slope in nats per sample (NaN when nothing could be fitted).
    intercept : float
        Fitted value at k = 0, in nats.
    r2 : float
        Coefficient of determination of the fit over `range`.
    chosen : str
        ``"auto"`` (scaling-region detector), ``"user"`` (fit_range given) or ``"none"``.
    scaling_region : bool
        True when `range` satisfies the detector's criteria of a scaling region.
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
        Slopes (nats per sample) over `range` of block-bootstrap resamples of the reference points.
    """

    range: tuple[int, int] | None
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

    def __post_init__(self):
        object.__setattr__(self, "window_slopes", _readonly(self.window_slopes))
        object.__setattr__(self, "bootstrap_slopes", _readonly(self.bootstrap_slopes))
        if self.range is not None:
            object.__setattr__(self, "range", (int(self.range[0]), int(self.range[1])))

    def to_dict(self) -> dict:
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}

    @classmethod
    def from_dict(cls, d: dict) -> "FitInfo":
        d = dict(d)
        for key in ("slope", "intercept", "r2", "drift", "rise", "residual"):
            d[key] = _nan(d[key])
        d["range"] = None if d["range"] is None else tuple(d["range"])
        return cls(**d)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class DivergenceCurve:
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
    statistic : str
        ``"median"`` or ``"mean"``: how ln d(k) was averaged over the pairs.
    saturation_level : float
        Mean ln distance between random pairs of points: the level the curve saturates at.
    """

    steps: np.ndarray
    time: np.ndarray
    log_divergence: np.ndarray
    counts: np.ndarray
    saturation_level: float
    statistic: str = "mean"

    def __post_init__(self):
        object.__setattr__(self, "steps", _readonly(self.steps, int))
        object.__setattr__(self, "time", _readonly(self.time))
        object.__setattr__(self, "log_divergence", _readonly(self.log_divergence))
        object.__setattr__(self, "counts", _readonly(self.counts, int))

    def to_dict(self) -> dict:
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}

    @classmethod
    def from_dict(cls, d: dict) -> "DivergenceCurve":
        d = dict(d)
        d["log_divergence"] = [_nan(v) for v in d["log_divergence"]]
        d["saturation_level"] = _nan(d["saturation_level"])
        return cls(**d)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class LyapunovResult:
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
        distances stay small: periodic motion, exponent <= 0), ``"immediate"`` (neighbours separate
        to the attractor size within one step: noise or undersampling), ``"non-exponential"``
        (growth that is not exponential: red noise, quasi-periodic drift), ``"early"`` (the
        only straight part lies within the embedding window (dim-1)*tau, where the slope is not
        the exponent), ``"flat-short"`` (flat, but over fewer than 20 mean periods: neither an
        exponent nor "bounded" can be claimed), ``"short-record"`` (exponential, but the record
        spans fewer than `divergence.MIN_LYAPUNOV_TIMES` e-folding times of the estimate: not
        determined), ``"stalled"`` (exponential, but after the straight part the curve stops rising far
        below saturation: the fit followed a small component, not the whole motion; not
        determined, `divergence.STALL_FRACTION`), ``"contradicted"`` (the CLI's cross-check) or
        ``"user-range"``.
    curve : DivergenceCurve
        The diagnostic curve the exponent was read from.
    fit : FitInfo
        The fit, its range, quality and sensitivity.
    params : dict
        Parameters actually used (dim, tau, theiler, dt, max_steps, metric, ...) and ``auto``,
        the list of those chosen automatically.
    n_points : int
        Number of reference points (delay vectors whose neighbours were followed).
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
    n_points: int
    n_samples: int
    half_exponents: tuple[float, float] = (float("nan"), float("nan"))
    by_radius: tuple[dict, ...] = ()
    warnings: tuple[str, ...] = ()

    def __post_init__(self):
        object.__setattr__(self, "by_radius", tuple(dict(r) for r in self.by_radius))
        object.__setattr__(self, "ci95", (float(self.ci95[0]), float(self.ci95[1])))
        object.__setattr__(self, "half_exponents",
                           (float(self.half_exponents[0]), float(self.half_exponents[1])))
        object.__setattr__(self, "warnings", tuple(self.warnings))
        object.__setattr__(self, "params", dict(self.params))

    @property
    def ci95_per_sample(self) -> tuple[float, float]:
        dt = self.params["dt"]
        return (self.ci95[0] * dt, self.ci95[1] * dt)

    def to_dict(self) -> dict:
        out = {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "LyapunovResult":
        d = dict(d)
        for key in ("exponent", "exponent_per_sample", "exponent_bits"):
            d[key] = _nan(d[key])
        d["ci95"] = tuple(_nan(v) for v in d["ci95"])
        d["half_exponents"] = tuple(_nan(v) for v in d["half_exponents"])
        d["by_radius"] = tuple(
            {**r, "exponent": _nan(r["exponent"]), "ci95": [_nan(v) for v in r["ci95"]]}
            for r in d.get("by_radius", ()))
        d["curve"] = DivergenceCurve.from_dict(d["curve"])
        d["fit"] = FitInfo.from_dict(d["fit"])
        d["warnings"] = tuple(d["warnings"])
        return cls(**d)


def _arrays_to_readonly(obj, names, dtype=float):
    for name in names:
        object.__setattr__(obj, name, _readonly(getattr(obj, name), dtype))


class _Serializable:
    """to_dict / from_dict for dataclasses whose fields are arrays, numbers, strings, dicts."""

    __slots__ = ()
    _float_arrays: tuple = ()

    def to_dict(self) -> dict:
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}

    @classmethod
    def from_dict(cls, d: dict):
        d = dict(d)
        for key in cls._float_arrays:
            d[key] = np.array([[_nan(v) for v in row] if isinstance(row, list) else _nan(row)
                               for row in d[key]], float)
        for key, value in list(d.items()):
            if key not in cls._float_arrays and value is None and key not in ("rule",):
                d[key] = float("nan")
            if key == "warnings":
                d[key] = tuple(value)
        return cls(**d)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class DelayCurve(_Serializable):
    """A curve against the delay: autocorrelation or average mutual information.

    Attributes
    ----------
    kind : str
        ``"autocorrelation"`` (dimensionless) or ``"mutual_information"`` (nats).
    lags : ndarray of int
        0, 1, ..., max_lag (samples).
    values : ndarray
        The curve.
    params : dict
        Parameters used (max_lag, bins, binning, n_samples).
    warnings : tuple of str
    """

    kind: str
    lags: np.ndarray
    values: np.ndarray
    params: dict
    warnings: tuple[str, ...] = ()

    _float_arrays = ("values",)

    def __post_init__(self):
        _arrays_to_readonly(self, ("values",))
        _arrays_to_readonly(self, ("lags",), int)
        object.__setattr__(self, "warnings", tuple(self.warnings))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class DelayChoice(_Serializable):
    """A delay chosen from a DelayCurve by a rule.

    Attributes
    ----------
    tau : int
        The delay in samples.
    rule : str
        The rule that chose it (``"first_minimum"``, ``"first_zero"``, ``"1/e"``) or the fallback.
    fallback : bool
        True when the rule found nothing and the documented fallback was used.
    curve : DelayCurve
    warnings : tuple of str
    """

    tau: int
    rule: str
    fallback: bool
    curve: DelayCurve
    warnings: tuple[str, ...] = ()

    def __post_init__(self):
        object.__setattr__(self, "warnings", tuple(self.warnings))

    @classmethod
    def from_dict(cls, d: dict):
        d = dict(d)
        d["curve"] = DelayCurve.from_dict(d["curve"])
        d["warnings"] = tuple(d["warnings"])
        return cls(**d)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class FNNResult(_Serializable):
    """False nearest neighbours (Kennel, Brown & Abarbanel 1992) against the dimension.

    Attributes
    ----------
    dims : ndarray of int
        Embedding dimensions m tested.
    fraction_rtol : ndarray
        Fraction of neighbours (in m dimensions) whose distance grows by more than `rtol` times
        when the (m+1)-th coordinate is added (criterion 1).
    fraction_atol : ndarray
        Fraction whose (m+1)-dimensional distance exceeds `atol` times the series' standard
        deviation (criterion 2).
    fraction : ndarray
        Fraction false by either criterion (the combined test).
    n_pairs : ndarray of int
        Pairs with nonzero m-dimensional distance that entered each fraction.
    params : dict
    warnings : tuple of str
    """

    dims: np.ndarray
    fraction_rtol: np.ndarray
    fraction_atol: np.ndarray
    fraction: np.ndarray
    n_pairs: np.ndarray
    params: dict
    warnings: tuple[str, ...] = ()

    _float_arrays = ("fraction_rtol", "fraction_atol", "fraction")

    def __post_init__(self):
        _arrays_to_readonly(self, ("fraction_rtol", "fraction_atol", "fraction"))
        _arrays_to_readonly(self, ("dims", "n_pairs"), int)
        object.__setattr__(self, "warnings", tuple(self.warnings))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class CaoResult(_Serializable):
    """Cao's (1997) E1 and E2 against the dimension.

    Attributes
    ----------
    dims : ndarray of int
        d = 1, 2, ...
    E1 : ndarray
        E(d+1) / E(d): saturates near 1 from the minimum embedding dimension on.
    E2 : ndarray
        E*(d+1) / E*(d): close to 1 at every d for stochastic data.
    params : dict
    warnings : tuple of str
    """

    dims: np.ndarray
    E1: np.ndarray
    E2: np.ndarray
    params: dict
    warnings: tuple[str, ...] = ()

    _float_arrays = ("E1", "E2")

    def __post_init__(self):
        _arrays_to_readonly(self, ("E1", "E2"))
        _arrays_to_readonly(self, ("dims",), int)
        object.__setattr__(self, "warnings", tuple(self.warnings))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class DimensionChoice(_Serializable):
    """An embedding dimension chosen from an FNNResult or a CaoResult.

    Attributes
    ----------
    dim : int
    method : str
        ``"fnn"`` or ``"cao"``.
    rule : str
        What chose it, e.g. ``"fraction <= 0.01"`` or ``"E1 >= 0.9"``, or the fallback.
    fallback : bool
    dims, values : ndarray
        The curve the choice was read from (FNN combined fraction, or Cao's E1).
    warnings : tuple of str
    """

    dim: int
    method: str
    rule: str
    fallback: bool
    dims: np.ndarray
    values: np.ndarray
    warnings: tuple[str, ...] = ()

    _float_arrays = ("values",)

    def __post_init__(self):
        _arrays_to_readonly(self, ("values",))
        _arrays_to_readonly(self, ("dims",), int)
        object.__setattr__(self, "warnings", tuple(self.warnings))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class SpaceTimeResult(_Serializable):
    """Space-time separation plot (Provenzale et al. 1992).

    Attributes
    ----------
    time_lags : ndarray of int
        Time separations Δ (samples).
    fractions : ndarray
        Probabilities p of the contour lines (e.g. 0.01, 0.1, 0.5).
    distances : ndarray, shape (len(fractions), len(time_lags))
        Distance below which a fraction p of the pairs (i, i + Δ) lie.
    params : dict
    warnings : tuple of str
    """

    time_lags: np.ndarray
    fractions: np.ndarray
    distances: np.ndarray
    params: dict
    warnings: tuple[str, ...] = ()

    _float_arrays = ("fractions", "distances")

    def __post_init__(self):
        _arrays_to_readonly(self, ("fractions", "distances"))
        _arrays_to_readonly(self, ("time_lags",), int)
        object.__setattr__(self, "warnings", tuple(self.warnings))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class SurrogateResult(_Serializable):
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

    _float_arrays = ("statistic_surrogates",)

    def __post_init__(self):
        _arrays_to_readonly(self, ("statistic_surrogates",))
        object.__setattr__(self, "warnings", tuple(self.warnings))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class WolfResult(_Serializable):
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
    params : dict
    n_points, n_samples : int
    warnings : tuple of str
    """

    exponent: float
    exponent_per_sample: float
    exponent_bits: float
    ci95: tuple
    method: str
    times: np.ndarray
    running: np.ndarray
    n_replacements: int
    n_kept: int
    n_failed: int
    memory: float
    params: dict
    n_points: int
    n_samples: int
    warnings: tuple[str, ...] = ()

    _float_arrays = ("times", "running")

    def __post_init__(self):
        _arrays_to_readonly(self, ("times", "running"))
        object.__setattr__(self, "ci95", (float(self.ci95[0]), float(self.ci95[1])))
        object.__setattr__(self, "warnings", tuple(self.warnings))

    @classmethod
    def from_dict(cls, d: dict):
        d = dict(d)
        d["ci95"] = tuple(_nan(v) for v in d["ci95"])
        for key in ("exponent", "exponent_per_sample", "exponent_bits"):
            d[key] = _nan(d[key])
        d["times"] = np.array(d["times"], float)
        d["running"] = np.array([_nan(v) for v in d["running"]], float)
        d["memory"] = _nan(d["memory"])
        d["warnings"] = tuple(d["warnings"])
        return cls(**d)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class SpectrumResult(_Serializable):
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
    n_points : int
        Steps of the QR chain.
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
    n_points: int
    warnings: tuple[str, ...] = ()

    _float_arrays = ("exponents", "ci95", "exponents_reversed", "exponents_bits",
                     "ridge_sensitivity")

    def __post_init__(self):
        _arrays_to_readonly(self, ("exponents", "ci95", "exponents_reversed", "exponents_bits",
                                   "ridge_sensitivity"))
        _arrays_to_readonly(self, ("spurious",), bool)
        object.__setattr__(self, "warnings", tuple(self.warnings))

    @classmethod
    def from_dict(cls, d: dict):
        d = dict(d)
        for key in cls._float_arrays:
            d[key] = np.array([[_nan(v) for v in row] if isinstance(row, list) else _nan(row)
                               for row in d[key]], float)
        d["kaplan_yorke"] = _nan(d["kaplan_yorke"])
        d["warnings"] = tuple(d["warnings"])
        return cls(**d)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PowerSpectrum(_Serializable):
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

    _float_arrays = ("frequency", "power")

    def __post_init__(self):
        _arrays_to_readonly(self, ("frequency", "power"))
        object.__setattr__(self, "peaks", tuple(dict(p) for p in self.peaks))
        object.__setattr__(self, "warnings", tuple(self.warnings))


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class PoincareResult(_Serializable):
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

    _float_arrays = ("times", "points")

    def __post_init__(self):
        _arrays_to_readonly(self, ("times", "points"))
        object.__setattr__(self, "warnings", tuple(self.warnings))

    @property
    def n_points(self) -> int:
        return int(self.times.size)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False)
class ConsensusResult:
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

    def __post_init__(self):
        object.__setattr__(self, "ci95", (float(self.ci95[0]), float(self.ci95[1])))
        object.__setattr__(self, "trusted", tuple(self.trusted))
        object.__setattr__(self, "members", tuple(
            {**m, "ci95": (float(m["ci95"][0]), float(m["ci95"][1]))} for m in self.members))
        object.__setattr__(self, "warnings", tuple(self.warnings))
        object.__setattr__(self, "params", dict(self.params))

    def __repr__(self):
        state = (f"{self.exponent:.4g} [{self.ci95[0]:.4g}, {self.ci95[1]:.4g}]"
                 if self.determined else f"not determined: {self.reason[:60]}")
        return f"ConsensusResult({state}, trusted={list(self.trusted)})"

    def to_dict(self) -> dict:
        return {f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self)}

    @classmethod
    def from_dict(cls, d: dict) -> "ConsensusResult":
        d = dict(d)
        for key in ("exponent", "exponent_per_sample", "exponent_bits"):
            d[key] = _nan(d[key])
        d["ci95"] = tuple(_nan(v) for v in d["ci95"])
        d["members"] = tuple({**m, "exponent": _nan(m["exponent"]),
                              "ci95": tuple(_nan(v) for v in m["ci95"])} for m in d["members"])
        d["rosenstein"] = (None if d["rosenstein"] is None
                           else LyapunovResult.from_dict(d["rosenstein"]))
        d["trusted"] = tuple(d["trusted"])
        d["warnings"] = tuple(d["warnings"])
        return cls(**d)

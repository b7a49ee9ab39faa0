"""Result containers of the Hurst exponent (R/S) and DFA (no numerics here; returned by
nolds_sc.fluctuation.hurst_rs and dfa, and importable from there).

CrossoverWarning  the fluctuation function bends inside the fit range: two exponents, not one
HurstResult       the R/S estimate with its fluctuation function, fit and interval
DFAResult         the DFA estimate with its fluctuation function, fit and interval
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._results_base import EstimateWarning, Result

__all__ = ["CrossoverWarning", "HurstResult", "DFAResult"]


class CrossoverWarning(EstimateWarning):
    """The fluctuation function bends inside the fit range: two exponents, not one."""


_DOC_ATTRS = """
    scales : ndarray of int
        Window sizes n (samples) of the curve.
    log_scales : ndarray
        ln n.
    log_fluctuation : ndarray
        The fitted curve: ln F(n) (DFA), ln (R/S)_n - ln E(R/S)_n (corrected R/S) or
        ln (R/S)_n (uncorrected); NaN where undefined.
    n_windows : ndarray of int
        Windows behind each point.
    fit : dict
        ``fit_range`` (first and last n fitted; schema 1: ``range``), ``n_scales``, ``slope``, ``intercept``, ``r2``,
        ``se`` (jackknife standard error of the slope), ``halves`` (slopes of the lower and
        upper halves of the range), ``chosen`` (``"auto"`` or ``"user"``).
    jackknife : ndarray
        The G leave-one-block-out exponents.
    params : dict
        Everything used (order, overlap, correction, scales rule, n_samples, blocks).
    warnings : tuple of str
"""


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class HurstResult(Result):
    __doc__ = """Hurst exponent from rescaled-range analysis.

    Attributes
    ----------
    hurst : float
        H (0.5 for white noise; > 0.5 persistent, < 0.5 anti-persistent).
    ci95 : (float, float)
        95 % jackknife interval.
    expected : ndarray
        ln E(R/S)_n of white noise (Anis-Lloyd-Peters), per scale.""" + _DOC_ATTRS

    hurst: float
    ci95: tuple[float, float]
    scales: np.ndarray
    log_scales: np.ndarray
    log_fluctuation: np.ndarray
    expected: np.ndarray
    n_windows: np.ndarray
    fit: dict
    jackknife: np.ndarray
    params: dict
    warnings: tuple[str, ...] = ()

    _int_arrays = ("scales", "n_windows")
    _renamed_keys = {"fit": {"range": "fit_range"}}



@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class DFAResult(Result):
    __doc__ = """Detrended fluctuation analysis.

    Attributes
    ----------
    alpha : float
        The DFA exponent (fGn: alpha = H; white noise 0.5; fBm/random walk: H + 1).
    ci95 : (float, float)
        95 % jackknife interval.""" + _DOC_ATTRS

    alpha: float
    ci95: tuple[float, float]
    scales: np.ndarray
    log_scales: np.ndarray
    log_fluctuation: np.ndarray
    n_windows: np.ndarray
    fit: dict
    jackknife: np.ndarray
    params: dict
    warnings: tuple[str, ...] = ()

    _int_arrays = ("scales", "n_windows")
    _renamed_keys = {"fit": {"range": "fit_range"}}

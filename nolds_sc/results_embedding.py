"""Result containers of the embedding choices (no numerics here).

DelayCurve        autocorrelation or mutual information against the delay
DelayChoice       a delay chosen from a DelayCurve by a rule
FNNResult         false nearest neighbours against the dimension
CaoResult         Cao's E1 and E2 against the dimension
DimensionChoice   a dimension chosen from an FNNResult or a CaoResult
SpaceTimeResult   the space-time separation plot (the Theiler window's evidence)

Frozen dataclasses on the one result base (nolds_sc._results_base.Result): read-only arrays,
``to_dict()`` with None for NaN, ``from_dict`` back, a short repr. Also importable from
nolds_sc.results, where they lived before.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._results_base import Result

__all__ = ["DelayCurve", "DelayChoice", "FNNResult", "CaoResult", "DimensionChoice",
           "SpaceTimeResult"]


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class DelayCurve(Result):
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

    _int_arrays = ("lags",)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class DelayChoice(Result):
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


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class FNNResult(Result):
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

    _int_arrays = ("dims", "n_pairs")


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class CaoResult(Result):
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

    _int_arrays = ("dims",)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class DimensionChoice(Result):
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

    _int_arrays = ("dims",)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class SpaceTimeResult(Result):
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

    _int_arrays = ("time_lags",)

"""Result containers of the correlation dimension (no numerics here).

NoSaturationWarning         the slope does not saturate with the embedding dimension
CorrelationFit              the scaling-region fit of ln C against ln r for one dimension
CorrelationDimensionResult  the estimate with the curves it was read from

Frozen dataclasses with read-only arrays on the one result base (`nolds_sc._results_base`):
``to_dict()`` gives plain Python types (None for NaN) ready for ``json.dumps``, ``from_dict``
reads it back. Returned by `nolds_sc.corrdim.correlation_dimension`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._results_base import EstimateWarning, Result, _readonly

__all__ = ["NoSaturationWarning", "CorrelationFit", "CorrelationDimensionResult"]


class NoSaturationWarning(EstimateWarning):
    """The correlation-sum slope does not saturate with the embedding dimension."""


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class CorrelationFit(Result):
    """Scaling-region fit of ln C against ln r for one embedding dimension.

    Attributes
    ----------
    dim : int
    fit_range : (int, int) or None
        First and last radius index of the fit (inclusive), None without a scaling region.
    radius_range : (float, float) or None
        The radii at those indices (units of x).
    slope : float
        d ln C / d ln r over the range (the GP estimate at this dimension; NaN without a region).
    intercept : float
        ln C at r = 1 of the fitted line.
    r2 : float
        Coefficient of determination of the line over the range.
    drift : float
        Range of the quarter-window slopes over the slope (the detector's straightness).
    residual : float
        RMS residual over the rise of ln C.
    window_slopes : ndarray
        Slopes with both ends of the range moved by about 10 %.
    takens : float
        Takens–Theiler estimate at the upper end of the range.
    pairs : int
        Pairs within the smallest radius of the range.
    """

    dim: int
    fit_range: tuple[int, int] | None
    radius_range: tuple[float, float] | None
    slope: float
    intercept: float
    r2: float
    drift: float
    residual: float
    window_slopes: np.ndarray = field(default_factory=lambda: _readonly([]))
    takens: float = float("nan")
    pairs: int = 0

    _renamed = {"range": "fit_range"}


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class CorrelationDimensionResult(Result):
    """Correlation dimension of a series with the curves it was read from.

    Attributes
    ----------
    dimension : float
        The estimate of `method` (NaN when not determined; `reason` says why).
    ci95 : (float, float)
        95 % interval (see the module notes; NaN when not determined).
    method : str
        ``"gp"`` (Grassberger–Procaccia slope) or ``"takens"`` (Takens–Theiler ML).
    gp_dimension, takens_dimension : float
        Both estimates (each NaN when its slopes do not saturate).
    gp_ci95, takens_ci95 : (float, float)
    saturated : bool
        True when the values of `method` reach a plateau in the dimension.
    saturation_dim : int or None
        First embedding dimension of the plateau.
    plateau_dims : ndarray of int
        The dimensions averaged.
    reason : str or None
        Why no dimension was determined.
    dims : ndarray of int
        Embedding dimensions m.
    slopes : ndarray
        Fitted GP slope per dimension (NaN without a scaling region).
    takens : ndarray
        Takens–Theiler estimate per dimension at the upper end of its scaling region.
    fit : tuple of CorrelationFit
        The fit of every dimension.
    radii : ndarray, shape (n_dims, n_radii)
        Radius grid of each dimension (units of x).
    correlation_sum : ndarray, shape (n_dims, n_radii)
        C_m(r) (fraction of the admissible pairs within r).
    pair_counts : ndarray of int, shape (n_dims, n_radii)
        Pairs within r.
    local_slopes : ndarray, shape (n_dims, n_radii)
        d ln C / d ln r by central differences (NaN where fewer than `min_count` pairs).
    n_samples : int
        Samples of the series (schema 1: ``n_points``).
    n_references : int
        Reference points (schema 1: ``n_ref``).
    params : dict
        Parameters used (tau, theiler, chosen automatically when ``auto`` lists them).
    warnings : tuple of str
    """

    dimension: float
    ci95: tuple[float, float]
    method: str
    gp_dimension: float
    gp_ci95: tuple[float, float]
    takens_dimension: float
    takens_ci95: tuple[float, float]
    saturated: bool
    saturation_dim: int | None
    plateau_dims: np.ndarray
    reason: str | None
    dims: np.ndarray
    slopes: np.ndarray
    takens: np.ndarray
    fit: tuple[CorrelationFit, ...]
    radii: np.ndarray
    correlation_sum: np.ndarray
    pair_counts: np.ndarray
    local_slopes: np.ndarray
    n_samples: int
    n_references: int
    params: dict
    warnings: tuple[str, ...] = ()

    _int_arrays = ("dims", "plateau_dims", "pair_counts")
    _renamed = {"n_points": "n_samples", "n_ref": "n_references"}
    _renamed_keys = {"params": {"n_ref": "n_references"}}

    def __repr__(self):  # the curves are (n_dims, n_radii) arrays: a summary, not 20k characters
        state = (f"{self.dimension:.4g} [{self.ci95[0]:.4g}, {self.ci95[1]:.4g}]"
                 if self.reason is None else f"not determined: {self.reason[:60]}")
        return (f"CorrelationDimensionResult({self.method} {state}, dims={self.dims.tolist()}, "
                f"n_samples={self.n_samples}, n_references={self.n_references}, warnings={len(self.warnings)})")

"""Correlation dimension (Grassberger & Procaccia 1983) and its Takens–Theiler ML estimate.

correlation_dimension      C(r) over a range of embedding dimensions, the scaling region of each,
                           the saturation of the slope with dimension, an interval
correlation_sums           the pair counts C(r) of one embedding (the curve without the decision)
takens_theiler             the Takens–Theiler estimate D(r) = C(r) / int_0^r C(s)/s ds of a curve
corrdim_min_length         the shortest series correlation_dimension accepts
plot_corrdim               the local slopes with the fits (nolds_sc.plots_corrdim)
CorrelationDimensionResult, CorrelationFit, NoSaturationWarning   (nolds_sc.results_corrdim)

Algorithm. For each embedding dimension m the correlation sum is

    C_m(r) = #{pairs (i, j): |i - j| > theiler, ||X_i - X_j|| <= r} / #{pairs: |i - j| > theiler}

with i over the reference points and j over every delay vector. The pair counts come from one
kd-tree range search per reference point at the largest radius, every found pair falling into
the bin of its distance on a geometric grid of `n_radii` radii, so all radii are counted at once
(O(N log N) time for the tree, O(N) memory; never a distance matrix). The reference points are
all delay vectors, or a seeded random subset of `n_references` of them (sorted in time) when counting
every pair would exceed `max_pairs` pairs per dimension; the neighbours are always every vector.
The Theiler window (Theiler 1986) removes pairs close in time, which on a finely sampled flow
otherwise make C(r) scale with dimension 1 at small r.

The grid of each dimension runs from the radius at which about 10 reference points have a
neighbour (a quantile of the nearest-neighbour distances) to the radius that holds the fraction
`c_max` of the pairs (from a sample of random pairs). Points of ln C with fewer than
`min_count` pairs are left out (statistical noise). The scaling region of ln C against ln r is
found by the detector the exponent estimators use (`nolds_sc.fit.find_scaling_region`), with a
stricter straightness (`max_drift` 0.1: the slope may change by at most 10 % across the region)
and at least a factor `min_span` (4) in r; the fitted slope is the dimension estimate nu(m).

Saturation. nu(m) rises with m until m exceeds the attractor's dimension, then stays. The
plateau is the longest run of the highest dimensions that have a scaling region (at least
`min_plateau`, default 3) whose values lie within `plateau_tol` (5 %) of their mean; the
estimate is that mean, and the saturation dimension the first of the run. Without a plateau
(white noise: nu(m) ~ m; a too-short record: no scaling region at the higher dimensions) the
dimension is NaN and `reason` says why. An estimate above 2 log10(N) (Eckmann & Ruelle 1992:
the most a record of N points can show) is NaN as well.

Interval (95 %). The quadrature sum, on each side, of three parts: (1) the 2.5 / 97.5 %
percentiles of a block bootstrap over the reference points (blocks contiguous in time,
resampled with replacement, the same resample for every dimension; the estimate recomputed from
the resampled pair counts over the same fit ranges): the statistical error; (2) the mean, over
the plateau dimensions, of the slope change when both ends of the fit range move by 10 %: the
dependence on the scaling region; (3) half the range of nu(m) over the plateau: what the
dimension still changes. It does not include the bias of a finite record at the radii where
the scaling region lies (lacunarity, the approach to the small-r limit): see the tutorial.

Takens–Theiler. The maximum-likelihood estimate of a power law C ~ r^D from the pairs within
r (Takens 1985) is D = -1 / <ln(d / r)>; with binned counts it becomes
D(r) = C(r) / int_0^r C(s)/s ds, the integral done exactly for C a power law between grid
points (Theiler 1988; TISEAN's c2t). Here D(r) is read at the upper end of each dimension's
scaling region and goes through the same plateau, interval and warnings; ``method="takens"``
makes it the reported `dimension` (``takens_dimension`` always holds it).

References
----------
P. Grassberger & I. Procaccia, "Characterization of strange attractors", Phys. Rev. Lett. 50
(1983) 346-349; "Measuring the strangeness of strange attractors", Physica D 9 (1983) 189-208.
F. Takens, "On the numerical determination of the dimension of an attractor", Lecture Notes in
Mathematics 1125 (1985) 99-106.
J. Theiler, "Spurious dimension from correlation algorithms applied to limited time-series
data", Phys. Rev. A 34 (1986) 2427-2432.
J. Theiler, "Lacunarity in a best estimator of fractal dimension", Phys. Lett. A 133 (1988)
195-200.
J.-P. Eckmann & D. Ruelle, "Fundamental limitations for estimating dimensions and Lyapunov
exponents in dynamical systems", Physica D 56 (1992) 185-187.
"""
from __future__ import annotations

import warnings as _warnings

import numpy as np

from . import _kernels
from ._kernels.corrdim import node_time_ranges, pair_count_blocks
from ._validation import as_rng, as_series, check_int, check_min_length, check_positive
from .embed import delay_embed
from .corrdim_decision import _bootstrap, _decide, _fit_dimension, takens_theiler
from .neighbors import build_tree, knn_theiler, metric_code
from .plots_corrdim import plot_corrdim
from .renames import take_renamed
from .results import EstimateWarning, NoScalingRegionWarning
from .results_corrdim import CorrelationDimensionResult, CorrelationFit, NoSaturationWarning

__all__ = [
    "correlation_dimension",
    "correlation_sums",
    "takens_theiler",
    "corrdim_min_length",
    "CorrelationDimensionResult",
    "CorrelationFit",
    "NoSaturationWarning",
    "plot_corrdim",
    "CORRDIM_DETECTOR",
    "MIN_POINTS",
]

#: Delay vectors (beyond the Theiler window) the largest dimension must leave.
MIN_POINTS = 100

#: Points per kd-tree leaf (speed only).
LEAF_SIZE = 32

#: Scaling-region detector thresholds for ln C against the index of ln r (see the module notes).
CORRDIM_DETECTOR = {"min_rise": 0.5, "max_drift": 0.1, "max_residual": 0.03}


def corrdim_min_length(*, max_dim: int, tau: int, theiler: int) -> int:
    """Shortest series `correlation_dimension` accepts: (max_dim - 1) tau + 2 (theiler + 1) + 100."""
    return (max_dim - 1) * tau + 2 * (theiler + 1) + MIN_POINTS


# ------------------------------------------------------------------------------------------
# the curve


def _pairs_per_ref(refs, m, theiler):
    """Admissible neighbours j in [0, m) with |i - j| > theiler of each reference i."""
    lo = np.maximum(refs - theiler, 0)
    hi = np.minimum(refs + theiler, m - 1)
    return (m - (hi - lo + 1)).astype(np.int64)


def _auto_radii(pts, refs, theiler, code, n_radii, c_max, rng, n_sample=20000):
    """Geometric grid from the ~10-th smallest nearest-neighbour distance of the references to
    the distance holding the fraction c_max of random pairs."""
    m = pts.shape[0]
    i = rng.integers(0, m, size=3 * n_sample)
    j = rng.integers(0, m, size=3 * n_sample)
    keep = np.abs(i - j) > theiler
    i, j = i[keep][:n_sample], j[keep][:n_sample]
    diff = pts[i] - pts[j]
    dist = np.sqrt((diff * diff).sum(axis=1)) if code == _kernels.EUCLIDEAN else np.abs(diff).max(axis=1)
    r_hi = float(np.quantile(dist, c_max)) if dist.size else 0.0
    if not r_hi > 0:
        pos = dist[dist > 0]
        if pos.size == 0:
            raise ValueError("every pair of delay vectors is at distance 0 (a constant or "
                             "almost constant series); no dimension can be measured")
        r_hi = float(np.quantile(pos, c_max))
    tree = build_tree(pts, LEAF_SIZE)
    _, nn = knn_theiler(pts, refs, 1, theiler, code, tree=tree)
    nn = nn[:, 0]
    nn = nn[np.isfinite(nn) & (nn > 0)]
    r_lo = float(np.quantile(nn, min(0.5, 10.0 / refs.size))) if nn.size else r_hi / 100.0
    r_lo = min(r_lo, r_hi / 4.0)
    return np.geomspace(r_lo, r_hi, n_radii), tree


def _count(pts, refs, edges, radii, theiler, code, tree=None):
    if tree is None:
        tree = build_tree(pts, LEAF_SIZE)
    r2 = radii * radii if code == _kernels.EUCLIDEAN else radii.copy()
    tmin, tmax = node_time_ranges(tree[0], tree[1], tree[2], tree[3])
    return pair_count_blocks(pts, *tree, tmin, tmax, refs, edges, np.ascontiguousarray(r2),
                             int(theiler), code)


def correlation_sums(points, radii, *, theiler: int = 0, refs=None, metric: str = "euclidean"):
    """Pair counts within each radius, the Theiler window excluded: the raw GP curve.

    Parameters
    ----------
    points : array_like, shape (n, d)
        Points in time order (for example ``delay_embed(x, dim=dim, tau=tau)``).
    radii : array_like
        Ascending positive radii (units of the points).
    theiler : int
        Pairs with |i - j| <= theiler are excluded (samples).
    refs : array_like of int or None
        Reference rows (default: all); each counts its neighbours among all rows.
    metric : {"euclidean", "chebyshev"}

    Returns
    -------
    counts : ndarray of int64, shape (len(radii),)
        Ordered pairs (i in refs, j any row) with distance <= r.
    total : int
        Admissible ordered pairs (the normaliser of C(r)).
    """
    from ._validation import as_points

    pts = as_points(points)
    radii = _check_radii(radii)
    theiler = check_int(theiler, "theiler", minimum=0)
    code = metric_code(metric)
    m = pts.shape[0]
    refs = np.arange(m, dtype=np.int64) if refs is None else np.asarray(refs, np.int64)
    if refs.size and (refs.min() < 0 or refs.max() >= m):
        raise ValueError(f"refs must be row indices in [0, {m - 1}]")
    edges = np.array([0, refs.size], np.int64)
    hist = _count(pts, refs, edges, radii, theiler, code)
    return np.cumsum(hist.sum(axis=0)), int(_pairs_per_ref(refs, m, theiler).sum())


def _check_radii(radii):
    r = np.asarray(radii, dtype=float).reshape(-1)
    if r.size < 2 or not np.all(np.isfinite(r)) or np.any(r <= 0) or np.any(np.diff(r) <= 0):
        raise ValueError(f"radii must be at least 2 positive, finite, strictly ascending values, "
                         f"got {np.asarray(radii).tolist()!r}")
    return r


def _check_geometric(r):
    """The fits count grid points and turn slopes per step into slopes per unit of ln r with
    one step size: the radii of `correlation_dimension` must be geometrically spaced."""
    h = np.diff(np.log(r))
    if np.ptp(h) > 0.01 * h.mean():
        raise ValueError(f"radii must be geometrically spaced (a constant ratio between "
                         f"neighbours; ratios here from {np.exp(h.min()):.4g} to "
                         f"{np.exp(h.max()):.4g}); use np.geomspace(r_min, r_max, n)")
    return r


def _check_dims(dims):
    try:
        d = sorted({check_int(v, "dims", minimum=1) for v in dims})
    except TypeError:
        raise TypeError(f"dims must be an iterable of integers, got {dims!r}") from None
    if not d:
        raise ValueError("dims is empty; give at least one embedding dimension, e.g. range(1, 9)")
    return np.array(d, np.int64)


def correlation_dimension(x, *, dims=range(1, 9), tau: int | None = None,
                          theiler: int | None = None, dt: float = 1.0, radii=None,
                          n_radii: int = 40, c_max: float = 0.01, n_references: int | None = None,
                          max_pairs: float = 1e7, method: str = "gp",
                          metric: str = "euclidean", min_count: int = 20, min_span: float = 4.0,
                          plateau_tol: float = 0.05, min_plateau: int = 3, n_boot: int = 200,
                          random_state=0, detector: dict | None = None, **deprecated
                          ) -> CorrelationDimensionResult:
    """Correlation dimension of a scalar series (Grassberger & Procaccia 1983).

    ``correlation_dimension(x) -> CorrelationDimensionResult``: C(r) for every embedding
    dimension in `dims`, the scaling region of each, the plateau of the slope in the dimension,
    the estimate with a 95 % interval, and the Takens–Theiler ML estimate beside it.

    Parameters
    ----------
    x : array_like, shape (n,)
        The series (any real dtype, list or pandas Series).
    dims : iterable of int
        Embedding dimensions m (default 1..8).
    tau : int or None
        Delay in samples; None chooses it as the exponents do (`nolds_sc.selection`: 1 for
        maps, else the first minimum of the mutual information).
    theiler : int or None
        Theiler window in samples; None: `nolds_sc.theiler.default_theiler`.
    dt : float
        Sampling interval (time units); recorded only (the dimension has no unit).
    radii : array_like or None
        Ascending radii (units of x) used for every dimension, geometrically spaced (the
        detector's windows count grid points); None: `n_radii` radii per dimension, geometric,
        from the nearest-neighbour scale to the radius holding `c_max` of the pairs.
    n_radii : int
        Radii of the automatic grid.
    c_max : float
        Fraction of pairs within the largest automatic radius (0 < c_max <= 1).
    n_references : int or None
        Reference points (a seeded random subset, sorted in time); None: all points, or as many
        as keep the counted pairs near `max_pairs` per dimension.
    max_pairs : float
        Target number of pairs counted per dimension when `n_references` is None:
        n_references = max(1000, max_pairs / (N c_max)), at most all points.
    method : {"gp", "takens"}
        Which estimate is reported as `dimension`.
    metric : {"euclidean", "chebyshev"}
    min_count : int
        Points of ln C with fewer pairs are left out of the fits.
    min_span : float
        A scaling region spans at least this factor in r.
    plateau_tol : float
        Relative spread allowed over the plateau of the slopes.
    min_plateau : int
        Dimensions the plateau must have.
    n_boot : int
        Block-bootstrap resamples of the reference points.
    random_state : None, int or Generator
        Seeds the reference subset, the random pairs of the grid and the bootstrap.
    detector : dict or None
        Overrides of `CORRDIM_DETECTOR` (keys of ``nolds_sc.fit.find_scaling_region``).
    **deprecated
        ``n_ref``, the old name of `n_references` (DeprecationWarning; `nolds_sc.renames`).

    Returns
    -------
    CorrelationDimensionResult

    Raises
    ------
    ValueError
        Below `corrdim_min_length`, for NaN or infinite samples, a constant series or a bad
        parameter.

    Warns
    -----
    NoSaturationWarning
        No plateau (the dimension is NaN; `reason` says why).
    NoScalingRegionWarning
        Some dimensions have no scaling region.

    Notes
    -----
    See the module notes for the algorithm, the plateau rule and the interval. Pitfalls: a
    Theiler window shorter than the autocorrelation time gives a spurious low dimension on
    flows (Theiler 1986); radii below the noise level give the dimension of the noise (the slope
    rises towards m at small r); at too few points per dimension the scaling region vanishes at
    the higher dimensions (reported as "not determined", not as a number).

    Cost: about 30 ns per counted pair and core (kd-tree search and binning), so the defaults
    count about 1e7 pairs per dimension; Lorenz x with N = 1e5, dims 1-8 took 4.7 s of CPU and
    200 MB, N = 1e6 14 s and 440 MB (benchmarks/bench_corrdim.py). On white noise at high m a
    kd-tree prunes little and the cost approaches n_references x N distance evaluations.

    References
    ----------
    Grassberger & Procaccia (1983); Takens (1985); Theiler (1986, 1988); Eckmann & Ruelle
    (1992): full citations in the module docstring.

    Examples
    --------
    >>> from nolds_sc import datasets
    >>> x = datasets.henon(20000, random_state=1)[:, 0]
    >>> res = correlation_dimension(x, dims=range(1, 6))
    >>> round(res.dimension, 1)
    1.2
    """
    n_references = take_renamed("correlation_dimension", deprecated, {"n_ref": "n_references"},
                                n_references=(n_references, None))
    x = as_series(x)
    n = x.size
    dims = _check_dims(dims)
    dt = check_positive(dt, "dt")
    if method not in ("gp", "takens"):
        raise ValueError(f"unknown method {method!r}; use 'gp' or 'takens'")
    code = metric_code(metric)
    n_radii = check_int(n_radii, "n_radii", minimum=8)
    c_max = check_positive(c_max, "c_max")
    if c_max > 1:
        raise ValueError(f"c_max is a fraction of the pairs, 0 < c_max <= 1; got {c_max}")
    max_pairs = check_positive(max_pairs, "max_pairs")
    min_count = check_int(min_count, "min_count", minimum=1)
    min_span = check_positive(min_span, "min_span")
    plateau_tol = check_positive(plateau_tol, "plateau_tol")
    min_plateau = check_int(min_plateau, "min_plateau", minimum=1)
    n_boot = check_int(n_boot, "n_boot", minimum=0)
    user_radii = None if radii is None else _check_geometric(_check_radii(radii))
    max_dim = int(dims[-1])
    tau, theiler, auto, warn = _embedding(x, max_dim, tau, theiler)
    rng = as_rng(random_state)
    refs = _reference_points(n - (max_dim - 1) * tau, n, n_references, max_pairs, c_max, rng,
                             max_dim, warn)
    n_blocks = int(np.clip(refs.size // 50, 2, 64))
    edges = np.linspace(0, refs.size, n_blocks + 1).round().astype(np.int64)
    hists, totals, radii_all = _pair_counts(x, dims, tau, theiler, code, refs, edges,
                                            user_radii, n_radii, c_max, rng)
    counts = np.cumsum(hists.sum(axis=1), axis=1)
    csum = counts / totals.sum(axis=1)[:, None]
    lr = np.log(radii_all)
    with np.errstate(divide="ignore"):
        y = np.where(counts >= min_count, np.log(np.maximum(csum, 1e-300)), np.nan)
    local = np.full_like(y, np.nan)
    for q in range(dims.size):
        local[q] = np.gradient(y[q], lr[q])

    cfg = dict(CORRDIM_DETECTOR)
    cfg.update(detector or {})
    fitted = [_fit_dimension(int(m), y[q], lr[q], radii_all[q], csum[q], counts[q], cfg, min_span)
              for q, m in enumerate(dims)]
    fits = [f for f, _, _ in fitted]
    slopes = np.array([f.slope for f in fits])
    takens = np.array([f.takens for f in fits])
    boot_gp, boot_tt = _bootstrap(hists, totals, lr, radii_all, [f.fit_range for f in fits], n_boot,
                                  n_blocks, rng)
    gp = _decide("GP", slopes, [w for _, w, _ in fitted], boot_gp, dims, plateau_tol,
                 min_plateau, n)
    tk = _decide("Takens-Theiler", takens, [w for _, _, w in fitted], boot_tt, dims,
                 plateau_tol, min_plateau, n)
    dimension, ci95, sat_dim, plateau_dims, reason = gp if method == "gp" else tk
    for msg, category in _outcome_warnings(fits, gp, tk, method, reason):
        warn.append(msg)
        _warnings.warn(msg, category, stacklevel=2)
    if user_radii is None:
        auto.append("radii")
    params = dict(tau=int(tau), theiler=int(theiler), dims=dims.tolist(), dt=dt, metric=metric,
                  method=method, n_references=int(refs.size), n_blocks=n_blocks, n_radii=int(radii_all.shape[1]),
                  c_max=c_max, max_pairs=max_pairs, min_count=min_count, min_span=min_span,
                  plateau_tol=plateau_tol, min_plateau=min_plateau, n_boot=n_boot,
                  detector=cfg, auto=auto,
                  random_state=random_state if isinstance(random_state, (int, type(None))) else "Generator")
    return CorrelationDimensionResult(
        dimension=dimension, ci95=ci95, method=method, gp_dimension=gp[0], gp_ci95=gp[1],
        takens_dimension=tk[0], takens_ci95=tk[1], saturated=reason is None or sat_dim is not None,
        saturation_dim=sat_dim, plateau_dims=plateau_dims, reason=reason, dims=dims,
        slopes=slopes, takens=takens, fit=fits, radii=radii_all, correlation_sum=csum,
        pair_counts=counts, local_slopes=local, n_samples=n, n_references=int(refs.size), params=params,
        warnings=tuple(warn))


def _embedding(x, max_dim, tau, theiler):
    """(tau, theiler, the automatic choices, notes): the given ones, else chosen as the exponents
    do (nolds_sc.selection), with the record checked long enough for both."""
    from .selection import choose_embedding

    n = x.size
    if tau is not None:
        tau = check_int(tau, "tau", minimum=1)
    if theiler is not None:
        theiler = check_int(theiler, "theiler", minimum=0)
    auto, notes = [], []
    if tau is None or theiler is None:
        check_min_length(n, corrdim_min_length(max_dim=max_dim, tau=tau or 1,
                                               theiler=theiler or 0),
                         f"dims up to {max_dim}", "use a longer record or fewer dims")
        choice = choose_embedding(x, tau=tau, dim=max_dim, theiler=theiler)
        tau, theiler, notes = choice.tau, choice.theiler, list(choice.warnings)
        auto = [a for a in choice.auto if a != "dim"]
    check_min_length(n, corrdim_min_length(max_dim=max_dim, tau=tau, theiler=theiler),
                     f"dims up to {max_dim}, tau={tau}{' (automatic)' if 'tau' in auto else ''}, "
                     f"theiler={theiler}{' (automatic)' if 'theiler' in auto else ''}",
                     "use a longer record or lower the largest dimension, tau or theiler")
    return tau, theiler, auto, notes


def _reference_points(m_min, n, n_references, max_pairs, c_max, rng, max_dim, warn):
    """Reference rows: those that exist at the largest dimension (m_min of them), the same for
    every dimension; all, or a seeded random subset sorted in time."""
    if n_references is None:
        n_used = int(min(m_min, max(1000, max_pairs / (n * c_max))))
    else:
        n_used = check_int(n_references, "n_references", minimum=10)
        if n_used > m_min:
            warn.append(f"n_references={n_used} exceeds the {m_min:,} delay vectors of dimension "
                        f"{max_dim}; all of them are used")
            _warnings.warn(warn[-1], EstimateWarning, stacklevel=3)
            n_used = m_min
    if n_used >= m_min:
        return np.arange(m_min, dtype=np.int64)
    return np.sort(rng.choice(m_min, size=n_used, replace=False)).astype(np.int64)


def _pair_counts(x, dims, tau, theiler, code, refs, edges, user_radii, n_radii, c_max, rng):
    """(pair-count histograms (dims, blocks, radii), admissible pairs (dims, blocks), radii
    (dims, radii)) of every embedding dimension."""
    radii_all = np.empty((dims.size, user_radii.size if user_radii is not None else n_radii))
    hists, totals = [], []
    for q, m in enumerate(dims):
        pts = np.ascontiguousarray(delay_embed(x, dim=int(m), tau=tau))
        if user_radii is None:
            r, tree = _auto_radii(pts, refs, theiler, code, n_radii, c_max, rng)
        else:
            r, tree = user_radii, None
        radii_all[q] = r
        hists.append(_count(pts, refs, edges, r, theiler, code, tree))
        ppr = _pairs_per_ref(refs, pts.shape[0], theiler)
        totals.append(np.add.reduceat(ppr, edges[:-1]).astype(float))
    return np.array(hists), np.array(totals), radii_all


def _outcome_warnings(fits, gp, tk, method, reason):
    """(message, category) of what the user must know about the fits and the decision."""
    out = []
    no_region = [f.dim for f in fits if f.fit_range is None]
    if no_region:
        out.append((f"no scaling region of ln C(r) at dims {', '.join(map(str, no_region))} "
                    "(too few pairs, or C(r) not a power law there)", NoScalingRegionWarning))
    if reason is not None:
        out.append((f"correlation dimension not determined: {reason}", NoSaturationWarning))
        return out
    dimension, ci95 = (gp if method == "gp" else tk)[:2]
    other = tk if method == "gp" else gp
    if np.isfinite(other[0]) and abs(other[0] - dimension) > max(0.05 * dimension,
                                                                 ci95[1] - ci95[0]):
        out.append((f"the GP ({gp[0]:.4g}) and Takens-Theiler ({tk[0]:.4g}) estimates disagree "
                    "by more than the interval: C(r) is not a clean power law below the "
                    "scaling region", EstimateWarning))
    return out

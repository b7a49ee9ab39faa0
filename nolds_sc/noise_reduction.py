"""Nonlinear noise reduction of a scalar record.

denoise          ``denoise(x, method="ghkss"|"lazy") -> DenoiseResult``: the cleaned series
noise_level      rough noise amplitude from nearest-neighbour distances (the default radius)
noise_fraction   measurement noise as a fraction of the standard deviation, from the residual
                 of a sample against its nearest neighbour in the context of its neighbours in
                 time (what the exponent estimators widen their intervals by)
DenoiseResult    the cleaned series, the corrections, the radius and per-iteration diagnostics
plot_denoise     delay plot (x_t, x_{t+tau}) of the record and of the cleaned series

Methods
-------
``lazy``  Schreiber's simple nonlinear filter (TISEAN ``lazy``): in a delay embedding of
          dimension `dim`, the centre coordinate of every vector is replaced by its mean over
          all vectors within `radius` (maximum norm), the vector itself included; repeated
          `iterations` times, each on the previous result.
``ghkss`` the locally projective method of Grassberger, Hegger, Kantz, Schaffrath & Schreiber
          (TISEAN ``ghkss``): for every delay vector, its neighbourhood (all vectors within
          `radius`, at least `min_neighbors`), their mean and covariance in the metric
          R = diag(1000, 1, ..., 1, 1000) (first and last coordinates, the least constrained,
          are hardly corrected); the vector is moved by the projection of (mean - vector) onto
          the dim - q directions of least variance (q = dimension of the local manifold); each
          sample gets the mean of the corrections of the dim vectors it belongs to.

Default radius: ``RADIUS_FACTOR`` (3) times `noise_level`, the median maximum-norm distance of
a vector to its nearest neighbour divided by sqrt(2) (two noisy copies of one clean point
differ by sqrt(2) sigma per coordinate). On Hénon and Lorenz with 1-5 % noise and 10^4
samples the estimate lies between 0.9 and 1.7 times the true noise (it includes the spacing of
the clean points, which dominates at low noise); a radius of 2-3 noise levels is the usual
advice (Schreiber 1993; Kantz & Schreiber 2004, ch. 10).

Memory O(N dim): kd-tree neighbourhoods, no distance matrix. Neither method knows the clean
signal; what they remove is judged in the tests against it.

References
----------
Schreiber, T. (1993). Extremely simple nonlinear noise-reduction method. Phys. Rev. E 47, 2401.
Grassberger, P., Hegger, R., Kantz, H., Schaffrath, C. & Schreiber, T. (1993). On noise
reduction methods for chaotic data. Chaos 3, 127-141.
Kantz, H. & Schreiber, T. (2004). Nonlinear Time Series Analysis, 2nd ed., ch. 10.
Hegger, R., Kantz, H. & Schreiber, T. (1999). Practical implementation of nonlinear time series
methods: The TISEAN package. Chaos 9, 413-435.
"""
from __future__ import annotations

import hashlib
import math
import warnings as _warnings
from dataclasses import dataclass

import numpy as np

from . import _kernels
from ._kernels import noise_reduction as _k
from ._validation import as_series, check_int, check_positive
from .embed import delay_embed, min_length_for_embedding
from .neighbors import build_tree, nearest_neighbors
from ._results_base import EstimateWarning, Result, _plain, _readonly

__all__ = ["denoise", "noise_level", "noise_fraction", "DenoiseResult", "plot_denoise", "RADIUS_FACTOR",
           "METHODS"]

#: Default radius = RADIUS_FACTOR x noise_level(x).
RADIUS_FACTOR = 3.0
#: Weight of the first and last delay coordinate in the GHKSS metric (Grassberger et al. 1993).
END_WEIGHT = 1000.0
METHODS = ("ghkss", "lazy")
_CHEB = _kernels.CHEBYSHEV


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class DenoiseResult(Result):  # its own __post_init__ and to_dict (the series / picture left out)
    """A noise-reduced series.

    Attributes
    ----------
    cleaned : ndarray, shape (n,)
        The series after the filter (units of x).
    correction : ndarray, shape (n,)
        cleaned - x.
    method : str
        ``"ghkss"`` or ``"lazy"``.
    radius : float
        Neighbourhood radius (maximum norm, units of x).
    noise_estimate : float
        `noise_level` of the input (units of x).
    correction_rms : ndarray
        RMS of the change made by each iteration (units of x): it should fall from about the
        noise level; a rise means the filter is distorting the signal.
    neighbors_median : ndarray of int
        Median neighbourhood size (vectors, itself included) in each iteration.
    params : dict
        dim, tau, q, radius, radius_source, iterations, min_neighbors, theiler, metric, n_samples.
    warnings : tuple of str
    """

    cleaned: np.ndarray
    correction: np.ndarray
    method: str
    radius: float
    noise_estimate: float
    correction_rms: np.ndarray
    neighbors_median: np.ndarray
    params: dict
    warnings: tuple[str, ...] = ()

    def __post_init__(self):
        for name in ("cleaned", "correction", "correction_rms"):
            object.__setattr__(self, name, _readonly(getattr(self, name)))
        object.__setattr__(self, "neighbors_median", _readonly(self.neighbors_median, np.int64))
        object.__setattr__(self, "warnings", tuple(self.warnings))

    @classmethod
    def from_dict(cls, d: dict):
        raise TypeError(f"{cls.__name__}.to_dict() leaves out the series (cleaned, correction): the result cannot be "
                        "rebuilt from it")

    def to_dict(self) -> dict:
        """Plain types; the series themselves (`cleaned`, `correction`) are left out."""
        keys = ("method", "radius", "noise_estimate", "correction_rms", "neighbors_median",
                "params", "warnings")
        return {k: _plain(getattr(self, k)) for k in keys}


def noise_level(x, *, dim: int = 7, tau: int = 1) -> float:
    """Rough noise amplitude (units of x): median nearest-neighbour distance / sqrt(2).

    Distances in the maximum norm between delay vectors (dimension `dim`, delay `tau`), the
    vector itself excluded. Two noisy copies of the same clean point differ by about sqrt(2)
    sigma per coordinate; the spacing of the clean points adds to it, so the estimate leans
    high for low noise or short records (0.9-1.7 sigma on Hénon / Lorenz, 1-5 % noise, 10^4
    samples).
    """
    pts = delay_embed(as_series(x), dim=check_int(dim, "dim", minimum=1), tau=check_int(tau, "tau", minimum=1))
    _, dist = nearest_neighbors(pts, theiler=0, metric="chebyshev")
    dist = dist[np.isfinite(dist)]
    return float(np.median(dist) / math.sqrt(2.0)) if dist.size else 0.0


#: Context of a sample for `noise_fraction`: its neighbours in time at these lags (samples).
NOISE_CONTEXT = (-2, -1, 1, 2)
#: `noise_fraction` reads at most this many samples (the first ones) of a longer record.
NOISE_MAX_SAMPLES = 200_000


def noise_fraction(x, *, theiler: int = 0) -> float:
    """Measurement noise of a record as a fraction of its standard deviation.

    Every sample x[i] is compared with the sample x[j] whose context (x[j-2], x[j-1], x[j+1],
    x[j+2]) is nearest (Euclidean) to its own (x[i-2], x[i-1], x[i+1], x[i+2]), with
    |i - j| > max(theiler, 4) so that no two contexts share the sample they predict. For a
    deterministic record the context determines the sample (a flow: it interpolates; a map: the
    state is in the delays), so x[i] - x[j] shrinks with the spacing of the contexts; white
    measurement noise of standard deviation sigma does not shrink, and the difference of two
    noisy samples has standard deviation sqrt(2) sigma. Returned: median |x[i] - x[j]| /
    (0.6745 sqrt 2) / std(x), a robust sigma / std(x).

    On the validation corpus (docs/validation.md; 4x10^4 samples, 25-100 samples per mean
    period or maps) it reads 0.01-0.9 % on the noise-free records (the spacing of the clean
    contexts; up to 1.5 % at 10^4 samples of high-dimensional flows), 1.0-1.7 % with 1 % added
    noise and 5.2-6.7 % with 5 %. A record longer than NOISE_MAX_SAMPLES is read on its first
    NOISE_MAX_SAMPLES samples. The exponent estimators add a term for the bias noise causes to
    their intervals from this value (`nolds_sc.calibration`).

    Unlike `noise_level` (an absolute amplitude in the units of x, the default radius of
    `denoise`), this estimate is relative and does not include the spacing of the clean points
    to first order, so it is near zero on a clean record.
    """
    x = np.ascontiguousarray(as_series(x)[:NOISE_MAX_SAMPLES])
    theiler = check_int(theiler, "theiler", minimum=0)
    # the estimators of one `lyap_consensus` call each ask for the same record's value
    key = (hashlib.blake2b(x.view(np.uint8), digest_size=16).digest(), x.size, theiler)
    if key not in _NOISE_MEMO:
        _NOISE_MEMO.clear()  # one entry: the record being analysed
        _NOISE_MEMO[key] = _noise_fraction(x, theiler)
    return _NOISE_MEMO[key]


_NOISE_MEMO: dict = {}


def _noise_fraction(x, theiler):
    lo, hi = -min(NOISE_CONTEXT), max(NOISE_CONTEXT)
    sd = float(np.std(x))
    if x.size < lo + hi + 3 * (max(theiler, hi + lo) + 1) or not sd > 0:
        return float("nan")
    idx = np.arange(lo, x.size - hi)
    context = np.ascontiguousarray(np.stack([x[idx + k] for k in NOISE_CONTEXT], axis=1))
    nn, _ = nearest_neighbors(context, theiler=max(theiler, hi + lo))
    ok = nn >= 0
    if not ok.any():
        return float("nan")
    resid = x[idx[ok]] - x[idx[nn[ok]]]
    return float(np.median(np.abs(resid)) / (0.6745 * math.sqrt(2.0)) / sd)


def denoise(x, *, method: str = "ghkss", dim: int = 7, tau: int = 1, q: int = 3,
            radius: float | None = None, iterations: int = 3, min_neighbors: int = 30,
            theiler: int = 0) -> DenoiseResult:
    """Nonlinear noise reduction: ``denoise(x) -> DenoiseResult`` (``.cleaned``).

    Parameters
    ----------
    x : array_like, shape (n,)
        The noisy record.
    method : {"ghkss", "lazy"}
        Locally projective (Grassberger et al. 1993) or Schreiber's simple filter (1993).
    dim, tau : int
        Embedding dimension and delay (samples). Defaults 7 and 1 (Schreiber 1993 and TISEAN
        use windows of a few samples); for a finely sampled flow give a delay so that the
        window (dim - 1) tau spans a fraction of the mean period.
    q : int
        GHKSS: dimension of the local manifold kept (1 <= q < dim; default 3: the attractor
        dimension rounded up for Lorenz-like flows; 2 is enough for the Hénon map).
    radius : float, optional
        Neighbourhood radius (maximum norm, units of x). Default ``RADIUS_FACTOR`` x
        `noise_level`.
    iterations : int
        Passes (each on the previous result). Default 3.
    min_neighbors : int
        GHKSS: fewer vectors within `radius` than this, and the `min_neighbors` nearest are
        used (TISEAN ``-k``, default 30).
    theiler : int
        Neighbours j with 0 < |i - j| <= theiler are left out (the vector itself always
        counts). 0 keeps all; for a finely sampled flow the temporal neighbours turn ``lazy``
        into a moving average.

    Returns
    -------
    DenoiseResult
        The first and last samples (fewer than dim vectors) are corrected less: ``lazy``
        leaves the first (dim // 2) tau and last (dim - 1 - dim // 2) tau samples unchanged.

    References
    ----------
    Schreiber, T. (1993). Phys. Rev. E 47, 2401. Grassberger, P. et al. (1993). Chaos 3, 127.
    """
    x = as_series(x)
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; use one of {', '.join(METHODS)}")
    dim = check_int(dim, "dim", minimum=2)
    tau = check_int(tau, "tau", minimum=1)
    iterations = check_int(iterations, "iterations", minimum=1)
    theiler = check_int(theiler, "theiler", minimum=0)
    min_neighbors = check_int(min_neighbors, "min_neighbors", minimum=1)
    q = check_int(q, "q", minimum=1, maximum=dim - 1)
    need = min_length_for_embedding(dim, tau, max(2 * min_neighbors, 4 * theiler + 2, 50))
    if x.size < need:
        raise ValueError(f"series has {x.size:,} samples; dim={dim}, tau={tau} needs at least "
                         f"{need:,} for neighbourhoods; lower dim or tau, or give a longer record")
    if np.ptp(x) == 0:
        raise ValueError("the series is constant: there is no noise to reduce; check the column")
    est = noise_level(x, dim=dim, tau=tau)
    warn = []
    if radius is None:
        radius = RADIUS_FACTOR * est
        source = f"{RADIUS_FACTOR:g} x noise_level"
        if radius <= 0:
            raise ValueError("the noise estimate is 0 (repeated delay vectors); give radius=")
    else:
        radius = check_positive(radius, "radius")
        source = "given"
    y = x.copy()
    rms, med = [], []
    c = dim // 2
    weights = np.ones(dim)
    weights[0] = weights[-1] = END_WEIGHT
    n_chunks = 64
    for _ in range(iterations):
        pts = np.ascontiguousarray(delay_embed(y, dim=dim, tau=tau))
        tree = build_tree(pts)
        before = y.copy()
        if method == "lazy":
            new, sizes = _k.lazy_pass(pts, *tree, theiler, _CHEB, radius, c, n_chunks)
            y[c * tau: c * tau + new.size] = new
        else:
            corr, sizes = _k.ghkss_pass(pts, *tree, theiler, _CHEB, radius, min_neighbors, q,
                                        weights, n_chunks)
            tot = np.zeros(y.size)
            cnt = np.zeros(y.size)
            m = pts.shape[0]
            for a in range(dim):
                tot[a * tau: a * tau + m] += corr[:, a]
                cnt[a * tau: a * tau + m] += 1
            y = y + tot / cnt
        rms.append(float(np.sqrt(np.mean((y - before) ** 2))))
        med.append(int(np.median(sizes)))
    if method == "lazy" and med[0] <= 1:
        warn.append(f"most vectors have no neighbour within radius {radius:.4g}: the filter "
                    "changed almost nothing; give a larger radius")
    if len(rms) > 1 and rms[-1] > rms[0]:
        warn.append("the corrections grew from one iteration to the next: the filter is "
                    "distorting the signal; use fewer iterations or a smaller radius")
    for w in warn:
        _warnings.warn(w, EstimateWarning, stacklevel=2)
    params = {"method": method, "dim": dim, "tau": tau, "q": q if method == "ghkss" else None,
              "radius": radius, "radius_source": source, "iterations": iterations,
              "min_neighbors": min_neighbors if method == "ghkss" else None,
              "theiler": theiler, "metric": "chebyshev", "n_samples": int(x.size)}
    return DenoiseResult(cleaned=y, correction=y - x, method=method, radius=radius,
                         noise_estimate=est, correction_rms=np.array(rms),
                         neighbors_median=np.array(med), params=params, warnings=tuple(warn))


def plot_denoise(result, ax=None, *, tau: int | None = None, max_points: int = 20000):
    """Delay plot (x_t, x_{t+tau}) of the record (grey) and of the cleaned series (black).

    `result` is what `denoise` returned (the record is its cleaned series less its
    correction); `ax` the matplotlib Axes to draw on (None makes a new 6 x 5 inch figure); `tau`
    the plot's delay in samples (None: the delay of the denoising). Returns the Axes; at most
    `max_points` points of each are drawn (evenly thinned).
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6.0, 5.0), layout="constrained")
    tau = result.params["tau"] if tau is None else int(tau)
    clean = result.cleaned
    noisy = clean - result.correction
    stride = max(1, math.ceil((clean.size - tau) / max_points))
    for s, color, label in ((noisy, "0.65", "record"), (clean, "k", f"cleaned ({result.method})")):
        ax.plot(s[:-tau:stride], s[tau::stride], ".", ms=1.5, color=color, label=label)
    ax.set_xlabel("x(t)")
    ax.set_ylabel(f"x(t + {tau} samples)")
    ax.legend(loc="best", markerscale=6)
    ax.set_title(f"radius {result.radius:.3g}, noise estimate {result.noise_estimate:.3g}")
    return ax

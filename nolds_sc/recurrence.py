"""Recurrence plots and recurrence quantification analysis (RQA).

rqa                 RR, DET, L, Lmax, ENTR, LAM, TT (Marwan et al. 2007) from neighbour lists
radius_for_rate     the radius that gives a recurrence rate (exact quantile, or from random pairs)
RQAResult           the measures, the line-length histograms, the (downsampled) picture, params
plot_recurrence     the recurrence plot as a picture (a density of recurrences when downsampled)
RQA_CONVENTIONS     the counting conventions, as stated in every result's params

Conventions (the same in the brute-force twin of the tests):

* Points are the delay vectors x_i = (s_i, s_{i+tau}, ..., s_{i+(dim-1)tau}), i = 0..N-1.
* R_ij = 1 when d(x_i, x_j) <= radius and |i - j| > theiler; the pairs with |i - j| <= theiler
  (the main diagonal, the line of identity, always among them) are not part of the plot at all.
* RR = sum R_ij / ((N - w)(N - w - 1)) with w = theiler: the share of the admissible ordered
  pairs (i, j) that recur. (Marwan et al. divide by N^2 and keep the main diagonal; for the
  usual w << N the two differ by O(w / N).)
* Diagonal lines are maximal runs R_{i+k, j+k} = 1, k = 0..l-1, counted in both triangles
  (symmetric counting: every line of the upper triangle has its mirror image); lines touching
  the border are counted as they are. Vertical lines are maximal runs R_{i+k, j} = 1 in a
  column; the Theiler band interrupts them.
* DET = sum_{l >= lmin} l P(l) / sum_l l P(l), L = sum_{l >= lmin} l P(l) / sum_{l >= lmin} P(l),
  Lmax = the longest diagonal line (any length), ENTR = -sum_{l >= lmin} p(l) ln p(l) in nats
  with p(l) = P(l) / sum_{l >= lmin} P(l); LAM and TT the same with vertical lines and vmin,
  Vmax the longest vertical line. Defaults lmin = vmin = 2.
* A fixed recurrence rate: the radius is the ceil(rate P)-th smallest distance of the P
  admissible pairs (i < j) when P <= `EXACT_PAIRS`, otherwise of `n_pairs` random admissible
  pairs (a seeded sample; the achieved RR is reported and differs from the target by about
  sqrt(1/(rate n_pairs)) relative, 0.7 % for rate 0.01 and 2 x 10^6 pairs).

Algorithm. A kd-tree radius query gives each row's neighbour list (in batches, in parallel);
one sequential sweep folds the rows in order: a point (i, j) of the upper triangle continues the
diagonal line of (i - 1, j - 1) when that point recurred (a stamp array of the previous row
answers in O(1)), and the number of lines of length >= L is the number of points reached with
run length exactly L. Vertical lines of column i are, by symmetry, the runs of consecutive
indices in row i. Memory O(N + batch neighbours): no N x N matrix; for N = 10^5 at RR = 1 % the
10^8 recurrences are never stored at once.

References
----------
Marwan, N., Romano, M. C., Thiel, M. & Kurths, J. (2007). Recurrence plots for the analysis of
complex systems. Physics Reports 438, 237-329.
Eckmann, J.-P., Kamphorst, S. O. & Ruelle, D. (1987). Recurrence plots of dynamical systems.
Europhysics Letters 4, 973-977.
Zbilut, J. P. & Webber, C. L. (1992). Embeddings and delays as derived from quantification of
recurrence plots. Physics Letters A 171, 199-203.
"""
from __future__ import annotations

import math
import warnings as _warnings
from dataclasses import dataclass, field

import numpy as np

from . import _kernels
from ._kernels import recurrence as _k
from ._validation import as_points, as_rng, as_series, check_int, check_positive
from .embed import delay_embed
from .neighbors import build_tree, metric_code
from ._results_base import EstimateWarning, Result, _plain, _readonly

__all__ = ["rqa", "radius_for_rate", "RQAResult", "plot_recurrence", "RQA_CONVENTIONS",
           "EXACT_PAIRS"]

#: Up to this many admissible pairs the radius for a recurrence rate is an exact quantile.
EXACT_PAIRS = 4_000_000
#: Neighbours held at once by the sweep (bounds the memory of a batch: 8 bytes each).
BATCH_NEIGHBOURS = 8_000_000

RQA_CONVENTIONS = (
    "R_ij = [d(x_i, x_j) <= radius] for |i - j| > theiler; pairs with |i - j| <= theiler "
    "(main diagonal included) excluded from the plot; RR over the (N - w)(N - w - 1) admissible "
    "ordered pairs; diagonal lines counted in both triangles (symmetric), border lines as they "
    "are; Lmax / Vmax the longest line of any length; ENTR in nats over lines >= lmin"
)


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class RQAResult(Result):  # its own __post_init__ and to_dict (the series / picture left out)
    """Recurrence quantification of one recurrence plot.

    Attributes
    ----------
    RR : float
        Recurrence rate (share of admissible ordered pairs that recur).
    DET : float
        Determinism: share of recurrences on diagonal lines of length >= lmin (NaN without
        recurrences).
    L : float
        Mean length (samples) of the diagonal lines of length >= lmin (NaN when there is none).
    Lmax : int
        Longest diagonal line (samples; 0 without recurrences).
    ENTR : float
        Shannon entropy (nats) of the length distribution of diagonal lines >= lmin.
    LAM : float
        Laminarity: share of recurrences on vertical lines of length >= vmin.
    TT : float
        Trapping time: mean length (samples) of the vertical lines of length >= vmin.
    Vmax : int
        Longest vertical line (samples).
    radius : float
        The recurrence threshold used (units of the series).
    n_points : int
        Number N of delay vectors.
    n_recurrences : int
        sum R_ij (ordered pairs).
    diagonal_hist : ndarray of int
        P(l), l = 0..Lmax: number of diagonal lines of length l (both triangles).
    vertical_hist : ndarray of int
        P(v), v = 0..Vmax: number of vertical lines of length v.
    image : ndarray, shape (P, P)
        The recurrence plot: R_ij itself when `image_step` is 1, otherwise the share of
        recurrent cells in each `image_step` x `image_step` block (row = i, column = j).
        Left out of ``to_dict()``.
    image_step : int
        Samples per pixel of `image`.
    params : dict
        dim, tau, theiler, metric, lmin, vmin, radius, radius_source (``"given"`` or how the
        rate was turned into a radius), rate_target, n_pairs_sampled, conventions.
    warnings : tuple of str
    """

    RR: float
    DET: float
    L: float
    Lmax: int
    ENTR: float
    LAM: float
    TT: float
    Vmax: int
    radius: float
    n_points: int
    n_recurrences: int
    diagonal_hist: np.ndarray
    vertical_hist: np.ndarray
    image: np.ndarray = field(repr=False)
    image_step: int
    params: dict
    warnings: tuple[str, ...] = ()

    def __post_init__(self):
        object.__setattr__(self, "diagonal_hist", _readonly(self.diagonal_hist, np.int64))
        object.__setattr__(self, "vertical_hist", _readonly(self.vertical_hist, np.int64))
        object.__setattr__(self, "image", _readonly(self.image))
        object.__setattr__(self, "warnings", tuple(self.warnings))

    @classmethod
    def from_dict(cls, d: dict):
        raise TypeError(f"{cls.__name__}.to_dict() leaves out the picture (image): the result cannot be "
                        "rebuilt from it")

    def to_dict(self) -> dict:
        """Plain types for JSON; the picture (`image`) is left out."""
        keys = ("RR", "DET", "L", "Lmax", "ENTR", "LAM", "TT", "Vmax", "radius", "n_points",
                "n_recurrences", "diagonal_hist", "vertical_hist", "image_step", "params",
                "warnings")
        return {k: _plain(getattr(self, k)) for k in keys}


def _embed(x, dim, tau):
    dim = check_int(dim, "dim", minimum=1)
    tau = check_int(tau, "tau", minimum=1)
    arr = np.asarray(x)
    if arr.ndim == 2 and arr.shape[1] > 1:
        if dim != 1:
            raise ValueError(f"x has shape {arr.shape} (points already embedded) but dim={dim}; "
                             "pass a 1-D series to embed, or leave dim=1 for points")
        return as_points(arr, name="x")
    return np.ascontiguousarray(delay_embed(as_series(x), dim=dim, tau=tau))


def _admissible_pairs(n, theiler):
    """Number of unordered pairs i < j with j - i > theiler."""
    m = n - theiler - 1
    return m * (m + 1) // 2 if m > 0 else 0


def _bound_for_rate(pts, rate, theiler, code, n_pairs, random_state):
    """(bound in kernel units, source text, pairs used) for a recurrence rate."""
    n = pts.shape[0]
    total = _admissible_pairs(n, theiler)
    if total == 0:
        raise ValueError(f"{n} points with theiler={theiler} leave no admissible pair; "
                         "lower theiler or give a longer series")
    if total <= EXACT_PAIRS:
        ii, jj = np.triu_indices(n, k=theiler + 1)
        source = f"exact quantile of all {total:,} admissible pairs"
    else:
        rng = as_rng(random_state)
        ii = np.empty(0, np.int64)
        jj = np.empty(0, np.int64)
        while ii.size < n_pairs:
            a = rng.integers(0, n, size=2 * n_pairs)
            b = rng.integers(0, n, size=2 * n_pairs)
            keep = np.abs(a - b) > theiler
            ii = np.r_[ii, a[keep]]
            jj = np.r_[jj, b[keep]]
        ii, jj = ii[:n_pairs], jj[:n_pairs]
        source = f"quantile of {n_pairs:,} random admissible pairs"
    acc = _k.pair_bounds(pts, ii.astype(np.int64), jj.astype(np.int64), code)
    k = max(1, math.ceil(rate * acc.size))
    k = min(k, acc.size)
    return float(np.partition(acc, k - 1)[k - 1]), source, int(acc.size)


def radius_for_rate(x, *, rate, dim: int = 1, tau: int = 1, theiler: int = 0,
                    metric: str = "euclidean", n_pairs: int = 2_000_000, random_state=0) -> float:
    """Radius (units of x) at which a share `rate` of the admissible pairs recur.

    The ceil(rate P)-th smallest distance of the P pairs i < j with j - i > theiler (exact up
    to `EXACT_PAIRS` pairs; above, of `n_pairs` seeded random admissible pairs). As in `rqa`:
    `x` is a series delay-embedded with `dim` and `tau` (samples), or points already embedded
    (dim = 1); `metric` is "euclidean" or "chebyshev"; `random_state` (None, int or numpy
    Generator) seeds the random pairs.
    """
    pts = _embed(x, dim, tau)
    rate = _check_rate(rate)
    theiler = check_int(theiler, "theiler", minimum=0)
    code = metric_code(metric)
    bound, _, _ = _bound_for_rate(pts, rate, theiler, code, check_int(n_pairs, "n_pairs", minimum=1000),
                                  random_state)
    return math.sqrt(bound) if code == _kernels.EUCLIDEAN else bound


def _check_rate(rate):
    rate = check_positive(rate, "rate")
    if rate >= 1:
        raise ValueError(f"rate is a share of pairs in (0, 1), got {rate}; 1 % is rate=0.01")
    return rate


def _line_measures(hist, lmin):
    """(share of points on lines >= lmin, mean length of those lines, entropy, longest)."""
    lengths = np.arange(hist.size)
    points = float((lengths * hist).sum())
    long = hist[lmin:] if lmin < hist.size else hist[:0]
    nl = float(long.sum())
    on_long = float((lengths[lmin:] * long).sum()) if nl else 0.0
    longest = int(np.flatnonzero(hist)[-1]) if hist.any() else 0
    share = on_long / points if points else math.nan
    mean = on_long / nl if nl else math.nan
    if nl:
        p = long[long > 0] / nl
        entropy = float(-(p * np.log(p)).sum()) + 0.0
    else:
        entropy = math.nan
    return share, mean, entropy, longest


def rqa(x, *, radius: float | None = None, rate: float | None = None, dim: int = 1,
        tau: int = 1, theiler: int = 1, metric: str = "euclidean", lmin: int = 2,
        vmin: int = 2, max_pixels: int = 1000, n_pairs: int = 2_000_000,
        random_state=0, leaf_size: int = 16) -> RQAResult:
    """Recurrence quantification: ``rqa(x, rate=0.01) -> RQAResult`` (RR, DET, L, Lmax, ...).

    Parameters
    ----------
    x : array_like, shape (n,) or (N, d)
        A series to delay-embed, or points already embedded (rows in time order, dim = 1).
    radius : float, optional
        Recurrence threshold, in units of x (Euclidean or maximum-norm distance).
    rate : float, optional
        Target recurrence rate in (0, 1) instead of a radius (for example 0.01 for 1 %).
        Give exactly one of `radius` and `rate`.
    dim, tau : int
        Embedding dimension and delay (samples). Default 1, 1: the series itself.
    theiler : int
        Theiler window w (samples): pairs with |i - j| <= w are left out (w = 0: only the main
        diagonal). Default 1 (Marwan et al. 2007 recommend at least excluding the line of
        identity; for a finely sampled flow, tangential motion makes short diagonal lines next
        to it, so give about one autocorrelation time, ``nolds_sc.default_theiler``).
    metric : {"euclidean", "chebyshev"}
    lmin, vmin : int
        Shortest diagonal / vertical line counted as a line (samples, >= 1; default 2).
    max_pixels : int
        Largest side of the stored picture; longer records are downsampled by blocks.
    n_pairs : int
        Random pairs for the rate -> radius quantile above `EXACT_PAIRS` admissible pairs.
    random_state : None, int or numpy Generator
        Seed of those pairs.
    leaf_size : int
        kd-tree leaf size (speed only).

    Returns
    -------
    RQAResult
        The conventions are stated in the module docstring and in ``result.params``.

    Notes
    -----
    Time O(N log N + number of recurrences), memory O(N) beyond a batch of neighbour lists
    (about `BATCH_NEIGHBOURS` entries). Parallel neighbour search, sequential line counting:
    results do not depend on the number of threads. A large radius (RR of tens of percent)
    costs time in proportion to RR N^2.

    References
    ----------
    Marwan, N., Romano, M. C., Thiel, M. & Kurths, J. (2007). Physics Reports 438, 237-329.

    Examples
    --------
    A sine of period 48 embedded with a quarter-period delay is a circle: every recurrence lies
    on a long diagonal line.

    >>> import numpy as np
    >>> res = rqa(np.sin(2 * np.pi * np.arange(2000) / 48), dim=2, tau=12, rate=0.02)
    >>> res.DET > 0.99, res.Lmax > 1000
    (True, True)
    """
    if (radius is None) == (rate is None):
        raise ValueError("give exactly one of radius= (a threshold) and rate= (a recurrence rate, "
                         "e.g. 0.01)")
    pts = _embed(x, dim, tau)
    n = pts.shape[0]
    theiler = check_int(theiler, "theiler", minimum=0)
    lmin = check_int(lmin, "lmin", minimum=1)
    vmin = check_int(vmin, "vmin", minimum=1)
    max_pixels = check_int(max_pixels, "max_pixels", minimum=1)
    n_pairs = check_int(n_pairs, "n_pairs", minimum=1000)
    code = metric_code(metric)
    if n < theiler + 2:
        raise ValueError(f"{n} points with theiler={theiler} leave no pair to compare; lower "
                         "theiler or give a longer series")
    warn = []
    if radius is not None:
        radius = check_positive(radius, "radius")
        bound = radius * radius if code == _kernels.EUCLIDEAN else radius
        source, used_pairs, rate_target = "given", 0, None
    else:
        rate_target = _check_rate(rate)
        bound, source, used_pairs = _bound_for_rate(pts, rate_target, theiler, code, n_pairs,
                                                    random_state)
        radius = math.sqrt(bound) if code == _kernels.EUCLIDEAN else bound
        if bound == 0.0:
            warn.append("the radius for this rate is 0 (many identical points); give a radius")
    tree = build_tree(pts, check_int(leaf_size, "leaf_size", minimum=1))
    step = max(1, math.ceil(n / max_pixels))
    side = math.ceil(n / step)
    image = np.zeros((side, side))
    pix = (np.arange(n) // step).astype(np.int32)
    stamps = np.full((2, n), -1, np.int32)  # int32: half the cache footprint
    lens = np.zeros((2, n), np.int32)
    diag_at = np.zeros(n + 2, np.int64)
    vert = np.zeros(n + 2, np.int64)
    i0 = 0
    rows_per_batch = 256
    cap = 64
    while i0 < n:
        i1 = min(n, i0 + rows_per_batch)
        capped, counts = _k.radius_rows_capped(pts, i0, i1, *tree, theiler, code, bound, cap)
        offsets = np.zeros(i1 - i0 + 1, np.int64)
        np.cumsum(counts, out=offsets[1:])
        rows = _k.radius_rows_pack(pts, i0, i1, *tree, theiler, code, bound, capped, offsets)
        del capped
        _k.rqa_merge(i0, i1, rows, offsets, theiler, stamps, lens, diag_at, vert, image, pix)
        # next batch: a cap that holds ~95 % of rows, rows that keep the batch near its budget
        cap = int(max(16, np.quantile(counts, 0.95) * 1.25))
        rows_per_batch = int(min(65536, max(16, BATCH_NEIGHBOURS // (2 * cap))))
        i0 = i1
    # lines of length >= L in the upper triangle: diag_at[L]; P(L) = both triangles
    diag = 2 * (diag_at[:-1] - diag_at[1:])
    diag[0] = 0
    total = int(vert @ np.arange(vert.size))
    last = np.flatnonzero(diag)
    diag = diag[: (last[-1] + 1) if last.size else 1]
    last = np.flatnonzero(vert)
    vert = vert[: (last[-1] + 1) if last.size else 1]
    DET, L, ENTR, Lmax = _line_measures(diag, lmin)
    LAM, TT, _, Vmax = _line_measures(vert, vmin)
    RR = total / ((n - theiler) * (n - theiler - 1))
    if total == 0:
        warn.append(f"no pair recurs at radius {radius:.4g}; DET, L, ENTR, LAM and TT are "
                    "undefined (NaN); give a larger radius or a rate")
    elif math.isnan(L):
        warn.append(f"no diagonal line of length >= lmin={lmin}: L and ENTR are undefined")
    if step > 1:
        cells = np.full(side, float(step))
        cells[-1] = n - step * (side - 1)
        image /= np.outer(cells, cells)
    for w in warn:
        _warnings.warn(w, EstimateWarning, stacklevel=2)
    embedded = np.ndim(x) == 2 and np.shape(x)[1] > 1  # points given, as _embed decides
    params = {"dim": 1 if embedded else int(dim), "tau": int(tau),
              "theiler": theiler, "metric": metric, "lmin": lmin, "vmin": vmin,
              "radius": radius, "radius_source": source, "rate_target": rate_target,
              "n_pairs_sampled": used_pairs, "n_points": n, "conventions": RQA_CONVENTIONS}
    return RQAResult(RR=RR, DET=DET, L=L, Lmax=Lmax, ENTR=ENTR, LAM=LAM, TT=TT, Vmax=Vmax,
                     radius=radius, n_points=n, n_recurrences=total, diagonal_hist=diag,
                     vertical_hist=vert, image=image, image_step=step, params=params,
                     warnings=tuple(warn))


def plot_recurrence(result, ax=None, *, cmap: str = "Greys"):
    """The recurrence plot of an `RQAResult` (downsampled records: recurrence density per block).

    `result` is what `rqa` returned; `ax` the matplotlib Axes to draw on (None makes a new
    5.5 x 5 inch figure); `cmap` the name of the matplotlib colormap of the picture. Returns
    the Axes. Reads the result only.
    """
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(5.5, 5.0), layout="constrained")
    n = result.n_points
    step = result.image_step
    img = result.image
    vmax = 1.0 if step == 1 else max(float(img.max()), 1e-12)
    im = ax.imshow(img, origin="lower", cmap=cmap, vmin=0.0, vmax=vmax, interpolation="nearest",
                   extent=(0, img.shape[1] * step, 0, img.shape[0] * step))
    if step > 1:
        ax.figure.colorbar(im, ax=ax, label=f"share of recurrent pairs per {step} x {step} block")
    ax.set_xlabel("j (sample)")
    ax.set_ylabel("i (sample)")
    ax.set_xlim(0, n)
    ax.set_ylim(0, n)
    ax.set_title(f"RR {100 * result.RR:.2g} %, DET {result.DET:.3g}, LAM {result.LAM:.3g}, "
                 f"radius {result.radius:.3g}")
    return ax

"""Entropies of a record: sample, approximate and permutation entropy.

sample_entropy        SampEn(m, r) of Richman & Moorman (2000), or nolds' variant of it
approximate_entropy   ApEn(m, r) of Pincus (1991)
permutation_entropy   Bandt & Pompe (2002) entropy of ordinal patterns, in nats or normalised
sample_entropy_min_length, approximate_entropy_min_length, permutation_entropy_min_length
plot_entropy          the evidence of an EntropyResult (match counts, or pattern frequencies)
EntropyResult         the value with its counts, the parameters used and warnings
EntropyWarning        a value that is infinite, undefined or resting on too few samples

All entropies are in nats (natural logarithms). Templates are delay vectors
``x[i], x[i + tau], ..., x[i + (dim - 1) tau]``; `tolerance` r is in the units of x and the
distance between templates is the maximum norm (Chebyshev), as in both papers.

Counting. SampEn and ApEn need the number of template pairs within r. A naive double loop
costs O(N^2) time (nolds: 10-15 s at N = 10^4 here); instead, 1-D templates are counted by
binary search in the sorted values, 2-D ones by a sweep with a Fenwick tree (O(N log N)), and
longer ones by a dual-tree traversal of a kd-tree whose nodes know their size: a pair of nodes
wholly within r is counted without visiting its points (time about O(N^(2 - 1/d)) for white
noise, far less for low-dimensional data). Memory is O(N dim). The counts are exact (see
``nolds_sc._kernels.entropy``), so SampEn equals the brute-force definition bit for bit.
Measured (benchmarks/bench_toolbox.py, 2 cores shared with other jobs, load 6-8): dim = 2 at
N = 10^4 in 0.06 s against 25 s for nolds 0.6.3 (415x, same value); at N = 10^6, 9.3 s for the
logistic map and 31 s wall / 15 s CPU for white noise (the worst case: A needs a 3-D count).

Definitions (sample entropy). Both count, over the same N - dim*tau templates, the pairs
i < j within r at length dim (B) and at length dim + 1 (A); SampEn = -ln(A / B).

* ``definition="richman-moorman"`` (default): a match is d <= r (Richman & Moorman 2000, as in
  PhysioNet's sampen.c), default r = 0.2 SD (sample standard deviation, ddof = 1).
* ``definition="nolds"``: a match is d < r (nolds ``sampen(closed=False)``), default
  r = SD * 0.1164 * (0.5627 ln(dim) + 1.3334), nolds' dimension-corrected tolerance (0.2 SD at
  dim = 2).  With equal parameters the value equals nolds' ``sampen`` (the tests check 1e-12).

For an i.i.d. series the probability that two values match is p = P(|x - y| <= r), the same at
every length, so SampEn -> -ln p (uniform on [0, 1]: p = 2r - r^2); ApEn tends to the same limit
but is biased low at finite N by its self-matches (Richman & Moorman 2000).
"""
from __future__ import annotations

import math
import warnings as _warnings
from dataclasses import dataclass

import numpy as np

from ._kernels import entropy as _kernels_entropy
from ._validation import as_series, check_int, check_min_length, check_positive
from ._results_base import EstimateWarning, Result
from .neighbors import build_tree

__all__ = [
    "sample_entropy",
    "approximate_entropy",
    "permutation_entropy",
    "sample_entropy_min_length",
    "approximate_entropy_min_length",
    "permutation_entropy_min_length",
    "plot_entropy",
    "EntropyResult",
    "EntropyWarning",
]

#: Largest permutation-entropy order (10! = 3,628,800 patterns).
MAX_ORDER = 10
_LEAF = 32


class EntropyWarning(EstimateWarning):
    """The entropy is infinite or undefined, or rests on too few templates or patterns."""


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class EntropyResult(Result):
    """An entropy estimate.

    Attributes
    ----------
    kind : str
        ``"sample"``, ``"approximate"`` or ``"permutation"``.
    value : float
        The entropy in nats; for ``permutation`` with ``normalize=True`` divided by ln(dim!)
        (between 0 and 1). inf when no template pair matches at length dim + 1, NaN when none
        matches at length dim either.
    value_nats : float
        The entropy in nats (equal to `value` unless normalised).
    normalized : float
        Permutation entropy / ln(dim!) (NaN for the other kinds).
    counts : dict
        sample: ``B`` and ``A`` (matching pairs i < j at lengths dim and dim + 1) and
        ``n_templates``; approximate: ``phi_m``, ``phi_m1`` and the template numbers;
        permutation: ``n_patterns`` (windows), ``observed`` (distinct patterns seen) and
        ``possible`` (dim!).
    histogram : ndarray
        sample: one row, the fractions B / P and A / P of the P = n(n-1)/2 template pairs that
        match at lengths dim and dim + 1 (their ratio is exp(-SampEn)). approximate:
        per-template numbers of matches (self excluded) binned on `bin_edges`, row 0 at length
        dim, row 1 at dim + 1. permutation: relative frequency of every observed pattern,
        largest first (one row).
    bin_edges : ndarray
        sample: the two template lengths; approximate: edges of the match-count bins;
        permutation: empty.
    params : dict
        Everything used: dim, tau, tolerance (and how it was chosen), definition, closed,
        n_samples.
    warnings : tuple of str
    """

    kind: str
    value: float
    value_nats: float
    normalized: float
    counts: dict
    histogram: np.ndarray
    bin_edges: np.ndarray
    params: dict
    warnings: tuple[str, ...] = ()



def _warn(msgs, text):
    msgs.append(text)
    _warnings.warn(text, EntropyWarning, stacklevel=3)


def sample_entropy_min_length(*, dim: int = 2, tau: int = 1) -> int:
    """Fewest samples `sample_entropy` accepts: dim*tau + 2 (two templates to compare)."""
    return check_int(dim, "dim", minimum=1) * check_int(tau, "tau", minimum=1) + 2


def approximate_entropy_min_length(*, dim: int = 2, tau: int = 1) -> int:
    """Fewest samples `approximate_entropy` accepts: dim*tau + 1."""
    return check_int(dim, "dim", minimum=1) * check_int(tau, "tau", minimum=1) + 1


def permutation_entropy_min_length(*, dim: int = 3, tau: int = 1) -> int:
    """Fewest samples `permutation_entropy` accepts: (dim - 1)*tau + 1 (one pattern)."""
    return (check_int(dim, "dim", minimum=2) - 1) * check_int(tau, "tau", minimum=1) + 1


def _sd(x):
    sd = float(np.std(x, ddof=1))
    if sd == 0.0:
        raise ValueError("the series is constant: its entropy is undefined; check the column")
    return sd


def _tolerance(x, tolerance, dim, definition):
    if tolerance is not None:
        return check_positive(tolerance, "tolerance"), "user"
    if definition == "nolds":
        return _sd(x) * 0.1164 * (0.5627 * np.log(dim) + 1.3334), "nolds: SD*0.1164*(0.5627 ln dim + 1.3334)"
    return 0.2 * _sd(x), "0.2 SD"


def _subtree_roots(left, right, depth=7):
    """Disjoint subtrees covering every point (2^depth, fewer where leaves come first)."""
    cur = [0]
    for _ in range(depth):
        cur = [c for n in cur for c in ((left[n], right[n]) if left[n] >= 0 else (n,))]
    return np.asarray(cur, np.int64)


def _counts(points, r, closed):
    """Per-row number of rows within Chebyshev distance r (itself included), exactly.

    1-D: binary searches in the sorted values; 2-D: a sweep with a Fenwick tree (O(N log N));
    more dimensions: a dual-tree traversal of a kd-tree with subtree sizes.
    """
    d = points.shape[1]
    r = float(r)
    closed = bool(closed)
    if d == 1:
        v = np.ascontiguousarray(points[:, 0])
        return _kernels_entropy.sorted_counts_1d(v, np.sort(v), r, closed)
    if d == 2:
        order1 = np.argsort(points[:, 0], kind="stable")
        order2 = np.argsort(points[:, 1], kind="stable")
        rank2 = np.empty(points.shape[0], np.int64)
        rank2[order2] = np.arange(points.shape[0])
        sorted2 = np.ascontiguousarray(points[order2, 1])
        return _kernels_entropy.sweep_counts_2d(points, order1, sorted2, rank2, r, closed)
    perm, start, end, left, right, lo, hi, pp = build_tree(points, _LEAF)
    roots = _subtree_roots(left, right)
    return _kernels_entropy.dual_range_counts(perm, start, end, left, right, lo, hi, pp, r,
                                              closed, roots)


def _start_pairs(left, right, depth=8):
    """Node pairs that split the unordered pairs of distinct points into disjoint sets."""
    pairs = [(0, 0)]
    for _ in range(depth):
        nxt = []
        for a, b in pairs:
            if a == b and left[a] >= 0:
                nxt += [(left[a], left[a]), (right[a], right[a]), (left[a], right[a])]
            elif a != b and left[a] >= 0:
                nxt += [(left[a], b), (right[a], b)]
            elif a != b and left[b] >= 0:
                nxt += [(a, left[b]), (a, right[b])]
            else:
                nxt.append((a, b))
        pairs = nxt
    return (np.array([p[0] for p in pairs], np.int64), np.array([p[1] for p in pairs], np.int64))


def _pair_total(points, r, closed):
    """Number of unordered pairs of distinct rows within Chebyshev distance r, exactly."""
    if points.shape[1] <= 2:
        c = _counts(points, r, closed)
        return int(c.sum() - c.size) // 2
    perm, start, end, left, right, lo, hi, pp = build_tree(points, 12)
    pa, pb = _start_pairs(left, right)
    return int(_kernels_entropy.dual_pair_total(start, end, left, right, lo, hi, pp, float(r),
                                                bool(closed), pa, pb).sum())


def _match_histogram(c_m, c_m1):
    top = max(1, int(c_m.max()))
    edges = np.unique(np.r_[0, np.round(np.geomspace(1, top + 1, 40))]).astype(float)
    h0, _ = np.histogram(c_m, edges)
    h1, _ = np.histogram(c_m1, edges)
    return np.vstack([h0, h1]).astype(float), edges


def _templates(x, dim, tau, min_length, fn):
    dim = check_int(dim, "dim", minimum=1)
    tau = check_int(tau, "tau", minimum=1)
    check_min_length(x.size, min_length, f"{fn} with dim={dim}, tau={tau}",
                     "lower dim or tau, or use a longer record")
    return dim, tau


def sample_entropy(x, *, dim: int = 2, tau: int = 1, tolerance: float | None = None,
                   definition: str = "richman-moorman") -> EntropyResult:
    """Sample entropy SampEn(dim, r) -> EntropyResult (nats).

    Parameters
    ----------
    x : array_like, shape (n,)
    dim : int
        Template length m (samples per template).
    tau : int
        Delay between the samples of a template, in samples.
    tolerance : float or None
        r, in the units of x (default: 0.2 SD for Richman & Moorman, nolds' dimension-corrected
        value for ``definition="nolds"``).
    definition : {"richman-moorman", "nolds"}
        Match when d <= r (Richman & Moorman 2000) or d < r (nolds), see the module notes.

    Returns
    -------
    EntropyResult
        ``value`` = -ln(A / B); ``counts`` holds A, B and the number of templates.

    Notes
    -----
    Richman & Moorman recommend dim = 2, r = 0.1-0.25 SD and at least 10^dim samples; the
    value is only meaningful where A is large enough for -ln(A/B) to be stable (A >= 10 or so),
    which the result warns about.

    References
    ----------
    J. S. Richman, J. R. Moorman, Physiological time-series analysis using approximate entropy
    and sample entropy, Am. J. Physiol. Heart Circ. Physiol. 278 (2000) H2039-H2049.
    """
    if definition not in ("richman-moorman", "nolds"):
        raise ValueError(f"unknown definition {definition!r}; use 'richman-moorman' or 'nolds'")
    x = as_series(x)
    dim, tau = _templates(x, dim, tau, sample_entropy_min_length(dim=dim, tau=tau),
                          "sample entropy")
    r, how = _tolerance(x, tolerance, dim, definition)
    closed = definition == "richman-moorman"
    n = x.size - dim * tau
    pts = _kernels_entropy.template_points(x, dim + 1, tau, n)
    A = _pair_total(pts, r, closed)
    B = _pair_total(np.ascontiguousarray(pts[:, :dim]), r, closed)
    msgs = []
    if B == 0:
        value = float("nan")
        _warn(msgs, f"no two templates of length {dim} are within r={r:.4g}: the sample entropy "
                    "is undefined; raise tolerance or use a longer record")
    elif A == 0:
        value = float("inf")
        _warn(msgs, f"no two templates of length {dim + 1} are within r={r:.4g}: the sample "
                    "entropy is infinite; raise tolerance or use a longer record")
    else:
        value = -math.log(A / B)
        if A < 10:
            _warn(msgs, f"only {A} template pairs match at length {dim + 1}: the value is "
                        "unstable; raise tolerance or use a longer record")
    if x.size < 10 ** min(dim, 9):
        _warn(msgs, f"{x.size:,} samples for dim={dim}: Richman & Moorman (2000) advise at least "
                    f"10^dim = {10 ** dim:,}; lower dim or use a longer record")
    pairs = n * (n - 1) / 2.0
    return EntropyResult(
        kind="sample", value=value, value_nats=value, normalized=float("nan"),
        counts=dict(B=B, A=A, n_templates=int(n)),
        histogram=np.array([[B / pairs, A / pairs]]), bin_edges=np.array([dim, dim + 1], float),
        params=dict(dim=dim, tau=tau, tolerance=float(r), tolerance_rule=how,
                    definition=definition, closed=closed, n_samples=int(x.size)),
        warnings=tuple(msgs))


def approximate_entropy(x, *, dim: int = 2, tau: int = 1,
                        tolerance: float | None = None) -> EntropyResult:
    """Approximate entropy ApEn(dim, r) = Phi^dim(r) - Phi^(dim+1)(r) -> EntropyResult (nats).

    Parameters
    ----------
    x : array_like, shape (n,)
    dim : int
        Template length m.
    tau : int
        Delay between the samples of a template, in samples.
    tolerance : float or None
        r in the units of x (default 0.2 SD, ddof = 1).

    Returns
    -------
    EntropyResult
        ``counts`` holds Phi^m, Phi^(m+1) and the numbers of templates.

    Notes
    -----
    Phi^m = mean over the N - (m-1) tau templates i of ln C_i^m, where C_i^m is the fraction
    of templates within r of template i (d <= r, itself included: the self-match keeps the
    logarithm finite and biases ApEn low for short records, the reason sample entropy was
    introduced).

    References
    ----------
    S. M. Pincus, Approximate entropy as a measure of system complexity, Proc. Natl. Acad. Sci.
    USA 88 (1991) 2297-2301.
    """
    x = as_series(x)
    dim, tau = _templates(x, dim, tau, approximate_entropy_min_length(dim=dim, tau=tau),
                          "approximate entropy")
    r, how = _tolerance(x, tolerance, dim, "richman-moorman")
    n_m = x.size - (dim - 1) * tau
    n_m1 = x.size - dim * tau
    c_m = _counts(_kernels_entropy.template_points(x, dim, tau, n_m), r, True)
    c_m1 = _counts(_kernels_entropy.template_points(x, dim + 1, tau, n_m1), r, True)
    phi_m = float(np.mean(np.log(c_m / n_m)))
    phi_m1 = float(np.mean(np.log(c_m1 / n_m1)))
    value = phi_m - phi_m1
    msgs = []
    if x.size < 10 ** min(dim, 9):
        _warn(msgs, f"{x.size:,} samples for dim={dim}: Pincus (1991) advises 10^dim to 30^dim "
                    f"samples ({10 ** dim:,} or more); lower dim or use a longer record")
    hist, edges = _match_histogram(c_m - 1, c_m1 - 1)
    return EntropyResult(
        kind="approximate", value=value, value_nats=value, normalized=float("nan"),
        counts=dict(phi_m=phi_m, phi_m1=phi_m1, n_templates_m=int(n_m), n_templates_m1=int(n_m1)),
        histogram=hist, bin_edges=edges,
        params=dict(dim=dim, tau=tau, tolerance=float(r), tolerance_rule=how,
                    definition="pincus", closed=True, n_samples=int(x.size)),
        warnings=tuple(msgs))


def permutation_entropy(x, *, dim: int = 3, tau: int = 1, normalize: bool = False) -> EntropyResult:
    """Permutation entropy of the ordinal patterns of order `dim` -> EntropyResult.

    Parameters
    ----------
    x : array_like, shape (n,)
    dim : int
        Order: the number of samples in a pattern, 2 <= dim <= 10.
    tau : int
        Delay between the samples of a pattern, in samples.
    normalize : bool
        If True, `value` is H / ln(dim!) (0 for a monotone series, 1 when every pattern is
        equally frequent); else H in nats. Both are always in the result.

    Returns
    -------
    EntropyResult

    Notes
    -----
    H = -sum p_pi ln p_pi over the patterns pi seen in the N - (dim-1) tau windows. Equal values
    are ranked by position (Bandt & Pompe 2002). The estimate is biased low unless the windows
    outnumber the dim! patterns many times; the result warns below 5 dim! windows.

    References
    ----------
    C. Bandt, B. Pompe, Permutation entropy: a natural complexity measure for time series,
    Phys. Rev. Lett. 88 (2002) 174102.
    """
    x = as_series(x)
    dim = check_int(dim, "dim", minimum=2, maximum=MAX_ORDER)
    tau = check_int(tau, "tau", minimum=1)
    check_min_length(x.size, permutation_entropy_min_length(dim=dim, tau=tau),
                     f"permutation entropy with dim={dim}, tau={tau}",
                     "lower dim or tau, or use a longer record")
    n = x.size - (dim - 1) * tau
    codes = _kernels_entropy.ordinal_codes(x, dim, tau, n)
    possible = math.factorial(dim)
    freq = np.bincount(codes, minlength=possible).astype(float)
    p = freq[freq > 0] / n
    h = float(-(p * np.log(p)).sum()) + 0.0
    hn = h / math.log(possible)
    msgs = []
    if n < 5 * possible:
        _warn(msgs, f"{n:,} patterns for {possible:,} possible ones (dim={dim}): the entropy is "
                    f"biased low below about 5 dim! = {5 * possible:,}; lower dim or use a "
                    "longer record")
    return EntropyResult(
        kind="permutation", value=hn if normalize else h, value_nats=h, normalized=hn,
        counts=dict(n_patterns=int(n), observed=int(p.size), possible=int(possible)),
        histogram=np.sort(p)[::-1][None, :], bin_edges=np.empty(0),
        params=dict(dim=dim, tau=tau, normalize=bool(normalize), n_samples=int(x.size)),
        warnings=tuple(msgs))


def plot_entropy(result: EntropyResult, ax=None):
    """Evidence of an entropy: per-template match counts (sample, approximate) at lengths dim
    and dim + 1, or the frequencies of the ordinal patterns (permutation) against the uniform
    level 1/dim!. `result` is what `sample_entropy`, `approximate_entropy` or
    `permutation_entropy` returned; `ax` the matplotlib Axes to draw on (None makes a new
    7 x 4.5 inch figure). Returns the Axes."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7.0, 4.5), layout="constrained")
    p = result.params
    if result.kind == "permutation":
        freq = np.asarray(result.histogram)[0]
        ax.bar(np.arange(freq.size), freq, width=1.0, color="C0")
        ax.axhline(1.0 / result.counts["possible"], color="C3", ls="--", label="uniform 1/dim!")
        ax.set_xlabel("ordinal pattern (most frequent first)")
        ax.set_ylabel("relative frequency")
        ax.set_title(f"permutation entropy {result.value_nats:.4g} nats "
                     f"({result.normalized:.3f} of ln {p['dim']}!)")
        ax.legend()
        return ax
    edges = np.asarray(result.bin_edges)
    h = np.asarray(result.histogram)
    if result.kind == "sample":
        ax.semilogy(edges, h[0], "o-", color="C0")
        for m, v in zip(edges, h[0]):
            ax.annotate(f"{v:.3g}", (m, v), textcoords="offset points", xytext=(6, 4))
        ax.set_xticks(edges)
        ax.set_xlabel("template length")
        ax.set_ylabel("fraction of template pairs within r")
        ax.set_title(f"sample entropy {result.value:.4g} nats = -ln(A/B), "
                     f"r = {p['tolerance']:.3g}")
        return ax
    mids = np.sqrt(np.maximum(edges[:-1], 0.5) * np.maximum(edges[1:], 1.0))
    ax.step(mids, h[0], where="mid", label=f"length {p['dim']}")
    ax.step(mids, h[1], where="mid", label=f"length {p['dim'] + 1}")
    ax.set_xscale("symlog", linthresh=1.0)
    ax.set_xlabel(f"matches per template (r = {p['tolerance']:.3g})")
    ax.set_ylabel("templates")
    ax.set_title(f"approximate entropy {result.value:.4g} nats")
    ax.legend()
    return ax

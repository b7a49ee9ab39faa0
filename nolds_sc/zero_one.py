"""The 0-1 test for chaos (Gottwald & Melbourne 2004, 2009).

chaos01            K (about 1: chaotic, about 0: regular) as the median over random frequencies c
                   of the correlation of the modified mean square displacement with n
oversampling       the subsampling factor the record needs (1 if it is not oversampled)
plot_chaos01       K_c against c, and the displacement curves of the median c
Chaos01Result, OversamplingWarning

The test. For a frequency c in (pi/5, 4 pi/5) the observable phi(j) drives the translation
variables p_c(n) = sum_{j<=n} phi(j) cos(jc), q_c(n) = sum_{j<=n} phi(j) sin(jc). Their mean square
displacement M_c(n) = mean_j |z(j+n) - z(j)|^2, z = p + iq, n = 1 .. n_cut (= N/10), grows
linearly in n when the dynamics is chaotic (the motion in the (p, q) plane is diffusive) and is
bounded when it is regular. The *modified* displacement D_c(n) = M_c(n) - (E phi)^2
(1 - cos nc) / (1 - cos c) removes the oscillating term that a nonzero mean produces and that
otherwise dominates short records. K_c is the correlation coefficient of D_c(n) with n (the
correlation method of Gottwald & Melbourne 2009, better than a log-log slope); K is the median
of K_c over `n_freq` random c, which discards the c that resonate with a period of the data.

Computation. The sum over j is done for all n at once: |z(j+n) - z(j)|^2 expands into two sums
of |z|^2 (prefix sums) and the autocorrelation of z (one FFT of length about N + n_cut). One
frequency costs O(N log N); 100 frequencies at N = 10^5 take about a second.

Oversampling. The test assumes that successive samples are not strongly correlated. A flow
sampled finely (many samples per oscillation) looks regular over n_cut = N/10 samples and gives
K near 0 however chaotic it is (Gottwald & Melbourne 2009, Sec. 5; Melbourne & Gottwald 2009).
`oversampling` takes the record as oversampled when its autocorrelation stays above 1/e for
more than 2 samples (the rule the embedding uses for maps) and suggests subsampling by the
first minimum of the average mutual information; the result warns and gives the factor, and
``subsample="auto"`` applies it.

References
----------
G. A. Gottwald, I. Melbourne, A new test for chaos in deterministic systems, Proc. R. Soc.
Lond. A 460 (2004) 603-611.
G. A. Gottwald, I. Melbourne, On the implementation of the 0-1 test for chaos, SIAM J. Appl.
Dyn. Syst. 8 (2009) 129-145.
I. Melbourne, G. A. Gottwald, Power spectra methods for a zero-one test for chaos,
Nonlinearity 21 (2008) 179-189.
G. A. Gottwald, I. Melbourne, On the validity of the 0-1 test for chaos, Nonlinearity 22
(2009) 1367-1382.
"""
from __future__ import annotations

import math
import warnings as _warnings
from dataclasses import dataclass

import numpy as np

from ._kernels import zero_one as _kernels_zero_one
from ._validation import as_rng, as_series, check_int, check_min_length
from ._results_base import EstimateWarning, Result

__all__ = ["chaos01", "oversampling", "plot_chaos01", "Chaos01Result", "OversamplingWarning",
           "CHAOS01_MIN_LENGTH"]

#: Fewest samples (after subsampling) the test accepts: n_cut = N/10 must leave 10 lags.
CHAOS01_MIN_LENGTH = 100


class OversamplingWarning(EstimateWarning):
    """The record is oversampled: the 0-1 test would call a chaotic flow regular."""


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class Chaos01Result(Result):
    """Outcome of the 0-1 test.

    Attributes
    ----------
    K : float
        Median of K_c over the frequencies: near 1 for chaotic, near 0 for regular dynamics.
    K_per_c : ndarray
        K_c for every frequency (same order as `c`).
    c : ndarray
        The frequencies (radians per sample), drawn uniformly from (pi/5, 4 pi/5).
    n : ndarray of int
        Lags 1 .. n_cut of the displacement curves (samples of the record actually tested).
    displacement : ndarray
        D_c(n) (modified mean square displacement) at the frequency whose K_c is the median.
    spread : (float, float)
        25 % and 75 % quantiles of K_c (how consistent the frequencies are).
    subsample : int
        Every `subsample`-th sample was used.
    suggested_subsample : int
        What `oversampling` advises (1: not oversampled).
    params : dict
    warnings : tuple of str
    """

    K: float
    K_per_c: np.ndarray
    c: np.ndarray
    n: np.ndarray
    displacement: np.ndarray
    spread: tuple[float, float]
    subsample: int
    suggested_subsample: int
    params: dict
    warnings: tuple[str, ...] = ()

    _int_arrays = ("n",)


    def __repr__(self):  # K_per_c and the displacement curve hold hundreds of values
        return (f"Chaos01Result(K={self.K:.4g}, spread=({self.spread[0]:.3g}, "
                f"{self.spread[1]:.3g}), n_freq={self.K_per_c.size}, subsample={self.subsample}, "
                f"suggested_subsample={self.suggested_subsample}, warnings={len(self.warnings)})")


def oversampling(x) -> tuple[int, str]:
    """Subsampling factor for the 0-1 test of the series `x` (1-D, not constant) and how it was
    found -> (factor, reason).

    1 when the autocorrelation falls below 1/e within 2 samples (map-like record); else the
    first minimum of the average mutual information (16 bins), or the 1/e autocorrelation time
    when the mutual information has no minimum.
    """
    from .delay import mutual_information, select_delay
    from .selection import MAP_LIKE_SAMPLES, default_max_lag
    from .theiler import decorrelation_time

    x = as_series(x)
    if np.ptp(x) == 0:
        raise ValueError("the series is constant; check the column")
    t = decorrelation_time(x)
    if t <= MAP_LIKE_SAMPLES:
        return 1, f"autocorrelation below 1/e within {t} sample(s): not oversampled"
    with _warnings.catch_warnings():
        _warnings.simplefilter("ignore", EstimateWarning)
        choice = select_delay(mutual_information(x, max_lag=default_max_lag(x)))
    if choice.fallback:
        return max(2, int(t)), f"1/e autocorrelation time {t} samples (no mutual-information minimum)"
    return max(2, int(choice.tau)), f"first minimum of the mutual information at lag {choice.tau}"


def _kc(phi, c, n_cut, mean_phi):
    """K_c and D_c(1..n_cut) for one frequency."""
    N = phi.size
    z, csum = _kernels_zero_one.translation(phi, c)
    n = np.arange(1, n_cut + 1)
    from scipy.fft import fft, ifft, next_fast_len

    L = next_fast_len(N + n_cut + 1)
    Z = fft(z, L)
    corr = ifft(np.abs(Z) ** 2)[1:n_cut + 1].real  # sum_j conj(z_j) z_{j+n}
    # sum_{j=1}^{N-n} |z(j+n)|^2 + |z(j)|^2 - 2 Re conj(z_j) z_{j+n}
    s = (csum[N] - csum[n]) + csum[N - n] - 2.0 * corr
    M = s / (N - n)
    D = M - mean_phi ** 2 * (1.0 - np.cos(n * c)) / (1.0 - math.cos(c))
    if np.ptp(D) == 0:
        return 0.0, D
    return float(np.corrcoef(n, D)[0, 1]), D


def chaos01(x, *, n_freq: int = 100, n_cut: int | None = None, subsample="check",
            random_state=0) -> Chaos01Result:
    """0-1 test for chaos -> Chaos01Result (K near 1: chaotic, near 0: regular).

    Parameters
    ----------
    x : array_like, shape (n,)
        The observable phi(j), one value per sample.
    n_freq : int
        Number of random frequencies c (Gottwald & Melbourne 2009 use 100).
    n_cut : int or None
        Largest lag of the displacement curve, in samples of the tested record (default N/10).
    subsample : int, "check" or "auto"
        Use every `subsample`-th sample. ``"check"`` (default): use every sample, but diagnose
        oversampling and warn with the suggested factor; ``"auto"``: apply the suggestion;
        an integer: use it (the diagnosis still runs and warns if it disagrees).
    random_state : None, int or numpy Generator
        Seed of the frequencies.

    Returns
    -------
    Chaos01Result

    Notes
    -----
    K is 0 or 1 only asymptotically; with N = 10^4 regular records give |K| < 0.1 and chaotic
    ones K > 0.9 (Gottwald & Melbourne 2009). Noise gives K near 1 too: the test separates
    regular from irregular motion, not chaos from noise.
    """
    x = as_series(x)
    if np.ptp(x) == 0:
        raise ValueError("the series is constant: the 0-1 test needs a varying observable; "
                         "check the column")
    n_freq = check_int(n_freq, "n_freq", minimum=1)
    rng = as_rng(random_state)
    suggested, reason = oversampling(x)
    msgs = []
    if isinstance(subsample, str):
        if subsample not in ("check", "auto"):
            raise ValueError(f"subsample must be an integer, 'check' or 'auto', got {subsample!r}")
        step = suggested if subsample == "auto" else 1
    else:
        step = check_int(subsample, "subsample", minimum=1)
    if step < suggested:
        msgs.append(f"the record looks oversampled ({reason}): the 0-1 test can return K near 0 "
                    f"for a chaotic flow; subsample by {suggested} (subsample={suggested}, CLI "
                    f"--subsample {suggested}) or pass subsample='auto'")
        _warnings.warn(msgs[-1], OversamplingWarning, stacklevel=2)
    phi = np.ascontiguousarray(x[::step])
    check_min_length(phi.size, CHAOS01_MIN_LENGTH, f"the 0-1 test (after subsampling by {step})",
                     "use a longer record or a smaller subsample factor")
    N = phi.size
    n_cut = N // 10 if n_cut is None else check_int(n_cut, "n_cut", minimum=10, maximum=N // 2)
    c = rng.uniform(math.pi / 5, 4 * math.pi / 5, size=n_freq)
    mean_phi = float(phi.mean())
    kc = np.empty(n_freq)
    curves = []
    for i, ci in enumerate(c):
        kc[i], D = _kc(phi, float(ci), n_cut, mean_phi)
        curves.append(D)
    K = float(np.median(kc))
    mid = int(np.argsort(kc)[(n_freq - 1) // 2])
    q25, q75 = np.percentile(kc, [25, 75])
    if N < 1000:
        msgs.append(f"{N:,} samples: K converges to 0 or 1 slowly; below about 1,000 samples "
                    "values between 0.1 and 0.9 are common; use a longer record")
        _warnings.warn(msgs[-1], EstimateWarning, stacklevel=2)
    return Chaos01Result(
        K=K, K_per_c=kc, c=c, n=np.arange(1, n_cut + 1), displacement=curves[mid],
        spread=(q25, q75), subsample=int(step), suggested_subsample=int(suggested),
        params=dict(n_freq=n_freq, n_cut=int(n_cut), n_samples=int(x.size), n_tested=int(N),
                    c_range=[math.pi / 5, 4 * math.pi / 5], method="correlation",
                    modified=True, oversampling=reason,
                    subsample_rule=subsample if isinstance(subsample, str) else "user"),
        warnings=tuple(msgs))


def plot_chaos01(result: Chaos01Result, ax=None):
    """K_c against c (with K as a line); the modified displacement of the median c in an
    inset. `result` is what `chaos01` returned; `ax` the matplotlib Axes to draw on (None makes
    a new 7 x 4.5 inch figure). Returns the Axes."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7.0, 4.5), layout="constrained")
    c = np.asarray(result.c)
    order = np.argsort(c)
    ax.plot(c[order], np.asarray(result.K_per_c)[order], ".", color="C0", label="K_c")
    ax.axhline(result.K, color="C3", label=f"K = median = {result.K:.3f}")
    ax.set_ylim(-0.1 if np.min(result.K_per_c) > -0.1 else None, 1.05)
    ax.set_xlabel("frequency c (radians per sample)")
    ax.set_ylabel("K_c")
    ax.set_title(f"0-1 test for chaos (subsample {result.subsample}, "
                 f"{result.params['n_tested']:,} samples)")
    ax.legend(loc="center right")
    inset = ax.inset_axes([0.08, 0.45, 0.35, 0.35])
    inset.plot(np.asarray(result.n), np.asarray(result.displacement), color="0.3", lw=0.8)
    inset.set_xlabel("n", fontsize=7)
    inset.set_ylabel("D_c(n)", fontsize=7)
    inset.tick_params(labelsize=6)
    return ax

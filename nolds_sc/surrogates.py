"""Surrogate data: could a positive exponent come from linear noise?

iaaft              one IAAFT surrogate (same amplitude distribution, nearly the same spectrum)
prediction_error   normalised error of a local-constant (nearest-neighbour) predictor
surrogate_test     the statistic on the data and on n surrogates, and a one-sided rank p-value

Null hypothesis: the record is a linear Gaussian process seen through a static, monotone
measurement function. IAAFT surrogates (Schreiber & Schmitz 1996) are realisations of that null
with the data's amplitude distribution (exactly) and power spectrum (to a relative error that the
iteration reduces). A statistic that is sensitive to nonlinear determinism - the error of a
nonlinear predictor, or the Lyapunov exponent itself - is computed on the data and on each
surrogate; if the data are more extreme than all but a few surrogates, the null is rejected.
With n surrogates the smallest possible p-value is 1/(n+1): 19 surrogates for a test at 5 %.

References
----------
T. Schreiber, A. Schmitz, "Improved surrogate data for nonlinearity tests", Phys. Rev. Lett. 77
(1996) 635. J. Theiler, S. Eubank, A. Longtin, B. Galdrikian, J. D. Farmer, "Testing for
nonlinearity in time series: the method of surrogate data", Physica D 58 (1992) 77.
"""
from __future__ import annotations

import math

import numpy as np

from . import _kernels
from ._validation import as_rng, as_series, check_int, check_min_length
from .embed import delay_embed
from .neighbors import knn_theiler
from .results import SurrogateResult
from .theiler import default_theiler

__all__ = ["iaaft", "prediction_error", "surrogate_test", "fast_length"]


def fast_length(n: int) -> int:
    """The largest length <= n whose FFT is fast (prime factors 2, 3, 5, 7 and 11 only).

    An FFT of a length with a large prime factor is 10-20 times slower (27626 = 2 x 19 x 727:
    6.9 ms against 0.48 ms for 27648 here), and IAAFT does two per iteration.
    """
    from scipy.fft import next_fast_len

    m = int(n)
    while m > 1 and next_fast_len(m, real=False) != m:
        m -= 1
    return m


def iaaft(x, *, random_state=None, max_iter: int = 1000) -> np.ndarray:
    """One iterative amplitude-adjusted Fourier-transform surrogate of `x`.

    Alternates between imposing the data's Fourier amplitudes (keeping the phases) and the data's
    sorted values (keeping the ranks) until the ranks stop changing or `max_iter` iterations.
    The result has exactly the values of `x`, reordered. `random_state` (None, int or numpy
    Generator) draws the random permutation of `x` the iteration starts from.
    """
    from scipy import fft

    x = as_series(x)
    rng = as_rng(random_state)
    sorted_x = np.sort(x)
    amplitude = np.abs(fft.rfft(x))
    y = rng.permutation(x)
    ranks = np.argsort(np.argsort(y))
    for _ in range(check_int(max_iter, "max_iter", minimum=1)):
        spec = fft.rfft(y)
        phases = spec / np.maximum(np.abs(spec), 1e-300)
        r = fft.irfft(amplitude * phases, x.size)
        new_ranks = np.argsort(np.argsort(r))
        y = sorted_x[new_ranks]
        if np.array_equal(new_ranks, ranks):
            break
        ranks = new_ranks
    return y


def prediction_error(x, *, dim: int, tau: int = 1, horizon: int | None = None,
                     n_neighbors: int = 5, theiler: int | None = None) -> float:
    """Normalised RMS error of predicting x `horizon` steps ahead from the mean future of the
    `n_neighbors` nearest delay vectors (local-constant predictor, Farmer & Sidorowich 1987).

    1 means no better than predicting the mean; deterministic data give values well below 1.
    The delay vectors have dimension `dim` and delay `tau` (samples); `horizon` defaults to
    `tau`. Neighbours within the Theiler window `theiler` (samples; None: `default_theiler`)
    are excluded.
    """
    x = as_series(x)
    dim = check_int(dim, "dim", minimum=1)
    tau = check_int(tau, "tau", minimum=1)
    horizon = tau if horizon is None else check_int(horizon, "horizon", minimum=1)
    theiler = default_theiler(x) if theiler is None else check_int(theiler, "theiler", minimum=0)
    span = (dim - 1) * tau
    check_min_length(x.size, span + horizon + 2 * (theiler + 1) + n_neighbors + 1,
                     f"dim={dim}, tau={tau}, horizon={horizon}, theiler={theiler}",
                     "use a longer record or lower dim, tau, horizon or theiler")
    pts = np.ascontiguousarray(delay_embed(x, dim=dim, tau=tau)[: x.size - span - horizon])
    queries = np.arange(pts.shape[0], dtype=np.int64)
    idx, _ = knn_theiler(pts, queries, n_neighbors, theiler, _kernels.EUCLIDEAN)
    target = x[queries + span + horizon]
    ok = idx >= 0
    futures = np.where(ok, x[np.where(ok, idx, 0) + span + horizon], 0.0)
    count = ok.sum(axis=1)
    good = count > 0
    pred = futures[good].sum(axis=1) / count[good]
    err = np.sqrt(np.mean((pred - target[good]) ** 2))
    sd = x.std()
    return float(err / sd) if sd > 0 else float("nan")


def surrogate_test(x, *, statistic="prediction_error", n_surrogates: int = 19,
                   kind: str = "iaaft", random_state=0, alpha: float = 0.05,
                   **statistic_kwargs) -> SurrogateResult:
    """Test the data against IAAFT surrogates with a nonlinear statistic.

    Parameters
    ----------
    x : array_like, shape (n,)
    statistic : "prediction_error", "exponent" or callable
        ``"prediction_error"``: `prediction_error(x, **statistic_kwargs)` (needs dim, tau);
        smaller is more deterministic. ``"exponent"``: `lyap_rosenstein(x, **statistic_kwargs)
        .exponent` (needs dim, tau, dt...); larger is more chaotic, NaN (no scaling region)
        counts as not chaotic. A callable ``f(x) -> float`` is taken as "larger is more extreme".
    n_surrogates : int
        Number of surrogates (19 gives a smallest p-value of 0.05).
    kind : {"iaaft"}
    random_state : None, int or Generator
    alpha : float
        Level of the test for `reject`.

    Returns
    -------
    SurrogateResult

    Notes
    -----
    The data are first cut to ``fast_length(len(x))`` samples (dropping typically a few
    samples, never more than 2 % above 1000 samples), so that the FFTs of the IAAFT iteration are
    fast; data and surrogates are compared at that same length.
    """
    x = as_series(x)
    x = x[: fast_length(x.size)]
    n_surrogates = check_int(n_surrogates, "n_surrogates", minimum=1)
    if kind != "iaaft":
        raise ValueError(f"unknown surrogate kind {kind!r}; use 'iaaft'")
    if np.ptp(x) == 0:
        raise ValueError("the series is constant: there is nothing to test")
    rng = as_rng(random_state)
    if statistic == "prediction_error":
        def stat(v):
            return prediction_error(v, **statistic_kwargs)
        smaller_is_extreme, name = True, "prediction_error"
    elif statistic == "exponent":
        import warnings

        from .results import EstimateWarning
        from .rosenstein import lyap_rosenstein

        def stat(v):
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", EstimateWarning)
                return lyap_rosenstein(v, **statistic_kwargs).exponent
        smaller_is_extreme, name = False, "exponent"
    elif callable(statistic):
        stat, smaller_is_extreme, name = statistic, False, getattr(statistic, "__name__", "custom")
    else:
        raise ValueError(f"unknown statistic {statistic!r}; use 'prediction_error', 'exponent' "
                         "or a callable")
    s_data = float(stat(x))
    s_surr = np.array([float(stat(iaaft(x, random_state=rng))) for _ in range(n_surrogates)])
    # NaN means "no exponent" (no scaling region) or "no prediction": the least extreme value,
    # for the data (then p = 1) and for surrogates alike
    if math.isnan(s_data):
        extreme = n_surrogates
    elif smaller_is_extreme:
        extreme = int(np.sum(s_surr <= s_data))
    else:
        extreme = int(np.sum(s_surr >= s_data))
    p = (1 + extreme) / (n_surrogates + 1)
    warn = []
    if 1.0 / (n_surrogates + 1) > alpha:
        warn.append(f"with {n_surrogates} surrogates the smallest possible p-value is "
                    f"{1 / (n_surrogates + 1):.3f} > alpha = {alpha}: the test can never reject; "
                    f"use at least {math.ceil(1 / alpha) - 1} surrogates")
    return SurrogateResult(n=n_surrogates, kind=kind, statistic=name, statistic_data=s_data,
                           statistic_surrogates=s_surr, p_value=p, alpha=alpha,
                           reject=bool(p <= alpha),
                           params=dict(statistic_kwargs, smaller_is_extreme=smaller_is_extreme),
                           warnings=tuple(warn))

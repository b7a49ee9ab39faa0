"""The Lyapunov spectrum from a time series.

lyap_spectrum     all m exponents from local linear maps and QR; intervals; time-reversal screen
kaplan_yorke      Kaplan-Yorke (Lyapunov) dimension of a spectrum
kaplan_yorke_estimate  the same from a spectrum with undetermined exponents: value, bound or none
spectrum_min_length    the shortest series lyap_spectrum accepts for given parameters

Algorithm (Eckmann, Kamphorst, Ruelle & Ciliberto 1986; Sano & Sawada 1985). Delay-embed in m
dimensions. Along the trajectory, every `evolve` samples, fit the local linear map J_i with
X[j+e] - X[i+e] ~ J_i (X[j] - X[i]) by least squares over the `n_neighbors` nearest neighbours
j of X[i] (Theiler window excluded; differences centred, a small ridge keeps degenerate
neighbourhoods solvable). The exponents are the average log-stretchings of the QR decomposition
of the product of the J_i, divided by evolve * dt.

Spurious exponents. Embedding in m dimensions produces m exponents although the dynamics may
have fewer; the extra ones are artefacts of the fit (Sauer et al. 1998). Two tests, both of
which a spurious exponent fails: (1) time reversal (Parlitz 1992): true exponents of an
invertible system change sign when the series is reversed; lambda_i fails when no exponent of the
reversed spectrum lies within tolerance of -lambda_i (the larger of the two intervals'
half-widths and `sign_tol` |lambda_i|, at least 0.05 per sample). (2) regularisation: in
directions the data do not span (the extra dimensions), the local fit is set by the ridge, not by
the data; lambda_i fails when it changes by more than `sign_tol` (relative) as the ridge grows
`RIDGE_FACTOR`-fold. Time reversal alone is not enough for dissipative flows: backwards, their
strongly contracting direction becomes strongly expanding and the reversed fit underestimates it,
so even the largest exponent of Lorenz can lack a counterpart; it passes test (2). The zero
exponent of a flow is the non-spurious exponent closest to 0 whose interval contains 0.

Negative exponents of flows are hard: the local maps see the contracting directions only down
to the neighbourhood size, so the most negative exponents come out too small in magnitude.

References
----------
J.-P. Eckmann, S. O. Kamphorst, D. Ruelle, S. Ciliberto, "Liapunov exponents from time series",
Phys. Rev. A 34 (1986) 4971. M. Sano, Y. Sawada, "Measurement of the Lyapunov spectrum from a
chaotic time series", Phys. Rev. Lett. 55 (1985) 1082. T. D. Sauer, J. A. Tempkin, J. A. Yorke,
"Spurious Lyapunov exponents in attractor reconstruction", Phys. Rev. Lett. 81 (1998) 4341.
"""
from __future__ import annotations

import math
import warnings as _warnings

import numpy as np

from . import _kernels
from ._validation import (check_int, check_min_length, check_positive, check_tau, n_channels,
                          tau_param, tau_span)
from .calibration import record_noise, widen
from .neighbors import knn_theiler
from .results import LN2, EstimateWarning, SpectrumResult
from .embed import embed_record
from .theiler import default_theiler

__all__ = ["lyap_spectrum", "spectrum_min_length", "STEPS_PER_BLOCK", "kaplan_yorke", "kaplan_yorke_estimate", "kaplan_yorke_text",
           "RIDGE_FACTOR"]

#: The regularisation test repeats the fit with the ridge multiplied by this factor.
RIDGE_FACTOR = 100.0
#: Largest median relative residual of the local linear fits for a spectrum to be meaningful.
MAX_RESIDUAL = 0.5


def kaplan_yorke(exponents) -> float:
    """Kaplan-Yorke dimension j + (l_1 + ... + l_j) / |l_{j+1}| (exponents sorted descending).

    0 when the largest exponent is negative; the number of exponents when their sum stays >= 0.
    """
    lam = np.sort(np.asarray(exponents, float))[::-1]
    lam = lam[np.isfinite(lam)]
    if lam.size == 0 or lam[0] < 0:
        return 0.0
    csum = np.cumsum(lam)
    j = int(np.flatnonzero(csum >= 0)[-1]) + 1
    if j == lam.size:
        return float(lam.size)
    return float(j + csum[j - 1] / abs(lam[j]))


def kaplan_yorke_text(value: float, kind: str) -> str:
    """How a Kaplan-Yorke estimate reads: "2.06", ">= 2 (a lower bound: ...)" or "not determined".

    `value` and `kind` are what `kaplan_yorke_estimate` returns (kind "value", "lower bound" or
    "not determined"; a value that is not finite also reads "not determined")."""
    if kind == "not determined" or not np.isfinite(value):
        return "not determined (lambda_1 is not determined by the data)"
    if kind == "lower bound":
        return (f">= {value:.0f} (a lower bound: lambda_{value + 1:.0f}, which the formula needs, is "
                "not determined by the data)")
    return f"{value:.4g}"


def kaplan_yorke_estimate(exponents, spurious) -> tuple[float, str]:
    """The Kaplan-Yorke dimension a spectrum with undetermined exponents supports: (value, kind).

    `exponents` in the order of the spectrum (largest first), `spurious` flags those the data
    do not determine. kind is "value" when every exponent the formula needs (lambda_1 ..
    lambda_{j+1}) is determined; "lower bound" when the first undetermined one, lambda_{p+1},
    comes while lambda_1 + ... + lambda_p is still >= 0 (then j >= p whatever the others are, so
    D_KY >= p, and the value is p); "not determined" (NaN) when lambda_1 itself is.
    """
    lam = np.asarray(exponents, float)
    bad = np.asarray(spurious, bool) | ~np.isfinite(lam)
    if lam.size == 0 or bad[0]:
        return float("nan"), "not determined"
    p = int(np.argmax(bad)) if bad.any() else lam.size
    head = lam[:p]
    if head[0] < 0:
        return 0.0, "value"
    csum = np.cumsum(head)
    if csum[-1] >= 0 and p < lam.size:
        return float(p), "lower bound"  # lambda_{p+1}, which the formula needs, is undetermined
    return kaplan_yorke(head), "value"


def _spectrum(points, theiler, n_neighbors, evolve, ridge, n_blocks):
    m = points.shape[0]
    usable = m - evolve
    cand = np.ascontiguousarray(points[:usable])
    refs = np.arange(0, usable, evolve, dtype=np.int64)
    idx, _ = knn_theiler(cand, refs, n_neighbors, theiler, _kernels.EUCLIDEAN)
    J, used, resid = _kernels.local_jacobians(points, refs, idx, evolve, ridge)
    ok = used >= points.shape[1] + 1
    logs = _kernels.qr_chain(np.ascontiguousarray(J[ok]))
    logs = logs[np.all(np.isfinite(logs), axis=1)]
    mean = logs.mean(axis=0)
    parts = np.array_split(logs, n_blocks)
    blocks = np.array([p.mean(axis=0) for p in parts if len(p)])
    half = 1.96 * blocks.std(axis=0, ddof=1) / math.sqrt(len(blocks))
    return mean, half, logs.shape[0], float(np.nanmedian(resid[ok]))


#: Evolution steps per block of the spectrum's interval (a record holds n_blocks of them).
STEPS_PER_BLOCK = 20


def spectrum_min_length(*, dim: int, tau, evolve: int, theiler: int, n_neighbors: int,
                        n_blocks: int = 20) -> int:
    """Shortest series `lyap_spectrum` accepts: (dim-1)*tau + evolve + 2*(theiler+1) +
    n_neighbors + STEPS_PER_BLOCK*evolve*n_blocks."""
    return ((dim - 1) * tau_span(tau) + evolve + 2 * (theiler + 1) + n_neighbors
            + STEPS_PER_BLOCK * evolve * n_blocks)


def lyap_spectrum(x, *, dim: int, tau: int = 1, dt: float = 1.0, n_neighbors: int | None = None,
                  theiler: int | None = None, evolve: int | None = None, ridge: float = 1e-6,
                  reverse: bool = True, sign_tol: float = 0.25, n_blocks: int = 20) -> SpectrumResult:
    """Lyapunov spectrum of a scalar (or multichannel) series from local linear maps.

    Parameters
    ----------
    x : array_like, shape (n,) or (n, c)
    dim : int
        Embedding dimension: the number of exponents (with c channels, dim delays of each: dim
        x c exponents).
    tau : int or sequence of int
        Delay in samples; several channels may have one delay each.
    dt : float
        Sampling interval (time units).
    n_neighbors : int or None
        Neighbours per local fit; None: max(2 k + 2, 10) for k exponents; at least k + 1.
    theiler : int or None
        Theiler window (samples); None: `default_theiler`.
    evolve : int or None
        Samples per local map; None: `tau` (the longest, with several).
    ridge : float
        Relative ridge regularisation of the local least-squares fits.
    reverse : bool
        Also compute the spectrum of the time-reversed series and flag spurious exponents.
    sign_tol : float
        Relative tolerance of the time-reversal match.
    n_blocks : int
        Contiguous blocks of the QR chain for the intervals.

    Returns
    -------
    SpectrumResult
    """
    dim = check_int(dim, "dim", minimum=1)
    tau = check_tau(tau, n_channels(x))
    dt = check_positive(dt, "dt")
    raw, points, first, _ = embed_record(x, dim=dim, tau=tau)
    n = raw.shape[0]
    k = points.shape[1]  # exponents: dim, or dim per channel times the channels
    auto = []
    if n_neighbors is None:
        n_neighbors = max(2 * k + 2, 10)
        auto.append("n_neighbors")
    n_neighbors = check_int(n_neighbors, "n_neighbors", minimum=k + 1)
    if theiler is None:
        theiler = default_theiler(first)
        auto.append("theiler")
    theiler = check_int(theiler, "theiler", minimum=0)
    if evolve is None:
        evolve = tau_span(tau)
        auto.append("evolve")
    evolve = check_int(evolve, "evolve", minimum=1)
    need = spectrum_min_length(dim=dim, tau=tau, evolve=evolve, theiler=theiler,
                               n_neighbors=n_neighbors, n_blocks=n_blocks)
    check_min_length(n, need, f"dim={dim}, tau={tau}, evolve={evolve}, theiler={theiler}, "
                     f"{n_blocks} blocks of {STEPS_PER_BLOCK} steps", "use a longer record or lower dim or evolve")
    scale = 1.0 / (evolve * dt)
    fwd, fwd_half, steps, residual = _spectrum(points, theiler, n_neighbors, evolve, ridge,
                                               n_blocks)
    lam = fwd * scale
    ci = np.column_stack([lam - fwd_half * scale, lam + fwd_half * scale])
    warn = []
    # regularisation test: directions the neighbourhoods do not span are set by the ridge
    stiff = _spectrum(points, theiler, n_neighbors, evolve, ridge * RIDGE_FACTOR, n_blocks)[0]
    sensitivity = np.abs(stiff - fwd) / np.maximum(np.abs(fwd), 0.05)
    rev = np.full(k, np.nan)
    unmatched = np.zeros(k, bool)
    if reverse:
        rpoints = embed_record(np.ascontiguousarray(np.asarray(raw)[::-1]), dim=dim, tau=tau).points
        bwd, bwd_half, _, _ = _spectrum(rpoints, theiler, n_neighbors, evolve, ridge, n_blocks)
        rev = bwd * scale
        rhalf = bwd_half * scale
        for a in range(k):
            gap = np.abs(rev + lam[a])
            b = int(np.argmin(gap))
            tol = max(fwd_half[a] * scale, rhalf[b], sign_tol * abs(lam[a]), 0.05 * scale)
            unmatched[a] = gap[b] > tol
    spurious = unmatched & (sensitivity > sign_tol) if reverse else sensitivity > sign_tol
    if spurious.any():
        warn.append(
            f"{int(spurious.sum())} of {k} exponents are not determined by the data: they change "
            f"by more than {sign_tol:.0%} when the fit's regularisation grows {RIDGE_FACTOR:g}-fold"
            + (" and have no sign-reversed counterpart in the time-reversed spectrum" if reverse else "")
            + ". They are flagged spurious: artefacts of the embedding dimension or, for the most "
            "negative exponents of dissipative flows, directions finer than the neighbourhoods")
    if not residual <= MAX_RESIDUAL:
        spurious[:] = True
        warn.insert(0, f"the local linear maps do not describe the data (median relative residual "
                    f"{residual:.2f} > {MAX_RESIDUAL}): there is no deterministic dynamics at the "
                    "scale of the neighbourhoods (noise?), so no exponent is meaningful; all are "
                    "flagged spurious")
    zero = None
    cands = [a for a in range(k) if not spurious[a] and ci[a, 0] <= 0 <= ci[a, 1]]
    if cands:
        zero = min(cands, key=lambda a: abs(lam[a]))
    ky, ky_kind = kaplan_yorke_estimate(lam, spurious)
    # lambda_1's interval holds the estimator's bias measured on the validation corpus (after
    # the zero-exponent test, which reads the statistical intervals)
    ci = np.array(ci, float)
    noise, noise_msg = record_noise(raw, theiler)
    if noise_msg:
        warn.append(noise_msg)
    ci[0] = widen(float(lam[0]), float(ci[0, 0]), float(ci[0, 1]), "spectrum", n, noise=noise)
    for w in warn:
        _warnings.warn(w, EstimateWarning, stacklevel=2)
    params = dict(dim=dim, tau=tau_param(tau), dt=dt, n_neighbors=n_neighbors, theiler=theiler,
                  evolve=evolve, ridge=ridge, reverse=reverse, sign_tol=sign_tol,
                  n_blocks=n_blocks, fit_residual=residual, noise_fraction=noise, auto=auto)
    return SpectrumResult(exponents=lam, ci95=ci, exponents_reversed=rev, spurious=spurious,
                          ridge_sensitivity=sensitivity,
                          zero=zero, kaplan_yorke=ky, kaplan_yorke_kind=ky_kind,
                          exponents_bits=lam / LN2, params=params,
                          n_evolutions=int(steps), warnings=tuple(warn))

"""Largest Lyapunov exponent by the method of Kantz (1994).

lyap_kantz           exponent from the stretching of epsilon-neighbourhoods, for several radii
kantz_min_length     the shortest series lyap_kantz accepts

Algorithm. For reference vectors i (evenly spaced, at most `n_references`), U_i(r) holds the
neighbours j, |i - j| > theiler, within distance r (the `max_neighbors` nearest at most). The
stretching curve S_r(k) = < ln( mean_{j in U_i(r)} ||X[i+k] - X[j+k]|| ) >_i grows with slope
lambda in its scaling region. Each radius gets its own curve, scaling-region fit and interval
(the machinery of `nolds_sc.divergence`); the exponent is the median over the radii that have a
scaling region (the lower middle one for an even count), and the interval spans theirs (so it
includes the dependence on the radius).

Averaging the distance inside the logarithm over a neighbourhood, rather than following one
nearest neighbour, makes the curve less sensitive to the direction of the initial separation;
Kantz's estimate of Lorenz reaches +0.3 % at N = 1e5 in TISEAN's lyap_k. Cost: the neighbour
sets are capped (`max_neighbors`) and the references subsampled (`n_references`), so the work is
O(n_references * max_steps * max_neighbors) instead of TISEAN's O(N^2) at a fixed radius.

References
----------
H. Kantz, "A robust method to estimate the maximal Lyapunov exponent of a time series",
Phys. Lett. A 185 (1994) 77-87.
"""
from __future__ import annotations

import dataclasses
import warnings as _warnings

import numpy as np

from . import _kernels
from ._validation import (as_rng, check_int, check_positive, check_tau,
                          n_channels, tau_param)
from .curve_windows import (MIN_REFERENCES, auto_steps_cap, check_fit_range, curve_min_length,
                            default_windows, fit_windows, follow_until_saturated)
from .divergence import assemble_result, bounded_min_steps, saturation_level, still_rising
from .verdicts import short_record, stalled, too_short_for_windows
from .embed import embed_record
from .calibration import record_noise, widen
from .fit import MeanBlocks
from .neighbors import knn_theiler, metric_code
from .renames import take_renamed
from .results import LN2, EstimateWarning, LyapunovResult

__all__ = ["lyap_kantz", "kantz_min_length"]


def kantz_min_length(*, dim: int, tau: int, theiler: int, max_steps: int) -> int:
    """Shortest series `lyap_kantz` accepts (the same as Rosenstein's): (dim-1)*tau + max_steps
    + 2*(theiler+1) + MIN_REFERENCES samples for embedding dimension `dim`, delay `tau`, Theiler
    window `theiler` and `max_steps` steps (all in samples)."""
    return curve_min_length(dim=dim, tau=tau, theiler=theiler, max_steps=max_steps)


def _curves(points, refs, idx, dist, steps, code, radii, n_blocks):
    edges = np.linspace(0, refs.size, n_blocks + 1).round().astype(np.int64)
    sums, counts = _kernels.kantz_blocks(points, refs, idx, dist, steps, code, radii, edges)
    return [MeanBlocks(sums[r], counts[r]) for r in range(radii.size)]


def lyap_kantz(x, *, dim: int, tau: int = 1, dt: float = 1.0, radii=None,
               theiler: int | None = None, max_steps: int | None = None,
               max_neighbors: int = 20, n_references: int = 8000, fit_range=None,
               metric: str = "euclidean", n_boot: int = 200, random_state=0,
               detector: dict | None = None, **deprecated) -> LyapunovResult:
    """Largest Lyapunov exponent of a time series (Kantz 1994).

    Parameters
    ----------
    x : array_like, shape (n,) or (n, c)
    dim : int
        Embedding dimension (per channel).
    tau : int or sequence of int
        Delay (samples); with several channels, one delay each may be given.
    dt : float
        Sampling interval (time units); the exponent is per time unit.
    radii : sequence of float or None
        Neighbourhood radii (in the units of x). None: 5 radii, geometrically spaced from the
        median distance to the nearest to the median distance to the `max_neighbors`-th neighbour.
    theiler : int or None
        Theiler window (samples); None: `default_theiler`.
    max_steps : int or None
        Steps k to follow; None doubles from max(20, 5 * theiler, 5 mean periods) until the
        curves saturate; a record too short for that start is "not determined" (as in
        `lyap_rosenstein`), not an error.
    max_neighbors : int
        At most this many (nearest) neighbours per neighbourhood.
    n_references : int
        At most this many reference points, evenly spaced in time.
    fit_range : (int, int) or None
        Inclusive step range to fit for every radius; None: scaling-region detector.
    metric : {"euclidean", "chebyshev"}
    n_boot : int
    random_state : None, int or Generator
    detector : dict or None
        Overrides of ``nolds_sc.fit.DETECTOR_DEFAULTS``.
    **deprecated
        ``n_refs``, the old name of `n_references` (DeprecationWarning; `nolds_sc.renames`).

    Returns
    -------
    LyapunovResult
        ``method="kantz"``; `exponent` is the median over radii with a scaling region (the
        lower of the two middle ones for an even count), `ci95` spans their intervals, `curve`
        and `fit` are those of the radius whose exponent it is, and `by_radius` lists every
        radius.
    """
    n_references = take_renamed("lyap_kantz", deprecated, {"n_refs": "n_references"},
                                n_references=(n_references, 8000))
    dim = check_int(dim, "dim", minimum=1)
    tau = check_tau(tau, n_channels(x))
    dt = check_positive(dt, "dt")
    code = metric_code(metric)
    max_neighbors = check_int(max_neighbors, "max_neighbors", minimum=1)
    n_references = check_int(n_references, "n_references", minimum=MIN_REFERENCES)
    rng = as_rng(random_state)
    raw, points, first, _ = embed_record(x, dim=dim, tau=tau)
    n = raw.shape[0]
    auto = []
    theiler, steps, min_steps = default_windows(first, n, theiler, max_steps, auto)
    fit_range, steps = check_fit_range(fit_range, steps, max_steps)
    what = (f"dim={dim}, tau={tau}, max_steps={steps}{' (automatic)' if 'max_steps' in auto else ''}, "
            f"theiler={theiler}")
    steps, too_short = fit_windows(n, points.shape[0], dim=dim, tau=tau, theiler=theiler,
                                   steps=steps, can_cut="max_steps" in auto and fit_range is None,
                                   what=what, fix="use a longer record or lower dim, tau, max_steps or theiler")
    sat = saturation_level(points, theiler, code, rng)
    m = points.shape[0]
    cap = auto_steps_cap(m, theiler)
    radii_given = radii is not None
    def compute(k):
        n_ref = m - k
        cand = np.ascontiguousarray(points[:n_ref])
        refs = np.unique(np.linspace(0, n_ref - 1, min(n_references, n_ref)).round().astype(np.int64))
        idx, dist = knn_theiler(cand, refs, max_neighbors, theiler, code)
        if radii_given:
            r_arr = np.array(sorted(check_positive(float(r), "radii") for r in radii))
        else:
            d1 = dist[:, 0][np.isfinite(dist[:, 0])]
            dk = dist[:, -1][np.isfinite(dist[:, -1])]
            r_lo, r_hi = np.median(d1), np.median(dk)
            r_arr = np.geomspace(r_lo, max(r_hi, r_lo * 1.01), 5)
        n_blocks = int(np.clip(refs.size // 50, 4, 64))
        blocks = _curves(points, refs, idx, dist, k, code, r_arr, n_blocks)
        return refs, r_arr, n_blocks, blocks, [b.curve() for b in blocks]

    (refs, r_arr, n_blocks, blocks, curves), steps = follow_until_saturated(
        compute, steps, cap=cap, automatic="max_steps" in auto,
        rising=lambda out: any(still_rising(y, sat, min_steps) for y, _ in out[4]))
    noise, noise_msg = record_noise(raw, theiler)
    params = dict(dim=dim, tau=tau_param(tau), theiler=theiler, dt=dt, max_steps=steps, metric=metric,
                  aggregate="mean", n_blocks=n_blocks, max_neighbors=max_neighbors,
                  n_references=int(refs.size), radii=r_arr.tolist(), noise_fraction=noise,
                  auto=auto + ([] if radii_given else ["radii"]))
    per_radius, emitted = _fit_each_radius(
        r_arr, blocks, curves, sat, dt=dt, fit_range=fit_range, n_boot=n_boot, rng=rng,
        detector=detector, params=params, n_references=int(refs.size), n_samples=n, notes=[],
        method="kantz", bounded_steps=bounded_min_steps(first))
    table = tuple(
        dict(radius=r, exponent=res.exponent, ci95=list(res.ci95),
             scaling_region=bool(res.fit.scaling_region), fit_range=res.fit.fit_range,
             n_references=int(res.curve.counts[0]))
        for r, res in per_radius)
    good = [i for i, (_, res) in enumerate(per_radius)  # indices of the radii that count
            if res.fit.scaling_region and np.isfinite(res.exponent)]
    warn = []
    tail = (noise_msg,) if noise_msg else ()  # after the estimate's own warnings
    if fit_range is not None:
        good = [i for i, (_, res) in enumerate(per_radius) if np.isfinite(res.exponent)]
    if not good:
        mid = len(per_radius) // 2
        rep = per_radius[mid][1]
        warn.append("no radius gives a scaling region: " + (rep.warnings[0] if rep.warnings else
                                                            "no exponent can be estimated"))
        _warn_all(warn, rep.warnings, emitted[mid], tail)
        return too_short_for_windows(dataclasses.replace(
            rep, by_radius=table, warnings=tuple(warn) + rep.warnings + tail), too_short)
    exps = np.array([per_radius[i][1].exponent for i in good])
    order = np.argsort(exps)
    # the median radius (the lower of the two middle ones for an even count): the exponent is
    # that radius's, so the curve and the fit reported are the ones that gave it
    pick = good[order[(len(good) - 1) // 2]]
    rep = per_radius[pick][1]
    lam = float(rep.exponent)
    lo = float(min(per_radius[i][1].ci95[0] for i in good))
    hi = float(max(per_radius[i][1].ci95[1] for i in good))
    if fit_range is None:  # the estimator's bias, measured on the validation corpus
        lo, hi = widen(lam, lo, hi, "kantz", n, noise=noise)
    if len(good) < len(per_radius):
        warn.append(f"{len(per_radius) - len(good)} of {len(per_radius)} radii have no scaling "
                    "region and were left out of the median")
    if len(good) > 1 and (exps.max() - exps.min()) > 0.2 * abs(lam):
        warn.append(f"the exponent depends on the radius ({exps.min():.4g} to {exps.max():.4g} per "
                    "time unit): the scaling is not clean; see by_radius")
    _warn_all(warn, rep.warnings, emitted[pick], tail)
    return too_short_for_windows(short_record(stalled(dataclasses.replace(
        rep, exponent=lam, exponent_per_sample=lam * dt, exponent_bits=lam / LN2, ci95=(lo, hi),
        by_radius=table, params=params, warnings=tuple(warn) + rep.warnings + tail))), too_short)


def _fit_each_radius(radii, blocks, curves, sat, **kw):
    """assemble_result for every radius: [(radius, result)] and, per radius, the warnings it
    raised as (message, category). They are held back: only those of the result returned are
    emitted, once (not once per radius)."""
    per_radius, emitted = [], []
    for r, block, (y, cnt) in zip(radii, blocks, curves):
        with _warnings.catch_warnings(record=True) as caught:
            _warnings.simplefilter("always")
            res = assemble_result(y, cnt, sat, blocks=block, **kw)
        per_radius.append((float(r), res))
        emitted.append([(str(w.message), w.category) for w in caught])
    return per_radius, emitted


def _warn_all(own, radius, caught, tail):
    """Emit exactly the warnings the result records, once each and in its order: the
    estimator's own, those of the radius reported (in the category its curve raised them) and
    the record's noise note."""
    category = dict(caught)
    for msg in own:
        _warnings.warn(msg, EstimateWarning, stacklevel=3)
    for msg in radius:
        _warnings.warn(msg, category.get(msg, EstimateWarning), stacklevel=3)
    for msg in tail:
        _warnings.warn(msg, EstimateWarning, stacklevel=3)

"""The decision of `nolds_sc.corrdim.correlation_dimension`: the Takens-Theiler estimator, the
scaling-region fit of each dimension, the plateau of the slopes, the estimate and its interval
(the algorithm and its references are in the nolds_sc.corrdim module notes).

takens_theiler(radii, csum)   the Takens-Theiler estimate at every grid radius (public, also
                              importable from nolds_sc.corrdim)
_fit_dimension                scaling region, GP slope and Takens-Theiler value of one dimension
_bootstrap                    both over block resamples of the reference points
_decide                       plateau, estimate and interval of one estimator
"""
from __future__ import annotations

import math

import numpy as np

from .fit import find_scaling_region, linear_fit, window_sensitivity
from .results_corrdim import CorrelationFit

__all__ = ["takens_theiler"]


def takens_theiler(radii, csum):
    """Takens–Theiler estimate D(r_k) = C(r_k) / int_0^{r_k} C(s)/s ds at every grid radius.

    Between grid points C is taken as a power law through its two values (Theiler 1988); below
    the first nonzero value, as a power law with the slope of the first interval above it.
    `radii` are the grid radii r_k (positive, ascending), `csum` the correlation sums C(r_k) on
    them; `csum` may be 2-D (one curve per row, as in the bootstrap). NaN where C is 0.
    """
    lr = np.log(np.asarray(radii, float))
    c = np.asarray(csum, float)
    h = np.diff(lr)
    c0, c1 = c[..., :-1], c[..., 1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        rising = (c1 > c0) & (c0 > 0)
        s = np.where(rising, np.log(np.where(rising, c1 / np.where(c0 > 0, c0, 1.0), 1.0)) / h, np.nan)
        seg = np.where(c0 > 0, np.where(rising, (c1 - c0) / s, c0 * h), 0.0)
        nz = c > 0
        first = nz & (np.cumsum(nz, axis=-1) == 1)
        s_next = np.concatenate([s, np.full(c.shape[:-1] + (1,), np.nan)], axis=-1)
        head = np.where(first & (s_next > 0), c / s_next, 0.0)
        integ = (np.cumsum(head, axis=-1)
                 + np.concatenate([np.zeros(c.shape[:-1] + (1,)), np.cumsum(seg, axis=-1)], axis=-1))
        return np.where(nz & (integ > 0), c / integ, np.nan)


def _plateau(dims, values, tol, min_plateau):
    """(start, members) of the plateau of `values` over the highest finite dims, or None, reason."""
    ok = np.flatnonzero(np.isfinite(values))
    if ok.size < min_plateau:
        return None, (f"only {ok.size} of {len(dims)} dimensions have a scaling region "
                      f"(at least {min_plateau} needed to see saturation)")
    best = None
    for s in range(ok.size - min_plateau + 1):  # smallest start -> longest plateau
        v = values[ok[s:]]
        mean = v.mean()
        if mean > 0 and (v.max() - v.min()) <= tol * mean:
            best = ok[s:]
            break
    if best is None:
        v = values[ok[-min_plateau:]]
        return None, (f"the slope does not saturate with the dimension: over dims "
                      f"{', '.join(str(int(d)) for d in dims[ok[-min_plateau:]])} it is "
                      f"{', '.join(f'{t:.3g}' for t in v)} (more than {100 * tol:.0f} % apart); "
                      "noise, or a record too short for the dimension")
    return best, None


def _boot_weights(n_boot, n_blocks, rng):
    picks = rng.integers(0, n_blocks, size=(n_boot, n_blocks))
    w = np.zeros((n_boot, n_blocks))
    np.add.at(w, (np.repeat(np.arange(n_boot), n_blocks), picks.ravel()), 1.0)
    return w


def _interval(est, boot, win_lo, win_hi, values):
    """95 % interval around `est` from the bootstrap, the window and the dimension spreads."""
    boot = boot[np.isfinite(boot)]
    b_lo, b_hi = np.percentile(boot, [2.5, 97.5]) if boot.size >= 10 else (est, est)
    d_hw = 0.5 * (values.max() - values.min())
    lo = est - math.sqrt(max(est - b_lo, 0.0) ** 2 + win_lo ** 2 + d_hw ** 2)
    hi = est + math.sqrt(max(b_hi - est, 0.0) ** 2 + win_hi ** 2 + d_hw ** 2)
    return float(lo), float(hi)


def _decide(kind, values, window_devs, boot_values, dims, plateau_tol, min_plateau, n):
    """Plateau, estimate, interval of one estimator's per-dimension values."""
    nan2 = (float("nan"), float("nan"))
    members, reason = _plateau(dims, values, plateau_tol, min_plateau)
    if members is None:
        return float("nan"), nan2, None, np.array([], np.int64), reason
    est = float(values[members].mean())
    limit = 2.0 * math.log10(n)
    if est > limit:
        return (float("nan"), nan2, int(dims[members[0]]), dims[members],
                f"the {kind} estimate {est:.3g} exceeds 2 log10(N) = {limit:.3g} (Eckmann & "
                "Ruelle 1992): more than a record of this length can show")
    win_lo = float(np.mean([window_devs[k][0] for k in members]))
    win_hi = float(np.mean([window_devs[k][1] for k in members]))
    boot = boot_values[:, members].mean(axis=1)
    ci = _interval(est, boot, win_lo, win_hi, values[members])
    return est, ci, int(dims[members[0]]), dims[members], None


def _fit_dimension(m, y, lr, radii, csum, counts, cfg, min_span):
    """Scaling region, GP slope and Takens-Theiler value of one curve ln C (y) against ln r (lr).

    Returns (CorrelationFit, GP window deviations (below, above), Takens window deviations).
    """
    nan = float("nan")
    h = float(np.mean(np.diff(lr)))
    min_points = max(4, int(math.ceil(math.log(min_span) / h)) + 1)
    region = find_scaling_region(y, min_points=cfg.get("min_points", min_points),
                                 min_rise=cfg["min_rise"], max_drift=cfg["max_drift"],
                                 max_residual=cfg["max_residual"])
    if region is None:
        return (CorrelationFit(dim=m, fit_range=None, radius_range=None, slope=nan, intercept=nan,
                               r2=nan, drift=nan, residual=nan), (nan, nan), (nan, nan))
    tt = takens_theiler(radii, csum)
    a, b = region
    xs, seg = lr[a:b + 1], y[a:b + 1]
    slope, intercept, r2 = linear_fit(xs, seg)
    parts = 4 if seg.size >= 12 else 2
    e = np.round(np.arange(parts + 1) * (seg.size - 1) / parts).astype(int)
    sub = [linear_fit(xs[e0:e1 + 1], seg[e0:e1 + 1])[0] for e0, e1 in zip(e[:-1], e[1:])]
    resid = seg - (intercept + slope * xs)
    rise = slope * (lr[b] - lr[a])
    ws = window_sensitivity(y, a, b) / h  # per grid step -> per unit of ln r
    s = max(1, int(round(0.1 * (b - a))))
    tw = tt[[k for k in (b - s, b, min(b + s, tt.size - 1)) if k >= a]]
    tw = tw[np.isfinite(tw)]
    fit = CorrelationFit(dim=m, fit_range=(a, b), radius_range=(float(radii[a]), float(radii[b])),
                         slope=slope, intercept=intercept, r2=r2,
                         drift=float((max(sub) - min(sub)) / abs(slope)),
                         residual=float(np.sqrt(np.mean(resid ** 2)) / abs(rise)),
                         window_slopes=ws, takens=float(tt[b]), pairs=int(counts[a]))
    w_gp = (slope - ws.min(), ws.max() - slope) if ws.size else (0.0, 0.0)
    w_tt = (max(tt[b] - tw.min(), 0.0), max(tw.max() - tt[b], 0.0)) if tw.size else (0.0, 0.0)
    return fit, w_gp, w_tt


def _bootstrap(hists, totals, lr, radii, ranges, n_boot, n_blocks, rng):
    """GP slopes and Takens-Theiler values over each fit range for block resamples of the
    reference points (the same resample for every dimension): two (n_boot, n_dims) arrays."""
    n_d = len(ranges)
    boot_gp = np.full((n_boot, n_d), np.nan)
    boot_tt = np.full((n_boot, n_d), np.nan)
    if not n_boot or n_blocks < 2:
        return boot_gp, boot_tt
    w = _boot_weights(n_boot, n_blocks, rng)
    for q, rng_q in enumerate(ranges):
        if rng_q is None:
            continue
        a, b = rng_q
        cb = np.cumsum(w @ hists[q], axis=1) / (w @ totals[q])[:, None]
        with np.errstate(divide="ignore"):
            yb = np.log(cb[:, a:b + 1])
        dk = lr[q, a:b + 1] - lr[q, a:b + 1].mean()
        good = np.all(np.isfinite(yb), axis=1)
        boot_gp[good, q] = (yb[good] - yb[good].mean(axis=1, keepdims=True)) @ dk / (dk @ dk)
        boot_tt[:, q] = takens_theiler(radii[q, :b + 1], cb[:, :b + 1])[:, b]
    return boot_gp, boot_tt

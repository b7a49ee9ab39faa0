"""Largest Lyapunov exponent by the algorithm of Wolf, Swift, Swinney & Vastano (1985).

lyap_wolf        fixed-evolution-time algorithm with replacement; running estimate; bits and nats
wolf_min_length  the shortest series lyap_wolf accepts for given parameters

Algorithm (Wolf et al. 1985, the "FET" program). Start at the first delay vector and its nearest
neighbour at least `scale_min` away. Evolve both for `evolve` samples; add ln(L1 / L0), the
log-ratio of their final and initial separations. Then replace the neighbour: among the
`n_neighbors` nearest points of the new reference that lie between `scale_min` and `scale_max`,
take the one whose separation vector makes the smallest angle with the evolved separation,
provided that angle is at most `max_angle` (keeping the direction of largest growth). If none
qualifies, keep the evolved neighbour while it is still within the scales, or else take the
best angle anyway (counted as a failed replacement). The exponent is the total log-stretching
divided by the time evolved.

This is the method of the paper the project started from. It has no scaling region to inspect;
its diagnostics are the running estimate (it must settle) and the replacement statistics (many
failed replacements mean the scales or the angle are too tight for the data). Rosenstein's and
Kantz's methods are more robust and should agree with it.

References
----------
A. Wolf, J. B. Swift, H. L. Swinney, J. A. Vastano, "Determining Lyapunov exponents from a time
series", Physica D 16 (1985) 285-317.
"""
from __future__ import annotations

import math
import warnings as _warnings

import numpy as np

from . import _kernels
from ._validation import (check_int, check_min_length, check_positive, check_tau, n_channels,
                          tau_param, tau_span)
from .calibration import record_noise, widen
from .verdicts import short_record
from .neighbors import build_tree, metric_code
from .renames import take_renamed
from .results import LN2, EstimateWarning, WolfResult
from .curve_windows import MIN_REFERENCES
from .embed import embed_record
from .theiler import default_theiler, mean_period

__all__ = ["lyap_wolf", "wolf_min_length", "MIN_MEMORY", "MIN_EVOLUTIONS"]

#: Evolution steps (replacements) a record must hold at least.
MIN_EVOLUTIONS = 20


def wolf_min_length(*, dim: int, tau, evolve: int, theiler: int) -> int:
    """Shortest series `lyap_wolf` accepts:
    (dim-1)*tau + MIN_EVOLUTIONS*evolve + 2*(theiler+1) + divergence.MIN_REFERENCES."""
    return (dim - 1) * tau_span(tau) + MIN_EVOLUTIONS * evolve + 2 * (theiler + 1) + MIN_REFERENCES

#: Smallest log-log slope of final against initial separation accepted as exponential divergence.
MIN_MEMORY = 0.5


def lyap_wolf(x, *, dim: int, tau: int = 1, dt: float = 1.0, evolve: int | None = None,
              scale_min: float | None = None, scale_max: float | None = None,
              max_angle: float = 0.3, theiler: int | None = None, n_neighbors: int = 30,
              metric: str = "euclidean", **deprecated) -> WolfResult:
    """Largest Lyapunov exponent by Wolf et al.'s fixed-evolution-time algorithm.

    Parameters
    ----------
    x : array_like, shape (n,) or (n, c)
    dim : int
        Embedding dimension (per channel).
    tau : int or sequence of int
        Delay (samples); with several channels, one delay each may be given.
    dt : float
        Sampling interval (time units).
    evolve : int or None
        Samples between replacements; None: one mean period (`nolds_sc.theiler.mean_period`; a
        few samples for maps). Shorter evolution times overestimate on flows: every replacement
        restarts the fast initial separation of a freshly chosen closest pair (Lorenz: +70 % at
        5 samples, +30 % at 17, +8 to +11 % at one mean period of 160; docs/performance.md).
    scale_min, scale_max : float or None
        Smallest and largest separations accepted for a replacement, in the units of x. None:
        scale_max = 10 % of the diameter of the embedded data (Wolf et al.'s advice), scale_min
        = scale_max / 100.
    max_angle : float
        Largest angle (radians) between the new and the evolved separation (Wolf et al.: 0.2-0.3).
    theiler : int or None
        Theiler window (samples) for candidate neighbours; None: `default_theiler`.
    n_neighbors : int
        Nearest points examined for each replacement (the candidates).
    metric : {"euclidean", "chebyshev"}
    **deprecated
        ``n_candidates``, the old name of `n_neighbors` (DeprecationWarning;
        `nolds_sc.renames`).

    Returns
    -------
    WolfResult
    """
    n_neighbors = take_renamed("lyap_wolf", deprecated, {"n_candidates": "n_neighbors"},
                               n_neighbors=(n_neighbors, 30))
    dim = check_int(dim, "dim", minimum=1)
    tau = check_tau(tau, n_channels(x))
    dt = check_positive(dt, "dt")
    code = metric_code(metric)
    raw, points, first, _ = embed_record(x, dim=dim, tau=tau)
    n = raw.shape[0]
    auto = []
    if evolve is None:
        mp = mean_period(first)
        evolve = int(math.ceil(mp)) if math.isfinite(mp) else tau_span(tau)
        auto.append("evolve")
    evolve = check_int(evolve, "evolve", minimum=1)
    if theiler is None:
        theiler = default_theiler(first)
        auto.append("theiler")
    theiler = check_int(theiler, "theiler", minimum=0)
    span = points.max(axis=0) - points.min(axis=0)
    diam = float(np.sqrt((span**2).sum()) if code == _kernels.EUCLIDEAN else span.max())
    if scale_max is None:
        scale_max = 0.1 * diam
        auto.append("scale_max")
    if scale_min is None:
        scale_min = scale_max / 100.0
        auto.append("scale_min")
    scale_max = check_positive(scale_max, "scale_max")
    scale_min = float(scale_min)
    if not 0 <= scale_min < scale_max:
        raise ValueError(f"need 0 <= scale_min < scale_max, got {scale_min} and {scale_max}")
    max_angle = check_positive(max_angle, "max_angle")
    n_neighbors = check_int(n_neighbors, "n_neighbors", minimum=1)
    need = wolf_min_length(dim=dim, tau=tau, evolve=evolve, theiler=theiler)
    check_min_length(n, need, f"dim={dim}, tau={tau}, evolve={evolve}, theiler={theiler} "
                     f"({MIN_EVOLUTIONS} evolution steps)", "use a longer record or lower evolve, dim or tau")
    m = points.shape[0]
    n_usable = m - evolve
    tree = build_tree(np.ascontiguousarray(points[:n_usable]))
    log_ratio, flag, refs, d0 = _kernels.wolf_fet(points, n_usable, *tree, theiler, code, evolve,
                                                  scale_min, scale_max, max_angle, n_neighbors)
    ok = np.isfinite(log_ratio)
    steps = int(ok.sum())
    warn = []
    # memory: for a true exponent the final separation grows with the initial one (slope about
    # 1 in log-log); noise forgets the initial separation within the evolution time (slope 0)
    l0 = np.log(d0[ok & (d0 > 0)])
    l1 = l0 + log_ratio[ok & (d0 > 0)]
    memory = float(np.polyfit(l0, l1, 1)[0]) if l0.size > 2 and np.ptp(l0) > 0 else float("nan")
    if steps < 10:
        raise ValueError(f"only {steps} evolution steps could be made; lower evolve or theiler, "
                         "or use a longer record")
    contrib = np.where(ok, log_ratio, 0.0)
    t_step = evolve * dt
    running = np.cumsum(contrib) / (np.cumsum(ok) * t_step)
    lam = float(running[-1])
    times = (refs + evolve) * dt
    # interval: spread of 20 contiguous blocks of the run, plus the drift over its second half
    n_blocks = int(min(20, max(2, steps // 10)))
    parts = np.array_split(contrib[ok], n_blocks)
    block_rates = np.array([p.mean() / t_step for p in parts])
    half = 1.96 * block_rates.std(ddof=1) / math.sqrt(n_blocks)
    drift = float(np.max(np.abs(running[len(running) // 2 :] - lam)))
    lo, hi = lam - math.hypot(half, drift), lam + math.hypot(half, drift)
    noise, noise_msg = record_noise(raw, theiler)
    if noise_msg:
        warn.append(noise_msg)
    lo, hi = widen(lam, lo, hi, "wolf", n, noise=noise)  # the estimator's bias (the corpus)
    n_rep, n_kept = int((flag == 0).sum()), int((flag == 1).sum())
    n_fail = int((flag >= 2).sum())
    if n_fail > 0.2 * flag.size:
        warn.append(f"{n_fail} of {flag.size} replacements ({n_fail / flag.size:.0%}) found no "
                    f"neighbour within max_angle={max_angle:g} rad and scales [{scale_min:.3g}, "
                    f"{scale_max:.3g}]: raise max_angle or scale_max, or use a longer record")
    if drift > 0.1 * abs(lam):
        warn.append(f"the running estimate still moves by {drift:.3g} per time unit over the "
                    "second half of the run: not converged")
    if not memory >= MIN_MEMORY:
        warn.insert(0, f"no exponential divergence: the separation after {evolve} samples does not "
                    f"depend on the initial one (log-log slope {memory:.2f} < {MIN_MEMORY}), as for "
                    "noise; the stretching rate measured is not a Lyapunov exponent (NaN)")
        lam = lo = hi = float("nan")
    for w in warn:
        _warnings.warn(w, EstimateWarning, stacklevel=2)
    params = dict(dim=dim, tau=tau_param(tau), dt=dt, evolve=evolve, theiler=theiler, scale_min=scale_min,
                  scale_max=scale_max, max_angle=max_angle, n_neighbors=n_neighbors,
                  metric=metric, noise_fraction=noise, auto=auto)
    curve, fit = _curve_and_fit(contrib[ok], evolve, dt, lam)
    return short_record(WolfResult(
        exponent=lam, exponent_per_sample=lam * dt, exponent_bits=lam / LN2, ci95=(lo, hi),
        method="wolf", times=times, running=running, n_replacements=n_rep, n_kept=n_kept,
        n_failed=n_fail, memory=memory, curve=curve, fit=fit, params=params,
        n_evolutions=int(steps), n_samples=int(n), warnings=tuple(warn)))


def _curve_and_fit(stretches, evolve, dt, lam):
    """Wolf's run as a divergence curve (the cumulative log-stretching against the time evolved)
    and its fit: the line through the origin with the exponent's slope (NaN with the
    exponent); r2, relative residual and drift measure how steady the stretching was."""
    from .results import DivergenceCurve, FitInfo

    k = evolve * np.arange(stretches.size + 1, dtype=np.int64)
    y = np.concatenate([[0.0], np.cumsum(stretches)])
    curve = DivergenceCurve(steps=k, time=k * dt, log_divergence=y,
                            counts=np.ones(k.size, np.int64), saturation_level=float("nan"),
                            aggregate="sum")
    slope = float(y[-1] / k[-1])  # per sample: the exponent of the whole run, before the checks
    line = slope * k
    ss_res = float(np.sum((y - line) ** 2))
    ss_tot = float(np.sum((y - y.mean()) ** 2))
    rise = float(abs(line[-1]))
    # the local slope's relative change across the run, from a quadratic fit (as fit.window_stats)
    c2, c1, _ = np.polyfit(k.astype(float), y, 2)
    drift = float(abs(2 * c2 * k[-1]) / max(abs(c1 + c2 * k[-1]), 1e-300))
    fit = FitInfo(fit_range=(0, int(k[-1])), slope=slope if np.isfinite(lam) else float("nan"),
                  intercept=0.0, r2=1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan"),
                  chosen="run", scaling_region=bool(np.isfinite(lam)), drift=drift, rise=rise,
                  residual=math.sqrt(ss_res / k.size) / rise if rise > 0 else float("nan"))
    return curve, fit

"""The bias of corrected R/S on fractional Gaussian noise, and the term it adds to the interval
of `nolds_sc.fluctuation.hurst_rs`.

rs_bias(h, n_samples)             the mean bias E[H_est] - H of the H whose mean estimate is `h`
                                  (hurst_rs subtracts it by default: fgn_bias="subtract")
widen_for_bias(h, lo, hi, n)      the interval widened by that bias, and the bias
                                  (hurst_rs(..., fgn_bias="widen"))
BIAS, BIAS_H, BIAS_N              the measured table

The Anis-Lloyd-Peters correction removes the small-window bias of R/S for white noise only. For
a long-memory series the local slope of the corrected curve still converges slowly with the
window size (module notes of `nolds_sc.fluctuation`), so over the default fit range [64, N/10]
the estimate is pulled towards 0.5: up for anti-persistent series, down for persistent ones, by
more than its jackknife interval at the lengths people have (H = 0.8, N = 2^14: 0.755 on average,
and the interval held 0.8 on 67 % of 30 records). Weron (2002) gives R/S-AL empirical confidence
intervals from Monte Carlo runs on Gaussian noise for the same reason. Here the bias itself is
measured on exact fGn (`nolds_sc.datasets.fgn`, Davies-Harte) for H = 0.1 ... 0.9 and N = 2560
(the shortest record the default scales accept) ... 2^20, 24 seeds per cell (seeds 50000-50023,
disjoint from those of the tests and of the coverage benchmark; `python
benchmarks/bench_toolbox.py rsbias` prints the table again). It is interpolated linearly in H
and in log2 N (clamped at the ends of the grid: beyond 2^20 the 2^20 value, which overstates a
bias that shrinks with N), evaluated at the H whose mean estimate is the one observed, and the
estimate and its interval are moved by -b (the default), or, with `fgn_bias="widen"`, the
estimate is left as fitted and the interval widened on the side the truth lies:
[min(lo, lo - b), max(hi, hi - b)]. On 30 other seeds per cell (1000-1029, `bench_toolbox.py
rscoverage`) subtracting brings the mean estimate within 0.02 of H from 2^14 samples on (the
fit alone: up to 0.08 off) with the interval holding H on 87-97 %.

Only the default analysis is covered (corrected, default scales and fit range): with other
scales, another fit range or without the correction, the bias is another one and
`hurst_rs` adds no term (so with nolds' scales it gives nolds' value). The term is the bias of fGn; a series whose correlations are not those
of fGn (short-range structure, trends, a crossover) has its own.

References
----------
R. Weron, Estimating long-range dependence: finite sample properties and confidence intervals,
Physica A 312 (2002) 285-299.
"""
from __future__ import annotations

import math

__all__ = ["rs_bias", "widen_for_bias", "BIAS", "BIAS_H", "BIAS_N"]

#: Hurst exponents and record lengths of the table
BIAS_H = (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
BIAS_N = (2560, 2**12, 2**13, 2**14, 2**15, 2**16, 2**17, 2**18, 2**19, 2**20)
#: mean(H_est) - H of corrected R/S with the default scales on exact fGn, 24 seeds per cell;
#: rows: BIAS_H, columns: BIAS_N (benchmarks/bench_toolbox.py rsbias, 2026-12-21)
BIAS: dict[float, tuple[float, ...]] = {
    0.1: (+0.0787, +0.0763, +0.0743, +0.0698, +0.0655, +0.0655, +0.0603, +0.0571, +0.0548, +0.0534),
    0.2: (+0.0607, +0.0551, +0.0530, +0.0501, +0.0452, +0.0464, +0.0403, +0.0373, +0.0349, +0.0334),
    0.3: (+0.0403, +0.0360, +0.0321, +0.0313, +0.0263, +0.0283, +0.0227, +0.0204, +0.0181, +0.0170),
    0.4: (+0.0219, +0.0196, +0.0139, +0.0156, +0.0109, +0.0136, +0.0091, +0.0078, +0.0057, +0.0052),
    0.5: (+0.0057, +0.0056, -0.0015, +0.0026, -0.0014, +0.0021, -0.0010, -0.0013, -0.0032, -0.0030),
    0.6: (-0.0095, -0.0074, -0.0154, -0.0087, -0.0117, -0.0075, -0.0090, -0.0081, -0.0100, -0.0090),
    0.7: (-0.0269, -0.0217, -0.0304, -0.0210, -0.0223, -0.0176, -0.0174, -0.0149, -0.0166, -0.0148),
    0.8: (-0.0510, -0.0418, -0.0507, -0.0382, -0.0374, -0.0322, -0.0299, -0.0256, -0.0268, -0.0239),
    0.9: (-0.0864, -0.0727, -0.0819, -0.0665, -0.0635, -0.0577, -0.0533, -0.0469, -0.0472, -0.0433),
}


def _interp(x, xs, ys):
    """Linear interpolation of ys(xs) at x, clamped to the end values."""
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    for i in range(1, len(xs)):
        if x <= xs[i]:
            w = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + w * (ys[i] - ys[i - 1])
    return ys[-1]  # not reached


def _bias_at_n(n_samples: int) -> list[float]:
    """The bias of every BIAS_H at this record length (interpolated in log2 N)."""
    lx = [math.log2(n) for n in BIAS_N]
    return [_interp(math.log2(n_samples), lx, BIAS[h]) for h in BIAS_H]


def rs_bias(h: float, n_samples: int) -> float:
    """The mean bias E[H_est] - H at `n_samples` of the H whose mean estimate is `h` (the
    inverse of H -> H + bias(H), which rises with H over the table; clamped at its ends)."""
    if not math.isfinite(h):
        return float("nan")
    b = _bias_at_n(n_samples)
    means = [hh + bb for hh, bb in zip(BIAS_H, b)]
    return _interp(h, means, b)


def widen_for_bias(h: float, lo: float, hi: float, n_samples: int) -> tuple[float, float, float]:
    """(lo, hi, b): the interval [lo, hi] of an estimate `h` from `n_samples` samples widened
    by the bias b = rs_bias(h, n_samples) on the side of the truth (H = h - b)."""
    b = rs_bias(h, n_samples)
    if not math.isfinite(b):
        return lo, hi, b
    return min(lo, lo - b), max(hi, hi - b), b

"""The systematic uncertainty of each exponent estimator, measured on the validation corpus.

SYSTEMATIC   (floor, per_sample, noise_coef) of each estimator: its relative systematic error
             against record length and measurement noise
systematic   the relative 1-sigma systematic error of an estimator on a record of n samples
             whose noise estimate is eps
widen        add the systematic term to an interval, in quadrature on each side
widen_by     the same for a given relative term
record_noise the noise estimate of a record (1-D or multichannel) and its warning, if any

Why. An estimator's own interval holds what it can see of its uncertainty: the spread over
reference points (block bootstrap), the choice of the fit window, the record-length trend of the
two halves. It cannot see its bias: the curvature of a divergence curve that is not quite
straight, neighbourhoods that are not small, the finite sampling of the attractor. On the
validation corpus (60 published chaotic flows and maps, docs/validation.md) the estimators' own
95 % intervals held the reference exponent on 63 % (Rosenstein), 69 % (Kantz), 46 % (Wolf) and
35 % (spectrum lambda_1) of the noise-free records of 4x10^4 samples that have a number.

How. The systematic term is a relative 1-sigma error that may shrink with the record length n
(in samples): sigma(n)^2 = floor^2 + per_sample / n. `widen` adds 1.96 x sigma(n) x |estimate|
in quadrature to each side of the interval, so that the 95 % interval is meant for the exponent
of the system, not only for the estimator's expectation. The two numbers of each estimator are
measured on the noise-free records of 10^4, 4x10^4 and 10^5 samples (for Kantz the 10^5 ones
since 2026-12-21) of all the corpus systems the project holds (the corpus itself is the even half of the dysts
collection; the odd half is kept for an independent check), so the coverage on the page is
in-sample for these conditions. At each length the needed term is the smallest with which the
widened intervals hold the reference exponent on COVERAGE_TARGET (90 %, the coverage the
project promises) of the records with a number; per_sample comes from the shortest and the
longest length, and the floor is the smallest that keeps sigma(n) at or above the needed term
at every length (`python benchmarks/bench_corpus.py calibrate`). The bulk of the errors shrinks
with n, their tail does not: a few systems keep a bias of 20-50 % however long the record, so
the floor is set by them, and for Rosenstein and Wolf (per_sample 0 since the 2026-12-17
re-measure) the needed term at 10^5 samples is as large as at 10^4. A first version took the
floor from the spread at 4x10^4 samples and gave 84 % coverage on the 10^5-sample records it
had not seen.
Measurement noise biases the estimates (Rosenstein, Kantz and Wolf low, by 3-9 % at 1 % noise
and 11-22 % at 5 %; the spectrum's lambda_1 high, by 12 % and 35 %), and the noise-free terms
held the truth on only 38 % (Rosenstein) and 17 % (Kantz) of the records with 5 % noise. So
the term has a third part, from the record's own noise estimate eps (`noise_fraction`, a
fraction of the standard deviation): sigma^2 = floor^2 + per_sample / n + (noise_coef x
eps^NOISE_POWER)^2, noise_coef measured so that the records with 1 % and with 5 % noise each
reach COVERAGE_TARGET. On a noise-free record eps is 0.0001-0.015 and the part is small.
Only automatically fitted estimates are widened (a user's fit range is the user's), and for
the spectrum only lambda_1 (the one calibrated).
"""
from __future__ import annotations

import math

__all__ = ["SYSTEMATIC", "NOISE_POWER", "NOISE_WARN", "COVERAGE_TARGET", "systematic", "widen",
           "widen_by", "record_noise"]

#: The share of the calibration records whose widened 95 % interval must hold the reference.
COVERAGE_TARGET = 0.90

#: (floor, per_sample, noise_coef) of each estimator: sigma(n, eps)^2 = floor^2 + per_sample / n
#: + (noise_coef eps^NOISE_POWER)^2, n in samples, eps the record's `noise_fraction`.
#: Measured on the corpus runs of 2026-12-16/17 (benchmarks/corpus/results.csv) with
#: ``python benchmarks/bench_corpus.py calibrate``; measured again after the embedding's
#: halved-delay rule (`nolds_sc.selection`, 2026-12-17) changed 37 of the records' embeddings,
#: and Kantz's and Rosenstein's once more after the full re-runs with the current code of the
#: 4x10^4 noise-free records (2026-12-17), of the 10^4-sample records and of the 4x10^4-sample
#: records with 1 % and 5 % noise (2026-12-18): every row of results.csv but the 10^5 ones;
#: measured again after Rosenstein's automatic statistic became the mean on noise-free records
#: (2026-12-20, those records and the 10^5 Rosenstein rows re-run): no term moved. Kantz's
#: measured again on 2026-12-21 with its first 10^5-sample rows (the consensus run of that
#: length): (0.0949, 77.3, 3.313) -> (0.1007, 97.1, 3.193); with the old term those 10^5
#: records, out of sample, had held the reference on 94 % of 49 numbers. Rosenstein's measured
#: again on 2026-12-24 after a "bounded" curve's interval came to reach the rate the flat curve
#: cannot exclude (`divergence.bounded_resolution`; the 53 records with a bounded row re-run):
#: IsothermalChemical's bounded 10^4-sample number now holds its reference, so the term the
#: others need shrinks, (0.0775, 2.8, 2.506) -> (0.0777, 0.0, 2.510): sigma at 10^4 samples
#: 0.0793 -> 0.0777, at 10^5 unchanged.
SYSTEMATIC = {
    "rosenstein": (0.0777, 0.0, 2.510),
    "kantz": (0.1007, 97.1, 3.193),
    "wolf": (0.2319, 0.0, 1.073),
    "spectrum": (0.2595, 178.5, 4.754),
}

#: The power of the noise estimate in the noise part of the term. The needed term grows more
#: slowly than eps (Rosenstein's needed term at 1 % and 5 % noise: 0.12 and 0.30, Kantz's 0.08
#: and 0.30); of the powers 0.5-1.0 tried on the corpus, 0.7 gave the narrowest intervals over
#: the four conditions (noise-free 10^4 and 4x10^4, 1 % and 5 % noise) for Rosenstein, Kantz
#: and Wolf together.
NOISE_POWER = 0.7

#: A noise estimate at or above this (1 % of the standard deviation) is reported in a warning.
NOISE_WARN = 0.01


def systematic(method: str, n_samples: int, terms: dict | None = None, noise: float = 0.0) -> float:
    """The relative 1-sigma systematic error of `method` on a record of `n_samples` samples
    whose noise estimate (`noise_fraction`) is `noise` (`terms`: another table like SYSTEMATIC,
    e.g. one measured on part of the corpus). A NaN noise estimate counts as none."""
    floor, per_sample, noise_coef = (SYSTEMATIC if terms is None else terms)[method]
    eps = float(noise) if math.isfinite(noise) and noise > 0 else 0.0
    part = noise_coef * eps**NOISE_POWER
    return math.sqrt(floor * floor + per_sample / max(int(n_samples), 1) + part * part)


def widen(estimate: float, lo: float, hi: float, method: str, n_samples: int,
          noise: float = 0.0) -> tuple[float, float]:
    """(lo, hi) with 1.96 x systematic(method, n_samples, noise=noise) x |estimate| added in
    quadrature on each side. Non-finite estimates or bounds are returned unchanged.
    """
    return widen_by(estimate, lo, hi, systematic(method, n_samples, noise=noise))


def widen_by(estimate: float, lo: float, hi: float, rel: float) -> tuple[float, float]:
    """(lo, hi) with 1.96 x rel x |estimate| added in quadrature on each side (the formula of
    `widen` for a given relative term). Non-finite estimates or bounds are returned unchanged."""
    if not (math.isfinite(estimate) and math.isfinite(lo) and math.isfinite(hi)) or rel <= 0:
        return lo, hi
    add = 1.96 * rel * abs(estimate)
    return (estimate - math.hypot(max(estimate - lo, 0.0), add),
            estimate + math.hypot(max(hi - estimate, 0.0), add))


def record_noise(raw, theiler: int) -> tuple[float, str | None]:
    """(eps, warning or None): the `noise_fraction` of a record (the largest over the channels of
    a multichannel one) with the Theiler window of the estimate, and the warning that reports it
    when it reaches NOISE_WARN. `raw` is the record as given (1-D, or (n, c) with one column per
    channel), `theiler` the estimate's Theiler window in samples, passed to `noise_fraction`."""
    import numpy as np

    from .noise_reduction import noise_fraction

    arr = np.asarray(raw, dtype=float)
    cols = [arr] if arr.ndim == 1 else [np.ascontiguousarray(arr[:, c]) for c in range(arr.shape[1])]
    vals = [noise_fraction(c, theiler=theiler) for c in cols]
    vals = [v for v in vals if math.isfinite(v)]
    eps = max(vals) if vals else float("nan")
    if not (math.isfinite(eps) and eps >= NOISE_WARN):
        return eps, None
    return eps, (
        f"the record carries noise of about {eps:.1%} of its standard deviation (a sample against "
        "its nearest neighbour in the context of its neighbours in time): noise biases the "
        "divergence-based exponents low and the spectrum's high (by 10-35 % at 5 % noise on the "
        "validation corpus), so the interval includes a term for it; nolds-sc denoise may help "
        "(or, if the record is clean, the attractor is sparsely sampled: a longer record)")

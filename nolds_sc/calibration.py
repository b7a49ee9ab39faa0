"""The systematic uncertainty of each exponent estimator, measured on the validation corpus.

SYSTEMATIC   relative 1-sigma systematic error of each estimator's exponent
widen        add the systematic term to an interval, in quadrature on each side

Why. An estimator's own interval holds what it can see of its uncertainty: the spread over
reference points (block bootstrap), the choice of the fit window, the record-length trend of the
two halves. It cannot see its bias: the curvature of a divergence curve that is not quite
straight, neighbourhoods that are not small, the finite sampling of the attractor. On the
validation corpus (60 published chaotic flows and maps, docs/validation.md) the estimators' own
95 % intervals held the reference exponent on 63 % (Rosenstein), 69 % (Kantz), 46 % (Wolf) and
35 % (spectrum lambda_1) of the noise-free records of 4x10^4 samples that have a number.
`SYSTEMATIC` is the spread of their relative errors: 1.4826 x the median of
|ln(estimate / reference)| (a robust standard deviation) over the noise-free records of 10^4 and
4x10^4 samples of the even half of the corpus that the project holds (the odd half is kept for
an independent check). The spread shrinks with the record length (Rosenstein 0.11 at 10^4, 0.06
at 4x10^4 samples), so one constant over-covers long records and under-covers short ones; a
length-dependent term is future work. `widen` adds 1.96 x SYSTEMATIC x |estimate| in quadrature
to each side of the interval, so that the 95 % interval is meant for the exponent of the system,
not only for the estimator's expectation. Only automatically fitted estimates are widened (a
user's fit range is the user's), and for the spectrum only lambda_1 (the one calibrated).
"""
from __future__ import annotations

import math

__all__ = ["SYSTEMATIC", "widen"]

#: Relative (1 sigma) systematic error of each estimator on the validation corpus. Measured on
#: the corpus run of 2026-12-16 when it held the noise-free 10^4 and 4x10^4 records and the first
#: three 1 % records (81 Rosenstein records with a number); the complete noise-free records give
#: 0.075, 0.091, 0.138, 0.207 (``python benchmarks/bench_corpus.py calibrate``), within 6 % of
#: these. docs/validation.md shows the coverage they give, in and out of sample.
SYSTEMATIC = {
    "rosenstein": 0.077,
    "kantz": 0.093,
    "wolf": 0.133,
    "spectrum": 0.219,
}


def widen(estimate: float, lo: float, hi: float, method: str) -> tuple[float, float]:
    """(lo, hi) with 1.96 x SYSTEMATIC[method] x |estimate| added in quadrature on each side.

    Non-finite estimates or bounds are returned unchanged.
    """
    rel = SYSTEMATIC[method]
    if not (math.isfinite(estimate) and math.isfinite(lo) and math.isfinite(hi)) or rel <= 0:
        return lo, hi
    add = 1.96 * rel * abs(estimate)
    return (estimate - math.hypot(max(estimate - lo, 0.0), add),
            estimate + math.hypot(max(hi - estimate, 0.0), add))

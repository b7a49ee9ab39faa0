"""How far, and from how many reference points, a divergence curve is followed: the windows
shared by Rosenstein and Kantz.

curve_min_length   the shortest record a curve of max_steps steps can be computed from
auto_steps_cap     the largest max_steps the automatic search doubles to
fit_windows        max_steps checked against the record; an automatic start too long for it is
                   cut, and the result will be "not determined" (verdicts.too_short_for_windows)
default_windows    the automatic Theiler window and max_steps start
check_fit_range    a user's fit range checked, and the steps it needs
follow_until_saturated  the automatic max_steps search: a curve computed, doubled while rising
"""
from __future__ import annotations

from ._validation import tau_span

__all__ = ["curve_min_length", "auto_steps_cap", "fit_windows", "default_windows",
           "check_fit_range", "follow_until_saturated", "MIN_REFERENCES", "MAX_AUTO_STEPS", "MIN_AUTO_STEPS"]

#: Reference points needed beyond the 2 * (theiler + 1) that a Theiler window removes.
MIN_REFERENCES = 20
#: Upper limit of the automatic max_steps search.
MAX_AUTO_STEPS = 20_000



def curve_min_length(*, dim: int, tau, theiler: int, max_steps: int) -> int:
    """Shortest record a divergence curve of max_steps steps can be computed from:
    (dim-1)*tau + max_steps + 2*(theiler+1) + MIN_REFERENCES (Rosenstein's and Kantz's)."""
    return (dim - 1) * tau_span(tau) + max_steps + 2 * (theiler + 1) + MIN_REFERENCES


def auto_steps_cap(n_vectors: int, theiler: int) -> int:
    """Largest max_steps the automatic search doubles to on `n_vectors` delay vectors: it keeps
    at least half of them as reference points, and MAX_AUTO_STEPS at most (and leaves
    MIN_REFERENCES reference points beyond the 2 * (theiler + 1) that a Theiler window of
    `theiler` samples removes)."""
    return min(n_vectors // 2, n_vectors - 2 * (theiler + 1) - MIN_REFERENCES, MAX_AUTO_STEPS)


#: The automatic max_steps is never cut below this many steps to fit a short record.
MIN_AUTO_STEPS = 20


def fit_windows(n: int, n_vectors: int, *, dim: int, tau, theiler: int, steps: int,
                can_cut: bool, what: str, fix: str) -> tuple[int, str | None]:
    """(steps, reason): the curve's max_steps checked against a record of n samples and
    n_vectors delay vectors.

    A record too short for a max_steps, a fit range or a Theiler window the caller gave raises
    (`check_min_length`, naming the fix). A record too short for the automatic start of the
    max_steps search (`can_cut`: max_steps automatic, no fit range), which is 5 Theiler
    windows (`default_windows`), is not an error: it spans fewer than about 8 decorrelation
    times, too few for independent reference points, and the answer is "not determined". The
    steps are then cut to what the record allows (`auto_steps_cap`, at least MIN_AUTO_STEPS),
    the curve is still computed for the diagnosis, and `reason` (otherwise None) says why and
    what record would do; `too_short_for_windows` applies it to the result.

    `dim`, `tau` (an int or one delay per channel) and `theiler` (samples) are the estimate's
    embedding and Theiler window, `steps` the max_steps to check; `what` (the request) and
    `fix` (the remedy) go into the `check_min_length` message."""
    import math

    from ._validation import check_min_length

    need = curve_min_length(dim=dim, tau=tau, theiler=theiler, max_steps=steps)
    cap = auto_steps_cap(n_vectors, theiler)
    if n >= need or not can_cut or cap < MIN_AUTO_STEPS:
        check_min_length(n, need, what, fix)
        return steps, None
    n_ref = n_vectors - cap
    reason = (f"not determined: the record ({n:,} samples) is too short for its Theiler window of "
              f"{theiler:,} samples (the decorrelation time, chosen automatically or given; the record "
              f"spans {n / (theiler + 1):.1f} of them): the automatic divergence curve follows "
              f"neighbours for 5 windows ({steps:,} steps) and needs at least {need:,} samples. The "
              f"curve shown was followed for only {cap:,} steps from {n_ref / (theiler + 1):.1f} "
              "windows of reference points, too few independent neighbours for an exponent. The "
              f"automatic curve needs a record at least {math.ceil(need / n * 10) / 10:.1f}x as long "
              "(same sampling; a longer one gives more independent references and a firmer "
              "estimate); or give a smaller theiler, if the autocorrelation overstates how long "
              "the motion stays correlated")
    return cap, reason


def default_windows(first, n, theiler, max_steps, auto):
    """Theiler window and initial max_steps of a divergence-curve estimator.

    `first` is the (first) scalar channel, `n` its length. None means "choose": theiler =
    `default_theiler(first)`; max_steps = max(20, 5 theiler, 5 mean periods (at most n/20)), a
    start that the estimators double until the curve saturates. The names chosen are appended
    to `auto`. Returns (theiler, max_steps, min_steps): the automatic search does not call a
    curve flat before min_steps = 20 mean periods (at most n/10).
    """
    import math

    from ._validation import check_int
    from .theiler import default_theiler, mean_period

    if theiler is None:
        theiler = default_theiler(first)
        auto.append("theiler")
    theiler = check_int(theiler, "theiler", minimum=0)
    mp = mean_period(first)
    mp = min(mp, n / 20) if math.isfinite(mp) else 0.0
    if max_steps is None:
        auto.append("max_steps")
        steps = max(20, 5 * theiler, 5 * int(mp))
    else:
        steps = check_int(max_steps, "max_steps", minimum=2)
    return theiler, steps, int(min(20 * mp, n / 10))


def check_fit_range(fit_range, steps, max_steps):
    """A user's fit range (k0, k1) checked, and the steps to follow so that it fits.

    `fit_range` is the user's inclusive range of steps k, or None; `steps` the max_steps the
    curve would be followed for. Returns ((k0, k1), max(steps, k1)), or (None, steps) without a
    fit range. `max_steps` is the caller's argument: a range beyond a max_steps the user gave
    is refused, beyond an automatic one the curve is followed further."""
    from ._validation import check_int

    if fit_range is None:
        return None, steps
    k0, k1 = (check_int(v, "fit_range", minimum=0) for v in fit_range)
    if not k0 < k1:
        raise ValueError(f"fit_range must be (k0, k1) with k0 < k1, got {fit_range!r}")
    if max_steps is not None and k1 > steps:
        raise ValueError(f"fit_range ends at k={k1} beyond max_steps={steps}; raise max_steps")
    return (k0, k1), max(steps, k1)


def follow_until_saturated(compute, steps: int, *, cap: int, automatic: bool, rising):
    """(out, steps): ``out = compute(steps)`` for the caller's max_steps and, when max_steps is
    `automatic`, again with it doubled (at most to `cap`, `auto_steps_cap`) while
    ``rising(out)`` says the curve still rises (`divergence.still_rising`). The shorter curve is
    let go before the longer one is computed (the median's histograms are large)."""
    while True:
        out = None  # the shorter curve goes before the longer one is computed
        out = compute(steps)
        if not automatic or not rising(out):
            return out, steps
        new = min(2 * steps, cap)
        if new <= steps:
            return out, steps
        steps = new

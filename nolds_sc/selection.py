"""Choosing the whole embedding from the data.

choose_embedding   delay (mutual information), dimension (false nearest neighbours or Cao) and
                   Theiler window, each with the evidence it was read from
EmbeddingChoice    the three choices and their curves

The delay comes first: tau = 1 when the autocorrelation falls below 1/e within
`MAP_LIKE_SAMPLES` samples (maps, undersampled records: their mutual information decays to its
floor without a minimum); otherwise the first minimum of the mutual information (Fraser &
Swinney 1986) over lags up to max(50, 2 x the mean period); the dimension is then chosen at that delay (Kennel
et al. 1992: the smallest m with at most 1 % false neighbours; or Cao 1997: the smallest d with
E1 >= 0.9); the Theiler window is `nolds_sc.theiler.default_theiler` (the larger of the mean
period and the 1/e autocorrelation time). Every fallback is a warning in the result.

Half the delay, once. When the false-neighbour criterion never holds at the mutual-information
delay (up to the largest dimension tested), the delay vectors at that delay do not unfold the
attractor: the delay is long against the record's fastest time scale and successive coordinates
are folded over each other (Casdagli et al. 1991, "irrelevance"). The dimension is then chosen
once more at half the delay, and that pair is kept when the criterion holds there; otherwise the
fallback stands, with its warning. Only one halving: at small delays the criterion passes
trivially (neighbouring coordinates are nearly equal, so no neighbour looks false), and the
divergence curves of such embeddings give confident wrong exponents. On the validation corpus
(docs/validation.md, 4x10^4-sample records) halving further was measured to turn "not
determined" into 3.6x and 3.8x the reference exponent (WangSun at tau 2, ZhouChen at tau 1).
The second try costs one more dimension search, only on records where the first falls back.
"""
from __future__ import annotations

import math
import warnings as _warnings
from dataclasses import dataclass, replace

import numpy as np

from ._validation import as_points, as_series, check_tau, tau_span
from .delay import mutual_information, select_delay
from .fnn import FNN_THRESHOLD, cao, false_nearest_neighbors, select_dimension
from ._results_base import Result
from .results import EstimateWarning
from .results_embedding import DelayChoice, DimensionChoice
from .theiler import decorrelation_time, default_theiler, mean_period

__all__ = ["choose_embedding", "EmbeddingChoice", "default_max_lag", "MAP_LIKE_SAMPLES"]

#: A series whose autocorrelation falls below 1/e within this many samples is embedded with tau=1.
MAP_LIKE_SAMPLES = 2


@dataclass(frozen=True, slots=True, kw_only=True, eq=False, repr=False)
class EmbeddingChoice(Result):
    """Delay, dimension and Theiler window chosen from the data.

    Attributes
    ----------
    tau : int or tuple of int
        The delay in samples; for several channels with different delays, one per channel.
    dim, theiler : int
        The dimension (delays per channel) and the Theiler window (samples).
    delay : DelayChoice or None
        The mutual-information curve and the rule (None when tau was given, or for several
        channels: see `delays`).
    dimension : DimensionChoice or None
        The FNN or Cao curve and the rule (None when dim was given).
    auto : tuple of str
        Which of "tau", "dim", "theiler" were chosen here.
    warnings : tuple of str
    delays : tuple of DelayChoice
        Several channels: each channel's delay choice (empty for one channel or a given tau).
    """

    tau: int | tuple[int, ...]
    dim: int
    theiler: int
    auto: tuple[str, ...]
    delay: DelayChoice | None
    dimension: DimensionChoice | None
    warnings: tuple[str, ...] = ()
    delays: tuple[DelayChoice, ...] = ()

    def __post_init__(self):
        Result.__post_init__(self)
        if not isinstance(self.tau, (int, np.integer)):  # one delay per channel (a JSON list too)
            object.__setattr__(self, "tau", tuple(int(t) for t in self.tau))


#: The dimension is chosen on at most this many samples (the first ones). False nearest
#: neighbours over dims 1-10 cost ten neighbour searches over the whole record: 32.5 s for 10^6
#: Hénon samples against 5.5 s for 2x10^5 (docs/performance.md, before the search stopped two
#: dimensions past the choice and the kd-tree build was parallel); 2x10^5 samples resolve the
#: dimension of the attractors this package is validated on (the corpus's records have at most
#: 10^5, so none of its choices changes).
DIM_MAX_SAMPLES = 200_000


def default_max_lag(x) -> int:
    """Largest lag searched for the delay: max(50, 2 x mean period), at most n // 4."""
    x = as_series(x)
    mp = mean_period(x)
    mp = 25 if not math.isfinite(mp) else mp
    return int(max(1, min(x.size // 4, max(50, 2 * math.ceil(mp)))))


def choose_embedding(x, *, tau: int | None = None, dim: int | None = None,
                     theiler: int | None = None, max_lag: int | None = None,
                     dims=range(1, 11), method: str = "fnn", bins: int = 16) -> EmbeddingChoice:
    """Choose the delay, the embedding dimension and the Theiler window of a series.

    Parameters
    ----------
    x : array_like, shape (n,) or (n, c)
        One channel, or several sampled at the same times. Several channels get one delay each
        (each by the one-channel rule), the longest Theiler window of theirs, and one dimension
        (delays per channel) from the false neighbours of the joint embedding.
    tau : int, sequence of int (one per channel) or None
    dim, theiler : int or None
        Give a value to keep it; None chooses it from the data.
    max_lag : int or None
        Largest lag for the mutual information (default `default_max_lag`).
    dims : iterable of int
        Dimensions tested.
    method : {"fnn", "cao"}
    bins : int
        Bins of the mutual-information histogram.

    Returns
    -------
    EmbeddingChoice
    """
    arr = np.asarray(x.to_numpy() if hasattr(x, "to_numpy") else x)
    several = arr.ndim == 2 and arr.shape[1] > 1
    x = as_points(arr, name="x") if several else as_series(x)
    channels = [x[:, j] for j in range(x.shape[1])] if several else [x]
    auto, warn = [], []
    delay = dimension = None
    delays = ()
    if theiler is None:
        theiler = max(default_theiler(c) for c in channels)
        auto.append("theiler")
    if tau is None:
        chosen = [_choose_delay(c, max_lag, bins) for c in channels]
        if several:
            delays = tuple(chosen)
            tau = check_tau(tuple(d.tau for d in chosen), len(channels))
            for j, d in enumerate(chosen):
                warn.extend(f"channel {j}: {w}" for w in d.warnings)
        else:
            delay = chosen[0]
            tau = delay.tau
            warn.extend(delay.warnings)
        auto.append("tau")
    else:
        tau = check_tau(tau, len(channels))
    if dim is None:
        if method not in ("fnn", "cao"):
            raise ValueError(f"unknown method {method!r}; use 'fnn' or 'cao'")
        xd = x[:DIM_MAX_SAMPLES]  # see DIM_MAX_SAMPLES
        dimension, quiet, other = _choose_dimension(xd, tau, dims, theiler, method)
        if dimension.fallback and "tau" in auto and tau_span(tau) > 1:
            # half the delay, once (see the module docstring); one delay per channel (check_tau
            # gives an int when the channels' delays are equal)
            per = tau if isinstance(tau, tuple) else (tau,) * len(channels)
            halves = tuple(max(1, t // 2) for t in per)
            half = check_tau(halves, len(channels))
            second, quiet2, other2 = _choose_dimension(xd, half, dims, theiler, method)
            if not second.fallback:
                crit = (f"the false-neighbour fraction never fell to {FNN_THRESHOLD:g} (lowest "
                        f"{min(dimension.values):.3g} at m={dimension.dim})" if method == "fnn"
                        else "Cao's E1 never reached 0.9")
                note = (f"at the mutual-information delay tau={_tau_str(tau)} {crit}; at half that "
                        f"delay it does at m={second.dim}, so tau={_tau_str(half)} is used")
                tau, dimension, quiet = half, replace(second, rule=f"{second.rule}, at half the "
                                                      f"mutual-information delay"), quiet2
                other = other2
                if delay is not None:
                    delay = replace(delay, tau=int(half), rule=f"{delay.rule}, halved")
                else:
                    delays = tuple(replace(d, tau=t, rule=f"{d.rule}, halved")
                                   if t != d.tau else d for d, t in zip(delays, halves))
                warn.append(note)
                _warnings.warn(note, EstimateWarning, stacklevel=2)
        for w in quiet:
            _warnings.warn(w, EstimateWarning, stacklevel=2)
        for w in other:  # anything else the kept search warned about, unchanged
            _warnings.warn(w.message, w.category, stacklevel=2)
        if len(xd) < len(x):
            dimension = replace(dimension, rule=f"{dimension.rule}, on the first {len(xd):,} of "
                                                f"{len(x):,} samples")
        dim = dimension.dim
        auto.append("dim")
        warn.extend(dimension.warnings)
    return EmbeddingChoice(tau=tau, dim=int(dim), theiler=int(theiler), delay=delay,
                           dimension=dimension, auto=tuple(auto), warnings=tuple(warn),
                           delays=delays)


def _tau_str(tau):
    return ",".join(str(t) for t in tau) if isinstance(tau, tuple) else str(tau)


def _choose_dimension(x, tau, dims, theiler, method):
    """(DimensionChoice, its EstimateWarning messages, its other warnings) at one delay, no
    warning emitted yet: the caller emits those of the choice it keeps."""
    with _warnings.catch_warnings(record=True) as caught:
        _warnings.simplefilter("always")
        try:
            if method == "fnn":
                # the dimensions two past the first below the threshold are all the rule and
                # the plot need (each fraction is the same as in the full run)
                res = false_nearest_neighbors(x, tau=tau, dims=dims, theiler=theiler,
                                              stop_below=FNN_THRESHOLD)
            else:
                res = cao(x, tau=tau, dims=dims, theiler=theiler)
        except ValueError as exc:
            raise ValueError(f"choosing the embedding dimension automatically failed: {exc}; "
                             "or give the dimension (dim=, --dim) yourself") from None
        choice = select_dimension(res, threshold=FNN_THRESHOLD if method == "fnn" else None)
    quiet = [str(w.message) for w in caught if issubclass(w.category, EstimateWarning)]
    other = [w for w in caught if not issubclass(w.category, EstimateWarning)]
    return choice, quiet, other


def _choose_delay(x, max_lag, bins) -> DelayChoice:
    """The delay of one channel: tau = 1 for a map-like series, else `select_delay` on its
    mutual information."""
    lag = default_max_lag(x) if max_lag is None else max_lag
    curve = mutual_information(x, max_lag=lag, bins=bins)
    if decorrelation_time(x) <= MAP_LIKE_SAMPLES:
        # decorrelates within a sample or two (a map, or an undersampled flow): any delay
        # beyond one sample only discards information
        return DelayChoice(tau=1, rule=f"decorrelation time <= {MAP_LIKE_SAMPLES} samples (map-like)",
                           fallback=False, curve=curve)
    return select_delay(curve)

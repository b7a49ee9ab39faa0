"""Coercion and checks shared by every public function.

as_series          1-D finite float64 C-contiguous copy-free where possible
as_points          2-D finite float64 C-contiguous (N, d) array
check_int          integer parameter with bounds and a clear message
check_positive     positive finite float parameter
check_min_length   raise when a series is too short for the requested parameters
as_rng             numpy Generator from None / int / Generator

Every message says what was received, what was needed and which parameter to change.
"""
from __future__ import annotations

import numbers

import numpy as np

__all__ = [
    "as_series",
    "as_points",
    "check_int",
    "check_positive",
    "check_min_length",
    "as_rng",
]


def _finite_check(arr: np.ndarray, name: str) -> None:
    bad = ~np.isfinite(arr)
    if bad.any():
        n_bad = int(bad.sum())
        first = int(np.argwhere(bad)[0][0])
        raise ValueError(
            f"{name} contains {n_bad:,} NaN or infinite value(s), the first at index {first}; "
            "remove or interpolate them before the analysis"
        )


def as_series(x, *, name: str = "x") -> np.ndarray:
    """Return `x` as a 1-D, finite, float64, C-contiguous array.

    Lists, integer and float32 arrays and pandas Series are accepted. A 2-D array with a single
    column is flattened; anything else 2-D is rejected (use the multivariate functions). `name`
    is the parameter name the error messages use (default ``"x"``).
    """
    if isinstance(x, (str, bytes)):
        raise TypeError(f"{name} must be a numeric array, got a string")
    try:
        arr = np.asarray(x)
    except Exception as exc:  # pragma: no cover - exotic containers
        raise TypeError(f"{name} could not be converted to an array: {exc}") from None
    if arr.dtype == object or not (np.issubdtype(arr.dtype, np.number) or arr.dtype == bool):
        raise TypeError(f"{name} must be numeric, got dtype {arr.dtype}")
    if np.iscomplexobj(arr):
        raise TypeError(f"{name} must be real, got complex values")
    if arr.ndim == 2 and 1 in arr.shape:
        arr = arr.reshape(-1)
    if arr.ndim != 1:
        raise ValueError(
            f"{name} must be one-dimensional, got shape {arr.shape}; pick one column, "
            "or use the multivariate embedding for several channels"
        )
    if arr.size == 0:
        raise ValueError(f"{name} is empty")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    _finite_check(arr, name)
    return arr


def as_points(x, *, name: str = "points") -> np.ndarray:
    """Return `x` as a 2-D (n_points, n_dims), finite, float64, C-contiguous array (a 1-D `x`
    becomes one column); `name` is the parameter name the error messages use (default
    ``"points"``)."""
    arr = np.asarray(x)
    if arr.dtype == object or not np.issubdtype(arr.dtype, np.number):
        raise TypeError(f"{name} must be numeric, got dtype {arr.dtype}")
    if arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    if arr.ndim != 2:
        raise ValueError(f"{name} must be 2-D (n_points, n_dims), got shape {arr.shape}")
    if arr.shape[0] == 0:
        raise ValueError(f"{name} is empty")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    _finite_check(arr, name)
    return arr


def check_int(value, name: str, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """Return `value` as int, or raise TypeError/ValueError naming the parameter `name`.

    A float with an integral value is accepted, a bool is not. `minimum` and `maximum` are
    inclusive bounds (None: no bound).
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if isinstance(value, numbers.Real) and float(value).is_integer():
            value = int(value)
        else:
            raise TypeError(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    if maximum is not None and value > maximum:
        raise ValueError(f"{name} must be <= {maximum}, got {value}")
    return value


def n_channels(x) -> int:
    """Number of channels of a record: the columns of an (n, c) array with c > 1, else 1."""
    shape = np.shape(x.to_numpy() if hasattr(x, "to_numpy") else x)
    return int(shape[1]) if len(shape) == 2 and shape[1] > 1 else 1


def check_tau(tau, channels: int):
    """The delay of a record of `channels` channels: an int (the same for every channel), or a
    tuple of one int per channel (several channels, each embedded with its own delay).

    A sequence of equal delays, or of one delay for one channel, comes back as that int."""
    if np.ndim(tau) == 0:
        if (isinstance(tau, numbers.Real) and not isinstance(tau, bool)
                and not float(tau).is_integer()):
            # the one trap of a nolds user: nolds' `tau` is the sampling interval (dt here)
            raise TypeError(f"tau is the delay in samples, an integer; got {tau!r}. A sampling "
                            f"interval goes in dt (dt={tau!r}): nolds' `tau` is what dt is here "
                            "(docs/units.md)")
        return check_int(tau, "tau", minimum=1)
    taus = tuple(check_int(t, "tau", minimum=1) for t in np.asarray(tau, dtype=object).ravel())
    if len(taus) != channels:
        raise ValueError(f"tau has {len(taus)} delays for {channels} channel(s); give one delay, or "
                         "one per channel")
    return taus[0] if len(set(taus)) == 1 else taus


def tau_param(tau):
    """`tau` as a result's params entry: the int, or the list of per-channel delays (JSON)."""
    return list(tau) if isinstance(tau, tuple) else tau


def tau_span(tau) -> int:
    """The longest delay of an int or a per-channel sequence `tau` (what the length formulas
    need)."""
    return int(max(tau)) if isinstance(tau, (tuple, list)) else int(tau)


def check_positive(value, name: str) -> float:
    """Return `value` as a positive finite float, or raise naming the parameter `name`."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a positive number, got {value!r}")
    value = float(value)
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be positive and finite, got {value}")
    return value


def check_min_length(n: int, minimum: int, what: str, fix: str) -> None:
    """Raise ValueError when `n` samples are fewer than `minimum`.

    `what` describes the request ("dim=6, tau=40, max_steps=500, theiler=100"), `fix` the remedy.
    """
    if n < minimum:
        raise ValueError(
            f"series has {n:,} samples; {what} needs at least {minimum:,}; {fix}"
        )


def as_rng(random_state) -> np.random.Generator:
    """Return a numpy Generator from `random_state`: None (fresh entropy), an int seed, or a
    Generator (returned as is)."""
    if isinstance(random_state, np.random.Generator):
        return random_state
    if random_state is None or isinstance(random_state, numbers.Integral):
        return np.random.default_rng(random_state)
    raise TypeError(f"random_state must be None, an int or a numpy Generator, got {random_state!r}")

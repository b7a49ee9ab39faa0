"""Seeded reference systems with published Lyapunov exponents (for tests, docs and benchmarks).

henon      Hénon map (a=1.4, b=0.3): exponents 0.41922, -1.62319 per iteration
logistic   logistic map x -> r x (1 - x), r = 4: exponent ln 2 per iteration
lorenz     Lorenz flow (10, 28, 8/3): exponents 0.9056, 0, -14.5723 per time unit
rossler    Rössler flow (0.2, 0.2, 5.7): exponents 0.0714, 0, -5.3943 per time unit
ar1        AR(1) red noise x[t] = phi x[t-1] + e[t] (a negative control: no exponent)
duffing    forced double-well Duffing oscillator x'' + delta x' - x + x^3 = gamma cos(omega t)
fgn        fractional Gaussian noise with Hurst exponent H, exact (Davies & Harte 1987)

Every generator takes ``random_state`` (None, int or numpy Generator) for the initial condition
(and the noise), discards a transient, and returns float64 arrays: maps (n, dim), flows
(n, 3) sampled every `dt` time units, noise (n,). Values from Sprott, *Chaos and Time-Series
Analysis* (2003); see docs/references.md.
"""
from __future__ import annotations

import numpy as np
from numba import njit

from ._validation import as_rng, check_int, check_positive

__all__ = ["henon", "logistic", "lorenz", "rossler", "ar1", "duffing", "fgn", "REFERENCE_EXPONENTS"]

#: Published largest exponents (nats per iteration or per time unit), Sprott (2003).
REFERENCE_EXPONENTS = {
    "henon": 0.41922,
    "logistic": float(np.log(2.0)),
    "lorenz": 0.9056,
    "rossler": 0.0714,
}


@njit(cache=True)
def _henon(n, a, b, x, y, discard):
    out = np.empty((n, 2))
    for i in range(discard + n):
        x, y = 1.0 - a * x * x + y, b * x
        if i >= discard:
            out[i - discard, 0] = x
            out[i - discard, 1] = y
    return out


@njit(cache=True)
def _logistic(n, r, x, discard):
    out = np.empty(n)
    for i in range(discard + n):
        x = r * x * (1.0 - x)
        if i >= discard:
            out[i - discard] = x
    return out


@njit(cache=True)
def _flow_rhs(kind, s, p0, p1, p2, out):
    x, y, z = s[0], s[1], s[2]
    if kind == 0:  # Lorenz
        out[0] = p0 * (y - x)
        out[1] = x * (p1 - z) - y
        out[2] = x * y - p2 * z
    else:  # Rössler
        out[0] = -y - z
        out[1] = x + p0 * y
        out[2] = p1 + z * (x - p2)


@njit(cache=True)
def _rk4_flow(kind, n, dt, substeps, s0, p0, p1, p2, discard):
    h = dt / substeps
    s = s0.copy()
    k1 = np.empty(3)
    k2 = np.empty(3)
    k3 = np.empty(3)
    k4 = np.empty(3)
    tmp = np.empty(3)
    out = np.empty((n, 3))
    for i in range(discard + n):
        for _ in range(substeps):
            _flow_rhs(kind, s, p0, p1, p2, k1)
            for c in range(3):
                tmp[c] = s[c] + 0.5 * h * k1[c]
            _flow_rhs(kind, tmp, p0, p1, p2, k2)
            for c in range(3):
                tmp[c] = s[c] + 0.5 * h * k2[c]
            _flow_rhs(kind, tmp, p0, p1, p2, k3)
            for c in range(3):
                tmp[c] = s[c] + h * k3[c]
            _flow_rhs(kind, tmp, p0, p1, p2, k4)
            for c in range(3):
                s[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c])
        if i >= discard:
            for c in range(3):
                out[i - discard, c] = s[c]
    return out


def henon(n: int, *, a: float = 1.4, b: float = 0.3, discard: int = 1000, random_state=None):
    """Hénon map orbit x' = 1 - a x^2 + y, y' = b x, shape (n, 2), columns x and y.

    `a` and `b` are the map's parameters (the classical 1.4 and 0.3 by default); the first
    `discard` iterations (1000) are dropped. The initial condition is drawn uniformly in
    [-0.1, 0.1]^2 from `random_state` (None, int or numpy Generator), inside the basin.
    """
    n = check_int(n, "n", minimum=1)
    rng = as_rng(random_state)
    x0, y0 = rng.uniform(-0.1, 0.1, size=2)
    return _henon(n, float(a), float(b), float(x0), float(y0), check_int(discard, "discard", minimum=0))


def logistic(n: int, *, r: float = 4.0, discard: int = 1000, random_state=None):
    """Logistic map orbit x[i+1] = r x[i] (1 - x[i]), shape (n,).

    For r = 4 the exponent is ln 2 exactly (the map is conjugate to the tent map). In floating
    point the orbit stays chaotic for far longer than any n used here. The first `discard`
    iterations (1000) are dropped; x[0] before them is drawn uniformly in [0.05, 0.95] from
    `random_state` (None, int or numpy Generator).
    """
    n = check_int(n, "n", minimum=1)
    rng = as_rng(random_state)
    x0 = rng.uniform(0.05, 0.95)
    return _logistic(n, float(r), float(x0), check_int(discard, "discard", minimum=0))


def _flow(kind, n, dt, params, discard_time, substeps, rng, center, spread):
    n = check_int(n, "n", minimum=1)
    dt = check_positive(dt, "dt")
    substeps = check_int(substeps, "substeps", minimum=1)
    s0 = np.asarray(center) + rng.uniform(-spread, spread, size=3)
    discard = int(round(check_positive(discard_time, "discard_time") / dt))
    return _rk4_flow(kind, n, dt, substeps, s0.astype(np.float64), *map(float, params), discard)


def lorenz(n: int, *, dt: float = 0.01, sigma: float = 10.0, rho: float = 28.0,
           beta: float = 8.0 / 3.0, discard_time: float = 50.0, substeps: int = 10,
           random_state=None):
    """Lorenz flow sampled every `dt` time units, shape (n, 3), columns x, y, z.

    `sigma`, `rho` and `beta` are the equations' parameters (10, 28, 8/3 by default).
    Integrated with classical RK4 at step dt/substeps (1e-3 by default; the local error is far
    below the attractor's own divergence over a sample). The first `discard_time` time units are
    dropped. The initial state is drawn from `random_state` (None, int or numpy Generator),
    uniformly within 5 of (1, 1, 20) in each coordinate.
    """
    rng = as_rng(random_state)
    return _flow(0, n, dt, (sigma, rho, beta), discard_time, substeps, rng, (1.0, 1.0, 20.0), 5.0)


def rossler(n: int, *, dt: float = 0.1, a: float = 0.2, b: float = 0.2, c: float = 5.7,
            discard_time: float = 500.0, substeps: int = 20, random_state=None):
    """Rössler flow sampled every `dt` time units, shape (n, 3), columns x, y, z (RK4).

    `a`, `b` and `c` are the equations' parameters (0.2, 0.2, 5.7 by default); the classical
    RK4 step is dt/`substeps` (0.005 by default); the first `discard_time` time units are
    dropped. The initial state is drawn from `random_state` (None, int or numpy Generator),
    uniformly within 1 of (1, 1, 0) in each coordinate.
    """
    rng = as_rng(random_state)
    return _flow(1, n, dt, (a, b, c), discard_time, substeps, rng, (1.0, 1.0, 0.0), 1.0)


def ar1(n: int, *, phi: float = 0.9, sigma: float = 1.0, random_state=None):
    """AR(1) red noise x[t] = phi x[t-1] + sigma e[t], started from its stationary law.

    `n` samples, shape (n,); `phi` must lie in (-1, 1); the standard normal innovations e come
    from `random_state` (None, int or numpy Generator).
    """
    n = check_int(n, "n", minimum=1)
    if not -1.0 < phi < 1.0:
        raise ValueError(f"phi must lie in (-1, 1) for a stationary AR(1), got {phi}")
    rng = as_rng(random_state)
    e = rng.normal(0.0, sigma, size=n)
    x = np.empty(n)
    x[0] = e[0] / np.sqrt(1.0 - phi * phi)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + e[i]
    return x


@njit(cache=True)
def _duffing(n, dt, substeps, x, v, t, delta, gamma, omega, discard):
    h = dt / substeps
    out = np.empty((n, 3))
    for i in range(discard + n):
        for _ in range(substeps):
            # classical RK4 on (x, v) with explicit time dependence
            a1 = -delta * v + x - x**3 + gamma * np.cos(omega * t)
            x2, v2 = x + 0.5 * h * v, v + 0.5 * h * a1
            a2 = -delta * v2 + x2 - x2**3 + gamma * np.cos(omega * (t + 0.5 * h))
            x3, v3 = x + 0.5 * h * v2, v + 0.5 * h * a2
            a3 = -delta * v3 + x3 - x3**3 + gamma * np.cos(omega * (t + 0.5 * h))
            x4, v4 = x + h * v3, v + h * a3
            a4 = -delta * v4 + x4 - x4**3 + gamma * np.cos(omega * (t + h))
            x += h / 6.0 * (v + 2 * v2 + 2 * v3 + v4)
            v += h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
            t += h
        if i >= discard:
            out[i - discard, 0] = x
            out[i - discard, 1] = v
            out[i - discard, 2] = t
    return out


def duffing(n: int, *, dt: float = 0.05, delta: float = 0.3, gamma: float = 0.5,
            omega: float = 1.2, discard_periods: int = 200, substeps: int = 10,
            random_state=None):
    """Forced Duffing oscillator x'' + delta x' - x + x^3 = gamma cos(omega t), shape (n, 3).

    Columns: x, x' and the time t (the forcing phase is omega t mod 2 pi), sampled every `dt`
    time units; classical RK4 at step dt/`substeps`. The first `discard_periods` forcing periods
    are integrated and dropped (t counts from the start of that transient). The initial x and
    x' are drawn uniformly in [-0.5, 0.5] from `random_state` (None, int or numpy Generator).
    With delta = 0.3 and omega = 1.2 the response is period-1 at gamma = 0.2 and chaotic at
    gamma = 0.5 (Guckenheimer & Holmes, *Nonlinear Oscillations*, 1983, sect. 2.2; both are
    checked in the tests).
    """
    n = check_int(n, "n", minimum=1)
    dt = check_positive(dt, "dt")
    rng = as_rng(random_state)
    x0, v0 = rng.uniform(-0.5, 0.5, size=2)
    period = 2 * np.pi / check_positive(omega, "omega")
    discard = int(round(discard_periods * period / dt))
    out = _duffing(n, dt, check_int(substeps, "substeps", minimum=1), float(x0), float(v0), 0.0,
                   float(delta), float(gamma), float(omega), discard)
    return out


def fgn(n: int, *, hurst: float = 0.5, sigma: float = 1.0, random_state=None) -> np.ndarray:
    """Fractional Gaussian noise of length n with Hurst exponent `hurst`, shape (n,).

    Exact in distribution (circulant embedding, Davies & Harte 1987): the autocovariance
    gamma(k) = sigma^2 / 2 (|k+1|^2H - 2|k|^2H + |k-1|^2H) is embedded in a circulant matrix of
    size 2n, whose eigenvalues are non-negative for fGn with 0 < H < 1 (Dietrich & Newsam
    1997). Its cumulative sum is fractional Brownian motion. DFA of fGn gives alpha = H.
    `sigma` is the standard deviation; the Gaussian draws come from `random_state` (None, int or
    numpy Generator).

    References: R. B. Davies, D. S. Harte, Tests for Hurst effect, Biometrika 74 (1987) 95-101.
    """
    n = check_int(n, "n", minimum=1)
    h = float(hurst)
    if not 0.0 < h < 1.0:
        raise ValueError(f"hurst must be in (0, 1), got {hurst}")
    sigma = check_positive(sigma, "sigma")
    rng = as_rng(random_state)
    k = np.arange(n + 1, dtype=float)
    gamma = 0.5 * (np.abs(k + 1) ** (2 * h) - 2 * k ** (2 * h) + np.abs(k - 1) ** (2 * h))
    row = np.concatenate([gamma, gamma[-2:0:-1]])  # size 2n
    lam = np.fft.fft(row).real
    lam = np.where(lam < 0, 0.0, lam)  # round-off only (>= -1e-12 relative)
    m = row.size
    z = rng.standard_normal(m) + 1j * rng.standard_normal(m)
    w = np.fft.fft(np.sqrt(lam / m) * z)
    return sigma * np.ascontiguousarray(w.real[:n])

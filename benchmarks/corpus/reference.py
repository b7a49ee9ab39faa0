"""Reference Lyapunov spectra of the corpus systems, computed from their equations.

integrator_step        fixed RK4 step that integrates a flow to a given accuracy
flow_spectrum          Benettin/QR spectrum of a flow (RK4 on the variational equations)
map_spectrum           Benettin/QR spectrum of a map
flow_trajectory        samples of a flow every m RK4 steps
map_trajectory         iterates of a map
reference_spectrum     the converged spectrum of one corpus system (two halves within 2 %)
kaplan_yorke           Kaplan-Yorke dimension of a spectrum (nolds_sc.spectrum_lyap's)

Method (Benettin et al. 1980; Shimada & Nagashima 1979). The state and k tangent vectors are
integrated together; the tangent vectors obey the variational equation dv/dt = J(x) v, where
J(x) v is the directional derivative of the vector field, taken by central differences
(f(x + e v) - f(x - e v)) / 2e with e = 1e-6 (1 + |x|) / |v| (truncation error ~ e^2, rounding
~ 1e-16 / e: both ~ 1e-10 relative). After every step the tangent vectors are
re-orthonormalised (modified Gram-Schmidt, the QR decomposition); the exponents are the time
averages of ln R_ii. The vector fields are numba functions passed to the kernels (one compiled
specialisation per system; this is benchmark code, not the package's cached kernels).

Convergence: the run is split into two halves, each gives its own spectrum, and the run is
doubled (up to a cap) until the halves' largest exponents agree within 2 % of the whole run's
(or within 2e-3 per mean period for systems whose largest exponent is that close to zero).
The RK4 step is accepted when one mean period integrated with h and with h/2 agree to 1e-6 of
the attractor's size.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from nolds_sc.spectrum_lyap import kaplan_yorke  # the package's, re-exported for the tests

__all__ = ["flow_spectrum", "map_spectrum", "flow_trajectory", "map_trajectory",
           "integrator_step", "reference_spectrum", "kaplan_yorke"]


@njit
def _jvp(f, s, t, p, v):
    nv = math.sqrt((v * v).sum())
    if nv == 0.0:
        return np.zeros_like(s)
    eps = 1e-6 * (1.0 + math.sqrt((s * s).sum())) / nv
    return (f(s + eps * v, t, p) - f(s - eps * v, t, p)) / (2.0 * eps)


@njit
def _tangent_rhs(f, s, t, p, V):
    ds = f(s, t, p)
    dV = np.empty_like(V)
    for j in range(V.shape[1]):
        dV[:, j] = _jvp(f, s, t, p, V[:, j].copy())
    return ds, dV


@njit
def _mgs(V, logs):
    """Modified Gram-Schmidt in place; adds ln |r_jj| to logs[j]."""
    k = V.shape[1]
    for j in range(k):
        for i in range(j):
            V[:, j] -= (V[:, i] * V[:, j]).sum() * V[:, i]
        r = math.sqrt((V[:, j] * V[:, j]).sum())
        logs[j] += math.log(r)
        V[:, j] /= r


@njit
def _rk4(f, s, t, h, p):
    k1 = f(s, t, p)
    k2 = f(s + 0.5 * h * k1, t + 0.5 * h, p)
    k3 = f(s + 0.5 * h * k2, t + 0.5 * h, p)
    k4 = f(s + h * k3, t + h, p)
    return s + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@njit
def _flow_run(f, s, t, h, p, n):
    for _ in range(n):
        s = _rk4(f, s, t, h, p)
        t += h
    return s, t


@njit
def _flow_spectrum(f, s, t, h, p, n_steps, V):
    """n_steps RK4 steps of the state and the tangent vectors V (re-orthonormalised after every
    step); returns the sums of ln r_jj, the final state, time and V."""
    logs = np.zeros(V.shape[1])
    for _ in range(n_steps):
        a_s, a_V = _tangent_rhs(f, s, t, p, V)
        b_s, b_V = _tangent_rhs(f, s + 0.5 * h * a_s, t + 0.5 * h, p, V + 0.5 * h * a_V)
        c_s, c_V = _tangent_rhs(f, s + 0.5 * h * b_s, t + 0.5 * h, p, V + 0.5 * h * b_V)
        d_s, d_V = _tangent_rhs(f, s + h * c_s, t + h, p, V + h * c_V)
        s = s + h / 6.0 * (a_s + 2.0 * b_s + 2.0 * c_s + d_s)
        V = V + h / 6.0 * (a_V + 2.0 * b_V + 2.0 * c_V + d_V)
        t += h
        _mgs(V, logs)
    return logs, s, t, V


@njit
def _flow_samples(f, s, t, h, p, m, n):
    out = np.empty((n, s.size))
    for i in range(n):
        out[i] = s
        for _ in range(m):
            s = _rk4(f, s, t, h, p)
            t += h
    return out, s, t


@njit
def _map_spectrum(g, s, p, n_steps, V):
    logs = np.zeros(V.shape[1])
    for _ in range(n_steps):
        W = np.empty_like(V)
        for j in range(V.shape[1]):
            W[:, j] = _jvp(g, s, 0.0, p, V[:, j].copy())
        s = g(s, 0.0, p)
        V = W
        _mgs(V, logs)
    return logs, s, V


@njit
def _map_samples(g, s, p, n):
    out = np.empty((n, s.size))
    for i in range(n):
        s = g(s, 0.0, p)
        out[i] = s
    return out, s


class _Tangent:
    """State, time and tangent vectors of a running spectrum computation, advanced in chunks."""

    def __init__(self, kind, rhs, s0, p, h=1.0, t0=0.0, k=None):
        self.kind, self.rhs, self.p, self.h = kind, rhs, np.asarray(p, float), float(h)
        self.s, self.t = np.asarray(s0, float).copy(), float(t0)
        k = self.s.size if k is None else k
        self.V = np.eye(self.s.size)[:, :k].copy()

    def advance(self, n_steps):
        """Sums of ln r_jj over the next n_steps steps (iterations)."""
        if self.kind == "flow":
            logs, self.s, self.t, self.V = _flow_spectrum(self.rhs, self.s, self.t, self.h,
                                                          self.p, int(n_steps), self.V)
        else:
            logs, self.s, self.V = _map_spectrum(self.rhs, self.s, self.p, int(n_steps), self.V)
        return logs


def _spectrum(kind, rhs, s0, p, n_steps, h=1.0, t0=0.0, k=None):
    run = _Tangent(kind, rhs, s0, p, h=h, t0=t0, k=k)
    n1 = n_steps // 2
    a = run.advance(n1)
    b = run.advance(n_steps - n1)
    unit = h if kind == "flow" else 1.0
    return (a + b) / (n_steps * unit), a / (n1 * unit), b / ((n_steps - n1) * unit), run


def flow_spectrum(rhs, s0, p, *, h, n_steps, k=None, t0=0.0):
    """(exponents, first-half exponents, second-half exponents, final state, final time) of
    a flow over n_steps RK4 steps of size h; exponents per time unit, the k leading ones."""
    lam, a, b, run = _spectrum("flow", rhs, s0, p, n_steps, h=h, t0=t0, k=k)
    return lam, a, b, run.s, run.t


def map_spectrum(step, s0, p, *, n_steps, k=None):
    """(exponents, first half, second half, final state) of a map, per iteration."""
    lam, a, b, run = _spectrum("map", step, s0, p, n_steps, k=k)
    return lam, a, b, run.s


def flow_trajectory(rhs, s0, p, *, h, m, n, t0=0.0):
    """(n samples every m steps of size h, final state, final time)."""
    return _flow_samples(rhs, np.asarray(s0, float).copy(), float(t0), float(h),
                         np.asarray(p, float), int(m), int(n))


def map_trajectory(step, s0, p, *, n):
    """(n iterates, final state)."""
    return _map_samples(step, np.asarray(s0, float).copy(), np.asarray(p, float), int(n))


def flow_advance(rhs, s0, p, *, h, n, t0=0.0):
    """State and time after n RK4 steps."""
    return _flow_run(rhs, np.asarray(s0, float).copy(), float(t0), float(h),
                     np.asarray(p, float), int(n))


def integrator_step(rhs, s0, p, *, period, scale, t0=0.0, start=200, tol=1e-6, max_halvings=4):
    """Largest RK4 step h = period / (start * 2^j) for which one `period` integrated with h and
    with h/2 agree to `tol` * `scale` (max norm). Returns (h, deviation)."""
    n = start
    for _ in range(max_halvings + 1):
        h = period / n
        a, _ = flow_advance(rhs, s0, p, h=h, n=n, t0=t0)
        b, _ = flow_advance(rhs, s0, p, h=h / 2, n=2 * n, t0=t0)
        dev = float(np.max(np.abs(a - b)))
        if np.all(np.isfinite(a)) and dev <= tol * scale:
            return h, dev
        n *= 2
    return h, dev


def reference_spectrum(system, *, start_periods=1000, max_periods=64000, rtol=0.02,
                       atol_per_period=2e-3, time_budget=150.0):
    """Converged reference spectrum of one corpus system (a `systems.System`).

    Returns a dict: exponents (per time unit or per iteration), the two halves' exponents,
    periods run, converged, the Kaplan-Yorke dimension and the seconds it took. The run starts
    on the attractor (`system.state`, from `System.prepare`) and is continued (doubled) until
    the two halves' largest exponents agree (see the module docstring), up to max_periods mean
    periods (maps: iterations x 1000) or until the next doubling would exceed `time_budget`
    seconds; then converged is False.
    """
    import time

    if system.state is None:
        system.prepare()
    flow = system.kind == "flow"
    unit = system.step if flow else 1.0
    chunk = int(round(system.steps_per_period)) if flow else 1000  # steps per "period"
    run = _Tangent(system.kind, system.rhs, system.state, system.p, h=unit, t0=system.time)
    t_start = time.perf_counter()
    sums = [run.advance(chunk * start_periods // 2), run.advance(chunk * start_periods // 2)]
    periods = start_periods
    while True:
        total = sums[0] + sums[1]
        steps_half = chunk * periods // 2
        lam = total / (2 * steps_half * unit)
        a, b = sums[0] / (steps_half * unit), sums[1] / (steps_half * unit)
        tol = max(rtol * abs(lam[0]), atol_per_period / (system.mean_period if flow else 1.0))
        converged = bool(abs(a[0] - b[0]) <= tol)
        elapsed = time.perf_counter() - t_start
        if converged or 2 * periods > max_periods or 2 * elapsed > time_budget:
            break
        # double: the new second half is as long as the whole run so far
        sums = [total, run.advance(2 * steps_half)]
        periods *= 2
    per_period = lam[0] * (system.mean_period if flow else 1.0)
    return dict(name=system.name, kind=system.kind, exponents=lam.tolist(),
                first_half=a.tolist(), second_half=b.tolist(), periods=int(periods),
                lambda_per_period=float(per_period), converged=converged,
                kaplan_yorke=kaplan_yorke(lam), seconds=round(elapsed, 2))

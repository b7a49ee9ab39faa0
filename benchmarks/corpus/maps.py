"""Chaotic maps of the corpus (not from dysts): the classical two-dimensional and one-dimensional
maps whose exponents are tabulated in J. C. Sprott, *Chaos and Time-Series Analysis* (Oxford
University Press, 2003), Appendix A, at the parameters given there.

Each map is a numba function ``step(s, t, p) -> new state`` (t is unused; the signature is the
flows' so that one set of kernels serves both). `MAPS` lists them with their parameters, an
initial condition in the basin of the attractor, and the source.
"""
from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def henon(s, t, p):
    out = np.empty(2)
    out[0] = 1.0 - p[0] * s[0] * s[0] + s[1]
    out[1] = p[1] * s[0]
    return out


@njit(cache=True)
def lozi(s, t, p):
    out = np.empty(2)
    out[0] = 1.0 - p[0] * abs(s[0]) + s[1]
    out[1] = p[1] * s[0]
    return out


@njit(cache=True)
def ikeda(s, t, p):
    # z -> 1 + mu z exp(i (0.4 - 6 / (1 + |z|^2)))
    x, y = s[0], s[1]
    phi = 0.4 - 6.0 / (1.0 + x * x + y * y)
    out = np.empty(2)
    out[0] = 1.0 + p[0] * (x * np.cos(phi) - y * np.sin(phi))
    out[1] = p[0] * (x * np.sin(phi) + y * np.cos(phi))
    return out


@njit(cache=True)
def tinkerbell(s, t, p):
    x, y = s[0], s[1]
    out = np.empty(2)
    out[0] = x * x - y * y + p[0] * x + p[1] * y
    out[1] = 2.0 * x * y + p[2] * x + p[3] * y
    return out


@njit(cache=True)
def duffing_map(s, t, p):
    # Holmes' two-dimensional Duffing map
    x, y = s[0], s[1]
    out = np.empty(2)
    out[0] = y
    out[1] = -p[1] * x + p[0] * y - y * y * y
    return out


@njit(cache=True)
def burgers(s, t, p):
    x, y = s[0], s[1]
    out = np.empty(2)
    out[0] = p[0] * x - y * y
    out[1] = p[1] * y + x * y
    return out


@njit(cache=True)
def delayed_logistic(s, t, p):
    out = np.empty(2)
    out[0] = p[0] * s[0] * (1.0 - s[1])
    out[1] = s[0]
    return out


@njit(cache=True)
def logistic(s, t, p):
    out = np.empty(1)
    out[0] = p[0] * s[0] * (1.0 - s[0])
    return out


@njit(cache=True)
def sine_map(s, t, p):
    out = np.empty(1)
    out[0] = p[0] * np.sin(np.pi * s[0])
    return out


@njit(cache=True)
def tent(s, t, p):
    out = np.empty(1)
    out[0] = p[0] * min(s[0], 1.0 - s[0])
    return out


MAPS = (
    dict(name="Henon", rhs=henon, params=(("a", 1.4), ("b", 0.3)), x0=(0.1, 0.1),
         citation="Hénon (1976), Commun. Math. Phys. 50, 69"),
    dict(name="Lozi", rhs=lozi, params=(("a", 1.7), ("b", 0.5)), x0=(0.1, 0.1),
         citation="Lozi (1978), J. Phys. Colloq. 39, C5-9"),
    dict(name="Ikeda", rhs=ikeda, params=(("mu", 0.9),), x0=(0.1, 0.1),
         citation="Ikeda (1979), Opt. Commun. 30, 257; Hammel, Jones & Moloney (1985)"),
    dict(name="Tinkerbell", rhs=tinkerbell,
         params=(("a", 0.9), ("b", -0.6013), ("c", 2.0), ("d", 0.5)), x0=(-0.72, -0.64),
         citation="Nusse & Yorke (1994), Dynamics: Numerical Explorations"),
    dict(name="DuffingMap", rhs=duffing_map, params=(("a", 2.75), ("b", 0.2)), x0=(0.1, 0.1),
         citation="Holmes (1979), Phil. Trans. R. Soc. A 292, 419"),
    dict(name="Burgers", rhs=burgers, params=(("a", 0.75), ("b", 1.75)), x0=(-0.1, 0.1),
         citation="Whitehead & MacDonald (1984), Physica D 13, 401"),
    dict(name="DelayedLogistic", rhs=delayed_logistic, params=(("a", 2.27),), x0=(0.5, 0.6),
         citation="Aronson, Chory, Hall & McGehee (1982), Commun. Math. Phys. 83, 303"),
    dict(name="Logistic", rhs=logistic, params=(("r", 4.0),), x0=(0.3,),
         citation="May (1976), Nature 261, 459; analytic exponent ln 2 at r = 4"),
    dict(name="Logistic39", rhs=logistic, params=(("r", 3.9),), x0=(0.3,),
         citation="May (1976), Nature 261, 459"),
    dict(name="SineMap", rhs=sine_map, params=(("a", 1.0),), x0=(0.3,),
         citation="Strogatz (1994), Nonlinear Dynamics and Chaos, 10.5"),
    dict(name="Tent", rhs=tent, params=(("mu", 1.99),), x0=(0.3,),
         citation="slope 1.99 (slope 2 collapses to 0 in binary floating point); analytic exponent ln 1.99"),
)

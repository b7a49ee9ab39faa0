"""Vector fields of 64 published chaotic flows.

The equations and parameter values are those collected in dysts:
W. Gilpin, "Chaos as an interpretable benchmark for forecasting and
data-driven modelling", NeurIPS Datasets and Benchmarks Track, 2021.
Only the systems at the even positions (0, 2, 4, ...) of the alphabetically
sorted dysts flow names are included here; the odd positions are held out
for independent checking.

Calling convention
------------------
Every system is a numba-compiled function ``f(s, t, p)`` where

* ``s`` is a float64 1-D array holding the state, in dysts' variable order;
* ``t`` is the time (a float); it is accepted by every function so that all
  share one signature, but none of the systems below reads it directly
  (forced systems carry their phase as an extra state variable);
* ``p`` is a float64 1-D array of parameters, in the order given by the
  ``params`` field of the system's entry in ``FLOWS`` (alphabetical by
  parameter name, which is the order dysts uses; array-valued dysts
  parameters are flattened into scalars named ``name_i`` / ``name_i_j``,
  row-major).

The function returns a new float64 array with the time derivatives.

``FLOWS`` is a tuple of dicts, one per system, in alphabetical order, with
keys ``name``, ``rhs``, ``params`` ((name, value) pairs), ``x0`` (initial
condition from dysts), ``citation`` and ``nonautonomous`` (the dysts flag;
for those systems the forcing phase is one of the state variables).

Example::

    entry = FLOWS[0]
    p = np.array([v for _, v in entry["params"]], dtype=float)
    ds = entry["rhs"](np.array(entry["x0"], dtype=float), 0.0, p)
"""

import numpy as np
from numba import njit


# --------------------------------------------------------------------------
# small helpers used by more than one line of a vector field
# --------------------------------------------------------------------------


@njit(cache=True)
def _sigmoid(u):
    """Logistic function 1 / (1 + exp(-u))."""
    return 1.0 / (1.0 + np.exp(-u))


@njit(cache=True)
def _cnn_output(u):
    """Piecewise-linear saturation 0.5 (|u + 1| - |u - 1|)."""
    return 0.5 * (np.abs(u + 1.0) - np.abs(u - 1.0))


@njit(cache=True)
def _chua_multiscroll(u, m, c):
    """Multi-segment Chua nonlinearity with slopes m[0..5], breakpoints c[1..5]."""
    acc = m[5] * u
    for i in range(1, 6):
        acc += 0.5 * (m[i - 1] - m[i]) * (np.abs(u + c[i]) - np.abs(u - c[i]))
    return acc


@njit(cache=True)
def _rotlet_velocity(r, theta, a, b, bc):
    """Polar velocity (v_r, v_theta) of a rotlet at distance b from the centre
    of a disc of radius a (bc selects the boundary condition)."""
    ct = np.cos(theta)
    kappa = a**2 + (b**2 * r**2) / a**2 - 2.0 * b * r * ct
    gamma = (1.0 - r**2 / a**2) * (a**2 - (b**2 * r**2) / a**2)
    iota = (b**2 * r) / a**2 - b * ct
    zeta = b**2 + r**2 - 2.0 * b * r * ct
    nu = a**2 + b**2 - (2.0 * b**2 * r**2) / a**2
    v_r = b * np.sin(theta) * (-bc * (gamma / kappa**2) - 1.0 / kappa + 1.0 / zeta)
    v_th = (
        bc * (gamma * iota) / kappa**2
        + bc * r * nu / (a**2 * kappa)
        + iota / kappa
        - (r - b * ct) / zeta
    )
    return v_r, v_th


@njit(cache=True)
def _blink_weight(phase, tau):
    """Smoothed square wave switching between the two rotlets (stiffness 20)."""
    return 0.5 + 0.5 * np.tanh(tau * 20.0 * np.sin(2.0 * np.pi * phase / tau))


# --------------------------------------------------------------------------
# vector fields
# --------------------------------------------------------------------------


@njit(cache=True)
def aizawa(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c, d, e, f = p[0], p[1], p[2], p[3], p[4], p[5]
    out = np.empty(3)
    out[0] = x * z - b * x - d * y
    out[1] = d * x + y * z - b * y
    out[2] = (
        c + a * z - z**3 / 3.0 - x**2 - y**2
        - e * z * x**2 - e * z * y**2 + f * z * x**3
    )
    return out


@njit(cache=True)
def arneodo(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c, d = p[0], p[1], p[2], p[3]
    out = np.empty(3)
    out[0] = y
    out[1] = z
    out[2] = -a * x - b * y - c * z + d * x**3
    return out


@njit(cache=True)
def arnold_web(s, t, p):
    # state (p1, p2, x1, x2, z); z is the phase of the slow modulation
    p1, p2, x1, x2, z = s[0], s[1], s[2], s[3], s[4]
    mu, w = p[0], p[1]
    den = 4.0 + np.cos(z) + np.cos(x1) + np.cos(x2)
    out = np.empty(5)
    out[0] = -mu * np.sin(x1) / den**2
    out[1] = -mu * np.sin(x2) / den**2
    out[2] = p1
    out[3] = p2
    out[4] = w
    return out


@njit(cache=True)
def beer_rnn(s, t, p):
    # continuous-time RNN: dx_i/dt = (-x_i + sum_j w_ij sigma(x_j + theta_j)) / tau_i
    # p = tau_0..2, theta_0..2, w_0_0..w_2_2 (row-major)
    out = np.empty(3)
    act = np.empty(3)
    for j in range(3):
        act[j] = _sigmoid(s[j] + p[3 + j])
    for i in range(3):
        drive = 0.0
        for j in range(3):
            drive += p[6 + 3 * i + j] * act[j]
        out[i] = (-s[i] + drive) / p[i]
    return out


@njit(cache=True)
def bickley_jet(s, t, p):
    # state order as in dysts: (y, x, z), z the time-like phase
    y, x, z = s[0], s[1], s[2]
    ell = p[0]
    omega = p[7]
    u = p[11]
    sech2 = (1.0 / np.cosh(y / ell)) ** 2
    cos_sum = 0.0
    sin_sum = 0.0
    for i in range(3):
        eps_i = p[1 + i]
        k_i = p[4 + i]
        sig_i = p[8 + i]
        phase = k_i * (x - z * sig_i)
        cos_sum += np.cos(phase) * eps_i
        sin_sum += eps_i * k_i * np.sin(phase)
    out = np.empty(3)
    out[0] = ell * u * sech2 * sin_sum
    out[1] = u * sech2 * (-1.0 - 2.0 * cos_sum * np.tanh(y / ell))
    out[2] = omega
    return out


@njit(cache=True)
def blinking_rotlet(s, t, p):
    # state (r, theta, phase); the switching protocol is driven by the phase
    r, theta, phase = s[0], s[1], s[2]
    a, b, bc, sigma, tau = p[0], p[1], p[2], p[3], p[4]
    wgt = _blink_weight(phase, tau)
    vr1, vt1 = _rotlet_velocity(r, theta, a, b, bc)
    vr2, vt2 = _rotlet_velocity(r, theta, a, -b, bc)
    out = np.empty(3)
    out[0] = sigma * (wgt * vr1 + (1.0 - wgt) * vr2)
    out[1] = sigma * ((wgt * vt1 + (1.0 - wgt) * vt2) / r)
    out[2] = 1.0
    return out


@njit(cache=True)
def bouali(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, bb, c, g, m, y0 = p[0], p[1], p[2], p[3], p[4], p[5], p[6]
    out = np.empty(3)
    out[0] = a * y0 * x - a * x * y - b * z
    out[1] = -g * y + g * y * x**2
    out[2] = -1.5 * m * x + m * bb * x * z - c * z
    return out


@njit(cache=True)
def burke_shaw(s, t, p):
    x, y, z = s[0], s[1], s[2]
    e, n = p[0], p[1]
    out = np.empty(3)
    out[0] = -n * x - n * y
    out[1] = y - n * x * z
    out[2] = n * x * y + e
    return out


@njit(cache=True)
def ca_two_plus_quasiperiodic(s, t, p):
    # intracellular calcium model, state (z, y, a)
    z, y, a = s[0], s[1], s[2]
    K2, K5, Ka, Kd, Ky, Kz = p[0], p[1], p[2], p[3], p[4], p[5]
    V0, V1, V4, Vm2, Vm3, Vm5 = p[6], p[7], p[8], p[9], p[10], p[11]
    beta, eps, k, kf, m, n, pe = p[12], p[13], p[14], p[15], p[16], p[17], p[18]
    v_in = V0 + V1 * beta
    v2 = Vm2 * z**2 / (K2**2 + z**2)
    v3 = (
        (Vm3 * z**m / (Kz**m + z**m))
        * (y**2 / (Ky**2 + y**2))
        * (a**4 / (Ka**4 + a**4))
    )
    v5 = Vm5 * (a**pe / (K5**pe + a**pe)) * (z**n / (Kd**n + z**n))
    out = np.empty(3)
    out[0] = v_in - v2 + v3 + kf * y - k * z
    out[1] = v2 - v3 - kf * y
    out[2] = beta * V4 - v5 - eps * a
    return out


@njit(cache=True)
def cellular_neural_network(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c, d = p[0], p[1], p[2], p[3]
    fx, fy, fz = _cnn_output(x), _cnn_output(y), _cnn_output(z)
    out = np.empty(3)
    out[0] = -x + d * fx - b * fy - b * fz
    out[1] = -y - b * fx + c * fy - a * fz
    out[2] = -z - b * fx + a * fy + fz
    return out


@njit(cache=True)
def chen_lee(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c = p[0], p[1], p[2]
    out = np.empty(3)
    out[0] = a * x - y * z
    out[1] = b * y + x * z
    out[2] = c * z + (1.0 / 3.0) * x * y
    return out


@njit(cache=True)
def circadian_rhythm(s, t, p):
    # state (m, fc, fs, fn, th); th is the phase of the light forcing
    m, fc, fs, fn, th = s[0], s[1], s[2], s[3], s[4]
    Ki, k, k1, k2, kd, kdn, km, ks = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    n, ps, vc, vd, vdn, vm, vmax, vmin = (
        p[8], p[9], p[10], p[11], p[12], p[13], p[14], p[15]
    )
    vs = vc * ((0.5 + 0.5 * np.cos(th)) + vmin) * (vmax - vmin)
    out = np.empty(5)
    out[0] = vs * Ki**n / (Ki**n + fn**n) - vm * m / (km + m)
    out[1] = ks * m - k1 * fc + k2 * fn - k * fc
    out[2] = k * fc - vd * fs / (kd + fs)
    out[3] = k1 * fc - k2 * fn - vdn * fn / (kdn + fn)
    out[4] = 2.0 * np.pi / ps
    return out


@njit(cache=True)
def colpitts(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c, d, e = p[0], p[1], p[2], p[3], p[4]
    u = z - (e - 1.0)
    # f(u) = -u (1 - H(u)) with H the Heaviside step, H(0) = 0
    if u > 0.0:
        fz = 0.0
    else:
        fz = -u
    out = np.empty(3)
    out[0] = y - a * fz
    out[1] = c - x - b * y - z
    out[2] = y - d * z
    return out


@njit(cache=True)
def dadras(s, t, p):
    x, y, z = s[0], s[1], s[2]
    c, e, o, pp, r = p[0], p[1], p[2], p[3], p[4]
    out = np.empty(3)
    out[0] = y - pp * x + o * y * z
    out[1] = r * y - x * z + z
    out[2] = c * x * y - e * z
    return out


@njit(cache=True)
def double_gyre(s, t, p):
    # state (x, y, z); z is the forcing phase
    x, y, z = s[0], s[1], s[2]
    alpha, eps, omega = p[0], p[1], p[2]
    a = eps * np.sin(z)
    b = 1.0 - 2.0 * eps * np.sin(z)
    f = a * x**2 + b * x
    out = np.empty(3)
    out[0] = -alpha * np.pi * np.sin(np.pi * f) * np.cos(np.pi * y)
    out[1] = alpha * np.pi * np.cos(np.pi * f) * np.sin(np.pi * y) * (2.0 * a * x + b)
    out[2] = omega
    return out


@njit(cache=True)
def duffing(s, t, p):
    x, y, z = s[0], s[1], s[2]
    alpha, beta, delta, gamma, omega = p[0], p[1], p[2], p[3], p[4]
    out = np.empty(3)
    out[0] = y
    out[1] = -delta * y - beta * x - alpha * x**3 + gamma * np.cos(z)
    out[2] = omega
    return out


@njit(cache=True)
def finance(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c = p[0], p[1], p[2]
    out = np.empty(3)
    out[0] = (1.0 / b - a) * x + z + x * y
    out[1] = -b * y - x**2
    out[2] = -x - c * z
    return out


@njit(cache=True)
def forced_brusselator(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, f, w = p[0], p[1], p[2], p[3]
    out = np.empty(3)
    out[0] = a + x**2 * y - (b + 1.0) * x + f * np.cos(z)
    out[1] = b * x - x**2 * y
    out[2] = w
    return out


@njit(cache=True)
def forced_van_der_pol(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, mu, w = p[0], p[1], p[2]
    out = np.empty(3)
    out[0] = y
    out[1] = mu * (1.0 - x**2) * y - x + a * np.sin(z)
    out[2] = w
    return out


@njit(cache=True)
def glycolytic_oscillation(s, t, p):
    a, b, c = s[0], s[1], s[2]
    d, k, l1, l2, nu, q1, q2, s1, s2 = (
        p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7], p[8]
    )
    phi = (a * (1.0 + a) * (1.0 + b) ** 2) / (l1 + (1.0 + a) ** 2 * (1.0 + b) ** 2)
    eta = b * (1.0 + d * b) * (1.0 + c) ** 2 / (l2 + (1.0 + d * b) ** 2 * (1.0 + c) ** 2)
    out = np.empty(3)
    out[0] = nu - s1 * phi
    out[1] = q1 * s1 * phi - s2 * eta
    out[2] = q2 * s2 * eta - k * c
    return out


@njit(cache=True)
def hadley(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, f, g = p[0], p[1], p[2], p[3]
    out = np.empty(3)
    out[0] = -(y**2) - z**2 - a * x + a * f
    out[1] = x * y - b * x * z - y + g
    out[2] = b * x * y + x * z - z
    return out


@njit(cache=True)
def hastings_powell(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a1, a2, b1, b2, d1, d2 = p[0], p[1], p[2], p[3], p[4], p[5]
    g1 = y * a1 * x / (1.0 + b1 * x)
    g2 = z * a2 * y / (1.0 + b2 * y)
    out = np.empty(3)
    out[0] = x * (1.0 - x) - g1
    out[1] = g1 - g2 - d1 * y
    out[2] = g2 - d2 * z
    return out


@njit(cache=True)
def hindmarsh_rose(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c, d, sg, tx, tz = p[0], p[1], p[2], p[3], p[4], p[5], p[6]
    out = np.empty(3)
    out[0] = -x + 1.0 / tx * y - a / tx * x**3 + b / tx * x**2 + 1.0 / tx * z
    out[1] = -a * x**3 - (d - b) * x**2 + z
    out[2] = -sg / tz * x - 1.0 / tz * z + c / tz
    return out


@njit(cache=True)
def hyper_bao(s, t, p):
    x, y, z, w = s[0], s[1], s[2], s[3]
    a, b, c, d, e = p[0], p[1], p[2], p[3], p[4]
    out = np.empty(4)
    out[0] = a * y - a * x + w
    out[1] = c * y - x * z
    out[2] = x * y - b * z
    out[3] = e * x + d * y * z
    return out


@njit(cache=True)
def hyper_jha(s, t, p):
    x, y, z, w = s[0], s[1], s[2], s[3]
    a, b, c, d = p[0], p[1], p[2], p[3]
    out = np.empty(4)
    out[0] = a * y - a * x + w
    out[1] = -x * z + b * x - y
    out[2] = x * y - c * z
    out[3] = -x * z + d * w
    return out


@njit(cache=True)
def hyper_lu(s, t, p):
    x, y, z, w = s[0], s[1], s[2], s[3]
    a, b, c, d = p[0], p[1], p[2], p[3]
    out = np.empty(4)
    out[0] = a * y - a * x + w
    out[1] = -x * z + c * y
    out[2] = x * y - b * z
    out[3] = d * w + x * z
    return out


@njit(cache=True)
def hyper_qi(s, t, p):
    x, y, z, w = s[0], s[1], s[2], s[3]
    a, b, c, d, e, f = p[0], p[1], p[2], p[3], p[4], p[5]
    out = np.empty(4)
    out[0] = a * y - a * x + y * z
    out[1] = b * x + b * y - x * z
    out[2] = -c * z - e * w + x * y
    out[3] = -d * w + f * z + x * y
    return out


@njit(cache=True)
def hyper_wang(s, t, p):
    x, y, z, w = s[0], s[1], s[2], s[3]
    a, b, c, d, e = p[0], p[1], p[2], p[3], p[4]
    out = np.empty(4)
    out[0] = a * y - a * x
    out[1] = -x * z + b * x + w
    out[2] = -c * z + e * x**2
    out[3] = -d * x
    return out


@njit(cache=True)
def hyper_yan(s, t, p):
    x, y, z, w = s[0], s[1], s[2], s[3]
    a, b, c, d = p[0], p[1], p[2], p[3]
    out = np.empty(4)
    out[0] = a * y - a * x
    out[1] = (c - a) * x - x * z + c * y
    out[2] = -b * z + x * y - y * z + x * z - w
    out[3] = -d * w + y * z - x * z
    return out


@njit(cache=True)
def isothermal_chemical(s, t, p):
    al, be, ga = s[0], s[1], s[2]
    delta, kappa, mu, sigma = p[0], p[1], p[2], p[3]
    out = np.empty(3)
    out[0] = mu * (kappa + ga) - al * be**2 - al
    out[1] = (al * be**2 + al - be) / sigma
    out[2] = (be - ga) / delta
    return out


@njit(cache=True)
def jerk_circuit(s, t, p):
    x, y, z = s[0], s[1], s[2]
    eps, y0 = p[0], p[1]
    out = np.empty(3)
    out[0] = y
    out[1] = z
    out[2] = -z - x - eps * (np.exp(y / y0) - 1.0)
    return out


@njit(cache=True)
def laser(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c, d, h, k = p[0], p[1], p[2], p[3], p[4], p[5]
    out = np.empty(3)
    out[0] = a * y - a * x + b * y * z**2
    out[1] = c * x + d * x * z**2
    out[2] = h * z + k * x**2
    return out


@njit(cache=True)
def liu_chen(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c, h, pp, q, r, sg = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    out = np.empty(3)
    out[0] = a * x + h * y + sg * y * z
    out[1] = -b * y - pp * x + q * x * z
    out[2] = c * z - r * x * y
    return out


@njit(cache=True)
def lorenz84(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, f, g = p[0], p[1], p[2], p[3]
    out = np.empty(3)
    out[0] = -a * x - y**2 - z**2 + a * f
    out[1] = -y + x * y - b * x * z + g
    out[2] = -z + b * x * y + x * z
    return out


@njit(cache=True)
def lorenz_bounded(s, t, p):
    # Lorenz system with a confining polynomial term of radius r
    x, y, z = s[0], s[1], s[2]
    beta, r, rho, sigma = p[0], p[1], p[2], p[3]
    r2 = r**2
    out = np.empty(3)
    out[0] = (
        sigma * y - sigma * x
        - sigma / r2 * y * x**2 - sigma / r2 * y**3 - sigma / r2 * y * z**2
        + sigma / r2 * x**3 + sigma / r2 * x * y**2 + sigma / r2 * x * z**2
    )
    out[1] = (
        rho * x - x * z - y
        - rho / r2 * x**3 - rho / r2 * x * y**2 - rho / r2 * x * z**2
        + 1.0 / r2 * z * x**3 + 1.0 / r2 * x * z * y**2 + 1.0 / r2 * x * z**3
        + 1.0 / r2 * y * x**2 + 1.0 / r2 * y**3 + 1.0 / r2 * y * z**2
    )
    out[2] = (
        x * y - beta * z
        - 1.0 / r2 * y * x**3 - 1.0 / r2 * x * y**3 - 1.0 / r2 * x * y * z**2
        + beta / r2 * z * x**2 + beta / r2 * z * y**2 + beta / r2 * z**3
    )
    return out


@njit(cache=True)
def lorenz_stenflo(s, t, p):
    x, y, z, w = s[0], s[1], s[2], s[3]
    a, b, c, d = p[0], p[1], p[2], p[3]
    out = np.empty(4)
    out[0] = a * y - a * x + d * w
    out[1] = c * x - x * z - y
    out[2] = x * y - b * z
    out[3] = -x - a * w
    return out


@njit(cache=True)
def lu_chen_cheng(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c = p[0], p[1], p[2]
    out = np.empty(3)
    out[0] = -(a * b) / (a + b) * x - y * z + c
    out[1] = a * y + x * z
    out[2] = b * z + x * y
    return out


@njit(cache=True)
def multi_chua(s, t, p):
    # p = a, b, c_0..c_5 (breakpoints; c_0 unused), m_0..m_5 (slopes)
    x, y, z = s[0], s[1], s[2]
    a, b = p[0], p[1]
    c = p[2:8]
    m = p[8:14]
    out = np.empty(3)
    out[0] = a * (y - _chua_multiscroll(x, m, c))
    out[1] = x - y + z
    out[2] = -b * y
    return out


@njit(cache=True)
def nose_hoover(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a = p[0]
    out = np.empty(3)
    out[0] = y
    out[1] = -x + y * z
    out[2] = a - y**2
    return out


@njit(cache=True)
def oscillating_flow(s, t, p):
    # state (x, y, z); z is the phase of the lateral oscillation
    x, y, z = s[0], s[1], s[2]
    b, k, omega, u = p[0], p[1], p[2], p[3]
    f = x + b * np.sin(z)
    out = np.empty(3)
    out[0] = u * np.cos(k * y) * np.sin(k * f)
    out[1] = -u * np.sin(k * y) * np.cos(k * f)
    out[2] = omega
    return out


@njit(cache=True)
def pehlivan_wei(s, t, p):
    x, y, z = s[0], s[1], s[2]
    out = np.empty(3)
    out[0] = y - y * z
    out[1] = y + y * z - 2.0 * x
    out[2] = 2.0 - x * y - y**2
    return out


@njit(cache=True)
def qi(s, t, p):
    x, y, z, w = s[0], s[1], s[2], s[3]
    a, b, c, d = p[0], p[1], p[2], p[3]
    out = np.empty(4)
    out[0] = a * y - a * x + y * z * w
    out[1] = b * x + b * y - x * z * w
    out[2] = -c * z + x * y * w
    out[3] = -d * w + x * y * z
    return out


@njit(cache=True)
def rabinovich_fabrikant(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, g = p[0], p[1]
    out = np.empty(3)
    out[0] = y * z - y + y * x**2 + g * x
    out[1] = 3.0 * x * z + x - x**3 + g * y
    out[2] = -2.0 * a * z - 2.0 * x * y * z
    return out


@njit(cache=True)
def rikitake_dynamo(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, mu = p[0], p[1]
    out = np.empty(3)
    out[0] = -mu * x + y * z
    out[1] = -mu * y - a * x + x * z
    out[2] = 1.0 - x * y
    return out


@njit(cache=True)
def rucklidge(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b = p[0], p[1]
    out = np.empty(3)
    out[0] = -a * x + b * y - y * z
    out[1] = x
    out[2] = -z + y**2
    return out


@njit(cache=True)
def salton_sea(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, d, k, lam, m, mu, r, th = p[0], p[1], p[2], p[3], p[4], p[5], p[6], p[7]
    out = np.empty(3)
    out[0] = r * x * (1.0 - (x + y) / k) - lam * x * y
    out[1] = lam * x * y - m * y * z / (y + a) - mu * y
    out[2] = th * y * z / (y + a) - d * z
    return out


@njit(cache=True)
def sprott_a(s, t, p):
    x, y, z = s[0], s[1], s[2]
    out = np.empty(3)
    out[0] = y
    out[1] = -x + y * z
    out[2] = 1.0 - y**2
    return out


@njit(cache=True)
def sprott_c(s, t, p):
    x, y, z = s[0], s[1], s[2]
    out = np.empty(3)
    out[0] = y * z
    out[1] = x - y
    out[2] = 1.0 - x**2
    return out


@njit(cache=True)
def sprott_f(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a = p[0]
    out = np.empty(3)
    out[0] = y + z
    out[1] = -x + a * y
    out[2] = x**2 - z
    return out


@njit(cache=True)
def sprott_h(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a = p[0]
    out = np.empty(3)
    out[0] = -y + z**2
    out[1] = x + a * y
    out[2] = x - z
    return out


@njit(cache=True)
def sprott_j(s, t, p):
    x, y, z = s[0], s[1], s[2]
    out = np.empty(3)
    out[0] = 2.0 * z
    out[1] = -2.0 * y + z
    out[2] = -x + y + y**2
    return out


@njit(cache=True)
def sprott_k(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a = p[0]
    out = np.empty(3)
    out[0] = x * y - z
    out[1] = x - y
    out[2] = x + a * z
    return out


@njit(cache=True)
def sprott_m(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a = p[0]
    out = np.empty(3)
    out[0] = -z
    out[1] = -(x**2) - y
    out[2] = a + a * x + y
    return out


@njit(cache=True)
def sprott_n(s, t, p):
    x, y, z = s[0], s[1], s[2]
    out = np.empty(3)
    out[0] = -2.0 * y
    out[1] = x + z**2
    out[2] = 1.0 + y - 2.0 * z
    return out


@njit(cache=True)
def sprott_p(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a = p[0]
    out = np.empty(3)
    out[0] = a * y + z
    out[1] = -x + y**2
    out[2] = x + y
    return out


@njit(cache=True)
def sprott_r(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b = p[0], p[1]
    out = np.empty(3)
    out[0] = a - y
    out[1] = b + z
    out[2] = x * y - z
    return out


@njit(cache=True)
def sprott_torus(s, t, p):
    x, y, z = s[0], s[1], s[2]
    out = np.empty(3)
    out[0] = y + 2.0 * x * y + x * z
    out[1] = 1.0 - 2.0 * x**2 + y * z
    out[2] = x - x**2 - y**2
    return out


@njit(cache=True)
def swinging_atwood(s, t, p):
    # state (r, theta, p_r, p_theta); gravity fixed at g = 9.82 as in dysts
    r, th, pr, pth = s[0], s[1], s[2], s[3]
    m1, m2 = p[0], p[1]
    g = 9.82
    out = np.empty(4)
    out[0] = pr / (m1 + m2)
    out[1] = pth / (m1 * r**2)
    out[2] = pth**2 / (m1 * r**3) - m2 * g + m1 * g * np.cos(th)
    out[3] = -m1 * g * r * np.sin(th)
    return out


@njit(cache=True)
def thomas_labyrinth(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b = p[0], p[1]
    out = np.empty(3)
    out[0] = -a * x + b * np.sin(y)
    out[1] = -a * y + b * np.sin(z)
    out[2] = -a * z + b * np.sin(x)
    return out


@njit(cache=True)
def tsucs2(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, c, d, eps, f, k = p[0], p[1], p[2], p[3], p[4], p[5]
    out = np.empty(3)
    out[0] = a * y - a * x + d * x * z
    out[1] = k * x + f * y - x * z
    out[2] = c * z + x * y - eps * x**2
    return out


@njit(cache=True)
def vallis_el_nino(s, t, p):
    x, y, z = s[0], s[1], s[2]
    b, c, pp = p[0], p[1], p[2]
    out = np.empty(3)
    out[0] = b * y - c * x - c * pp
    out[1] = -y + x * z
    out[2] = -z - x * y + 1.0
    return out


@njit(cache=True)
def wang_sun(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, d, e, f, q = p[0], p[1], p[2], p[3], p[4], p[5]
    out = np.empty(3)
    out[0] = a * x + q * y * z
    out[1] = b * x + d * y - x * z
    out[2] = e * z + f * x * y
    return out


@njit(cache=True)
def yu_wang(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c, d = p[0], p[1], p[2], p[3]
    out = np.empty(3)
    out[0] = a * (y - x)
    out[1] = b * x - c * x * z
    out[2] = np.exp(x * y) - d * z
    return out


@njit(cache=True)
def zhou_chen(s, t, p):
    x, y, z = s[0], s[1], s[2]
    a, b, c, d, e = p[0], p[1], p[2], p[3], p[4]
    out = np.empty(3)
    out[0] = a * x + b * y + y * z
    out[1] = c * y - x * z + d * y * z
    out[2] = e * z - x * y
    return out


# --------------------------------------------------------------------------
# registry
# --------------------------------------------------------------------------

FLOWS = (
    dict(
        name="Aizawa",
        rhs=aizawa,
        params=(
            ("a", 0.95),
            ("b", 0.7),
            ("c", 0.6),
            ("d", 3.5),
            ("e", 0.25),
            ("f", 0.1),
        ),
        x0=(-0.78450179, -0.62887672, -0.17620268),
        citation="Aizawa & Uezu (1982), Prog. Theor. Phys. 67, 982; see also Langford (1984)",
        nonautonomous=False,
    ),
    dict(
        name="Arneodo",
        rhs=arneodo,
        params=(("a", -5.5), ("b", 4.5), ("c", 1.0), ("d", -1.0)),
        x0=(-2.7515698, 0.19079818, 3.4703629),
        citation="Arneodo, Coullet & Tresser (1980), Phys. Lett. A 79, 259",
        nonautonomous=False,
    ),
    dict(
        name="ArnoldWeb",
        rhs=arnold_web,
        params=(("mu", 0.01), ("w", 1.0)),
        x0=(0.10469507, 0.0892929984, 11025.3686, 6055.32273, 0.1),
        citation="Froeschle, Guzzo & Lega (2000), Science 289",
        nonautonomous=True,
    ),
    # tau, theta (3 each) and the 3x3 weight matrix w (row-major) flattened
    dict(
        name="BeerRNN",
        rhs=beer_rnn,
        params=(
            ("tau_0", 1.0),
            ("tau_1", 2.5),
            ("tau_2", 1.0),
            ("theta_0", -4.108),
            ("theta_1", -2.787),
            ("theta_2", -1.114),
            ("w_0_0", 5.422),
            ("w_0_1", -0.018),
            ("w_0_2", 2.75),
            ("w_1_0", -0.24),
            ("w_1_1", 4.59),
            ("w_1_2", 1.21),
            ("w_2_0", 0.535),
            ("w_2_1", -2.25),
            ("w_2_2", 3.885),
        ),
        x0=(1.5014532, 2.3742845, 0.65819415),
        citation="Beer (1995), Adaptive Behavior 3(4)",
        nonautonomous=False,
    ),
    # eps, k, sigma are length-3 arrays in dysts, flattened
    dict(
        name="BickleyJet",
        rhs=bickley_jet,
        params=(
            ("ell", 1.77),
            ("eps_0", 0.0075),
            ("eps_1", 0.15),
            ("eps_2", 0.3),
            ("k_0", 0.313922),
            ("k_1", 0.627845),
            ("k_2", 0.941767),
            ("omega", 1.0),
            ("sigma_0", 9.05854e-06),
            ("sigma_1", 1.28453e-05),
            ("sigma_2", 2.88863e-05),
            ("u", 6.266e-05),
        ),
        x0=(-0.4, 0.3, 0.0),
        citation="Hadjighasem, Karrasch, Teramoto & Haller (2016), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="BlinkingRotlet",
        rhs=blinking_rotlet,
        params=(
            ("a", 1.0),
            ("b", 0.5298833894399929),
            ("bc", 1.0),
            ("sigma", -1.0),
            ("tau", 3.0),
        ),
        x0=(-0.08541919, -0.05204435, 0.0),
        citation="Meleshko & Aref (1996), Phys. Fluids; see also Tallapragada & Sudarsanam (2019), Phys. Rev. E",
        nonautonomous=True,
    ),
    dict(
        name="Bouali",
        rhs=bouali,
        params=(
            ("a", 1.0),
            ("b", -0.3),
            ("bb", 1.0),
            ("c", 0.05),
            ("g", 1.0),
            ("m", 1.0),
            ("y0", 4.0),
        ),
        x0=(0.38673159, 3.0544196, -0.0067836194),
        citation="Bouali (1999), Int. J. Bifurcat. Chaos 9(4)",
        nonautonomous=False,
    ),
    dict(
        name="BurkeShaw",
        rhs=burke_shaw,
        params=(("e", 13.0), ("n", 10.0)),
        x0=(-0.79153188, 0.65244479, 0.22517831),
        citation="Shaw (1981), Z. Naturforsch.",
        nonautonomous=False,
    ),
    dict(
        name="CaTwoPlusQuasiperiodic",
        rhs=ca_two_plus_quasiperiodic,
        params=(
            ("K2", 0.1),
            ("K5", 0.3),
            ("Ka", 0.2),
            ("Kd", 0.5),
            ("Ky", 0.2),
            ("Kz", 0.5),
            ("V0", 2.0),
            ("V1", 2.0),
            ("V4", 5.0),
            ("Vm2", 6.0),
            ("Vm3", 20.0),
            ("Vm5", 30.0),
            ("beta", 0.51),
            ("eps", 0.1),
            ("k", 10.0),
            ("kf", 1.0),
            ("m", 2.0),
            ("n", 4.0),
            ("p", 2.0),
        ),
        x0=(0.26321067, 0.87886607, 0.3148781),
        citation="Houart, Dupont & Goldbeter (1999), Bull. Math. Biol.",
        nonautonomous=False,
    ),
    dict(
        name="CellularNeuralNetwork",
        rhs=cellular_neural_network,
        params=(("a", 4.4), ("b", 3.21), ("c", 1.1), ("d", 1.24)),
        x0=(-0.26574016, -0.36754928, -0.073094132),
        citation="Arena, Caponetto, Fortuna & Porto (1998), Int. J. Bifurcat. Chaos, 1527-1539",
        nonautonomous=False,
    ),
    dict(
        name="ChenLee",
        rhs=chen_lee,
        params=(("a", 5.0), ("b", -10.0), ("c", -0.38)),
        x0=(0.17177112, 0.10360479, 6.2553878),
        citation="Chen & Lee (2004), Chaos Solitons Fractals",
        nonautonomous=False,
    ),
    dict(
        name="CircadianRhythm",
        rhs=circadian_rhythm,
        params=(
            ("Ki", 1.0),
            ("k", 0.5),
            ("k1", 0.3),
            ("k2", 0.15),
            ("kd", 1.4),
            ("kdn", 0.4),
            ("km", 0.4),
            ("ks", 1.0),
            ("n", 4.0),
            ("ps", 24.0),
            ("vc", 2.5),
            ("vd", 6.0),
            ("vdn", 1.5),
            ("vm", 0.7),
            ("vmax", 4.7),
            ("vmin", 1.0),
        ),
        x0=(1.5401187, 5.3707921, 41.054266, 11.619073, 2004.0233),
        citation="Leloup, Gonze & Goldbeter (1999); Gonze, Leloup & Goldbeter (2000)",
        nonautonomous=True,
    ),
    dict(
        name="Colpitts",
        rhs=colpitts,
        params=(("a", 30.0), ("b", 0.8), ("c", 20.0), ("d", 0.08), ("e", 10.0)),
        x0=(8.9389043, 0.64637337, 8.7869304),
        citation="Kennedy (1994), IEEE Trans. Circuits Syst., 771-774; Li, Zhou & Yang, Chaos Solitons Fractals",
        nonautonomous=False,
    ),
    dict(
        name="Dadras",
        rhs=dadras,
        params=(("c", 2.0), ("e", 9.0), ("o", 2.7), ("p", 3.0), ("r", 1.7)),
        x0=(1.0284085, -3.5348655, -0.72081646),
        citation="Dadras & Momeni (2009), Phys. Lett. A",
        nonautonomous=False,
    ),
    dict(
        name="DoubleGyre",
        rhs=double_gyre,
        params=(("alpha", 0.1), ("eps", 0.1), ("omega", 0.62832)),
        x0=(1.5327241, 0.99802126, 3879.3323),
        citation="Shadden, Lekien & Marsden (2005), Physica D",
        nonautonomous=True,
    ),
    dict(
        name="Duffing",
        rhs=duffing,
        params=(
            ("alpha", 1.0),
            ("beta", -1.0),
            ("delta", 0.1),
            ("gamma", 0.35),
            ("omega", 1.4),
        ),
        x0=(-1.1635382, -0.5092374, 0.0),
        citation="Duffing (1918), Erzwungene Schwingungen, Vieweg, Braunschweig",
        nonautonomous=True,
    ),
    dict(
        name="Finance",
        rhs=finance,
        params=(("a", 0.001), ("b", 0.2), ("c", 1.1)),
        x0=(-0.51664739, -3.9568707, 0.0012893581),
        citation="Cai & Huang (2007), Int. J. Nonlinear Sci. 3",
        nonautonomous=False,
    ),
    dict(
        name="ForcedBrusselator",
        rhs=forced_brusselator,
        params=(("a", 0.4), ("b", 1.2), ("f", 0.05), ("w", 0.81)),
        x0=(0.40635464, 1.8192295, 6381.6484),
        citation="Prigogine (1980), From Being to Becoming, W.H. Freeman",
        nonautonomous=True,
    ),
    dict(
        name="ForcedVanDerPol",
        rhs=forced_van_der_pol,
        params=(("a", 1.2), ("mu", 8.53), ("w", 0.63)),
        x0=(-1.520504, 0.19640249, 687.39073),
        citation="van der Pol (1920), Radio Review 1",
        nonautonomous=True,
    ),
    dict(
        name="GlycolyticOscillation",
        rhs=glycolytic_oscillation,
        params=(
            ("d", 0.0),
            ("k", 4.422),
            ("l1", 500000000.0),
            ("l2", 100.0),
            ("nu", 1.0),
            ("q1", 50.0),
            ("q2", 0.02),
            ("s1", 22.2222),
            ("s2", 22.2222),
        ),
        x0=(29.453349256846987, 130.19350141357407, 0.18407087674169492),
        citation="Decroly & Goldbeter (1982), Proc. Natl. Acad. Sci. USA 79, 6917",
        nonautonomous=False,
    ),
    dict(
        name="Hadley",
        rhs=hadley,
        params=(("a", 0.2), ("b", 4.0), ("f", 9.0), ("g", 1.0)),
        x0=(1.3664423, 0.9309146, 0.64283417),
        citation="Hadley (1735), Phil. Trans. R. Soc. 34, 58",
        nonautonomous=False,
    ),
    dict(
        name="HastingsPowell",
        rhs=hastings_powell,
        params=(
            ("a1", 5.0),
            ("a2", 0.1),
            ("b1", 3.0),
            ("b2", 2.0),
            ("d1", 0.4),
            ("d2", 0.01),
        ),
        x0=(0.73207001, 0.17549271, 9.9014657),
        citation="Hastings & Powell (1991), Ecology",
        nonautonomous=False,
    ),
    dict(
        name="HindmarshRose",
        rhs=hindmarsh_rose,
        params=(
            ("a", 0.49),
            ("b", 1.0),
            ("c", 0.0322),
            ("d", 1.0),
            ("s", 1.0),
            ("tx", 0.03),
            ("tz", 0.8),
        ),
        x0=(0.031111835, -0.021557059, 0.041475046),
        citation="Marhl & Perc (2005), Chaos Solitons Fractals",
        nonautonomous=False,
    ),
    dict(
        name="HyperBao",
        rhs=hyper_bao,
        params=(("a", 36.0), ("b", 3.0), ("c", 20.0), ("d", 0.1), ("e", 21.0)),
        x0=(9.271308063781017, 9.752247178805291, 23.919154915696105, -16.69675939965203),
        citation="Bao & Liu (2008), Chin. Phys. Lett. 25, 2396",
        nonautonomous=False,
    ),
    dict(
        name="HyperJha",
        rhs=hyper_jha,
        params=(("a", 10.0), ("b", 28.0), ("c", 2.667), ("d", 1.3)),
        x0=(13.76544888070825, 20.203791990082554, 32.08179795423583, -51.189321449994914),
        citation="Meier (2003), Presentation of Attractors with Cinema",
        nonautonomous=False,
    ),
    dict(
        name="HyperLu",
        rhs=hyper_lu,
        params=(("a", 36.0), ("b", 3.0), ("c", 20.0), ("d", 1.3)),
        x0=(8.11348619, 10.55664382, 18.44590719, -28.38151717),
        citation="Chen, Lu, Lu & Yu (2006), Physica A 364, 103",
        nonautonomous=False,
    ),
    dict(
        name="HyperQi",
        rhs=hyper_qi,
        params=(
            ("a", 50.0),
            ("b", 24.0),
            ("c", 13.0),
            ("d", 8.0),
            ("e", 33.0),
            ("f", 30.0),
        ),
        x0=(11.250900857894639, -3.647077762541555, 50.16987924937642, -168.2485185683687),
        citation="Qi, van Wyk, van Wyk & Chen (2008), Phys. Lett. A",
        nonautonomous=False,
    ),
    dict(
        name="HyperWang",
        rhs=hyper_wang,
        params=(("a", 10.0), ("b", 40.0), ("c", 2.5), ("d", 10.6), ("e", 4.0)),
        x0=(0.16824907, 0.16854103, 37.04033781, -15.29027381),
        citation="Wang, Sun, van Wyk, Qi & van Wyk (2009), Braz. J. Phys. 39",
        nonautonomous=False,
    ),
    dict(
        name="HyperYan",
        rhs=hyper_yan,
        params=(("a", 37.0), ("b", 3.0), ("c", 26.0), ("d", 38.0)),
        x0=(-6.576620730899293, -4.617145437320736, 17.796515255115004, 0.8072357311545831),
        citation="Meier (2003), Presentation of Attractors with Cinema",
        nonautonomous=False,
    ),
    dict(
        name="IsothermalChemical",
        rhs=isothermal_chemical,
        params=(("delta", 1.0), ("kappa", 2.5), ("mu", 0.29786), ("sigma", 0.013)),
        x0=(0.5141505602006595, 0.9984288208727641, 1.0061777118724),
        citation="Petrov, Scott & Showalter (1992), J. Chem. Phys.",
        nonautonomous=False,
    ),
    dict(
        name="JerkCircuit",
        rhs=jerk_circuit,
        params=(("eps", 1e-09), ("y0", 0.026)),
        x0=(-1.300882, 0.065382947, 0.91801911),
        citation="Sprott (2011), IEEE Trans. Circuits Syst.",
        nonautonomous=False,
    ),
    dict(
        name="Laser",
        rhs=laser,
        params=(
            ("a", 10.0),
            ("b", 1.0),
            ("c", 5.0),
            ("d", -1.0),
            ("h", -5.0),
            ("k", -6.0),
        ),
        x0=(-2.540801356216252, -1.940570579119389, -2.9680975444071955),
        citation="Abooee, Yaghini-Bonabi & Jahed-Motlagh (2013), Commun. Nonlinear Sci. Numer. Simul.",
        nonautonomous=False,
    ),
    dict(
        name="LiuChen",
        rhs=liu_chen,
        params=(
            ("a", 0.4),
            ("b", 12.0),
            ("c", -5.0),
            ("h", 0.0),
            ("p", 0.0),
            ("q", -1.0),
            ("r", 1.0),
            ("s", 1.0),
        ),
        x0=(4.6722764, 5.2437205e-10, -6.4444208e-10),
        citation="Liu & Chen (2004), Int. J. Bifurcat. Chaos, 1395-1403",
        nonautonomous=False,
    ),
    dict(
        name="Lorenz84",
        rhs=lorenz84,
        params=(("a", 1.32), ("b", 7.91), ("f", 4.83), ("g", 4.194)),
        x0=(1.926479236120359, -0.13402110197257552, -1.72146730664761),
        citation="Lorenz (1984), Tellus A 36, 98",
        nonautonomous=False,
    ),
    dict(
        name="LorenzBounded",
        rhs=lorenz_bounded,
        params=(("beta", 2.667), ("r", 64.0), ("rho", 28.0), ("sigma", 10.0)),
        x0=(-13.284881, -12.444334, 34.188198),
        citation="Sprott & Xiong (2015), Chaos",
        nonautonomous=False,
    ),
    dict(
        name="LorenzStenflo",
        rhs=lorenz_stenflo,
        params=(("a", 2.0), ("b", 0.7), ("c", 26.0), ("d", 1.5)),
        x0=(4.233438598886809, 9.08970605484108, 21.86662535600487, -1.4080695182833802),
        citation="Letellier & Rossler (2007), Scholarpedia 2(8), 1936",
        nonautonomous=False,
    ),
    dict(
        name="LuChenCheng",
        rhs=lu_chen_cheng,
        params=(("a", -10.0), ("b", -4.0), ("c", 18.1)),
        x0=(-5.5177615, 2.4990595, 10.461798),
        citation="Lu, Chen & Cheng (2004), Int. J. Bifurcat. Chaos, 1507-1537",
        nonautonomous=False,
    ),
    # breakpoints c and slopes m are length-6 arrays in dysts, flattened
    dict(
        name="MultiChua",
        rhs=multi_chua,
        params=(
            ("a", 9.0),
            ("b", 14.286),
            ("c_0", 0.0),
            ("c_1", 1.0),
            ("c_2", 2.15),
            ("c_3", 3.6),
            ("c_4", 8.2),
            ("c_5", 13.0),
            ("m_0", -0.14285714),
            ("m_1", 0.28571429),
            ("m_2", -0.57142857),
            ("m_3", 0.28571429),
            ("m_4", -0.57142857),
            ("m_5", 0.28571429),
        ),
        x0=(-21.160123, 1.0322356, 27.405269),
        citation="Yalcin, Suykens & Vandewalle, Cellular Neural Networks, Multi-Scroll Chaos and Synchronization",
        nonautonomous=False,
    ),
    dict(
        name="NoseHoover",
        rhs=nose_hoover,
        params=(("a", 1.5),),
        x0=(-1.9758582, 0.24647527, 0.79024299),
        citation="Nose (1984), J. Chem. Phys.; Hoover (1985), Phys. Rev. A",
        nonautonomous=False,
    ),
    dict(
        name="OscillatingFlow",
        rhs=oscillating_flow,
        params=(("b", 0.48), ("k", 1.0), ("omega", 0.49), ("u", 0.72)),
        x0=(3.14159265, 1.04719755, 0.4),
        citation="Solomon & Gollub (1988), Phys. Rev. A 38, 6280",
        nonautonomous=True,
    ),
    dict(
        name="PehlivanWei",
        rhs=pehlivan_wei,
        params=(),
        x0=(0.21665608, 0.86710502, 0.50627859),
        citation="Pehlivan & Wei (2012)",
        nonautonomous=False,
    ),
    dict(
        name="Qi",
        rhs=qi,
        params=(("a", 45.0), ("b", 10.0), ("c", 1.0), ("d", 10.0)),
        x0=(0.2562042648386667, 0.1956116640569919, 7.259823760387948, 1.3162558970131963),
        citation="Qi, van Wyk, van Wyk & Chen (2008), Phys. Lett. A",
        nonautonomous=False,
    ),
    dict(
        name="RabinovichFabrikant",
        rhs=rabinovich_fabrikant,
        params=(("a", 1.1), ("g", 0.87)),
        x0=(-1.8207276, 0.83440917, 0.2078248),
        citation="Rabinovich & Fabrikant (1979), Sov. Phys. JETP",
        nonautonomous=False,
    ),
    dict(
        name="RikitakeDynamo",
        rhs=rikitake_dynamo,
        params=(("a", 1.0), ("mu", 1.0)),
        x0=(-0.7791562791136255, -0.6302244598741468, 2.671200187214492),
        citation="Rikitake (1958), Math. Proc. Cambridge Philos. Soc.",
        nonautonomous=False,
    ),
    dict(
        name="Rucklidge",
        rhs=rucklidge,
        params=(("a", 2.0), ("b", 6.7)),
        x0=(1.9257158, 3.1923835, 5.7829655),
        citation="Rucklidge (1992), J. Fluid Mech.",
        nonautonomous=False,
    ),
    dict(
        name="SaltonSea",
        rhs=salton_sea,
        params=(
            ("a", 15.0),
            ("d", 8.3),
            ("k", 400.0),
            ("lam", 0.06),
            ("m", 15.5),
            ("mu", 3.4),
            ("r", 22.0),
            ("th", 10.0),
        ),
        x0=(231.92548, 89.511944, 56.753804),
        citation="Upadhyay, Bairagi, Kundu & Chattopadhyay (2007), Appl. Math. Comput.",
        nonautonomous=False,
    ),
    dict(
        name="SprottA",
        rhs=sprott_a,
        params=(),
        x0=(1.54131864, 1.43079727, -1.52555412),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottC",
        rhs=sprott_c,
        params=(),
        x0=(-0.47199823, -0.27198066, 1.9418244),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottF",
        rhs=sprott_f,
        params=(("a", 0.5),),
        x0=(-0.98941275, -1.4191706, 0.85797204),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottH",
        rhs=sprott_h,
        params=(("a", 0.5),),
        x0=(-1.360042, 0.62585352, -1.2788196),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottJ",
        rhs=sprott_j,
        params=(),
        x0=(4.4786928, 2.2977432, 6.5847115),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottK",
        rhs=sprott_k,
        params=(("a", 0.3),),
        x0=(-1.3165015, -1.5429951, 0.664053),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottM",
        rhs=sprott_m,
        params=(("a", 1.7),),
        x0=(1.6024402, -1.5983203, -2.6236374),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottN",
        rhs=sprott_n,
        params=(),
        x0=(-8.3258705, 7.3033716, 3.2798909),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottP",
        rhs=sprott_p,
        params=(("a", 2.7),),
        x0=(0.83420675, 0.14915817, 0.44028635),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottR",
        rhs=sprott_r,
        params=(("a", 0.9), ("b", 0.4)),
        x0=(-1.6914909, -1.9783678, 1.9807775),
        citation="Sprott (1994), Phys. Rev. E",
        nonautonomous=False,
    ),
    dict(
        name="SprottTorus",
        rhs=sprott_torus,
        params=(),
        x0=(0.6883476, -0.18017646, 0.58539724),
        citation="Sprott (2014), Phys. Lett. A",
        nonautonomous=False,
    ),
    dict(
        name="SwingingAtwood",
        rhs=swinging_atwood,
        params=(("m1", 1.0), ("m2", 4.5)),
        x0=(0.113296, 1.5707963267948966, 0.10992, 0.17747),
        citation="Tufillaro, Abbott & Griffiths (1984), Am. J. Phys. 52, 895",
        nonautonomous=False,
    ),
    dict(
        name="ThomasLabyrinth",
        rhs=thomas_labyrinth,
        params=(("a", 0.5), ("b", 10.0)),
        x0=(-4.9599545, 1.0302034, -4.6883893),
        citation="Thomas (1999), Int. J. Bifurcat. Chaos",
        nonautonomous=False,
    ),
    dict(
        name="Tsucs2",
        rhs=tsucs2,
        params=(
            ("a", 40.0),
            ("c", 0.833),
            ("d", 0.5),
            ("eps", 0.65),
            ("f", 20.0),
            ("k", 0.0),
        ),
        x0=(1.2969944, 1.12138, 50.028988),
        citation="Pan, Zhou & Li (2013), TSUCS synchronization via active pinning control",
        nonautonomous=False,
    ),
    dict(
        name="VallisElNino",
        rhs=vallis_el_nino,
        params=(("b", 102.0), ("c", 3.0), ("p", 0.0)),
        x0=(-6.99286331487343, 0.023254276622294345, -0.1658177563067799),
        citation="Vallis (1988), J. Geophys. Res.",
        nonautonomous=False,
    ),
    dict(
        name="WangSun",
        rhs=wang_sun,
        params=(
            ("a", 0.2),
            ("b", -0.01),
            ("d", -0.4),
            ("e", -1.0),
            ("f", -1.0),
            ("q", 1.0),
        ),
        x0=(-0.54770787, 0.73876479, -0.0049284531),
        citation="Wang, Sun, van Wyk, Qi & van Wyk (2009), Braz. J. Phys. 39",
        nonautonomous=False,
    ),
    dict(
        name="YuWang",
        rhs=yu_wang,
        params=(("a", 10.0), ("b", 40.0), ("c", 2.0), ("d", 2.5)),
        x0=(-0.21422356, -0.17935495, 14.105516),
        citation="Yu & Wang (2012), Eng. Technol. Appl. Sci. Res.",
        nonautonomous=False,
    ),
    dict(
        name="ZhouChen",
        rhs=zhou_chen,
        params=(("a", 2.97), ("b", 0.15), ("c", -3.0), ("d", 1.0), ("e", -8.78)),
        x0=(-0.60390203, 0.012111953, 0.00083277923),
        citation="Zhou & Chen (2004), Int. J. Bifurcat. Chaos",
        nonautonomous=False,
    ),
)

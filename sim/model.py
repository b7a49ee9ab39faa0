"""Mechanism and sphere model in closed form (model-spec sections 1-3), numpy side.

Index
-----
Model                 constant arrays of one parameter set (mass coupling A, inertias, ...)
build_model(p)        assemble a ``Model`` from ``SimParams``
point_coeffs(...)     coefficients a_P of a point (r_P = sum_k a_Pk e_k)
mass_matrix(m, q)     M(q) = A o C(q) + diag(I_v)
energy(m, y)          total mechanical energy T + V_g + V_s (J), vectorised over rows
constraint(m, y)      slider residuals phi (m) and G qdot (m/s), vectorised over rows
rigid_state(p, th1, w1)  undeformed rigid slider-crank state (q, qdot) at crank angle/speed
bending_modes(p)      linearised bending frequencies (rad/s), crank locked, g = 0
sphere_inverse_mass(p)   2x2 inverse effective mass of the sphere at the impacting particle

Coordinates: q = (theta1, theta2, ..., theta_{n+1}); crank angle counter-clockwise, rod angles
clockwise (spec E4); e_k = (cos q_k, sigma_k sin q_k), sigma = (+1, -1, ..., -1).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .params import SimParams

__all__ = ["Model", "build_model", "point_coeffs", "mass_matrix", "energy", "constraint",
           "rigid_state", "bending_modes", "sphere_inverse_mass", "link_cm"]


@dataclass(frozen=True, slots=True, eq=False)
class Model:
    """Constant arrays of the mechanism (N = n + 1 coordinates)."""

    N: int
    A: np.ndarray       # (N, N) mass-coupling matrix, kg m^2
    Iv: np.ndarray      # (N,) centroidal inertias (+ motor on the crank), kg m^2
    w: np.ndarray       # (N,) gravity coefficients sum_b m_b a_b, kg m
    sig: np.ndarray     # (N,) sign vector
    aC: np.ndarray      # (N,) slider coefficients
    kt: float           # N m / rad
    ct: float           # N m s / rad
    Ws: np.ndarray      # (2, 2) sphere inverse mass at the impacting particle, 1/kg
    params: SimParams


def point_coeffs(p: SimParams, kind: str, link: int | None = None,
                 d: float | None = None) -> np.ndarray:
    """Coefficients a_P (m) of point P: r_P = sum_k a_Pk e_k(q_k), for the geometry of the
    SimParams `p`.

    kind: "crank_cm", "cm" (CM of rod link ``link``, paper numbering 2..n+1),
    "node" (node A_link), "slider", "point" (distance ``d`` from A_link on link ``link``).
    """
    n = p.n_segments
    a = np.zeros(n + 1)
    if kind == "crank_cm":
        a[0] = 0.5 * p.L1_m
        return a
    a[0] = p.L1_m
    if kind == "slider":
        a[1:] = p.l_m
        return a
    k = link - 1  # python index of link
    a[1:k] = p.l_m
    if kind == "cm":
        a[k] = 0.5 * p.l_m
    elif kind == "point":
        a[k] = d
    elif kind != "node":
        raise ValueError(f"unknown point kind {kind!r}")
    return a


def _bending_omega1(p: SimParams, kt: float) -> float:
    return float(bending_modes(p, kt=kt)[0])


def build_model(p: SimParams) -> Model:
    """Assemble the constant model arrays of ``p`` (spec sections 1.2-1.5)."""
    n = p.n_segments
    N = n + 1
    m_seg = p.segment_mass_kg
    J_seg = m_seg * p.l_m ** 2 / 12.0
    m1 = p.crank_mass
    A = np.zeros((N, N))
    w = np.zeros(N)
    a = point_coeffs(p, "crank_cm")
    A += m1 * np.outer(a, a)
    w += m1 * a
    for link in range(2, n + 2):
        a = point_coeffs(p, "cm", link)
        A += m_seg * np.outer(a, a)
        w += m_seg * a
    aC = point_coeffs(p, "slider")
    A += p.m_slider_kg * np.outer(aC, aC)
    Iv = np.full(N, J_seg)
    Iv[0] = m1 * p.L1_m ** 2 / 12.0 + p.J_motor_kg_m2
    sig = -np.ones(N)
    sig[0] = 1.0
    kt = p.kt_N_m_rad
    ct = 0.0
    if p.zeta > 0:
        ct = 2.0 * p.zeta * kt / _bending_omega1(p, kt)
    return Model(N=N, A=A, Iv=Iv, w=w, sig=sig, aC=aC, kt=kt, ct=ct,
                 Ws=sphere_inverse_mass(p), params=p)


def mass_matrix(m: Model, q: np.ndarray) -> np.ndarray:
    """M(q) = A o C(q) + diag(I_v) (kg m^2), spec section 1.3, of the model `m` (`build_model`)
    at the configuration `q` (rad, shape (N,))."""
    s, c = np.sin(q), np.cos(q)
    C = np.outer(s, s) + np.outer(m.sig * c, m.sig * c)
    return m.A * C + np.diag(m.Iv)


def energy(m: Model, y: np.ndarray) -> np.ndarray:
    """Mechanical energy E = T + V_g + V_s (J) of state rows y = (q, qdot, ...) of the model `m`
    (`build_model`); one value per row."""
    y = np.atleast_2d(y)
    N = m.N
    out = np.empty(y.shape[0])
    for i, row in enumerate(y):
        q, qd = row[:N], row[N:2 * N]
        T = 0.5 * qd @ mass_matrix(m, q) @ qd
        Vg = m.params.g_m_s2 * np.sum(m.w * m.sig * np.sin(q))
        dq = np.diff(q[1:])
        Vs = 0.5 * m.kt * np.sum(dq ** 2)
        out[i] = T + Vg + Vs
    return out


def constraint(m: Model, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Slider residuals (phi in m, G qdot in m/s) of state rows y = (q, qdot, ...) of the model
    `m` (`build_model`)."""
    y = np.atleast_2d(y)
    N = m.N
    q, qd = y[:, :N], y[:, N:2 * N]
    phi = np.sum(m.aC * m.sig * np.sin(q), axis=1)
    gv = np.sum(m.aC * m.sig * np.cos(q) * qd, axis=1)
    return phi, gv


def link_cm(p: SimParams, q: np.ndarray, link: int) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) in m of the mass centre of rod link ``link`` (paper numbering) for rows q (rad) of
    the geometry of the SimParams `p`."""
    q = np.atleast_2d(q)
    a = point_coeffs(p, "cm", link)
    sig = -np.ones(q.shape[1])
    sig[0] = 1.0
    x = np.cos(q) @ a
    y = (sig * np.sin(q)) @ a
    return x, y


def rigid_state(p: SimParams, theta1: float, omega1: float) -> np.ndarray:
    """State (q, qdot) of the undeformed rigid slider-crank (spec section 3.6 initial condition)
    of the SimParams `p`, at crank angle `theta1` (rad) and crank speed `omega1` (rad/s): every
    rod angle is the rigid rod's, with the rigid rod's angular velocity."""
    n = p.n_segments
    thr = p.rigid_rod_angle(theta1)
    wr = p.L1_m * math.cos(theta1) * omega1 / (p.L2_m * math.cos(thr))
    q = np.full(n + 1, thr)
    q[0] = theta1
    qd = np.full(n + 1, wr)
    qd[0] = omega1
    return np.concatenate([q, qd])


def bending_modes(p: SimParams, *, kt: float | None = None, shapes: bool = False):
    """Bending frequencies (rad/s) of the rod of the SimParams `p` with the crank locked at
    theta1 = pi/2; `kt` is the joint stiffness (N m/rad; None: ``p.kt_N_m_rad``).

    Linearised about the straight chain (all rod angles equal) with g = 0; the crank
    coordinate is dropped and the slider constraint enforced on its null space
    (model-spec section 5.6). Ascending. With ``shapes=True`` returns ``(omega, S)``, S of
    shape (n, n - 1): the rod-angle increments of each mode (columns, unit norm), on G's null space.
    """
    import scipy.linalg as sla

    mm = _raw_model(p)
    if kt is None:
        kt = mm.kt
    pp = p
    n = pp.n_segments
    N = n + 1
    th1 = 0.5 * math.pi
    q0 = rigid_state(pp, th1, 0.0)[:N]
    M = mass_matrix(mm, q0)[1:, 1:]
    K = np.zeros((n, n))
    for i in range(n - 1):
        K[i, i] += 1
        K[i + 1, i + 1] += 1
        K[i, i + 1] -= 1
        K[i + 1, i] -= 1
    K *= kt
    G = (mm.aC * mm.sig * np.cos(q0))[1:]
    Z = sla.null_space(G[None, :])
    w2, V = sla.eigh(Z.T @ K @ Z, Z.T @ M @ Z)
    order = np.argsort(w2)
    omega = np.sqrt(np.clip(w2[order], 0.0, None))
    if not shapes:
        return omega
    S = Z @ V[:, order]
    return omega, S / np.linalg.norm(S, axis=0)


def _raw_model(p: SimParams) -> Model:
    return build_model(p.replace(zeta=0.0))


def sphere_inverse_mass(p: SimParams) -> np.ndarray:
    """2x2 inverse mass (1/kg) the sphere of the SimParams `p` presents at its impacting
    particle (spec 2.4).

    ``rigid`` (S1): I / M. ``lumped`` (S2): the P_q block of the constraint-projected
    inverse mass of q particles joined by rigid rods (the springs carry no impulse).
    """
    M = p.sphere_mass_kg
    if p.sphere_model == "rigid":
        return np.eye(2) / M
    qn = p.sphere_particles
    mp = M / qn
    R = p.sphere_radius_m
    alpha = -0.5 * math.pi + 2 * math.pi * np.arange(1, qn + 1) / qn
    X = R * np.column_stack([np.cos(alpha), np.sin(alpha)])
    C = np.zeros((qn, 2 * qn))
    for i in range(qn):
        j = (i + 1) % qn
        dvec = X[j] - X[i]
        C[i, 2 * i:2 * i + 2] = -dvec
        C[i, 2 * j:2 * j + 2] = dvec
    Minv = np.eye(2 * qn) / mp
    W = Minv - Minv @ C.T @ np.linalg.solve(C @ Minv @ C.T, C @ Minv)
    k = qn - 1  # P_q, the bottom particle
    Wb = W[2 * k:2 * k + 2, 2 * k:2 * k + 2]
    return 0.5 * (Wb + Wb.T)

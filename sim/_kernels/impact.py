"""The impact map: the generalized-impulse restitution of one sphere on the rod (Newton, with
optional Coulomb friction), logged.
"""
import math

import numpy as np
from numba import njit

from .layout import (FP_E, FP_G, FP_L, FP_L1, FP_MU, FP_WS00, FP_WS01, FP_WS11, IP_MAXIMP, IP_REIMP,
                     L_D, L_DTM, L_ELOST, L_FT, L_GQD, L_LINK, L_P, L_SID, L_T, L_TH1, L_UM, L_UP,
                     L_UTM, L_UTP, L_WS, L_WTOT, L_XC, L_YC, SP_ID, SP_NIMP, SP_STATUS, SP_T0,
                     SP_VX, SP_VY, SP_X0, SP_Y0)
from .mechanics import (_chol, _chol_solve, _mass, _rod_at, _sphere_pos)


@njit(cache=True)
def impact(y, t, sph, j, A, Iv, sig, aC, fp, ip, logrow, ws, nt):
    """Apply the impact of sphere j at time t to y (in place); 1 if applied, 0 if skipped.

    The contact point on link k and the rod's normal and tangent there; the contact Jacobians
    and the constrained inverse mass applied to them (`_contact_response`); the effective
    inverse masses of rod and sphere along normal and tangent; the Newton impulse (with
    Coulomb friction, `_impulse`); the jump of the rod's rates; the log row and the sphere's
    new state (`_release`). The helpers are inlined (numba inline="always"): the same
    operations in the same order as one function.
    """
    N = len(nt)
    g = fp[FP_G]
    e = fp[FP_E]
    mu = fp[FP_MU]
    xs, ys = _sphere_pos(sph, j, t, g)
    vsx = sph[j, SP_VX]
    vsy = sph[j, SP_VY] - g * (t - sph[j, SP_T0])
    k, xa, ya, yr = _rod_at(y, xs, fp, N)
    if k < 0:
        return 0
    ck = math.cos(y[k])
    sk = math.sin(y[k])
    d = (xs - xa) / ck
    nx, ny = sk, ck          # rod normal, pointing up
    tx, ty = ck, -sk         # tangent e_k along the rod
    jn = np.empty(N)
    jt = np.empty(N)
    wjn = np.empty(N)
    wjt = np.empty(N)
    Mfull = np.empty((N, N))
    G = ws[N + 4]
    _contact_response(y, k, d, nx, ny, tx, ty, A, Iv, sig, aC, fp, ws, jn, jt, wjn, wjt, Mfull, N)
    Wnn_r = 0.0
    Wnt_r = 0.0
    Wtt_r = 0.0
    vEn = 0.0
    vEt = 0.0
    for m in range(N):
        Wnn_r += jn[m] * wjn[m]
        Wnt_r += jn[m] * wjt[m]
        Wtt_r += jt[m] * wjt[m]
        vEn += jn[m] * y[N + m]
        vEt += jt[m] * y[N + m]
    w00 = fp[FP_WS00]
    w01 = fp[FP_WS01]
    w11 = fp[FP_WS11]
    ws_nn = nx * (w00 * nx + w01 * ny) + ny * (w01 * nx + w11 * ny)
    ws_nt = nx * (w00 * tx + w01 * ty) + ny * (w01 * tx + w11 * ty)
    ws_tt = tx * (w00 * tx + w01 * ty) + ty * (w01 * tx + w11 * ty)
    Wnn = Wnn_r + ws_nn
    Wnt = Wnt_r + ws_nt
    Wtt = Wtt_r + ws_tt
    un = nx * vsx + ny * vsy - vEn
    ut = tx * vsx + ty * vsy - vEt
    if un >= 0.0:
        return 0
    P, F = _impulse(un, ut, Wnn, Wnt, Wtt, e, mu)
    # kinetic energies before and after the jump of the rates
    Tm0 = _kinetic(y, Mfull, N)
    for m in range(N):
        y[N + m] -= wjn[m] * P + wjt[m] * F
    Tm1 = _kinetic(y, Mfull, N)
    px = P * nx + F * tx
    py = P * ny + F * ty
    dvx = w00 * px + w01 * py
    dvy = w01 * px + w11 * py
    dTs = vsx * px + vsy * py + 0.5 * (px * dvx + py * dvy)
    vsx1 = vsx + dvx
    vsy1 = vsy + dvy
    vEn1 = 0.0
    vEt1 = 0.0
    gq = 0.0
    for m in range(N):
        vEn1 += jn[m] * y[N + m]
        vEt1 += jt[m] * y[N + m]
        gq += G[m] * y[N + m]
    logrow[L_T] = t
    logrow[L_LINK] = k + 1
    logrow[L_D] = d
    logrow[L_UM] = un
    logrow[L_UP] = nx * vsx1 + ny * vsy1 - vEn1
    logrow[L_P] = P
    logrow[L_FT] = F
    logrow[L_ELOST] = -((Tm1 - Tm0) + dTs)
    logrow[L_DTM] = Tm1 - Tm0
    logrow[L_SID] = sph[j, SP_ID]
    logrow[L_TH1] = y[0]
    logrow[L_XC] = xs
    logrow[L_YC] = ys
    logrow[L_WTOT] = Wnn
    logrow[L_WS] = ws_nn
    logrow[L_GQD] = gq
    logrow[L_UTM] = ut
    logrow[L_UTP] = tx * vsx1 + ty * vsy1 - vEt1
    _release(sph, j, t, xs, ys, vsx1, vsy1, ip)
    return 1


@njit(cache=True, inline="always")
def _contact_response(y, k, d, nx, ny, tx, ty, A, Iv, sig, aC, fp, ws, jn, jt, wjn, wjt, Mfull,
                      N):
    """The contact Jacobians jn, jt (normal and tangent velocity of the contact point on link k,
    d along it, per rate), the mass matrix Mfull, and wjn, wjt: the constrained inverse mass
    applied to jn and jt (M^-1 j projected onto the slider constraint G qdot = 0)."""
    L1 = fp[FP_L1]
    l = fp[FP_L]
    M = ws[:N]
    G = ws[N + 4]
    v = ws[N + 3]
    for m in range(N):
        if m == 0:
            a = L1
        elif m < k:
            a = l
        elif m == k:
            a = d
        else:
            a = 0.0
        epx = -math.sin(y[m])
        epy = sig[m] * math.cos(y[m])
        jn[m] = a * (epx * nx + epy * ny)
        jt[m] = a * (epx * tx + epy * ty)
        G[m] = aC[m] * sig[m] * math.cos(y[m])
    _mass(y, A, Iv, sig, Mfull, N)
    for a_ in range(N):
        for b_ in range(N):
            M[a_, b_] = Mfull[a_, b_]
    _chol(M, N)
    _chol_solve(M, G, v, N)
    gv = 0.0
    for m in range(N):
        gv += G[m] * v[m]
    _chol_solve(M, jn, wjn, N)
    _chol_solve(M, jt, wjt, N)
    gn = 0.0
    gt = 0.0
    for m in range(N):
        gn += G[m] * wjn[m]
        gt += G[m] * wjt[m]
    for m in range(N):
        wjn[m] -= v[m] * gn / gv
        wjt[m] -= v[m] * gt / gv


@njit(cache=True, inline="always")
def _impulse(un, ut, Wnn, Wnt, Wtt, e, mu):
    """(P, F): normal and tangential impulse of Newton's restitution e on the approach velocity
    (un, ut) with effective inverse masses W; with Coulomb friction mu, sticking if the cone
    allows it, else sliding."""
    if mu == 0.0:
        P = -(1.0 + e) * un / Wnn
        F = 0.0
    else:
        det = Wnn * Wtt - Wnt * Wnt
        bn = -(1.0 + e) * un
        bt = -ut
        P = (Wtt * bn - Wnt * bt) / det
        F = (Wnn * bt - Wnt * bn) / det
        if abs(F) > mu * P or P <= 0.0:
            sgn = 1.0 if ut > 0.0 else -1.0
            P = bn / (Wnn - mu * sgn * Wnt)
            F = -mu * sgn * P
    return P, F


@njit(cache=True, inline="always")
def _kinetic(y, Mfull, N):
    """The rod's kinetic energy 1/2 qdot' M qdot (J)."""
    T = 0.0
    for a_ in range(N):
        for b_ in range(N):
            T += 0.5 * y[N + a_] * Mfull[a_, b_] * y[N + b_]
    return T


@njit(cache=True, inline="always")
def _release(sph, j, t, xs, ys, vsx1, vsy1, ip):
    """Sphere j after its impact: re-armed from the contact with its new velocity (re-impacts
    allowed, fewer than the maximum so far) or removed."""
    sph[j, SP_NIMP] += 1
    if ip[IP_REIMP] != 0 and sph[j, SP_NIMP] < ip[IP_MAXIMP]:
        sph[j, SP_T0] = t
        sph[j, SP_X0] = xs
        sph[j, SP_Y0] = ys
        sph[j, SP_VX] = vsx1
        sph[j, SP_VY] = vsy1
        sph[j, SP_STATUS] = 2.0  # disarmed until it separates
    else:
        sph[j, SP_STATUS] = 0.0

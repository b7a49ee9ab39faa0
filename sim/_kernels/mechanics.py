"""The mechanics: the mass matrix and its Cholesky solves, the constrained equations of motion
(rhs), the projection onto the constraints (project), and the sphere-rod gap (sphere_gap).
"""
import math

from numba import njit

from .layout import (FP_CT, FP_G, FP_HC, FP_KT, FP_L, FP_L1, FP_M0, FP_OMEGA0, SP_T0, SP_VX, SP_VY,
                     SP_X0, SP_Y0)


@njit(cache=True)
def _chol(M, N):
    """In-place Cholesky factor (lower triangle) of the SPD matrix M[:N, :N]."""
    for j in range(N):
        d = M[j, j]
        for k in range(j):
            d -= M[j, k] * M[j, k]
        d = math.sqrt(d)
        M[j, j] = d
        for i in range(j + 1, N):
            s = M[i, j]
            for k in range(j):
                s -= M[i, k] * M[j, k]
            M[i, j] = s / d


@njit(cache=True)
def _chol_solve(L, b, x, N):
    """Solve L L^T x = b (x may alias b)."""
    for i in range(N):
        s = b[i]
        for k in range(i):
            s -= L[i, k] * x[k]
        x[i] = s / L[i, i]
    for i in range(N - 1, -1, -1):
        s = x[i]
        for k in range(i + 1, N):
            s -= L[k, i] * x[k]
        x[i] = s / L[i, i]


@njit(cache=True)
def _chol_solve2(L, b1, x1, b2, x2, N):
    """Solve L L^T x1 = b1 and L L^T x2 = b2 in one pass (x1 may alias b1, x2 b2).

    The same operations in the same order as two ``_chol_solve`` calls, interleaved so that
    the two dependency chains overlap.
    """
    for i in range(N):
        s1 = b1[i]
        s2 = b2[i]
        for k in range(i):
            lik = L[i, k]
            s1 -= lik * x1[k]
            s2 -= lik * x2[k]
        d = L[i, i]
        x1[i] = s1 / d
        x2[i] = s2 / d
    for i in range(N - 1, -1, -1):
        s1 = x1[i]
        s2 = x2[i]
        for k in range(i + 1, N):
            lki = L[k, i]
            s1 -= lki * x1[k]
            s2 -= lki * x2[k]
        d = L[i, i]
        x1[i] = s1 / d
        x2[i] = s2 / d


@njit(cache=True)
def _mass(q, A, Iv, sig, M, N):
    for m in range(N):
        sm = math.sin(q[m])
        cm = math.cos(q[m])
        for k in range(m, N):
            v = A[m, k] * (sm * math.sin(q[k]) + sig[m] * sig[k] * cm * math.cos(q[k]))
            M[m, k] = v
            M[k, m] = v
        M[m, m] += Iv[m]


@njit(cache=True)
def rhs(y, A, Iv, w, sig, aC, fp, out, ws, nt):
    """Right-hand side dy/dt; ws is a (N + 6, N) workspace."""
    N = len(nt)
    M = ws[:N]
    c = ws[N]
    s = ws[N + 1]
    f = ws[N + 2]
    v = ws[N + 3]
    G = ws[N + 4]
    kt = fp[FP_KT]
    ct = fp[FP_CT]
    g = fp[FP_G]
    for k in range(N):
        c[k] = math.cos(y[k])
        s[k] = math.sin(y[k])
    # Lower triangle of M (all _chol reads) and the velocity terms of f. The factor
    # T_mk = A_mk (c_m s_k sig_m sig_k - s_m c_k) of the velocity term is computed once per
    # pair: row m stores it above the diagonal, row k > m reuses it as T_km = -sig_m sig_k T_mk
    # (exact in floating point, so the sums below are bit for bit those of the plain N x N
    # loop); the diagonal term is zero.
    gam = 0.0
    for m in range(N):
        sm = s[m]
        cm = c[m]
        sgm = sig[m]
        acc = 0.0
        for k in range(m):
            sgk = sgm * sig[k]
            M[m, k] = A[m, k] * (sm * s[k] + sgk * cm * c[k])
            qk = y[N + k]
            acc += -sgk * M[k, m] * qk * qk
        M[m, m] = A[m, m] * (sm * sm + cm * cm) + Iv[m]
        acc += 0.0  # the diagonal term (zero): kept so that the sum is the plain loop's
        for k in range(m + 1, N):
            sgk = sgm * sig[k]
            tk = A[m, k] * (-sm * c[k] + sgk * cm * s[k])
            M[m, k] = tk
            qk = y[N + k]
            acc += tk * qk * qk
        f[m] = acc - g * w[m] * sgm * cm
        G[m] = aC[m] * sgm * cm
        gam += aC[m] * sgm * sm * y[N + m] * y[N + m]
    pdamp = 0.0
    for i in range(1, N - 1):
        dqd = y[N + i + 1] - y[N + i]
        tau = kt * (y[i + 1] - y[i]) + ct * dqd
        f[i] += tau
        f[i + 1] -= tau
        pdamp -= ct * dqd * dqd
    tm = fp[FP_M0] * (1.0 - y[N] / fp[FP_OMEGA0])
    f[0] += tm
    _chol(M, N)
    _chol_solve2(M, f, f, G, v, N)
    gu = 0.0
    gv = 0.0
    for k in range(N):
        gu += G[k] * f[k]
        gv += G[k] * v[k]
    lam = (gam - gu) / gv
    for k in range(N):
        out[k] = y[N + k]
        out[N + k] = f[k] + lam * v[k]
    out[2 * N] = tm * y[N]
    out[2 * N + 1] = pdamp


@njit(cache=True)
def project(y, A, Iv, sig, aC, ws, nt):
    """Project y onto phi = 0 (Gauss-Newton) and G qdot = 0 (M-orthogonal), in place."""
    N = len(nt)
    G = ws[N + 4]
    v = ws[N + 3]
    M = ws[:N]
    for it in range(4):
        phi = 0.0
        gg = 0.0
        for k in range(N):
            G[k] = aC[k] * sig[k] * math.cos(y[k])
            phi += aC[k] * sig[k] * math.sin(y[k])
            gg += G[k] * G[k]
        if abs(phi) < 1e-16:
            break
        for k in range(N):
            y[k] -= G[k] * phi / gg
    for k in range(N):
        G[k] = aC[k] * sig[k] * math.cos(y[k])
    _mass(y, A, Iv, sig, M, N)
    _chol(M, N)
    _chol_solve(M, G, v, N)
    gq = 0.0
    gv = 0.0
    for k in range(N):
        gq += G[k] * y[N + k]
        gv += G[k] * v[k]
    for k in range(N):
        y[N + k] -= v[k] * gq / gv


@njit(cache=True)
def _rod_at(q, xs, fp, N):
    """Link index k, node (xa, ya) and rod height at x = xs; k = -1 if xs is off the rod."""
    L1 = fp[FP_L1]
    l = fp[FP_L]
    xa = L1 * math.cos(q[0])
    ya = L1 * math.sin(q[0])
    if xs < xa:
        return -1, xa, ya, 0.0
    for k in range(1, N):
        ck = math.cos(q[k])
        sk = math.sin(q[k])
        xb = xa + l * ck
        if xs <= xb:
            return k, xa, ya, ya - (xs - xa) * sk / ck
        xa = xb
        ya = ya - l * sk
    return -1, xa, ya, 0.0


@njit(cache=True)
def _sphere_pos(sph, j, t, g):
    dt = t - sph[j, SP_T0]
    x = sph[j, SP_X0] + sph[j, SP_VX] * dt
    y = sph[j, SP_Y0] + sph[j, SP_VY] * dt - 0.5 * g * dt * dt
    return x, y


@njit(cache=True)
def sphere_gap(q, t, sph, j, fp, N):
    """Event function g (m): height of the sphere's contact particle above the rod contact line."""
    xs, ys = _sphere_pos(sph, j, t, fp[FP_G])
    k, xa, ya, yr = _rod_at(q, xs, fp, N)
    if k < 0:
        return 1e3
    return ys - yr - fp[FP_HC]

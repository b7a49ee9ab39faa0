"""numba kernels of the simulator (private; no validation inside).

Index
-----
rhs(y, ...)              constrained equations of motion (index-1 DAE, multiplier eliminated)
project(y, ...)          position (Gauss-Newton) and M-orthogonal velocity projection
sphere_gap(...)          event function g = y_P - y_rod(x_P) - h_c for one sphere
impact(...)              generalized-impulse restitution map (Newton, optional Coulomb friction)
integrate(...)           DOP853 with dense output, event location and impacts, the whole loop

State y = (q[N], qdot[N], W_motor, W_damp): angles (rad), rates (rad/s), motor and damping work (J).
The DOP853 coefficients and the step-size controller are those of Hairer, Norsett & Wanner,
*Solving ODEs I* (as in scipy.integrate.DOP853, whose coefficient table is reused).

Size tag. The kernels that loop over the N coordinates take a last argument ``nt``, a tuple of N
zeros (``size_tag(N)``). Its length is part of its numba type, so N is a compile-time constant:
each N gets its own (cached) machine code with the short loops unrolled. With the pair loop and
the fused solves of ``rhs`` this made a DOP853 step 27 % cheaper (8.3 against 11.3 us, aluminium
at 30 rad/s, rtol 1e-8) with the same operations in the same order, so the trajectories are bit
for bit those of the run-time-N code (checked on 20 s records of three parameter sets).
"""
import math

import numpy as np
from numba import njit
from scipy.integrate._ivp import dop853_coefficients as _dc

# ---- DOP853 tableau (compile-time constants) ----
_NS = 12
_RA = np.ascontiguousarray(_dc.A, dtype=np.float64)
_RB = np.ascontiguousarray(_dc.B, dtype=np.float64)
_RC = np.ascontiguousarray(_dc.C, dtype=np.float64)
_E3 = np.ascontiguousarray(_dc.E3, dtype=np.float64)
_E5 = np.ascontiguousarray(_dc.E5, dtype=np.float64)
_RD = np.ascontiguousarray(_dc.D, dtype=np.float64)
_SAFETY = 0.9
_MIN_FACTOR = 0.2
_MAX_FACTOR = 10.0

# ---- float parameter vector fp ----
FP_KT, FP_CT, FP_M0, FP_OMEGA0, FP_G, FP_E, FP_MU = 0, 1, 2, 3, 4, 5, 6
FP_WS00, FP_WS01, FP_WS11 = 7, 8, 9
FP_XDROP, FP_YREL, FP_HC, FP_DTDROP, FP_TR0, FP_THSTAR = 10, 11, 12, 13, 14, 15
FP_L1, FP_L, FP_RTOL, FP_ATOL, FP_HMAX, FP_TPROJ, FP_MSPH, FP_YDEAD = 16, 17, 18, 19, 20, 21, 22, 23
N_FP = 24
# ---- int parameter vector ip ----
IP_SCHED, IP_REIMP, IP_STOPIMP, IP_MAXIMP = 0, 1, 2, 3
N_IP = 4
# ---- float integrator state fst ----
FS_T, FS_H, FS_TPROJ = 0, 1, 2
N_FS = 3
# ---- counters cnt ----
CNT_NEXTK, CNT_NIMP, CNT_NSAMP, CNT_NFEV = 0, 1, 2, 3
CNT_NSTEP, CNT_NREJ, CNT_ISAMP, CNT_NSKIP = 4, 5, 6, 7
N_CNT = 8
# ---- sphere table sph (MAXS rows) ----
SP_T0, SP_X0, SP_Y0, SP_VX, SP_VY, SP_STATUS, SP_ID, SP_NIMP = 0, 1, 2, 3, 4, 5, 6, 7
N_SP = 8
MAXS = 8
# ---- impact log columns ----
L_T, L_LINK, L_D, L_UM, L_UP, L_P, L_FT, L_ELOST, L_DTM, L_SID = 0, 1, 2, 3, 4, 5, 6, 7, 8, 9
L_TH1, L_XC, L_YC, L_WTOT, L_WS, L_GQD, L_UTM, L_UTP = 10, 11, 12, 13, 14, 15, 16, 17
N_LOG = 18
LOG_NAMES = ("t_s", "link", "d_m", "u_minus_m_s", "u_plus_m_s", "impulse_N_s",
             "friction_impulse_N_s", "energy_lost_J", "dT_mech_J", "sphere", "theta1_rad",
             "x_contact_m", "y_contact_m", "w_total_1_kg", "w_sphere_1_kg",
             "Gqdot_plus_m_s", "ut_minus_m_s", "ut_plus_m_s")
# ---- return status ----
ST_DONE, ST_IMPACT, ST_LOGFULL, ST_NOSLOT, ST_HMIN = 0, 1, 2, 3, 4


def size_tag(N: int) -> tuple:
    """The ``nt`` argument of the kernels for N coordinates (see the module docstring)."""
    return (0,) * int(N)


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


@njit(cache=True)
def impact(y, t, sph, j, A, Iv, sig, aC, fp, ip, logrow, ws, nt):
    """Apply the impact of sphere j at time t to y (in place); 1 if applied, 0 if skipped."""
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
    L1 = fp[FP_L1]
    l = fp[FP_L]
    M = ws[:N]
    G = ws[N + 4]
    v = ws[N + 3]
    jn = np.empty(N)
    jt = np.empty(N)
    wjn = np.empty(N)
    wjt = np.empty(N)
    Mfull = np.empty((N, N))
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
    # kinetic energies before
    Tm0 = 0.0
    for a_ in range(N):
        for b_ in range(N):
            Tm0 += 0.5 * y[N + a_] * Mfull[a_, b_] * y[N + b_]
    for m in range(N):
        y[N + m] -= wjn[m] * P + wjt[m] * F
    Tm1 = 0.0
    for a_ in range(N):
        for b_ in range(N):
            Tm1 += 0.5 * y[N + a_] * Mfull[a_, b_] * y[N + b_]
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
    return 1


@njit(cache=True)
def _dense(F, yold, x, out, n):
    """DOP853 dense output at fraction x of the step (F: (7, ny))."""
    for i in range(n):
        acc = 0.0
        for r in range(6, -1, -1):
            acc += F[r, i]
            if (6 - r) % 2 == 0:
                acc *= x
            else:
                acc *= 1.0 - x
        out[i] = acc + yold[i]


@njit(cache=True)
def _make_dense(K, F, y, ynew, hh, ytmp, A, Iv, w, sig, aC, fp, ws, ny, nt):
    """Extra stages and interpolation coefficients F of the accepted step (3 RHS calls)."""
    for st in range(_NS + 1, 16):
        for i in range(ny):
            acc = 0.0
            for jj in range(st):
                acc += _RA[st, jj] * K[jj, i]
            ytmp[i] = y[i] + hh * acc
        rhs(ytmp, A, Iv, w, sig, aC, fp, K[st], ws, nt)
    for i in range(ny):
        dy = ynew[i] - y[i]
        F[0, i] = dy
        F[1, i] = hh * K[0, i] - dy
        F[2, i] = 2.0 * dy - hh * (K[_NS, i] + K[0, i])
        for r in range(4):
            acc = 0.0
            for jj in range(16):
                acc += _RD[r, jj] * K[jj, i]
            F[3 + r, i] = hh * acc


@njit(cache=True)
def _add_sphere(sph, t0, fp, kid):
    for j in range(sph.shape[0]):
        if sph[j, SP_STATUS] == 0.0:
            sph[j, SP_T0] = t0
            sph[j, SP_X0] = fp[FP_XDROP]
            sph[j, SP_Y0] = fp[FP_YREL]
            sph[j, SP_VX] = 0.0
            sph[j, SP_VY] = 0.0
            sph[j, SP_STATUS] = 1.0
            sph[j, SP_ID] = kid
            sph[j, SP_NIMP] = 0.0
            return True
    return False


@njit(cache=True)
def _gap_at(tq, F, yold, told, h, ynew, tnew, ytmp, sph, j, fp, N, ny):
    if tq == tnew:
        return sphere_gap(ynew, tq, sph, j, fp, N)
    if tq == told:
        return sphere_gap(yold, tq, sph, j, fp, N)
    _dense(F, yold, (tq - told) / h, ytmp, ny)
    return sphere_gap(ytmp, tq, sph, j, fp, N)


@njit(cache=True)
def _crank_at(tq, F, yold, told, h, ynew, tnew, ytmp, ny):
    if tq == tnew:
        return ynew[0]
    if tq == told:
        return yold[0]
    _dense(F, yold, (tq - told) / h, ytmp, ny)
    return ytmp[0]


@njit(cache=True)
def integrate(y, t_end, fst, cnt, sph, A, Iv, w, sig, aC, fp, ip,
              samp_t0, samp_dt, samples, log, nt):
    """Integrate from fst[FS_T] to t_end (s), in place on y, fst, cnt, sph.

    Stops at t_end (ST_DONE), after an impact if ip[IP_STOPIMP] (ST_IMPACT), when the impact
    log is full (ST_LOGFULL), when no sphere slot is free (ST_NOSLOT) or on step underflow
    (ST_HMIN). Samples y at t_i = samp_t0 + i samp_dt, i = cnt[CNT_ISAMP], ... into
    samples[cnt[CNT_NSAMP]] (no sampling if samp_dt <= 0).
    """
    N = len(nt)
    ny = 2 * N + 2
    nerr = 2 * N
    ws = np.empty((N + 6, N))
    K = np.empty((16, ny))
    F = np.empty((7, ny))
    ynew = np.empty(ny)
    ytmp = np.empty(ny)
    rtol = fp[FP_RTOL]
    atol = fp[FP_ATOL]
    hmax = fp[FP_HMAX]
    g = fp[FP_G]
    sched = ip[IP_SCHED]
    two_pi = 2.0 * math.pi
    t = fst[FS_T]
    h = fst[FS_H]
    nsmax = samples.shape[0]
    nlmax = log.shape[0]
    rhs(y, A, Iv, w, sig, aC, fp, K[0], ws, nt)
    cnt[CNT_NFEV] += 1
    # samples exactly at the start time
    if samp_dt > 0.0:
        while cnt[CNT_NSAMP] < nsmax:
            ti = samp_t0 + cnt[CNT_ISAMP] * samp_dt
            if ti > t:
                break
            for i in range(ny):
                samples[cnt[CNT_NSAMP], i] = y[i]
            cnt[CNT_NSAMP] += 1
            cnt[CNT_ISAMP] += 1
    status = ST_DONE
    while True:
        if t >= t_end:
            status = ST_DONE
            break
        if cnt[CNT_NIMP] >= nlmax:
            status = ST_LOGFULL
            break
        # clock schedule: releases due by now
        if sched == 0:
            while fp[FP_TR0] + cnt[CNT_NEXTK] * fp[FP_DTDROP] <= t:
                if not _add_sphere(sph, fp[FP_TR0] + cnt[CNT_NEXTK] * fp[FP_DTDROP], fp,
                                   cnt[CNT_NEXTK]):
                    fst[FS_T] = t
                    fst[FS_H] = h
                    return ST_NOSLOT
                cnt[CNT_NEXTK] += 1
        # ---- one accepted DOP853 step ----
        rejected = False
        h_try = h
        while True:
            hh = min(h, hmax)
            last = False
            if t + hh >= t_end:
                hh = t_end - t
                last = True
            if hh < 1e-15 * max(1.0, abs(t)):
                fst[FS_T] = t
                fst[FS_H] = h
                return ST_HMIN
            for st in range(1, _NS):
                for i in range(ny):
                    acc = 0.0
                    for jj in range(st):
                        acc += _RA[st, jj] * K[jj, i]
                    ytmp[i] = y[i] + hh * acc
                rhs(ytmp, A, Iv, w, sig, aC, fp, K[st], ws, nt)
            for i in range(ny):
                acc = 0.0
                for jj in range(_NS):
                    acc += _RB[jj] * K[jj, i]
                ynew[i] = y[i] + hh * acc
            rhs(ynew, A, Iv, w, sig, aC, fp, K[_NS], ws, nt)
            cnt[CNT_NFEV] += _NS
            e5 = 0.0
            e3 = 0.0
            for i in range(nerr):
                a1 = abs(y[i])
                a2 = abs(ynew[i])
                mag = a1 if a1 > a2 else a2
                if i < N and mag > math.pi:
                    mag = math.pi
                sc = atol + rtol * mag
                s5 = 0.0
                s3 = 0.0
                for jj in range(_NS + 1):
                    s5 += _E5[jj] * K[jj, i]
                    s3 += _E3[jj] * K[jj, i]
                s5 /= sc
                s3 /= sc
                e5 += s5 * s5
                e3 += s3 * s3
            if e5 == 0.0 and e3 == 0.0:
                err = 0.0
            else:
                err = hh * e5 / math.sqrt((e5 + 0.01 * e3) * nerr)
            if err <= 1.0:
                if err == 0.0:
                    fac = _MAX_FACTOR
                else:
                    fac = min(_MAX_FACTOR, _SAFETY * err ** (-1.0 / 8.0))
                if rejected:
                    fac = min(1.0, fac)
                h = hh * fac
                if last and not rejected and h_try > h:
                    h = h_try  # a step shortened to land on t_end says nothing about h
                break
            fac = max(_MIN_FACTOR, _SAFETY * err ** (-1.0 / 8.0))
            h = hh * fac
            rejected = True
            cnt[CNT_NREJ] += 1
        cnt[CNT_NSTEP] += 1
        told = t
        tnew = t_end if last else t + hh
        # ---- events within (told, tnew] ----
        dense_ok = False
        t_lo = told
        ev_t = 0.0
        ev_j = -1
        while True:
            best_t = 1e300
            best_j = -1
            best_rel = False
            for j in range(sph.shape[0]):
                if sph[j, SP_STATUS] != 1.0 or sph[j, SP_T0] > t_lo:
                    continue
                g_hi = sphere_gap(ynew, tnew, sph, j, fp, N)
                if g_hi > 0.0:
                    continue
                if not dense_ok:
                    _make_dense(K, F, y, ynew, hh, ytmp, A, Iv, w, sig, aC, fp, ws, ny, nt)
                    cnt[CNT_NFEV] += 3
                    dense_ok = True
                g_lo = _gap_at(t_lo, F, y, told, hh, ynew, tnew, ytmp, sph, j, fp, N, ny)
                if g_lo <= 0.0:
                    continue
                # Illinois false position on [a, b], g(a) > 0 >= g(b)
                a = t_lo
                b = tnew
                ga = g_lo
                gb = g_hi
                side = 0
                for it in range(200):
                    if b - a <= 1e-13 * max(1.0, abs(b)):
                        break
                    c = (a * gb - b * ga) / (gb - ga)
                    if not (a < c < b):
                        c = 0.5 * (a + b)
                    gc = _gap_at(c, F, y, told, hh, ynew, tnew, ytmp, sph, j, fp, N, ny)
                    if gc > 0.0:
                        a = c
                        ga = gc
                        if side == 1:
                            gb *= 0.5
                        side = 1
                    else:
                        b = c
                        gb = gc
                        if side == -1:
                            ga *= 0.5
                        side = -1
                if b < best_t:
                    best_t = b
                    best_j = j
            if sched == 1:
                target = fp[FP_THSTAR] + two_pi * (cnt[CNT_NEXTK] - 1)
                r_hi = ynew[0] - target
                if r_hi >= 0.0:
                    if not dense_ok:
                        _make_dense(K, F, y, ynew, hh, ytmp, A, Iv, w, sig, aC, fp, ws, ny, nt)
                        cnt[CNT_NFEV] += 3
                        dense_ok = True
                    r_lo = _crank_at(t_lo, F, y, told, hh, ynew, tnew, ytmp, ny) - target
                    if r_lo < 0.0:
                        a = t_lo
                        b = tnew
                        ga = r_lo
                        gb = r_hi
                        side = 0
                        for it in range(200):
                            if b - a <= 1e-13 * max(1.0, abs(b)):
                                break
                            c = (a * gb - b * ga) / (gb - ga)
                            if not (a < c < b):
                                c = 0.5 * (a + b)
                            gc = _crank_at(c, F, y, told, hh, ynew, tnew, ytmp, ny) - target
                            if gc < 0.0:
                                a = c
                                ga = gc
                                if side == 1:
                                    gb *= 0.5
                                side = 1
                            else:
                                b = c
                                gb = gc
                                if side == -1:
                                    ga *= 0.5
                                side = -1
                        if b < best_t:
                            best_t = b
                            best_j = -1
                            best_rel = True
            if best_t == 1e300:
                break
            if best_rel:
                if not _add_sphere(sph, best_t, fp, cnt[CNT_NEXTK]):
                    fst[FS_T] = t
                    fst[FS_H] = h
                    return ST_NOSLOT
                cnt[CNT_NEXTK] += 1
                t_lo = best_t
                continue
            # impact candidate: verify contact (the gap function jumps off the rod's ends)
            gval = _gap_at(best_t, F, y, told, hh, ynew, tnew, ytmp, sph, best_j, fp, N, ny)
            if abs(gval) > 1e-6:
                sph[best_j, SP_STATUS] = 0.0
                t_lo = best_t
                continue
            ev_t = best_t
            ev_j = best_j
            break
        t_seg = ev_t if ev_j >= 0 else tnew
        # ---- samples in (told, t_seg] ----
        if samp_dt > 0.0:
            while cnt[CNT_NSAMP] < nsmax:
                ti = samp_t0 + cnt[CNT_ISAMP] * samp_dt
                if ti > t_seg:
                    break
                if ti == tnew:
                    for i in range(ny):
                        samples[cnt[CNT_NSAMP], i] = ynew[i]
                else:
                    if not dense_ok:
                        _make_dense(K, F, y, ynew, hh, ytmp, A, Iv, w, sig, aC, fp, ws, ny, nt)
                        cnt[CNT_NFEV] += 3
                        dense_ok = True
                    _dense(F, y, (ti - told) / hh, ytmp, ny)
                    for i in range(ny):
                        samples[cnt[CNT_NSAMP], i] = ytmp[i]
                cnt[CNT_NSAMP] += 1
                cnt[CNT_ISAMP] += 1
        if ev_j >= 0:
            _dense(F, y, (ev_t - told) / hh, ytmp, ny)
            for i in range(ny):
                y[i] = ytmp[i]
            t = ev_t
            row = log[cnt[CNT_NIMP]]
            if impact(y, t, sph, ev_j, A, Iv, sig, aC, fp, ip, row, ws, nt) == 1:
                cnt[CNT_NIMP] += 1
                project(y, A, Iv, sig, aC, ws, nt)
            else:
                cnt[CNT_NSKIP] += 1
                sph[ev_j, SP_STATUS] = 2.0 if ip[IP_REIMP] != 0 else 0.0
            rhs(y, A, Iv, w, sig, aC, fp, K[0], ws, nt)
            cnt[CNT_NFEV] += 1
            if ip[IP_STOPIMP] != 0:
                status = ST_IMPACT
                break
        else:
            for i in range(ny):
                y[i] = ynew[i]
                K[0, i] = K[_NS, i]
            t = tnew
        # ---- sphere housekeeping ----
        for j in range(sph.shape[0]):
            stj = sph[j, SP_STATUS]
            if stj == 0.0 or sph[j, SP_T0] > t:
                continue
            xs, ys = _sphere_pos(sph, j, t, g)
            if ys < fp[FP_YDEAD]:
                sph[j, SP_STATUS] = 0.0
            elif stj == 2.0:
                if sphere_gap(y, t, sph, j, fp, N) > 1e-7:
                    sph[j, SP_STATUS] = 1.0
        # ---- periodic projection ----
        if t >= fst[FS_TPROJ]:
            project(y, A, Iv, sig, aC, ws, nt)
            rhs(y, A, Iv, w, sig, aC, fp, K[0], ws, nt)
            cnt[CNT_NFEV] += 1
            while fst[FS_TPROJ] <= t:
                fst[FS_TPROJ] += fp[FP_TPROJ]
    fst[FS_T] = t
    fst[FS_H] = h
    return status

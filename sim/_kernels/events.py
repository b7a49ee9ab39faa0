"""The events of a step: the DOP853 dense output, the sphere gap and the crank angle between
the step's ends, one Illinois root finder for both, and a new sphere in the table; and the
Runge-Kutta stage loop (`rk_stages`) that the step and the dense output share.
"""
from numba import njit

from .layout import (FP_XDROP, FP_YREL, SP_ID, SP_NIMP, SP_STATUS, SP_T0, SP_VX, SP_VY, SP_X0, SP_Y0)
from .mechanics import rhs, sphere_gap
from .tableau import _NS, _RA, _RD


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


@njit(cache=True, inline="always")
def rk_stages(K, y, hh, ytmp, first, stop, A, Iv, w, sig, aC, fp, ws, ny, nt):
    """The Runge-Kutta stages first..stop-1 of a step of size hh from y: K[st] = rhs(y + hh
    sum_{j<st} a[st, j] K[j]) (the step's own stages 1.._NS-1, the dense output's _NS+1..15)."""
    for st in range(first, stop):
        for i in range(ny):
            acc = 0.0
            for jj in range(st):
                acc += _RA[st, jj] * K[jj, i]
            ytmp[i] = y[i] + hh * acc
        rhs(ytmp, A, Iv, w, sig, aC, fp, K[st], ws, nt)


@njit(cache=True)
def _make_dense(K, F, y, ynew, hh, ytmp, A, Iv, w, sig, aC, fp, ws, ny, nt):
    """Extra stages and interpolation coefficients F of the accepted step (3 RHS calls)."""
    rk_stages(K, y, hh, ytmp, _NS + 1, 16, A, Iv, w, sig, aC, fp, ws, ny, nt)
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
def _event_value(kind, tq, F, yold, told, h, ynew, tnew, ytmp, sph, j, fp, N, ny, target):
    """The event function at tq, positive before the event: the gap of sphere j (kind 0), or
    minus the crank angle's distance past `target` (kind 1, the crank-driven drop schedule)."""
    if kind == 0:
        return _gap_at(tq, F, yold, told, h, ynew, tnew, ytmp, sph, j, fp, N, ny)
    return -(_crank_at(tq, F, yold, told, h, ynew, tnew, ytmp, ny) - target)


@njit(cache=True)
def _locate(kind, a, b, fa, fb, F, yold, told, h, ynew, tnew, ytmp, sph, j, fp, N, ny, target):
    """Illinois false position on [a, b] with f(a) > 0 >= f(b) (f: `_event_value`): the upper
    end of the final bracket, the first time at or after the event (to 1e-13 relative)."""
    side = 0
    for _ in range(200):
        if b - a <= 1e-13 * max(1.0, abs(b)):
            break
        c = (a * fb - b * fa) / (fb - fa)
        if not (a < c < b):
            c = 0.5 * (a + b)
        fc = _event_value(kind, c, F, yold, told, h, ynew, tnew, ytmp, sph, j, fp, N, ny, target)
        if fc > 0.0:
            a = c
            fa = fc
            if side == 1:
                fb *= 0.5
            side = 1
        else:
            b = c
            fb = fc
            if side == -1:
                fa *= 0.5
            side = -1
    return b

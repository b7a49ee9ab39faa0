"""The integration loop: DOP853 steps with the standard step-size control, event location,
impacts, sampling onto the output grid, and the stop conditions.
"""
import math

import numpy as np
from numba import njit

from .events import _add_sphere, _crank_at, _dense, _gap_at, _locate, _make_dense, rk_stages
from .impact import impact
from .layout import (CNT_ISAMP, CNT_NEXTK, CNT_NFEV, CNT_NIMP, CNT_NREJ, CNT_NSAMP, CNT_NSKIP,
                     CNT_NSTEP, FP_ATOL, FP_DTDROP, FP_G, FP_HMAX, FP_RTOL, FP_THSTAR, FP_TPROJ,
                     FP_TR0, FP_YDEAD, FS_H, FS_T, FS_TPROJ, IP_REIMP, IP_SCHED, IP_STOPIMP,
                     SP_STATUS, SP_T0, ST_DONE, ST_HMIN, ST_IMPACT, ST_LOGFULL, ST_NOSLOT)
from .mechanics import _sphere_pos, project, rhs, sphere_gap
from .tableau import _E3, _E5, _NS, _RB

_SAFETY = 0.9
_MIN_FACTOR = 0.2
_MAX_FACTOR = 10.0


@njit(cache=True)
def integrate(y, t_end, fst, cnt, sph, A, Iv, w, sig, aC, fp, ip,
              samp_t0, samp_dt, samples, log, nt):
    """Integrate from fst[FS_T] to t_end (s), in place on y, fst, cnt, sph.

    Stops at t_end (ST_DONE), after an impact if ip[IP_STOPIMP] (ST_IMPACT), when the impact
    log is full (ST_LOGFULL), when no sphere slot is free (ST_NOSLOT) or on step underflow
    (ST_HMIN). Samples y at t_i = samp_t0 + i samp_dt, i = cnt[CNT_ISAMP], ... into
    samples[cnt[CNT_NSAMP]] (no sampling if samp_dt <= 0).

    Each pass of the loop: the clock schedule's releases due, one accepted step (`_step`), the
    first event within it (`_first_event`), the samples up to the event or the step's end
    (`_sample_step`), the impact or the step's end, the spheres' housekeeping and the periodic
    projection. The helpers are inlined (numba inline="always"): the same operations in the same
    order as one function.
    """
    N = len(nt)
    ny = 2 * N + 2
    ws = np.empty((N + 6, N))
    K = np.empty((16, ny))
    F = np.empty((7, ny))
    ynew = np.empty(ny)
    ytmp = np.empty(ny)
    g = fp[FP_G]
    sched = ip[IP_SCHED]
    t = fst[FS_T]
    h = fst[FS_H]
    nlmax = log.shape[0]
    rhs(y, A, Iv, w, sig, aC, fp, K[0], ws, nt)
    cnt[CNT_NFEV] += 1
    # samples exactly at the start time
    if samp_dt > 0.0:
        _sample_start(y, t, samp_t0, samp_dt, samples, cnt, ny)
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
            if not _release_due(sph, fp, cnt, t):
                fst[FS_T] = t
                fst[FS_H] = h
                return ST_NOSLOT
        # ---- one accepted DOP853 step ----
        ok, hh, h, last = _step(y, ynew, ytmp, K, t, t_end, h, A, Iv, w, sig, aC, fp, ws, cnt, nt)
        if not ok:
            fst[FS_T] = t
            fst[FS_H] = h
            return ST_HMIN
        cnt[CNT_NSTEP] += 1
        told = t
        tnew = t_end if last else t + hh
        # ---- events within (told, tnew] ----
        ok, ev_t, ev_j, dense_ok = _first_event(y, ynew, ytmp, K, F, told, tnew, hh, sph, A, Iv,
                                                w, sig, aC, fp, ws, cnt, sched, nt)
        if not ok:
            fst[FS_T] = t
            fst[FS_H] = h
            return ST_NOSLOT
        t_seg = ev_t if ev_j >= 0 else tnew
        # ---- samples in (told, t_seg] ----
        if samp_dt > 0.0:
            _sample_step(y, ynew, ytmp, K, F, told, tnew, t_seg, hh, dense_ok, samp_t0, samp_dt,
                         samples, A, Iv, w, sig, aC, fp, ws, cnt, nt)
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
        _housekeeping(sph, y, t, fp, g, N)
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


@njit(cache=True, inline="always")
def _sample_start(y, t, samp_t0, samp_dt, samples, cnt, ny):
    """The output samples due at or before the start time t: y itself."""
    nsmax = samples.shape[0]
    while cnt[CNT_NSAMP] < nsmax:
        ti = samp_t0 + cnt[CNT_ISAMP] * samp_dt
        if ti > t:
            break
        for i in range(ny):
            samples[cnt[CNT_NSAMP], i] = y[i]
        cnt[CNT_NSAMP] += 1
        cnt[CNT_ISAMP] += 1


@njit(cache=True, inline="always")
def _release_due(sph, fp, cnt, t):
    """Clock schedule: the spheres whose release time has come by t; False if no slot is free."""
    while fp[FP_TR0] + cnt[CNT_NEXTK] * fp[FP_DTDROP] <= t:
        if not _add_sphere(sph, fp[FP_TR0] + cnt[CNT_NEXTK] * fp[FP_DTDROP], fp, cnt[CNT_NEXTK]):
            return False
        cnt[CNT_NEXTK] += 1
    return True


@njit(cache=True, inline="always")
def _step(y, ynew, ytmp, K, t, t_end, h, A, Iv, w, sig, aC, fp, ws, cnt, nt):
    """One accepted DOP853 step from t with trial size h (at most hmax, ending at t_end at the
    latest): ynew and the stages K filled. Returns (ok, hh, h, last): the step taken, the next
    trial size, whether it ends at t_end; ok False on step-size underflow (h then the size
    that underflowed)."""
    N = len(nt)
    ny = 2 * N + 2
    nerr = 2 * N
    rtol = fp[FP_RTOL]
    atol = fp[FP_ATOL]
    hmax = fp[FP_HMAX]
    rejected = False
    h_try = h
    while True:
        hh = min(h, hmax)
        last = False
        if t + hh >= t_end:
            hh = t_end - t
            last = True
        if hh < 1e-15 * max(1.0, abs(t)):
            return False, hh, h, last
        rk_stages(K, y, hh, ytmp, 1, _NS, A, Iv, w, sig, aC, fp, ws, ny, nt)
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
            return True, hh, h, last
        fac = max(_MIN_FACTOR, _SAFETY * err ** (-1.0 / 8.0))
        h = hh * fac
        rejected = True
        cnt[CNT_NREJ] += 1


@njit(cache=True, inline="always")
def _first_event(y, ynew, ytmp, K, F, told, tnew, hh, sph, A, Iv, w, sig, aC, fp, ws, cnt, sched,
                 nt):
    """The first impact within (told, tnew] (crank schedule: the releases before it are made on
    the way). Returns (ok, ev_t, ev_j, dense_ok): ev_j the sphere (-1: none), dense_ok whether
    the dense output F was made; ok False when a release found no free sphere slot."""
    N = len(nt)
    ny = 2 * N + 2
    two_pi = 2.0 * math.pi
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
            b = _locate(0, t_lo, tnew, g_lo, g_hi, F, y, told, hh, ynew, tnew, ytmp, sph, j,
                        fp, N, ny, 0.0)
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
                if r_lo < 0.0:  # the event function is minus the residual: > 0 before
                    b = _locate(1, t_lo, tnew, -r_lo, -r_hi, F, y, told, hh, ynew, tnew,
                                ytmp, sph, -1, fp, N, ny, target)
                    if b < best_t:
                        best_t = b
                        best_j = -1
                        best_rel = True
        if best_t == 1e300:
            return True, ev_t, ev_j, dense_ok
        if best_rel:
            if not _add_sphere(sph, best_t, fp, cnt[CNT_NEXTK]):
                return False, ev_t, ev_j, dense_ok
            cnt[CNT_NEXTK] += 1
            t_lo = best_t
            continue
        # impact candidate: verify contact (the gap function jumps off the rod's ends)
        gval = _gap_at(best_t, F, y, told, hh, ynew, tnew, ytmp, sph, best_j, fp, N, ny)
        if abs(gval) > 1e-6:
            sph[best_j, SP_STATUS] = 0.0
            t_lo = best_t
            continue
        return True, best_t, best_j, dense_ok


@njit(cache=True, inline="always")
def _sample_step(y, ynew, ytmp, K, F, told, tnew, t_seg, hh, dense_ok, samp_t0, samp_dt, samples,
                 A, Iv, w, sig, aC, fp, ws, cnt, nt):
    """The output samples in (told, t_seg] of the step told -> tnew: the step's end itself, or
    the dense output (made here if the events did not need it)."""
    N = len(nt)
    ny = 2 * N + 2
    nsmax = samples.shape[0]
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


@njit(cache=True, inline="always")
def _housekeeping(sph, y, t, fp, g, N):
    """Spheres below the dead level are removed; a sphere that bounced off (status 2) can hit
    again once it is clear of the rod."""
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

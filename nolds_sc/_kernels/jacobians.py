"""Local linear maps from neighbourhoods and the QR chain of the Lyapunov spectrum.

local_jacobians         least-squares (ridge) Jacobian of each reference point's neighbourhood
qr_chain                exponents from the QR decomposition of a chain of Jacobians
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def local_jacobians(points, refs, idx, evolve, ridge):
    """Least-squares Jacobians J_q with (X[j+e] - X[i+e]) ~ J_q (X[j] - X[i]) over the neighbours
    j = idx[q, :] (>= 0) of i = refs[q], e = evolve. Differences are centred on the neighbourhood
    means (an affine fit). A ridge of `ridge` times the trace/m of the normal matrix keeps
    degenerate neighbourhoods solvable. Returns (J, n_used): J of shape (n_refs, m, m).
    """
    nq = refs.shape[0]
    m = points.shape[1]
    k = idx.shape[1]
    J = np.zeros((nq, m, m))
    used = np.zeros(nq, np.int64)
    resid = np.full(nq, np.nan)
    dx = np.empty((k, m))
    dy = np.empty((k, m))
    for q in range(nq):
        i = refs[q]
        n = 0
        for s in range(k):
            j = idx[q, s]
            if j < 0:
                continue
            for c in range(m):
                dx[n, c] = points[j, c] - points[i, c]
                dy[n, c] = points[j + evolve, c] - points[i + evolve, c]
            n += 1
        used[q] = n
        if n < m + 1:
            continue
        mx = np.zeros(m)
        my = np.zeros(m)
        for r in range(n):
            for c in range(m):
                mx[c] += dx[r, c]
                my[c] += dy[r, c]
        mx /= n
        my /= n
        A = np.zeros((m, m))
        B = np.zeros((m, m))
        for r in range(n):
            for a in range(m):
                xa = dx[r, a] - mx[a]
                for b in range(m):
                    A[a, b] += xa * (dx[r, b] - mx[b])
                    B[a, b] += xa * (dy[r, b] - my[b])
        tr = 0.0
        for a in range(m):
            tr += A[a, a]
        for a in range(m):
            A[a, a] += ridge * tr / m
        Jt = np.linalg.solve(A, B)  # A Jt = B, J = Jt^T
        for a in range(m):
            for b in range(m):
                J[q, a, b] = Jt[b, a]
        # relative residual of the fit: |dY - J dX| / |dY| over the centred neighbourhood
        num = 0.0
        den = 0.0
        for r in range(n):
            for a in range(m):
                pred = 0.0
                for b in range(m):
                    pred += J[q, a, b] * (dx[r, b] - mx[b])
                e = (dy[r, a] - my[a]) - pred
                num += e * e
                den += (dy[r, a] - my[a]) ** 2
        if den > 0:
            resid[q] = math.sqrt(num / den)
    return J, used, resid


@njit(cache=True)
def qr_chain(J):
    """Accumulate ln|R_ii| of the QR decomposition along the product J[n-1] ... J[1] J[0].

    Returns logs of shape (n, m): per step the log stretching of each Gram-Schmidt direction.
    """
    n, m, _ = J.shape
    Q = np.eye(m)
    logs = np.zeros((n, m))
    for t in range(n):
        Z = J[t] @ Q
        Qn, R = np.linalg.qr(Z)
        for a in range(m):
            r = R[a, a]
            if r < 0:
                for b in range(m):
                    Qn[b, a] = -Qn[b, a]
                r = -r
            logs[t, a] = math.log(r) if r > 0 else -np.inf
        Q = np.ascontiguousarray(Qn)
    return logs

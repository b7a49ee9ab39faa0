"""numba kernel of the 0-1 test (private; nolds_sc.zero_one validates).

translation   z(n) = sum_{j<=n} phi(j) e^{ijc} and the prefix sums of |z|^2, in one pass
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def translation(phi, c):
    """(z, csum): z[n-1] = sum_{j=1}^{n} phi[j-1] e^{i j c}; csum[0] = 0, csum[n] = sum_{k<n} |z[k]|^2.
    Every e^{ijc} is evaluated directly (no rotation recurrence, so no accumulated phase error)."""
    n = phi.shape[0]
    z = np.empty(n, np.complex128)
    csum = np.empty(n + 1)
    csum[0] = 0.0
    p = 0.0
    q = 0.0
    acc = 0.0
    for j in range(n):
        a = c * (j + 1)
        p += phi[j] * math.cos(a)
        q += phi[j] * math.sin(a)
        z[j] = complex(p, q)
        acc += p * p + q * q
        csum[j + 1] = acc
    return z, csum

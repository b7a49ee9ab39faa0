"""Naive twins: the numba right-hand side against a direct numpy saddle-point solve."""
import numpy as np
import pytest

import sim
from sim import _kernels as kn
from sim.integrator import _fp
from sim.model import build_model, mass_matrix


def _naive_rhs(m, y):
    """Spec 1.4-1.7 written out: [[M, G^T], [G, 0]] [qdd; -lam] = [f; gamma]."""
    p = m.params
    N = m.N
    q, qd = y[:N], y[N:2 * N]
    s, c = np.sin(q), np.cos(q)
    M = mass_matrix(m, q)
    S = -np.outer(s, c) + np.outer(m.sig * c, m.sig * s)      # S_mk = e'_m . e_k
    K = np.zeros((N, N))
    for i in range(1, N - 1):
        K[i, i] += 1
        K[i + 1, i + 1] += 1
        K[i, i + 1] -= 1
        K[i + 1, i] -= 1
    f = (m.A * S) @ qd ** 2 - p.g_m_s2 * m.w * m.sig * c - m.kt * K @ q - m.ct * K @ qd
    tm = p.M0_N_m * (1 - qd[0] / p.omega0_rad_s)
    f[0] += tm
    G = m.aC * m.sig * c
    gamma = np.sum(m.aC * m.sig * s * qd ** 2)
    big = np.zeros((N + 1, N + 1))
    big[:N, :N] = M
    big[:N, N] = G
    big[N, :N] = G
    sol = np.linalg.solve(big, np.concatenate([f, [gamma]]))
    return np.concatenate([qd, sol[:N], [tm * qd[0], -m.ct * qd @ K @ qd]])


@pytest.mark.parametrize("p", [sim.aluminum(), sim.steel(kt_rule="beam", zeta=0.02),
                               sim.aluminum(n_segments=9, l_m=0.035, impact_link=6)])
def test_rhs_matches_naive_twin(p):
    m = build_model(p)
    rng = np.random.default_rng(1)
    fp = _fp(p, m, 1e-9, 1e-11)
    ws = np.empty((m.N + 6, m.N))
    out = np.empty(2 * m.N + 2)
    for _ in range(5):
        y = np.concatenate([rng.uniform(-0.4, 0.4, m.N), rng.normal(0, 20, m.N), [0, 0]])
        y[0] = rng.uniform(0, 2 * np.pi)
        kn.rhs(y, m.A, m.Iv, m.w, m.sig, m.aC, fp, out, ws, kn.size_tag(m.N))
        ref = _naive_rhs(m, y)
        np.testing.assert_allclose(out, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())


def test_the_written_out_dop853_tableau_is_scipys():
    """sim/_kernels/tableau.py holds the DOP853 coefficients so that the simulator imports no
    private SciPy module; they must be SciPy's exactly (Hairer, Norsett & Wanner's table)."""
    dc = pytest.importorskip("scipy.integrate._ivp.dop853_coefficients")
    from sim._kernels import tableau

    assert tableau._NS == dc.N_STAGES
    for ours, theirs in [(tableau._RA, dc.A), (tableau._RB, dc.B), (tableau._RC, dc.C),
                         (tableau._E3, dc.E3), (tableau._E5, dc.E5), (tableau._RD, dc.D)]:
        np.testing.assert_array_equal(ours, np.asarray(theirs, dtype=np.float64))


def test_the_simulator_imports_no_private_scipy_module():
    import ast
    import pathlib

    root = pathlib.Path(__file__).resolve().parents[2] / "sim"
    for path in root.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                names = [node.module or ""] if isinstance(node, ast.ImportFrom) else \
                    [a.name for a in node.names]
                assert not any("scipy" in n and "._" in n for n in names), (path, names)

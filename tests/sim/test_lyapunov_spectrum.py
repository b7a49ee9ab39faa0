"""The model's Lyapunov spectrum (issue #15 item 1): k = 1 is sim.lyapunov, the Gram-Schmidt
frame, the Kaplan-Yorke dimension, and the sum of all 14 exponents against the phase-space
contraction computed without perturbations (analytic formulas checked against
finite-difference Jacobian determinants of the integrated map)."""
import json
import math

import numpy as np
import pytest

import sim
from sim import _kernels as kn
from sim.cli import main
from sim.integrator import Trajectory
from sim.lyapunov import _set_from_z, _z
from sim.spectrum import (_mgs, flow_divergence, kaplan_yorke, ln_det_impact,
                          ln_det_reduced_mass, lyapunov_spectrum)


# ------------------------------------------------------------------ k = 1 is sim.lyapunov --

def test_k1_without_substeps_is_sim_lyapunov_exactly():
    p = sim.aluminum(30.0)
    a = sim.lyapunov(p, renormalisations=30, transient_revolutions=5)
    b = lyapunov_spectrum(p, k=1, renormalisations=30, transient_revolutions=5, substeps=1)
    # same calls in the same order: the same floating-point numbers
    assert b.exponents[0] == a.exponent
    np.testing.assert_array_equal(b.running[:, 0], a.running)
    np.testing.assert_array_equal(b.t_s, a.t_s)
    assert b.n_renormalisations == a.n_renormalisations
    assert b.stderr[0] == pytest.approx(a.stderr, rel=1e-12)
    assert b.mean_revolution_s == pytest.approx(a.mean_revolution_s, rel=1e-12)


# ---------------------------------------------------------------- modified Gram-Schmidt --

def _random_frames():
    rng = np.random.default_rng(5)
    out = [rng.standard_normal((14, k)) for k in (1, 3, 14)]
    # ill-conditioned: columns that have nearly collapsed onto one direction, as k
    # perturbations do after a few revolutions without re-orthonormalisation
    base = rng.standard_normal((14, 1))
    out.append(base + 1e-7 * rng.standard_normal((14, 6)))
    return out


@pytest.mark.parametrize("D", _random_frames())
def test_mgs_is_a_qr_decomposition(D):
    V, r = _mgs(D)
    Q = V / r
    k = D.shape[1]
    # orthonormal columns: modified Gram-Schmidt loses orthogonality only as eps * cond(D)
    # (Bjorck 1967), about 1e-9 for the collapsed frame (cond ~ 1e7), 1e-15 for the others
    tol = 1e-15 * np.linalg.cond(D) * 10
    np.testing.assert_allclose(Q.T @ Q, np.eye(k), atol=tol)
    # D = Q R with R upper triangular and R_ii = r_i > 0
    R = Q.T @ D
    assert np.all(r > 0)
    np.testing.assert_allclose(np.tril(R, -1), 0.0, atol=tol * np.abs(D).max())
    scale = tol * np.abs(D).max()
    np.testing.assert_allclose(np.diag(R), r, rtol=1e-12, atol=scale)
    np.testing.assert_allclose(Q @ np.triu(R), D, atol=1e-12 * np.abs(D).max())
    # naive twin: |diag R| of numpy's Householder QR (both accurate to ~ eps cond(D) |D|)
    Rh = np.linalg.qr(D, mode="r")
    np.testing.assert_allclose(np.abs(np.diag(Rh)), r, rtol=1e-12, atol=scale)
    if np.linalg.cond(D) < 1e6:  # the product of the R_ii is the k-volume of the frame
        assert np.sum(np.log(r)) == pytest.approx(0.5 * np.linalg.slogdet(D.T @ D)[1],
                                                  abs=1e-9)


# ------------------------------------------------------------------------ Kaplan-Yorke --

def test_kaplan_yorke_published_examples():
    # Lorenz (sigma 10, r 28, b 8/3): exponents 0.906, 0, -14.572 nats/s (Wolf et al. 1985,
    # Table 1 gives 2.06 for the Lyapunov dimension): D = 2 + 0.906/14.572
    d, ok = kaplan_yorke([0.906, 0.0, -14.572])
    assert ok and d == pytest.approx(2 + 0.906 / 14.572) and round(d, 2) == 2.06
    # Henon map (a 1.4, b 0.3): 0.419, -1.623 nats/iteration (Wolf et al. 1985): D = 1.258
    d, ok = kaplan_yorke([-1.623, 0.419])  # any order
    assert ok and d == pytest.approx(1 + 0.419 / 1.623) and round(d, 2) == 1.26
    # a sum still positive at the end: only "> k" is known
    d, ok = kaplan_yorke([1.0, 0.5, -0.2])
    assert not ok and math.isnan(d)
    # a stable fixed point has dimension 0; a limit cycle (0, -1) has 1
    assert kaplan_yorke([-1.0, -2.0]) == (0.0, True)
    assert kaplan_yorke([0.0, -1.0]) == (1.0, True)


# --------------------------------------- contraction formulas against finite differences --

def _state_after_transient():
    p = sim.aluminum(30.0)
    tr = Trajectory(p, rtol=1e-12, atol=1e-14)
    tr.advance(3 * p.drop_period_s)
    return p, tr


def _fd_ln_det(tr, t_end, h, n_imp):
    """ln |det| of the map z(t) -> z(t_end) by central differences in each of the 14
    coordinates (each copy with its own event detection)."""
    p = tr.params
    n, w0 = p.n_segments, p.omega0_rad_s
    z0 = _z(tr, n, w0)
    J = np.empty((2 * n, 2 * n))
    for j in range(2 * n):
        cols = []
        for s in (+1, -1):
            c = tr.copy()
            dz = np.zeros(2 * n)
            dz[j] = s * h
            _set_from_z(c, z0 + dz, n, w0)
            _, imp, _ = c.advance(t_end)
            assert imp.shape[0] == n_imp
            cols.append(_z(c, n, w0))
        J[:, j] = (cols[0] - cols[1]) / (2 * h)
    return np.linalg.slogdet(J)[1]


FD_STEPS = (1e-5, 3e-6, 1e-6, 3e-7)


def _fd_median(tr, t_end, n_imp):
    """Median of the finite-difference ln |det| over four steps h, and the median absolute
    deviation of the four: the adaptive integrator's step control branches differently for the
    perturbed copies, so a single h can be off by 1e-3 (measured on an AMD EPYC: -2.49687 at
    h = 1e-6 against -2.49602 ... -2.49614 at the other three, analytic -2.49603)."""
    v = np.array([_fd_ln_det(tr, t_end, h, n_imp) for h in FD_STEPS])
    med = float(np.median(v))
    return med, float(np.median(np.abs(v - med)))


def _analytic_ln_det(tr, t_end, n_samples=4000):
    """-int tr(D W) dt - Delta ln det M_red + sum of ln|det S| along one reference copy."""
    c = tr.copy()
    t0 = c.t
    N = c.model.N
    dt = (t_end - t0) / n_samples
    q0 = c.y[:N].copy()
    _, imp, smp = c.advance(t_end, samp_t0=t0, samp_dt=dt, n_samples=n_samples + 1,
                            samp_index=0)
    t = t0 + dt * np.arange(smp.shape[0])
    q = smp[:, :N]
    if t[-1] < t_end:
        t = np.append(t, c.t)
        q = np.vstack([q, c.y[:N]])
    div = flow_divergence(c.model, q)
    flow = float(np.sum(0.5 * (div[1:] + div[:-1]) * np.diff(t)))
    lnm = ln_det_reduced_mass(c.model, np.vstack([q0, c.y[:N]]))
    jumps = float(np.sum(ln_det_impact(imp[:, kn.L_WTOT], imp[:, kn.L_WS],
                                       c.params.e_restitution)))
    return flow - (lnm[1] - lnm[0]) + jumps, flow, jumps, imp.shape[0]


def test_flow_contraction_matches_finite_difference_determinant():
    # 20 ms of smooth flow (no impact): ln|det DPhi| = -int tr(D W) dt - Delta ln det M_red.
    # Measured: analytic -1.72917, finite differences -1.72916 (h = 1e-6) and -1.72921
    # (h = 3e-7); the flow integral alone is -2.08, so the boundary term (+0.35) is needed.
    # Tolerance 1e-3, against the median over four h (`_fd_median`; their spread is ~1e-4).
    p, tr = _state_after_transient()
    # go to just after an impact so that the next 20 ms are impact-free
    tr.advance(tr.t + 10 * p.drop_period_s, stop_at_impact=True)
    tr.advance(tr.t + 0.005)
    t_end = tr.t + 0.02
    an, flow, jumps, nimp = _analytic_ln_det(tr, t_end)
    assert nimp == 0 and jumps == 0.0
    assert flow < -1.0  # a real contraction (the motor), not a vanishing quantity
    fd, spread = _fd_median(tr, t_end, 0)
    assert spread < 5e-4
    assert an == pytest.approx(fd, abs=1e-3)
    assert abs(flow - fd) > 0.1


def test_impact_saltation_determinant_matches_finite_differences():
    # 4 ms around one impact: ln|det| = flow part + 2 ln|(w_s - e w_m)/(w_m + w_s)|.
    # Measured: analytic -2.49603 (impact term -2.111), finite differences -2.49605 (h = 1e-6)
    # and -2.49607 (h = 3e-7); a wrong impact formula (ln e^2 = -1.39, or one factor r only,
    # -1.06) would be off by 0.7 or more. Tolerance 1e-3 as above.
    p, tr = _state_after_transient()
    probe = tr.copy()
    _, imp, _ = probe.advance(tr.t + 10 * p.drop_period_s, stop_at_impact=True)
    t_imp = imp[-1, kn.L_T]
    tr.advance(t_imp - 0.002)
    t_end = t_imp + 0.002
    an, flow, jumps, nimp = _analytic_ln_det(tr, t_end)
    assert nimp == 1
    assert abs(jumps) > 0.3
    fd, spread = _fd_median(tr, t_end, 1)
    assert spread < 5e-4
    assert an == pytest.approx(fd, abs=1e-3)
    assert abs((an - jumps) - fd) > 0.3  # the impact term is needed


# ------------------------------------------- sum of the 14 exponents = the contraction --

def test_sum_of_all_14_exponents_equals_the_contraction_along_the_reference():
    # Along the same reference trajectory, sum_i ln R_ii = ln|det DPhi| exactly for exact
    # linearisation; what is left is finite-size and integrator noise in the most contracted
    # directions. Measured (aluminium 30 rad/s): -334.47 against -334.19 over 20 revolutions
    # with 20 renormalisations per revolution, -334.02 against -334.17 with 60, and -277.6
    # with only 5 (the motor direction, ~ -250 nats/s, then falls below the integration noise
    # between renormalisations); these settings (10 revolutions): -330.10 against -330.95;
    # 400 revolutions: -334.27 against -334.32, and steel 35 rad/s -128.21 against -128.81.
    # Tolerance 1 %: a few times the measured discrepancy, 1/17 of the failure at 5.
    r = lyapunov_spectrum(sim.aluminum(30.0), k=14, renormalisations=10, transient_revolutions=2)
    assert r.k == 14 and r.exponents.shape == (14,)
    assert r.contraction_rate < -50  # strongly dissipative (motor slope, e = 0.5)
    assert r.sum_exponents == pytest.approx(r.contraction_rate, rel=0.01)
    assert r.contraction_rate == pytest.approx(
        r.contraction_flow + r.contraction_impacts + r.contraction_boundary)
    assert r.contraction_impacts < 0  # every impact loses volume: 2 ln|...| < 0 here
    # descending up to the errors: the last (motor) exponent is by far the most negative
    assert r.exponents[-1] == r.exponents.min()
    assert r.exponents[0] > r.exponents[-1] + 100
    assert r.sum_exponents == pytest.approx(float(np.sum(r.exponents)))
    d = r.to_dict()
    assert len(d["exponents"]) == 14 and d["units"]["exponents"] == "nats/s"
    with pytest.raises(ValueError):
        r.exponents[0] = 0.0


@pytest.mark.slow
def test_too_few_renormalisations_miss_the_contraction():
    # the negative control of the test above: with 5 renormalisations per revolution the sum
    # of exponents misses the contraction by more than 5 %
    r = lyapunov_spectrum(sim.aluminum(30.0), k=14, renormalisations=10, transient_revolutions=2,
                          substeps=5)
    assert abs(r.sum_exponents - r.contraction_rate) > 0.05 * abs(r.contraction_rate)


@pytest.mark.slow
def test_leading_exponent_agrees_with_sim_lyapunov():
    # k = 3 with the default renormalisation between impacts: lambda1 within 3 combined
    # standard errors of sim.lyapunov on the same settings
    p = sim.steel(30.0)
    a = sim.lyapunov(p, renormalisations=300)
    b = lyapunov_spectrum(p, k=3, renormalisations=300)
    se = math.hypot(a.stderr, b.stderr[0])
    assert abs(b.exponents[0] - a.exponent) < 3 * se


# --------------------------------------------------------------------- input and CLI --

def test_rejects_bad_settings():
    p = sim.aluminum(30.0)
    with pytest.raises(ValueError, match="k = 15"):
        lyapunov_spectrum(p, k=15)
    with pytest.raises(ValueError, match="k = 0"):
        lyapunov_spectrum(p, k=0)
    with pytest.raises(ValueError, match="clock schedule"):
        lyapunov_spectrum(sim.aluminum(30.0, schedule="crank"), k=2)
    with pytest.raises(ValueError, match="allow_reimpact"):
        lyapunov_spectrum(sim.aluminum(allow_reimpact=True), k=2)
    with pytest.raises(ValueError, match="substeps"):
        lyapunov_spectrum(p, k=2, substeps=0)


def test_cli_spectrum_json_and_text(capsys, tmp_path):
    curve = tmp_path / "c.csv"
    rc = main(["lyap", "--material", "steel", "--omega0", "30", "--spectrum", "2",
               "--renormalisations", "10", "--transient-revolutions", "2", "--json", "--quiet",
               "--curve", str(curve)])
    assert rc == 0
    d = json.loads(capsys.readouterr().out)
    assert d["k"] == 2 and len(d["exponents"]) == 2 and len(d["stderr"]) == 2
    assert d["settings"]["renormalisations"] == 10
    assert "kaplan_yorke" in d and "contraction_rate" in d
    lines = curve.read_text().splitlines()
    assert lines[0] == "t_s,running_lambda1_nats_s,running_lambda2_nats_s"
    assert len(lines) == 1 + d["n_renormalisations"]
    rc = main(["lyap", "--spectrum", "1", "--renormalisations", "10", "--transient-revolutions",
               "2", "--quiet"])
    out = capsys.readouterr().out
    assert rc == 0 and "lambda1" in out and "Kaplan-Yorke dimension" in out


@pytest.mark.parametrize("k", ["0", "15"])
def test_cli_spectrum_out_of_range_exits_2(k, capsys):
    assert main(["lyap", "--spectrum", k, "--renormalisations", "10"]) == 2
    err = capsys.readouterr().err
    assert f"--spectrum {k}" in err and "[1, 14]" in err and "Traceback" not in err

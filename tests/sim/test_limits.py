"""Limits of the model (model-spec sections 5.5, 5.6, 5.8): rigid slider-crank, bending modes,
convergence in the number of segments."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import sim
from sim.model import bending_modes, build_model, mass_matrix, rigid_state


def _rigid_dev(kt_scale, t_end=0.1):
    p = sim.aluminum(30.0, kt_scale=kt_scale)
    r = sim.simulate(p, t_end=t_end, dt_out=1e-4, drop_spheres=False,
                     y0=rigid_state(p, 1.0, 30.0), all_states=True)
    n = p.n_segments
    q, qd = r.states[:, :n + 1], r.states[:, n + 1:]
    th1, w1 = q[:, 0], qd[:, 0]
    thr = np.arcsin(p.L1_m / p.L2_m * np.sin(th1))
    wr = p.L1_m * np.cos(th1) * w1 / (p.L2_m * np.cos(thr))
    xc = p.L1_m * np.cos(th1) + np.sqrt(p.L2_m ** 2 - (p.L1_m * np.sin(th1)) ** 2)
    dev_angle = np.max(np.abs(q[:, 1:] - thr[:, None]))
    dev_rate = np.max(np.abs(qd[:, 1:] - wr[:, None])) / 30.0
    dev_slider = np.max(np.abs(r.x_slider_m - xc))
    return p, r, dev_angle, dev_rate, dev_slider


def test_rigid_limit_kinematics():
    # spec 5.5: with k_t -> large the chain follows sin(theta_rod) = (L1/L2) sin(theta1),
    # x_C = L1 cos(theta1) + sqrt(L2^2 - L1^2 sin^2(theta1)); deviations O(1/k_t) plus
    # ripple O(k_t^-1/2). Angles and slider position deviate O(1/k_t): factor 100 in k_t must
    # shrink them ~100-fold (asserted > 50); the rates carry the ripple, amplitude O(1/k_t)
    # times frequency O(k_t^1/2), so they shrink ~sqrt(100) = 10-fold (asserted > 5).
    _, _, a2, r2, s2 = _rigid_dev(1e2)
    _, _, a4, r4, s4 = _rigid_dev(1e4)
    assert a2 / a4 > 50 and s2 / s4 > 50 and r2 / r4 > 5, (a2, a4, r2, r4, s2, s4)
    assert a4 < 1e-4 and s4 < 1e-5


def test_bending_channel_is_the_end_joint_angles_and_vanishes_in_the_rigid_limit():
    # bend_c5_rad = (Theta_6 - Theta_4) / 2 (paper numbering), the mean spring angle at the two
    # end joints of link 5; like every angle of the chain it deviates from the rigid motion by
    # O(1/k_t) (spec 5.5), so a factor 100 in k_t must shrink it ~100-fold (asserted > 50)
    p2, r2, _, _, _ = _rigid_dev(1e2)
    _, r4, _, _, _ = _rigid_dev(1e4)
    q = r2.states[:, :p2.n_segments + 1]
    assert np.array_equal(r2.bend_c5_rad, 0.5 * (q[:, 5] - q[:, 3]))
    assert np.max(np.abs(r2.bend_c5_rad)) / np.max(np.abs(r4.bend_c5_rad)) > 50


def test_rigid_limit_against_one_dof_equation():
    # spec 5.5: compare theta1(t) with the rigid 1-DOF equation of motion
    # J(th) th'' + J'(th) th'^2 / 2 = M0 (1 - th'/omega0) - dV_g/dth
    p, r, *_ = _rigid_dev(1e4)
    m = build_model(p)

    def qv(th):
        s = np.arcsin(p.L1_m / p.L2_m * np.sin(th))
        v = np.full(m.N, p.L1_m * np.cos(th) / (p.L2_m * np.cos(s)))
        q = np.full(m.N, s)
        q[0], v[0] = th, 1.0
        return q, v

    def J(th):
        q, v = qv(th)
        return v @ mass_matrix(m, q) @ v

    def Vg(th):
        q, _ = qv(th)
        return p.g_m_s2 * np.sum(m.w * m.sig * np.sin(q))

    def f(t, z):
        th, w = z
        h = 1e-6
        dJ = (J(th + h) - J(th - h)) / (2 * h)
        dV = (Vg(th + h) - Vg(th - h)) / (2 * h)
        return [w, (p.M0_N_m * (1 - w / p.omega0_rad_s) - dV - 0.5 * dJ * w * w) / J(th)]

    sol = solve_ivp(f, (0, r.t_s[-1]), [1.0, 30.0], t_eval=r.t_s, rtol=1e-11, atol=1e-12)
    assert np.max(np.abs(sol.y[0] - r.theta1_rad)) < 1e-4
    assert np.max(np.abs(sol.y[1] - r.omega1_rad_s)) < 1e-2 * 30


def test_first_bending_mode_against_euler_bernoulli():
    # spec 5.6 / section 4: beam rule omega1 = 464.2 rad/s = Euler-Bernoulli pinned-pinned
    # (pi/L2)^2 sqrt(EI/(rho A)) (ratio 1.000 for n = 7); paper rule ratio 0.378 = 1/sqrt(7)
    for p in (sim.aluminum(kt_rule="beam"), sim.steel(kt_rule="beam")):
        eb = (math.pi / p.L2_m) ** 2 * math.sqrt(p.EI_N_m2 / (p.rho_kg_m3 * p.area_m2))
        assert bending_modes(p)[0] == pytest.approx(eb, rel=2e-3)
    p = sim.aluminum()
    eb = (math.pi / p.L2_m) ** 2 * math.sqrt(p.EI_N_m2 / (p.rho_kg_m3 * p.area_m2))
    assert bending_modes(p)[0] / eb == pytest.approx(1 / math.sqrt(7), rel=2e-3)
    # quoted values of spec section 4 (paper k_t, Al): 175.4, 701.4, 1574 rad/s
    np.testing.assert_allclose(bending_modes(p)[:3], [175.4, 701.4, 1574], rtol=1e-3)


def test_first_bending_mode_in_the_time_domain():
    # the simulator itself (not just the linear algebra) must ring at omega1: crank held by a
    # huge rotor inertia, g = 0, no motor, start on the mode-1 shape; count zero crossings
    p = sim.aluminum(kt_rule="beam", J_motor_kg_m2=1e4, M0_N_m=0.0, g_m_s2=0.0)
    om, S = bending_modes(p, shapes=True)
    y0 = rigid_state(p, math.pi / 2, 0.0)
    y0[1:p.n_segments + 1] += 1e-4 * S[:, 0]
    r = sim.simulate(p, t_end=0.3, dt_out=2e-5, drop_spheres=False, y0=y0, all_states=True)
    u = r.states[:, 4] - r.states[:, 3]   # relative angle at the rod's middle node
    u = u - u.mean()
    s = np.signbit(u)
    idx = np.nonzero(s[1:] != s[:-1])[0]
    tz = r.t_s[idx] - u[idx] * (r.t_s[idx + 1] - r.t_s[idx]) / (u[idx + 1] - u[idx])
    period = 2 * (tz[-1] - tz[0]) / (len(tz) - 1)
    assert 2 * math.pi / period == pytest.approx(om[0], rel=2e-3)


def _midlink(n):
    return (n + 3) // 2  # paper numbering of the middle link: 5 for n = 7, 6 for 9, 7 for 11


def _params_n(n, **kw):
    L2 = 0.315
    return sim.aluminum(30.0, n_segments=n, l_m=L2 / n, impact_link=_midlink(n), **kw)


def test_paper_rule_does_not_converge_in_n():
    # spec 5.8: k_t = EI/(n l) makes the rod softer as n grows: omega1 ~ 1/sqrt(n)
    w = [bending_modes(_params_n(n))[0] for n in (7, 9, 11)]
    assert w[2] / w[0] == pytest.approx(math.sqrt(7 / 11), rel=0.02)
    wb = [bending_modes(_params_n(n, kt_rule="beam"))[0] for n in (7, 9, 11)]
    assert max(wb) / min(wb) < 1.005


def test_convergence_in_n_without_impacts():
    # spec 5.8: with the beam rule n = 7, 9, 11 give the same statistics of the rod midpoint
    stats = []
    for n in (7, 9, 11):
        p = _params_n(n, kt_rule="beam")
        r = sim.simulate(p, t_end=1.0, dt_out=1e-3, drop_spheres=False, link=_midlink(n))
        stats.append([r.x_c5_m.mean(), r.x_c5_m.std(), r.y_c5_m.std(), r.omega1_rad_s.mean()])
    stats = np.array(stats)
    np.testing.assert_allclose(stats[1:], stats[[0, 0]], rtol=5e-3)


@pytest.mark.slow
def test_convergence_in_n_with_impacts():
    # spec 5.8 with the impacts on (beam rule): the record's statistics agree across n = 7, 9, 11.
    # The motion is chaotic, so finite-record statistics scatter; measured over 60 s (after a
    # 10 s transient): n = 7 with two first-impact times differs by < 0.1 % in these numbers,
    # and n = 9, 11 differ from n = 7 by < 0.2 % (x mean/std, y std, mean crank speed) and
    # 2e-5 m (y mean). Tolerances: 1 % and 1e-4 m. Takes about 3 minutes.
    stats = []
    for n in (7, 9, 11):
        p = _params_n(n, kt_rule="beam")
        r = sim.simulate(p, t_end=70.0, dt_out=2e-3, transient=10.0, link=_midlink(n))
        stats.append([r.x_c5_m.mean(), r.x_c5_m.std(), r.y_c5_m.std(), r.omega1_rad_s.mean(),
                      r.y_c5_m.mean()])
    stats = np.array(stats)
    np.testing.assert_allclose(stats[1:, :4], stats[[0, 0], :4], rtol=0.01)
    np.testing.assert_allclose(stats[1:, 4], stats[0, 4], atol=1e-4)

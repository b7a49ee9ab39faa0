"""Invariant tests of the simulator (model-spec section 5): energy, work, constraint, impacts.

No golden files: every expected value is an analytic identity or a figure quoted in
model-spec.md, cited next to its tolerance.
"""
import numpy as np
import pytest

import sim
from sim import _kernels as kn
from sim.model import build_model, constraint, energy, rigid_state


def _bent_state(p, theta1=1.0, omega1=30.0, amp=0.03):
    """Rigid state plus a smooth bend of the rod angles (projected later by the Trajectory)."""
    y = rigid_state(p, theta1, omega1)
    n = p.n_segments
    y[1:n + 1] += amp * np.sin(np.pi * np.arange(n) / (n - 1))
    return y


@pytest.fixture(scope="module")
def run_al30():
    """2 s of the aluminium preset at omega0 = 30 rad/s with motor and impacts (spec defaults)."""
    return sim.simulate(sim.aluminum(30.0), t_end=2.0, dt_out=1e-3, all_states=True)


@pytest.mark.parametrize("p", [sim.aluminum(M0_N_m=0.0), sim.steel(M0_N_m=0.0),
                               sim.aluminum(M0_N_m=0.0, kt_rule="beam")],
                         ids=["al-paper", "steel-paper", "al-beam"])
def test_energy_conserved_without_motor_and_impacts(p):
    # spec 5.1: relative drift < 1e-8 per second at rtol 1e-10 (reference: 6e-11 .. 1.5e-12)
    r = sim.simulate(p, t_end=1.0, dt_out=1e-3, rtol=1e-10, atol=1e-12, drop_spheres=False,
                     y0=_bent_state(p), all_states=True)
    E = energy(build_model(p), r.states)
    drift = np.max(np.abs(E - E[0])) / abs(E[0])
    assert drift < 1e-8, drift
    assert len(r.impacts_all) == 0


def test_work_energy_balance(run_al30):
    # spec 5.2: E(t) - E(0) = W_motor(t) + W_damp(t) + sum of mechanism KE jumps at impacts
    r = run_al30
    E = energy(build_model(r.params), r.states)
    imp = r.impacts_all
    assert len(imp) >= 8
    jumps = np.array([imp.dT_mech_J[imp.t_s <= t].sum() for t in r.t_s])
    resid = (E - E[0]) - (r.work_motor_J - r.work_motor_J[0]) - r.work_damping_J - jumps
    scale = np.max(np.abs(r.work_motor_J)) + np.sum(np.abs(imp.dT_mech_J))
    assert np.max(np.abs(resid)) < 1e-7 * scale, (np.max(np.abs(resid)), scale)


def test_work_energy_balance_with_joint_damping():
    # spec 1.5/5.2: dE/dt = motor power - c_t qdot^T K qdot; the damping work is integrated
    # alongside the state and must close the balance too
    p = sim.aluminum(30.0, zeta=0.02)
    r = sim.simulate(p, t_end=1.0, dt_out=1e-3, all_states=True)
    E = energy(build_model(p), r.states)
    imp = r.impacts_all
    jumps = np.array([imp.dT_mech_J[imp.t_s <= t].sum() for t in r.t_s])
    assert r.work_damping_J[-1] < 0
    resid = (E - E[0]) - r.work_motor_J - r.work_damping_J - jumps
    assert np.max(np.abs(resid)) < 1e-7 * np.max(np.abs(r.work_motor_J))


def test_constraint_residual(run_al30):
    # spec 5.3: |phi| < 1e-9 m and |G qdot| < 1e-8 m/s everywhere
    phi, gv = constraint(build_model(run_al30.params), run_al30.states)
    assert np.max(np.abs(phi)) < 1e-9
    assert np.max(np.abs(gv)) < 1e-8


def test_projection_is_exact():
    # spec 5.3: exactly 0 (to 1e-14) right after projection
    p = sim.aluminum()
    m = build_model(p)
    y = np.concatenate([_bent_state(p), [0.0, 0.0]])
    y[2:5] += 1e-3
    y[m.N + 3] += 0.5
    ws = np.empty((m.N + 6, m.N))
    kn.project(y, m.A, m.Iv, m.sig, m.aC, ws, kn.size_tag(m.N))
    phi, gv = constraint(m, y[None, :2 * m.N])
    assert abs(phi[0]) < 1e-14 and abs(gv[0]) < 1e-13


def _check_impacts(imp, e):
    assert len(imp) > 0
    assert np.all(imp.u_minus_m_s < 0)
    assert np.all(imp.impulse_N_s > 0)
    # Newton's law u+ = -e u- (spec 5.4; target 1e-10)
    np.testing.assert_allclose(imp.u_plus_m_s, -e * imp.u_minus_m_s,
                               rtol=1e-10, atol=1e-12 * np.abs(imp.u_minus_m_s).max())
    # energy loss = (1 - e^2) u-^2 / (2 (w_m + w_s)) (spec 3.2), computed directly from T+ - T-
    dT = 0.5 * (1 - e ** 2) * imp.u_minus_m_s ** 2 / imp.w_total_1_kg
    np.testing.assert_allclose(imp.energy_lost_J, dT, rtol=1e-8, atol=1e-12)
    # the slider stays on its guide through the jump
    assert np.max(np.abs(imp.Gqdot_plus_m_s)) < 1e-8


def test_restitution_and_energy_loss(run_al30):
    _check_impacts(run_al30.impacts_all, 0.5)
    # P = -(1+e) u- / (w_m + w_s)
    imp = run_al30.impacts_all
    np.testing.assert_allclose(imp.impulse_N_s, -1.5 * imp.u_minus_m_s / imp.w_total_1_kg,
                               rtol=1e-12)
    # rigid sphere: w_s = 1/M
    np.testing.assert_allclose(imp.w_sphere_1_kg, 10.0, rtol=1e-12)


@pytest.mark.parametrize("e", [0.0, 1.0])
def test_restitution_special_cases(e):
    r = sim.simulate(sim.aluminum(30.0, e_restitution=e), t_end=1.0, dt_out=1e-2)
    imp = r.impacts_all
    _check_impacts(imp, e)
    if e == 1.0:  # elastic: kinetic energy conserved exactly
        assert np.max(np.abs(imp.energy_lost_J)) < 1e-12
    else:         # plastic: no rebound
        assert np.max(np.abs(imp.u_plus_m_s)) < 1e-12


def test_lumped_sphere_effective_mass():
    # spec 2.4: S2 effective mass 0.0177 kg for a vertical normal, 0.0207 kg at 30 deg tilt
    from sim.model import sphere_inverse_mass
    W = sphere_inverse_mass(sim.aluminum(sphere_model="lumped"))
    assert 1 / W[1, 1] == pytest.approx(0.0177, abs=5e-5)
    n30 = np.array([np.sin(np.pi / 6), np.cos(np.pi / 6)])
    assert 1 / (n30 @ W @ n30) == pytest.approx(0.0207, abs=5e-5)
    r = sim.simulate(sim.aluminum(sphere_model="lumped"), t_end=1.0, dt_out=1e-2)
    _check_impacts(r.impacts_all, 0.5)
    m_eff = 1 / r.impacts_all.w_sphere_1_kg
    assert np.all((m_eff > 0.0176) & (m_eff < 0.03))


def test_friction_dissipates_and_obeys_coulomb():
    # spec 3.5: Coulomb impulse |F| <= mu P, and the impact must not create energy
    mu = 0.3
    r = sim.simulate(sim.aluminum(mu_friction=mu), t_end=1.5, dt_out=1e-2)
    imp = r.impacts_all
    assert len(imp) > 3
    assert np.all(np.abs(imp.friction_impulse_N_s) <= mu * imp.impulse_N_s * (1 + 1e-12))
    assert np.all(imp.energy_lost_J >= -1e-12)
    np.testing.assert_allclose(imp.u_plus_m_s, -0.5 * imp.u_minus_m_s, rtol=1e-10)


def test_determinism():
    # spec 5.9: a seed-free initial condition gives a bitwise-reproducible impact log
    a = sim.simulate(sim.aluminum(), t_end=1.0, dt_out=1e-2)
    b = sim.simulate(sim.aluminum(), t_end=1.0, dt_out=1e-2)
    for name in ("t_s", "link", "d_m", "impulse_N_s"):
        assert np.array_equal(getattr(a.impacts_all, name), getattr(b.impacts_all, name))
    assert np.array_equal(a.x_c5_m, b.x_c5_m)


def test_contact_point_lies_on_the_drop_line_and_the_rod(run_al30):
    p = run_al30.params
    imp = run_al30.impacts_all
    np.testing.assert_allclose(imp.x_contact_m, p.drop_point[0], rtol=1e-12)
    assert np.all((imp.d_m >= 0) & (imp.d_m <= p.l_m * (1 + 1e-9)))
    assert np.all((imp.link >= 2) & (imp.link <= p.n_segments + 1))


def test_first_impact_time_and_uniform_samples(run_al30):
    # spec 3.6: the first sphere is timed to hit at t = 0.004 s (reference computation: 0.0035 s)
    imp = run_al30.impacts_all
    assert 0.002 < imp.t_s[0] < 0.006
    assert imp.link[0] == 5
    assert np.all(np.diff(imp.t_s) > 0)
    dt = np.diff(run_al30.t_s)
    np.testing.assert_allclose(dt, 1e-3, rtol=1e-9)


def test_crank_schedule_runs_one_impact_per_revolution():
    r = sim.simulate(sim.aluminum(schedule="crank"), t_end=2.0, dt_out=1e-2)
    revs = (r.theta1_rad[-1] - sim.aluminum().impact_theta1_rad) / (2 * np.pi)
    n = len(r.impacts_all)
    assert abs(n - revs) <= 2, (n, revs)


def test_reimpact_switch_gives_more_impacts_than_spheres():
    r = sim.simulate(sim.aluminum(allow_reimpact=True), t_end=1.5, dt_out=1e-2)
    imp = r.impacts_all
    assert len(imp) > len(np.unique(imp.sphere))
    _check_impacts(imp, 0.5)

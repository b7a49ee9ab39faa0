"""The ground-truth exponent (model-spec 5.5): units, bookkeeping, and the two schedules."""
import math

import numpy as np
import pytest

import sim


def test_lyapunov_units_and_curve():
    r = sim.lyapunov(sim.aluminum(30.0), renormalisations=40, transient_revolutions=5)
    assert r.exponent_bits == pytest.approx(r.exponent / math.log(2))
    assert r.exponent_per_revolution == pytest.approx(r.exponent * r.mean_revolution_s)
    # mean revolution within 20 % of the nominal 2 pi/omega0 (the motor holds the speed)
    assert r.mean_revolution_s == pytest.approx(2 * math.pi / 30.0, rel=0.2)
    assert r.n_renormalisations == 40 - r.settings["discard"] - r.skipped
    np.testing.assert_allclose(r.running[-1], r.exponent)
    assert np.all(np.diff(r.t_s) > 0)
    # the running estimate is the summed stretches over the elapsed time, and the convergence
    # measures are taken over its last half (their definitions in sim.results)
    t0 = r.t_s[0] - r.log_stretch[0] / r.running[0]
    np.testing.assert_allclose(r.running, np.cumsum(r.log_stretch) / (r.t_s - t0), rtol=1e-12)
    half = r.running[r.running.size // 2:]
    assert r.spread == pytest.approx(0.5 * (half.max() - half.min()), rel=1e-12)
    assert r.spread_std == pytest.approx(np.std(half), rel=1e-12)
    assert r.spread > 0  # the stretches of a chaotic point vary from one revolution to the next


def test_crank_schedule_is_not_chaotic():
    # spec 6: schedule B phase-locks onto a periodic soft-impact orbit (no chaos); its
    # exponent is ~0 (flow direction), far below the clock schedule's positive exponent
    r = sim.lyapunov(sim.aluminum(30.0, schedule="crank"), renormalisations=60,
                     transient_revolutions=20)
    assert abs(r.exponent) < 0.3


def test_lyapunov_rejects_reimpacts():
    with pytest.raises(ValueError, match="allow_reimpact"):
        sim.lyapunov(sim.aluminum(allow_reimpact=True), renormalisations=20)


def test_stretches_do_not_depend_on_delta0_in_the_linear_regime():
    # Same reference trajectory, two separations 10x apart: in the linear regime the
    # per-renormalisation stretches ln(d_k/delta0) must agree (measured: to ~0.02 over the first
    # 16 renormalisations); integrator noise (a few 1e-8 per revolution at rtol 1e-9) would make
    # them differ by O(1) at delta0 = 1e-8, which is why the default is 1e-6.
    p = sim.aluminum(30.0)
    a = sim.lyapunov(p, renormalisations=22, transient_revolutions=20, delta0=1e-6, discard=10)
    b = sim.lyapunov(p, renormalisations=22, transient_revolutions=20, delta0=1e-5, discard=10)
    np.testing.assert_allclose(a.log_stretch[:10], b.log_stretch[:10], atol=0.05)


def test_sweep_tolerances_keep_the_stretches_of_the_default_ones():
    # The sweeps use rtol 1e-8 with delta0 1e-5 (1.5x faster than rtol 1e-9 / delta0 1e-6): the
    # integration error grows with rtol, so delta0 grows with it to keep the noise-to-separation
    # ratio of the validated default. Check: on the same reference trajectory (same rtol),
    # delta0 = 1e-5 and 1e-4 give the same stretches, so 1e-5 is neither noise- nor
    # nonlinearity-dominated at rtol 1e-8.
    p = sim.aluminum(30.0)
    kw = dict(renormalisations=22, transient_revolutions=20, discard=10, rtol=1e-8, atol=1e-10)
    a = sim.lyapunov(p, delta0=1e-5, **kw)
    b = sim.lyapunov(p, delta0=1e-4, **kw)
    np.testing.assert_allclose(a.log_stretch[:10], b.log_stretch[:10], atol=0.05)


def test_target_spread_stops_early_and_reports_it():
    p = sim.steel(30.0)
    r = sim.lyapunov(p, renormalisations=400, min_renormalisations=100, target_spread=0.99,
                     transient_revolutions=5)
    # checked every 100 renormalisations from min_renormalisations on: stops at the first check
    # whose spread is within the (loose) target
    assert r.n_renormalisations + r.settings["discard"] + r.skipped in (100, 200, 300)
    assert r.converged == (r.spread <= 0.99 * abs(r.exponent))
    assert r.converged
    assert r.settings["target_spread"] == 0.99
    with pytest.raises(ValueError, match="target_spread"):
        sim.lyapunov(p, renormalisations=40, target_spread=1.5)

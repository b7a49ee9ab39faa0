"""The ground-truth exponent (model-spec 5.5): units, bookkeeping, and the two schedules."""
import math

import numpy as np
import pytest

import sim


def test_lyapunov_units_and_curve():
    r = sim.lyapunov(sim.aluminum(30.0), revolutions=40, transient_revolutions=5)
    assert r.exponent_bits == pytest.approx(r.exponent / math.log(2))
    assert r.exponent_per_revolution == pytest.approx(r.exponent * r.mean_revolution_s)
    # mean revolution within 20 % of the nominal 2 pi/omega0 (the motor holds the speed)
    assert r.mean_revolution_s == pytest.approx(2 * math.pi / 30.0, rel=0.2)
    assert r.n_renormalisations == 40 - r.settings["discard"] - r.skipped
    np.testing.assert_allclose(r.running[-1], r.exponent)
    assert np.all(np.diff(r.t_s) > 0)
    # renormalisations sit after an impact of both trajectories, never on one (spec 5.5)
    assert r.spread >= 0 and r.spread_std >= 0


def test_crank_schedule_is_not_chaotic():
    # spec 6: schedule B phase-locks onto a periodic soft-impact orbit (no chaos); its
    # exponent is ~0 (flow direction), far below the clock schedule's positive exponent
    r = sim.lyapunov(sim.aluminum(30.0, schedule="crank"), revolutions=60,
                     transient_revolutions=20)
    assert abs(r.exponent) < 0.3


def test_lyapunov_rejects_reimpacts():
    with pytest.raises(ValueError, match="allow_reimpact"):
        sim.lyapunov(sim.aluminum(allow_reimpact=True), revolutions=20)


def test_stretches_do_not_depend_on_delta0_in_the_linear_regime():
    # Same reference trajectory, two separations 10x apart: in the linear regime the
    # per-renormalisation stretches ln(d_k/delta0) must agree (measured: to ~0.02 over the first
    # 16 renormalisations); integrator noise (a few 1e-8 per revolution at rtol 1e-9) would make
    # them differ by O(1) at delta0 = 1e-8, which is why the default is 1e-6.
    p = sim.aluminum(30.0)
    a = sim.lyapunov(p, revolutions=22, transient_revolutions=20, delta0=1e-6, discard=10)
    b = sim.lyapunov(p, revolutions=22, transient_revolutions=20, delta0=1e-5, discard=10)
    np.testing.assert_allclose(a.log_stretch[:10], b.log_stretch[:10], atol=0.05)

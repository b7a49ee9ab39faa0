"""The validation corpus (benchmarks/corpus): its reference exponents and a fast subset of it.

The reference computation (Benettin/QR on the variational equations) is checked against
analytic results: the tent map's exponent is ln |slope|, the logistic map's at r = 4 is ln 2,
the sum of a flow's exponents is the time average of the divergence of its vector field
(for Lorenz a constant, -(sigma + 1 + beta)), the sum of a map's is the average of
ln |det J| (Hénon: ln b); and against published values (Hénon 0.41922, Lorenz 0.9056 per time
unit: J. C. Sprott, Chaos and Time-Series Analysis, Oxford 2003, Appendix A). The stored table
benchmarks/corpus/reference.json is then checked by recomputing a few of its systems.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from numba import njit

from benchmarks.corpus import reference as ref
from benchmarks.corpus.systems import PERIOD_HINTS, System, all_systems

ROOT = Path(__file__).resolve().parents[1]
STORED = json.loads((ROOT / "benchmarks" / "corpus" / "reference.json").read_text())


@njit
def _lorenz(s, t, p):
    out = np.empty(3)
    out[0] = p[0] * (s[1] - s[0])
    out[1] = s[0] * (p[1] - s[2]) - s[1]
    out[2] = s[0] * s[1] - p[2] * s[2]
    return out


def test_tent_and_logistic_exponents_are_analytic():
    (tent,) = all_systems(["Tent"])
    lam, _, _, _ = ref.map_spectrum(tent.rhs, tent.x0, tent.p, n_steps=20_000)
    assert lam[0] == pytest.approx(math.log(1.99), rel=1e-9)  # |T'| = 1.99 everywhere
    (logi,) = all_systems(["Logistic"])
    lam, _, _, _ = ref.map_spectrum(logi.rhs, logi.x0, logi.p, n_steps=200_000)
    assert lam[0] == pytest.approx(math.log(2.0), abs=0.01)  # ln 2 (Ulam & von Neumann)


def test_henon_spectrum_matches_published_and_its_sum_is_ln_b():
    (hen,) = all_systems(["Henon"])
    lam, a, b, _ = ref.map_spectrum(hen.rhs, hen.x0, hen.p, n_steps=200_000)
    assert lam.sum() == pytest.approx(math.log(0.3), abs=1e-6)  # det J = -b everywhere
    assert lam[0] == pytest.approx(0.41922, abs=0.004)  # Sprott (2003)


def test_lorenz_spectrum_matches_published_and_its_sum_is_the_divergence():
    PERIOD_HINTS.setdefault("_LorenzTest", 1.5)
    s = System(name="_LorenzTest", kind="flow", rhs=_lorenz, p=np.array([10.0, 28.0, 8 / 3]),
               x0=np.array([1.0, 1.0, 20.0]))
    s.prepare()
    lam, a, b, _, _ = ref.flow_spectrum(s.rhs, s.state, s.p, h=s.step,
                                        n_steps=int(300 * s.steps_per_period), t0=s.time)
    assert lam.sum() == pytest.approx(-(10 + 1 + 8 / 3), rel=1e-5)  # div f = -(sigma+1+beta)
    assert lam[0] == pytest.approx(0.9056, rel=0.05)  # Sprott (2003); 300 periods only
    assert abs(lam[1]) < 0.02  # the flow direction
    assert ref.kaplan_yorke([0.9056, 0.0, -14.5723]) == pytest.approx(2.0621, abs=1e-4)


def test_kaplan_yorke_edge_cases():
    assert ref.kaplan_yorke([-0.1, -1.0]) == 0.0
    assert ref.kaplan_yorke([0.5, 0.1]) == 2.0
    assert ref.kaplan_yorke([0.41922, -1.62319]) == pytest.approx(1.2583, abs=1e-4)


def test_corpus_holds_at_least_sixty_systems_with_converged_references():
    systems = all_systems()
    assert len(systems) >= 60
    assert {s.name for s in systems} == set(STORED)
    converged = [r for r in STORED.values() if r["converged"]]
    assert len(converged) >= 60
    for r in converged:  # two halves within 2 % (or within 2e-3 nats per mean period)
        tol = max(0.02 * abs(r["exponents"][0]), 2e-3 / (r["mean_period"] if r["kind"] == "flow" else 1))
        assert abs(r["first_half"][0] - r["second_half"][0]) <= tol + 1e-12, r["name"]


@pytest.mark.parametrize("name", ["Arneodo", pytest.param("HyperLu", marks=pytest.mark.slow), "Lozi"])
def test_stored_reference_is_reproduced(name):  # HyperLu: 9 s, in the slow tier
    """Recompute a system from its equations: the same step, mean period and attractor state as
    the table, and the first half of its reference run (these three converged in the first
    1000 mean periods, so the stored first half is the first 500 from the stored state)."""
    (s,) = all_systems([name])
    s.prepare()
    stored = STORED[name]
    assert stored["periods"] == 1000
    assert s.mean_period == pytest.approx(stored["mean_period"], rel=1e-9)
    np.testing.assert_allclose(s.state, stored["state"], rtol=1e-9, atol=1e-12)
    if s.kind == "flow":
        assert s.step == pytest.approx(stored["step"], rel=1e-12)
        chunk = int(round(s.steps_per_period))
        run = ref._Tangent("flow", s.rhs, s.state, s.p, h=s.step, t0=s.time)
        first = run.advance(chunk * 500) / (chunk * 500 * s.step)
    else:
        run = ref._Tangent("map", s.rhs, s.state, s.p)
        first = run.advance(1000 * 500) / (1000 * 500)
    np.testing.assert_allclose(first, stored["first_half"], rtol=1e-7, atol=1e-10)


def test_records_are_seeded_and_scaled():
    (s,) = all_systems(["Arneodo"])
    st = STORED["Arneodo"]
    s.step, s.mean_period, s.state, s.time = st["step"], st["mean_period"], np.array(st["state"]), st["time"]
    x, dt = s.record(2000, samples_per_period=50, seed=1)
    y, _ = s.record(2000, samples_per_period=50, seed=1)
    z, _ = s.record(2000, samples_per_period=50, noise=0.05, seed=1)
    assert dt == pytest.approx(st["mean_period"] / 50)
    np.testing.assert_array_equal(x, y)
    assert np.std(z - x) == pytest.approx(0.05 * np.std(x), rel=0.1)


def _chaotic_names():
    from benchmarks.bench_corpus import chaotic

    return sorted(n for n, r in STORED.items() if chaotic(r))


#: Systems of the subset whose automatic analysis takes 15-25 s on 2 cores (the rest 1-6 s): in
#: the slow tier, which CI also runs, so the default tier stays within 5 minutes.
SLOW_SUBSET = {"PehlivanWei"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in SLOW_SUBSET else n
                                  for n in _chaotic_names()[::12]])
def test_default_estimate_on_a_corpus_subset(name):
    """A fast subset of the corpus (every 12th chaotic system, 10^4 samples, noise-free),
    fully automatic as `nolds-sc lyap` runs: a determined consensus must hold the reference in
    its interval and never be off by 2x; Rosenstein alone must never be off by 2x either."""
    import warnings

    from benchmarks.bench_corpus import SPP_CYCLE, _system_from_reference
    from nolds_sc import choose_embedding, lyap_consensus

    stored = STORED[name]
    flows = sorted(n for n, r in STORED.items() if r["kind"] == "flow")
    spp = SPP_CYCLE[flows.index(name) % len(SPP_CYCLE)] if stored["kind"] == "flow" else 1
    x, dt = _system_from_reference(name, stored).record(10_000, samples_per_period=spp, seed=1)
    truth = stored["exponents"][0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        emb = choose_embedding(x)
        res = lyap_consensus(x, dim=emb.dim, tau=emb.tau, dt=dt, theiler=emb.theiler)
    ros = res.rosenstein
    if math.isfinite(ros.exponent):
        assert 0.5 < ros.exponent / truth < 2.0
    if res.determined:
        assert 0.5 < res.exponent / truth < 2.0
        assert res.ci95[0] <= truth <= res.ci95[1], (res.exponent, res.ci95, truth)
    else:
        assert res.reason


def test_shipped_systematic_terms_are_those_the_stored_run_gives():
    # nolds_sc/calibration.py's terms are measured, not chosen: recomputing them from the
    # stored raw corpus run (benchmarks/corpus/results.csv: its noise-free records of the
    # calibration lengths and its noisy 4x10^4-sample records, with their noise estimates)
    # gives the shipped numbers, rounded up as `bench_corpus.py calibrate` prints them
    from benchmarks.corpus.page import (CALIBRATION_LENGTHS, NOISE_CALIBRATION_LENGTH,
                                        calibrated_terms, calibration_rows, recalibrate, rounded)
    from nolds_sc.calibration import COVERAGE_TARGET, SYSTEMATIC

    rows = calibration_rows()
    terms = rounded(calibrated_terms(rows))
    assert set(terms) == set(SYSTEMATIC)
    for method, shipped in terms.items():
        assert SYSTEMATIC[method] == pytest.approx(shipped, abs=1e-12), method
    # and with them the widened intervals hold the reference on COVERAGE_TARGET of the
    # calibration records of each length and noise level (in sample, by construction)
    decided = recalibrate(rows, SYSTEMATIC)
    conditions = [(n, 0.0) for n in CALIBRATION_LENGTHS] + [(NOISE_CALIBRATION_LENGTH, 0.01),
                                                             (NOISE_CALIBRATION_LENGTH, 0.05)]
    for method in ("rosenstein", "kantz", "wolf", "spectrum"):
        for n, noise in conditions:
            sel = [r for r in decided if r["method"] == method and r["n"] == n and r["chaotic"]
                   and r["noise"] == noise and math.isfinite(r["exponent"])]
            assert sel, (method, n, noise)  # every calibration condition has every method
            hit = sum(r["lo"] <= r["truth"] <= r["hi"] for r in sel)
            assert hit / len(sel) >= COVERAGE_TARGET, (method, n, noise, hit, len(sel))


def test_stall_rule_declines_only_what_the_stored_corpus_measurement_says():
    """The stall rule (`divergence.STALL_FRACTION`) against the stored measurement of how far each
    corpus curve rises after its fit (benchmarks/bench_stall.py -> benchmarks/corpus/stall.csv):
    of the Rosenstein and Kantz numbers it can judge, it declines the two the constant's comment
    names and no other; every other judged number lies above it with a margin."""
    import pandas as pd

    from nolds_sc.divergence import STALL_FRACTION, STALL_MIN_GAP

    d = pd.read_csv(ROOT / "benchmarks" / "corpus" / "stall.csv")
    judged = d[(d.gap_end >= STALL_MIN_GAP) & (d.room_ratio >= 1)]
    assert len(judged) >= 100
    hit = judged[judged.ratio < STALL_FRACTION]
    assert sorted(zip(hit.system, hit.method)) == [("ForcedBrusselator", "kantz"),
                                                   ("SprottK", "rosenstein")]
    assert judged[judged.ratio >= STALL_FRACTION].ratio.min() >= 1.1 * STALL_FRACTION

"""Lyapunov spectrum from data: known spectra, the spurious screen, noise (tiers 1 and 4).

Reference values: Sprott (2003) via docs/references.md: Hénon (0.41922, -1.62319),
Lorenz (0.9056, 0, -14.5723), Rössler (0.0714, 0, -5.3943), logistic r = 4 ln 2.
"""
import math

import numpy as np
import pytest

from nolds_sc import datasets, kaplan_yorke, lyap_spectrum
from nolds_sc.results import SpectrumResult


def test_kaplan_yorke_oracle():
    assert kaplan_yorke([0.41922, -1.62319]) == pytest.approx(1 + 0.41922 / 1.62319)
    assert kaplan_yorke([0.9056, 0.0, -14.5723]) == pytest.approx(2.0621, abs=1e-4)  # Sprott: 2.062
    assert kaplan_yorke([-0.1, -1.0]) == 0.0
    assert kaplan_yorke([0.5, 0.1]) == 2.0


def test_henon_spectrum():
    """N = 1e4, dim 2: the issue's target is 5 % for both (TISEAN lyap_spec: -1 % and -4 %)."""
    res = lyap_spectrum(datasets.henon(10_000, random_state=1)[:, 0], dim=2)
    assert isinstance(res, SpectrumResult)
    assert res.exponents[0] == pytest.approx(0.41922, rel=0.05)
    assert res.exponents[1] == pytest.approx(-1.62319, rel=0.05)
    assert not res.spurious.any()
    # analytic: the Jacobian determinant of the Hénon map is -b everywhere, so the exponents sum
    # to ln b = ln 0.3 exactly
    assert res.exponents.sum() == pytest.approx(math.log(0.3), rel=0.05)
    assert res.kaplan_yorke == pytest.approx(1.2583, abs=0.03)


def test_henon_in_three_dimensions_flags_the_extra_exponent():
    res = lyap_spectrum(datasets.henon(10_000, random_state=1)[:, 0], dim=3)
    true = res.exponents[~res.spurious]
    assert res.spurious.sum() == 1
    assert true[0] == pytest.approx(0.41922, rel=0.05)


def test_logistic_in_two_dimensions():
    """ln 2 first (nolds and TISEAN return a spurious 1.39 first), the other flagged spurious."""
    res = lyap_spectrum(datasets.logistic(10_000, random_state=1), dim=2)
    assert res.exponents[0] == pytest.approx(math.log(2), rel=0.02)
    assert list(res.spurious) == [False, True]
    assert res.kaplan_yorke == pytest.approx(1.0)


def test_lorenz_spectrum():
    """Lorenz x, N = 1e5, dim 3, tau 10. Achievable: lambda_1 within 5 %, the zero exponent
    identified (|lambda_2| < 0.05, interval containing 0). lambda_3 = -14.57 comes out near -14
    but depends on the fit's regularisation (the attractor has no extent in that direction at the
    neighbourhood scale), so it is flagged as not determined rather than trusted."""
    res = lyap_spectrum(datasets.lorenz(100_000, random_state=1)[:, 0], dim=3, tau=10, dt=0.01)
    assert res.exponents[0] == pytest.approx(0.9056, rel=0.05)
    assert res.zero == 1 and abs(res.exponents[1]) < 0.05
    assert not res.spurious[0] and not res.spurious[1]
    assert res.exponents[2] < -5


def test_rossler_spectrum():
    """Rössler x, N = 1e5, dim 3, tau 15: lambda_1 within 10 %, zero exponent identified."""
    res = lyap_spectrum(datasets.rossler(100_000, random_state=1)[:, 0], dim=3, tau=15, dt=0.1)
    assert res.exponents[0] == pytest.approx(0.0714, rel=0.10)
    assert res.zero == 1


@pytest.mark.parametrize("maker", [lambda r: r.normal(size=10_000),
                                   lambda r: datasets.ar1(10_000, random_state=r)])
def test_noise_spectrum_is_all_flagged(rng, maker):
    res = lyap_spectrum(maker(rng), dim=3)
    assert res.spurious.all() and "do not describe the data" in res.warnings[0]


def test_round_trip_and_bad_input():
    res = lyap_spectrum(datasets.henon(5000, random_state=2)[:, 0], dim=2)
    assert SpectrumResult.from_dict(res.to_dict()).to_dict() == res.to_dict()
    with pytest.raises(ValueError, match="needs at least"):
        lyap_spectrum(np.arange(100.0), dim=3)
    with pytest.raises(ValueError, match="n_neighbors must be >= 4"):
        lyap_spectrum(datasets.henon(5000, random_state=2)[:, 0], dim=3, n_neighbors=3)


def test_kaplan_yorke_with_undetermined_exponents_is_a_bound_or_not_determined():
    # issue #18: "Kaplan-Yorke dimension 2" was printed for Lorenz x with lambda_3 flagged: the
    # formula needs lambda_3, so the data support only D_KY >= 2
    from nolds_sc.spectrum_lyap import kaplan_yorke_estimate, kaplan_yorke_text

    lorenz = [0.9056, 0.0, -14.5723]  # Sprott 2003; D_KY = 2 + 0.9056 / 14.5723 = 2.0621
    v, kind = kaplan_yorke_estimate(lorenz, [False, False, False])
    assert kind == "value" and v == pytest.approx(2.0621, abs=1e-4)
    assert kaplan_yorke_estimate(lorenz, [False, False, True]) == (2.0, "lower bound")
    assert ">= 2" in kaplan_yorke_text(2.0, "lower bound")
    # the formula stops before the undetermined exponent: still a value
    assert kaplan_yorke_estimate([0.42, -1.62, -3.0], [False, False, True]) == pytest.approx(
        (1 + 0.42 / 1.62, "value"))
    v, kind = kaplan_yorke_estimate(lorenz, [True, False, False])
    assert kind == "not determined" and math.isnan(v)
    assert "not determined" in kaplan_yorke_text(v, kind)


def test_lyapspec_cli_prints_the_bound_when_an_exponent_it_needs_is_spurious(capsys):
    from nolds_sc.cli import main

    assert main(["lyapspec", "data/lorenz.csv", "--column", "x"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    ky_line = [ln for ln in lines if "Kaplan-Yorke" in ln][0]
    # on this record the automatic embedding is 3-D and lambda_3 is flagged (its ridge test)
    assert any(ln.strip().startswith("lambda_3") and "SPURIOUS" in ln for ln in lines)
    assert "Kaplan-Yorke dimension >= 2 (a lower bound" in ky_line

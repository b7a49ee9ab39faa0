"""Power spectra (tier 1 oracles) and the broad-band classification."""
import numpy as np
import pytest

from nolds_sc import datasets
from nolds_sc.spectrum import harmonics, power_spectrum

DT = 0.01
T = np.arange(2**15) * DT


@pytest.mark.parametrize("method", ["welch", "periodogram"])
def test_pure_tone_peak_within_one_bin(method):
    f0 = 3.217
    s = power_spectrum(np.sin(2 * np.pi * f0 * T), dt=DT, method=method)
    assert abs(s.peaks[0]["frequency"] - f0) <= s.params["resolution"]
    assert s.broadband["class"] == "periodic"


def test_parseval_exact_for_the_untapered_periodogram(rng):
    """With a boxcar window the one-sided periodogram density integrates exactly to the variance."""
    x = np.cumsum(rng.normal(size=T.size)) * 0.01 + np.sin(2 * np.pi * 1.3 * T)
    s = power_spectrum(x, dt=DT, method="periodogram", window="boxcar")
    assert s.power.sum() * s.params["resolution"] == pytest.approx(np.var(x), rel=1e-9)


def test_parseval_on_average_for_welch(rng):
    """Tapered, averaged estimates keep the variance on average (stationary data): 3 %."""
    x = rng.normal(size=T.size) + np.sin(2 * np.pi * 1.3 * T)
    s = power_spectrum(x, dt=DT, method="welch")
    assert s.power.sum() * s.params["resolution"] == pytest.approx(np.var(x), rel=0.03)


def test_two_incommensurate_tones_are_quasi_periodic():
    x = np.sin(2 * np.pi * 3.0 * T) + 0.5 * np.sin(2 * np.pi * 3.0 * np.sqrt(2) * T)
    s = power_spectrum(x, dt=DT)
    f = sorted(p["frequency"] for p in s.peaks[:2])
    res = s.params["resolution"]
    assert abs(f[0] - 3.0) <= res and abs(f[1] - 3.0 * np.sqrt(2)) <= res
    assert s.broadband["class"] == "quasi-periodic"


def test_square_wave_is_periodic_with_odd_harmonics():
    s = power_spectrum(np.sign(np.sin(2 * np.pi * 2.0 * T + 0.1)), dt=DT, method="periodogram")
    assert s.broadband["class"] == "periodic"
    h = harmonics(s, fundamental=2.0, n=5)
    assert h[1]["power"] < 1e-3 * h[0]["power"]  # no even harmonics
    assert h[2]["power"] > 1e-2 * h[0]["power"]  # 1/9 of the fundamental's power at 3 f0


@pytest.mark.parametrize("x", [datasets.lorenz(2**15, random_state=1)[:, 0],
                               np.random.default_rng(0).normal(size=2**15)])
def test_chaos_and_noise_are_broadband(x):
    s = power_spectrum(x, dt=DT)
    assert s.broadband["class"] == "broadband" and s.broadband["fraction_outside_lines"] > 0.5


def test_flatness_orders_line_and_noise(rng):
    tone = power_spectrum(np.sin(2 * np.pi * 3.0 * T), dt=DT).broadband["flatness"]
    noise = power_spectrum(rng.normal(size=T.size), dt=DT).broadband["flatness"]
    assert tone < 0.01 < 0.8 < noise


def test_bad_inputs():
    with pytest.raises(ValueError, match="constant"):
        power_spectrum(np.ones(100))
    with pytest.raises(ValueError, match="at least 16"):
        power_spectrum(np.arange(5.0))
    with pytest.raises(ValueError, match="unknown method"):
        power_spectrum(np.arange(100.0), method="multitaper")


def test_peaks_are_listed_by_their_share_of_the_power_and_labels_do_not_overprint():
    # issue #18: peaks came in PSD-height order with their power share beside them (so the
    # shares were unordered), maxima fully inside a stronger peak's window were listed at 0.0 %,
    # and the figure's labels overprinted each other
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from nolds_sc import datasets
    from nolds_sc.plots import plot_power_spectrum

    x = datasets.lorenz(20_000, dt=0.01, random_state=2)[:, 0]
    s = power_spectrum(x, dt=0.01)
    shares = [q["fraction"] for q in s.peaks]
    assert shares == sorted(shares, reverse=True) and min(shares) > 0
    ax = plot_power_spectrum(s, n_marked=8)
    renderer = ax.figure.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in ax.texts]
    assert len(boxes) == min(8, len(s.peaks))
    assert not any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:])
    plt.close("all")

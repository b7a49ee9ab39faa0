"""plot(result) -> Axes for every result object, with labelled axes and a title (the measures
beyond the exponents too, through their own modules' plot functions)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

import nolds_sc as ns  # noqa: E402
from nolds_sc.plots import plot  # noqa: E402

X = ns.datasets.henon(3000, random_state=1)[:, 0]
RESULTS = {
    "rosenstein": lambda: ns.lyap_rosenstein(X, dim=2),
    "kantz": lambda: ns.lyap_kantz(X, dim=2),
    "wolf": lambda: ns.lyap_wolf(X, dim=2),
    "lyapunov spectrum": lambda: ns.lyap_spectrum(X, dim=2),
    "delay curve": lambda: ns.mutual_information(X, max_lag=20),
    "delay choice": lambda: ns.select_delay(ns.autocorrelation(X, max_lag=20), rule="1/e"),
    "fnn": lambda: ns.false_nearest_neighbors(X, dims=range(1, 4)),
    "cao": lambda: ns.cao(X, dims=range(1, 4)),
    "dimension choice": lambda: ns.select_dimension(ns.false_nearest_neighbors(X, dims=range(1, 4))),
    "space-time": lambda: ns.space_time_separation(X, dim=2, max_lag=20),
    "power spectrum": lambda: ns.power_spectrum(X),
    "section": lambda: ns.poincare_section(ns.delay_embed(X, dim=2, tau=1), plane=(0, 0.0)),
    "surrogates": lambda: ns.surrogate_test(X[:1000], dim=2, n_surrogates=19),
    # the measures beyond the exponents, drawn by their own modules' functions through plot()
    "correlation dimension": lambda: ns.correlation_dimension(X, dims=range(1, 4), tau=1),
    "sample entropy": lambda: ns.sample_entropy(X),
    "permutation entropy": lambda: ns.permutation_entropy(X),
    "hurst": lambda: ns.hurst_rs(X),
    "dfa": lambda: ns.dfa(X),
    "0-1 test": lambda: ns.chaos01(X),
    "rqa": lambda: ns.rqa(X, dim=2, tau=1, rate=0.02),
    "denoise": lambda: ns.denoise(X + 0.01 * ns.datasets.henon(3000, random_state=2)[:, 0], dim=5, q=2),
}


@pytest.mark.parametrize("name", sorted(RESULTS))
def test_plot_returns_labelled_axes(name):
    ax = plot(RESULTS[name]())
    assert ax.get_title() and ax.get_xlabel() and ax.get_ylabel()
    plt.close("all")


def test_plot_rejects_unknown_objects():
    with pytest.raises(TypeError, match="no plot is defined"):
        plot(object())


def test_phase_portrait_needs_two_coordinates():
    from nolds_sc.plots import plot_phase_portrait

    with pytest.raises(ValueError, match="at least 2 coordinates"):
        plot_phase_portrait(X, dim=1)
    with pytest.raises(ValueError, match="at least 2 coordinates"):
        plot_phase_portrait(X.reshape(-1, 1))
    ax = plot_phase_portrait(X, dim=2)
    assert ax.get_xlabel() == "x(t)" and ax.get_ylabel() == "x(t + 1 dt)"
    plt.close("all")

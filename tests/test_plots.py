"""plot(result) -> Axes for every result object, with labelled axes and a title."""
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
}


@pytest.mark.parametrize("name", sorted(RESULTS))
def test_plot_returns_labelled_axes(name):
    ax = plot(RESULTS[name]())
    assert ax.get_title() and ax.get_xlabel() and ax.get_ylabel()
    plt.close("all")


def test_plot_rejects_unknown_objects():
    with pytest.raises(TypeError, match="no plot is defined"):
        plot(object())

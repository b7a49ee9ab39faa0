"""Poincaré sections: a linear flow with known crossings, the forced Duffing oscillator."""
import math

import numpy as np
import pytest

from nolds_sc import datasets
from nolds_sc.poincare import poincare_section, return_map, stroboscopic_section


@pytest.mark.parametrize("interpolation, tol", [("linear", 2e-4), ("cubic", 1e-6)])
def test_rotation_crosses_where_expected(interpolation, tol):
    """x = cos t, y = sin t crosses x = 0 downwards at t = pi/2 + 2 pi k, with y = 1 there."""
    dt = 0.05
    t = np.arange(0, 60, dt)
    pts = np.column_stack([np.cos(t), np.sin(t)])
    res = poincare_section(pts, plane=(0, 0.0), direction=-1, dt=dt, interpolation=interpolation)
    expected = math.pi / 2 + 2 * math.pi * np.arange(res.n_points)
    assert res.n_points == 10
    np.testing.assert_allclose(res.times, expected, atol=tol)
    np.testing.assert_allclose(res.points[:, 1], 1.0, atol=tol * 10)


def test_general_plane_and_both_directions():
    dt = 0.01
    t = np.arange(0, 10, dt)
    pts = np.column_stack([t, np.zeros_like(t)])  # moves along x at unit speed
    res = poincare_section(pts, plane=([1.0, 0.0], 3.3), direction=0, dt=dt)
    assert res.n_points == 1 and res.times[0] == pytest.approx(3.3, abs=1e-9)
    assert poincare_section(pts, plane=(0, 3.3), direction=-1, dt=dt).n_points == 0


def test_stroboscopic_by_period_and_by_phase_agree():
    dt = 0.01
    t = np.arange(0, 50, dt)
    pts = np.column_stack([np.cos(t), np.sin(t)])
    a = stroboscopic_section(t, pts, period=2 * math.pi, phase0=1.0)
    b = stroboscopic_section(t, pts, phase=t, phase0=1.0)  # the "angle" is t itself
    n = min(a.n_points, b.n_points)
    np.testing.assert_allclose(a.times[:n], b.times[:n], atol=1e-8)
    np.testing.assert_allclose(a.points[:n], [[math.cos(1.0), math.sin(1.0)]] * n, atol=1e-6)


def _duffing_section(gamma):
    """Stroboscopic section of x'' + 0.3 x' - x + x^3 = gamma cos(1.2 t), once per period."""
    X = datasets.duffing(40_000, gamma=gamma, random_state=1)
    return stroboscopic_section(X[:, 2], X[:, :2], phase=1.2 * X[:, 2])


def test_duffing_period_one_gives_one_point():
    """gamma = 0.2: period-1 (Guckenheimer & Holmes 1983); verified here: every section point
    coincides to 1e-5."""
    sec = _duffing_section(0.2)
    assert sec.n_points > 300
    assert np.ptp(sec.points, axis=0).max() < 1e-5


def test_duffing_chaotic_gives_a_spread_set():
    """gamma = 0.5: chaotic; verified here with the Rosenstein exponent of x (positive, with a
    scaling region) and a section of hundreds of distinct points."""
    from nolds_sc import choose_embedding, lyap_rosenstein

    sec = _duffing_section(0.5)
    distinct = np.unique(np.round(sec.points / 1e-3).astype(int), axis=0)
    assert len(distinct) > 0.9 * sec.n_points
    x = datasets.duffing(40_000, gamma=0.5, random_state=1)[:, 0]
    emb = choose_embedding(x)
    res = lyap_rosenstein(x, dim=emb.dim, tau=emb.tau, theiler=emb.theiler, dt=0.05)
    assert res.divergence == "exponential" and res.exponent > 0


def test_return_map():
    a, b = return_map(np.arange(5.0))
    np.testing.assert_array_equal(a, [0, 1, 2, 3])
    np.testing.assert_array_equal(b, [1, 2, 3, 4])
    with pytest.raises(ValueError, match="lag"):
        return_map(np.arange(5.0), lag=5)


def test_bad_inputs():
    with pytest.raises(ValueError, match="exactly one of period= or phase="):
        stroboscopic_section(np.arange(10.0), np.zeros((10, 2)))
    with pytest.raises(ValueError, match="out of range"):
        poincare_section(np.zeros((10, 2)), plane=(3, 0.0))
    with pytest.raises(ValueError, match="unknown interpolation"):
        poincare_section(np.zeros((10, 2)), plane=(0, 0.0), interpolation="spline")


def test_section_figure_shows_the_in_plane_coordinates():
    # issue #18: the plane x = mean was drawn as (x, y), every point on one vertical line
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from nolds_sc.plots import plot_section, section_coordinates

    X = datasets.lorenz(5000, dt=0.01, random_state=1)
    res = poincare_section(X, plane=(0, float(X[:, 0].mean())))
    pts, names = section_coordinates(res, ["x", "y", "z"])
    assert names == ["y", "z"] and pts.shape == (res.n_points, 2)
    ax = plot_section(res, labels=["x", "y", "z"])
    u, v = ax.lines[0].get_xdata(), ax.lines[0].get_ydata()
    assert np.ptp(u) > 1.0 and np.ptp(v) > 1.0  # a two-dimensional cloud, not a line
    assert ax.get_xlabel() == "y" and ax.get_ylabel() == "z"
    # a tilted plane: coordinates in the plane's own basis, orthogonal to its normal
    normal = np.array([1.0, 1.0, 0.0])
    tilted = poincare_section(X, plane=(normal, float(X[:, :2].sum(axis=1).mean())))
    q, qn = section_coordinates(tilted)
    assert qn == ["in-plane 1", "in-plane 2"]
    rebuilt = q @ np.linalg.svd(normal[None, :])[2][1:]  # back to 3-D, up to the normal part
    resid = tilted.points - rebuilt
    assert np.allclose(np.cross(resid, normal), 0.0, atol=1e-9)  # what was left out is along it
    # a two-dimensional state: one in-plane coordinate, drawn as its first-return map
    ax2 = plot_section(poincare_section(X[:, :2], plane=(0, 0.0)), labels=["x", "y"])
    assert "first-return map" in ax2.get_ylabel() and ax2.get_xlabel().startswith("y")
    plt.close("all")

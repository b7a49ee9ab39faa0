"""Tier 2: the kd-tree neighbour kernel equals its brute-force twin exactly, ties included."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nolds_sc import nearest_neighbors
from tests import naive


@pytest.mark.parametrize("metric", ["euclidean", "chebyshev"])
@pytest.mark.parametrize("theiler", [0, 1, 7])
@pytest.mark.parametrize("d", [1, 2, 5])
def test_equals_brute_force_on_random_floats(rng, metric, theiler, d):
    pts = rng.normal(size=(700, d))
    idx, dist = nearest_neighbors(pts, theiler=theiler, metric=metric, leaf_size=8)
    ref_idx, ref_dist = naive.nearest_neighbors(pts, theiler, metric)
    np.testing.assert_array_equal(idx, ref_idx)
    np.testing.assert_array_equal(dist, ref_dist)


@pytest.mark.parametrize("metric", ["euclidean", "chebyshev"])
def test_ties_go_to_the_smallest_index(rng, metric):
    # integer coordinates on a tiny grid: almost every query has many equidistant neighbours
    pts = rng.integers(0, 3, size=(600, 2)).astype(float)
    idx, dist = nearest_neighbors(pts, theiler=3, metric=metric, leaf_size=4)
    ref_idx, ref_dist = naive.nearest_neighbors(pts, 3, metric)
    np.testing.assert_array_equal(idx, ref_idx)
    np.testing.assert_array_equal(dist, ref_dist)


def test_all_points_identical_gives_smallest_admissible_index():
    pts = np.ones((50, 3))
    idx, dist = nearest_neighbors(pts, theiler=2)
    ref_idx, _ = naive.nearest_neighbors(pts, 2)
    np.testing.assert_array_equal(idx, ref_idx)
    assert np.all(dist == 0)


def test_no_admissible_neighbour_is_minus_one():
    pts = np.arange(10.0).reshape(-1, 1)
    idx, dist = nearest_neighbors(pts, theiler=9)
    assert np.all(idx == -1) and np.all(np.isinf(dist))


def test_trajectory_data_with_large_theiler(rng):
    # a smooth trajectory, where temporal neighbours are the closest points (the hard case)
    t = np.arange(1500) * 0.05
    pts = np.column_stack([np.sin(t), np.cos(1.3 * t), np.sin(0.7 * t)]) + 1e-3 * rng.normal(size=(1500, 3))
    idx, dist = nearest_neighbors(pts, theiler=40)
    ref_idx, ref_dist = naive.nearest_neighbors(pts, 40)
    np.testing.assert_array_equal(idx, ref_idx)
    np.testing.assert_allclose(dist, ref_dist, rtol=0, atol=0)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(2, 120), d=st.integers(1, 4), theiler=st.integers(0, 10),
       seed=st.integers(0, 2**31 - 1), grid=st.booleans(),
       metric=st.sampled_from(["euclidean", "chebyshev"]))
def test_property_equals_brute_force(n, d, theiler, seed, grid, metric):
    r = np.random.default_rng(seed)
    pts = r.integers(0, 4, size=(n, d)).astype(float) if grid else r.uniform(-1, 1, size=(n, d))
    idx, dist = nearest_neighbors(pts, theiler=theiler, metric=metric, leaf_size=3)
    ref_idx, ref_dist = naive.nearest_neighbors(pts, theiler, metric)
    np.testing.assert_array_equal(idx, ref_idx)
    np.testing.assert_array_equal(dist, ref_dist)


def test_rejects_bad_arguments():
    with pytest.raises(ValueError, match="unknown metric 'manhattan'"):
        nearest_neighbors(np.zeros((5, 2)), metric="manhattan")
    with pytest.raises(ValueError, match="theiler must be >= 0"):
        nearest_neighbors(np.zeros((5, 2)), theiler=-1)
    with pytest.raises(ValueError, match="NaN"):
        nearest_neighbors(np.array([[0.0], [np.nan]]))

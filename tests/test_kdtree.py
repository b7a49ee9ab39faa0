"""Tier 2: the parallel kd-tree build equals its serial plain-Python twin exactly (every array,
node numbering included), for any number of threads."""
import numba
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from nolds_sc import _kernels
from tests import naive


def _assert_same_tree(points, leaf_size):
    got = _kernels.kdtree_build(np.ascontiguousarray(points, dtype=float), leaf_size)
    want = naive.kdtree_build(points, leaf_size)
    names = ("perm", "start", "end", "left", "right", "lo", "hi", "pp")
    for name, g, w in zip(names, got, want):
        np.testing.assert_array_equal(g, w, err_msg=name)


@pytest.mark.parametrize("leaf_size", [1, 4, 16])
@pytest.mark.parametrize("d", [1, 2, 5])
def test_equals_the_serial_build_on_random_floats(rng, d, leaf_size):
    # 3,000 rows: several subtrees are built in parallel (below n/16 rows each)
    _assert_same_tree(rng.normal(size=(3000, d)), leaf_size)


def test_equals_the_serial_build_with_ties_and_duplicates(rng):
    # a tiny integer grid: most coordinates tie, many rows are identical (unsplittable leaves)
    _assert_same_tree(rng.integers(0, 3, size=(2500, 2)).astype(float), 4)
    _assert_same_tree(np.ones((300, 3)), 8)


def test_the_same_tree_for_one_thread_and_for_all(rng):
    pts = rng.normal(size=(20_000, 3))
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = _kernels.kdtree_build(pts, 16)
    finally:
        numba.set_num_threads(before)
    every = _kernels.kdtree_build(pts, 16)
    for a, b in zip(one, every):
        np.testing.assert_array_equal(a, b)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(1, 400), d=st.integers(1, 4), leaf=st.integers(1, 20),
       seed=st.integers(0, 2**31 - 1), grid=st.booleans())
def test_property_equals_the_serial_build(n, d, leaf, seed, grid):
    r = np.random.default_rng(seed)
    pts = r.integers(0, 4, size=(n, d)).astype(float) if grid else r.normal(size=(n, d))
    _assert_same_tree(pts, leaf)

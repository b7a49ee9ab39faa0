"""Embedding: shapes, values, no copy, multivariate layout (tiers 1 and 3)."""
import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from nolds_sc import delay_embed, embed_multivariate


def test_values_and_shape():
    x = np.arange(10.0)
    e = delay_embed(x, dim=3, tau=2)
    assert e.shape == (6, 3)
    np.testing.assert_array_equal(e[0], [0, 2, 4])
    np.testing.assert_array_equal(e[-1], [5, 7, 9])


def test_is_a_read_only_view_without_copy():
    x = np.random.default_rng(0).normal(size=100)
    e = delay_embed(x, dim=4, tau=3)
    assert np.shares_memory(e, x)
    assert not e.flags.writeable


@given(n=st.integers(1, 60), dim=st.integers(1, 6), tau=st.integers(1, 6))
def test_shift_property(n, dim, tau):
    x = np.arange(float(n))
    need = (dim - 1) * tau + 1
    if n < need:
        with pytest.raises(ValueError, match=f"needs at least {need}"):
            delay_embed(x, dim=dim, tau=tau)
        return
    e = delay_embed(x, dim=dim, tau=tau)
    assert e.shape == (n - (dim - 1) * tau, dim)
    # column k is column 0 shifted by k * tau
    for k in range(dim):
        np.testing.assert_array_equal(e[:, k], x[k * tau : k * tau + e.shape[0]])


def test_input_types_agree():
    x = [1, 5, 2, 8, 3, 9, 4]
    ref = delay_embed(np.array(x, float), dim=2, tau=2)
    for variant in (x, np.array(x), np.array(x, np.float32), pd.Series(x)):
        np.testing.assert_array_equal(delay_embed(variant, dim=2, tau=2), ref)


def test_multivariate_layout():
    data = np.column_stack([np.arange(10.0), 100 + np.arange(10.0)])
    e = embed_multivariate(data, dims=[2, 3], taus=[3, 1])
    # span = max(1*3, 2*1) = 3 -> 7 rows; columns: ch0 lags 0,3; ch1 lags 0,1,2
    assert e.shape == (7, 5)
    np.testing.assert_array_equal(e[0], [0, 3, 100, 101, 102])
    np.testing.assert_array_equal(e[-1], [6, 9, 106, 107, 108])


def test_multivariate_rejects_mismatch():
    with pytest.raises(ValueError, match="2 channels but 3 dims"):
        embed_multivariate(np.zeros((10, 2)), dims=[1, 2, 3], taus=1)


def test_rejects_2d_for_scalar_embedding():
    with pytest.raises(ValueError, match="one-dimensional"):
        delay_embed(np.zeros((10, 2)), dim=2, tau=1)

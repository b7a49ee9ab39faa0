"""verdicts.neighbour_gain: how much closer nearest neighbours come per decade of record length,
against published attractor dimensions and the analytic value for noise."""
from __future__ import annotations

import math

import numpy as np
import pytest

from nolds_sc import datasets
from nolds_sc.verdicts import GAIN_FRACTIONS, NOISE_LIKE_SHARE, neighbour_gain


def test_henon_and_lorenz_dimensions():
    """The nearest-neighbour distance to the nearest of N points scales as N^(-1/D). Published:
    the Henon map's information dimension 1.26 (Russell, Hanson & Ott 1980, PRL 45, 1175: 1.26
    capacity; Grassberger & Procaccia 1983, PRL 50, 346: correlation dimension 1.21 +- 0.01),
    the Lorenz attractor's 2.05 +- 0.01 (Grassberger & Procaccia 1983). Asked within 10 % of
    the range those bracket, at two embeddings each; neither is noise-like."""
    x = datasets.henon(40_000, random_state=0)[:, 0]
    for dim in (2, 3):
        g = neighbour_gain(x, dim=dim, tau=1)
        assert 1.21 * 0.9 <= g["dimension"] <= 1.26 * 1.1, g
        assert g["per_decade"] == pytest.approx(math.log(10) / g["dimension"])
        assert not g["noise_like"] and g["coordinates"] == dim
    lz = datasets.lorenz(100_000, dt=0.01, random_state=0)[:, 0]
    for dim in (3, 4):
        g = neighbour_gain(lz, dim=dim, tau=10, theiler=100)
        assert 2.05 * 0.9 <= g["dimension"] <= 2.05 * 1.1, g
        assert not g["noise_like"]


def test_noise_fills_its_embedding():
    """White noise in m coordinates is m-dimensional: its neighbours come ln(10)/m nats closer
    per decade, the least a record can gain, and the gain calls it noise-like."""
    w = np.random.default_rng(1).standard_normal(40_000)
    for dim in (2, 3, 5):
        g = neighbour_gain(w, dim=dim, tau=1)
        assert dim * 0.85 <= g["dimension"] <= dim * 1.15, g
        assert g["noise_like"] and g["dimension"] >= NOISE_LIKE_SHARE * dim


def test_lengths_queries_and_errors():
    """The three leading parts of the record, the same reference points in each (drawn from the
    first quarter), several channels embedded together, and a clear error below the minimum."""
    x = datasets.henon(8_000, random_state=3)
    g = neighbour_gain(x, dim=2, tau=1, n_queries=500)
    m = 8_000 - 1
    assert g["lengths"] == [int(f * m) for f in GAIN_FRACTIONS] and g["coordinates"] == 4
    assert g["mean_ln_distance"][0] > g["mean_ln_distance"][1] > g["mean_ln_distance"][2]
    assert neighbour_gain(x, dim=2, tau=1, n_queries=500) == g  # seeded: the same points
    with pytest.raises(ValueError, match="smaller theiler"):
        neighbour_gain(x[:200, 0], dim=2, tau=1, theiler=40)

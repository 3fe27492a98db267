"""Fragment populations on a mass grid: Eq. mass_dist_cum differenced at bin edges (D25)."""

from __future__ import annotations

import doctest

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import dustmap
from dustmap.model import draw as draw_module
from dustmap.model import fragments
from dustmap.model.products import Products

KAPPA = 13 / 15  # Table 2: lambda = -1.4 = 3 kappa - 4


def _pop(mass, largest, shape=()):
    z = np.zeros(shape)
    return Products(mass=np.zeros(shape + (3,)), phi=np.full(shape + (3,), 0.5), frag_mass=z + mass,
                    frag_largest=z + largest, frag_phi=z + 0.5, frag_index=-1.4, frag_kappa=KAPPA,
                    mass_transferred=z, mass_eroded=z, target_mass_change=z)


def test_hand_checked_bins():
    bins = dustmap.fragment_mass_in_bins(_pop(1.0, 1e-3), [0.0, 1e-4, 1e-3, 1.0])
    # mass below 1e-4 g: (1e-4 / 1e-3)^(13/15) = 10^(-13/15)
    assert bins.tolist() == pytest.approx([0.13593563908785256, 0.8640643609121474, 0.0], rel=1e-14)
    assert dustmap.fragment_mass_below(_pop(2.0, 1e-3), 1e-5) == pytest.approx(2.0 * 0.01 ** KAPPA, rel=1e-14)
    assert dustmap.fragment_mass_below(_pop(2.0, 1e-3), 5.0) == 2.0  # above the largest fragment: all of it
    assert dustmap.fragment_mass_below(_pop(0.0, 0.0), 5.0) == 0.0  # no population


def test_number_density_slope_is_eq_mass_dist():
    # n(m) ~ m^(kappa - 2): the mass per logarithmic bin grows as m^kappa below the largest fragment
    edges = np.logspace(-9, -4, 11)
    bins = dustmap.fragment_mass_in_bins(_pop(1.0, 1e-3), edges)
    ratios = bins[1:] / bins[:-1]
    np.testing.assert_allclose(ratios, (edges[1] / edges[0]) ** KAPPA, rtol=1e-12)


def test_real_outcomes_hold_all_their_fragment_mass():
    rng = np.random.default_rng(2)
    n = 5000
    s = (10 ** rng.uniform(-12, 2, n), 10 ** rng.uniform(-12, 2, n), 10 ** rng.uniform(-4, 4, n),
         rng.uniform(0.01, 1, n), rng.uniform(0.01, 1, n))
    o = dustmap.outcome(*s)
    edges = np.concatenate([[0.0], np.logspace(-14, 3, 60)])
    for branch in (o.primary, o.alternative, o.breakup, dustmap.draw(o, rng).products):
        bins = dustmap.fragment_mass_in_bins(branch, edges)
        assert bins.shape == (n, 60) and np.all(bins >= 0) and np.all(np.isfinite(bins))
        np.testing.assert_allclose(bins.sum(axis=-1), branch.frag_mass, rtol=1e-12, atol=0)
    labels = set(np.asarray(dustmap.LABELS)[o.classification.label[o.primary.frag_mass > 0]])
    assert {"F1", "F2", "S4"} <= labels  # the sample has fragmenting outcomes to test


def test_shapes_broadcast():
    p = _pop(1.0, 1e-3, shape=(2, 3))
    assert dustmap.fragment_mass_in_bins(p, [0, 1e-4, 1]).shape == (2, 3, 2)
    assert dustmap.fragment_mass_below(p, np.array([1e-4, 1e-3, 1.0])).shape == (2, 3)


@pytest.mark.parametrize("edges", [[1.0], [0.0, 0.0], [1.0, 0.5], [-1.0, 1.0], [0.0, float("nan")], [[0.0, 1.0]]])
def test_bad_edges_are_refused(edges):
    with pytest.raises(ValueError, match="fragment_mass_in_bins: edges must be"):
        dustmap.fragment_mass_in_bins(_pop(1.0, 1e-3), edges)


@settings(max_examples=200, deadline=None)
@given(mass=st.floats(1e-12, 1e2), frac=st.floats(1e-6, 1.0), a=st.floats(0, 1e3), b=st.floats(0, 1e3))
def test_cumulative_is_monotone_and_bounded(mass, frac, a, b):
    p = _pop(mass, mass * frac)
    lo, hi = sorted((a, b))
    fa, fb = float(dustmap.fragment_mass_below(p, lo)), float(dustmap.fragment_mass_below(p, hi))
    assert 0 <= fa <= fb <= mass


@pytest.mark.parametrize("module", [fragments, draw_module])
def test_docstring_examples(module):
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0


@pytest.mark.parametrize("m", [float("nan"), -1.0, [1e-3, float("nan")]])
def test_bad_masses_are_refused(m):
    with pytest.raises(ValueError, match="fragment_mass_below: m must be masses >= 0"):
        dustmap.fragment_mass_below(_pop(1.0, 1e-3), m)
    assert dustmap.fragment_mass_below(_pop(1.0, 1e-3), float("inf")) == 1.0

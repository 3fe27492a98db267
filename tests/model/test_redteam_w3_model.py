"""Red-team review of w3 (model): fragment bins against their documented bound."""

import numpy as np

import dustmap


def test_bins_sum_to_frag_mass_up_to_rounding():
    # the bins are differences of Eq. mass_dist_cum at the edges: their sum telescopes only up to rounding,
    # so it can exceed frag_mass by an ulp; the docstring must not promise "at most frag_mass"
    o = dustmap.outcome(np.full(2000, 1e-2), np.logspace(-2, 1, 2000), np.full(2000, 1000.0), 0.15, 0.15)
    pr = o.primary
    b = dustmap.fragment_mass_in_bins(pr, np.concatenate([[0.0], np.logspace(-20, 2, 100)]))
    assert np.all(b >= 0)
    np.testing.assert_allclose(b.sum(axis=-1), pr.frag_mass, rtol=1e-14, atol=0)
    doc = dustmap.fragment_mass_in_bins.__doc__
    assert "summing to at most" not in doc

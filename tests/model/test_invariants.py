"""Invariants over the whole domain, property-based (hypothesis) and by a dense sweep.

Domain: masses 1e-12..1e2 g, mass ratios 1..1e14, velocities 1e-4..1e4 cm/s,
filling factors 0.01..1.  Every branch (primary, alternative, B1 breakup) must
conserve mass to 1e-12 relative, keep every filling factor in (0, 1], give
probabilities in [0, 1] summing to 1, contain no NaN or inf, raise no numpy
warning (pytest's filterwarnings = error), and not depend on argument order.
"""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from dustmap import classify, load_params, outcome

PARAMS = load_params()

log_mp = st.floats(-12.0, 2.0)
collision = st.tuples(
    log_mp,
    st.floats(0.0, 14.0),  # log10 mass ratio, cut to the 1e2 g ceiling below
    st.floats(-4.0, 4.0),  # log10 v
    st.floats(0.01, 1.0),
    st.floats(0.01, 1.0),
    st.booleans(),  # which body is passed first
)


def _arrays(rows):
    a = np.array([r[:5] for r in rows], dtype=float)
    lmp = a[:, 0]
    lmt = np.minimum(lmp + a[:, 1], 2.0)
    swap = np.array([r[5] for r in rows])
    mp, mt = 10**lmp, 10**lmt
    m1, m2 = np.where(swap, mt, mp), np.where(swap, mp, mt)
    return m1, m2, 10 ** a[:, 2], a[:, 3], a[:, 4]


def check_invariants(m1, m2, v, phi1, phi2, p=PARAMS):
    o = outcome(m1, m2, v, phi1, phi2, p)
    c = o.classification
    total = m1 + m2
    for name in ("primary", "alternative", "breakup"):
        b = getattr(o, name)
        present = {"primary": np.ones(len(m1), bool), "alternative": c.alt_label >= 0,
                   "breakup": (c.label == 4) | (c.alt_label == 4)}[name]
        for field in ("mass", "phi", "frag_mass", "frag_largest", "frag_phi", "mass_transferred", "mass_eroded", "target_mass_change"):
            assert np.all(np.isfinite(getattr(b, field))), (name, field)
        np.testing.assert_allclose(b.total_mass[present], total[present], rtol=1e-12, atol=0, err_msg=name)
        assert np.all((b.phi > 0) & (b.phi <= 1)), name
        assert np.all((b.frag_phi > 0) & (b.frag_phi <= 1)), name
        assert np.all(b.mass >= 0) and np.all(b.frag_mass >= 0), name
        assert np.all(b.frag_largest <= b.frag_mass * (1 + 1e-15)), name
        assert np.all(b.mass_transferred >= 0) and np.all(b.mass_eroded >= 0)
    assert np.all((c.p_label >= 0) & (c.p_label <= 1))
    for i in range(min(len(m1), 50)):
        probs = [x["probability"] for x in c.outcomes(i)]
        assert all(0 <= q <= 1 for q in probs)
        assert abs(sum(probs) - 1.0) < 1e-12
    # the primary products define the same growth colour as the label
    np.testing.assert_array_equal(o.primary.growth, c.growth)
    # argument order does not matter
    o2 = outcome(m2, m1, v, phi2, phi1, p)
    np.testing.assert_array_equal(o2.classification.label, c.label)
    np.testing.assert_array_equal(o2.classification.alt_label, c.alt_label)
    np.testing.assert_array_equal(o2.classification.p_label, c.p_label)
    np.testing.assert_array_equal(o2.primary.mass, o.primary.mass)
    np.testing.assert_array_equal(o2.primary.phi, o.primary.phi)
    np.testing.assert_array_equal(o2.primary.frag_mass, o.primary.frag_mass)
    return o


@settings(max_examples=150, deadline=None)
@given(st.lists(collision, min_size=1, max_size=40))
def test_invariants_property(rows):
    check_invariants(*_arrays(rows))


@settings(max_examples=40, deadline=None)
@given(st.lists(collision, min_size=1, max_size=20), st.sampled_from([10.0, 100.0, 1000.0]), st.sampled_from([0.05, 0.2]))
def test_invariants_other_parameters(rows, r_m, eps):
    check_invariants(*_arrays(rows), p=PARAMS.replace(r_m=r_m, epsilon=eps, b1_breakup_body="target", f3_transfer_basis="compact_volume"))


def test_dense_sweep_no_nan_no_warning():
    rng = np.random.default_rng(2010)
    n = 200_000
    lmp = rng.uniform(-12, 2, n)
    lmt = np.minimum(lmp + rng.uniform(0, 14, n) * rng.random(n) ** 2, 2.0)
    m1, m2 = 10**lmp, 10**lmt
    v = 10 ** rng.uniform(-4, 4, n)
    phi1, phi2 = rng.uniform(0.01, 1, n), rng.uniform(0.01, 1, n)
    o = check_invariants(m1, m2, v, phi1, phi2)
    # the sweep reaches every type and every label
    assert set(np.unique(o.classification.ctype)) == set(range(8))
    assert set(np.unique(o.classification.label)) | set(np.unique(o.classification.alt_label)) >= set(range(9))


def test_domain_corners():
    corners = np.array(np.meshgrid([1e-12, 1e2], [1e-12, 1e2], [1e-4, 1e4], [0.01, 1.0], [0.01, 1.0])).reshape(5, -1)
    check_invariants(*corners)


def test_classify_probabilities_in_range():
    c = classify(np.logspace(-12, 2, 1000), 1e2, 10.0, 0.1, 0.1)
    assert np.all((c.p_label >= 0) & (c.p_label <= 1))

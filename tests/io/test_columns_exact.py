"""The batch columns' shortcuts give the plain formulas' values bit for bit (swap test, selections, domain flag)."""

import numpy as np

import dustmap
from dustmap.io import columns
from dustmap.io.batch import Chunk
from dustmap.model.classify import MODEL_MASS_RANGE, MODEL_VELOCITY_RANGE, in_model_domain
from dustmap.model.outcomes import LABEL_CODES
from batch_samples import sample

SPECIAL = np.array([0.0, -0.0, 0.5, np.nextafter(0.5, 0), np.nextafter(0.5, 1), 0.25, 1.0, np.nextafter(1.0, 0),
                    np.nextafter(1.0, 2), 2.0, -1.0, 1e-300, 5e-324, np.inf, -np.inf, np.nan, 0.49999999999999994])


def _edges(n, seed):
    """batch_samples rows with masses and velocities on and just beyond the model domain's ends."""
    m1, m2, v, phi1, phi2 = (np.array(x) for x in sample(n, seed))
    (mlo, mhi), (vlo, vhi) = MODEL_MASS_RANGE, MODEL_VELOCITY_RANGE
    rng = np.random.default_rng(seed)
    for arr, lo, hi in ((m1, mlo, mhi), (m2, mlo, mhi), (v, vlo, vhi)):
        edge = np.array([lo, hi, np.nextafter(lo, 0), np.nextafter(hi, np.inf), lo * 1e-3, hi * 1e3])
        k = rng.integers(0, n, n // 5)
        arr[k] = rng.choice(edge, k.size)
    m2[:50] = m1[:50]  # equal masses
    return m1, m2, v, phi1, phi2


def test_swap_test_p_below_half_is_one_minus_p_above_p():
    rng = np.random.default_rng(0)
    p = np.concatenate([SPECIAL, rng.random(100_000), 0.5 + rng.normal(0, 1e-15, 10_000)])
    with np.errstate(invalid="ignore"):
        assert np.array_equal(1.0 - p > p, p < 0.5)


def test_select_is_where_bit_for_bit():
    rng = np.random.default_rng(1)
    values = np.concatenate([SPECIAL, rng.normal(size=5000)])
    for density in (0.0, 0.01, 0.5, 1.0):
        mask = rng.random(values.size) < density
        assert columns._select(mask, values).tobytes() == np.where(mask, values, 0.0).tobytes()


def test_columns_equal_the_plain_formulas():
    params = dustmap.load_params()
    b1 = LABEL_CODES["B1"]
    for seed in (3, 4):
        rows = _edges(20_000, seed)
        c = dustmap.classify(*rows, params)
        swap, lab, alt, p, has_alt, g, ag = columns._ordered(c)
        alt0, p0 = np.ravel(c.alt_label), np.ravel(c.p_label)
        assert np.array_equal(swap, (alt0 >= 0) & (1.0 - p0 > p0))
        q = 1.0 - p
        want_alt_p = np.where(has_alt, q, 0.0)
        want_breakup = (np.where(lab == b1, p, 0.0) + np.where(has_alt & (alt == b1), q, 0.0)) * c.p_frag
        alt_p, p_breakup = columns._breakup_probabilities(lab, alt, p, has_alt, c.p_frag)
        assert alt_p.tobytes() == want_alt_p.tobytes() and p_breakup.tobytes() == want_breakup.tobytes()
        assert swap.any() and has_alt.any() and (lab == b1).any() and (alt == b1).any()  # every branch is exercised
        domain = in_model_domain(c.mp, c.mt, c.v)
        assert np.array_equal(in_model_domain(c.mp, c.mt, c.v, ordered=True), domain) and domain.any() and not domain.all()
        cols = {col.name: col.values for col in columns.classify_columns(Chunk(1, *rows), c)}
        assert cols["alt_probability"].tobytes() == want_alt_p.tobytes()
        assert cols["p_breakup"].tobytes() == want_breakup.tobytes()
        assert np.array_equal(cols["in_model_domain"], domain)

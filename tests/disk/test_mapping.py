"""The outcome -> DustPy channel table (docs/dustpy.md, D24) on hand-checked pairs; plain arrays, no DustPy.

Each test builds a two-bin grid (projectile bin 0, target bin 1) in one
cell, so that the pair (0, 1) is the collision of the test and the
expected p_stick / p_frag follow from the table by hand.
"""

from __future__ import annotations

import numpy as np
import pytest

import dustmap
from dustmap.dustpy import Coupling, probabilities
from dustmap.dustpy.mapping import branch_weights

L = dustmap.LABELS.index


def pair(mp, mt, v, phip, phit, **options):
    """(p_stick, p_frag) of the pair (0, 1) of the grid [mp, mt] in one cell (of (0, 0) of [mp] if mp = mt)."""
    m = np.array([mp, mt] if mt > mp else [mp])
    fill = np.array([[phip, phit]])[:, : m.size]
    vrel = np.full((1, m.size, m.size), float(v))
    ps, pf = probabilities(m, fill, vrel, **options)
    k = m.size - 1
    assert ps[0, 0, k] == ps[0, k, 0] and pf[0, 0, k] == pf[0, k, 0]  # mirrored
    return float(ps[0, 0, k]), float(pf[0, 0, k])


def label(mp, mt, v, phip, phit):
    c = dustmap.classify(mp, mt, v, phip, phit)
    return dustmap.LABELS[int(c.label)], dustmap.TYPES[int(c.ctype)]


def test_hit_and_stick_sticks():
    assert label(1e-10, 1e-10, 1e-3, 0.15, 0.15) == ("S1", "pp")
    assert pair(1e-10, 1e-10, 1e-3, 0.15, 0.15) == (1.0, 0.0)


def test_s4_in_an_erosion_pair_matches_the_target_gain():
    # cC, 1e-6 g on 1e-3 g at 5 m/s: S4, the target gains f = 2.3 % of m_p; DustPy's erosion pair:
    # stick (target +m_p) and erosion (target -X m_p) with s - X (1 - s) = f
    assert label(1e-6, 1e-3, 500.0, 0.64, 0.64) == ("S4", "cC")
    ps, pf = pair(1e-6, 1e-3, 500.0, 0.64, 0.64)
    assert ps == pytest.approx(1.023 / 2, rel=1e-12) and pf == pytest.approx(0.977 / 2, rel=1e-12)
    ps, pf = pair(1e-6, 1e-3, 500.0, 0.64, 0.64, excavated_mass=3.0)
    assert ps == pytest.approx(3.023 / 4, rel=1e-12) and pf == pytest.approx(0.977 / 4, rel=1e-12)
    assert ps - 3.0 * pf == pytest.approx(0.023, rel=1e-12)  # the target's mean gain, in m_p


def test_s4_in_a_full_fragmentation_pair_matches_the_fragment_mass():
    # pc, similar-sized (1e-3 g on 2e-3 g) at 3 m/s: S4 with dm of Eq. F3_mass_trans; fragments (1 - f) m_p
    assert label(1e-3, 2e-3, 300.0, 0.15, 0.64) == ("S4", "pc")
    o = dustmap.outcome(1e-3, 2e-3, 300.0, 0.15, 0.64)
    frag = 1e-3 - float(o.primary.mass_transferred)
    assert frag == pytest.approx(9.09775e-4, rel=1e-6)
    ps, pf = pair(1e-3, 2e-3, 300.0, 0.15, 0.64)
    assert pf == pytest.approx(frag / 3e-3, rel=1e-12) and ps == pytest.approx(1 - frag / 3e-3, rel=1e-12)


def test_f3_puts_the_porous_target_into_fragments():
    assert label(1e-3, 2e-3, 300.0, 0.64, 0.15) == ("F3", "cp")
    o = dustmap.outcome(1e-3, 2e-3, 300.0, 0.64, 0.15)
    frag = 2e-3 - float(o.primary.mass_transferred)  # m_t - dm
    assert frag == pytest.approx(1.81955e-3, rel=1e-6)
    ps, pf = pair(1e-3, 2e-3, 300.0, 0.64, 0.15)
    assert pf == pytest.approx(frag / 3e-3, rel=1e-12) and ps == pytest.approx(1 - frag / 3e-3, rel=1e-12)


def test_f2_with_a_porous_projectile_is_clipped_to_the_excavated_mass():
    # pP at 8 m/s: erosion of e = 2.94 m_p, more than DustPy's X = 1 can remove: all frag
    assert label(1e-4, 1.0, 800.0, 0.15, 0.15) == ("F2", "pP")
    e = -float(dustmap.outcome(1e-4, 1.0, 800.0, 0.15, 0.15).primary.target_mass_change) / 1e-4
    assert e == pytest.approx(2.9372, rel=1e-4)
    assert pair(1e-4, 1.0, 800.0, 0.15, 0.15) == (0.0, 1.0)
    ps, pf = pair(1e-4, 1.0, 800.0, 0.15, 0.15, excavated_mass=5.0)  # unclipped: exact target loss
    assert pf == pytest.approx((1 + e) / 6, rel=1e-12) and ps == pytest.approx((5 - e) / 6, rel=1e-12)
    assert ps - 5.0 * pf == pytest.approx(-e, rel=1e-12)


def test_f2_with_a_compact_projectile_keeps_it_mostly():
    # cP at 3.5 m/s: the compact projectile survives (D20), the target loses e m_p; DustPy: erosion with
    # probability e / X (target loss exact), bounce otherwise
    assert label(1e-6, 1e-2, 351.86, 0.64, 0.15) == ("F2", "cP")
    e = -float(dustmap.outcome(1e-6, 1e-2, 351.86, 0.64, 0.15).primary.target_mass_change) / 1e-6
    assert e == pytest.approx(0.84568, rel=1e-4)
    ps, pf = pair(1e-6, 1e-2, 351.86, 0.64, 0.15)
    assert ps == 0.0 and pf == pytest.approx(e, rel=1e-12)
    ps, pf = pair(1e-6, 1e-2, 351.86, 0.64, 0.15, excavated_mass=2.0)
    assert ps == 0.0 and pf == pytest.approx(e / 2, rel=1e-12)


def test_b2_alternative_of_s2():
    # pP, 1e-3 g on 1 g at 30 cm/s: S2 with P = 2/3, else B2 (the target loses m_p to the projectile)
    c = dustmap.classify(1e-3, 1.0, 30.0, 0.15, 0.15)
    assert (dustmap.LABELS[int(c.label)], dustmap.LABELS[int(c.alt_label)]) == ("S2", "B2")
    assert float(c.p_label) == pytest.approx(2 / 3, rel=1e-12)
    ps, pf = pair(1e-3, 1.0, 30.0, 0.15, 0.15)
    assert ps == pytest.approx(2 / 3, rel=1e-12) and pf == pytest.approx(1 / 3, rel=1e-12)
    ps, pf = pair(1e-3, 1.0, 30.0, 0.15, 0.15, excavated_mass=2.0)
    assert ps == pytest.approx(2 / 3, rel=1e-12) and pf == pytest.approx(1 / 6, rel=1e-12)
    ps, pf = pair(1e-3, 1.0, 30.0, 0.15, 0.15, weighting="event")
    assert ps == pytest.approx(2 / 3, rel=1e-12) and pf == 0.0  # B2 bounces


def test_b1_bounces_and_its_breakup_option():
    assert label(1e-3, 1e-3, 10.0, 0.64, 0.64) == ("B1", "cc")
    assert pair(1e-3, 1e-3, 10.0, 0.64, 0.64) == (0.0, 0.0)
    assert pair(1e-3, 1e-3, 10.0, 0.64, 0.64, b1_breakup="frag") == (0.0, 1e-4)


def test_f1_fragments():
    assert label(1e-3, 1e-3, 1e3, 0.64, 0.64) == ("F1", "cc")
    assert pair(1e-3, 1e-3, 1e3, 0.64, 0.64) == (0.0, 1.0)


def test_event_weighting_table():
    lab = np.array([L(k) for k in dustmap.LABELS] + [-1], dtype=np.int8)
    for erosion in (True, False):
        s, f = branch_weights(lab, np.full(lab.size, erosion), 1.0, "event")
        assert s.tolist() == [1, 1, 1, 0, 0, 0, 0, 0, 0, 0]
        assert f.tolist() == [0, 0, 0, 1, 0, 0, 1, 1, 1, 0]


def test_mass_weighting_needs_products():
    with pytest.raises(ValueError, match="needs the products"):
        branch_weights(np.array([L("S4")], dtype=np.int8), np.array([True]), 1.0, "mass")


def test_mass_ratio_of_exactly_r_m_on_a_grid_is_similar_sized():
    # 4 bins per decade: bins j and j + 4 are a factor 10 = r_m apart, up to round-off (D24)
    m = np.logspace(-12, 2, 57)
    ratio = m[4:] / m[:-4]
    assert np.any(ratio > 10.0) and np.all(np.abs(ratio / 10 - 1) < 1e-12)
    c = Coupling(m)
    full = np.zeros((57, 57), dtype=bool)
    full[np.arange(53), np.arange(4, 57)] = True
    j, i = np.triu_indices(57)
    assert not c.erosion[full[j, i]].any()  # ratio 10: full fragmentation, as in DustPy
    assert c.erosion[(i - j) == 5].all()  # ratio 17.8: erosion
    # compact 1e-5 g on 1e-4 g at 10 m/s: F1 (similar-sized), never cC's S4
    fill = np.full((1, 57), 0.64)
    ps, pf = c(fill, np.full((1, 57, 57), 1e3))
    assert np.all(pf[0][full] == 1.0) and not ps[0][full].any()


def test_options_are_checked():
    m = np.array([1e-6, 1e-3])
    for bad in (dict(weighting="rate"), dict(b1_breakup="half"), dict(domain="maybe"), dict(excavated_mass=-1)):
        with pytest.raises(ValueError):
            Coupling(m, **bad)
    with pytest.raises(ValueError, match="strictly increasing"):
        Coupling(m[::-1])

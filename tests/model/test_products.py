"""Products of every outcome, hand-derived from Sects. 3 and 5 (Table 3)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

from dustmap import LABELS, outcome
from dustmap.model import physics as ph

P, C = 0.15, 0.64


def one(m1, m2, v, phi1, phi2, params, branch="primary"):
    """Outcome of a 1-element batch (products indexed [0, slot])."""
    o = outcome(*(np.atleast_1d(x) for x in (m1, m2, v, phi1, phi2)), params)
    b = getattr(o, branch)
    return o, b


def test_s1_merges_fluffier(params):
    # Eq. porosity_S1 (D12), equal bodies: Psi_new = Psi * 2^0.425 -> phi = 0.15 / 1.3423 = 0.11175
    o, b = one(1e-6, 1e-6, 0.1, P, P, params)
    assert o.classification.label_names[0] == "S1"
    assert_allclose(b.mass[0], [2e-6, 0, 0])
    assert_allclose(b.phi[0, 0], P * 2**-0.425, rtol=1e-14)
    assert b.target_mass_change[0] == 1e-6


def test_s2a_keeps_porosity(params):
    # Eq. porosity_S2a: volume-weighted; V = m / (rho0 phi):
    # V_p = 1e-3 / 0.2, V_t = 1.2e-3 / 0.6 -> phi = (1e-3 + 1.2e-3) / (2 (5e-3 + 2e-3)) = 0.157143
    o, b = one(1e-3, 1.2e-3, 20.0, 0.1, 0.3, params)
    assert o.classification.label_names[0] == "S2"
    assert_allclose(b.mass[0, 0], 2.2e-3)
    assert_allclose(b.phi[0, 0], 2.2e-3 / (2 * (1e-3 / 0.2 + 1.2e-3 / 0.6)), rtol=1e-14)


def test_s2b_exp4_compacts_projectile(params):
    # pC, m_p = 1e-10 g at 100 cm/s: Exp 4 region -> Eq. porosity_S2b (D6):
    # V_t = 1e-4 / 1.28, V_p = 1e-10 / 0.3, projectile compacted to 0.225 occupies V_p * 0.15 / 0.225
    o, b = one(1e-10, 1e-4, 100.0, P, C, params)
    assert o.classification.label_names[0] == "S2"
    vt, vp = 1e-4 / 1.28, 1e-10 / 0.3
    assert_allclose(b.phi[0, 0], (vt * C + vp * P) / (vt + vp * P / 0.225), rtol=1e-14)
    # the same collision outside the Exp 4 region (pc, similar-sized) uses Eq. porosity_S2a
    o2, b2 = one(1e-10, 2e-10, 80.0, P, C, params)  # v_S1 = 42 < 80 < 100
    assert o2.classification.label_names[0] == "S2"
    vt2, vp2 = 2e-10 / 1.28, 1e-10 / 0.3
    assert_allclose(b2.phi[0, 0], (vt2 * C + vp2 * P) / (vt2 + vp2), rtol=1e-14)


def test_s3_compact_projectile(params):
    # cP, 1e-2 g glass-like projectile (0.64) into a 1e4 g porous target at 200 cm/s:
    # V_new = V_t + 5/4 V_p - gamma m_p v (Eq. S3_new_vol_porous); phi = solid / V_new (Eq. porosity_S3)
    o, b = one(1e-2, 1e4, 200.0, C, P, params)
    assert o.classification.label_names[0] == "S3"
    vt, vp = 1e4 / 0.3, 1e-2 / 1.28
    v_new = vt + 1.25 * vp - 8.3e-3 * 1e-2 * 200.0
    assert_allclose(b.mass[0, 0], 1e4 + 1e-2)
    assert_allclose(b.phi[0, 0], (vt * P + vp * C) / v_new, rtol=1e-14)
    assert b.phi[0, 0] > P  # Table 3: compaction


def test_s3_porous_projectile(params):
    # pP at 250 cm/s, m_p = 1e-2 g: V_cr = (E / E_t)^(3/4), E = 0.5 * 1e-2 * 250^2 = 312.5 erg (D13)
    o, b = one(1e-2, 1e4, 250.0, P, P, params)
    assert o.classification.label_names[0] == "S3"
    vt, vp = 1e4 / 0.3, 1e-2 / 0.3
    v_cr = (312.5 / 3.5e4) ** 0.75
    assert_allclose(b.phi[0, 0], (vt + vp) * P / (vt + vp - v_cr), rtol=1e-14)


def test_s4_pC(params):
    # 2.3 % of m_p to the target at 1.5 phi_p; the rest fragments with mu = (500/100)^-1.1 = 0.17034
    o, b = one(1e-2, 1e4, 500.0, P, C, params)
    assert o.classification.label_names[0] == "S4"
    assert_allclose(b.mass_transferred[0], 2.3e-4, rtol=1e-14)
    assert_allclose(b.mass[0, 0], 1e4 + 2.3e-4, rtol=1e-15)
    assert_allclose(b.frag_mass[0], 0.977e-2, rtol=1e-14)
    assert_allclose(b.frag_largest[0], 5**-1.1 * 1e-2, rtol=1e-14)
    assert b.frag_phi[0] == P and b.frag_index == -1.4
    assert_allclose(b.frag_kappa, 2.6 / 3)
    # Table 3: target "fluffier" (porous material added to a compact target)
    assert b.phi[0, 0] < C


def test_s4_pc_transfer_follows_f3(params):
    # pc at 300 cm/s: dm = m_p 1.5 phi_p (0.59 - 0.189) = 1e-3 * 0.225 * 0.401 (Eq. F3_mass_trans, D7)
    o, b = one(1e-3, 2e-3, 300.0, P, C, params)
    dm = 1e-3 * 0.225 * 0.401
    assert_allclose(b.mass_transferred[0], dm, rtol=1e-12)
    assert_allclose(b.frag_mass[0], 1e-3 - dm, rtol=1e-12)
    # above 936.5 cm/s nothing is transferred: target conserved, yellow (D17)
    o2, b2 = one(1e-3, 2e-3, 2000.0, P, C, params)
    assert b2.mass_transferred[0] == 0 and b2.target_mass_change[0] == 0
    assert b2.growth[0] == 1 and o2.classification.growth == 1


def test_s4_cC_uses_aggregate_mu(params):
    # cC at 500 cm/s: mu from Eq. mu_v_ag-ag = 5^-0.31 = 0.60696
    o, b = one(1e-3, 1e3, 500.0, C, C, params)
    assert o.classification.label_names[0] == "S4"
    assert_allclose(b.frag_largest[0], 5**-0.31 * 1e-3, rtol=1e-14)


def test_b1_compaction_both_bodies(params):
    # pp equal 1 g bodies at 50 cm/s: each moves at 25 cm/s in the CM frame (Eqs. red_mass_1/2)
    o, b = one(1.0, 1.0, 50.0, P, P, params)
    assert o.classification.label_names[0] == "B1"
    want = ph.b1_compaction(25.0, P, params)
    assert_allclose(b.phi[0, :2], [want, want], rtol=1e-14)
    assert want > P
    assert_allclose(b.mass[0], [1.0, 1.0, 0.0])
    # m_p << m_t: the target is not compacted (Sect. 3 B1)
    o2, b2 = one(1.0, 1e6, 50.0, P, C, params)
    assert o2.classification.label_names[0] == "B1"
    assert_allclose(b2.phi[0, 0], C, rtol=1e-9)
    assert b2.phi[0, 1] > P


@pytest.mark.parametrize(
    "rule, phip, phit, expected_mass, halves_phi_slot",
    [
        ("weaker", P, C, [2.0, 0.5, 0.5], 1),  # pc: the porous projectile is weaker
        ("weaker", C, P, [1.0, 1.0, 1.0], 0),  # cp: the porous target is weaker
        ("target", P, C, [1.0, 1.0, 1.0], 0),
        ("projectile", C, P, [2.0, 0.5, 0.5], 1),
    ],
)
def test_b1_breakup_body_rules(params, rule, phip, phit, expected_mass, halves_phi_slot):
    # D10: the breaking body splits into two equal halves at its compacted filling factor
    p = params.replace(b1_breakup_body=rule)
    o, _ = one(1.0, 2.0, 50.0, phip, phit, p)  # v_S2 ~ 8 < 50 < 100: B1
    assert o.classification.label_names[0] == "B1"
    brk, prim = o.breakup, o.primary
    assert_allclose(brk.mass[0], expected_mass)
    # the halves carry the compacted phi of the body that broke (as after the bounce)
    assert_allclose(brk.phi[0, 2], prim.phi[0, halves_phi_slot], rtol=1e-14)
    assert_allclose(brk.phi[0, halves_phi_slot], prim.phi[0, halves_phi_slot], rtol=1e-14)
    broke_target = halves_phi_slot == 0
    assert brk.target_mass_change[0] == (-1.0 if broke_target else 0.0)
    assert bool(o.classification.breakup_is_target) == broke_target


def test_b1_breakup(params):
    # P_frag = 1e-4: the weaker (more porous) body breaks into two halves (D10)
    o, _ = one(1.0, 1e6, 50.0, P, C, params)
    brk = o.breakup
    assert_allclose(brk.mass[0], [1e6, 0.5, 0.5])
    assert brk.target_mass_change[0] == 0
    # equal porosity: the target breaks -> the target loses mass (red)
    o2, _ = one(1.0, 1.0, 50.0, P, P, params)
    assert_allclose(o2.breakup.mass[0], [0.5, 1.0, 0.5])
    assert o2.breakup.growth[0] == 2
    assert [x["growth"] for x in o2.classification.outcomes(0)] == ["yellow", "red"]


def test_b2_mass_transfer(params):
    # pP, m_p = 1 g at 100 cm/s: the target loses one projectile mass, compacted x1.5 onto the
    # projectile: phi = (V_p 0.15 + V_add 0.15) / (V_p + V_add 0.15 / 0.225), V_p = V_add = 1/0.3
    o, b = one(1.0, 1e6, 100.0, P, P, params)
    assert o.classification.label_names[0] == "B2"
    assert_allclose(b.mass[0], [1e6 - 1.0, 2.0, 0.0])
    assert_allclose(b.phi[0, 1], 1.0 / (1 / 0.3 + (1 / 0.3) * (0.15 / 0.225)), rtol=1e-14)
    assert_allclose(b.phi[0, 1], 0.18, rtol=1e-14)


def test_f1(params):
    # two largest fragments hold mu (m_p + m_t) with mu = 5^-0.31 -> largest = 0.5 * 0.60696 * 2e-3
    o, b = one(1e-3, 1e-3, 500.0, 0.1, 0.3, params)
    assert o.classification.label_names[0] == "F1"
    assert_allclose(b.mass[0], [0, 0, 0])
    assert_allclose(b.frag_mass[0], 2e-3)
    assert_allclose(b.frag_largest[0], 0.5 * 5**-0.31 * 2e-3, rtol=1e-14)
    # D14: solid-volume mean 2e-3 / (1e-3/0.1 + 1e-3/0.3) = 0.15 (not the plain mean 0.2)
    assert_allclose(b.frag_phi[0], 0.15, rtol=1e-14)
    assert b.target_mass_change[0] == pytest.approx(0.5 * 5**-0.31 * 2e-3 - 1e-3)


def test_f2_porous_target(params):
    # Eq. mass_loss_erosion_porous: 0.075 * 10 * (1e-2 / 3.18e-12)^0.092 * 1e-2 = 0.05608 g
    o, b = one(1e-2, 1e4, 1000.0, P, P, params)
    assert o.classification.label_names[0] == "F2"
    dm = 0.075 * 10 * (1e-2 / 3.18e-12) ** 0.092 * 1e-2
    assert_allclose(b.mass_eroded[0], dm, rtol=1e-14)
    assert_allclose(dm, 0.05608, rtol=1e-3)
    assert_allclose(b.mass[0, 0], 1e4 - dm)
    assert_allclose(b.frag_mass[0], dm + 1e-2)


def test_f2_compact_projectile_survives(params):
    # D20: in cP the compact projectile rebounds intact; the ejecta are eroded target material
    o, b = one(1e-3, 1.0, 400.0, C, P, params)
    assert o.classification.label_names[0] == "F2"
    dm = 0.075 * 4 * (1e-3 / 3.18e-12) ** 0.092 * 1e-3
    assert_allclose(b.mass[0], [1.0 - dm, 1e-3, 0.0], rtol=1e-14)
    assert_allclose(b.frag_mass[0], dm, rtol=1e-14)
    assert_allclose(b.frag_phi[0], P, rtol=1e-14)
    # a porous projectile is destroyed: ejecta = dm + m_p at their solid-volume mean phi
    o2, b2 = one(1e-3, 1.0, 400.0, 0.3, P, params)
    assert_allclose(b2.frag_mass[0], dm + 1e-3, rtol=1e-14)
    assert_allclose(b2.frag_phi[0], (dm + 1e-3) / (dm / P + 1e-3 / 0.3), rtol=1e-14)


def test_f2_largest_fragment(params):
    # eroded material: largest fragment mu_exp(v) m_p (D15): 10^-1.1 * 1e-2 at 1000 cm/s
    o, b = one(1e-2, 1e4, 1000.0, P, P, params)
    assert_allclose(b.frag_largest[0], 10**-1.1 * 1e-2, rtol=1e-14)


def test_f2_eroded_mass_capped_at_target(params):
    # cP at 1e4 cm/s with a barely different-sized target: the law would erode more than m_t
    o, b = one(1.0, 11.0, 1e4, C, P, params)
    assert o.classification.label_names[0] == "F2"
    assert b.mass_eroded[0] == 11.0 and b.mass[0, 0] == 0.0 and b.mass[0, 1] == 1.0


def test_f3(params):
    # cp at 300 cm/s: the compact 1e-3 g projectile gains dm = m_t 1.5 phi_t (0.59 - 0.189)
    # = 2e-3 * 0.225 * 0.401 from the porous 2e-3 g target (Eq. F3_mass_trans, D7, D21)
    o, b = one(1e-3, 2e-3, 300.0, C, P, params)
    assert o.classification.label_names[0] == "F3"
    dm = 2e-3 * 0.225 * 0.401
    assert_allclose(b.mass[0, 1], 1e-3 + dm, rtol=1e-14)
    assert_allclose(b.frag_mass[0], 2e-3 - dm, rtol=1e-14)
    # like F1: the two largest hold mu (3^-0.31) of the fragmenting mass (D15)
    assert_allclose(b.frag_largest[0], 0.5 * 3**-0.31 * (2e-3 - dm), rtol=1e-14)
    assert b.phi[0, 1] < C  # Table 3 (indices swapped): the compact body gets fluffier


@pytest.mark.parametrize(
    "args",
    [
        (1e-6, 1e-6, 0.1, P, P), (1e-3, 1e-3, 20.0, P, P), (1e-2, 1e4, 200.0, C, P),
        (1e-2, 1e4, 500.0, P, C), (1.0, 1.0, 50.0, P, P), (1.0, 1e6, 100.0, P, P),
        (1e-3, 1e-3, 500.0, P, P), (1e-2, 1e4, 1000.0, P, P), (1e-3, 2e-3, 300.0, C, P),
        (1e-2, 1e4, 10.0, P, P),
    ],
)
def test_growth_from_products_matches_label(params, args):
    o, _ = one(*args, params)
    assert o.primary.growth[0] == o.classification.growth
    assert_allclose(o.primary.total_mass, args[0] + args[1], rtol=1e-14)

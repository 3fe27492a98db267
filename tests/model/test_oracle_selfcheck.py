"""Self-checks of the independent scalar oracle (tests/oracle.py).

The expected numbers below are derived in the comments from the paper's
formulas (Güttler et al. 2010, Sects. 3 and 4) and the Table 2 values
(a0 = 7.5e-5 cm, rho0 = 2, E0 = 2.2e-8 erg, F_roll = 1e-4 dyn, eps = 0.05,
G = 6320, T = 1e4, gamma = 8.3e-3, E_t = 3.5e4 erg, E_min = 3.1e-2 erg),
intermediate values rounded to 5-6 digits; hence rel = 1e-4..1e-3.
These tests use only the oracle and dustmap.params, never the vectorized code.
"""

from __future__ import annotations

import math
import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import oracle  # noqa: E402
from oracle import oracle_classify  # noqa: E402

from dustmap.model.params import load_params  # noqa: E402

P = load_params().as_dict()

POR, COM = 0.15, 0.64  # representative porous / compact filling factors (D2)


def labels(outcomes):
    return [lab for lab, _ in outcomes]


def top(m1, m2, v, phi1, phi2, p=P):
    """(type, outcome list) for a collision that must be deterministic."""
    name, out = oracle_classify(m1, m2, v, phi1, phi2, p)
    assert len(out) == 1, out
    return name, out[0][0]


# ---------------------------------------------------------------------------
# Thresholds
# ---------------------------------------------------------------------------
def test_s1_threshold_equal_1e6g():
    # m_mu = 1e-6 * 1e-6 / 2e-6 = 5e-7 g
    # 5 pi a0 F_roll = 5 pi * 7.5e-5 * 1e-4 = 1.178097e-7 erg
    # v_S1 = sqrt(1.178097e-7 / 5e-7) = sqrt(0.2356194) = 0.485406 cm/s
    assert oracle.v_s1(5e-7, P) == pytest.approx(0.485406, rel=1e-5)
    assert top(1e-6, 1e-6, 0.48, POR, POR) == ("pp", "S1")
    assert top(1e-6, 1e-6, 0.49, POR, POR)[1] != "S1"


def test_s2_threshold_pp_1e6g():
    # pp, m1 = m2 = 1e-6 g, phi = 0.15:
    # a = (3e-6 / (4 pi 2 0.15))^(1/3) = (7.95775e-7)^(1/3) = 9.26681e-3 cm
    # a_mu = a / 2 = 4.63340e-3 cm, a_mu^2 = 2.14684e-5; m_mu = 5e-7 g
    # hertz = [(15/32) 5e-7 2.14684e-5 / 6320]^(1/3) = (7.96149e-16)^(1/3) = 9.26826e-6
    # phi^(2/3) = 0.15^(2/3) = 0.282311
    # energy = 2 0.282311 2.2e-8 / (5.625e-9 5e-7 2.5e-3) = 1.24217e-8 / 7.03125e-18 = 1.76664e9
    # energy^(5/6) = exp(5/6 ln 1.76664e9) = exp(5/6 * 21.29237) = 5.08108e7
    # v_S2 = 9.26826e-6 * 5.08108e7 = 470.93 cm/s
    a = oracle.radius(1e-6, POR, P)
    assert a == pytest.approx(9.26681e-3, rel=1e-5)
    assert oracle.v_s2(5e-7, a / 2, POR, P) == pytest.approx(470.93, rel=1e-4)


def test_s2_threshold_pp_1e3g_and_centrifugal():
    # v_S2 for equal bodies scales as (m a^2)^(1/3) m^(-5/6) ~ m^(5/9 - 5/6) = m^(-5/18):
    # m = 1e-3 g: 470.93 * (1e3)^(-5/18) = 470.93 * 0.146780 = 69.123 cm/s
    a = oracle.radius(1e-3, POR, P)
    assert oracle.v_s2(5e-4, a / 2, POR, P) == pytest.approx(69.123, rel=1e-4)
    # Centrifugal check: v_cent / v_S2 = [pi T a_mu a0^2 / (phi^(2/3) E0)]^(5/6)
    # = [pi 1e4 0.0463340 5.625e-9 / (0.282311 2.2e-8)]^(5/6) = (1318.3)^(5/6) = 398.12
    # -> v_cent = 69.123 * 398.12 = 2.7519e4 cm/s (never binds, as the paper says)
    assert oracle.v_centrifugal(5e-4, a / 2, P) == pytest.approx(2.752e4, rel=1e-3)


def test_s3_thresholds():
    # Eq. S3_threshold_compact, phi = 0.64:
    # 4/3 * 8.3e-3 * 2 * 0.64 = 0.0141653 -> v = 1 / 0.0141653 = 70.595 cm/s
    assert oracle.v_s3_compact(0.64, P) == pytest.approx(70.595, rel=1e-4)
    # Eq. S3_threshold_porous_2, m = 1e-2 g, phi_p = 0.15:
    # m E_t^3 = 1e-2 * 4.2875e13 = 4.2875e11; 2 rho0^4 phi^4 = 2 16 5.0625e-4 = 0.0162
    # (4.2875e11 / 0.0162)^(1/6) = (2.64660e13)^(1/6) = 172.63 cm/s
    # sqrt(2 E_min / m) = sqrt(0.062 / 0.01) = 2.490 -> max = 172.63
    assert oracle.v_s3_porous(1e-2, POR, P) == pytest.approx(172.63, rel=1e-4)
    # m = 1e-6 g: (2.64660e9)^(1/6) = 37.19; sqrt(0.062 / 1e-6) = 249.00 -> max = 249.00
    assert oracle.v_s3_porous(1e-6, POR, P) == pytest.approx(249.00, rel=1e-4)


def test_s2_phi_choices():
    # cp: m_p = 1e-3 g at 0.64, m_t = 2e-3 g at 0.15.
    # a_p = (3e-3 / (8 pi 0.64))^(1/3) = (1.86510e-4)^(1/3) = 0.0571348 cm
    # a_t = (6e-3 / (8 pi 0.15))^(1/3) = (1.59155e-3)^(1/3) = 0.116754 cm
    # a_mu = 0.0571348 0.116754 / 0.173889 = 0.0383620; m_mu = 2e-6 / 3e-3 = 6.6667e-4
    # hertz = [(15/32) 6.6667e-4 0.0383620^2 / 6320]^(1/3) = (7.27671e-11)^(1/3) = 4.17490e-4
    # energy(phi = 0.15) = 1.24217e-8 / (5.625e-9 6.6667e-4 2.5e-3) = 1.32498e6
    # energy^(5/6) = 1.26427e5 -> v_S2(min) = 4.17490e-4 * 1.26427e5 = 52.782 cm/s
    # v_S2 ~ phi^(5/9): projectile (0.64): 52.782 (0.64/0.15)^(5/9) = 52.782 * 2.23898 = 118.18
    #                  mean (0.395): 52.782 (0.395/0.15)^(5/9) = 52.782 * 1.71244 = 90.386
    m_mu = oracle.reduced(1e-3, 2e-3)
    a_mu = oracle.reduced(oracle.radius(1e-3, COM, P), oracle.radius(2e-3, POR, P))
    assert a_mu == pytest.approx(0.0383620, rel=1e-5)
    expect = {"min": 52.782, "target": 52.782, "projectile": 118.18, "mean": 90.386}
    for choice, v in expect.items():
        p = dict(P, s2_phi=choice)
        phi = oracle.s2_phi_value(COM, POR, p)
        assert oracle.v_s2(m_mu, a_mu, phi, p) == pytest.approx(v, rel=1e-4), choice
    # and it changes the classification: cp at 80 cm/s
    assert top(1e-3, 2e-3, 80.0, COM, POR, dict(P, s2_phi="min")) == ("cp", "B1")
    assert top(1e-3, 2e-3, 80.0, COM, POR, dict(P, s2_phi="projectile")) == ("cp", "S2")
    assert top(1e-3, 2e-3, 80.0, COM, POR, dict(P, s2_phi="mean")) == ("cp", "S2")
    assert top(1e-3, 2e-3, 80.0, COM, POR, dict(P, s2_phi="target")) == ("cp", "B1")


def test_pP_p_stick():
    # P_stick = -1/3 log10(m_p / 0.1 g): 1e-2 g -> -1/3 * (-1) = 1/3
    assert oracle.p_stick_pP(1e-2) == pytest.approx(1.0 / 3.0, rel=1e-12)
    assert oracle.p_stick_pP(1e-4) == 1.0  # -1/3 * (-3)
    assert oracle.p_stick_pP(0.1) == 0.0
    assert oracle.p_stick_pP(1e-3) == pytest.approx(2.0 / 3.0, rel=1e-12)
    assert oracle.p_stick_pP(1.0) == 0.0  # clipped (D9)
    assert oracle.p_stick_pP(1e-6) == 1.0  # clipped (D9)


# ---------------------------------------------------------------------------
# Collision types
# ---------------------------------------------------------------------------
def test_types_and_projectile_choice():
    # r_m = 10: m_t <= 10 m_p is similar-sized
    assert oracle_classify(1.0, 10.0, 0.0, POR, POR, P)[0] == "pp"
    assert oracle_classify(1.0, 10.0000001, 0.0, POR, POR, P)[0] == "pP"
    assert oracle_classify(1.0, 100.0, 0.0, POR, COM, P)[0] == "pC"
    assert oracle_classify(100.0, 1.0, 0.0, COM, POR, P)[0] == "pC"  # argument order
    assert oracle_classify(100.0, 1.0, 0.0, POR, COM, P)[0] == "cP"
    assert oracle_classify(1.0, 2.0, 0.0, COM, COM, P)[0] == "cc"
    assert oracle_classify(1.0, 1e3, 0.0, COM, COM, P)[0] == "cC"
    # phi_c = 0.4: 0.4 is compact, 0.3999 porous
    assert oracle_classify(1.0, 2.0, 0.0, 0.4, 0.3999, P)[0] == "cp"
    assert oracle_classify(1.0, 2.0, 0.0, 0.3999, 0.4, P)[0] == "pc"
    # equal masses: the lower-phi body is the projectile (D16), in either order
    assert oracle_classify(1.0, 1.0, 0.0, COM, POR, P)[0] == "pc"
    assert oracle_classify(1.0, 1.0, 0.0, POR, COM, P)[0] == "pc"
    assert oracle.collision_type(1.0, 1.0, COM, POR, P)[1:] == (1.0, POR, 1.0, COM)


def test_symmetric_in_argument_order():
    for m1, m2, phi1, phi2 in [(1e-3, 2e-3, COM, POR), (1e-5, 1e3, POR, COM),
                               (1e-2, 1e4, POR, POR), (1.0, 1.0, COM, POR)]:
        for v in (0.001, 1.0, 30.0, 70.0, 150.0, 500.0, 3000.0):
            assert oracle_classify(m1, m2, v, phi1, phi2, P) == \
                oracle_classify(m2, m1, v, phi2, phi1, P)


# ---------------------------------------------------------------------------
# One point in each region of each panel
# ---------------------------------------------------------------------------
def test_panel_pp():
    # m = 1e-3 g each at 0.15: v_S1 = sqrt(1.178097e-7 / 5e-4) = 0.01535, v_S2 = 69.12
    assert top(1e-3, 1e-3, 0.01, POR, POR) == ("pp", "S1")
    assert top(1e-3, 1e-3, 60.0, POR, POR) == ("pp", "S2")
    assert top(1e-3, 1e-3, 80.0, POR, POR) == ("pp", "B1")
    assert top(1e-3, 1e-3, 100.0, POR, POR) == ("pp", "B1")  # v > v_frag is strict
    assert top(1e-3, 1e-3, 100.001, POR, POR) == ("pp", "F1")
    # 1e-6 g: v_S2 = 470.9 > 100, so S2 up to 100 and F1 above (F1 first)
    assert top(1e-6, 1e-6, 99.0, POR, POR) == ("pp", "S2")
    assert top(1e-6, 1e-6, 150.0, POR, POR) == ("pp", "F1")


def test_centrifugal_check_applies():
    # With T lowered by 1e6, v_cent falls by (1e6)^(5/6) = 1e5: 2.752e4 -> 0.2752 cm/s,
    # so the 60 cm/s S2 point of pp (1e-3 g) becomes B1.
    p = dict(P, T=1e-2)
    assert top(1e-3, 1e-3, 60.0, POR, POR, p) == ("pp", "B1")
    assert top(1e-3, 1e-3, 0.2, POR, POR, p) == ("pp", "S2")


def test_panel_pP_small_projectile():
    # m_p = 1e-6 g at 0.15 into 1 g at 0.15: v_S2 = 525.1 (> 350), v_S3 = 249.0
    assert top(1e-6, 1.0, 0.1, POR, POR) == ("pP", "S1")  # v_S1 ~ 0.343
    assert top(1e-6, 1.0, 100.0, POR, POR) == ("pP", "S2")  # m_p < 1e-4 g
    assert top(1e-6, 1.0, 248.0, POR, POR) == ("pP", "S2")
    assert top(1e-6, 1.0, 249.0, POR, POR) == ("pP", "S3")  # v >= v_S3 = 248.998
    assert top(1e-6, 1.0, 349.9, POR, POR) == ("pP", "S3")
    assert top(1e-6, 1.0, 350.0, POR, POR) == ("pP", "F2")  # v >= 350 inclusive


def test_panel_pP_striped_and_large():
    # m_p = 1e-2 g into 1e4 g, both 0.15:
    # a_p = (3e-2 / (8 pi 0.15))^(1/3) = 0.199647, a_t = 100 a_p, a_mu = a_p 100/101 = 0.197671
    # m_mu = 9.99999e-3; hertz = [(15/32) 1e-2 0.0390737 / 6320]^(1/3) = (2.89806e-8)^(1/3) = 3.07163e-3
    # energy = 1.24217e-8 / (5.625e-9 1e-2 2.5e-3) = 8.83320e4 -> ^(5/6) = 1.32363e4
    # v_S2 = 3.07163e-3 * 1.32363e4 = 40.657 cm/s; v_S3 = 172.63 (above)
    a_mu = oracle.reduced(oracle.radius(1e-2, POR, P), oracle.radius(1e4, POR, P))
    assert oracle.v_s2(oracle.reduced(1e-2, 1e4), a_mu, POR, P) == pytest.approx(40.657, rel=1e-4)
    name, out = oracle_classify(1e-2, 1e4, 20.0, POR, POR, P)
    assert name == "pP"
    assert labels(out) == ["B2", "S2"]
    assert dict(out)["S2"] == pytest.approx(1.0 / 3.0)
    assert dict(out)["B2"] == pytest.approx(2.0 / 3.0)
    assert top(1e-2, 1e4, 50.0, POR, POR) == ("pP", "B2")  # above v_S2
    assert top(1e-2, 1e4, 172.0, POR, POR) == ("pP", "B2")
    assert top(1e-2, 1e4, 173.0, POR, POR) == ("pP", "S3")
    assert top(1e-2, 1e4, 400.0, POR, POR) == ("pP", "F2")
    # P_stick = 1 at the lower end 1e-4 g (in the S2 zone): pure S2
    assert top(1e-4, 1e4, 10.0, POR, POR) == ("pP", "S2")
    # m_p = 1e-3 g: P_stick = 2/3, S2 listed first
    name, out = oracle_classify(1e-3, 1e4, 20.0, POR, POR, P)
    assert labels(out) == ["S2", "B2"] and out[0][1] == pytest.approx(2.0 / 3.0)
    # m_p = 0.1 g: P_stick = 0 -> B2 only; m_p = 1 g (> 0.1 g) -> B2
    assert top(0.1, 1e5, 5.0, POR, POR) == ("pP", "B2")
    assert top(1.0, 1e6, 5.0, POR, POR) == ("pP", "B2")


def test_panel_cc():
    assert top(1e-3, 2e-3, 0.01, COM, COM) == ("cc", "S1")
    assert top(1e-3, 2e-3, 50.0, COM, COM) == ("cc", "B1")  # no S2 in cc
    assert top(1e-3, 2e-3, 150.0, COM, COM) == ("cc", "F1")


def test_panel_cC():
    assert top(1e-3, 1e3, 0.01, COM, COM) == ("cC", "S1")
    assert top(1e-3, 1e3, 50.0, COM, COM) == ("cC", "B1")
    assert top(1e-3, 1e3, 150.0, COM, COM) == ("cC", "S4")
    assert top(1e-3, 1e3, 2499.0, COM, COM) == ("cC", "S4")
    assert top(1e-3, 1e3, 2500.0, COM, COM) == ("cC", "F2")  # v >= 2500 inclusive


def test_panel_cp():
    # v_S2 = 52.78 (test_s2_phi_choices)
    assert top(1e-3, 2e-3, 0.01, COM, POR) == ("cp", "S1")
    assert top(1e-3, 2e-3, 30.0, COM, POR) == ("cp", "S2")
    assert top(1e-3, 2e-3, 80.0, COM, POR) == ("cp", "B1")
    assert top(1e-3, 2e-3, 150.0, COM, POR) == ("cp", "F3")


def test_panel_pc():
    # pc: m_p = 1e-3 g at 0.15, m_t = 2e-3 g at 0.64.
    # a_p = 0.0926681, a_t = (6e-3 / (8 pi 0.64))^(1/3) = 0.0719853, a_mu = 0.0405138
    # hertz = [(15/32) 6.6667e-4 0.0405138^2 / 6320]^(1/3) = (8.11595e-11)^(1/3) = 4.32959e-4
    # v_S2 = 4.32959e-4 * 1.26427e5 = 54.738 cm/s
    a_mu = oracle.reduced(oracle.radius(1e-3, POR, P), oracle.radius(2e-3, COM, P))
    assert oracle.v_s2(oracle.reduced(1e-3, 2e-3), a_mu, POR, P) == pytest.approx(54.738, rel=1e-4)
    assert top(1e-3, 2e-3, 0.01, POR, COM) == ("pc", "S1")
    assert top(1e-3, 2e-3, 30.0, POR, COM) == ("pc", "S2")
    assert top(1e-3, 2e-3, 54.7, POR, COM) == ("pc", "S2")
    assert top(1e-3, 2e-3, 54.8, POR, COM) == ("pc", "B1")
    assert top(1e-3, 2e-3, 150.0, POR, COM) == ("pc", "S4")
    assert top(1e-3, 2e-3, 1200.0, POR, COM) == ("pc", "S4")  # neutral, still S4 (D17)


def test_panel_cP():
    # v_S3 (compact, 0.64) = 70.595
    assert top(1e-3, 1e3, 0.01, COM, POR) == ("cP", "S1")
    assert top(1e-3, 1e3, 50.0, COM, POR) == ("cP", "B2")
    assert top(1e-3, 1e3, 70.59, COM, POR) == ("cP", "B2")
    assert top(1e-3, 1e3, 70.60, COM, POR) == ("cP", "S3")
    assert top(1e-3, 1e3, 349.0, COM, POR) == ("cP", "S3")
    assert top(1e-3, 1e3, 350.0, COM, POR) == ("cP", "F2")


def test_panel_pC_large_projectile():
    # m_p = 1e-3 g at 0.15 onto 1e3 g at 0.64 (m_p >= 1.6e-4 g):
    # a_p = 0.0926681, a_t = (3e3 / (8 pi 0.64))^(1/3) = 5.71348, a_mu = 0.0911890
    # m_mu = 9.99999e-4; hertz = [(15/32) 1e-3 0.00831544 / 6320]^(1/3) = (6.16750e-10)^(1/3) = 8.51209e-4
    # energy = 1.24217e-8 / (5.625e-9 1e-3 2.5e-3) = 8.83320e5 -> ^(5/6) = 9.01775e4
    # v_S2 = 8.51209e-4 * 9.01775e4 = 76.760 cm/s
    a_mu = oracle.reduced(oracle.radius(1e-3, POR, P), oracle.radius(1e3, COM, P))
    assert a_mu == pytest.approx(0.0911890, rel=1e-5)
    assert oracle.v_s2(oracle.reduced(1e-3, 1e3), a_mu, POR, P) == pytest.approx(76.760, rel=1e-4)
    assert top(1e-3, 1e3, 0.01, POR, COM) == ("pC", "S1")
    assert top(1e-3, 1e3, 50.0, POR, COM) == ("pC", "S2")
    assert top(1e-3, 1e3, 90.0, POR, COM) == ("pC", "B1")
    assert top(1e-3, 1e3, 150.0, POR, COM) == ("pC", "S4")
    # exactly 1.6e-4 g belongs to this branch (m_p >= 1.6e-4)
    assert top(1.6e-4, 1e3, 150.0, POR, COM) == ("pC", "S4")


def test_exp18_polygon_geometry():
    # log10 vertices: (2, -3.79588) (1.84510, -6.30103) (2.90309, -7) (2.30103, -9.09691)
    #                 (2.30103, -8) (1.23045, -8)
    # At m = 1e-5 g (y = -5), the edges crossed by the horizontal line are
    #   V5-V0: x = 1.23045 + (3 / 4.20412) 0.76955 = 1.77959 -> v = 60.20 cm/s
    #   V0-V1: x = 2 + (1.20412 / 2.50515)(-0.15490) = 1.92555 -> v = 84.25 cm/s
    # so the polygon spans 60.2 < v < 84.25 cm/s there.
    assert oracle.exp18_side(1e-5, 55.0, P) == "below"
    assert oracle.exp18_side(1e-5, 65.0, P) == "inside"
    assert oracle.exp18_side(1e-5, 80.0, P) == "inside"
    assert oracle.exp18_side(1e-5, 90.0, P) == "above"
    # At m = 1e-9 g (y = -9): V2-V3: x = 2.90309 - (2 / 2.09691) 0.60206 = 2.32885 -> 213.2 cm/s
    #                         V3-V4: x = 2.30103 -> 200 cm/s: island 200 < v < 213.2
    assert oracle.exp18_side(1e-9, 150.0, P) == "below"
    assert oracle.exp18_side(1e-9, 205.0, P) == "inside"
    assert oracle.exp18_side(1e-9, 220.0, P) == "above"
    # At m = 3.16e-8 g (y = -7.5): V5-V0: x = 1.23045 + (0.5/4.20412) 0.76955 = 1.32197 -> 20.99
    #                              V2-V3: x = 2.90309 - (0.5/2.09691) 0.60206 = 2.75953 -> 574.8
    m = 10 ** -7.5
    assert oracle.exp18_side(m, 20.0, P) == "below"
    assert oracle.exp18_side(m, 22.0, P) == "inside"
    assert oracle.exp18_side(m, 570.0, P) == "inside"
    assert oracle.exp18_side(m, 580.0, P) == "above"
    # below the lowest vertex (8e-10 g) and above the top one (1.6e-4 g): no edges -> "above"
    assert oracle.exp18_side(1e-10, 1.0, P) == "above"
    assert oracle.exp18_side(1e-3, 1.0, P) == "above"


def test_panel_pC_small_projectile():
    # v_S1 for m_p = 1e-5 g: sqrt(1.178097e-7 / 1e-5) = 0.1085 cm/s
    assert top(1e-5, 1e3, 0.1, POR, COM) == ("pC", "S1")
    assert top(1e-5, 1e3, 50.0, POR, COM) == ("pC", "B1")  # below the polygon
    name, out = oracle_classify(1e-5, 1e3, 70.0, POR, COM, P)  # inside
    assert name == "pC" and out == [("S2", 0.5), ("B1", 0.5)]
    assert top(1e-5, 1e3, 90.0, POR, COM) == ("pC", "S4")  # above the polygon
    # the S2 threshold (Eq. S2_threshold) does not apply here: v_S2 at 1e-5 g is
    # ~ 76.76 (1e2)^(5/18) = 276 cm/s, far above the polygon, yet 50 cm/s is B1.
    # m_p = 1e-9 g: v_S1 = sqrt(1.178097e-7 / 1e-9) = 10.854
    assert top(1e-9, 1e3, 10.0, POR, COM) == ("pC", "S1")
    assert top(1e-9, 1e3, 100.0, POR, COM) == ("pC", "B1")
    assert oracle_classify(1e-9, 1e3, 205.0, POR, COM, P)[1] == [("S2", 0.5), ("B1", 0.5)]
    assert top(1e-9, 1e3, 300.0, POR, COM) == ("pC", "S4")
    # Exp 4: m_p <= 8e-10 g and v <= 200 -> S2; m_p < 8e-10 and v > 200 -> S4
    # v_S1 at 1e-10 g: sqrt(1.178097e-7 / 1e-10) = 34.32
    assert top(1e-10, 1e3, 30.0, POR, COM) == ("pC", "S1")
    assert top(1e-10, 1e3, 100.0, POR, COM) == ("pC", "S2")
    assert top(1e-10, 1e3, 200.0, POR, COM) == ("pC", "S2")
    assert top(1e-10, 1e3, 200.1, POR, COM) == ("pC", "S4")
    assert top(8e-10, 1e3, 150.0, POR, COM) == ("pC", "S2")
    assert top(8e-10, 1e3, 250.0, POR, COM) == ("pC", "S4")  # polygon test: "above"
    # m = 3.16e-8 g: island 21.0 < v < 574.8 (see the geometry test)
    assert oracle_classify(10 ** -7.5, 1e3, 400.0, POR, COM, P)[1] == [("S2", 0.5), ("B1", 0.5)]
    assert top(10 ** -7.5, 1e3, 600.0, POR, COM) == ("pC", "S4")


# ---------------------------------------------------------------------------
# Output format over a small grid
# ---------------------------------------------------------------------------
def test_output_format_grid():
    masses = [10.0 ** k for k in range(-11, 3)]
    vels = [10.0 ** (k / 2) for k in range(-4, 9)]
    pairs = [(POR, POR), (POR, COM), (COM, POR), (COM, COM)]
    seen = set()
    for mp in masses:
        for ratio in (1.0, 3.0, 1e6):
            for phip, phit in pairs:
                for v in vels:
                    name, out = oracle_classify(mp, mp * ratio, v, phip, phit, P)
                    seen.add(name)
                    assert name in oracle.TYPE_NAMES
                    assert out and all(lab in oracle.LABELS and 0 < pr <= 1 for lab, pr in out)
                    assert math.isclose(sum(pr for _, pr in out), 1.0, rel_tol=0, abs_tol=1e-12)
                    probs = [pr for _, pr in out]
                    assert probs == sorted(probs, reverse=True)
                    assert len({lab for lab, _ in out}) == len(out)
    assert seen == set(oracle.TYPE_NAMES)


def test_rejects_bad_input():
    with pytest.raises(ValueError):
        oracle_classify(0.0, 1.0, 1.0, POR, POR, P)
    with pytest.raises(ValueError):
        oracle_classify(1.0, 1.0, -1.0, POR, POR, P)
    with pytest.raises(ValueError):
        oracle_classify(1.0, 1.0, 1.0, 0.0, POR, P)

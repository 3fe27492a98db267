"""Golden numbers for every equation, each derived by hand from the paper's formula.

Table 2 values: a0 = 7.5e-5 cm, rho0 = 2 g/cm^3, E0 = 2.2e-8 erg, F_roll = 1e-4 dyn,
eps = 0.05, G = 6320, T = 1e4 dyn/cm^2, gamma = 8.3e-3, E_t = 3.5e4 erg,
E_min = 3.1e-2 erg, phi1 = 0.12, phi2 = 0.58, Delta = 0.58, p_m = 1.3e4, f_c = 0.79,
nu0 = 850.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from dustmap.model import physics as ph


def test_radius_and_reduced_quantities(params):
    # a = (3 m / (4 pi rho0 phi))^(1/3): 1e-4 g at phi 0.15 -> (3e-4 / 3.7699)^(1/3) = 0.043013 cm
    assert_allclose(ph.radius(1e-4, 0.15, params), 0.0430127, rtol=1e-5)
    assert_allclose(ph.reduced_mass(2.0, 2.0), 1.0)
    assert_allclose(ph.reduced_radius(3.0, 6.0), 2.0)
    # overflow-safe at extreme ratios: m_mu -> m_p
    assert_allclose(ph.reduced_mass(1e-15, 1e20), 1e-15, rtol=1e-15)


def test_v_s1(params):
    # Eq. S1_threshold, two 1e-6 g bodies: m_mu = 5e-7 g,
    # v = sqrt(5 pi 7.5e-5 1e-4 / 5e-7) = sqrt(1.1781e-7 / 5e-7) = sqrt(0.23562) = 0.48541 cm/s
    assert_allclose(ph.v_s1(5e-7, params), 0.485406, rtol=1e-5)
    # v_S1 ~ m_mu^-1/2
    assert_allclose(ph.v_s1(5e-5, params) / ph.v_s1(5e-7, params), 0.1, rtol=1e-12)


def test_v_s2_pp_1e_4g(params):
    # Eq. S2_threshold for two 1e-4 g bodies at phi 0.15:
    # m_mu = 5e-5 g, a_mu = 0.043013 / 2 = 0.021506 cm;
    # [(15/32) m_mu a_mu^2 / G]^(1/3) = (0.46875 * 5e-5 * 4.6251e-4 / 6320)^(1/3) = 1.1970e-4;
    # [2 phi^(2/3) E0 / (a0^2 m_mu eps^2)]^(5/6) = (1.24216e-8 / 7.03125e-16)^(5/6) = 1.0944e6;
    # v_S2 = 131.0 cm/s
    a = ph.radius(1e-4, 0.15, params)
    assert_allclose(ph.v_s2(5e-5, a / 2, 0.15, params), 131.04, rtol=1e-4)
    # Eq. centrifugal, same bodies: mass-independent, 2.75e4 cm/s >> v_S2 (as Sect. 3 says)
    assert_allclose(ph.v_centrifugal(5e-5, a / 2, params), 27519.4, rtol=1e-4)
    # v_S2 ~ eps^(-5/3): eps = 0.2 lowers it by 4^(5/3) = 10.08 (docs/model.md D5)
    p2 = params.replace(epsilon=0.2)
    assert_allclose(ph.v_s2(5e-5, a / 2, 0.15, params) / ph.v_s2(5e-5, a / 2, 0.15, p2), 4 ** (5 / 3), rtol=1e-12)


def test_s2_phi_rule(params):
    assert ph.s2_phi(0.15, 0.64, params) == 0.15
    assert ph.s2_phi(0.15, 0.64, params.replace(s2_phi="target")) == 0.64
    assert ph.s2_phi(0.15, 0.64, params.replace(s2_phi="projectile")) == 0.15
    assert_allclose(ph.s2_phi(0.15, 0.65, params.replace(s2_phi="mean")), 0.4)


def test_v_s3(params):
    # Eq. S3_threshold_compact: 1 / (4/3 * 8.3e-3 * 2 * 0.64) = 1 / 0.0141653 = 70.595 cm/s
    assert_allclose(ph.v_s3_compact(0.64, params), 70.5949, rtol=1e-5)
    # glass bead (phi = 1): 45.18 cm/s
    assert_allclose(ph.v_s3_compact(1.0, params), 45.1807, rtol=1e-5)
    # Eq. S3_threshold_porous_2, m_p = 1e-2 g, phi 0.15:
    # (1e-2 * (3.5e4)^3 / (2 * 2^4 * 0.15^4))^(1/6) = (4.2875e11 / 0.0162)^(1/6) = 172.63 cm/s
    # beats sqrt(2 E_min / m) = sqrt(6.2) = 2.49 cm/s
    assert_allclose(ph.v_s3_porous(1e-2, 0.15, params), 172.629, rtol=1e-5)
    # m_p = 1e-6 g: the E_min branch wins: sqrt(0.062 / 1e-6) = 248.998 cm/s
    assert_allclose(ph.v_s3_porous(1e-6, 0.15, params), 248.998, rtol=1e-5)


def test_p_stick_pP(params):
    # Sect. 4 pP: P = -1/3 log10(m_p / 0.1 g)
    assert_allclose(ph.p_stick_pP([1e-4, 1e-3, 1e-2, 0.1], params), [1.0, 2 / 3, 1 / 3, 0.0], atol=1e-15)
    # clipped outside the striped mass range (D9)
    assert_allclose(ph.p_stick_pP([1e-8, 10.0], params), [1.0, 0.0])


def test_mu_laws(params):
    # Eq. mu_v_exp: (200/100)^-1.1 = 0.46652; Eq. mu_v_ag-ag: 10^-0.31 = 0.48978
    assert_allclose(ph.mu_exp(200.0, params), 2 ** -1.1, rtol=1e-14)
    assert_allclose(ph.mu_agag(1000.0, params), 10 ** -0.31, rtol=1e-14)
    # both pass through 1 at 100 cm/s and are clipped to 1 below (D9)
    assert_allclose(ph.mu_exp([50.0, 100.0], params), [1.0, 1.0])
    assert_allclose(ph.mu_agag([1.0, 100.0], params), [1.0, 1.0])


def test_erosion(params):
    # Eq. mass_loss_erosion_porous at m_p = m0 reduces to 6/80 (v / 100): 0.75 at 1000 cm/s
    assert_allclose(ph.erosion_mass_porous(params.m0, 1000.0, params) / params.m0, 0.75, rtol=1e-14)
    # m_p = 1 g, v = 500: 0.075 * 5 * (1 / 3.18e-12)^0.092 = 0.375 * 11.423 = 4.2836 g
    assert_allclose(ph.erosion_mass_porous(1.0, 500.0, params), 4.28359, rtol=1e-5)
    # Eq. mass_loss_erosion_compact: 8/550 * 50 * 11.423 = 8.3076 g at 5000 cm/s
    assert_allclose(ph.erosion_mass_compact(1.0, 5000.0, params), 8.30757, rtol=1e-5)


def test_f3_transfer(params):
    # Eq. F3_mass_trans is zero at 0.59 / 6.3e-4 = 936.51 cm/s
    assert_allclose(ph.f3_cutoff_velocity(params), 936.5079, rtol=1e-6)
    # D7 default, the printed form: m_porous 1.5 phi_porous (0.59 - 6.3e-4 v)
    # = 2e-3 * 0.225 * 0.401 = 1.8045e-4 g at 300 cm/s
    assert params.f3_transfer_basis == "porous_mass"
    assert_allclose(ph.f3_transfer_mass(2e-3, 0.15, 1.0, 0.64, 300.0, params), 2e-3 * 0.225 * 0.401, rtol=1e-12)
    # compact_volume: 1e-3 g compact body at phi 0.64, porous partner at 0.15, v = 300:
    # (0.59 - 0.189) * V_c rho0 phi' = 0.401 * (1e-3 / 1.28) * 2 * 0.225 = 1.40977e-4 g
    cv = params.replace(f3_transfer_basis="compact_volume")
    assert_allclose(ph.f3_transfer_mass(1.0, 0.15, 1e-3, 0.64, 300.0, cv), 1.409766e-4, rtol=1e-6)
    # capped at the porous mass, zero above the cut-off (D9)
    assert ph.f3_transfer_mass(1e-6, 0.15, 1.0, 0.64, 10.0, cv) == 1e-6
    assert ph.f3_transfer_mass(1.0, 0.15, 1.0, 0.64, 1000.0, params) == 0.0
    assert ph.f3_transfer_mass(1.0, 0.15, 1.0, 0.64, 1000.0, cv) == 0.0


def test_compacted_phi(params):
    # D11: 1.5 phi, capped at phi_c, never decompacting
    assert_allclose(ph.compacted_phi([0.1, 0.3, 0.64], params), [0.15, 0.4, 0.64])


def test_b1_compression_curve(params):
    # Eq. guettler_compr_curve at p = p_m: (phi1 + phi2) / 2 = 0.35; and continuous there
    assert_allclose(ph.phi_comp(1.3e4, params), 0.35, rtol=1e-14)
    assert_allclose(ph.phi_comp(1.3e4 * (1 + 1e-12), params), 0.35, rtol=1e-10)
    assert_allclose(ph.phi_comp(1.3e4 * (1 - 1e-12), params), 0.35, rtol=1e-10)
    # Eq. compr_curve_power_law at p_m / 100: slope = (0.46 / 0.70) / (2 * 0.58 * ln 10) = 0.24603,
    # 0.35 * 0.01^0.24603 = 0.11272
    assert_allclose(ph.phi_comp(130.0, params), 0.112722, rtol=1e-5)
    # saturates at phi2 without overflow in exp (filterwarnings = error)
    assert ph.phi_comp(1e300, params) == pytest.approx(0.58)


def test_b1_phi_max_reproduces_weidling(params):
    # Eq. B1_phi_max_scale at 20 cm/s for phi = 0.15: nu = 850,
    # p_dyn = 850 * 0.5 * (2 * 0.15) * 20^2 = 5.1e4 dyn/cm^2 (Eq. enh_dyn_pressure),
    # x = log10(5.1e4 / 1.3e4) / 0.58 = 1.02345, phi_comp = 0.58 - 0.46 / (e^x + 1) = 0.45840,
    # phi_max = 0.79 * 0.45840 = 0.36214; the paper quotes 0.365 (f_c was fitted to it)
    assert_allclose(ph.phi_max_b1(20.0, 0.15, params), 0.362136, rtol=1e-5)
    assert abs(ph.phi_max_b1(20.0, 0.15, params) - 0.365) < 0.005
    # nu(20 cm/s) = 850; nu(40) = 850 * 2^-0.8 = 488.20
    assert_allclose(ph.nu_weidling([20.0, 40.0], params), [850.0, 488.1968], rtol=1e-6)
    # one collision: phi + (0.36214 - 0.15) / 850 = 0.150250
    assert_allclose(ph.b1_compaction(20.0, 0.15, params), 0.15 + (0.362136 - 0.15) / 850, rtol=1e-6)
    # no decompaction above phi_max
    assert ph.b1_compaction(1.0, 0.5, params) == 0.5


def test_cm_velocities():
    # Eqs. red_mass_1/2: equal masses share v; m_p << m_t: the projectile takes all of it
    assert_allclose(ph.cm_velocities(10.0, 1.0, 1.0), (5.0, 5.0))
    vp, vt = ph.cm_velocities(10.0, 1.0, 1e12)
    assert_allclose((vp, vt), (10.0, 1e-11), rtol=1e-10)


def test_porosity_s1(params):
    # Eq. porosity_S1 (D12): two monomers (Psi = 1): Psi_new = 1 * 2^0.425 -> phi = 0.74484
    assert_allclose(ph.porosity_s1(1.0, 1.0, 1.0, 1.0, params), 2 ** -0.425, rtol=1e-14)
    # a monomer on a large aggregate leaves it as it is (Ormel's orientation)
    assert_allclose(ph.porosity_s1(3e-12, 1.0, 1.0, 0.1, params), 0.1, rtol=1e-9)
    # always fluffier than the mean (Table 3: "fluffier")
    assert ph.porosity_s1(1.0, 0.3, 2.0, 0.2, params) < 1 / ((1 / 0.3 + 2 / 0.2) / 3)


def test_porosity_s2(params):
    # Eq. porosity_S2a: V-weighted: (1 * 0.2 + 3 * 0.4) / 4 = 0.35
    assert_allclose(ph.porosity_s2a(1.0, 0.2, 3.0, 0.4), 0.35)
    # Eq. porosity_S2b (D6): projectile (V = 1, phi = 0.2) compacted to 0.3 occupies 2/3:
    # (3 * 0.4 + 0.2) / (3 + 2/3) = 1.4 / 3.6667 = 0.381818
    assert_allclose(ph.porosity_s2b(3.0, 0.4, 1.0, 0.2, params), 1.4 / (3 + 2 / 3), rtol=1e-14)


def test_s3_volumes(params):
    # Eq. S3_new_vol_porous: V_t + 5/4 V_p - gamma m_p v = 10 + 1.25 - 8.3e-3 * 1 * 100 = 10.42
    assert_allclose(ph.s3_new_volume_compact(10.0, 1.0, 1.0, 100.0, params), 10.42)
    # D13: V_t + V_p - (E / E_t)^(3/4); E = 0.5 * 1 * 100^2 = 5000 erg -> V_cr = (1/7)^0.75 = 0.23233
    assert_allclose(ph.s3_new_volume_porous(10.0, 1.0, 1.0, 100.0, params), 11.0 - (1 / 7) ** 0.75, rtol=1e-14)


@pytest.mark.parametrize(
    "m, v, crossings",
    [
        (1e-7, 100.0, 1),  # inside (between the F-A edge at ~26 cm/s and the B-C edge)
        (1e-7, 10.0, 2),  # below: the polygon lies at higher velocity
        (1e-7, 1000.0, 0),  # above
        (5e-9, 250.0, 1),  # inside the 200 cm/s - C-D sliver
        (5e-9, 150.0, 2),  # below it
        (1e-3, 100.0, 0),  # beside it (mass above the polygon)
        (1e-11, 100.0, 0),  # below the lowest vertex
    ],
)
def test_exp18_polygon(params, m, v, crossings):
    assert ph.exp18_polygon_crossings(math.log10(m), math.log10(v), params) == crossings


def test_exp18_polygon_broadcasts(params):
    lm = np.log10(np.array([1e-7, 5e-9]))[:, None]
    lv = np.log10(np.array([10.0, 100.0, 250.0, 1000.0]))[None, :]
    assert ph.exp18_polygon_crossings(lm, lv, params).tolist() == [[2, 1, 1, 0], [2, 2, 1, 0]]

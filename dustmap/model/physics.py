"""The equations of Güttler et al. (2010), one small pure function each.

Every function takes numpy arrays (or scalars) that broadcast together and a
:class:`~dustmap.params.Params`, and returns arrays.  CGS units throughout:
masses in g, radii in cm, velocities in cm s^-1, energies in erg, pressures
in dyn cm^-2.  Equation names are the paper's LaTeX labels; interpretations
are numbered D1... in ``docs/model.md``.
"""

from __future__ import annotations

import math

import numpy as np

from . import xmath as xm
from .params import Params
from .polygon import exp18_count, exp18_edge_crossings, exp18_polygon_crossings, exp18_vertices

__all__ = [
    "radius",
    "volume",
    "reduced_mass",
    "reduced_radius",
    "v_s1",
    "hertz_factor",
    "v_s2",
    "v_centrifugal",
    "s2_phi",
    "v_s3_compact",
    "v_s3_porous",
    "p_stick_pP",
    "f3_cutoff_velocity",
    "mu_exp",
    "mu_agag",
    "erosion_mass_porous",
    "erosion_mass_compact",
    "f3_transfer_mass",
    "compacted_phi",
    "nu_weidling",
    "dynamic_pressure",
    "phi_comp",
    "phi_max_b1",
    "b1_compaction",
    "cm_velocities",
    "porosity_s1",
    "porosity_s2a",
    "porosity_s2b",
    "s3_new_volume_compact",
    "s3_new_volume_porous",
    "exp18_polygon_crossings",
    "exp18_vertices",
    "exp18_edge_crossings",
    "exp18_count",
]

_FOUR_THIRDS_PI = 4.0 / 3.0 * math.pi
_TINY = float(np.finfo(float).tiny)
_LN10 = float(np.log(10.0))  # numpy's value, as before (the constant of Eq. compr_curve_power_law)


# --------------------------------------------------------------------------
# geometry (Reading guide "Inputs and derived quantities"; Sect. 3 S2)
# --------------------------------------------------------------------------
def radius(m, phi, p: Params):
    """Aggregate radius a = (3 m / (4 pi rho0 phi))^(1/3) [cm]."""
    return xm.cbrt(xm.asarray(m) / (_FOUR_THIRDS_PI * p.rho0 * xm.asarray(phi)))


def volume(m, phi, p: Params):
    """Aggregate volume V = m / (rho0 phi) [cm^3]."""
    return xm.asarray(m) / (p.rho0 * xm.asarray(phi))


def reduced_mass(mp, mt):
    """Reduced mass m_mu = m_p m_t / (m_p + m_t) [g] (Eq. S1_threshold), overflow-safe."""
    mp = xm.asarray(mp)
    mt = xm.asarray(mt)
    return mp / (1.0 + mp / mt)


def reduced_radius(ap, at):
    """Reduced radius a_mu = a_p a_t / (a_p + a_t) [cm] (Eq. S2_threshold)."""
    ap = xm.asarray(ap)
    at = xm.asarray(at)
    return ap / (1.0 + ap / at)


# --------------------------------------------------------------------------
# sticking thresholds (Sect. 3)
# --------------------------------------------------------------------------
def v_s1(m_mu, p: Params):
    """Hit-and-stick threshold, Eq. S1_threshold [cm s^-1].

    v_S1 = sqrt(5 pi a0 F_roll / m_mu): 1/2 m_mu v^2 <= 5 E_roll with
    E_roll = pi/2 a0 F_roll.  S1 holds for v <= v_S1.
    """
    return xm.sqrt(p.s1_energy_factor * np.pi * p.a0 * p.F_roll / xm.asarray(m_mu))


def s2_phi(phi_p, phi_t, p: Params):
    """The filling factor entering E_cont of Eq. S2_threshold (decision D3)."""
    rule = p.s2_phi
    if rule == "min":
        return xm.minimum(phi_p, phi_t)
    if rule == "projectile":
        return xm.asarray(phi_p)
    if rule == "target":
        return xm.asarray(phi_t)
    return 0.5 * (xm.asarray(phi_p) + xm.asarray(phi_t))


def hertz_factor(m_mu, a_mu, p: Params):
    """[(15/32) m_mu a_mu^2 / G]^(1/3) (cm s^(2/3)), common to Eqs. S2_threshold and centrifugal.

    s0 = [(15/32) m_mu a_mu^2 v^2 / G]^(1/5) is the Hertzian contact radius.
    """
    m_mu = xm.asarray(m_mu)
    a_mu = xm.asarray(a_mu)
    return xm.cbrt((15.0 / 32.0) * m_mu * a_mu * a_mu / p.G)


def v_s2(m_mu, a_mu, phi, p: Params, hertz=None):
    """Sticking through surface effects, Eq. S2_threshold [cm s^-1].

    v_S2 = [(15/32) m_mu a_mu^2 / G]^(1/3) [2 phi^(2/3) E0 / (a0^2 m_mu eps^2)]^(5/6),
    from E_cont = s0^2 phi^(2/3) E0 / a0^2 >= E_rest = eps^2 m_mu v^2 / 2 with
    the Hertzian contact radius s0.  S2 needs v <= v_S2.  ``hertz`` may pass
    a precomputed :func:`hertz_factor`.
    """
    m_mu = xm.asarray(m_mu)
    phi23 = xm.cbrt(xm.asarray(phi))
    inner = (2.0 * p.E0 / (p.a0**2 * p.epsilon**2)) * (phi23 * phi23) / m_mu
    h = hertz_factor(m_mu, a_mu, p) if hertz is None else hertz
    return h * xm.power(inner, 5.0 / 6.0)


def v_centrifugal(m_mu, a_mu, p: Params, hertz=None):
    """Centrifugal limit of S2, Eq. centrifugal [cm s^-1].

    v_cent = [(15/32) m_mu a_mu^2 / G]^(1/3) [2 pi T a_mu / (m_mu eps^2)]^(5/6);
    S2 needs v < v_cent.  ``hertz`` may pass a precomputed :func:`hertz_factor`.
    """
    m_mu = xm.asarray(m_mu)
    inner = (2.0 * np.pi * p.T / p.epsilon**2) * xm.asarray(a_mu) / m_mu
    h = hertz_factor(m_mu, a_mu, p) if hertz is None else hertz
    return h * xm.power(inner, 5.0 / 6.0)


def v_s3_compact(phi_p, p: Params):
    """Deep penetration of a compact projectile, Eq. S3_threshold_compact [cm s^-1].

    v_S3 = (4/3 gamma rho0 phi_p)^(-1), from D_p = gamma m_p v / A_p >= a_p
    (Eq. penetration_depth).  S3 for v >= v_S3.
    """
    return 1.0 / (4.0 / 3.0 * p.gamma * p.rho0 * xm.asarray(phi_p))


def v_s3_porous(mp, phi_p, p: Params):
    """Deep penetration of a porous projectile, Eq. S3_threshold_porous_2 [cm s^-1].

    v_S3 = max(sqrt(2 E_min / m_p), (m_p E_t^3 / (2 rho0^4 phi_p^4))^(1/6)):
    the crater (Eq. S3_crater_volume) must hold half the projectile volume
    and the energy must exceed E_min.  S3 for v >= v_S3.
    """
    mp = xm.asarray(mp)
    phi_p = xm.asarray(phi_p)
    v_emin = xm.sqrt(2.0 * p.E_min / mp)
    v_crater = xm.power(mp * p.E_t**3 / (2.0 * p.rho0**4 * xm.power(phi_p, 4.0)), 1.0 / 6.0)
    return xm.maximum(v_emin, v_crater)


def p_stick_pP(mp, p: Params):
    """Sticking probability in the striped pP region, Sect. 4 pP.

    P_stick = -1/3 log10(m_p / 0.1 g) for 1e-4 g <= m_p <= 0.1 g, clipped to
    [0, 1] outside (D9).  The 0.1 g is ``pP_b2_mass_min`` and the 1/3 is
    1 / log10(0.1 g / 1e-4 g), so the interpolation stays linear in log m_p
    between the two mass limits if they are changed.
    """
    mp = xm.asarray(mp)
    span = xm.log10(p.pP_b2_mass_min / p.pP_s2_mass_max)
    return xm.clip(-xm.log10(mp / p.pP_b2_mass_min) / span, 0.0, 1.0) + 0.0  # + 0.0: no -0.0


def f3_cutoff_velocity(p: Params) -> float:
    """Velocity where Eq. F3_mass_trans reaches zero: f3_a / f3_b = 936.5 cm s^-1."""
    return p.f3_a / p.f3_b


# --------------------------------------------------------------------------
# fragmentation and erosion (Sects. 2.2.1, 3)
# --------------------------------------------------------------------------
def mu_exp(v, p: Params):
    """Largest-fragment fraction for porous projectiles on solid targets, Eq. mu_v_exp.

    mu = (v / 100 cm/s)^-1.1, clipped to <= 1 (D9).
    """
    return xm.minimum(xm.power(xm.asarray(v) / p.mu_v_ref, p.mu_exp_index), 1.0)


def mu_agag(v, p: Params):
    """Fragmentation strength for aggregate-aggregate collisions, Eq. mu_v_ag-ag.

    mu = (v / 100 cm/s)^-0.31, clipped to <= 1 (D9).
    """
    return xm.minimum(xm.power(xm.asarray(v) / p.mu_v_ref, p.mu_agag_index), 1.0)


def erosion_mass_porous(mp, v, p: Params):
    """Mass eroded from a porous target, Eq. mass_loss_erosion_porous [g].

    dm = 6/80 (v / 100 cm/s) (m_p / m0)^0.092 m_p (not yet clipped to m_t).
    """
    mp = xm.asarray(mp)
    return p.erosion_porous_coeff * (xm.asarray(v) / p.v_erosion_ref) * xm.power(mp / p.m0, p.erosion_mass_index) * mp


def erosion_mass_compact(mp, v, p: Params):
    """Mass eroded from a compact target, Eq. mass_loss_erosion_compact [g].

    dm = 8/550 (v / 100 cm/s) (m_p / m0)^0.092 m_p (not yet clipped to m_t).
    """
    mp = xm.asarray(mp)
    return p.erosion_compact_coeff * (xm.asarray(v) / p.v_erosion_ref) * xm.power(mp / p.m0, p.erosion_mass_index) * mp


def compacted_phi(phi, p: Params):
    """Filling factor of transferred (compacted) material, D11.

    phi' = max(phi, min(1.5 phi, phi_c)) (Sect. 5: "compacted by a factor of
    1.5 in volume filling factor, but cannot be compacted higher than the
    critical filling factor").
    """
    phi = xm.asarray(phi)
    return xm.maximum(phi, xm.minimum(p.compaction_factor * phi, p.phi_c))


def f3_transfer_mass(m_porous, phi_porous, m_compact, phi_compact, v, p: Params):
    """Mass moved from the porous to the compact body, Eq. F3_mass_trans [g] (D7).

    ``porous_mass`` (default): the printed dm = m_porous 1.5 phi_porous
    (0.59 - 6.3e-4 v).  ``compact_volume``: dm = (0.59 - 6.3e-4 v) V_compact
    rho0 phi', Eq. F3_vol_trans with the transferred material at phi' (D11).
    Clipped to [0, m_porous] (D9).
    """
    frac = xm.maximum(p.f3_a - p.f3_b * xm.asarray(v), 0.0)
    m_porous = xm.asarray(m_porous)
    if p.f3_transfer_basis == "compact_volume":
        dm = frac * volume(m_compact, phi_compact, p) * p.rho0 * compacted_phi(phi_porous, p)
    else:
        dm = frac * m_porous * p.compaction_factor * xm.asarray(phi_porous)
    return xm.minimum(dm, m_porous)


# --------------------------------------------------------------------------
# B1 compaction (Sect. 3 B1)
# --------------------------------------------------------------------------
def cm_velocities(v, mp, mt):
    """Centre-of-mass velocities, Eqs. red_mass_1 and red_mass_2 [cm s^-1].

    v_p = v / (1 + m_p/m_t), v_t = v / (1 + m_t/m_p).
    """
    v = xm.asarray(v)
    q = xm.asarray(mp) / xm.asarray(mt)
    return v / (1.0 + q), v * q / (1.0 + q)


def nu_weidling(v, p: Params):
    """e-folding number of collisions nu(v) = nu_0 (v / 20 cm/s)^(-4/5), Eq. weidling_ff_increase.

    Weidling et al. give it "for v <= 50 cm/s"; dustmap extrapolates it to
    every B1 velocity (up to 100 cm/s; ~200 cm/s, and ~800 cm/s for the Exp 18
    island's B1 alternative, in light pC), D19.
    """
    v = xm.maximum(xm.asarray(v), _TINY)
    return p.nu_0 * xm.power(v / p.v_ref_weidling, p.nu_index)


def dynamic_pressure(v, phi, p: Params, nu=None):
    """Enhanced dynamic pressure p_dyn = nu(v) rho v^2 / 2, Eq. enh_dyn_pressure [dyn cm^-2].

    rho = rho0 phi, the compacted body's own density (D19).  ``nu`` may pass a
    precomputed :func:`nu_weidling` of ``v``.
    """
    v = xm.asarray(v)
    return (nu_weidling(v, p) if nu is None else nu) * 0.5 * p.rho0 * xm.asarray(phi) * v * v


def phi_comp(pressure, p: Params):
    """Compressive-strength curve, Eqs. guettler_compr_curve (p >= p_m) and compr_curve_power_law (p < p_m).

    Above p_m: phi2 - (phi2 - phi1) / (exp((lg p - lg p_m)/Delta) + 1), written
    as phi2 - (phi2 - phi1) e^-x / (1 + e^-x) so it cannot overflow.  Below:
    (phi1 + phi2)/2 (p / p_m)^((phi2 - phi1)/(phi2 + phi1) / (2 Delta ln 10)).
    """
    pr = xm.maximum(xm.asarray(pressure), _TINY)
    x = xm.log10(pr / p.p_m) / p.Delta
    return xm.choose(x >= 0.0, _phi_comp_high, _phi_comp_low, x, pr, p)


def _phi_comp_high(x, pr, p: Params):
    """Eq. guettler_compr_curve at x = (lg p - lg p_m) / Delta (x >= 0 where it is used)."""
    e = xm.exp(-xm.maximum(x, 0.0))
    return p.phi_2 - (p.phi_2 - p.phi_1) * e / (1.0 + e)


def _phi_comp_low(x, pr, p: Params):
    """Eq. compr_curve_power_law at pressure ``pr`` (pr < p_m where it is used)."""
    slope = (p.phi_2 - p.phi_1) / (p.phi_2 + p.phi_1) / (2.0 * p.Delta * _LN10)
    return 0.5 * (p.phi_1 + p.phi_2) * xm.power(xm.minimum(pr / p.p_m, 1.0), slope)


def phi_max_b1(v, phi, p: Params, nu=None):
    """Saturation filling factor phi_max(v) = f_c phi_comp(p_dyn), Eq. B1_phi_max_scale (``nu``: as
    :func:`dynamic_pressure`)."""
    return p.f_c * phi_comp(dynamic_pressure(v, phi, p, nu), p)


def b1_compaction(v_body, phi, p: Params):
    """Filling factor after one bouncing collision, Eq. weidling_ff_increase (D19).

    phi_new = phi + max(0, phi_max(v) - phi) / max(nu(v), 1), with v the
    body's own centre-of-mass velocity (Eqs. red_mass_1/2).
    """
    phi = xm.asarray(phi)
    nu = nu_weidling(v_body, p)
    inc = xm.maximum(phi_max_b1(v_body, phi, p, nu) - phi, 0.0) / xm.maximum(nu, 1.0)
    return xm.minimum(phi + inc, 1.0)


# --------------------------------------------------------------------------
# porosity of merged aggregates (Sect. 5, Table 3)
# --------------------------------------------------------------------------
def porosity_s1(mp, phi_p, mt, phi_t, p: Params):
    """Filling factor after hit-and-stick, Eq. porosity_S1 (Ormel et al. 2007; D8, D12).

    Psi = 1/phi; Psi_new = (m_p Psi_p + m_t Psi_t)/(m_p + m_t)
    (1 + m_p Psi_p / (m_t Psi_t))^0.425 with Psi_add = 0.
    """
    mp = xm.asarray(mp)
    mt = xm.asarray(mt)
    psi_p = 1.0 / xm.asarray(phi_p)
    psi_t = 1.0 / xm.asarray(phi_t)
    q = mp / mt
    mean_psi = (q * psi_p + psi_t) / (1.0 + q)
    psi_new = mean_psi * xm.power(1.0 + q * psi_p / psi_t, p.ormel_exponent)
    return xm.minimum(1.0 / psi_new, 1.0)


def porosity_s2a(vp, phi_p, vt, phi_t):
    """Filling factor of a merged aggregate without compaction, Eq. porosity_S2a.

    phi_new = (V_t phi_t + V_p phi_p) / (V_t + V_p).
    """
    return (vt * phi_t + vp * phi_p) / (vt + vp)


def porosity_s2b(v_acc, phi_acc, v_add, phi_add, p: Params):
    """Accreting body plus compacted added material, Eq. porosity_S2b (D6, D11).

    The added material (volume v_add at phi_add) is compacted to
    phi' = compacted_phi(phi_add) and occupies V' = v_add phi_add / phi':
    phi_new = (V_acc phi_acc + V_add phi_add) / (V_acc + V').
    """
    solid_add = v_add * phi_add
    v_prime = solid_add / compacted_phi(phi_add, p)
    return xm.minimum((v_acc * phi_acc + solid_add) / (v_acc + v_prime), 1.0)


def s3_new_volume_compact(vt, vp, mp, v, p: Params):
    """New volume after deep penetration of a compact projectile, Eq. S3_new_vol_porous (D13).

    V = V_t + 5/4 V_p - pi a_p^2 D_p with pi a_p^2 D_p = gamma m_p v
    (Eq. penetration_depth); clipped by the caller to [solid volume, V_t + V_p].
    """
    return vt + 1.25 * vp - p.gamma * xm.asarray(mp) * xm.asarray(v)


def s3_new_volume_porous(vt, vp, mp, v, p: Params):
    """New volume after deep penetration of a porous projectile (D13).

    V = V_t + V_p - V_cr with V_cr = (E / E_t)^(3/4) cm^3, E = m_p v^2 / 2
    (Eq. S3_crater_volume); clipped by the caller.
    """
    v = xm.asarray(v)
    e = 0.5 * xm.asarray(mp) * (v * v)
    return vt + vp - xm.power(e / p.E_t, 0.75)

"""What comes out of a collision: one products function per outcome label.

Sects. 3 and 5 and Table 3 of Güttler et al. (2010); decisions D6-D21 of
``docs/model.md``.  Each function fills the product arrays of the collisions
``i`` that have its label; the outcome registry
(:data:`dustmap.model.outcomes.OUTCOMES`) ties a label to its function and
:func:`dustmap.model.outcome.compute_products` calls them.  Everything is
vectorized over the selected collisions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import physics as ph
from .collision_types import TYPES
from .regions import in_exp4_region

__all__ = [
    "Products",
    "Bodies",
    "PRODUCT_FIELDS",
    "empty_products",
    "breakup_is_target",
    "products_s1",
    "products_s2",
    "products_s3",
    "products_s4",
    "products_b1",
    "products_b2",
    "products_f1",
    "products_f2",
    "products_f3",
]

_T = {name: i for i, name in enumerate(TYPES)}

#: The array fields of :class:`Products`.
PRODUCT_FIELDS = (
    "mass",
    "phi",
    "frag_mass",
    "frag_largest",
    "frag_phi",
    "mass_transferred",
    "mass_eroded",
    "target_mass_change",
)


@dataclass(frozen=True)
class Products:
    """Products of one outcome branch, arrays over collisions.

    Aggregates occupy three slots: 0 = the target (or the merged body),
    1 = the projectile, 2 = the second half of a body broken in a B1 breakup.
    A slot with mass 0 holds no body (its phi is then a placeholder, the
    body's original value, so that every array stays finite and in (0, 1]).
    Every array has the shape of the collision input; ``mass`` and ``phi``
    have a trailing axis of length 3 (the slots).

    Attributes
    ----------
    mass, phi : (..., 3) arrays
    frag_mass : mass in the fragment population [g] (0 if none)
    frag_largest : largest fragment [g]
    frag_phi : filling factor of the fragments
    frag_index : power-law index lambda of the size distribution n(a) ~ a^lambda
    frag_kappa : kappa of Eqs. mass_dist_cum / mass_dist (lambda = 3 kappa - 4)
    mass_transferred : mass moved between the two bodies [g] (S4, B2, F3)
    mass_eroded : mass eroded from the target [g] (F2)
    target_mass_change : signed change of the target's mass [g]: the mass of
        its largest surviving piece minus m_t (it defines the growth colour)
    """

    mass: np.ndarray
    phi: np.ndarray
    frag_mass: np.ndarray
    frag_largest: np.ndarray
    frag_phi: np.ndarray
    frag_index: float
    frag_kappa: float
    mass_transferred: np.ndarray
    mass_eroded: np.ndarray
    target_mass_change: np.ndarray

    @property
    def total_mass(self) -> np.ndarray:
        """Sum of all product masses (equals m1 + m2)."""
        return self.mass.sum(axis=-1) + self.frag_mass

    @property
    def growth(self) -> np.ndarray:
        """Growth colour code from the target's mass change (green/yellow/red)."""
        d = self.target_mass_change
        return np.where(d > 0, 0, np.where(d < 0, 2, 1)).astype(np.int8)


@dataclass(frozen=True)
class Bodies:
    """The collisions a products function works on (1-D arrays, projectile/target order)."""

    ctype: np.ndarray
    mp: np.ndarray
    mt: np.ndarray
    v: np.ndarray
    phip: np.ndarray
    phit: np.ndarray
    vol_p: np.ndarray
    vol_t: np.ndarray

    @classmethod
    def of(cls, ctype, mp, mt, v, phip, phit, p) -> "Bodies":
        mp, mt, v, phip, phit = (np.asarray(x, dtype=float).ravel() for x in (mp, mt, v, phip, phit))
        return cls(np.asarray(ctype).ravel(), mp, mt, v, phip, phit, ph.volume(mp, phip, p), ph.volume(mt, phit, p))


def empty_products(n: int, phip, phit) -> dict[str, np.ndarray]:
    """Product arrays of ``n`` collisions holding nothing (placeholders as in :class:`Products`)."""
    z = np.zeros(n)
    return {
        "mass": np.zeros((n, 3)),
        "phi": np.stack([phit, phip, phit], axis=-1).astype(float),
        "frag_mass": z.copy(),
        "frag_largest": z.copy(),
        "frag_phi": np.asarray(phip, dtype=float).copy(),
        "mass_transferred": z.copy(),
        "mass_eroded": z.copy(),
        "target_mass_change": z.copy(),
    }


def breakup_is_target(phip, phit, p):
    """True where the target is the body that breaks in a B1 breakup (D10)."""
    rule = p.b1_breakup_body
    phip, phit = np.broadcast_arrays(np.asarray(phip, dtype=float), np.asarray(phit, dtype=float))
    if rule == "target":
        return np.ones(phip.shape, dtype=bool)
    if rule == "projectile":
        return np.zeros(phip.shape, dtype=bool)
    return phit <= phip


# --------------------------------------------------------------------------
# one function per label: fill ``out`` at the collisions ``i`` of ``b``
# --------------------------------------------------------------------------
def _merge(out, i, b: Bodies, phi_new) -> None:
    out["mass"][i, 0] = b.mt[i] + b.mp[i]
    out["phi"][i, 0] = phi_new
    out["target_mass_change"][i] = b.mp[i]


def products_s1(out, i, b: Bodies, p, breakup=False) -> None:
    """S1, hit-and-stick: one aggregate at Eq. porosity_S1 (D8, D12)."""
    _merge(out, i, b, ph.porosity_s1(b.mp[i], b.phip[i], b.mt[i], b.phit[i], p))


def products_s2(out, i, b: Bodies, p, breakup=False) -> None:
    """S2: Eq. porosity_S2a; Eq. porosity_S2b in the Exp 4 region of pP and pC (D6)."""
    exp4 = np.isin(b.ctype[i], (_T["pP"], _T["pC"])) & in_exp4_region(b.mp[i], b.v[i], p)
    phi_a = ph.porosity_s2a(b.vol_p[i], b.phip[i], b.vol_t[i], b.phit[i])
    phi_b = ph.porosity_s2b(b.vol_t[i], b.phit[i], b.vol_p[i], b.phip[i], p)
    _merge(out, i, b, np.where(exp4, phi_b, phi_a))


def products_s3(out, i, b: Bodies, p, breakup=False) -> None:
    """S3: Eq. porosity_S3 with Eq. S3_new_vol_porous / S3_crater_volume (D13)."""
    compact = b.phip[i] >= p.phi_c
    v_new = np.where(
        compact,
        ph.s3_new_volume_compact(b.vol_t[i], b.vol_p[i], b.mp[i], b.v[i], p),
        ph.s3_new_volume_porous(b.vol_t[i], b.vol_p[i], b.mp[i], b.v[i], p),
    )
    solid = b.vol_t[i] * b.phit[i] + b.vol_p[i] * b.phip[i]
    v_new = np.clip(v_new, solid, b.vol_t[i] + b.vol_p[i])
    _merge(out, i, b, np.minimum(solid / v_new, 1.0))


def products_s4(out, i, b: Bodies, p, breakup=False) -> None:
    """S4: the projectile fragments, dm goes to the target at Eq. porosity_S2b (Sect. 3 S4).

    dm = 2.3 % of m_p (pC, cC) or Eq. F3_mass_trans (pc, D7); fragment sizes
    from Eq. mu_v_exp (Eq. mu_v_ag-ag in cC), D15.
    """
    mp, mt, v, phip = b.mp[i], b.mt[i], b.v[i], b.phip[i]
    is_pc = b.ctype[i] == _T["pc"]
    dm = np.where(is_pc, ph.f3_transfer_mass(mp, phip, mt, b.phit[i], v, p), p.s4_transfer_fraction * mp)
    out["mass"][i, 0] = mt + dm
    out["phi"][i, 0] = ph.porosity_s2b(b.vol_t[i], b.phit[i], dm / (p.rho0 * phip), phip, p)
    frag = mp - dm
    mu = np.where(b.ctype[i] == _T["cC"], ph.mu_agag(v, p), ph.mu_exp(v, p))
    out["frag_mass"][i] = frag
    out["frag_largest"][i] = np.minimum(mu * mp, frag)
    out["frag_phi"][i] = phip
    out["mass_transferred"][i] = dm
    out["target_mass_change"][i] = dm


def products_b1(out, i, b: Bodies, p, breakup=False) -> None:
    """B1: bouncing with compaction, Eqs. weidling_ff_increase - B1_phi_max_scale (D19).

    ``breakup``: the P_frag variant, the weaker body splits into two halves (D10).
    """
    mp, mt = b.mp[i], b.mt[i]
    vp_cm, vt_cm = ph.cm_velocities(b.v[i], mp, mt)
    mass, phi = out["mass"], out["phi"]
    mass[i, 0], phi[i, 0] = mt, ph.b1_compaction(vt_cm, b.phit[i], p)
    mass[i, 1], phi[i, 1] = mp, ph.b1_compaction(vp_cm, b.phip[i], p)
    if not breakup:
        return
    tgt = breakup_is_target(b.phip[i], b.phit[i], p)
    it, ip = i[tgt], i[~tgt]
    mass[it, 0] = 0.5 * b.mt[it]
    mass[it, 2], phi[it, 2] = 0.5 * b.mt[it], phi[it, 0]
    out["target_mass_change"][it] = -0.5 * b.mt[it]
    mass[ip, 1] = 0.5 * b.mp[ip]
    mass[ip, 2], phi[ip, 2] = 0.5 * b.mp[ip], phi[ip, 1]


def products_b2(out, i, b: Bodies, p, breakup=False) -> None:
    """B2: bouncing with mass transfer of m_p from the target to the projectile (Eq. porosity_S2b, indices swapped)."""
    dm = np.minimum(b.mp[i], b.mt[i])
    out["mass"][i, 0] = b.mt[i] - dm
    out["mass"][i, 1] = b.mp[i] + dm
    out["phi"][i, 1] = ph.porosity_s2b(b.vol_p[i], b.phip[i], dm / (p.rho0 * b.phit[i]), b.phit[i], p)
    out["mass_transferred"][i] = dm
    out["target_mass_change"][i] = -dm


def products_f1(out, i, b: Bodies, p, breakup=False) -> None:
    """F1: both bodies fragment; the two largest hold mu(v)(m_p + m_t), Eq. mu_v_ag-ag (D14, D15)."""
    total = b.mp[i] + b.mt[i]
    out["frag_mass"][i] = total
    out["frag_largest"][i] = np.minimum(0.5 * ph.mu_agag(b.v[i], p) * total, total)
    out["frag_phi"][i] = np.minimum(total / (p.rho0 * (b.vol_p[i] + b.vol_t[i])), 1.0)  # solid bodies: 1 within rounding
    out["target_mass_change"][i] = out["frag_largest"][i] - b.mt[i]


def products_f2(out, i, b: Bodies, p, breakup=False) -> None:
    """F2: erosion, Eqs. mass_loss_erosion_porous / _compact, clipped to m_t.

    A porous projectile is destroyed and joins the ejecta; a compact one
    stays intact (D20: "only the porous aggregate is able to fragment").
    """
    mp, mt, v, phip, phit = b.mp[i], b.mt[i], b.v[i], b.phip[i], b.phit[i]
    porous_t = phit < p.phi_c
    dm = np.where(porous_t, ph.erosion_mass_porous(mp, v, p), ph.erosion_mass_compact(mp, v, p))
    dm = np.minimum(dm, mt)
    out["mass"][i, 0] = mt - dm
    keep = phip >= p.phi_c
    out["mass"][i, 1] = np.where(keep, mp, 0.0)
    m_in = np.where(keep, 0.0, mp)  # projectile mass in the ejecta
    frag = dm + m_in
    out["frag_mass"][i] = frag
    out["frag_largest"][i] = np.minimum(ph.mu_exp(v, p) * mp, frag)
    vol_ej = dm / (p.rho0 * phit) + m_in / (p.rho0 * phip)
    ejecta_phi = np.minimum(frag / (p.rho0 * np.where(vol_ej > 0, vol_ej, 1.0)), 1.0)  # 1 within rounding for solid bodies
    out["frag_phi"][i] = np.where(frag > 0, ejecta_phi, phit)
    out["mass_eroded"][i] = dm
    out["target_mass_change"][i] = -dm


def products_f3(out, i, b: Bodies, p, breakup=False) -> None:
    """F3 (cp): the porous target fragments, the compact projectile gains dm of Eq. F3_mass_trans (D7, D21)."""
    dm = ph.f3_transfer_mass(b.mt[i], b.phit[i], b.mp[i], b.phip[i], b.v[i], p)
    out["mass"][i, 1] = b.mp[i] + dm
    out["phi"][i, 1] = ph.porosity_s2b(b.vol_p[i], b.phip[i], dm / (p.rho0 * b.phit[i]), b.phit[i], p)  # indices swapped
    frag = b.mt[i] - dm
    out["frag_mass"][i] = frag
    out["frag_largest"][i] = 0.5 * ph.mu_agag(b.v[i], p) * frag  # like F1, of the fragmenting mass (D15)
    out["frag_phi"][i] = b.phit[i]
    out["mass_transferred"][i] = dm
    out["target_mass_change"][i] = out["frag_largest"][i] - b.mt[i]

"""What comes out of a collision: one products function per outcome label.

Sects. 3 and 5 and Table 3 of Güttler et al. (2010); decisions D6-D21 of
``docs/model.md``.  Each function takes the collisions that have its label
(:class:`Bodies`: arrays, or Python floats for one collision) and returns the
product fields it sets (``mass0`` .. ``mass2`` and ``phi0`` .. ``phi2`` for
the three slots, ``frag_mass``, ...); the rest keep the empty values of
:func:`empty_products`.  The outcome registry
(:data:`dustmap.model.outcomes.OUTCOMES`) ties a label to its function and
:mod:`dustmap.model.outcome` calls them: the same code for a batch and for a
single collision (bit-identical, :mod:`dustmap.model.xmath`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import physics as ph
from . import xmath as xm
from .collision_types import TYPES
from .regions import in_exp4_region

__all__ = [
    "Products",
    "Bodies",
    "PRODUCT_FIELDS",
    "empty_products",
    "empty_fields",
    "store_fields",
    "breakup_is_target",
    "products_s1",
    "products_s2",
    "products_s3",
    "products_s4",
    "products_b1",
    "b1_breakup",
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
    """The collisions a products function works on (projectile/target order): 1-D arrays, or floats for one."""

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
        """1-D arrays of collisions; Python floats (and an int ``ctype``) for one collision."""
        if type(mp) is not float:
            mp, mt, v, phip, phit = (np.asarray(x, dtype=float).ravel() for x in (mp, mt, v, phip, phit))
            ctype = np.asarray(ctype).ravel()
        return cls(ctype, mp, mt, v, phip, phit, ph.volume(mp, phip, p), ph.volume(mt, phit, p))

    def take(self, i) -> "Bodies":
        """The collisions at indices ``i``."""
        return Bodies(*(x[i] for x in (self.ctype, self.mp, self.mt, self.v, self.phip, self.phit, self.vol_p, self.vol_t)))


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


def empty_fields(phip: float, phit: float) -> dict[str, float]:
    """The fields of one collision holding nothing (as :func:`empty_products`)."""
    return {
        "mass0": 0.0, "mass1": 0.0, "mass2": 0.0, "phi0": phit, "phi1": phip, "phi2": phit,
        "frag_mass": 0.0, "frag_largest": 0.0, "frag_phi": phip,
        "mass_transferred": 0.0, "mass_eroded": 0.0, "target_mass_change": 0.0,
    }  # fmt: skip


def store_fields(out: dict[str, np.ndarray], i, fields: dict) -> None:
    """Write the fields returned by a products function into the product arrays at collisions ``i``."""
    for key, value in fields.items():
        if key[-1].isdigit():  # mass0 .. phi2: a slot
            out[key[:-1]][i, int(key[-1])] = value
        else:
            out[key][i] = value


def breakup_is_target(phip, phit, p):
    """True where the target is the body that breaks in a B1 breakup (D10); arrays or floats."""
    rule = p.b1_breakup_body
    if type(phip) is float:
        return True if rule == "target" else False if rule == "projectile" else phit <= phip
    phip, phit = np.broadcast_arrays(np.asarray(phip, dtype=float), np.asarray(phit, dtype=float))
    if rule == "target":
        return np.ones(phip.shape, dtype=bool)
    if rule == "projectile":
        return np.zeros(phip.shape, dtype=bool)
    return phit <= phip


# --------------------------------------------------------------------------
# one function per label: the product fields of the collisions ``b``
# --------------------------------------------------------------------------
def _merged(b: Bodies, phi_new) -> dict:
    return {"mass0": b.mt + b.mp, "phi0": phi_new, "target_mass_change": b.mp}


def products_s1(b: Bodies, p, breakup=False) -> dict:
    """S1, hit-and-stick: one aggregate at Eq. porosity_S1 (D8, D12)."""
    return _merged(b, ph.porosity_s1(b.mp, b.phip, b.mt, b.phit, p))


def products_s2(b: Bodies, p, breakup=False) -> dict:
    """S2: Eq. porosity_S2a; Eq. porosity_S2b in the Exp 4 region of pP and pC (D6)."""
    exp4 = ((b.ctype == _T["pP"]) | (b.ctype == _T["pC"])) & in_exp4_region(b.mp, b.v, p)
    phi_a = ph.porosity_s2a(b.vol_p, b.phip, b.vol_t, b.phit)
    phi_b = ph.porosity_s2b(b.vol_t, b.phit, b.vol_p, b.phip, p)
    return _merged(b, xm.where(exp4, phi_b, phi_a))


def products_s3(b: Bodies, p, breakup=False) -> dict:
    """S3: Eq. porosity_S3 with Eq. S3_new_vol_porous / S3_crater_volume (D13)."""
    v_new = xm.choose(b.phip >= p.phi_c, ph.s3_new_volume_compact, ph.s3_new_volume_porous, b.vol_t, b.vol_p, b.mp, b.v, p)
    solid = b.vol_t * b.phit + b.vol_p * b.phip
    v_new = xm.clip(v_new, solid, b.vol_t + b.vol_p)
    return _merged(b, xm.minimum(solid / v_new, 1.0))


def products_s4(b: Bodies, p, breakup=False) -> dict:
    """S4: the projectile fragments, dm goes to the target at Eq. porosity_S2b (Sect. 3 S4).

    dm = 2.3 % of m_p (pC, cC) or Eq. F3_mass_trans (pc, D7); fragment sizes
    from Eq. mu_v_exp (Eq. mu_v_ag-ag in cC), D15.
    """
    mp, mt, v, phip = b.mp, b.mt, b.v, b.phip
    dm = xm.where(b.ctype == _T["pc"], ph.f3_transfer_mass(mp, phip, mt, b.phit, v, p), p.s4_transfer_fraction * mp)
    frag = mp - dm
    mu = xm.choose(b.ctype == _T["cC"], ph.mu_agag, ph.mu_exp, v, p)
    return {
        "mass0": mt + dm,
        "phi0": ph.porosity_s2b(b.vol_t, b.phit, dm / (p.rho0 * phip), phip, p),
        "frag_mass": frag,
        "frag_largest": xm.minimum(mu * mp, frag),
        "frag_phi": phip,
        "mass_transferred": dm,
        "target_mass_change": dm,
    }


def products_b1(b: Bodies, p, breakup=False) -> dict:
    """B1: bouncing with compaction, Eqs. weidling_ff_increase - B1_phi_max_scale (D19).

    ``breakup``: the P_frag variant, the weaker body splits into two halves (D10).
    """
    mp, mt = b.mp, b.mt
    vp_cm, vt_cm = ph.cm_velocities(b.v, mp, mt)
    out = {"mass0": mt, "phi0": ph.b1_compaction(vt_cm, b.phit, p), "mass1": mp, "phi1": ph.b1_compaction(vp_cm, b.phip, p)}
    return b1_breakup(out, b, p) if breakup else out


def b1_breakup(b1: dict, b: Bodies, p) -> dict:
    """The B1 breakup variant from the fields of :func:`products_b1`: the weaker body splits into two halves (D10)."""
    mp, mt, phi0, phi1 = b.mp, b.mt, b1["phi0"], b1["phi1"]
    tgt = breakup_is_target(b.phip, b.phit, p)
    half_t, half_p = 0.5 * mt, 0.5 * mp
    return {
        **b1,
        "mass0": xm.where(tgt, half_t, mt),
        "mass1": xm.where(tgt, mp, half_p),
        "mass2": xm.where(tgt, half_t, half_p),
        "phi2": xm.where(tgt, phi0, phi1),
        "target_mass_change": xm.where(tgt, -half_t, 0.0),
    }


def products_b2(b: Bodies, p, breakup=False) -> dict:
    """B2: bouncing with mass transfer of m_p from the target to the projectile (Eq. porosity_S2b, indices swapped)."""
    dm = xm.minimum(b.mp, b.mt)
    return {
        "mass0": b.mt - dm,
        "mass1": b.mp + dm,
        "phi1": ph.porosity_s2b(b.vol_p, b.phip, dm / (p.rho0 * b.phit), b.phit, p),
        "mass_transferred": dm,
        "target_mass_change": -dm,
    }


def products_f1(b: Bodies, p, breakup=False) -> dict:
    """F1: both bodies fragment; the two largest hold mu(v)(m_p + m_t), Eq. mu_v_ag-ag (D14, D15)."""
    total = b.mp + b.mt
    largest = xm.minimum(0.5 * ph.mu_agag(b.v, p) * total, total)
    return {
        "frag_mass": total,
        "frag_largest": largest,
        "frag_phi": xm.minimum(total / (p.rho0 * (b.vol_p + b.vol_t)), 1.0),  # solid bodies: 1 within rounding
        "target_mass_change": largest - b.mt,
    }


def products_f2(b: Bodies, p, breakup=False) -> dict:
    """F2: erosion, Eqs. mass_loss_erosion_porous / _compact, clipped to m_t.

    A porous projectile is destroyed and joins the ejecta; a compact one
    stays intact (D20: "only the porous aggregate is able to fragment").
    """
    mp, mt, v, phip, phit = b.mp, b.mt, b.v, b.phip, b.phit
    dm = xm.choose(phit < p.phi_c, ph.erosion_mass_porous, ph.erosion_mass_compact, mp, v, p)
    dm = xm.minimum(dm, mt)
    keep = phip >= p.phi_c
    m_in = xm.where(keep, 0.0, mp)  # projectile mass in the ejecta
    frag = dm + m_in
    vol_ej = dm / (p.rho0 * phit) + m_in / (p.rho0 * phip)
    return {
        "mass0": mt - dm,
        "mass1": xm.where(keep, mp, 0.0),
        "frag_mass": frag,
        "frag_largest": xm.minimum(ph.mu_exp(v, p) * mp, frag),
        "frag_phi": xm.where(frag > 0, xm.minimum(frag / (p.rho0 * xm.where(vol_ej > 0, vol_ej, 1.0)), 1.0), phit),  # 1 within rounding for solid bodies
        "mass_eroded": dm,
        "target_mass_change": -dm,
    }


def products_f3(b: Bodies, p, breakup=False) -> dict:
    """F3 (cp): the porous target fragments, the compact projectile gains dm of Eq. F3_mass_trans (D7, D21)."""
    dm = ph.f3_transfer_mass(b.mt, b.phit, b.mp, b.phip, b.v, p)
    frag = b.mt - dm
    largest = 0.5 * ph.mu_agag(b.v, p) * frag  # like F1, of the fragmenting mass (D15)
    return {
        "mass1": b.mp + dm,
        "phi1": ph.porosity_s2b(b.vol_p, b.phip, dm / (p.rho0 * b.phit), b.phit, p),  # indices swapped
        "frag_mass": frag,
        "frag_largest": largest,
        "frag_phi": b.phit,
        "mass_transferred": dm,
        "target_mass_change": largest - b.mt,
    }

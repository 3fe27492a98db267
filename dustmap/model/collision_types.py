"""The eight collision types (Sect. 4, Fig. 10): projectile and target, porous or compact, similar- or different-sized.

* The *projectile* is the less massive body, the *target* the more massive
  one (Sect. 3: "S and F are meant with respect to the target").
* porous if phi < phi_c, compact if phi >= phi_c;
* similar-sized if m_t <= r_m m_p, different-sized if m_t > r_m m_p;
* name = projectile letter + target letter, capital for different-sized.
"""

from __future__ import annotations

import numpy as np

__all__ = ["TYPES", "TYPE_DESCRIPTIONS", "type_description", "collision_type", "order_bodies"]

#: Collision types, index = type code.  Projectile letter first; capital
#: target letter = different-sized (m_t > r_m m_p).  The code is
#: 4 * different + 2 * compact projectile + compact target.
TYPES: tuple[str, ...] = ("pp", "pc", "cp", "cc", "pP", "pC", "cP", "cC")

_WORD = {"p": "porous", "c": "compact"}


def type_description(name: str, size: bool = True) -> str:
    """Plain words for a type: ``"porous projectile, compact target, different-sized"``.

    ``size=False`` leaves out the size part (the map panel titles add it themselves).
    """
    if name not in TYPES:
        raise ValueError(f"unknown collision type {name!r} (allowed: {' '.join(TYPES)})")
    words = f"{_WORD[name[0]]} projectile, {_WORD[name[1].lower()]} target"
    if not size:
        return words
    return words + (", different-sized" if name[1].isupper() else ", similar-sized")


#: Collision type names (Sect. 4, Fig. 10), e.g. "pC": "porous projectile, compact target, different-sized".
TYPE_DESCRIPTIONS: dict[str, str] = {t: type_description(t) for t in TYPES}


def order_bodies(m1, m2, phi1, phi2):
    """Assign projectile (less massive) and target (more massive), Sect. 3.

    On equal masses the lower-phi body is the projectile (D16), so the result
    does not depend on argument order.  Inputs must be finite (as
    :func:`dustmap.model.inputs.validate_inputs` ensures).

    Returns
    -------
    mp, mt, phip, phit : ndarray
    first_is_projectile : ndarray of bool
    """
    m1, m2, phi1, phi2 = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (m1, m2, phi1, phi2)))
    first = (m1 < m2) | ((m1 == m2) & (phi1 <= phi2))
    mp = np.minimum(m1, m2)
    mt = np.maximum(m1, m2)
    # exact branch-free selection (x * 1 + y * 0 == x for finite x, y; the
    # inputs are validated finite), ~2x faster than np.where on random masks
    f = first.astype(float)
    g = 1.0 - f
    phip = phi1 * f + phi2 * g
    phit = phi2 * f + phi1 * g
    return mp, mt, phip, phit, first


def collision_type(mp, mt, phip, phit, p, r_m: float | None = None):
    """Collision type code into :data:`TYPES` (Sect. 4, Fig. 10).

    porous: phi < phi_c; different-sized: m_t > r_m m_p.
    """
    r_m = p.r_m if r_m is None else r_m
    proj_compact = np.asarray(phip) >= p.phi_c
    targ_compact = np.asarray(phit) >= p.phi_c
    different = np.asarray(mt) > r_m * np.asarray(mp)
    return (4 * different + 2 * proj_compact + targ_compact).astype(np.int8)

"""The mass and velocity limits of Sect. 4 that select a rule or an equation variant.

One definition each, used by the panel rules (:mod:`dustmap.model.panels`),
the products (:mod:`dustmap.model.products`) and the equation lists of the
outcome registry (:mod:`dustmap.model.outcomes`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["in_exp4_region", "pc_exp18_mass"]


def in_exp4_region(mp, v, p):
    """The Exp 4 region: m_p <= 8e-10 g and v <= 200 cm/s (Sect. 4 pC; Sect. 5).

    S2 there goes with projectile compaction (Eq. porosity_S2b) in pP and pC,
    and in pC it decides the outcome below the Exp 18 polygon (D1, D18).
    """
    return (np.asarray(mp) <= p.exp4_mass_max) & (np.asarray(v) <= p.exp4_v_max)


def pc_exp18_mass(mp, p):
    """pC projectile masses below 1.6e-4 g, where the Exp 4 / Exp 18 data replace
    Eq. S2_threshold and the 100 cm/s fragmentation threshold (Sect. 4 pC, D1)."""
    return np.asarray(mp) < p.pC_s4_mass_min

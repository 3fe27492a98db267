"""The mass and velocity limits of Sect. 4 that select a rule or an equation variant.

One definition each, as conditions of :mod:`dustmap.model.conditions`, used
by the panel rules (:mod:`dustmap.model.panels`), the products
(:mod:`dustmap.model.products`) and the equation lists of the outcome
registry (:mod:`dustmap.model.outcomes`).
"""

from __future__ import annotations

from . import xmath as xm
from .conditions import MP, V, P

__all__ = ["EXP4", "PC_LIGHT", "in_exp4_region", "pc_exp18_mass"]

#: The Exp 4 region: m_p <= 8e-10 g and v <= 200 cm/s (Sect. 4 pC; Sect. 5).
#: S2 there goes with projectile compaction (Eq. porosity_S2b) in pP and pC,
#: and in pC it decides the outcome below the Exp 18 polygon (D1, D18).
EXP4 = (MP <= P.exp4_mass_max) & (V <= P.exp4_v_max)

#: pC projectile masses below 1.6e-4 g, where the Exp 4 / Exp 18 data replace
#: Eq. S2_threshold and the 100 cm/s fragmentation threshold (Sect. 4 pC, D1).
PC_LIGHT = MP < P.pC_s4_mass_min


class _Point:
    __slots__ = ("mp", "v", "p")

    def __init__(self, mp, v, p):
        self.mp, self.v, self.p = xm.asarray(mp), xm.asarray(v), p


def in_exp4_region(mp, v, p):
    """True in the Exp 4 region (:data:`EXP4`); arrays or floats."""
    return EXP4.array(_Point(mp, v, p))


def pc_exp18_mass(mp, p):
    """True for pC projectile masses of the Exp 4 / Exp 18 columns (:data:`PC_LIGHT`); arrays or floats."""
    return PC_LIGHT.array(_Point(mp, 1.0, p))

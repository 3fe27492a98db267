"""The outcome registry: the nine outcomes of Sect. 3 (Fig. 3), one record each.

A record holds everything dustmap knows about an outcome label: its name,
the growth colour of the target (Sect. 4, Fig. 11 caption), its products
function (:mod:`dustmap.model.products`) and the paper's equations behind it.
Every label code, lookup table and region key is sized from
:data:`OUTCOMES`; adding an outcome is one record here plus its rule lines in
:mod:`dustmap.model.panels` (docs/architecture.md, "add an outcome").
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from . import products as pr
from .regions import in_exp4_region, pc_exp18_mass

__all__ = [
    "OutcomeSpec",
    "OUTCOMES",
    "LABELS",
    "LABEL_CODES",
    "GROWTH",
    "NO_LABEL",
    "DESCRIPTIONS",
    "label_growth_table",
    "region_key",
    "equations",
]

#: Growth colours of the target (Fig. 11 caption), index = growth code.
GROWTH: tuple[str, ...] = ("green", "yellow", "red")
#: Code of "no outcome" (e.g. no alternative).
NO_LABEL = -1


@dataclass(frozen=True)
class OutcomeSpec:
    """One outcome label of Sect. 3.

    Attributes
    ----------
    label : str
        ``"S1"`` ... ``"F3"``.
    description : str
        The paper's name of the outcome.
    growth : str
        Colour of the target's mass change (one of :data:`GROWTH`).
    products : callable
        ``products(bodies, params, breakup) -> dict`` returns the product
        fields of the collisions ``bodies`` (:mod:`dustmap.model.products`).
    equations : callable
        ``equations(ctype, mp, v, params, variant)`` -> the paper's equation
        labels behind this outcome for one collision.
    """

    label: str
    description: str
    growth: str
    products: Callable
    equations: Callable


# --------------------------------------------------------------------------
# equations behind each outcome (presentation metadata, Sects. 2-5)
# --------------------------------------------------------------------------
def _eq_s1(ctype, mp, v, p, variant):
    return ["S1_threshold", "porosity_S1"]


def _eq_s2(ctype, mp, v, p, variant):
    light_pc = ctype == "pC" and bool(pc_exp18_mass(mp, p))  # Exp 4 / Exp 18 data replace the thresholds (D1)
    exp4 = ctype in ("pP", "pC") and bool(in_exp4_region(mp, v, p))
    return ([] if light_pc else ["S2_threshold", "centrifugal"]) + ["porosity_S2b" if exp4 else "porosity_S2a"]


def _eq_s3(ctype, mp, v, p, variant):
    if ctype[0] == "c":
        return ["S3_threshold_compact", "penetration_depth", "S3_new_vol_porous", "porosity_S3"]
    return ["S3_threshold_porous_2", "S3_crater_volume", "porosity_S3"]


def _eq_s4(ctype, mp, v, p, variant):
    light_pc = ctype == "pC" and bool(pc_exp18_mass(mp, p))
    eq = [] if light_pc else ["canonic_frag_threshold"]
    eq += ["mu_v_ag-ag" if ctype == "cC" else "mu_v_exp", "mass_dist_cum", "mass_dist", "porosity_S2b"]
    return eq + (["F3_mass_trans"] if ctype == "pc" else [])


def _eq_b1(ctype, mp, v, p, variant):
    return [
        "weidling_ff_increase",
        "red_mass_1",
        "red_mass_2",
        "enh_dyn_pressure",
        "guettler_compr_curve",
        "compr_curve_power_law",
        "B1_phi_max_scale",
    ]


def _eq_b2(ctype, mp, v, p, variant):
    return ["porosity_S2b"]


def _eq_f1(ctype, mp, v, p, variant):
    return ["canonic_frag_threshold", "mu_v_ag-ag", "mass_dist_cum", "mass_dist"]


def _eq_f2(ctype, mp, v, p, variant):
    if ctype[1] in "cC":
        return ["25ms", "mass_loss_erosion_compact", "mu_v_exp", "mass_dist"]
    return ["mass_loss_erosion_porous", "mu_v_exp", "mass_dist"]


def _eq_f3(ctype, mp, v, p, variant):
    return ["canonic_frag_threshold", "F3_vol_trans", "F3_mass_trans", "porosity_S2b", "mu_v_ag-ag", "mass_dist"]


#: The registry, index = label code.
OUTCOMES: tuple[OutcomeSpec, ...] = (
    OutcomeSpec("S1", "hit-and-stick", "green", pr.products_s1, _eq_s1),
    OutcomeSpec("S2", "sticking through surface effects", "green", pr.products_s2, _eq_s2),
    OutcomeSpec("S3", "sticking by penetration", "green", pr.products_s3, _eq_s3),
    OutcomeSpec(
        "S4", "fragmentation with mass transfer (projectile fragments, target gains mass)", "green", pr.products_s4, _eq_s4
    ),
    OutcomeSpec("B1", "bouncing with compaction", "yellow", pr.products_b1, _eq_b1),
    OutcomeSpec("B2", "bouncing with mass transfer", "red", pr.products_b2, _eq_b2),
    OutcomeSpec("F1", "fragmentation", "red", pr.products_f1, _eq_f1),
    OutcomeSpec("F2", "erosion", "red", pr.products_f2, _eq_f2),
    OutcomeSpec(
        "F3", "fragmentation with mass transfer (target fragments, projectile gains mass)", "red", pr.products_f3, _eq_f3
    ),
)

#: Outcome labels, index = label code.
LABELS: tuple[str, ...] = tuple(o.label for o in OUTCOMES)
#: label name -> code.
LABEL_CODES: dict[str, int] = {o.label: i for i, o in enumerate(OUTCOMES)}
#: label name -> description (Sect. 3, Fig. 3).
DESCRIPTIONS: dict[str, str] = {o.label: o.description for o in OUTCOMES}


def label_growth_table() -> np.ndarray:
    """int8 growth code per label code + 1 (entry 0 is "no label" and maps to -1)."""
    return np.array([-1] + [GROWTH.index(o.growth) for o in OUTCOMES], dtype=np.int8)


_KEY_BASE = len(OUTCOMES) + 1  # label codes -1 .. len - 1 shifted to 0 .. len


def region_key(label, alt, growth) -> np.ndarray:
    """int16 key that differs exactly where (label, alternative, growth colour) differ.

    key = (label + 1) + K (alt + 1) + K^2 growth with K = len(OUTCOMES) + 1,
    so it is unique for any number of labels (int16 holds it up to ~100 labels).
    """
    k = _KEY_BASE
    return (
        (np.asarray(label, dtype=np.int16) + 1)
        + k * (np.asarray(alt, dtype=np.int16) + 1)
        + (k * k) * np.asarray(growth, dtype=np.int16)
    )


def equations(label: str, ctype: str, mp: float, v: float, params, variant: str | None = None) -> list[str]:
    """The paper's equation labels behind an outcome of one collision.

    Parameters
    ----------
    label : outcome label ("S1" ... "F3")
    ctype : collision type name ("pp" ... "cC")
    mp, v : projectile mass [g] and velocity [cm/s] (select the Exp 4 / Exp 18 regions of pC and pP)
    params : the Params used
    variant : ``"breakup"`` for the P_frag part of B1
    """
    if label not in LABEL_CODES:
        raise ValueError(f"unknown outcome label {label!r}")
    return OUTCOMES[LABEL_CODES[label]].equations(ctype, mp, v, params, variant)

"""DustPy's three channels from dustmap's nine outcomes: the mapping table of docs/dustpy.md (D24).

DustPy (Stammler & Birnstiel 2022) knows three things a pair of mass bins
j <= i can do, with rates ``kernel * p.stick``, ``kernel * p.frag`` and the
rest, ``kernel * (1 - p.stick - p.frag)``:

* **stick**: both bodies merge into one of m_i + m_j;
* **frag** in a *full-fragmentation* pair (m_i / m_j <= DustPy's
  ``erosionMassRatio``): both bodies are ground into a power law of
  fragments up to m_i;
* **frag** in an *erosion* pair (larger ratios): the projectile m_j is
  destroyed and X m_j is taken from the target (X = ``excavatedMass``);
  (1 + X) m_j of fragments go into a power law up to m_j;
* the rest does nothing: **bounce**.

Which of the two frag channels a pair has is fixed by its bins, never by the
velocity.  :func:`branch_weights` gives every outcome branch of
:func:`dustmap.classify` its (p_stick, p_frag) and :func:`combine` mixes the
branches with their probabilities.  With ``weighting="mass"`` (default) the
weights reproduce the expected mass flows of dustmap's outcome (D24):

* erosion pair, outcome that changes the target's mass by ``-e m_p``
  (read from the outcome's products, ``target_mass_change``):
  if the projectile is consumed (S4, F2 with a porous projectile),
  ``p_frag = (1 + e) / (1 + X)``, ``p_stick = (X - e) / (1 + X)`` (target
  change and projectile loss exact); if it survives (B2, F2 with a compact
  projectile, D20), ``p_frag = e / X``, the rest bounces (target change
  exact); ``e`` is clipped to what DustPy can do, ``[-1, X]`` and ``[0, X]``;
* full-fragmentation pair, outcome that puts ``F`` into fragments
  (``frag_mass``; S4 in pc, F3 in cp): ``p_frag = F / (m_p + m_t)``,
  ``p_stick = 1 - p_frag`` (the mean mass in fragments and in large bodies
  exact);
* S1-S3 stick, B1 bounces, F1 fragments, in either kind of pair.

``weighting="event"`` is the naive table: S1-S3 stick, S4 and F1-F3
fragment, B1 and B2 bounce.  Nothing here imports DustPy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.outcomes import LABEL_CODES

__all__ = [
    "WEIGHTINGS",
    "B1_BREAKUP",
    "BranchProducts",
    "branch_products",
    "branch_weights",
    "needs_products",
    "combine",
    "clipped",
]

#: The two weightings of the outcomes (module docstring, docs/dustpy.md).
WEIGHTINGS = ("mass", "event")
#: Where the P_frag breakup part of B1 (Sect. 3 B1, D10) goes.
B1_BREAKUP = ("bounce", "frag")

_B1, _F1, _B2 = LABEL_CODES["B1"], LABEL_CODES["F1"], LABEL_CODES["B2"]


def _table(labels) -> np.ndarray:
    """Lookup table over label codes -1 .. 8 (index code + 1): True for ``labels``."""
    t = np.zeros(len(LABEL_CODES) + 1, dtype=bool)
    t[[LABEL_CODES[k] + 1 for k in labels]] = True
    return t


_STICKS = _table(("S1", "S2", "S3"))
_EVENT_FRAG = _table(("S4", "F1", "F2", "F3"))
_NEEDS = _table(("S4", "B2", "F2", "F3"))


def needs_products(label) -> np.ndarray:
    """True where the outcome ``label`` (codes, -1 = none) needs its products for the mass weights."""
    return _NEEDS[np.asarray(label, dtype=np.intp) + 1]


@dataclass(frozen=True)
class BranchProducts:
    """What the mass weights need of one outcome branch (1-D arrays over the pairs).

    Attributes
    ----------
    e : ndarray
        ``-target_mass_change / m_p``: the target's loss in units of the projectile mass.
    consumed : ndarray of bool
        True where the projectile does not survive as a body (its product slot is empty).
    frag_fraction : ndarray
        ``frag_mass / (m_p + m_t)``: the share of the pair's mass put into fragments.
    """

    e: np.ndarray
    consumed: np.ndarray
    frag_fraction: np.ndarray


def branch_products(products, mp, mt) -> BranchProducts:
    """:class:`BranchProducts` of a :class:`dustmap.Products` branch of collisions (mp, mt)."""
    mass = np.asarray(products.mass)
    return BranchProducts(
        e=-np.asarray(products.target_mass_change) / mp,
        consumed=mass[..., 1] == 0,
        frag_fraction=np.asarray(products.frag_mass) / (mp + mt),
    )


def _erosion_weights(b: BranchProducts, sel, X: float):
    """(stick, frag) of erosion pairs ``sel`` that match the target's change -e m_p (D24)."""
    e = b.e[sel]
    consumed = b.consumed[sel]
    stick = np.zeros(e.shape)
    frag = np.zeros(e.shape)
    ec = np.clip(e, -1.0, X)
    stick[consumed] = (X - ec[consumed]) / (1.0 + X)
    frag[consumed] = (1.0 + ec[consumed]) / (1.0 + X)
    if X > 0:  # a surviving projectile: DustPy can only erode, the rest bounces
        frag[~consumed] = np.clip(e[~consumed], 0.0, X) / X
    return stick, frag


def branch_weights(label, erosion, X: float, weighting: str = "mass", b1_breakup: str = "bounce",
                   p_breakup: float = 0.0, products: BranchProducts | None = None):
    """(p_stick, p_frag) of one outcome branch, arrays over the pairs (the table of docs/dustpy.md).

    Parameters
    ----------
    label : int8 ndarray
        Outcome codes into :data:`dustmap.LABELS` (< 0: no such branch, weights 0).
    erosion : bool ndarray
        True where DustPy's frag channel of the pair is erosion, False where
        it is full fragmentation.
    X : float
        DustPy's ``excavatedMass``.
    weighting : {"mass", "event"}
    b1_breakup : {"bounce", "frag"}
        ``"frag"`` sends the breakup part ``p_breakup`` of B1 to p_frag.
    p_breakup : float
        B1's breakup probability (``Classification.p_frag``).
    products : BranchProducts, optional
        Needed for ``weighting="mass"`` where ``label`` is S4, B2, F2 or F3.

    Returns
    -------
    stick, frag : ndarray
        In [0, 1], ``stick + frag <= 1`` (the rest bounces).
    """
    label = np.asarray(label)
    code = label.astype(np.intp) + 1
    erosion = np.asarray(erosion, dtype=bool)
    stick = _STICKS[code].astype(float)
    frag = np.zeros(label.shape)
    if b1_breakup == "frag":
        frag[label == _B1] = p_breakup
    if weighting == "event":
        frag[_EVENT_FRAG[code]] = 1.0
        return stick, frag
    frag[label == _F1] = 1.0
    need = _NEEDS[code]
    if not need.any():
        return stick, frag
    if products is None:
        raise ValueError("weighting='mass' needs the products of the S4, B2, F2 and F3 branches")
    sel = need & erosion
    stick[sel], frag[sel] = _erosion_weights(products, sel, X)
    full = need & ~erosion
    w = np.clip(products.frag_fraction[full], 0.0, 1.0)
    # B2 in a full-fragmentation pair (only where DustPy's split differs from r_m): nothing to match, bounce
    is_b2 = label[full] == _B2
    stick[full] = np.where(is_b2, 0.0, 1.0 - w)
    frag[full] = np.where(is_b2, 0.0, w)
    return stick, frag


def combine(p_label, has_alt, first: tuple, second: tuple):
    """p_stick, p_frag of a pair from its two branches: ``p_label * first + (1 - p_label) * second``."""
    q = np.where(has_alt, 1.0 - p_label, 0.0)
    return p_label * first[0] + q * second[0], p_label * first[1] + q * second[1]


def clipped(products: BranchProducts, label, erosion, X: float) -> np.ndarray:
    """True where an erosion pair's outcome removes more than X m_p from the target (DustPy's limit)."""
    need = needs_products(label) & np.asarray(erosion, dtype=bool)
    return need & (products.e > X)

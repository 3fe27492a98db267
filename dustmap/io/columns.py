"""The columns of a batch result: one definition for CSV and .npz, for ``classify`` and ``outcome``.

A chunk's result is a list of :class:`Column`: float64 values, booleans, or
small integer codes with a *legend* (the names; code -1, "none", is the
legend's last entry ""), so that a CSV writer prints names and an .npz writer
stores the codes and the legend (``names = d["label_legend"][d["label"]]``).

Order of the outcomes in a row: as in the JSON records, the more probable
outcome first (``label``, ``probability``), its alternative second
(``alt_label``, ``alt_probability``); for ``outcome`` the products of each are
``label_*`` and ``alt_*``, and those of the B1 breakup variant ``breakup_*``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.classify import in_model_domain
from ..model.collision_types import TYPES
from ..model.outcomes import GROWTH, LABEL_CODES, LABELS
from ..model.products import PRODUCT_FIELDS as _PRODUCTS  # mass, phi (3 slots each), then the scalar fields

__all__ = [
    "Column",
    "INPUT_COLUMNS",
    "CLASSIFY_COLUMNS",
    "PRODUCT_FIELDS",
    "OUTCOME_COLUMNS",
    "SUPPORT_COLUMNS",
    "support_columns",
    "LEGENDS",
    "classify_columns",
    "outcome_columns",
]

#: The echoed input (left out with ``--no-echo``).
INPUT_COLUMNS: tuple[str, ...] = ("m1", "m2", "v", "phi1", "phi2")
#: Columns of ``dustmap classify --input`` (after the input columns).
CLASSIFY_COLUMNS: tuple[str, ...] = (
    "type",
    "label",
    "probability",
    "alt_label",
    "alt_probability",
    "growth",
    "alt_growth",
    "p_breakup",
    "first_is_projectile",
    "in_model_domain",
)
#: Product columns of one outcome branch (prefix ``label_``, ``alt_`` or ``breakup_``):
#: the three aggregate slots (target or merged body, projectile, second half of a broken body),
#: the fragment population, and the transferred / eroded mass and the target's mass change.
PRODUCT_FIELDS: tuple[str, ...] = tuple(
    f"{name}_{slot}" for name in _PRODUCTS[:2] for slot in ("target", "projectile", "half")
) + _PRODUCTS[2:]
#: Columns of ``dustmap outcome --input`` (after the input columns).
OUTCOME_COLUMNS: tuple[str, ...] = CLASSIFY_COLUMNS + tuple(
    f"{b}_{f}" for b in ("label", "alt", "breakup") for f in PRODUCT_FIELDS
)
#: Columns added by ``--support``: the nearest Table 1 experiment of the collision's panel
#: (0: the panel has none) and the distance to it in dex (inf without one), :mod:`dustmap.maps.support`.
SUPPORT_COLUMNS: tuple[str, ...] = ("support_experiment", "support_distance_dex")
#: legend of each code column (code -1 is the last entry, "").
LEGENDS: dict[str, tuple[str, ...]] = {
    "type": TYPES + ("",),
    "label": LABELS + ("",),
    "alt_label": LABELS + ("",),
    "growth": GROWTH + ("",),
    "alt_growth": GROWTH + ("",),
}


@dataclass(frozen=True)
class Column:
    """One output column of a chunk: ``values`` (float64, bool or int8 codes) and, for codes, the ``legend``."""

    name: str
    values: np.ndarray
    legend: tuple[str, ...] | None = None


def _ordered(c):
    """Label/alt codes, probabilities and growth with the more probable outcome first (as the JSON records).

    Swapped rows and rows with an alternative are few: they are changed by index, not with ``np.where``
    over the chunk (whose branch per element is slow on mixed masks).  A row is swapped where its
    alternative is more probable, ``1 - p > p``, which for every float64 ``p`` (rounding included) is
    ``p < 0.5``: one comparison instead of a subtraction and a comparison.
    """
    lab, alt = np.ravel(c.label).astype(np.int8), np.ravel(c.alt_label).astype(np.int8)  # copies
    g, ag = np.ravel(c.growth).astype(np.int8), np.ravel(c.alt_growth).astype(np.int8)
    p = np.ravel(c.p_label).astype(float)
    swap = alt >= 0
    swap &= p < 0.5
    i = np.flatnonzero(swap)
    if i.size:
        lab[i], alt[i] = alt[i], lab[i]
        g[i], ag[i] = ag[i], g[i]
        p[i] = 1.0 - p[i]
    has_alt = alt >= 0
    has_alt &= p < 1.0
    none = np.negative((~has_alt).view(np.int8))  # -1 where there is no alternative, else 0
    alt |= none  # code -1 (none)
    ag |= none
    return swap, lab, alt, p, has_alt, g, ag


def _select(mask: np.ndarray, values: np.ndarray) -> np.ndarray:
    """``np.where(mask, values, 0.0)`` for float64 ``values``, bit for bit: the values' bits ANDed with all-ones
    or all-zeros words (a cast, a negation and an AND; no branch per element, whatever the mask's density)."""
    bits = mask.view(np.uint8).astype(np.int64)  # 1 or 0
    np.negative(bits, out=bits)  # -1 (all ones) or 0
    bits &= values.view(np.int64)
    return bits.view(np.float64)


def _breakup_probabilities(lab, alt, p, has_alt, p_frag):
    """``(alt_probability, p_breakup)`` of the ordered codes (:func:`_ordered`), as float64 columns.

    ``alt_probability`` is ``1 - p`` where there is an alternative, else 0; ``p_breakup`` is
    ``(p [label B1] + (1 - p) [alternative B1]) * p_frag``.  The rows with an alternative are few: masked
    ufuncs on zeroed arrays (``alt`` is -1, never B1, where there is none, so its mask needs no ``has_alt``);
    a B1 label is common: :func:`_select`.
    """
    alt_p = np.zeros(p.shape)
    np.subtract(1.0, p, out=alt_p, where=has_alt)
    b1 = LABEL_CODES["B1"]
    p_b1 = _select(lab == b1, p)
    np.add(p_b1, alt_p, out=p_b1, where=alt == b1)
    p_b1 *= p_frag
    return alt_p, p_b1


def classify_columns(chunk, c, echo: bool = True) -> list[Column]:
    """The columns of ``dustmap classify --input`` for a classified chunk (``echo``: with the input columns)."""
    _, lab, alt, p, has_alt, g, ag = _ordered(c)
    alt_p, p_breakup = _breakup_probabilities(lab, alt, p, has_alt, c.p_frag)
    cols = [Column(k, a) for k, a in zip(INPUT_COLUMNS, chunk.arrays)] if echo else []
    cols += [
        Column("type", np.ravel(c.ctype).astype(np.int8, copy=False), LEGENDS["type"]),
        Column("label", lab, LEGENDS["label"]),
        Column("probability", p),
        Column("alt_label", alt, LEGENDS["alt_label"]),
        Column("alt_probability", alt_p),
        Column("growth", g, LEGENDS["growth"]),
        Column("alt_growth", ag, LEGENDS["alt_growth"]),
        Column("p_breakup", p_breakup),
        Column("first_is_projectile", np.ravel(c.first_is_projectile).astype(bool, copy=False)),
        Column("in_model_domain", np.ravel(in_model_domain(c.mp, c.mt, c.v, ordered=True))),
    ]
    return cols


def support_columns(c) -> list[Column]:
    """The ``--support`` columns of a classified chunk."""
    from ..maps.support import support

    s = support(np.ravel(c.ctype), np.ravel(c.mp), np.ravel(c.v))
    return [Column("support_experiment", np.ravel(s.experiment).astype(float)), Column("support_distance_dex", np.ravel(s.distance_dex))]


def _product_columns(prefix: str, prod) -> list[Column]:
    """The PRODUCT_FIELDS of one branch ``prod`` (mass/phi as (n, 3), the rest (n,))."""
    mass, phi = prod.mass, prod.phi
    vals = [mass[:, 0], mass[:, 1], mass[:, 2], phi[:, 0], phi[:, 1], phi[:, 2]]
    vals += [getattr(prod, f) for f in PRODUCT_FIELDS[6:]]
    return [Column(f"{prefix}_{f}", np.ascontiguousarray(v, dtype=float)) for f, v in zip(PRODUCT_FIELDS, vals)]


def outcome_columns(chunk, o, echo: bool = True) -> list[Column]:
    """The columns of ``dustmap outcome --input``: the classify columns plus the products of every branch.

    Where the alternative is the more probable outcome it is listed first, so
    ``label_*`` are then the products of ``o.alternative`` and ``alt_*`` those
    of ``o.primary``.
    """
    c = o.classification
    swap = _ordered(c)[0]
    first = _merge_branches(o.primary, o.alternative, swap)
    second = _merge_branches(o.alternative, o.primary, swap)
    breakup = _merge_branches(o.breakup, o.breakup, np.zeros_like(swap))
    cols = classify_columns(chunk, c, echo)
    return cols + _product_columns("label", first) + _product_columns("alt", second) + _product_columns("breakup", breakup)


def _merge_branches(a, b, take_b):
    """A Products-like namespace: branch ``a``, with branch ``b`` where ``take_b``."""
    from types import SimpleNamespace

    t = np.asarray(take_b)
    fields = {}
    for f in ("mass", "phi"):
        fields[f] = np.where(t[:, None], getattr(b, f).reshape(-1, 3), getattr(a, f).reshape(-1, 3))
    for f in PRODUCT_FIELDS[6:]:
        fields[f] = np.where(t, np.ravel(getattr(b, f)), np.ravel(getattr(a, f)))
    return SimpleNamespace(**fields)

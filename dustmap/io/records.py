"""JSON records of classifications and outcomes (presentation only, no physics).

Pure functions that turn a :class:`~dustmap.Classification` or an
:class:`~dustmap.Outcome` into JSON-able dicts, one per collision of a
1-D result (the command line classifies 1-D arrays); the rich tables of the
command line are :mod:`dustmap.io.tables`.

The JSON layout is a contract (see ``docs/cli.md``): keys may be added, never
renamed.  Per collision::

    {"type": "pC", "v": ..., "first_is_projectile": true,
     "input": {"m1": ..., "m2": ..., "v": ..., "phi1": ..., "phi2": ...},
     "projectile": {"body": 1, "mass": ..., "phi": ...},
     "target": {"body": 2, "mass": ..., "phi": ...},
     "in_model_domain": true,
     # single-collision records only (docs/maps.md Sect. 9):
     "support": {"panel": "pC", "experiment": 17, "distance_dex": 0.0},
     "outcomes": [{"label": "S4", "probability": 1.0, "growth": "green",
                   "variant": null, "description": "...",
                   # outcome records only:
                   "equations": [...], "mass_transferred": ..., "mass_eroded": ...,
                   "target_mass_change": ...,
                   "products": [{"kind": "aggregate", "role": "target", "mass": ..., "phi": ...},
                                {"kind": "fragments", "mass": ..., "largest": ...,
                                 "index": ..., "kappa": ..., "phi": ...}]}]}
"""

from __future__ import annotations

from typing import Any, Iterable

from ..model.classify import in_model_domain
from ..model.collision_types import TYPES
from ..model.outcomes import DESCRIPTIONS, LABELS, equations

__all__ = [
    "classification_record",
    "classification_records",
    "outcome_entries",
    "outcome_record",
    "products_list",
]


# ---------------------------------------------------------------------------
# records
# ---------------------------------------------------------------------------
def _f(x) -> float:
    return float(x)


def _base_record(c, i: int, echo: bool = True) -> dict[str, Any]:
    """Everything of collision ``i`` of a (1-D) Classification except the outcomes.

    ``echo=False`` leaves out the collision itself (``v``, ``input``,
    ``projectile``, ``target``; ``--no-echo``).
    """
    first = bool(c.first_is_projectile[i])
    mp, mt = _f(c.mp[i]), _f(c.mt[i])
    phip, phit = _f(c.phip[i]), _f(c.phit[i])
    v = _f(c.v[i])
    m1, m2, phi1, phi2 = (mp, mt, phip, phit) if first else (mt, mp, phit, phip)
    if not echo:
        return {
            "type": TYPES[int(c.ctype[i])],
            "first_is_projectile": first,
            "in_model_domain": bool(in_model_domain(mp, mt, v)),
        }
    return {
        "type": TYPES[int(c.ctype[i])],
        "v": v,
        "first_is_projectile": first,
        "input": {"m1": m1, "m2": m2, "v": v, "phi1": phi1, "phi2": phi2},
        "projectile": {"body": 1 if first else 2, "mass": mp, "phi": phip},
        "target": {"body": 2 if first else 1, "mass": mt, "phi": phit},
        "in_model_domain": bool(in_model_domain(mp, mt, v)),
    }


def _with(meta: dict | None, row: int | None, rec: dict[str, Any]) -> dict[str, Any]:
    """The record with the output's meta keys (schema, dustmap, params) and the row number first."""
    head = dict(meta) if meta else {}
    if row is not None:
        head["row"] = row
    return {**head, **rec} if head else rec


def outcome_entries(c, i: int) -> list[dict[str, Any]]:
    """The ``outcomes`` list of collision ``i``: :meth:`~dustmap.Classification.outcomes` with descriptions."""
    return [_entry(o, c, i) for o in c.outcomes(i)]


def _support(c, i: int) -> dict[str, Any]:
    """Distance to the nearest Table 1 box of the collision's panel (:mod:`dustmap.maps.support`, loaded lazily)."""
    from ..maps.support import support_record

    return support_record(TYPES[int(c.ctype[i])], _f(c.mp[i]), _f(c.v[i]))


def _add_support(rec: dict[str, Any], c, i: int, support: bool | None, row: int | None) -> None:
    """The ``"support"`` entry: by default in a single-collision record (no row), not in batch records."""
    if support or (support is None and row is None):
        rec["support"] = _support(c, i)


def classification_record(
    c, i: int = 0, meta: dict | None = None, row: int | None = None, echo: bool = True, support: bool | None = None
) -> dict[str, Any]:
    """JSON-able dict of collision ``i`` of a 1-D :class:`~dustmap.Classification` (no products).

    ``meta`` (:func:`dustmap.io.meta.meta`) and ``row`` lead the record when given.
    ``support`` adds the distance to the nearest experiment box
    (:func:`dustmap.maps.support.support`); default: only when ``row`` is None
    (a single collision; batch outputs get it as columns).
    """
    rec = _base_record(c, i, echo)
    _add_support(rec, c, i, support, row)
    rec["outcomes"] = outcome_entries(c, i)
    return _with(meta, row, rec)


def _entry(o: dict, c, i: int) -> dict[str, Any]:
    """An outcome entry of ``Classification.outcomes`` plus its description (and, for
    the B1 breakup variant, ``"breaks"``: the body that breaks)."""
    e = {**o, "description": DESCRIPTIONS[o["label"]]}
    if o["label"] == "S4" and o["growth"] == "yellow":  # pc above the Eq. F3_mass_trans cut-off (D17)
        e["description"] = "fragmentation of the projectile without mass transfer (target mass conserved)"
    if o["variant"] == "breakup":
        e["breaks"] = "target" if bool(c.breakup_is_target[i]) else "projectile"
    return e


def classification_records(
    c, start_row: int | None = None, meta: dict | None = None, echo: bool = True, support: bool = False
) -> Iterable[dict[str, Any]]:
    """Records of every collision of a 1-D Classification; ``start_row`` adds a 1-based ``"row"`` key.

    Batch records: no ``"support"`` entry (the batch outputs add it as columns).
    """
    for i in range(len(c)):
        yield classification_record(c, i, meta, None if start_row is None else start_row + i, echo, support=support)


def products_list(prod, i: int, label: str, variant: str | None, breakup_is_target: bool) -> list[dict[str, Any]]:
    """Product bodies of one outcome branch of collision ``i`` (bodies of mass 0 omitted).

    Aggregates come first in slot order (0 target / merged body, 1 projectile,
    2 second half of the body broken in a B1 breakup), then the fragment
    population if it holds mass.
    """
    merged = label in ("S1", "S2", "S3")
    half = "target" if breakup_is_target else "projectile"
    roles = ["merged" if merged else "target", "projectile", f"{half}_half"]
    if variant == "breakup":
        roles[0 if breakup_is_target else 1] = f"{half}_half"
    out: list[dict[str, Any]] = []
    for slot in range(3):
        m = _f(prod.mass[i, slot])
        if m > 0:
            out.append({"kind": "aggregate", "role": roles[slot], "mass": m, "phi": _f(prod.phi[i, slot])})
    fm = _f(prod.frag_mass[i])
    if fm > 0:
        out.append(
            {
                "kind": "fragments",
                "mass": fm,
                "largest": _f(prod.frag_largest[i]),
                "index": float(prod.frag_index),
                "kappa": float(prod.frag_kappa),
                "phi": _f(prod.frag_phi[i]),
            }
        )
    return out


def outcome_record(
    o, params, i: int = 0, meta: dict | None = None, row: int | None = None, echo: bool = True, support: bool | None = None
) -> dict[str, Any]:
    """JSON-able dict of collision ``i`` of a 1-D :class:`~dustmap.Outcome`, with products and equations.

    ``support`` as :func:`classification_record`.
    """
    c = o.classification
    rec = _base_record(c, i, echo)
    _add_support(rec, c, i, support, row)
    primary_label = LABELS[int(c.label[i])]
    brk_target = bool(c.breakup_is_target[i])
    outs = []
    for entry in c.outcomes(i):
        label, variant = entry["label"], entry["variant"]
        if variant == "breakup":
            prod = o.breakup
        elif label == primary_label:
            prod = o.primary
        else:
            prod = o.alternative
        outs.append(
            {
                **_entry(entry, c, i),
                "equations": equations(label, rec["type"], _f(c.mp[i]), _f(c.v[i]), params, variant),
                "mass_transferred": _f(prod.mass_transferred[i]),
                "mass_eroded": _f(prod.mass_eroded[i]),
                "target_mass_change": _f(prod.target_mass_change[i]),
                "products": products_list(prod, i, label, variant, brk_target),
            }
        )
    rec["outcomes"] = outs
    return _with(meta, row, rec)

"""JSON text of many outcome records at once: the batch path of ``dustmap outcome --jsonl`` (and ``.json``).

Produces exactly the text of ``json.dumps(outcome_record(...))`` of
:mod:`dustmap.io.records` (tested byte for byte).  Everything before the
``outcomes`` list is a classification record's and is built column-wise by
:func:`dustmap.io.jsonlines.classification_jsonl`; each row's ``outcomes``
list (with equations and products, whose numbers differ from row to row) is
assembled here from pre-encoded key texts and ``repr`` of the numbers, which
is what :mod:`json` writes for a float, without building the dicts.
"""

from __future__ import annotations

import json

import numpy as np

from ..model.collision_types import TYPES
from ..model.outcomes import LABELS, equations
from .jsonlines import _POST, _PRE, _Cols, _entries, classification_jsonl

__all__ = ["outcome_jsonl"]

_MERGED = {"S1", "S2", "S3"}
#: entry kind (jsonlines._entries) -> (label code, label, variant): label * 3 + growth, then 27 + breakup_is_target
_KIND = [(k // 3, LABELS[k // 3], None) for k in range(27)] + [(LABELS.index("B1"), "B1", "breakup")] * 2
#: the text after the probability up to the equations, without the entry's closing brace
_AFTER = [post[:-1] + b', "equations": ' for post in _POST]
_EQUATIONS: dict[tuple, bytes] = {}


def outcome_jsonl(o, params, start_row: int | None = None, meta_text: str | None = None, echo: bool = True,
                  support: bool = False, sep: bytes = b"\n") -> list:
    """The records of a 1-D Outcome ``o`` as ASCII text, in passes: as
    :func:`~dustmap.io.jsonlines.classification_jsonl` returns them."""
    return classification_jsonl(o.classification, start_row, meta_text, echo, support, sep,
                                outcome_lists=lambda lo, hi: outcome_lists(o, params, lo, hi))


def _branch_columns(prod, lo: int, hi: int) -> tuple:
    """The numbers of one branch's products for rows lo:hi, as Python lists."""
    return (
        np.asarray(prod.mass).reshape(-1, 3)[lo:hi].tolist(), np.asarray(prod.phi).reshape(-1, 3)[lo:hi].tolist(),
        *(np.ravel(getattr(prod, f))[lo:hi].tolist()
          for f in ("frag_mass", "frag_largest", "frag_phi", "mass_transferred", "mass_eroded", "target_mass_change")),
    )


def outcome_lists(o, params, lo: int, hi: int) -> list[bytes]:
    """The ``outcomes`` texts of rows ``lo:hi`` of a 1-D Outcome (each ``json.dumps`` of the records' list)."""
    c = o.classification
    cols = _Cols(c, lo, hi)
    kind, prob = _entries(cols)
    kinds, probs = kind.tolist(), prob.tolist()
    ctype, mp, v = cols.ctype.tolist(), cols.mp.tolist(), cols.v.tolist()
    brk = cols.breakup_is_target.tolist()
    primary_label = cols.label.tolist()
    # the products of entry j: 0 the first-listed outcome, 1 and 3 the breakup variant, 2 the alternative
    primary, breakup, alternative = (_branch_columns(b, lo, hi) for b in (o.primary, o.breakup, o.alternative))
    index, kappa = repr(float(o.primary.frag_index)).encode(), repr(float(o.primary.frag_kappa)).encode()
    out = []
    for r in range(hi - lo):
        pr, kr = probs[r], kinds[r]
        entries = []
        for j in sorted((j for j in range(4) if pr[j] > 0), key=lambda j: -pr[j]):
            k = kr[j]
            code, label, variant = _KIND[k]
            cols_j = breakup if variant == "breakup" else (primary if code == primary_label[r] else alternative)
            entries.append(_entry(k, pr[j], label, variant, cols_j, r, bool(brk[r]),
                                  _equations(label, TYPES[ctype[r]], mp[r], v[r], params, variant), index, kappa))
        out.append(b"[" + b", ".join(entries) + b"]")
    return out


def _equations(label, ctype, mp, v, params, variant) -> bytes:
    eqs = tuple(equations(label, ctype, mp, v, params, variant))
    text = _EQUATIONS.get(eqs)
    if text is None:
        text = _EQUATIONS[eqs] = json.dumps(list(eqs)).encode("ascii")
    return text


def _entry(k, p, label, variant, cols, r, brk_target, eqs, index, kappa) -> bytes:
    """One entry of an outcomes list, as :func:`dustmap.io.records.outcome_record` writes it."""
    mass, phi, fm, fl, fphi, m_tr, m_er, dm = cols
    half = "target" if brk_target else "projectile"
    roles = ["merged" if label in _MERGED else "target", "projectile", f"{half}_half"]
    if variant == "breakup":
        roles[0 if brk_target else 1] = f"{half}_half"
    bodies = [
        b'{"kind": "aggregate", "role": "%s", "mass": %s, "phi": %s}' % (roles[s].encode(), _r(mass[r][s]), _r(phi[r][s]))
        for s in range(3) if mass[r][s] > 0
    ]
    if fm[r] > 0:
        bodies.append(b'{"kind": "fragments", "mass": %s, "largest": %s, "index": %s, "kappa": %s, "phi": %s}'
                      % (_r(fm[r]), _r(fl[r]), index, kappa, _r(fphi[r])))
    return b"".join((
        _PRE[k], _r(p), _AFTER[k], eqs, b', "mass_transferred": ', _r(m_tr[r]), b', "mass_eroded": ', _r(m_er[r]),
        b', "target_mass_change": ', _r(dm[r]), b', "products": [', b", ".join(bodies), b"]}",
    ))


def _r(x: float) -> bytes:
    return float.__repr__(x).encode("ascii")

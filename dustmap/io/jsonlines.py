"""JSON text of many classification records at once: the batch path of ``dustmap classify --jsonl``.

Produces exactly the text of ``json.dumps(record)`` for the records of
:mod:`dustmap.io.records` (tested byte for byte), but column-wise: the
numbers are formatted with :mod:`dustmap.io.textfmt`, and the ``outcomes``
list, which depends only on the label codes, the probability and the breaking
body, is rendered once per distinct combination with the record code itself.
"""

from __future__ import annotations

import json

import numpy as np

from ..model.classify import in_model_domain
from ..model.collision_types import TYPES
from .records import outcome_entries
from .textfmt import bool_texts, code_texts, float_texts, int_texts

__all__ = ["classification_lines"]


def _outcome_texts(c) -> list[str]:
    """The JSON text of each row's ``outcomes`` list, rendered once per distinct combination."""
    lab, alt = np.ravel(c.label).astype(np.int64), np.ravel(c.alt_label).astype(np.int64)
    g, ag = np.ravel(c.growth).astype(np.int64), np.ravel(c.alt_growth).astype(np.int64)
    brk = np.ravel(c.breakup_is_target).astype(np.int64)
    ctype = np.ravel(c.ctype).astype(np.int64)
    p_u, p_inv = np.unique(np.ravel(c.p_label), return_inverse=True)
    key = ((((lab + 1) * 16 + (alt + 1)) * 4 + (g + 1)) * 4 + (ag + 1)) * 2 + brk
    key = (key * 8 + ctype) * p_u.size + p_inv.ravel()
    u, first, inv = np.unique(key, return_index=True, return_inverse=True)
    texts = [json.dumps(outcome_entries(c, int(i)), allow_nan=False) for i in first]
    return np.array(texts, dtype=object)[inv.ravel()].tolist()


def support_texts(c) -> list[str]:
    """The JSON text of each row's ``"support"`` entry (as :func:`dustmap.maps.support.support_record`)."""
    from ..maps.support import support

    s = support(np.ravel(c.ctype), np.ravel(c.mp), np.ravel(c.v))
    panel = code_texts(np.ravel(c.ctype), tuple(f'{{"panel": "{t}", ' for t in TYPES))
    found = np.ravel(s.experiment) > 0
    exp = np.where(found, np.array(int_texts(np.ravel(s.experiment)), dtype=object), "null").tolist()
    dist = np.where(found, np.array(float_texts(np.where(found, np.ravel(s.distance_dex), 0.0)), dtype=object), "null").tolist()
    return ["".join(t) for t in zip(panel, ['"experiment": '] * len(exp), exp, [', "distance_dex": '] * len(exp), dist, ["}"] * len(exp))]


def classification_lines(
    c, start_row: int | None = None, meta_text: str | None = None, echo: bool = True, support: bool = False
) -> list[str]:
    """One JSON object per collision of a 1-D Classification ``c`` (without newlines).

    Parameters
    ----------
    start_row : int, optional
        1-based row number of the first collision (adds ``"row"``).
    meta_text : str, optional
        Compact JSON of the output's meta mapping (:func:`dustmap.io.meta.meta_json`);
        its keys lead every record.
    echo : bool
        False leaves out the echoed collision (``v``, ``input``,
        ``projectile``, ``target``): ``dustmap classify --no-echo``.
    support : bool
        Add the ``"support"`` entry (``--support``).
    """
    n = int(np.size(c.ctype))
    cols = []
    head = "{" + (meta_text[1:-1] + ", " if meta_text else "")
    if start_row is not None:
        cols += [[head + '"row": '] * n, int_texts(np.arange(start_row, start_row + n)), [', "type": '] * n]
    else:
        cols += [[head + '"type": '] * n]
    cols.append(code_texts(np.ravel(c.ctype), tuple(f'"{t}"' for t in TYPES)))
    first = np.ravel(c.first_is_projectile).astype(bool)
    if echo:
        cols += _echo(c, first)
    else:
        cols += [[', "first_is_projectile": '] * n, bool_texts(first)]
    cols += [[', "in_model_domain": '] * n, bool_texts(np.ravel(in_model_domain(c.mp, c.mt, c.v)))]
    if support:  # where the records put it: before the outcomes
        cols += [[', "support": '] * n, support_texts(c)]
    cols += [[', "outcomes": '] * n, _outcome_texts(c), ["}"] * n]
    return list(map("".join, zip(*cols)))


def _echo(c, first: np.ndarray) -> list[list[str]]:
    """The text columns of ``v``, ``first_is_projectile``, ``input``, ``projectile`` and ``target``."""
    n = first.size
    mp, mt, fp, ft, v = (np.array(float_texts(np.ravel(x)), dtype=object) for x in (c.mp, c.mt, c.phip, c.phit, c.v))
    m1, m2 = np.where(first, mp, mt).tolist(), np.where(first, mt, mp).tolist()
    f1, f2 = np.where(first, fp, ft).tolist(), np.where(first, ft, fp).tolist()
    v = v.tolist()
    bp = np.where(first, "1", "2").tolist()
    bt = np.where(first, "2", "1").tolist()

    def lit(s):
        return [s] * n

    return [
        lit(', "v": '), v, lit(', "first_is_projectile": '), bool_texts(first),
        lit(', "input": {"m1": '), m1, lit(', "m2": '), m2, lit(', "v": '), v, lit(', "phi1": '), f1, lit(', "phi2": '), f2,
        lit('}, "projectile": {"body": '), bp, lit(', "mass": '), mp.tolist(), lit(', "phi": '), fp.tolist(),
        lit('}, "target": {"body": '), bt, lit(', "mass": '), mt.tolist(), lit(', "phi": '), ft.tolist(), lit("}"),
    ]

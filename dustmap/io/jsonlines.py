"""JSON text of many classification records at once: the batch path of ``dustmap classify --jsonl``.

Produces exactly the text of ``json.dumps(record)`` for the records of
:mod:`dustmap.io.records` (tested byte for byte), column-wise and without a
Python loop over the rows: numbers, names and booleans are cells of
:mod:`dustmap.io.textrows` (floats by :mod:`dustmap.io.floatfmt`), joined
into rows.  The leading meta keys, the same in every record, are put in
after each newline (one ``bytes.replace``); the ``outcomes`` list is one of a
few texts per pass (its probabilities are mostly 1.0; the other rows' texts
are written one by one), its first :data:`HEAD_BYTES` bytes a cell and the
rest, where there is more, spliced in (:func:`dustmap.io.textrows.splice`).
"""

from __future__ import annotations

import json

import numpy as np

from ..model.classify import in_model_domain
from ..model.collision_types import TYPES
from ..model.draw import branch_probabilities
from ..model.outcomes import DESCRIPTIONS, GROWTH, LABELS
from .floatfmt import float_cells, int_cells, used_bytes
from .textrows import ROWS_PER_PASS, code_cell, join_rows, splice, table_cell

__all__ = ["classification_lines", "classification_jsonl"]

#: Bytes of an outcomes list written as a cell; a longer one's rest is spliced in.
HEAD_BYTES = 128
_B1 = LABELS.index("B1")
_S4 = LABELS.index("S4")
_YELLOW = GROWTH.index("yellow")
_TYPES = tuple(f'"{t}"' for t in TYPES)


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
    passes = classification_jsonl(c, start_row, meta_text, echo, support)
    return b"\n".join(head + body for head, body in passes).decode("ascii").split("\n")


def classification_jsonl(
    c, start_row: int | None = None, meta_text: str | None = None, echo: bool = True, support: bool = False,
    sep: bytes = b"\n", outcome_lists=None,
) -> list[tuple[bytes, memoryview]]:
    """The records of :func:`classification_lines` as ASCII text, a few thousand at a time.

    ``outcome_lists``, a function of ``(lo, hi)`` giving the ``outcomes`` lists of rows
    ``lo:hi`` as ``(cells, tails)`` (the cells of every row, holding :data:`~dustmap.io.textrows.MARK` where a
    tail goes, and the tails in row order: :func:`~dustmap.io.textrows.splice`), replaces the
    classification's own lists (the outcome records of :mod:`dustmap.io.outcomelines`).

    Returns
    -------
    list of (bytes, memoryview)
        Per pass, ``head + body``: its records joined by ``sep`` (none after the last).
    """
    n = int(np.size(c.ctype))
    head = "{" + (meta_text[1:-1] + ", " if meta_text else "") + ('"row": ' if start_row is not None else '"type": ')
    head = head.encode("ascii")
    passes = []
    for lo in range(0, n, ROWS_PER_PASS):
        hi = min(lo + ROWS_PER_PASS, n)
        cols = _Cols(c, lo, hi)
        cells, tails = _outcomes(cols) if outcome_lists is None else outcome_lists(lo, hi)
        rows = join_rows(_row_cells(cols, None if start_row is None else start_row + lo, echo, support, cells), hi - lo)
        text = splice(bytes(rows), tails).replace(b"\n", sep + head)  # the next record's head after each
        passes.append((head, memoryview(text)[: len(text) - len(sep) - len(head)]))
    return passes


class _Cols:
    """Rows ``lo:hi`` of the arrays of a Classification that the records use."""

    _NAMES = ("ctype", "mp", "mt", "phip", "phit", "v", "first_is_projectile", "label", "alt_label", "p_label",
              "growth", "alt_growth", "breakup_is_target")

    def __init__(self, c, lo: int, hi: int):
        for name in self._NAMES:
            setattr(self, name, np.ravel(getattr(c, name))[lo:hi])
        self.p_frag = float(c.p_frag)
        self.n = hi - lo


def _row_cells(c: _Cols, row0: int | None, echo: bool, support: bool, outcomes) -> list:
    """The cells of a record after its leading meta keys, with ``outcomes`` the cells of the outcomes lists."""
    first = c.first_is_projectile.astype(bool)
    cells: list = []
    if row0 is not None:
        cells += int_cells(np.arange(row0, row0 + c.n)) + [b', "type": ']
    cells.append(code_cell(c.ctype, _TYPES))
    if echo:
        cells += _echo_cells(c, first)
    else:
        cells += [b', "first_is_projectile": ', code_cell(first, ("false", "true"))]
    cells += [b', "in_model_domain": ', code_cell(in_model_domain(c.mp, c.mt, c.v, ordered=True), ("false", "true"))]
    if support:  # where the records put it: before the outcomes
        cells += [b', "support": {"panel": ', code_cell(c.ctype, _TYPES)] + _support_cells(c) + [b"}"]
    cells += [b', "outcomes": ', *outcomes, b"}\n"]
    return cells


def _echo_cells(c: _Cols, first: np.ndarray) -> list:
    """``v``, ``first_is_projectile``, ``input``, ``projectile`` and ``target``: each number formatted once."""
    mp, mt, fp, ft, v = _number_slots([c.mp, c.mt, c.phip, c.phit, c.v])
    m1, m2 = _select(first, mp, mt), _select(first, mt, mp)
    f1, f2 = _select(first, fp, ft), _select(first, ft, fp)
    return [
        b', "v": ', *v, b', "first_is_projectile": ', code_cell(first, ("false", "true")),
        b', "input": {"m1": ', *m1, b', "m2": ', *m2, b', "v": ', *v, b', "phi1": ', *f1, b', "phi2": ', *f2,
        b'}, "projectile": {"body": ', code_cell(first, ("2", "1")), b', "mass": ', *mp, b', "phi": ', *fp,
        b'}, "target": {"body": ', code_cell(first, ("1", "2")), b', "mass": ', *mt, b', "phi": ', *ft, b"}",
    ]


def _number_slots(arrays: list) -> list:
    """The float cells of each array (formatted in one call) as exactly two: the sign (one word,
    width 0 where no element is negative) and the text (:func:`~dustmap.io.floatfmt.float_cells`:
    digits, point, zeros and exponent suffix in at least three words), each as wide as that array needs."""
    m = arrays[0].size
    cells = float_cells(np.concatenate(arrays), few=False)
    if len(cells) == 1:  # no sign
        cells = [([np.zeros(m * len(arrays), dtype=np.uint64)], 0)] + cells
    words = list(cells[1][0])
    cells[1] = (words + [np.zeros_like(words[0])] * (3 - len(words)), cells[1][1])
    out = []
    for k in range(len(arrays)):
        slots = []
        for words, _ in cells:
            part = [w[k * m : (k + 1) * m] for w in words]
            slots.append((part, used_bytes(part)))
        out.append(slots)
    return out


def _select(mask: np.ndarray, a: list, b: list) -> list:
    """Cells of ``a`` where ``mask``, else of ``b`` (both from :func:`_number_slots`)."""
    return [([np.where(mask, wa, wb) for wa, wb in zip(ca[0], cb[0])], max(ca[1], cb[1])) for ca, cb in zip(a, b)]


def _support_cells(c: _Cols) -> list:
    """``"experiment": N, "distance_dex": D`` of the nearest Table 1 box (``null`` for both without one)."""
    from ..maps.support import support

    s = support(c.ctype, c.mp, c.v)
    found = np.ravel(s.experiment) > 0
    exp = _null_where(int_cells(np.ravel(s.experiment)), ~found)
    dist = _null_where(float_cells(np.where(found, np.ravel(s.distance_dex), 0.0)), ~found)
    return [b', "experiment": ', *exp, b', "distance_dex": ', *dist]


def _null_where(cells: list, mask: np.ndarray) -> list:
    """The cells with ``null`` in the rows of ``mask``."""
    if not mask.any():
        return cells
    cells = [([np.where(mask, 0, w) for w in words], width) for words, width in cells]
    words, width = cells[0]
    words[0] = np.where(mask, np.frombuffer(b"null\0\0\0\0", "<u8")[0], words[0])
    cells[0] = (words, max(width, 4))
    return cells


# ---------------------------------------------------------------------------
# the outcomes list
# ---------------------------------------------------------------------------
def _entry_texts() -> tuple[list[bytes], list[bytes]]:
    """Per entry kind, the text before and after its probability: kinds ``label * 3 + growth``
    (no variant), then 27 + ``breakup_is_target`` (the B1 breakup variant)."""
    pre, post = [], []
    for label in LABELS:
        for g, growth in enumerate(GROWTH):
            desc = DESCRIPTIONS[label]
            if label == "S4" and growth == "yellow":  # as records._entry
                desc = "fragmentation of the projectile without mass transfer (target mass conserved)"
            pre.append(json.dumps({"label": label})[:-1] + ', "probability": ')
            post.append(", " + json.dumps({"growth": growth, "variant": None, "description": desc})[1:])
    for target in (False, True):
        pre.append('{"label": "B1", "probability": ')
        breakup = {"growth": "red" if target else "yellow", "variant": "breakup", "description": DESCRIPTIONS["B1"],
                   "breaks": "target" if target else "projectile"}
        post.append(", " + json.dumps(breakup)[1:])
    return [s.encode("ascii") for s in pre], [s.encode("ascii") for s in post]


_PRE, _POST = _entry_texts()


def _entries(c: _Cols):
    """The candidate entries of every row, as :meth:`Classification.outcomes` lists them before filtering
    and sorting: kinds and probabilities, shape (n, 4) (primary, its breakup part, alternative, its breakup part)."""
    lab, alt = c.label.astype(np.int64), c.alt_label.astype(np.int64)
    brk = 27 + c.breakup_is_target.astype(np.int64)
    kind = np.stack([lab * 3 + c.growth, brk, alt * 3 + c.alt_growth, brk], axis=1)
    return kind, branch_probabilities(c)


def _outcomes(c: _Cols):
    """The outcomes lists of the rows: the cells (one) of their first :data:`HEAD_BYTES` bytes (a longer
    one's last of them :data:`~dustmap.io.textrows.MARK`) and the rest of each longer one, in row order."""
    cell = table_cell(*_outcome_codes(c), cut=True, width=HEAD_BYTES)
    return [cell[:2]], (cell[2][1] if len(cell) == 3 else [])


def _outcome_codes(c: _Cols):
    """Each row's outcomes list as a code into a list of texts: 0..80 for the lists of probability-1.0
    collisions (``kind + 27 * s``, ``s`` 0 or, for a split B1, 1 + breakup_is_target), then one per other row."""
    kind, prob = _entries(c)
    pf = c.p_frag
    split = (prob[:, 1] > 0) | ((c.label == _B1) & (pf > 0))
    code = kind[:, 0] + 27 * np.where(split, 1 + c.breakup_is_target.astype(np.int64), 0)
    plain = c.p_label == 1.0
    texts = [b""] * 81
    for k in np.unique(code[plain]).tolist():
        i = int(np.flatnonzero(plain & (code == k))[0])
        texts[k] = _outcome_text(kind[i].tolist(), prob[i].tolist())
    other = np.flatnonzero(~plain)
    code = np.where(plain, code, 0)
    code[other] = 81 + np.arange(other.size)
    texts += [_outcome_text(kind[i].tolist(), prob[i].tolist()) for i in other.tolist()]
    return code, texts


def _outcome_text(kinds: list[int], probs: list[float]) -> bytes:
    """One outcomes list: the entries of positive probability, most probable first (stable)."""
    order = sorted((j for j in range(4) if probs[j] > 0), key=lambda j: -probs[j])
    return b"[" + b", ".join(_PRE[kinds[j]] + repr(probs[j]).encode("ascii") + _POST[kinds[j]] for j in order) + b"]"

"""JSON text of many outcome records at once: the batch path of ``dustmap outcome --jsonl`` (and ``.json``).

Produces exactly the text of ``json.dumps(outcome_record(...))`` of
:mod:`dustmap.io.records` (tested byte for byte), column-wise and without a
Python loop over the rows.  Everything before the ``outcomes`` list is a
classification record's and is built by
:func:`dustmap.io.jsonlines.classification_jsonl`; the ``outcomes`` list is
built here, as cells of :mod:`dustmap.io.textrows` that go into the same rows.

An outcomes list holds up to four *entries* (the first-listed outcome, its B1
breakup part, the alternative, its breakup part: the slots of
:func:`dustmap.io.jsonlines._entries`), those of positive probability, most
probable first.  Position ``q`` of the lists is one slot per row
(:func:`_order`); an entry is a fixed sequence of pieces, each a cell over the
rows that have that position (:func:`_entry_cells`):

* texts that depend on a few codes, as a table (:func:`_text`: a constant
  where all the rows share one): the label, description and ``breaks`` by the
  entry's kind, the equations by kind, collision type and the two region
  flags they read (:func:`_equation_key`), each product body's opening (its
  role, and ``", "`` after an earlier body);
* numbers as float cells (:func:`dustmap.io.floatfmt.float_cells`, exact
  ``repr``), of the branch whose products the entry lists (:class:`_Pass`);
  a product body of mass 0 is left out, i.e. its numbers and texts are empty
  in that row (:func:`_cells_at`).

The first entry of every list is laid into the record's row; the further
entries (about one row in ten has them) are joined into texts of their own
and spliced in at a :data:`~dustmap.io.textrows.MARK` before the list's
closing bracket.
"""

from __future__ import annotations

import json

import numpy as np

from ..model.collision_types import TYPES
from ..model.outcomes import LABELS, equations
from ..model.regions import in_exp4_region, pc_exp18_mass
from .floatfmt import float_cells, used_bytes
from .jsonlines import _POST, _PRE, _Cols, _entries, classification_jsonl
from .textrows import MARK, join_rows, table_cell

__all__ = ["outcome_jsonl", "outcome_lists"]

_B1 = LABELS.index("B1")
#: Label code of an entry kind of :func:`dustmap.io.jsonlines._entries` (``label * 3 + growth``; 27, 28: B1 breakup).
_KIND_LABEL = np.array([k // 3 for k in range(27)] + [_B1, _B1])
_MERGED = np.isin(_KIND_LABEL, [LABELS.index(s) for s in ("S1", "S2", "S3")])
#: The text after the probability up to the equations, without the entry's closing brace.
_AFTER = [post[:-1] + b', "equations": ' for post in _POST]
#: Product roles, index = role code (:func:`_roles`).
_ROLES = ("merged", "target", "projectile", "target_half", "projectile_half")
#: A product aggregate's opening: code 0 none, ``1 + 2 * role + after_another``.
_HEADS = [b""] + [
    sep + b'{"kind": "aggregate", "role": "%s", "mass": ' % role.encode() for role in _ROLES for sep in (b"", b", ")
]
#: The branch whose products an entry slot lists: 0 primary, 1 breakup, 2 alternative (or primary, see _Pass).
_SLOT_BRANCH = np.array([0, 1, 2, 1])


def outcome_jsonl(o, params, start_row: int | None = None, meta_text: str | None = None, echo: bool = True,
                  support: bool = False, sep: bytes = b"\n") -> list:
    """The records of a 1-D Outcome ``o`` as ASCII text, in passes: as
    :func:`~dustmap.io.jsonlines.classification_jsonl` returns them."""
    eqs: dict = {}  # equation texts by key, shared by the passes
    return classification_jsonl(o.classification, start_row, meta_text, echo, support, sep,
                                outcome_lists=lambda lo, hi: outcome_lists(o, params, lo, hi, eqs))


def outcome_lists(o, params, lo: int, hi: int, eqs: dict | None = None) -> tuple[list, list[bytes]]:
    """The ``outcomes`` lists of rows ``lo:hi`` of a 1-D Outcome (each the text of ``json.dumps`` of the record's list).

    Parameters
    ----------
    o : Outcome
        1-D.
    params : Params
        The parameters of ``o`` (they select equation variants).
    lo, hi : int
        The rows.
    eqs : dict, optional
        Cache of equation texts (:func:`_equation_texts`), kept from pass to pass.

    Returns
    -------
    (list, list of bytes)
        The cells of the lists for every row: ``[``, the first entry, ``]`` (:data:`MARK` and
        ``]`` in the rows with further entries); and the text of those further entries
        (``", {...}"`` each), in row order.
    """
    t = _Pass(o, params, lo, hi, {} if eqs is None else eqs)
    # every row lists an entry: its branch probabilities sum to 1 (model.draw.branch_probabilities)
    cells = _entry_cells(t, np.arange(t.n), t.order[:, 0])
    more = t.count > 1
    cells = [b"[", *cells, _text(more, [b"]", MARK + b"]"])]
    return cells, _later_entries(t, np.flatnonzero(more))


class _Pass:
    """What the entries of rows ``lo:hi`` need: the classification's columns, each row's entries in
    list order, and the numbers of the product branches.

    Attributes
    ----------
    kind, prob : ndarray, shape (n, 4)
        Each slot's entry kind and probability (:func:`dustmap.io.jsonlines._entries`).
    order : ndarray, shape (n, 4)
        The slots of each row's list, in list order (positive probability, most probable first,
        ties in slot order as ``sorted`` keeps them); the first ``count`` of each row are listed.
    count : ndarray, shape (n,)
        Entries per row.
    branch : ndarray, shape (n, 4)
        Per slot, the branch of the products: 0 primary, 1 breakup, 2 alternative; the alternative
        entry lists the primary's products where its label is the first-listed one (as
        :func:`dustmap.io.records.outcome_record` picks them).
    values : dict
        Per product field, its values in the three branches, shape (3, n) (``mass``, ``phi``: (3, n, 3)).
    """

    _FIELDS = ("mass", "phi", "frag_mass", "frag_largest", "frag_phi", "mass_transferred", "mass_eroded",
               "target_mass_change")

    def __init__(self, o, params, lo: int, hi: int, eqs: dict):
        self.cols = c = _Cols(o.classification, lo, hi)
        self.n, self.params, self.eqs = hi - lo, params, eqs
        self.kind, self.prob = _entries(c)
        self.order, self.count = _order(self.prob)
        self.branch = np.broadcast_to(_SLOT_BRANCH, (self.n, 4)).copy()
        self.branch[c.alt_label == c.label, 2] = 0
        branches = (o.primary, o.breakup, o.alternative)
        self.values = {}
        for f in self._FIELDS:
            shape = (-1, 3) if f in ("mass", "phi") else (-1,)
            self.values[f] = np.stack([np.asarray(getattr(b, f)).reshape(shape)[lo:hi] for b in branches])
        self.index = repr(float(o.primary.frag_index)).encode("ascii")
        self.kappa = repr(float(o.primary.frag_kappa)).encode("ascii")
        self.light = np.asarray(pc_exp18_mass(c.mp, params), dtype=bool)
        self.exp4 = np.asarray(in_exp4_region(c.mp, c.v, params), dtype=bool)


def _order(prob: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The slots of each row in list order and the number listed (see :class:`_Pass`)."""
    listed = prob > 0
    order = np.argsort(np.where(listed, -prob, np.inf), axis=1, kind="stable")
    return order, listed.sum(axis=1)


def _entry_cells(t: _Pass, rows: np.ndarray, slot: np.ndarray) -> list:
    """The cells of one entry of each of ``rows`` (its ``slot`` per row), as
    :func:`dustmap.io.records.outcome_record` writes it (the ``{...}`` of the entry)."""
    kind = t.kind[rows, slot]
    branch = t.branch[rows, slot]
    value = {f: t.values[f][branch, rows] for f in _Pass._FIELDS}
    key, eq_texts = _equation_texts(t, rows, kind)
    mass, phi, fm = value["mass"], value["phi"], value["frag_mass"]
    aggregates = [mass[:, s] > 0 for s in range(3)]
    fragments = fm > 0
    m_tr, m_er, dm, *bodies = _number_cells(
        [(value[f], None) for f in ("mass_transferred", "mass_eroded", "target_mass_change")]
        + [(x[:, s], there) for s, there in enumerate(aggregates) for x in (mass, phi)]
        + [(value[f], fragments) for f in ("frag_mass", "frag_largest", "frag_phi")]
    )
    cells = [_text(kind, _PRE), *float_cells(t.prob[rows, slot]), _text(key, eq_texts), *m_tr,
             b', "mass_eroded": ', *m_er, b', "target_mass_change": ', *dm, b', "products": [']
    roles = _roles(kind, t.cols.breakup_is_target[rows].astype(bool))
    return cells + _products_cells(t, roles, aggregates, fragments, bodies) + [b"]}"]


def _products_cells(t: _Pass, roles: list, aggregates: list, fragments: np.ndarray, numbers: list) -> list:
    """The cells of the entries' product bodies (:func:`dustmap.io.records.products_list`): the
    aggregates of positive mass in slot order (``aggregates``: where each slot's is), then the
    fragments if they hold mass (``fragments``); ``numbers`` the cells of their numbers in that order
    (mass and phi of each aggregate; mass, largest and phi of the fragments)."""
    before = np.zeros(fragments.size, dtype=bool)  # a body written before
    cells = []
    for s, there in enumerate(aggregates):
        head = np.where(there, 1 + 2 * roles[s] + before, 0)
        cells += [_text(head, _HEADS), *numbers[2 * s], _text(there, [b"", b', "phi": ']), *numbers[2 * s + 1],
                  _text(there, [b"", b"}"])]
        before |= there
    heads = [b"", b'{"kind": "fragments", "mass": ', b', {"kind": "fragments", "mass": ']
    middle = b', "index": %s, "kappa": %s, "phi": ' % (t.index, t.kappa)
    fm, largest, phi = numbers[6:]
    return cells + [
        _text(np.where(fragments, 1 + before, 0), heads), *fm, _text(fragments, [b"", b', "largest": ']), *largest,
        _text(fragments, [b"", middle]), *phi, _text(fragments, [b"", b"}"]),
    ]


def _roles(kind: np.ndarray, target_breaks: np.ndarray) -> list:
    """The role codes (:data:`_ROLES`) of the three aggregate slots: 0 the target (the merged body
    after S1 to S3), 1 the projectile, 2 the second half of the body a B1 breakup breaks (whose
    first half takes that body's slot)."""
    breakup = kind >= 27
    half = np.where(target_breaks, 3, 4)
    return [
        np.where(breakup & target_breaks, 3, np.where(_MERGED[kind], 0, 1)),
        np.where(breakup & ~target_breaks, 4, 2),
        half,
    ]


def _equation_key(t: _Pass, rows: np.ndarray, kind: np.ndarray) -> np.ndarray:
    """What an entry's equations depend on, as one integer: its kind, the collision type and the two
    region flags that :func:`dustmap.model.outcomes.equations` reads of ``mp`` and ``v`` (the pC
    Exp 18 masses and the Exp 4 region)."""
    return ((kind * len(TYPES) + t.cols.ctype[rows]) * 2 + t.light[rows]) * 2 + t.exp4[rows]


def _equation_texts(t: _Pass, rows: np.ndarray, kind: np.ndarray) -> tuple[np.ndarray, list[bytes]]:
    """Each entry's code into texts from after its probability through ``"mass_transferred": ``,
    the equations as ``equations(...)`` gives them for the first row of each key (:func:`_equation_key`)."""
    key = _equation_key(t, rows, kind)
    keys, first, code = np.unique(key, return_index=True, return_inverse=True)
    texts = []
    for k, i in zip(keys.tolist(), first.tolist()):
        text = t.eqs.get(k)
        if text is None:
            r, kd = int(rows[i]), int(kind[i])
            variant = "breakup" if kd >= 27 else None
            eq = equations(LABELS[_KIND_LABEL[kd]], TYPES[int(t.cols.ctype[r])], float(t.cols.mp[r]),
                           float(t.cols.v[r]), t.params, variant)
            text = t.eqs[k] = _AFTER[kd] + json.dumps(eq).encode("ascii") + b', "mass_transferred": '
        texts.append(text)
    return code.ravel(), texts


def _later_entries(t: _Pass, rows: np.ndarray) -> list[bytes]:
    """The entries after the first of ``rows`` (the rows with more than one), ``", {...}"`` each,
    one text per row."""
    tails = _entry_texts(t, rows, 1)
    for q in (2, 3):
        some = np.flatnonzero(t.count[rows] > q)
        for i, text in zip(some.tolist(), _entry_texts(t, rows[some], q)):
            tails[i] += text
    return tails


def _entry_texts(t: _Pass, rows: np.ndarray, q: int) -> list[bytes]:
    """The texts ``", {...}"`` of the entries at list position ``q`` of ``rows``."""
    if not rows.size:
        return []
    cells = [b", ", *_entry_cells(t, rows, t.order[rows, q]), b"\n"]
    return bytes(join_rows(cells, rows.size)).split(b"\n")[:-1]


def _text(code: np.ndarray, texts: list[bytes]):
    """The cell of ``texts[code]`` (integer or boolean codes); a constant where every row has the same code."""
    code = code.astype(np.intp, copy=False)
    if code.size and code.min() == code.max():
        return texts[int(code[0])]
    return table_cell(code, texts)


#: The first word of the text ``0.0``.
_ZERO = np.frombuffer(b"0.0".ljust(8, b"\0"), "<u8")[0]


def _number_cells(columns: list) -> list:
    """The float cells (exact ``repr``) of each of ``columns``, ``(x, there)`` each: the text of ``x``
    where ``there`` (None: everywhere), empty text elsewhere.

    The values of all the columns are formatted by one :func:`~dustmap.io.floatfmt.float_cells` call,
    but for zeros (+0.0: ``0.0``, most of the masses transferred and eroded), which are written
    directly.  A column gets the sign cell only where one of its values is negative, each cell only
    as wide as the column needs, none where its text is empty in every row.
    """
    picks, zeros = [], []
    for x, there in columns:
        zero = x.view(np.int64) == 0  # +0.0 (not -0.0)
        picks.append(np.flatnonzero(~zero if there is None else there & ~zero))
        zeros.append(zero if there is None else zero & there)
    values = np.concatenate([x[p] for (x, _), p in zip(columns, picks)])
    formatted = float_cells(values, few=False) if values.size else []
    if len(formatted) == 1:
        formatted.insert(0, ([np.zeros(values.size, dtype=np.uint64)], 0))
    out, start = [], 0
    for (x, _), rows, zero in zip(columns, picks, zeros):
        part, start = slice(start, start + rows.size), start + rows.size
        sign, text = ([w[part] for w in words] for words, _ in formatted) if formatted else ([], [])
        if rows.size < x.size:
            sign, text = (_spread(words, rows, x.size) for words in (sign, text))
        if zero.any():
            text = text or [np.zeros(x.size, dtype=np.uint64)]
            text[0][zero] = _ZERO
        out.append([(words[: -(-width // 8)], width) for words in (sign, text) if (width := used_bytes(words))])
    return out


def _spread(words: list, rows: np.ndarray, n: int) -> list:
    """Words of the rows ``rows`` of ``n`` rows, the others NUL."""
    full = []
    for w in words:
        f = np.zeros(n, dtype=np.uint64)
        f[rows] = w
        full.append(f)
    return full

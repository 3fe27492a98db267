"""Exact ``repr`` of whole float64 arrays, vectorized, as text: the text of every element, byte for byte ``repr(float(x))``.

The digits and decimal exponent of each element come from
:func:`dustmap.io.floatdigits.shortest` (the shortest round-trip digits, proven
per element; the few it cannot prove are handed to ``repr`` itself, as are
subnormals, infinities and NaN; zeros are written directly).  This module
writes them as Python does:

* fixed-point when the exponent ``e`` is in ``-4 <= e < 16``: the digits with
  the point after digit ``e + 1`` (``123.0``: padded with zeros to ``e + 1``
  digits and one after the point), or ``0.`` and ``-e - 1`` zeros before the
  digits (``0.00123``);
* otherwise scientific: the first digit, the point and the others if there are
  any (``1e-05``, ``1.5e+16``), and the exponent suffix ``e+XX`` (at least two
  digits).

The 17 digits are made into three 8-byte words by 4-digit groups from a table
(:func:`_digits`).  What the text of an element looks like depends on its
exponent and number of significant digits alone (and the separator written
after it), so a template per such *key* (:func:`_layout`) says, for each word
of the text: which bytes are the digits before the point (in place), which
the digits after it (the digits shifted by one byte past the point, or past
``0.00`` and the point), and the other bytes: the point, those zeros, the
exponent suffix ``e+XX`` and the separator.  A word of text is three masks
and a shift of the digit words; the sign is a cell of its own.

The text comes as *cells* (see :mod:`dustmap.io.textrows`): words of 8
characters, NUL after each row's text.
"""

from __future__ import annotations

import functools

import numpy as np

from .floatdigits import DELTA, E_HI as _E_HI, E_LO as _E_LO, shortest

__all__ = ["ELEMENTS_PER_CALL", "exact_available", "float_cells", "float_cells_many", "int_cells", "text_cell", "used_bytes", "shortest", "DELTA"]

_DOT, _ZERO = ord("."), ord("0")


@functools.lru_cache(maxsize=None)
def _tables():
    """The 4-digit groups as words (character ``j`` in byte ``j``) and their trailing zeros."""
    v = np.arange(10_000)
    chars = (np.stack([v // 1000, v // 100 % 10, v // 10 % 10, v % 10], axis=1) + _ZERO).astype(np.uint8)
    groups = np.ascontiguousarray(chars).view("<u4").ravel().astype(np.uint64)  # f"{v:04d}", character j in byte j
    tz = (v % 10 == 0).astype(np.int64) + (v % 100 == 0) + (v % 1000 == 0) + (v == 0)  # 4 - len(f"{v:04d}".rstrip("0"))
    return groups, tz


#: Words of a text at most (the longest: ``1.2345678901234567e-308`` and a separator of 8 bytes; the sign is a cell of its own).
_WORDS = 4


@functools.lru_cache(maxsize=None)
def _layout(sep: bytes):
    """The text of every ``key = (e - _E_LO) * 18 + nd`` (decimal exponent, significant digits) followed by
    ``sep``, as a template of :data:`_WORDS` words each: where the digits go and the bytes in between.

    Returns ``(before, after, const, shift, length)``: ``before[j][key]``, ``after[j][key]`` byte masks of
    word ``j`` (the digits before the point, in place; those after it, shifted ``shift[key]`` bits
    towards the end), ``const[j][key]`` the other bytes (the point, the zeros of ``0.00123``, the
    exponent suffix ``e+XX``, ``sep``), ``length[key]`` the bytes of the text.  The digits never reach
    the last word (at most byte 21: ``0.000`` and 17 digits).
    """
    if len(sep) > 8:
        raise ValueError("a separator of at most 8 bytes")
    e = np.repeat(np.arange(_E_LO, _E_HI + 1, dtype=np.int16), 18)  # small integers: a table built in ~3 ms
    nd = np.tile(np.arange(18, dtype=np.int16), _E_HI - _E_LO + 1).clip(1)  # nd = 0 never occurs
    pos = (e >= 0) & (e < 16)  # 123.0
    small = (e >= -4) & (e < 0)  # 0.00123
    sci = ~(pos | small)  # 1.23e-05
    z = np.where(small, -e, 0)  # zeros before the digits, the one before the point included
    body = np.where(pos, np.maximum(nd, e + 2) + 1, np.where(small, z + 1 + nd, nd + (nd > 1)))
    first = np.where(small, z + 1, np.where(pos, e + 2, 2))  # the first byte after the point
    u = np.arange(8 * _WORDS, dtype=np.int16)[None, :]
    before = np.where(pos[:, None], u <= e[:, None], sci[:, None] & (u == 0))
    after = (u >= first[:, None]) & (u < body[:, None])
    const = np.zeros(before.shape, dtype=np.uint8)
    dot = np.where(pos, e + 1, np.where(small | (nd > 1), 1, -1))  # -1: none (1e-05)
    const[u == dot[:, None]] = _DOT
    const[small[:, None] & ((u == 0) | ((u >= 2) & (u <= z[:, None])))] = _ZERO
    tails = [(f"e{v:+03d}".encode() if not -4 <= v < 16 else b"") + sep for v in range(_E_LO, _E_HI + 1)]
    tail = np.array(tails, dtype="S16").view(np.uint8).reshape(len(tails), 16)
    row = e - _E_LO
    rel = u - body[:, None]
    at = (rel >= 0) & (rel < np.array(list(map(len, tails)))[row][:, None])
    const[at] = tail[np.broadcast_to(row[:, None], at.shape)[at], rel[at]]
    length = body + np.array(list(map(len, tails)))[row]

    def words(a):
        return np.ascontiguousarray(a.astype(np.uint8).view("<u8").T)

    shift = (8 * np.where(small, z + 1, 1)).astype(np.uint64)
    return words(before.view(np.uint8) * np.uint8(0xFF)), words(after.view(np.uint8) * np.uint8(0xFF)), words(const), shift, length.astype(np.int64)


@functools.lru_cache(maxsize=None)
def exact_available() -> bool:
    """Whether this numpy's float64 arithmetic gives the exact texts (checked once against ``repr`` on hard cases)."""
    x = np.array([5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 0.1, 1 / 3, 2.0**-30, 9007199254740993.0,
                  1e23, 8.41e21, 5.0e-310, 123.0, 0.0001, 1e-05, 1e16, 9999999999999998.0, 2.0**60, 0.3, -0.0, 1.5e300])
    try:
        from .textrows import join_rows

        got = join_rows(float_cells(x, check=False, few=False) + [b"\n"], x.size).decode("ascii").split("\n")[:-1]
    except Exception:  # pragma: no cover - a numpy without what this needs
        return False
    return got == list(map(repr, x.tolist()))


def _split(x: np.ndarray, unit: int):
    """``x // unit`` and the remainder ``x - unit * (x // unit)`` (two new arrays, no other temporaries)."""
    q = x // unit
    r = q * unit
    np.subtract(x, r, out=r)
    return q, r


def _digits(G: np.ndarray):
    """The 17 digits of ``G`` as three little-endian words (digit ``j`` in byte ``j``, bytes 17..23 '0'),
    and the number of significant digits."""
    groups, tz = _tables()
    top, rest = _split(G, 10**16)
    hi, lo = _split(rest, 10**8)
    a, b = _split(hi, 10**4)
    c, d = _split(lo, 10**4)
    w0 = top.view(np.uint64)
    w0 += np.uint64(_ZERO)
    w0 |= groups[a] << np.uint64(8)
    gb = groups[b]
    w0 |= gb << np.uint64(40)
    gb >>= np.uint64(24)
    w1 = gb
    gd = groups[d]
    w1 |= groups[c] << np.uint64(8)
    w1 |= gd << np.uint64(40)
    gd >>= np.uint64(24)
    gd |= np.uint64(0x3030303030303000)
    nd = tz[d]
    np.subtract(17, nd, out=nd)
    zero = np.flatnonzero(d == 0)
    if zero.size:  # trailing zeros beyond the last group of four
        t = tz[a[zero]]
        for part in (b[zero], c[zero]):
            t = np.where(part == 0, t + 4, tz[part])
        nd[zero] = 13 - t
    return (w0, w1, gd), nd


def text_cell(texts: list, words: int = 0):
    """A cell (see :func:`float_cells`) of strings.

    Parameters
    ----------
    texts : list of bytes or str
        ASCII texts without NUL, one per row.
    words : int
        At least this many words.

    Returns
    -------
    (list of ndarray, int)
        The cell: its words and width (the longest text).
    """
    a = np.array(texts, dtype="S") if len(texts) else np.zeros(0, dtype="S1")
    width = a.dtype.itemsize if len(texts) else 0
    k = max(-(-width // 8), words, 1)
    m = a.astype(f"S{8 * k}").view("<u8").reshape(len(texts), k)
    return [m[:, j] for j in range(k)], width


def float_cells(x: np.ndarray, check: bool = True, few: bool = True, sep: bytes = b"") -> list:
    """The text of every element of a float64 array, byte for byte ``repr(float(v))``, as cells.

    Parameters
    ----------
    x : ndarray
        1-D float64 values.
    check : bool
        Use ``repr`` for all if :func:`exact_available` says so (the check itself passes False).
    few : bool
        Look for a column of few distinct values (probabilities: mostly 0 and 1),
        formatted once each (:func:`dustmap.io.textrows.repeated_values`).
    sep : bytes
        Written after each text (a CSV comma: one cell fewer to join; at most 8 bytes).

    Returns
    -------
    list of (list of ndarray, int)
        One or two cells ``(words, width)``: the sign (one word) if any
        element is negative, then the text and ``sep`` (at least two words;
        one cell of a table for few distinct values): ``words`` ``k`` arrays of
        little-endian uint64, the ``j``-th holding characters ``8j`` to
        ``8j + 7`` of each row, NUL after the row's text; ``width`` the bytes
        any row uses (at most ``8 * k``).  Element ``i``'s text is the non-NUL
        bytes of row ``i`` of the cells, in order.
    """
    x = np.ascontiguousarray(x, dtype=np.float64).ravel()
    if x.size == 0 or (check and not exact_available()):
        return [text_cell([repr(v).encode() + sep for v in x.tolist()])]
    if few and x.size >= 64:
        from .textrows import repeated_values, table_cell

        few_values = repeated_values(x, sep)
        if few_values is not None:
            return [table_cell(*few_values)]
    a = np.abs(x)
    tiny, huge = 2.2250738585072014e-308, 1.7976931348623157e308
    everywhere = bool(a.min() >= tiny and a.max() <= huge)  # no zero, subnormal, inf or nan (nan: both nan)
    normal = None if everywhere else (a >= tiny) & (a <= huge)
    G, e, ok = shortest(a if everywhere else np.where(normal, a, 1.0))
    zero = None if everywhere else a == 0
    if zero is not None and zero.any():
        G[zero], e[zero] = 0, 0
    neg = np.signbit(x) if x.view(np.int64).min() < 0 else None  # the sign bit, of -0.0 too
    cells = _cells(G, e, neg, sep)
    if everywhere:
        bad = None if ok.all() else np.flatnonzero(~ok)
    else:
        bad = np.flatnonzero(~(ok & normal | zero))
    if bad is not None and bad.size:
        _fallback(cells, bad, x, sep)
    return cells


def _cells(G: np.ndarray, e: np.ndarray, neg, sep: bytes) -> list:
    """The cells of digits ``G`` at exponent ``e``: the sign if any is negative (``neg``: where, or None
    if none is), then the text (the digits, the point, the zeros of ``0.00123``, the exponent suffix and
    ``sep``) in at least two words.  The templates are looked up by ``np.take`` (``mode="clip"``: no
    bounds check; every key of a finite float is in the tables)."""
    w, nd = _digits(G)
    key = e * 18
    key += nd
    key -= _E_LO * 18
    before, after, const, shift, length = _layout(sep)
    width = int(np.take(length, key, mode="clip").max())
    sb = np.take(shift, key, mode="clip")
    back = np.subtract(np.uint64(64), sb)
    words = []
    for j in range(max(2, -(-width // 8))):
        if j >= len(w):  # only the suffix and sep reach this word
            words.append(np.take(const[j], key, mode="clip"))
            continue
        o = np.take(before[j], key, mode="clip")
        o &= w[j]
        shifted = w[j] << sb
        if j:
            shifted |= w[j - 1] >> back
        shifted &= np.take(after[j], key, mode="clip")
        o |= shifted
        o |= np.take(const[j], key, mode="clip")
        words.append(o)
    cells = [(words, width)]
    if neg is not None:
        cells.insert(0, ([np.multiply(neg, np.uint64(ord("-")), dtype=np.uint64)], 1))
    return cells


#: Elements formatted by one :func:`float_cells` call at most in :func:`float_cells_many`: its
#: temporaries (some 15 arrays of 8 bytes an element) then stay in a core's L2 cache; 5 columns of
#: 8192 rows at once ran some 10 % slower than one column at a time.
ELEMENTS_PER_CALL = 8192


def float_cells_many(columns: list, sep: bytes = b"") -> list:
    """:func:`float_cells` of several columns of equal length, formatted together while they are short.

    The fixed cost of a call (about 0.1 ms of numpy dispatch) is shared by columns of together at
    most :data:`ELEMENTS_PER_CALL` elements; the columns are not looked at for few distinct values.

    Parameters
    ----------
    columns : list of ndarray
        1-D float64 arrays, all of one length.
    sep : bytes
        Written after each text.

    Returns
    -------
    list of list
        The cells of each column, each cell only as wide as that column needs.
    """
    if len(columns) < 2:
        return [float_cells(x, few=False, sep=sep) for x in columns]
    m = len(columns[0])
    per = max(1, ELEMENTS_PER_CALL // max(m, 1))
    if per < len(columns):
        return [cells for i in range(0, len(columns), per) for cells in float_cells_many(columns[i : i + per], sep)]
    cells = float_cells(np.concatenate(columns), few=False, sep=sep)
    out = []
    for k in range(len(columns)):
        part = []
        for cell in cells:
            if isinstance(cell, bytes):
                part.append(cell)
                continue
            words = [w[k * m : (k + 1) * m] for w in cell[0]]
            width = used_bytes(words)
            if width:
                part.append((words[: -(-width // 8)], width))
        out.append(part)
    return out


def used_bytes(words: list) -> int:
    """The bytes up to the last one any row of a cell uses (NUL after it in every row)."""
    for j in range(len(words) - 1, -1, -1):
        top = int(np.bitwise_or.reduce(words[j])) if words[j].size else 0
        if top:
            return 8 * j + (top.bit_length() + 7) // 8
    return 0


def _fallback(cells: list, bad: np.ndarray, x: np.ndarray, sep: bytes) -> None:
    """Rows ``bad`` written by ``repr`` itself (then ``sep``) into the text cell, the last of ``cells``
    (the sign cell, if any, cleared there)."""
    texts = [repr(v).encode() + sep for v in x[bad].tolist()]
    if len(cells) == 2:
        cells[0][0][0][bad] = 0
    words, width = cells[-1]
    new, got = text_cell(texts, len(words))
    words = words + [np.zeros_like(words[0]) for _ in range(len(new) - len(words))]
    for col, text in zip(words, new):
        col[bad] = text
    cells[-1] = (words, max(width, got))


_POW10 = 10 ** np.arange(17, dtype=np.int64)
#: Per word ``j`` and length ``nd``: the mask of the first ``nd`` bytes of a text.
_PREFIX = np.ascontiguousarray(np.where(np.arange(24)[None, :] < np.arange(18)[:, None], 0xFF, 0).astype(np.uint8).view("<u8").T)


def int_cells(a: np.ndarray) -> list:
    """The text of every element of an integer array, as ``str(int(v))``.

    Parameters
    ----------
    a : ndarray of int
        The integers (through the digit path below 1e16, else by ``str``).

    Returns
    -------
    list
        The cells (see :func:`float_cells`): the sign if any is negative, the digits.
    """
    a = np.asarray(a, dtype=np.int64).ravel()
    m = np.abs(a)
    if not a.size or m.max() >= 10**16 or m.min() < 0:  # abs(INT64_MIN) wraps to itself
        return [text_cell(list(map(str, a.tolist())))]
    nd = np.searchsorted(_POW10, m, side="right").clip(1)  # digits
    w, _ = _digits(m * _POW10[17 - nd])
    width = int(nd.max())
    cells = [([np.bitwise_and(w[j], _PREFIX[j][nd]) for j in range(-(-width // 8))], width)]
    neg = a < 0
    if neg.any():
        cells.insert(0, ([np.where(neg, ord("-"), 0).astype(np.uint64)], 1))
    return cells

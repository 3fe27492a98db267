"""Rows of text from columns, without a Python loop over the rows: the CSV and JSON-lines batch writers.

A *cell* is the text of one column for every row: ``(words, width)``, ``k``
arrays of little-endian uint64 (the ``j``-th holding characters ``8j`` to
``8j + 7`` of each row, NUL after the row's text) and the bytes any row uses
(:func:`dustmap.io.floatfmt.float_cells` for floats, :func:`code_cell` for
names and booleans, :func:`~dustmap.io.floatfmt.int_cells` for integers); or
a constant ``bytes`` written in every row.  :func:`join_rows` lays the cells
side by side, each ``width`` bytes wide, and keeps the non-NUL bytes in order:
the rows, one after another.  Text written this way must not contain NUL (CSV
and JSON text from dustmap never does).

Work is done :data:`ROWS_PER_PASS` rows at a time, so the temporary arrays
stay in the processor's cache.  The cost is mostly the squeeze (about a
nanosecond a padded byte), so a cell is made narrower than its rarest long
text where that pays: such a text is cut, :data:`MARK` put at the cut, and
the rest spliced back into the squeezed rows (:func:`table_cell`,
:func:`splice`, :func:`splice_reused`).  Text written this way must not hold
:data:`MARK` either.
"""

from __future__ import annotations

import functools
import io
import os
import threading

import numpy as np

from .floatfmt import float_cells, float_cells_many, text_cell

__all__ = ["ROWS_PER_PASS", "MARK", "CUT_COST", "code_cell", "column_cells", "csv_passes", "csv_text", "join_rows", "repeated_values", "splice", "splice_reused", "table_cell", "write_bytes"]

#: Rows formatted together (a few MB of temporaries).
ROWS_PER_PASS = 8192


@functools.lru_cache(maxsize=256)
def _name_table(names: tuple[str, ...], sep: bytes = b""):
    """The names (each followed by ``sep``) as a cell of one row each."""
    return text_cell([s.encode("ascii") + sep for s in names] or [sep])


def code_cell(codes: np.ndarray, names: tuple[str, ...], sep: bytes = b""):
    """The cell of ``names[code]`` (then ``sep``) for integer codes (code -1: the last name)."""
    words, width = _name_table(tuple(names), sep)
    codes = np.asarray(codes, dtype=np.intp)
    return [w[codes] for w in words], width


#: Marks where a cut text's tail goes (dustmap's CSV and JSON text never holds a raw control byte).
MARK = b"\x01"


def table_cell(code: np.ndarray, texts: list[bytes], cut: bool = False, rare: float = 1 / 64, width: int | None = None):
    """The cell of ``texts[code]``, rows of a categorical column from a table of its texts.

    Parameters
    ----------
    code : ndarray of int
        Each row's index into ``texts``.
    texts : list of bytes
        The distinct texts.
    cut : bool
        Cut the texts longer than all but a ``rare`` share of the rows need (or than
        ``width``), so that the cell is not as wide as a rare long text.
    rare : float
        The share of rows that may be cut.
    width : int, optional
        The width to cut at (instead of choosing one).

    Returns
    -------
    tuple
        ``(words, width)``, or with cut rows ``(words, width, (rows, tails))``: the cut rows
        hold their first ``width - 1`` bytes and :data:`MARK`, where :func:`splice` puts the tails.
    """
    if not cut or not texts:
        words, w = text_cell(texts)
        return [c[code] for c in words], w
    lengths = np.array([len(t) for t in texts])
    if width is None:
        counts = np.bincount(code, minlength=len(texts))
        width = int(lengths.max())
        for w in range(8, width, 8):  # the narrowest cell leaving few rows cut
            if counts[lengths > w].sum() <= rare * code.size:
                width = w
                break
    long = lengths > width
    words, _ = text_cell([t[: width - 1] + MARK if len(t) > width else t for t in texts], width // 8)
    cell = [w[code] for w in words[: -(-width // 8)]]
    rows = np.flatnonzero(long[code])
    tails = [texts[i][width - 1 :] for i in code[rows].tolist()]
    return (cell, width, (rows, tails)) if rows.size else (cell, width)


def splice(data: bytes, tails: list[bytes]) -> bytes:
    """``data`` with each :data:`MARK` replaced by the next of ``tails`` (their order is the marks' order in
    the joined rows: by row, then by cell)."""
    if not tails:
        return data
    pieces = data.split(MARK)
    joined = [b""] * (2 * len(pieces) - 1)
    joined[0::2] = pieces
    joined[1::2] = tails
    return b"".join(joined)


def column_cells(values: np.ndarray, legend: tuple[str, ...] | None = None, sep: bytes = b"") -> list:
    """The cells of one column: names of codes (``legend``), ``true``/``false``, or floats as ``repr``;
    each text followed by ``sep``."""
    if legend is not None:
        return [code_cell(values, legend, sep)]
    if values.dtype.kind == "b":
        return [code_cell(values, ("false", "true"), sep)]
    return float_cells(values, sep=sep)


def _constant(c: bytes):
    """A constant as one row of words (broadcast to every row) and its width."""
    k = -(-len(c) // 8)
    return list(np.frombuffer(c.ljust(8 * k, b"\0"), "<u8")), len(c)


_SCRATCH = threading.local()


def _scratch(size: int) -> bytearray:
    """A buffer of ``size`` bytes; a large one is kept (one per thread and size) and reused, not allocated per pass."""
    if size < 1 << 16:
        return bytearray(size)
    buf = getattr(_SCRATCH, "buf", None)
    if buf is None or len(buf) != size:
        buf = _SCRATCH.buf = bytearray(size)
    return buf


def join_rows(cells: list, n: int) -> bytearray:
    """The rows of ``cells``, joined: the text of row 0, then row 1, ...

    Parameters
    ----------
    cells : list
        Cells ``(words, width)`` of ``n`` rows each (a third item is ignored) and constant ``bytes``.
    n : int
        The number of rows.

    Returns
    -------
    bytearray
        The bytes of the rows (the cells laid side by side, each ``width`` bytes wide, in a buffer
        reused from pass to pass, then its NUL bytes deleted by ``bytearray.translate``).

    Every word is written whole (8 bytes, NUL after the text), left to right, so that a cell's NUL
    tail is overwritten by the next cell; the last word of a row only as wide as it needs (1, 2, 4
    or 8 bytes).  The row stride is where the writes end, so every byte of the buffer is written in
    every pass (nothing stale is left from the previous one) with no slack to clear.
    """
    if n == 0:
        return bytearray()
    merged: list = []
    for c in cells:  # adjacent constants as one
        if isinstance(c, bytes) and merged and isinstance(merged[-1], bytes):
            merged[-1] += c
        elif not isinstance(c, bytes) or c:
            merged.append(c)
    merged = [_constant(c) if isinstance(c, bytes) else c[:2] for c in merged]
    writes = []  # (words, byte offset in the row, bytes written)
    pos = 0
    for words, width in merged:
        writes += [(words[j], pos + 8 * j, 8) for j in range(-(-width // 8))]
        pos += width
    if not writes:
        return bytearray()
    last, at, _ = writes[-1]
    writes[-1] = (last, at, _narrow(pos - at))
    stride = max(pos, max(at + size for _, at, size in writes))
    buf = _scratch(n * stride)
    for word, at, size in writes:
        view = np.ndarray((n,), dtype=f"<u{size}", buffer=buf, offset=at, strides=(stride,))
        view[...] = word if size == 8 else np.asarray(word).astype(f"<u{size}")  # the first bytes (little-endian)
    return buf.translate(None, b"\0")


def _narrow(used: int) -> int:
    """The width of an unsigned integer holding ``used`` (1 to 8) bytes."""
    return 1 if used <= 1 else 2 if used <= 2 else 4 if used <= 4 else 8


#: What a cut cell costs, in bytes of cell width a row: its tail spliced back into the joined rows
#: (some 0.5 us) against the padding bytes that ``bytearray.translate`` reads (~0.85 ns each).
CUT_COST = 600


def csv_text(columns: list) -> list:
    """All the CSV rows of ``columns``, in pieces of :data:`ROWS_PER_PASS` rows (``bytes``-like, each its own)."""
    return list(csv_passes(columns))


def csv_passes(columns: list, reuse: bool = False):
    """The CSV rows of ``columns``, a piece of :data:`ROWS_PER_PASS` rows at a time.

    A float column of few distinct values is looked at once, its distinct values formatted once for
    all pieces, and its cell cut to the width most rows need where that saves more than the cut rows
    cost (:data:`CUT_COST`; the rest of their text spliced back in, :func:`splice_reused`); the other
    float columns of a piece are formatted together (:func:`float_cells_many`).

    With ``reuse``, a piece with spliced rows is a view of a buffer that the next piece reuses: write
    it before asking for the next.
    """
    n = len(columns[0].values) if columns else 0
    seps = [b","] * (len(columns) - 1) + [b"\n"]
    parts = [_column_source(col.values, col.legend, sep) for col, sep in zip(columns, seps)]
    for lo in range(0, n, ROWS_PER_PASS):
        hi = min(lo + ROWS_PER_PASS, n)
        cells = {}
        for sep in set(seps):  # the float columns with this separator, together
            ks = [k for k, p in enumerate(parts) if p is None and seps[k] == sep]
            cells.update(zip(ks, float_cells_many([columns[k].values[lo:hi] for k in ks], sep)))
        row, cut = [], []
        for k, p in enumerate(parts):
            if p is None:
                row += cells[k]
                continue
            got, rows, tails = p(lo, hi)
            row += got
            if rows is not None:
                cut.append((rows, k, tails))
        data = join_rows(row, hi - lo)
        if cut:
            data = splice_reused(data, _tails_in_order(cut))
            if not reuse:
                data = bytes(data)
        yield data


def _tails_in_order(cut: list) -> list:
    """The tails of the cut cells of a piece, ``(rows, column, tails)`` each, in the order of their
    marks in the joined rows: by row, then by column."""
    if len(cut) == 1:
        return cut[0][2]
    rows = np.concatenate([r for r, _, _ in cut])
    cols = np.concatenate([np.full(r.size, k) for r, k, _ in cut])
    tails = [t for _, _, ts in cut for t in ts]
    return [tails[i] for i in np.lexsort((cols, rows)).tolist()]


def _column_source(values: np.ndarray, legend, sep: bytes):
    """A function of ``(lo, hi)`` giving the cells of rows ``lo:hi`` of a column (see :func:`column_cells`)
    and its cut rows among them and their tails (or None, None); None for a float column to be
    formatted with the others."""
    if legend is None and values.dtype.kind == "f":
        few = repeated_values(values, sep) if values.size >= 64 else None
        if few is None:
            return None
        code, texts = few
        width = _cut_width(code, np.array([len(t) for t in texts]))
        cell = table_cell(code, texts, cut=width is not None, width=width)
        words, width = cell[:2]
        if len(cell) == 2:
            return lambda lo, hi: ([([w[lo:hi] for w in words], width)], None, None)
        rows, tails = cell[2]

        def source(lo, hi):
            a, b = np.searchsorted(rows, (lo, hi)).tolist()
            part = ([([w[lo:hi] for w in words], width)],)
            return part + ((rows[a:b] - lo, tails[a:b]) if b > a else (None, None))

        return source
    return lambda lo, hi: (column_cells(values[lo:hi], legend, sep), None, None)


def _cut_width(code: np.ndarray, lengths: np.ndarray, sample: int = 4):
    """The width to cut a table cell at (the texts' ``lengths``, the rows' ``code``), or None: the one
    of least width plus :data:`CUT_COST` times the share of cut rows, judged on every ``sample``-th row
    (the choice changes the work, not the text)."""
    full = int(lengths.max()) if lengths.size else 0
    counts = np.bincount(code[::sample], minlength=lengths.size)
    rows = max(int(counts.sum()), 1)
    best, best_cost = None, float(full)
    for w in range(2, full):  # a byte of text and MARK at least
        cost = w + CUT_COST * int(counts[lengths > w].sum()) / rows
        if cost < best_cost:
            best, best_cost = w, cost
    return best


_SPLICED = threading.local()


def splice_reused(data, tails: list):
    """:func:`splice` into a buffer kept from call to call (one per thread): a ``memoryview`` valid
    until the next call, no bytes allocated for the pieces.

    The marks are found one after the other by ``bytearray.find`` (``memchr``: a few hundred marks
    in a megabyte of rows cost some 0.1 ms, against 0.5 ms for comparing every byte in numpy)."""
    total = len(data) - len(tails) + sum(map(len, tails))
    buf = getattr(_SPLICED, "buf", None)
    if buf is None or len(buf) < total:
        buf = _SPLICED.buf = bytearray(max(total, 2 * len(buf or b"")))  # a new one: views of the old stay valid
    out = memoryview(buf)
    src = memoryview(data)
    find = (data if hasattr(data, "find") else bytes(data)).find
    o = start = 0
    for t in tails:
        m = find(MARK, start)
        if m < 0:  # pragma: no cover - fewer marks than tails
            raise ValueError(f"fewer marks than the {len(tails)} tails")
        out[o : o + m - start] = src[start:m]
        o += m - start
        out[o : o + len(t)] = t
        o += len(t)
        start = m + 1
    if find(MARK, start) >= 0:  # pragma: no cover - the text of a row held MARK
        raise ValueError(f"more marks than the {len(tails)} tails")
    out[o:total] = src[start:]
    return out[:total]


def repeated_values(x: np.ndarray, sep: bytes = b""):
    """A float column of few distinct values as codes into their texts, each formatted once.

    Parameters
    ----------
    x : ndarray
        1-D float64 values (probabilities: mostly 0 and 1).
    sep : bytes
        Written after each text.

    Returns
    -------
    (ndarray, list of bytes) or None
        Each row's code and the texts (the values of the first 64 rows, then one per other row);
        None if those 64 take more than 8 values or more than 1/16 of the rows are others.
    """
    bits = x.view(np.int64)  # by bit pattern: -0.0 is not 0.0
    head = set(bits[:64].tolist())
    if len(head) > 8:
        return None
    u = np.array(sorted(head), dtype=np.int64)
    if u.size <= 4:  # a comparison per value is quicker than a binary search
        idx = np.zeros(bits.size, dtype=np.intp)
        hit = bits == u[0]
        for j in range(1, u.size):
            eq = bits == u[j]
            idx += eq * j
            hit |= eq
        miss = np.flatnonzero(~hit)
    else:
        idx = np.searchsorted(u, bits)
        np.minimum(idx, u.size - 1, out=idx)
        miss = np.flatnonzero(u[idx] != bits)
    if miss.size > x.size // 16:
        return None
    values = np.concatenate([u.view(np.float64), x[miss]])
    if values.size < 256:  # repr is quicker than the set-up of the vectorized path
        texts = [repr(v).encode() + sep for v in values.tolist()]
    else:
        texts = bytes(join_rows(float_cells(values, few=False) + [b"\n"], values.size)).split(b"\n")[:-1]
        texts = [t + sep for t in texts]
    idx[miss] = u.size + np.arange(miss.size)
    return idx, texts


def write_bytes(fh, data) -> None:
    """Write ASCII ``data`` to a text or binary file object (to a text file's binary buffer where the
    text layer would not change newlines)."""
    buffer = getattr(fh, "buffer", None)
    if buffer is not None and os.linesep == "\n":
        fh.flush()
        buffer.write(data)
    elif isinstance(fh, io.TextIOBase):
        fh.write(bytes(data).decode("ascii"))
    else:
        fh.write(data)

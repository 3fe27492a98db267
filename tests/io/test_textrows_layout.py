"""The row layout of dustmap.io.textrows.join_rows (no slack: the last word written narrow, the stride where the
writes end) and the float text at its edges, byte for byte against the per-value definition."""

import numpy as np
import pytest

from dustmap.io import textrows
from dustmap.io.columns import Column
from dustmap.io.floatfmt import float_cells, int_cells, text_cell
from dustmap.io.textrows import code_cell, csv_text, join_rows

EDGE = [-1.2345678901234567e-100, 1.2345678901234567e-100, -0.00012345678901234567, 5e-324, -5e-324,
        2.225073858507201e-308, 0.0, -0.0, 1.0, -1.0, 1e16, 9999999999999998.0, 0.1, 1e-05, 0.0001, 123.0,
        1.7976931348623157e308, -np.inf, np.nan]


def rows_of(*columns) -> bytes:
    return "".join("".join(r) for r in zip(*columns)).encode()


@pytest.mark.parametrize("width", range(1, 18))
def test_a_last_cell_of_any_width_ends_each_row_exactly(width):
    # the last word is written 1, 2, 4 or 8 bytes wide; the rows must neither overlap nor keep stale bytes
    rng = np.random.default_rng(width)
    n = 300
    lengths = rng.integers(0, width + 1, n)
    lengths[0] = width
    texts = [bytes(rng.integers(ord("a"), ord("z") + 1, k).astype(np.uint8)) for k in lengths]
    cell = text_cell(texts)
    first = code_cell(np.arange(n) % 3, ("x", "yy", "zzzzzzzzzz"), b",")
    got = join_rows([first, cell], n)
    assert bytes(got) == b"".join(b"%s," % (b"x", b"yy", b"zzzzzzzzzz")[i % 3] + t for i, t in enumerate(texts))
    # again into the same (reused) buffer with shorter texts: nothing of the first pass is left
    again = join_rows([first, text_cell([t[:1] for t in texts])], n)
    assert bytes(again) == b"".join(b"%s," % (b"x", b"yy", b"zzzzzzzzzz")[i % 3] + t[:1] for i, t in enumerate(texts))


@pytest.mark.parametrize("tail", [b"", b"\n", b";\n", b"abc\n", b"0123456\n", b"01234567\n", b"0123456789abcdef\n"])
def test_a_wide_cell_then_a_short_constant(tail):
    # a cell's whole words reach past the constants after it: the row stride covers them
    x = np.array(EDGE * 7)
    got = bytes(join_rows(float_cells(x) + [tail], x.size))
    assert got == b"".join(repr(v).encode() + tail for v in x.tolist())


def test_edge_values_with_every_separator():
    x = np.array(EDGE * 11)
    for sep in (b",", b"\n", b";\n"):
        got = bytes(join_rows(float_cells(x, sep=sep), x.size))
        assert got == b"".join(repr(v).encode() + sep for v in x.tolist())
    assert len(repr(-1.2345678901234567e-100)) == 24  # the longest text


def test_leading_zeros_for_few_and_for_many():
    # 0.00123-like values among many others (shifted where needed) and as most of the column (shifted whole)
    rng = np.random.default_rng(4)
    big = rng.random(4000) * 10.0 ** rng.integers(5, 12, 4000)
    small = rng.random(4000) * 10.0 ** rng.integers(-4, 0, 4000)
    for x in (np.concatenate([big, small[:40]]), np.concatenate([small, big[:40]]), small):
        x = rng.permutation(x)
        assert bytes(join_rows(float_cells(x, few=False) + [b"\n"], x.size)) == b"".join(
            repr(v).encode() + b"\n" for v in x.tolist())


def test_ints_and_one_row():
    a = np.array([-(10**15), 7, 0, -1])
    assert bytes(join_rows(int_cells(a) + [b"\n"], a.size)) == b"".join(b"%d\n" % v for v in a.tolist())
    assert bytes(join_rows(float_cells(np.array([-0.0]), sep=b"\n"), 1)) == b"-0.0\n"
    assert join_rows([b"only a constant\n"], 0) == bytearray()
    assert bytes(join_rows([b"only a constant\n"], 2)) == b"only a constant\n" * 2


@pytest.mark.parametrize("n", [0, 1, 63, 64, 99, 100, 101, 250])
def test_csv_text_at_pass_boundaries(n, monkeypatch):
    monkeypatch.setattr(textrows, "ROWS_PER_PASS", 100)
    rng = np.random.default_rng(n)
    x = rng.choice(np.array(EDGE), n) * np.where(rng.random(n) < 0.5, rng.random(n), 1.0)
    few = rng.choice([0.0, 1.0, 0.5], n)
    flag = rng.random(n) < 0.5
    code = rng.integers(-1, 2, n).astype(np.int8)
    legend = ("pC", "S4", "")
    cols = [Column("x", x), Column("few", few), Column("code", code, legend), Column("flag", flag)]
    want = rows_of([repr(v) + "," for v in x.tolist()], [repr(v) + "," for v in few.tolist()],
                   [legend[c] + "," for c in code.tolist()], [("true" if b else "false") + "\n" for b in flag.tolist()])
    assert b"".join(bytes(p) for p in csv_text(cols)) == want


@pytest.mark.parametrize("per_call", [1, 100, 250, 10_000])
def test_float_cells_many_in_groups_equals_one_column_at_a_time(per_call, monkeypatch):
    from dustmap.io import floatfmt

    monkeypatch.setattr(floatfmt, "ELEMENTS_PER_CALL", per_call)
    rng = np.random.default_rng(per_call)
    columns = [rng.standard_normal(120) * 10.0 ** rng.integers(-300, 300, 120) for _ in range(5)]
    columns[2][:] = 0.5  # a column of one value, narrower than the others
    many = floatfmt.float_cells_many(columns, b",")
    assert len(many) == 5
    for x, cells in zip(columns, many):
        assert bytes(join_rows(cells, x.size)) == b"".join(repr(v).encode() + b"," for v in x.tolist())


@pytest.mark.parametrize("values", [[1.0], [0.0, -0.0], [1.0, 0.5, 0.0], [0.0, 1.0, np.nan, -0.0], [0.1, 0.2, 0.3, 0.4, 0.5, -0.0]])
def test_few_values_and_rare_others(values):
    from dustmap.io.textrows import repeated_values

    rng = np.random.default_rng(len(values))
    x = rng.choice(np.array(values), 3000)
    x[:64] = np.resize(np.array(values), 64)  # every value among the first 64 rows
    others = rng.random(3000) < 0.02
    others[:64] = False
    x[others] = rng.standard_normal(int(others.sum())) * 1e-7
    code, texts = repeated_values(x, b",")
    assert [texts[k] for k in code.tolist()] == [repr(v).encode() + b"," for v in x.tolist()]
    assert bytes(join_rows(float_cells(x, sep=b"\n"), x.size)) == b"".join(repr(v).encode() + b"\n" for v in x.tolist())


@pytest.mark.parametrize("n", [64, 99, 100, 101, 300])
def test_cut_cells_spliced_back_at_pass_boundaries(n, monkeypatch):
    # few-valued float columns, cut to a narrow cell, their rare long values spliced back: in the first
    # and last row of a pass, in two columns of one row, and in a row of its own
    monkeypatch.setattr(textrows, "ROWS_PER_PASS", 100)
    monkeypatch.setattr(textrows, "CUT_COST", 1)  # cut whenever a long text is rare
    rng = np.random.default_rng(n)
    p = np.ones(n)
    q = np.zeros(n)
    long_rows = sorted({64, 99, 100, n - 1} & set(range(64, n)))
    p[long_rows] = 0.12345678901234567
    q[long_rows[::2]] = -1.2345678901234567e-100
    x = rng.random(n)
    cols = [Column("p", p), Column("x", x), Column("q", q), Column("flag", rng.random(n) < 0.5)]
    want = rows_of([repr(v) + "," for v in p.tolist()], [repr(v) + "," for v in x.tolist()],
                   [repr(v) + "," for v in q.tolist()], [("true" if b else "false") + "\n" for b in cols[3].values.tolist()])
    assert b"".join(csv_text(cols)) == want
    pieces = []
    for piece in textrows.csv_passes(cols, reuse=True):  # each piece used before the next is made
        pieces.append(bytes(piece))
    assert b"".join(pieces) == want
    source = textrows._column_source(p, None, b",")
    assert source(0, n)[0][0][1] < len(b"0.12345678901234567,")  # the cell was cut


def test_cut_width_weighs_the_padding_against_the_cut_rows():
    lengths = np.array([4, 4, 20])
    rare = np.r_[np.zeros(990, int), np.ones(8, int), np.full(2, 2)]
    assert textrows._cut_width(rare, lengths, sample=1) == 4
    common = np.r_[np.zeros(500, int), np.full(500, 2)]
    assert textrows._cut_width(common, lengths, sample=1) is None
    assert textrows._cut_width(np.zeros(10, int), np.array([4]), sample=1) is None


def test_splice_reused_equals_splice():
    from dustmap.io.textrows import MARK, splice, splice_reused

    data = bytearray(b"a" + MARK + b"bc" + MARK + MARK + b"d\n" + MARK)
    tails = [b"1", b"22", b"", b"4444\n"]
    first = splice_reused(data, tails)
    assert bytes(first) == splice(bytes(data), tails) == b"a1bc22d\n4444\n"
    size = len(textrows._SPLICED.buf)
    big = bytearray(b"x" * size + MARK)
    assert bytes(splice_reused(big, [b"y" * 3000])) == b"x" * size + b"y" * 3000  # into a larger buffer
    assert len(textrows._SPLICED.buf) >= size + 3000

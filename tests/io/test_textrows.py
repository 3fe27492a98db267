"""CSV rows from cells (dustmap.io.textrows) equal the cell-by-cell definition: repr of floats, legend names, true/false."""

import numpy as np
import pytest

import dustmap
from batch_samples import sample
from dustmap.io import textrows
from dustmap.io.batch import Chunk
from dustmap.io.textrows import csv_text, join_rows, splice, table_cell
from dustmap.io.writers import BatchSpec


def reference_csv(cols) -> bytes:
    """The rows as the writers defined them before: each cell's text, joined by commas."""
    texts = []
    for col in cols:
        if col.legend is not None:
            texts.append([col.legend[int(c)] for c in col.values])
        elif col.values.dtype.kind == "b":
            texts.append(["true" if b else "false" for b in col.values])
        else:
            texts.append([repr(float(v)) for v in col.values])
    return "".join(",".join(row) + "\n" for row in zip(*texts)).encode()


@pytest.mark.parametrize("kind", ["classify", "outcome"])
@pytest.mark.parametrize("echo,support", [(True, False), (False, False), (True, True), (False, True)])
def test_csv_rows_equal_the_cell_by_cell_text(params, kind, echo, support, monkeypatch):
    monkeypatch.setattr(textrows, "ROWS_PER_PASS", 1000)  # several passes, and a short last one
    arrays = sample(4321, 11)
    fn = dustmap.classify if kind == "classify" else dustmap.outcome
    result = fn(*arrays, params)
    cols = BatchSpec(kind, params, echo=echo, support=support).columns(Chunk(1, *arrays), result)
    assert b"".join(csv_text(cols)) == reference_csv(cols)


def test_csv_of_no_rows():
    assert csv_text([]) == []


def test_table_cell_cuts_rare_long_texts_and_splice_puts_them_back():
    rng = np.random.default_rng(1)
    texts = [b"1.0,", b"0.0,", b"0.30000000000000004,", b"0.7071067811865476,"]
    code = rng.choice(4, 5000, p=[0.7, 0.295, 0.003, 0.002])
    cell = table_cell(code, texts, cut=True)
    assert len(cell) == 3 and cell[1] == 8  # one word wide, the long ones cut
    rows, tails = cell[2]
    out = splice(bytes(join_rows([cell[:2], b"\n"], code.size)), tails)
    assert out == b"".join(texts[c] + b"\n" for c in code.tolist())
    assert table_cell(code, texts)[1] == max(map(len, texts))  # without cut: as wide as the longest


def test_write_bytes_to_text_and_binary_files(tmp_path):
    import io

    from dustmap.io.textrows import write_bytes

    s = io.StringIO()
    write_bytes(s, bytearray(b"a,b\n"))
    assert s.getvalue() == "a,b\n"
    b = io.BytesIO()
    write_bytes(b, b"x\n")
    assert b.getvalue() == b"x\n"
    with open(tmp_path / "t.csv", "w", encoding="utf-8", newline="\n") as fh:
        fh.write("# head\n")
        write_bytes(fh, memoryview(b"1,2\n"))
        fh.write("tail\n")
    assert (tmp_path / "t.csv").read_bytes() == b"# head\n1,2\ntail\n"

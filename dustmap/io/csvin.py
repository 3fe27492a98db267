"""Reading a CSV batch in chunks: bounded lines, bounded chunks, decimal cells only (``dustmap classify --input FILE.csv``)."""

from __future__ import annotations

import csv
import io
import os
import re
import stat
from typing import Iterator

import numpy as np

from .batch import DEFAULT_CHUNK, REQUIRED, BatchInputError, BatchReader, Chunk
from .yamlfile import clip, parse_number, short

__all__ = ["CsvReader", "MAX_LINE_CHARS", "CHUNK_CHARS", "bounded_lines", "decimal_column", "not_a_number"]

#: Longest CSV line accepted (characters); a longer one is an error, not a memory hog.
MAX_LINE_CHARS = 1 << 20
#: Characters of CSV text per chunk: memory stays bounded whatever the number of columns.
CHUNK_CHARS = 1 << 24
_NOT_DECIMAL = re.compile(r"[^0-9eE+\-. \t]")


class CsvReader(BatchReader):
    """Chunks of a CSV file (or of text on stdin).

    Before the header, lines starting with ``#`` are comments (dustmap's own
    CSV outputs start with a ``# dustmap {...}`` meta line, so they can be read
    back).  Only the five input columns of a row are kept; a chunk ends at
    ``chunk_rows`` rows or :data:`CHUNK_CHARS` characters, whichever comes
    first.  Text is UTF-8 (a byte-order mark is skipped), on stdin too.
    Cells are decimal numbers (:data:`dustmap.io.yamlfile.FLOAT_RE`, blanks
    around them allowed); ``nan``, ``inf``, ``1_000`` and the like are not
    numbers.
    """

    def __init__(self, source: str, chunk_rows: int = DEFAULT_CHUNK, stream=None, extra: tuple[str, ...] = ()):
        super().__init__(source, chunk_rows)
        self.unit = "bytes"
        self.extra = tuple(extra)  # optional columns, read where the header has them
        self.found: tuple[str, ...] = REQUIRED
        self._stream = stream
        self._reader = None
        self._regular = False
        if stream is None:
            try:
                st = os.stat(source)
            except OSError:
                st = None
            self._regular = st is not None and stat.S_ISREG(st.st_mode)
            self.total = st.st_size if self._regular else None

    def _err(self, msg: str) -> BatchInputError:
        return BatchInputError(f"{self.source}: {msg}")

    def capacity(self) -> int | None:
        """An upper bound of the number of data rows (the number of lines), or None for stdin and
        anything else that can be read only once (a FIFO, ``/dev/stdin``, a process substitution)."""
        if self._stream is not None or not self._regular:
            return None
        fh, _ = self._open_binary()
        count = 0
        with fh:
            while True:
                block = fh.read(1 << 24)
                if not block:
                    break
                count += block.count(b"\n")
        return count + 1

    def _open_binary(self):
        if self._stream is not None:
            buf = getattr(self._stream, "buffer", None)
            return (buf, False) if buf is not None else (self._stream, False)
        try:
            return open(self.source, "rb"), True
        except FileNotFoundError:
            raise self._err("input file not found") from None
        except IsADirectoryError:
            raise self._err("is a directory, not an input file") from None
        except OSError as exc:
            raise self._err(f"cannot open input file ({exc.strerror or exc.__class__.__name__})") from None

    def _lines(self, fh) -> Iterator[str]:
        """The text lines, each at most :data:`MAX_LINE_CHARS` long; ``#`` lines before the header are skipped.

        Skipped comment lines are yielded as empty lines so that the csv
        module's line numbers stay the file's.
        """
        preamble = True
        for line in bounded_lines(fh, self.source):
            self._chars += len(line)
            if preamble:
                if line.lstrip().startswith("#"):
                    yield "\n"
                    continue
                preamble = not line.strip()
            yield line

    def __iter__(self) -> Iterator[Chunk]:
        raw, close = self._open_binary()
        text = raw if isinstance(raw, io.TextIOBase) else io.TextIOWrapper(raw, encoding="utf-8-sig", newline="")
        self._chars = 0
        try:
            yield from self._read(text)
        except UnicodeDecodeError:
            raise self._err("not UTF-8 text (is it a CSV file?)") from None
        except csv.Error as exc:
            line = self._reader.line_num if self._reader is not None else "?"
            raise self._err(f"malformed CSV at line {line}: {exc}") from None
        finally:
            if text is not raw:
                text.detach()  # leave stdin's buffer open
            if close:
                raw.close()

    def _position(self, fh) -> int:
        return self._chars

    def _header(self, reader) -> tuple[list[int], int]:
        header = None
        for row in reader:
            if row and any(x.strip() for x in row):
                header = row
                break
        if header is None:
            raise self._err(f"empty input: expected a header row with columns {', '.join(REQUIRED)}")
        names = [h.strip().lower() for h in header]
        missing = [c for c in REQUIRED if c not in names]
        if missing:
            found = clip(", ".join(h.strip() for h in header) or "(none)", 200)
            raise self._err(
                f"missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)} in the header (found: {found})"
            )
        self.found = REQUIRED + tuple(c for c in self.extra if c in names)
        for c in self.found:
            if names.count(c) > 1:
                raise self._err(f"column '{c}' appears more than once in the header")
        return [names.index(c) for c in self.found], len(header)

    def _rows(self, reader, idx, ncol, start):
        """The next chunk's rows (the five input fields only) and their line numbers."""
        rows: list[list[str]] = []
        lines: list[int] = []
        chars0 = self._chars
        for row in reader:
            if not row or (len(row) == 1 and not row[0].strip()):
                continue  # empty line: not a data row
            if len(row) != ncol:
                raise self._err(
                    f"row {start + len(rows)} (line {reader.line_num}): expected {ncol} fields like the header, got {len(row)}"
                )
            rows.append([row[j] for j in idx])
            lines.append(reader.line_num)
            if len(rows) >= self.chunk_rows or self._chars - chars0 >= CHUNK_CHARS:
                break
        return rows, lines

    def _read(self, fh) -> Iterator[Chunk]:
        reader = self._reader = csv.reader(self._lines(fh))
        idx, ncol = self._header(reader)
        start = 1
        while True:
            rows, lines = self._rows(reader, idx, ncol, start)
            if not rows:
                break
            cols = list(zip(*rows))
            del rows
            arrays = [self._column(name, col, start, lines) for name, col in zip(self.found, cols)]
            del cols
            self.done = self._position(fh)
            extra = dict(zip(self.found[len(REQUIRED):], arrays[len(REQUIRED):]))
            yield Chunk(start, *arrays[: len(REQUIRED)], lines=np.asarray(lines, dtype=np.int64), extra=extra)
            start += len(lines)
        if self.total is not None:
            self.done = self.total

    def _column(self, name: str, col, start: int, lines) -> np.ndarray:
        """float64 values of one text column; a cell that is not a decimal number is an error naming its row."""
        values = decimal_column(col)
        if isinstance(values, int):
            raise self._err(f"row {start + values} (line {lines[values]}): column '{name}': {not_a_number(col[values])}")
        return values


def bounded_lines(fh, source: str, first: int = 1) -> Iterator[str]:
    """The lines of the text file ``fh``, each at most :data:`MAX_LINE_CHARS` characters long
    (a longer one is an error naming line ``first + k``, not a memory hog)."""
    number = first - 1
    while True:
        line = fh.readline(MAX_LINE_CHARS + 1)
        if not line:
            return
        number += 1
        if len(line) > MAX_LINE_CHARS:
            raise BatchInputError(f"{source}: line {number} is longer than {MAX_LINE_CHARS} characters")
        yield line


def decimal_column(col) -> np.ndarray | int:
    """float64 values of text cells that are decimal numbers (blanks around them allowed), or the
    index of the first cell that is not one (``nan``, ``1_000``, empty)."""
    try:
        values = np.array(col, dtype=np.float64)
        if not _NOT_DECIMAL.search("".join(col)):
            return values
    except (ValueError, TypeError):
        pass
    for k, s in enumerate(col):
        if parse_number(s) is None:
            return k
    return np.array([parse_number(s) for s in col], dtype=np.float64)  # pragma: no cover - numpy and FLOAT_RE agree


def not_a_number(cell: str) -> str:
    """What is wrong with a cell :func:`decimal_column` refused (its blanks stripped; others, NBSP, VT, shown)."""
    val = cell.strip(" \t")
    return "empty value" if not val.strip() else f"{short(val)} is not a number"

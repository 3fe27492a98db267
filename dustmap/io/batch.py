"""Batch input for ``dustmap classify --input``: chunked, memory-bounded readers of CSV and .npz.

Input
    * CSV (``.csv``, ``.txt`` or ``-`` for stdin): a header row naming at
      least the columns ``m1, m2, v, phi1, phi2`` (any order, case-insensitive,
      extra columns ignored), one collision per row.  Empty lines are skipped.
    * ``.npz``: 1-D numeric arrays ``m1, m2, v, phi1, phi2`` of equal length
      (plain or compressed); read member by member in chunks, never loaded whole.

    Row numbers in error messages are 1-based *data-row* numbers: "row 7" is
    the 7th collision after the header (empty lines are not counted); for CSV
    the physical line number of the file is given as well ("row 7 (line 9)"),
    for .npz the array index ("row 7 (index 6)").

The chunks are classified with one vectorized :func:`dustmap.classify` call
each (:func:`classify_chunks`); writing is :mod:`dustmap.io.writers`.
"""

from __future__ import annotations

import csv
import os
import sys
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Iterator

import numpy as np

from ..model.classify import InputError, classify, validate_inputs

__all__ = [
    "REQUIRED",
    "DEFAULT_CHUNK",
    "BatchInputError",
    "Chunk",
    "BatchReader",
    "CsvReader",
    "NpzReader",
    "open_reader",
    "classify_chunks",
]

#: Input columns / arrays.
REQUIRED: tuple[str, ...] = ("m1", "m2", "v", "phi1", "phi2")
#: Rows per chunk.
DEFAULT_CHUNK = 100_000


class BatchInputError(ValueError):
    """A batch input file is unreadable or has a bad row (message names file and row)."""


@dataclass
class Chunk:
    """One chunk of collisions: float64 arrays and their 1-based row numbers."""

    start: int  # 1-based data-row number of the first row
    m1: np.ndarray
    m2: np.ndarray
    v: np.ndarray
    phi1: np.ndarray
    phi2: np.ndarray
    lines: np.ndarray | None = None  # CSV: physical line numbers of the rows

    def __len__(self) -> int:
        return int(self.m1.size)

    @property
    def arrays(self) -> tuple[np.ndarray, ...]:
        return (self.m1, self.m2, self.v, self.phi1, self.phi2)

    def where(self, k: int) -> str:
        """Human-readable position of row ``k`` (0-based within the chunk)."""
        row = self.start + k
        if self.lines is not None:
            return f"row {row} (line {int(self.lines[k])})"
        return f"row {row} (index {row - 1})"


# ---------------------------------------------------------------------------
# readers
# ---------------------------------------------------------------------------
class BatchReader:
    """Iterate over an input file in chunks.

    ``total`` and ``done`` measure progress in ``unit`` ("bytes" or "rows");
    ``total`` is None when unknown (stdin).
    """

    def __init__(self, source: str, chunk_rows: int = DEFAULT_CHUNK):
        if chunk_rows < 1:
            raise ValueError("chunk_rows must be >= 1")
        self.source = source
        self.chunk_rows = int(chunk_rows)
        self.total: int | None = None
        self.done = 0
        self.unit = "rows"

    def __iter__(self) -> Iterator[Chunk]:  # pragma: no cover - abstract
        raise NotImplementedError


class CsvReader(BatchReader):
    def __init__(self, source: str, chunk_rows: int = DEFAULT_CHUNK, stream: IO[str] | None = None):
        super().__init__(source, chunk_rows)
        self.unit = "bytes"
        self._stream = stream
        self._reader = None
        if stream is None:
            try:
                self.total = os.path.getsize(source)
            except OSError:
                self.total = None

    def _err(self, msg: str) -> BatchInputError:
        return BatchInputError(f"{self.source}: {msg}")

    def _open(self):
        if self._stream is not None:
            return self._stream, False
        try:
            return open(self.source, encoding="utf-8-sig", newline=""), True
        except FileNotFoundError:
            raise self._err("input file not found") from None
        except IsADirectoryError:
            raise self._err("is a directory, not an input file") from None
        except OSError as exc:
            raise self._err(f"cannot open input file ({exc.strerror or exc.__class__.__name__})") from None

    def __iter__(self) -> Iterator[Chunk]:
        fh, close = self._open()
        try:
            yield from self._read(fh)
        except UnicodeDecodeError:
            raise self._err("not UTF-8 text (is it a CSV file?)") from None
        except csv.Error as exc:
            line = self._reader.line_num if self._reader is not None else "?"
            raise self._err(f"malformed CSV at line {line}: {exc}") from None
        finally:
            if close:
                fh.close()

    def _position(self, fh) -> int:
        try:
            return fh.buffer.tell()
        except (AttributeError, OSError, ValueError):
            return self.done

    def _read(self, fh) -> Iterator[Chunk]:
        reader = self._reader = csv.reader(fh)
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
            found = ", ".join(h.strip() for h in header) or "(none)"
            raise self._err(
                f"missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)} in the header (found: {found})"
            )
        for c in REQUIRED:
            if names.count(c) > 1:
                raise self._err(f"column '{c}' appears more than once in the header")
        idx = [names.index(c) for c in REQUIRED]
        ncol = len(header)
        start = 1
        while True:
            rows: list[list[str]] = []
            lines: list[int] = []
            for row in reader:
                if not row or (len(row) == 1 and not row[0].strip()):
                    continue  # empty line: not a data row
                rows.append(row)
                lines.append(reader.line_num)
                if len(rows) >= self.chunk_rows:
                    break
            if not rows:
                break
            chunk_lines = np.asarray(lines, dtype=np.int64)
            for k, row in enumerate(rows):
                if len(row) != ncol:
                    raise self._err(
                        f"row {start + k} (line {lines[k]}): expected {ncol} fields like the header, got {len(row)}"
                    )
            cols = list(zip(*rows))
            del rows
            arrays = []
            for name, j in zip(REQUIRED, idx):
                col = cols[j]
                try:
                    arrays.append(np.array(col, dtype=np.float64))
                except (ValueError, TypeError):
                    k = _first_unparsable(col)
                    val = col[k].strip()
                    what = "empty value" if not val else f"{val!r} is not a number"
                    raise self._err(f"row {start + k} (line {lines[k]}): column '{name}': {what}") from None
            del cols
            self.done = self._position(fh)
            yield Chunk(start, *arrays, lines=chunk_lines)
            start += len(lines)
        if self.total is not None:
            self.done = self.total


def _first_unparsable(col) -> int:
    for k, s in enumerate(col):
        try:
            float(s)
        except ValueError:
            return k
    return 0  # pragma: no cover - only called after a failed conversion


class NpzReader(BatchReader):
    """Read the five arrays of an .npz file member by member, chunk by chunk."""

    def __init__(self, source: str, chunk_rows: int = DEFAULT_CHUNK):
        super().__init__(source, chunk_rows)
        self.unit = "rows"

    def _err(self, msg: str) -> BatchInputError:
        return BatchInputError(f"{self.source}: {msg}")

    def __iter__(self) -> Iterator[Chunk]:
        try:
            zf = zipfile.ZipFile(self.source)
        except FileNotFoundError:
            raise self._err("input file not found") from None
        except IsADirectoryError:
            raise self._err("is a directory, not an input file") from None
        except (zipfile.BadZipFile, OSError):
            raise self._err("not a valid .npz file") from None
        with zf:
            members = {n[:-4]: n for n in zf.namelist() if n.endswith(".npy")}
            missing = [c for c in REQUIRED if c not in members]
            if missing:
                found = ", ".join(sorted(members)) or "(none)"
                raise self._err(
                    f"missing array{'s' if len(missing) > 1 else ''} {', '.join(missing)} (found: {found})"
                )
            handles, dtypes, n = [], [], None
            try:
                for name in REQUIRED:
                    fh = zf.open(members[name])
                    handles.append(fh)
                    shape, dtype = self._header(fh, name)
                    if n is None:
                        n = shape[0]
                    elif shape[0] != n:
                        raise self._err(f"arrays m1 and {name} have different lengths ({n} and {shape[0]})")
                    dtypes.append(dtype)
                self.total = n
                for s in range(0, n, self.chunk_rows):
                    k = min(self.chunk_rows, n - s)
                    arrays = []
                    for fh, dtype, name in zip(handles, dtypes, REQUIRED):
                        buf = fh.read(k * dtype.itemsize)
                        if len(buf) != k * dtype.itemsize:
                            raise self._err(f"array '{name}' is truncated")
                        arrays.append(np.frombuffer(buf, dtype=dtype).astype(np.float64))
                    self.done = s + k
                    yield Chunk(s + 1, *arrays)
            except (zipfile.BadZipFile, EOFError, OSError) as exc:
                raise self._err(f"corrupt .npz file ({exc.__class__.__name__})") from None
            finally:
                for fh in handles:
                    fh.close()

    def _header(self, fh, name):
        try:
            version = np.lib.format.read_magic(fh)
            if version == (1, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_1_0(fh)
            elif version == (2, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_2_0(fh)
            else:
                raise self._err(f"array '{name}' uses unsupported .npy format version {version}")
        except ValueError as exc:
            if isinstance(exc, BatchInputError):
                raise
            raise self._err(f"array '{name}' is not a valid .npy array") from None
        if dtype.hasobject or dtype.kind not in "fiu":
            raise self._err(f"array '{name}' has dtype {dtype}; expected numbers")
        if len(shape) != 1:
            raise self._err(f"array '{name}' must be 1-D, got shape {shape}")
        return shape, dtype


def open_reader(source: str, chunk_rows: int = DEFAULT_CHUNK, stdin: IO[str] | None = None) -> BatchReader:
    """A chunked reader for ``source`` (a .csv/.txt/.npz path, or ``-`` for CSV on stdin)."""
    if source == "-":
        return CsvReader("<stdin>", chunk_rows, stream=stdin if stdin is not None else sys.stdin)
    suffix = Path(source).suffix.lower()
    if suffix in (".csv", ".txt"):
        return CsvReader(source, chunk_rows)
    if suffix == ".npz":
        return NpzReader(source, chunk_rows)
    raise BatchInputError(f"{source}: unknown input format {suffix or '(no suffix)'!r}; use .csv or .npz")


# ---------------------------------------------------------------------------
# classification of chunks
# ---------------------------------------------------------------------------
def _first_bad_row(arrays) -> int:
    """Smallest k such that rows [0, k] fail :func:`validate_inputs` (bisection)."""

    def bad(k):
        try:
            validate_inputs(*(a[: k + 1] for a in arrays))
        except InputError:
            return True
        return False

    lo, hi = 0, arrays[0].size - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if bad(mid):
            hi = mid
        else:
            lo = mid + 1
    return lo


def classify_chunks(reader: BatchReader, params=None, r_m: float | None = None):
    """Yield ``(chunk, Classification)`` for each chunk; one :func:`classify` call per chunk.

    A bad row raises :class:`BatchInputError` naming the file, row and quantity.
    """
    for chunk in reader:
        try:
            c = classify(*chunk.arrays, params=params, r_m=r_m)
        except InputError:
            k = _first_bad_row(chunk.arrays)
            try:
                validate_inputs(*(a[k] for a in chunk.arrays))
            except InputError as exc:
                raise BatchInputError(f"{reader.source}: {chunk.where(k)}: {exc}") from None
            raise  # pragma: no cover - the chunk failed for a non-row reason
        yield chunk, c

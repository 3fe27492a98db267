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

The readers are :mod:`dustmap.io.csvin` and :mod:`dustmap.io.npzin`; the
chunks are evaluated with one vectorized :func:`dustmap.classify` (or
:func:`dustmap.outcome`) call each (:func:`evaluate_chunks`); writing is
:mod:`dustmap.io.writers`.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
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
    "open_reader",
    "evaluate_chunks",
    "classify_chunks",
]

#: Input columns / arrays.
REQUIRED: tuple[str, ...] = ("m1", "m2", "v", "phi1", "phi2")
#: Rows per chunk: one chunk of the library's own loop (:data:`dustmap.model.classify.CHUNK`, whose temporaries
#: stay in cache); 100 000 rows split into 65 536 + 34 464 and ran a few per cent slower.
DEFAULT_CHUNK = 1 << 16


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
    extra: dict = field(default_factory=dict)  # optional columns the reader was asked for and found (float64)
    crcs: dict = field(default_factory=dict)  # name -> CRC-32 of that (read-only) array's bytes, where the reader computed it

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


def open_reader(source: str, chunk_rows: int = DEFAULT_CHUNK, stdin: IO[str] | None = None,
                extra: tuple[str, ...] = ()) -> BatchReader:
    """A chunked reader for ``source`` (a .csv/.txt/.npz path, or ``-`` for CSV on stdin).

    ``extra``: optional numeric columns (e.g. ``"weight"``) read into
    :attr:`Chunk.extra` where the file has them.
    """
    from .csvin import CsvReader
    from .npzin import NpzReader

    if source == "-":
        stream = stdin if stdin is not None else sys.stdin
        if stream is None:  # started with stdin closed (<&-): not a file named "<stdin>"
            raise BatchInputError("<stdin>: cannot read input (stdin is closed)")
        return CsvReader("<stdin>", chunk_rows, stream=stream, extra=extra)
    suffix = Path(source).suffix.lower()
    if suffix in (".csv", ".txt"):
        return CsvReader(source, chunk_rows, extra=extra)
    if suffix == ".npz":
        return NpzReader(source, chunk_rows, extra=extra)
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


def evaluate_chunks(reader: BatchReader, fn=classify, params=None, r_m: float | None = None):
    """Yield ``(chunk, fn(chunk))`` for each chunk: one vectorized :func:`dustmap.classify`
    (or :func:`dustmap.outcome`) call per chunk.

    A bad row raises :class:`BatchInputError` naming the file, row and quantity.
    """
    for chunk in reader:
        try:
            result = fn(*chunk.arrays, params=params, r_m=r_m)
        except InputError:
            k = _first_bad_row(chunk.arrays)
            try:
                validate_inputs(*(a[k] for a in chunk.arrays))
            except InputError as exc:
                raise BatchInputError(f"{reader.source}: {chunk.where(k)}: {exc}") from None
            raise  # pragma: no cover - the chunk failed for a non-row reason
        yield chunk, result


def classify_chunks(reader: BatchReader, params=None, r_m: float | None = None):
    """:func:`evaluate_chunks` with :func:`dustmap.classify`."""
    return evaluate_chunks(reader, classify, params, r_m)

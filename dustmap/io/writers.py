"""Batch output: CSV, JSON (one array), JSON lines or .npz, one row/object per input row, in input order.

The columns are :mod:`dustmap.io.columns`; every output says what it is
(:mod:`dustmap.io.meta`: schema, dustmap version, parameter set).  Files are
written through :class:`dustmap.io.atomic.AtomicOutput`: complete or absent.

* CSV: a ``# dustmap {...}`` meta line, the header, one row per collision
  (formatted column-wise by :mod:`dustmap.io.textrows`).
* JSON / JSON lines: the records of :mod:`dustmap.io.records` (classify rows
  are formatted column-wise by :mod:`dustmap.io.jsonlines`).
* ``.npz``: float64 and bool columns, int8 codes with a ``<name>_legend``
  member each (``names = d["label_legend"][d["label"]]``), and a ``meta``
  member.  Streamed into the archive in one pass (:class:`~dustmap.io.npzstream.NpzStream`)
  when the number of rows is known beforehand (``.npz`` input, a CSV file);
  from stdin the columns are spooled beside the output first.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import IO

import numpy as np

from .atomic import AtomicOutput, signals_deferred
from .batch import BatchInputError, Chunk
from .columns import (
    CLASSIFY_COLUMNS,
    INPUT_COLUMNS,
    LEGENDS,
    OUTCOME_COLUMNS,
    SUPPORT_COLUMNS,
    classify_columns,
    outcome_columns,
    support_columns,
)
from .meta import CSV_META_PREFIX, meta, meta_json
from .npzstream import NpzStream
from .textfmt import bool_texts, code_texts, float_texts

__all__ = ["BatchSpec", "output_format", "open_writer", "CsvWriter", "JsonWriter", "NpzWriter"]


@dataclass(frozen=True)
class BatchSpec:
    """What a batch command writes: ``kind`` ("classify" or "outcome"), the parameter set, the input echo."""

    kind: str
    params: object
    echo: bool = True
    support: bool = False

    @property
    def names(self) -> tuple[str, ...]:
        """The output columns, in order."""
        cols = CLASSIFY_COLUMNS if self.kind == "classify" else OUTCOME_COLUMNS
        return (INPUT_COLUMNS if self.echo else ()) + cols + (SUPPORT_COLUMNS if self.support else ())

    def meta(self, table: bool) -> dict:
        return meta(f"{self.kind}-table" if table else self.kind, self.params)

    def columns(self, chunk: Chunk, result):
        if self.kind == "classify":
            cols = classify_columns(chunk, result, self.echo)
        else:
            cols = outcome_columns(chunk, result, self.echo)
        if self.support:
            cols += support_columns(result if self.kind == "classify" else result.classification)
        return cols

    def json_text(self, chunk: Chunk, result, sep: bytes) -> list:
        """The JSON text of the rows' records (with the meta keys and the row number) joined by ``sep``, in pieces."""
        meta_text = meta_json(self.kind, self.params)
        if self.kind == "classify":
            from .jsonlines import classification_jsonl

            passes = classification_jsonl(result, chunk.start, meta_text, self.echo, self.support, sep)
        else:
            from .outcomelines import outcome_jsonl

            passes = outcome_jsonl(result, self.params, chunk.start, meta_text, self.echo, self.support, sep)
        return [p for head, body in passes for p in (sep, head, body)][1:]


_SUFFIX_FORMATS = {".csv": "csv", ".json": "json", ".jsonl": "jsonl", ".ndjson": "jsonl", ".npz": "npz"}


def output_format(output: str | None, fmt: str | None, jsonl: bool) -> str:
    """Resolve the output format: "csv", "json", "jsonl" or "npz".

    ``output``'s suffix decides for files; ``fmt``/``jsonl`` (the command-line
    options) must agree with it if given.  Stdout defaults to CSV.
    """
    want = "jsonl" if jsonl else fmt
    if output is None or output == "-":
        if want == "npz":
            raise BatchInputError("npz output needs --output FILE.npz")
        return want or "csv"
    suffix = Path(output).suffix.lower()
    if suffix not in _SUFFIX_FORMATS:
        raise BatchInputError(
            f"{output}: unknown output format {suffix or '(no suffix)'!r}; use .csv, .json, .jsonl or .npz"
        )
    got = _SUFFIX_FORMATS[suffix]
    if want is not None and want != got and not (want == "json" and got == "jsonl"):
        raise BatchInputError(f"{output}: suffix {suffix} names {got} output, which conflicts with the requested {want}")
    return got


class _Writer:
    def write(self, chunk: Chunk, result) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def close(self) -> None:
        pass

    def abort(self) -> None:
        """Release what the writer holds after a failure (nothing to flush)."""


def _texts(col) -> list[str]:
    """A column's texts one by one (the CSV cells; ``dustmap check`` compares with them)."""
    if col.legend is not None:
        return code_texts(col.values, col.legend)
    if col.values.dtype.kind == "b":
        return bool_texts(col.values)
    return float_texts(col.values)


class CsvWriter(_Writer):
    """CSV: the meta line, the header, the rows; written with the first rows (or at close),
    so a batch failing in its first chunk prints nothing."""

    def __init__(self, fh: IO[str], spec: BatchSpec):
        self.fh = fh
        self.spec = spec
        self._header = False

    def _write_header(self):
        if not self._header:
            self.fh.write(CSV_META_PREFIX + json.dumps(self.spec.meta(table=True), allow_nan=False) + "\n")
            self.fh.write(",".join(self.spec.names) + "\n")
            self._header = True

    def write(self, chunk, result):
        from .textrows import csv_passes, write_bytes

        for part in csv_passes(self.spec.columns(chunk, result), reuse=True):  # each piece written before the next is made
            self._write_header()
            write_bytes(self.fh, part)

    def close(self):
        self._write_header()


class JsonWriter(_Writer):
    """A JSON array (``lines=False``) or JSON lines of per-collision records."""

    def __init__(self, fh: IO[str], spec: BatchSpec, lines: bool = False):
        self.fh = fh
        self.spec = spec
        self.lines = lines
        self.n = 0

    def write(self, chunk, result):
        from .textrows import write_bytes

        if not len(chunk):
            return
        pieces = self.spec.json_text(chunk, result, b"\n" if self.lines else b",\n")
        if not self.lines:  # the records, one a line, separated by commas
            write_bytes(self.fh, b"[\n" if self.n == 0 else b",\n")
        for piece in pieces:
            write_bytes(self.fh, piece)
        if self.lines:
            write_bytes(self.fh, b"\n")
        self.n += len(chunk)

    def close(self):
        if not self.lines:
            self.fh.write("[]\n" if self.n == 0 else "\n]\n")


_BOOL_COLUMNS = ("first_is_projectile", "in_model_domain")


def _npz_dtype(name: str) -> np.dtype:
    """Archive dtype of a column: int8 codes (legend columns), bool, or float64."""
    if name in LEGENDS:
        return np.dtype("i1")
    return np.dtype("?") if name in _BOOL_COLUMNS else np.dtype("f8")


def _npz_extra(spec: BatchSpec) -> dict:
    extra = {f"{name}_legend": np.array(legend) for name, legend in LEGENDS.items()}
    extra["meta"] = np.array(json.dumps(spec.meta(table=True), allow_nan=False))
    return extra


class NpzWriter(_Writer):
    """The ``.npz`` output: streamed (:class:`NpzStream`) when ``capacity`` is known, else spooled in ``spool_dir``."""

    def __init__(self, fh, spec: BatchSpec, capacity: int | None, spool_dir: str | None = None):
        self.fh = fh  # binary, seekable
        self.spec = spec
        self.capacity = capacity
        self.spool_dir = spool_dir
        self.stream = None
        self.spool = None

    def _layout(self):
        return [(name, _npz_dtype(name)) for name in self.spec.names]

    def write(self, chunk, result):
        if self.stream is None and self.spool is None:
            if self.capacity is not None:
                self.stream = NpzStream(self.fh, self._layout(), self.capacity)
            else:
                self.spool = _Spool(self._layout(), self.spool_dir)
        target = self.stream if self.stream is not None else self.spool
        if self.stream is not None and self.stream.n + len(chunk) > self.stream.capacity:
            raise BatchInputError(
                f"the input has more rows than the {self.stream.capacity} counted before the run (is it being written to?)"
            )
        cols = self.spec.columns(chunk, result)
        # the echoed input: the reader's checksums of those very arrays (npz input), not computed again
        crcs = {c.name: chunk.crcs[c.name] for c in cols if c.name in chunk.crcs and c.values is getattr(chunk, c.name)}
        target.append({c.name: c.values for c in cols}, crcs)

    def close(self):
        if self.stream is None and self.spool is None:  # no rows: an empty table of the right columns
            self.stream = NpzStream(self.fh, self._layout(), 0)
        if self.spool is not None:
            self.stream = NpzStream(self.fh, self.spool.layout, self.spool.n)
            self.spool.replay(self.stream)
        self.stream.close(_npz_extra(self.spec))
        self.abort()

    def abort(self):
        if self.spool is not None:
            self.spool.cleanup()


class _Spool:
    """Columns in raw temporary files (a hidden folder beside the output), for input of unknown length."""

    def __init__(self, layout, where: str | None):
        self.layout = layout
        with signals_deferred():  # the folder exists only with its name remembered
            self.dir = tempfile.TemporaryDirectory(prefix=".dustmap-spool-", dir=where)
        self.files = {}
        try:
            for name, _ in layout:
                self.files[name] = open(os.path.join(self.dir.name, name), "wb")
        except BaseException:
            self.cleanup()
            raise
        self.dtypes = dict(layout)
        self.n = 0

    def append(self, arrays, crcs=None) -> None:
        for name, a in arrays.items():
            self.files[name].write(np.ascontiguousarray(a, dtype=self.dtypes[name]))
        self.n += len(next(iter(arrays.values())))

    def replay(self, stream: NpzStream, rows: int = 1 << 16) -> None:
        """Copy the spooled columns into ``stream``, ``rows`` at a time for all columns together
        (an outcome row is ~50 columns: 1 Mi rows at a time held 400 MB)."""
        for f in self.files.values():
            f.close()
        handles = {name: open(os.path.join(self.dir.name, name), "rb") for name, _ in self.layout}
        try:
            for _ in range(0, self.n, rows):
                stream.append({name: np.frombuffer(h.read(rows * self.dtypes[name].itemsize), self.dtypes[name]) for name, h in handles.items()})
        finally:
            for h in handles.values():
                h.close()

    def cleanup(self) -> None:
        for f in self.files.values():
            f.close()
        self.dir.cleanup()


class open_writer:
    """Context manager: a writer for ``fmt`` on ``output`` (a path) or on ``stdout``.

    Files go through :class:`~dustmap.io.atomic.AtomicOutput`: the output
    appears (renamed from a temporary file beside it) only when every row was
    written and the writer closed without error; otherwise nothing is left.
    ``capacity``: an upper bound of the number of rows, if known (lets the
    .npz writer stream).
    """

    def __init__(self, fmt: str, output: str | None, spec: BatchSpec, capacity: int | None = None, stdout: IO[str] | None = None):
        self.fmt = fmt
        self.output = None if output in (None, "-") else output
        self.spec = spec
        self.capacity = capacity
        self.stdout = stdout if stdout is not None else sys.stdout
        self._atomic: AtomicOutput | None = None

    def __enter__(self) -> _Writer:
        if self.output is None:
            fh = self.stdout
        else:
            self._atomic = AtomicOutput(self.output, binary=self.fmt == "npz")
            try:
                self._atomic.__enter__()
            except OSError as exc:
                raise BatchInputError(f"{self.output}: cannot write output ({exc.strerror or exc.__class__.__name__})") from None
            fh = self._atomic.file
        try:
            if self.fmt == "npz" and not fh.seekable():  # a FIFO written in place
                raise BatchInputError(f"{self.output}: cannot write output (an .npz is written by seeking: a file, not a pipe)")
            if self.fmt == "csv":
                self.writer = CsvWriter(fh, self.spec)
            elif self.fmt in ("json", "jsonl"):
                self.writer = JsonWriter(fh, self.spec, lines=self.fmt == "jsonl")
            else:
                self.writer = NpzWriter(fh, self.spec, self.capacity, str(self._atomic.target.parent))
        except BaseException:  # __exit__ runs only after a successful __enter__
            if self._atomic is not None:
                self._atomic.discard()
            raise
        return self.writer

    def __exit__(self, exc_type, exc, tb):
        try:
            if exc_type is None:
                self.writer.close()
        except BaseException:  # a failed close (full disk, interrupt): nothing is kept
            with signals_deferred():
                self.writer.abort()
                if self._atomic is not None:
                    self._atomic.discard()
            raise
        if exc_type is not None:
            with signals_deferred():
                self.writer.abort()
        if self._atomic is not None:
            self._atomic.__exit__(exc_type, exc, tb)
        else:
            self.stdout.flush()
        return False

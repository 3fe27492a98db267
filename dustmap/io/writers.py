"""Batch output: CSV, JSON (one array), JSON lines or .npz, one row/object per input row, in input order.

The output columns (CSV header, .npz array names) are :data:`COLUMNS`.  Files
are written through :class:`dustmap.io.atomic.AtomicOutput`: complete or
absent.  Serialization to CSV/npz works on whole columns.
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
import zipfile
from pathlib import Path
from typing import IO

import numpy as np

from ..model.collision_types import TYPES
from ..model.outcomes import GROWTH, LABELS
from .atomic import AtomicOutput
from .batch import REQUIRED, BatchInputError, Chunk

__all__ = [
    "COLUMNS",
    "chunk_columns",
    "output_format",
    "open_writer",
    "CsvWriter",
    "JsonWriter",
    "NpzWriter",
]

#: Output columns (CSV header, .npz array names), in order.
COLUMNS: tuple[str, ...] = REQUIRED + (
    "type",
    "label",
    "probability",
    "alt_label",
    "alt_probability",
    "growth",
    "alt_growth",
    "p_breakup",
    "first_is_projectile",
)

_FLOAT_COLS = REQUIRED + ("probability", "alt_probability", "p_breakup")
_NPZ_DTYPES = {
    **{k: np.dtype("f8") for k in _FLOAT_COLS},
    "type": np.dtype("U2"),
    "label": np.dtype("U2"),
    "alt_label": np.dtype("U2"),
    "growth": np.dtype("U6"),
    "alt_growth": np.dtype("U6"),
    "first_is_projectile": np.dtype("?"),
}


def chunk_columns(chunk: Chunk, c) -> dict[str, np.ndarray]:
    """The output columns (:data:`COLUMNS`) of a classified chunk, as arrays."""
    labels = np.asarray(LABELS)
    growth = np.asarray(GROWTH)
    lab, alt = np.asarray(c.label), np.asarray(c.alt_label)
    g, ag = np.asarray(c.growth), np.asarray(c.alt_growth)
    p = np.asarray(c.p_label, dtype=float)
    # Same order as the JSON outcome list: the more probable outcome first,
    # outcomes of probability 0 left out.
    swap = (alt >= 0) & (1.0 - p > p)
    lab, alt = np.where(swap, alt, lab), np.where(swap, lab, alt)
    g, ag = np.where(swap, ag, g), np.where(swap, g, ag)
    p = np.where(swap, 1.0 - p, p)
    has_alt = (alt >= 0) & (p < 1.0)
    b1 = LABELS.index("B1")
    p_b1 = np.where(lab == b1, p, 0.0) + np.where(has_alt & (alt == b1), 1.0 - p, 0.0)
    return {
        "m1": chunk.m1,
        "m2": chunk.m2,
        "v": chunk.v,
        "phi1": chunk.phi1,
        "phi2": chunk.phi2,
        "type": np.asarray(TYPES)[c.ctype],
        "label": labels[lab],
        "probability": p,
        "alt_label": np.where(has_alt, labels[alt], ""),
        "alt_probability": np.where(has_alt, 1.0 - p, 0.0),
        "growth": growth[g],
        "alt_growth": np.where(has_alt, growth[ag], ""),
        "p_breakup": p_b1 * c.p_frag,
        "first_is_projectile": np.asarray(c.first_is_projectile, dtype=bool),
    }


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
    def write(self, chunk: Chunk, c) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def close(self) -> None:
        pass

    def abort(self) -> None:
        """Release what the writer holds after a failure (nothing to flush)."""


def _text_col(a: np.ndarray) -> list[str]:
    if a.dtype.kind == "f":
        return list(map(repr, a.tolist()))
    if a.dtype.kind == "b":
        return ["true" if x else "false" for x in a.tolist()]
    return a.tolist()


class CsvWriter(_Writer):
    """CSV with the header :data:`COLUMNS`; the header is written with the first
    rows (or at close), so a batch failing in its first chunk prints nothing."""

    def __init__(self, fh: IO[str]):
        self.fh = fh
        self._header = False

    def _write_header(self):
        if not self._header:
            self.fh.write(",".join(COLUMNS) + "\n")
            self._header = True

    def write(self, chunk, c):
        cols = chunk_columns(chunk, c)
        text = [_text_col(cols[k]) for k in COLUMNS]
        self._write_header()
        self.fh.write("".join(",".join(r) + "\n" for r in zip(*text)))

    def close(self):
        self._write_header()


class JsonWriter(_Writer):
    """A JSON array (``lines=False``) or JSON lines of per-collision records."""

    def __init__(self, fh: IO[str], lines: bool = False):
        self.fh = fh
        self.lines = lines
        self.n = 0

    def write(self, chunk, c):
        from .records import classification_records

        parts = []
        for rec in classification_records(c, start_row=chunk.start):
            s = json.dumps(rec, allow_nan=False)
            if self.lines:
                parts.append(s + "\n")
            else:
                parts.append(("[\n" if self.n == 0 else ",\n") + s)
            self.n += 1
        self.fh.write("".join(parts))

    def close(self):
        if not self.lines:
            self.fh.write("[]\n" if self.n == 0 else "\n]\n")


class NpzWriter(_Writer):
    """Write columns to raw temporary files, then assemble an uncompressed .npz."""

    def __init__(self, fh):
        self.fh = fh  # binary file object
        self.tmp = tempfile.TemporaryDirectory(prefix="dustmap-npz-")
        self.files = {k: open(os.path.join(self.tmp.name, k), "wb") for k in COLUMNS}
        self.n = 0

    def write(self, chunk, c):
        cols = chunk_columns(chunk, c)
        for k in COLUMNS:
            self.files[k].write(np.ascontiguousarray(cols[k], dtype=_NPZ_DTYPES[k]).tobytes())
        self.n += len(chunk)

    def close(self):
        try:
            with zipfile.ZipFile(self.fh, "w", zipfile.ZIP_STORED, allowZip64=True) as zf:
                for k in COLUMNS:
                    self.files[k].close()
                    with zf.open(k + ".npy", "w", force_zip64=True) as out:
                        header = {"descr": np.lib.format.dtype_to_descr(_NPZ_DTYPES[k]), "fortran_order": False, "shape": (self.n,)}
                        np.lib.format.write_array_header_1_0(out, header)
                        with open(os.path.join(self.tmp.name, k), "rb") as src:
                            while True:
                                buf = src.read(1 << 22)
                                if not buf:
                                    break
                                out.write(buf)
        finally:
            self.abort()

    def abort(self):
        for f in self.files.values():
            f.close()
        self.tmp.cleanup()


class open_writer:
    """Context manager: a writer for ``fmt`` on ``output`` (a path) or on ``stdout``.

    Files go through :class:`~dustmap.io.atomic.AtomicOutput`: the output
    appears (renamed from a temporary file beside it) only when every row was
    written and the writer closed without error; otherwise nothing is left.
    """

    def __init__(self, fmt: str, output: str | None, stdout: IO[str] | None = None):
        self.fmt = fmt
        self.output = None if output in (None, "-") else output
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
        if self.fmt == "csv":
            self.writer = CsvWriter(fh)
        elif self.fmt in ("json", "jsonl"):
            self.writer = JsonWriter(fh, lines=self.fmt == "jsonl")
        else:
            self.writer = NpzWriter(fh)
        return self.writer

    def __exit__(self, exc_type, exc, tb):
        try:
            if exc_type is None:
                self.writer.close()
            else:
                self.writer.abort()
        except BaseException:
            if self._atomic is not None:
                self._atomic.discard()
            raise
        if self._atomic is not None:
            self._atomic.__exit__(exc_type, exc, tb)
        else:
            self.stdout.flush()
        return False

"""The readers of :mod:`dustmap.io.check`, one per stored format: JSON / JSON lines, CSV, ``.npz``.

Each reads the stored output in chunks, recomputes the chunk with the library
and compares; text written by this dustmap for the same numbers is identical,
so only records whose text differs are compared field by field.
"""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import numpy as np

from .batch import BatchInputError, Chunk
from .check import CheckError, CheckReport, Difference, _close, compare_values, kind_of, resolve_params
from .columns import INPUT_COLUMNS
from .meta import CSV_META_PREFIX, read_csv_meta
from .yamlfile import parse_number

__all__ = ["FORMATS", "reader_for"]

_SUFFIX = {".json": "json", ".jsonl": "jsonl", ".ndjson": "jsonl", ".csv": "csv", ".npz": "npz"}
_INPUT = re.compile(r'"input": \{"m1": ([^,]+), "m2": ([^,]+), "v": ([^,]+), "phi1": ([^,]+), "phi2": ([^}]+)\}')
_MAX_JSON_BYTES = 1 << 26
#: Largest ``meta`` member of an .npz read (dustmap writes a few hundred bytes).
_MAX_META_BYTES = 1 << 20


def reader_for(path: Path) -> str:
    fmt = _SUFFIX.get(path.suffix.lower())
    if fmt is None:
        raise CheckError(f"{path}: unknown format {path.suffix or '(no suffix)'!r}; use .json, .jsonl, .csv or .npz")
    return fmt


def _compute(kind: str, arrays, params, path, first: int = 1):
    """The library's result for the stored inputs; a stored input it refuses is named by its record number."""
    from ..model.classify import InputError, classify, validate_inputs
    from ..model.outcome import outcome
    from .batch import _first_bad_row

    fn = classify if kind in ("classify", "classify-table") else outcome
    try:
        return fn(*arrays, params=params)
    except InputError:
        k = _first_bad_row(arrays)
        try:
            validate_inputs(*(a[k] for a in arrays))
        except InputError as exc:
            raise CheckError(f"{path}: record {first + k}: the stored input cannot be recomputed: {exc}") from None
        raise  # pragma: no cover - the chunk failed for a non-row reason


def _add(report: CheckReport, row: int, fields, max_report: int) -> None:
    if fields:
        report.differing += 1
        if len(report.differences) < max_report:
            report.differences.append(Difference(row, fields))


# --------------------------------------------------------------------------
# JSON records
# --------------------------------------------------------------------------
def _regenerate(kind: str, result, params, meta: dict, rows: list[int | None], support: bool) -> list[str]:
    """The JSON text of the records of ``result`` as dustmap writes them (with ``meta``, ``rows``, ``"support"``)."""
    if kind == "classify" and all(r is not None for r in rows) and rows == list(range(rows[0], rows[0] + len(rows))):
        from .jsonlines import classification_lines

        return classification_lines(result, rows[0], json.dumps(meta, allow_nan=False), support=support)
    from .records import classification_record, outcome_record

    out = []
    for i, row in enumerate(rows):
        if kind == "classify":
            rec = classification_record(result, i, meta, row, support=support)
        else:
            rec = outcome_record(result, params, i, meta, row, support=support)
        out.append(json.dumps(rec, allow_nan=False))
    return out


def _parse_inputs(path, lines: list[str], first: int) -> np.ndarray:
    """The five inputs of JSON record texts (a regex; json.loads where it does not match)."""
    values = []
    for k, line in enumerate(lines):
        m = _INPUT.search(line)
        got = [parse_number(x) for x in m.groups()] if m is not None else [None]
        if None in got:
            try:
                inp = json.loads(line)["input"]
                got = [inp[c] for c in INPUT_COLUMNS]
            except (ValueError, KeyError, TypeError):
                raise CheckError(
                    f"{path}: record {first + k} has no 'input' (written with --no-echo?) or is not a dustmap record"
                ) from None
            if not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in got):
                raise CheckError(f"{path}: record {first + k}: the stored input is not five numbers")
        values.append(got)
    return np.array(values, dtype=float).reshape(-1, 5).T


def _json_chunks(path: Path, chunk_rows: int):
    """Chunks of record texts of a JSON-lines file or a dustmap JSON array (one record per line).

    Lines are bounded (:func:`dustmap.io.csvin.bounded_lines`); a JSON array
    must end with its closing ``]`` (else the file was cut short).
    """
    from .csvin import bounded_lines

    with open(path, encoding="utf-8-sig") as fh:
        lines = bounded_lines(fh, str(path))
        first = next(lines, "")
        array = first.strip() == "["
        closed = False

        def records():
            nonlocal closed
            if not array and first.strip():
                yield first.strip()
            for line in lines:
                text = line.strip()
                if array:
                    if closed and text:
                        raise CheckError(f"{path}: text after the closing ']' of the JSON array")
                    closed = closed or text == "]"
                    text = "" if closed else text.rstrip(",")
                if text:
                    yield text

        yield from _chunks(records(), chunk_rows, len)
        if array and not closed:
            raise CheckError(f"{path}: the JSON array has no closing ']' (the file was cut short?)")


def _chunks(items, chunk_rows: int, size):
    """Lists of consecutive ``items``: at most ``chunk_rows`` of them, and a chunk ends once its
    ``size`` (characters) reaches :data:`dustmap.io.csvin.CHUNK_CHARS`, as the batch reader's chunks
    do (long lines must not make a chunk of ``chunk_rows`` a memory hog)."""
    from . import csvin

    chunk, chars = [], 0
    for item in items:
        chunk.append(item)
        chars += size(item)
        if len(chunk) >= chunk_rows or chars >= csvin.CHUNK_CHARS:
            yield chunk
            chunk, chars = [], 0
    if chunk:
        yield chunk


def _check_json_lines(path, params, rtol, chunk_rows, max_report) -> CheckReport:
    report = None
    number = 0
    try:
        for lines in _json_chunks(path, chunk_rows):
            if report is None:
                try:
                    head = json.loads(lines[0])
                except ValueError:
                    raise CheckError(f"{path}: not a dustmap JSON output") from None
                report = _start_report(path, head, params, "json")
                meta = {k: head[k] for k in ("schema", "dustmap", "params")}
                numbered = isinstance(head, dict) and "row" in head  # a batch: rows 1, 2, ... in order
                support = "support" in head  # --support (batch) or a single collision
            arrays = _parse_inputs(path, lines, number + 1)
            rows = list(range(number + 1, number + 1 + len(lines))) if numbered else [None] * len(lines)
            result = _compute(report.kind, arrays, report.params, path, number + 1)
            now = _regenerate(report.kind, result, report.params, meta, rows, support)
            for a, b in zip(lines, now):
                number += 1
                if a != b:
                    try:
                        stored = json.loads(a)
                    except ValueError:
                        raise CheckError(f"{path}: record {number} is not JSON (the file was cut short or edited?)") from None
                    _add(report, number, compare_values(stored, json.loads(b), rtol), max_report)
            report.records += len(lines)
    except BatchInputError as exc:  # an over-long line
        raise CheckError(str(exc)) from None
    if report is None:
        raise CheckError(f"{path}: no records")
    return report


def _start_report(path, head: dict, params, fmt: str) -> CheckReport:
    if not isinstance(head, dict) or "schema" not in head:
        raise CheckError(f"{path}: no dustmap meta (schema, dustmap, params); not a dustmap output of this version")
    kind = kind_of(head)
    given, note = resolve_params(head, params, Path(path).parent)
    return CheckReport(str(path), kind, fmt, {k: head.get(k) for k in ("schema", "dustmap", "params")}, given, params_note=note)


def _check_json(path, params, rtol, chunk_rows, max_report) -> CheckReport:
    with open(path, encoding="utf-8-sig") as fh:
        first = fh.readline(1 << 20).strip()
    if first == "[" or first.startswith("{\"schema\""):  # dustmap's batch layout: one record per line
        return _check_json_lines(path, params, rtol, chunk_rows, max_report)
    if Path(path).stat().st_size > _MAX_JSON_BYTES:
        raise CheckError(f"{path}: a pretty-printed JSON file larger than 64 MiB; write batches as JSON lines")
    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8-sig"))
    except ValueError as exc:
        raise CheckError(f"{path}: not JSON ({exc})") from None
    records = doc if isinstance(doc, list) else [doc]
    if not records:
        raise CheckError(f"{path}: no records")
    report = _start_report(path, records[0], params, "json")
    arrays = _parse_inputs(path, [json.dumps(r) for r in records], 1)
    numbered = "row" in records[0]
    rows = list(range(1, len(records) + 1)) if numbered else [None] * len(records)
    now = _regenerate(report.kind, _compute(report.kind, arrays, report.params, path), report.params, report.stored_meta, rows,
                      "support" in records[0])
    for k, (rec, b) in enumerate(zip(records, now)):
        _add(report, k + 1, compare_values(rec, json.loads(b), rtol), max_report)
    report.records = len(records)
    return report


# --------------------------------------------------------------------------
# tables: CSV and .npz
# --------------------------------------------------------------------------
def _table_spec(path, meta, params, fmt, names):
    from .columns import SUPPORT_COLUMNS
    from .writers import BatchSpec

    report = _start_report(path, meta, params, fmt)
    if not report.kind.endswith("-table"):
        raise CheckError(f"{path}: schema {meta['schema']} is not a table")
    support = all(name in names for name in SUPPORT_COLUMNS)  # written with --support
    return report, BatchSpec(report.kind[: -len("-table")], report.params, support=support)


def _check_header(path, names, spec) -> None:
    """The stored columns must be this version's, in its order; columns it adds may be missing.

    Within one schema version columns may be added, never removed or renamed
    (docs/cli.md): an output of an older dustmap of the same schema lacks the
    newer columns, which are then not compared.
    """
    names = list(names)
    if names == list(spec.names):
        return
    if names and names == [n for n in spec.names[len(INPUT_COLUMNS):] if n in names]:
        raise CheckError(f"{path}: written with --no-echo: the collisions are not in the file, nothing to recompute")
    if names[: len(INPUT_COLUMNS)] == list(INPUT_COLUMNS) and names == [n for n in spec.names if n in names]:
        return
    raise CheckError(f"{path}: the columns are not those of {spec.kind} (schema {spec.meta(True)['schema']})")


def _check_csv(path, params, rtol, chunk_rows, max_report) -> CheckReport:
    from .csvin import bounded_lines, decimal_column, not_a_number
    from .writers import _texts

    with open(path, encoding="utf-8-sig", newline="") as fh:
        lines = bounded_lines(fh, str(path))
        reader = None
        try:
            meta = read_csv_meta(next(lines, "").rstrip("\r\n"))
            if meta is None:
                raise CheckError(f"{path}: no '{CSV_META_PREFIX.strip()} {{...}}' meta line; not a dustmap CSV output of this version")
            reader = csv.reader(lines)
            header = next(reader, [])
            report, spec = _table_spec(path, meta, params, "csv", header)
            _check_header(path, header, spec)
            width = len(header)
            for rows in _chunks((r for r in reader if r), chunk_rows, lambda r: sum(map(len, r)) + len(r)):
                for k, r in enumerate(rows):
                    if len(r) != width:
                        raise CheckError(f"{path}: row {report.records + k + 1} has {len(r)} fields, the header {width} (the file was cut short or edited?)")
                arrays = []
                for j, name in enumerate(INPUT_COLUMNS):
                    col = [r[j] for r in rows]
                    values = decimal_column(col)
                    if isinstance(values, int):
                        raise CheckError(f"{path}: row {report.records + values + 1}: column '{name}': {not_a_number(col[values])}")
                    arrays.append(values)
                result = _compute(spec.kind, arrays, report.params, path, report.records + 1)
                computed = {col.name: col for col in spec.columns(Chunk(report.records + 1, *arrays), result)}
                now = [_texts(computed[name]) for name in header]  # the stored columns only
                for k, row in enumerate(rows):
                    fields = [(n, a, b[k]) for n, a, b in zip(header, row, now) if a != b[k] and not _same_number(a, b[k], rtol)]
                    _add(report, report.records + k + 1, fields, max_report)
                report.records += len(rows)
        except csv.Error as exc:
            line = reader.line_num + 1 if reader is not None else 1  # the reader starts after the meta line
            raise CheckError(f"{path}: malformed CSV at line {line}: {exc}") from None
        except BatchInputError as exc:  # an over-long line
            raise CheckError(str(exc)) from None
    return report


def _same_number(a: str, b: str, rtol: float) -> bool:
    x, y = parse_number(a), parse_number(b)
    return x is not None and y is not None and _close(x, y, rtol)


#: format -> checker(path, params, rtol, chunk_rows, max_report).
def _check_npz(path, params, rtol, chunk_rows, max_report) -> CheckReport:
    from .checknpz import check_npz

    return check_npz(path, params, rtol, chunk_rows, max_report)


FORMATS = {"json": _check_json, "jsonl": _check_json_lines, "csv": _check_csv, "npz": _check_npz}

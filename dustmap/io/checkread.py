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

from .batch import Chunk
from .check import CheckError, CheckReport, Difference, _close, compare_values, kind_of, resolve_params
from .columns import INPUT_COLUMNS
from .meta import CSV_META_PREFIX, read_csv_meta

__all__ = ["FORMATS", "reader_for"]

_SUFFIX = {".json": "json", ".jsonl": "jsonl", ".ndjson": "jsonl", ".csv": "csv", ".npz": "npz"}
_ROW_INPUT = re.compile(
    r'"row": (\d+), .*?"input": \{"m1": ([^,]+), "m2": ([^,]+), "v": ([^,]+), "phi1": ([^,]+), "phi2": ([^}]+)\}'
)
_MAX_JSON_BYTES = 1 << 26


def reader_for(path: Path) -> str:
    fmt = _SUFFIX.get(path.suffix.lower())
    if fmt is None:
        raise CheckError(f"{path}: unknown format {path.suffix or '(no suffix)'!r}; use .json, .jsonl, .csv or .npz")
    return fmt


def _compute(kind: str, arrays, params):
    from ..model.classify import classify
    from ..model.outcome import outcome

    fn = classify if kind in ("classify", "classify-table") else outcome
    try:
        return fn(*arrays, params=params)
    except ValueError as exc:
        raise CheckError(f"a stored input cannot be recomputed: {exc}") from None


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


def _parse_inputs(lines: list[str]):
    """Rows and the five inputs of JSON record texts (a regex, json.loads where it does not match)."""
    rows, values = [], []
    for line in lines:
        m = _ROW_INPUT.search(line)
        if m is not None:
            rows.append(int(m.group(1)))
            values.append([float(x) for x in m.groups()[1:]])
            continue
        try:
            rec = json.loads(line)
            inp = rec["input"]
            values.append([float(inp[k]) for k in INPUT_COLUMNS])
            rows.append(rec.get("row"))
        except (ValueError, KeyError, TypeError):
            raise CheckError("a record has no 'input' (written with --no-echo?) or is not a dustmap record") from None
    return rows, np.array(values, dtype=float).reshape(-1, 5).T


def _json_chunks(path: Path, chunk_rows: int):
    """Chunks of record texts of a JSON-lines file or a dustmap JSON array (one record per line)."""
    with open(path, encoding="utf-8") as fh:
        first = fh.readline()
        array = first.strip() == "["
        if not array:
            fh.seek(0)
        chunk = []
        for line in fh:
            text = line.strip()
            if array:
                text = text.rstrip(",")
                if text in ("]", ""):
                    continue
            elif not text:
                continue
            chunk.append(text)
            if len(chunk) >= chunk_rows:
                yield chunk
                chunk = []
        if chunk:
            yield chunk


def _check_json_lines(path, params, rtol, chunk_rows, max_report) -> CheckReport:
    report = None
    number = 0
    for lines in _json_chunks(path, chunk_rows):
        if report is None:
            try:
                head = json.loads(lines[0])
            except ValueError:
                raise CheckError(f"{path}: not a dustmap JSON output") from None
            report = _start_report(path, head, params, "json")
            meta = {k: head[k] for k in ("schema", "dustmap", "params")}
            support = "support" in head  # --support (batch) or a single collision
        rows, arrays = _parse_inputs(lines)
        now = _regenerate(report.kind, _compute(report.kind, arrays, report.params), report.params, meta, rows, support)
        for k, (a, b) in enumerate(zip(lines, now)):
            number += 1
            if a != b:
                _add(report, rows[k] if rows[k] is not None else number, compare_values(json.loads(a), json.loads(b), rtol), max_report)
        report.records += len(lines)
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
    with open(path, encoding="utf-8") as fh:
        first = fh.readline().strip()
    if first == "[" or first.startswith("{\"schema\""):  # dustmap's batch layout: one record per line
        return _check_json_lines(path, params, rtol, chunk_rows, max_report)
    if Path(path).stat().st_size > _MAX_JSON_BYTES:
        raise CheckError(f"{path}: a pretty-printed JSON file larger than 64 MiB; write batches as JSON lines")
    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except ValueError as exc:
        raise CheckError(f"{path}: not JSON ({exc})") from None
    records = doc if isinstance(doc, list) else [doc]
    if not records:
        raise CheckError(f"{path}: no records")
    report = _start_report(path, records[0], params, "json")
    lines = [json.dumps(r) for r in records]
    rows, arrays = _parse_inputs(lines)
    now = _regenerate(report.kind, _compute(report.kind, arrays, report.params), report.params, report.stored_meta, rows, "support" in records[0])
    for k, (rec, b) in enumerate(zip(records, now)):
        _add(report, rows[k] if rows[k] is not None else k + 1, compare_values(rec, json.loads(b), rtol), max_report)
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
    if list(names) == list(spec.names):
        return
    if list(names) == list(spec.names[len(INPUT_COLUMNS):]):
        raise CheckError(f"{path}: written with --no-echo: the collisions are not in the file, nothing to recompute")
    raise CheckError(f"{path}: the columns are not those of {spec.kind} (schema {spec.meta(True)['schema']})")


def _check_csv(path, params, rtol, chunk_rows, max_report) -> CheckReport:
    from .writers import _texts

    with open(path, encoding="utf-8", newline="") as fh:
        meta = read_csv_meta(fh.readline().rstrip("\r\n"))
        if meta is None:
            raise CheckError(f"{path}: no '{CSV_META_PREFIX.strip()} {{...}}' meta line; not a dustmap CSV output of this version")
        reader = csv.reader(fh)
        header = next(reader, [])
        report, spec = _table_spec(path, meta, params, "csv", header)
        _check_header(path, header, spec)
        while True:
            rows = [r for _, r in zip(range(chunk_rows), reader) if r]
            if not rows:
                break
            arrays = [np.array([r[j] for r in rows], dtype=float) for j in range(5)]
            result = _compute(spec.kind, arrays, report.params)
            now = [_texts(col) for col in spec.columns(Chunk(report.records + 1, *arrays), result)]
            for k, row in enumerate(rows):
                fields = [(n, a, b[k]) for n, a, b in zip(spec.names, row, now) if a != b[k] and not _same_number(a, b[k], rtol)]
                _add(report, report.records + k + 1, fields, max_report)
            report.records += len(rows)
    return report


def _same_number(a: str, b: str, rtol: float) -> bool:
    try:
        return _close(float(a), float(b), rtol)
    except ValueError:
        return False


def _check_npz(path, params, rtol, chunk_rows, max_report) -> CheckReport:
    from .npzin import NpzReader

    meta, files = _npz_meta(path)
    if meta is None:
        raise CheckError(f"{path}: no 'meta' member; not a dustmap .npz output of this version")
    report, spec = _table_spec(path, meta, params, "npz", files)
    _check_header(path, [f for f in files if f in spec.names or f in INPUT_COLUMNS], spec)
    try:
        for arrays in NpzReader(str(path), chunk_rows, names=spec.names).arrays():
            inputs = [arrays[k].astype(float) for k in INPUT_COLUMNS]
            result = _compute(spec.kind, inputs, report.params)
            _compare_columns(report, spec.columns(Chunk(report.records + 1, *inputs), result), arrays, rtol, max_report)
            report.records += inputs[0].size
    except ValueError as exc:  # BatchInputError
        raise CheckError(str(exc)) from None
    return report


def _npz_meta(path):
    """The meta mapping (or None) and the member names of an .npz, read with zipfile (no pickles)."""
    import zipfile

    try:
        with zipfile.ZipFile(path) as zf:
            files = [n[:-4] for n in zf.namelist() if n.endswith(".npy")]
            if "meta" not in files:
                return None, files
            with zf.open("meta.npy") as fh:
                arr = np.lib.format.read_array(fh, allow_pickle=False)
        return json.loads(arr.item()), files
    except (zipfile.BadZipFile, OSError, ValueError, KeyError, EOFError) as exc:
        raise CheckError(f"{path}: not a dustmap .npz output ({exc.__class__.__name__})") from None


def _compare_columns(report, now_cols, stored, rtol, max_report) -> None:
    """Column-wise comparison of one chunk: codes and flags exactly, numbers to ``rtol``."""
    masks = {}
    for col in now_cols:
        a, b = stored[col.name], col.values
        if b.dtype.kind == "f":
            same = (a == b) | (np.abs(a - b) <= rtol * np.maximum(np.abs(a), np.abs(b)))
        else:
            same = a.astype(np.int64) == b.astype(np.int64)
        if not same.all():
            masks[col.name] = (col, ~same)
    if not masks:
        return
    rows = np.flatnonzero(np.logical_or.reduce([m for _, m in masks.values()]))
    report.differing += rows.size
    for i in rows[: max(0, max_report - len(report.differences))]:
        fields = []
        for name, (col, mask) in masks.items():
            if mask[i]:
                a, b = stored[name][i].item(), col.values[i].item()
                if col.legend is not None:
                    a, b = col.legend[int(a)], col.legend[int(b)]
                fields.append((name, a, b))
        report.differences.append(Difference(report.records + int(i) + 1, fields))


#: format -> checker(path, params, rtol, chunk_rows, max_report).
FORMATS = {"json": _check_json, "jsonl": _check_json_lines, "csv": _check_csv, "npz": _check_npz}

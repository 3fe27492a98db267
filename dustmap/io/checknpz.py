"""The ``.npz`` reader of :mod:`dustmap.io.check`: columns compared array by array (codes and flags exactly, numbers to rtol)."""

from __future__ import annotations

import json

import numpy as np

from .batch import Chunk
from .check import CheckError, CheckReport, Difference
from .checkread import _MAX_META_BYTES, _check_header, _compute, _table_spec
from .columns import INPUT_COLUMNS

__all__ = ["check_npz"]


def check_npz(path, params, rtol, chunk_rows, max_report) -> CheckReport:
    """Check a stored ``.npz`` table (see :func:`dustmap.io.check.check_file`)."""
    from .npzin import NpzReader

    meta, files = _npz_meta(path)
    if meta is None:
        raise CheckError(f"{path}: no 'meta' member; not a dustmap .npz output of this version")
    report, spec = _table_spec(path, meta, params, "npz", files)
    stored = set(f for f in files if f in spec.names or f in INPUT_COLUMNS)
    names = [n for n in spec.names if n in stored]  # the order of an archive's members carries no meaning
    if len(stored) != len([f for f in files if f in stored]):
        names = [f for f in files if f in stored]  # a member given twice: let the header check say so
    _check_header(path, names, spec)
    _check_legends(path, report)
    try:
        for arrays in NpzReader(str(path), chunk_rows, names=tuple(names)).arrays():
            inputs = [arrays[k].astype(float) for k in INPUT_COLUMNS]
            result = _compute(spec.kind, inputs, report.params, path, report.records + 1)
            cols = [c for c in spec.columns(Chunk(report.records + 1, *inputs), result) if c.name in stored]
            _compare_columns(report, cols, arrays, rtol, max_report)
            report.records += inputs[0].size
    except ValueError as exc:  # BatchInputError
        raise CheckError(str(exc)) from None
    return report


def _small_member(zf, path, name: str):
    """A small member (``meta``, a legend) of an .npz as an array: bounded, no pickles, not given twice."""
    info = zf.getinfo(f"{name}.npy")
    if info.file_size > _MAX_META_BYTES:
        raise CheckError(f"{path}: member '{name}' is larger than {_MAX_META_BYTES >> 10} KiB; not a dustmap .npz output")
    if zf.namelist().count(info.filename) > 1:
        raise CheckError(f"{path}: member '{name}' appears more than once in the archive")
    with zf.open(info) as fh:
        return np.lib.format.read_array(fh, allow_pickle=False)


def _npz_meta(path):
    """The meta mapping (or None) and the member names of an .npz, read with zipfile (no pickles)."""
    import zipfile

    try:
        with zipfile.ZipFile(path) as zf:
            files = [n[:-4] for n in zf.namelist() if n.endswith(".npy")]
            if "meta" not in files:
                return None, files
            arr = _small_member(zf, path, "meta")
        return json.loads(arr.item()), files
    except CheckError:
        raise
    except (zipfile.BadZipFile, OSError, ValueError, KeyError, EOFError, NotImplementedError, RuntimeError) as exc:
        raise CheckError(f"{path}: not a dustmap .npz output ({exc.__class__.__name__})") from None


def _check_legends(path, report) -> None:
    """The ``<name>_legend`` members give the codes their names: a changed legend changes every name read with it."""
    import zipfile

    from .columns import LEGENDS

    with zipfile.ZipFile(path) as zf:
        names = set(zf.namelist())
        for name, legend in LEGENDS.items():
            if f"{name}_legend.npy" not in names:
                report.notes.append(f"{name}_legend: missing (the codes of '{name}' have no names)")
                continue
            try:
                stored = _small_member(zf, path, f"{name}_legend")
                got = [str(x) for x in stored.tolist()] if stored.ndim == 1 else None
            except (ValueError, OSError, EOFError, zipfile.BadZipFile, NotImplementedError, RuntimeError):
                got = None
            if got != list(legend):
                report.notes.append(f"{name}_legend: stored {_brief(got)}, now {_brief(list(legend))}")


def _brief(x) -> str:
    text = json.dumps(x)
    return text if len(text) <= 80 else text[:77] + "..."


def _code_name(legend, code: int):
    """The name of an int8 code, or the code itself when it is not one of the legend's."""
    return legend[code] if -len(legend) <= code < len(legend) else f"code {code}"


def _compare_columns(report, now_cols, stored, rtol, max_report) -> None:
    """Column-wise comparison of one chunk: codes and flags exactly, numbers to ``rtol``."""
    masks = {}
    for col in now_cols:
        a, b = stored[col.name], col.values
        if b.dtype.kind == "f":
            with np.errstate(invalid="ignore"):  # inf - inf (a support distance without an experiment) is NaN
                same = (a == b) | (np.abs(a - b) <= rtol * np.maximum(np.abs(a), np.abs(b)))
        else:  # codes and flags exactly: a stored 0.5 is not code 0, a stored 2 not true
            same = a == b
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
                    a, b = _code_name(col.legend, int(a)), _code_name(col.legend, int(b))
                fields.append((name, a, b))
        report.differences.append(Difference(report.records + int(i) + 1, fields))

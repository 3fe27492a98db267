"""``dustmap check``: recompute every record of a stored output and say what moved.

A stored output (JSON, JSON lines, CSV or ``.npz`` of ``dustmap classify`` or
``dustmap outcome``, one collision or a batch) names its schema and the
parameter set it was computed with (:mod:`dustmap.io.meta`).  :func:`check_file`
reads it in chunks, recomputes each chunk with that parameter set (or with a
set the caller passes), formats the result the way the output was written and
compares: text that is identical is equal; where it is not, the record is
compared field by field, labels, types, growth colours and flags exactly and
numbers to a relative tolerance ``rtol``: ``|stored - now| <= rtol * max(|stored|, |now|)``.
A stored parameter digest that differs from the set in force is a difference
too (the values changed, e.g. a new release edited a shipped set).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .meta import SCHEMAS

__all__ = ["CheckError", "Difference", "CheckReport", "check_file", "DEFAULT_RTOL", "resolve_params"]

#: Default relative tolerance for numbers.
DEFAULT_RTOL = 1e-9
_KIND_OF = {schema: kind for kind, schema in SCHEMAS.items()}


class CheckError(ValueError):
    """The file cannot be checked (not a dustmap output, no input recorded, unreadable): exit status 2."""


@dataclass
class Difference:
    """One record that differs: its 1-based row number and (field, stored, now) of every differing field."""

    row: int
    fields: list[tuple[str, Any, Any]]

    def line(self, limit: int = 4) -> str:
        parts = [f"{f}: stored {_show(a)}, now {_show(b)}" for f, a, b in self.fields[:limit]]
        more = f" (+{len(self.fields) - limit} more fields)" if len(self.fields) > limit else ""
        return f"row {self.row}: " + "; ".join(parts) + more


def _show(x) -> str:
    text = json.dumps(x) if not isinstance(x, str) else repr(x)
    return text if len(text) <= 60 else text[:57] + "..."


@dataclass
class CheckReport:
    """What :func:`check_file` found."""

    path: str
    kind: str
    fmt: str
    stored_meta: dict
    params: object
    records: int = 0
    differing: int = 0
    differences: list[Difference] = field(default_factory=list)
    params_note: str | None = None
    notes: list[str] = field(default_factory=list)  # differences of the whole file (e.g. an .npz legend)

    @property
    def ok(self) -> bool:
        return self.differing == 0 and self.params_note is None and not self.notes

    def summary(self) -> str:
        from .. import __version__

        stored_v = self.stored_meta.get("dustmap", "?")
        version = f"dustmap {stored_v}" + (f" -> {__version__}" if stored_v != __version__ else "")
        name = self.stored_meta["params"].get("name")
        verdict = "all agree" if self.differing == 0 else f"{self.differing} differ" + ("s" if self.differing == 1 else "")
        return f"{self.path}: {self.records} records checked, {verdict} ({self.kind} {self.fmt}; {version}; parameter set {name})"


def _close(a: float, b: float, rtol: float) -> bool:
    return a == b or abs(a - b) <= rtol * max(abs(a), abs(b))


def compare_values(stored, now, rtol: float, path: str = "") -> list[tuple[str, Any, Any]]:
    """The differing leaves of two JSON values: numbers to ``rtol``, everything else exactly.

    The meta keys count too: ``now`` is regenerated with the meta of the
    file's first record, so a record claiming another parameter set or schema
    than the first one differs.  Keys of ``now`` that the stored record does
    not have are not compared: within a schema version keys may be added
    (docs/cli.md), so an output of an older dustmap lacks the newer ones; a
    stored key that is missing now, or differs, is a difference.
    """
    if isinstance(stored, dict) and isinstance(now, dict):
        out = []
        for k in sorted(stored, key=lambda k: (k not in now, k)):
            out += compare_values(stored.get(k), now.get(k), rtol, f"{path}.{k}" if path else k)
        return out
    if isinstance(stored, list) and isinstance(now, list):
        if len(stored) != len(now):
            out = [(path + ".length" if path else "length", len(stored), len(now))]
            if all(isinstance(x, dict) and "label" in x for x in stored + now):  # an outcomes list: which labels
                out.append((path + ".labels" if path else "labels", [x["label"] for x in stored], [x["label"] for x in now]))
            return out
        out = []
        for i, (a, b) in enumerate(zip(stored, now)):
            out += compare_values(a, b, rtol, f"{path}[{i}]")
        return out
    num = (int, float)
    if isinstance(stored, num) and isinstance(now, num) and not isinstance(stored, bool) and not isinstance(now, bool):
        return [] if _close(float(stored), float(now), rtol) else [(path, stored, now)]
    return [] if stored == now else [(path, stored, now)]


def resolve_params(stored_meta: dict, given=None, where: Path | None = None):
    """The parameter set to recompute with, and a note if its digest differs from the stored one.

    Without ``given``, the recorded set: a shipped set by name, or a file (as
    recorded, else beside the checked file), with the recorded overrides.
    """
    from ..model.params import ParameterError, available_params, load_params

    stored = stored_meta.get("params")
    if not isinstance(stored, dict):
        raise CheckError("the recorded parameter set is malformed; pass --params")
    if given is None:
        name, ov = stored.get("name"), stored.get("overrides") or {}
        if not isinstance(name, str) or not isinstance(ov, dict):
            raise CheckError("the recorded parameter set is malformed; pass --params")
        source = name if name in available_params() else _recorded_file(name, where)
        try:
            given = load_params(source, ov or None)
        except ParameterError as exc:
            raise CheckError(f"the recorded parameter set cannot be loaded ({exc}); pass --params") from None
    note = None
    if given.digest() != stored.get("digest"):
        note = (
            f"parameter set differs: stored {stored.get('name')} {stored.get('overrides') or {}} "
            f"digest {str(stored.get('digest'))[:23]}..., now {given.name} {dict(given.overrides)} digest {given.digest()[:23]}..."
        )
    return given, note


def _recorded_file(name: str, where: Path | None) -> Path:
    """The recorded parameter file: as recorded, else beside the checked file; a regular file only
    (a recorded FIFO or device would hang or flood the check of a file someone else wrote)."""
    from .yamlfile import short

    path = Path(name)
    if not path.is_file() and where is not None and (where / path.name).is_file():
        path = where / path.name
    if not path.is_file():
        raise CheckError(f"the recorded parameter file {short(name)} is not a file here, nor beside the checked file; pass --params")
    return path


def kind_of(meta: dict) -> str:
    """The output kind ("classify", "outcome", "classify-table", "outcome-table") of a meta mapping."""
    schema = meta.get("schema") if isinstance(meta, dict) else None
    if schema not in _KIND_OF:
        known = ", ".join(SCHEMAS.values())
        raise CheckError(f"unknown schema {schema!r} (this dustmap reads {known})")
    return _KIND_OF[schema]


def check_file(path, params=None, rtol: float = DEFAULT_RTOL, chunk_rows: int = 100_000, max_report: int = 100) -> CheckReport:
    """Recompute every record of the stored output ``path`` and compare.

    Parameters
    ----------
    path : str or Path
        A ``.json``, ``.jsonl``/``.ndjson``, ``.csv`` or ``.npz`` output of
        ``dustmap classify`` or ``dustmap outcome``.
    params : Params, optional
        Recompute with this set instead of the recorded one (a differing
        digest is then reported as a difference).
    rtol : float
        Relative tolerance for numbers.
    max_report : int
        Differences kept in the report (all are counted).

    Raises
    ------
    CheckError
        If the file cannot be checked.
    """
    from .checkread import FORMATS, reader_for

    p = Path(path)
    if not p.is_file():
        raise CheckError(f"{p}: no such file" if not p.exists() else f"{p}: not a regular file")
    fmt = reader_for(p)
    return FORMATS[fmt](p, params, rtol, chunk_rows, max_report)

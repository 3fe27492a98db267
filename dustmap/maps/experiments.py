"""The laboratory experiments of Table 1 (Güttler et al. 2010).

The default table is ``configs/experiments.yaml`` (shipped inside the wheel as
``dustmap/configs/experiments.yaml``): the 19 experiments with every sub-row
of Table 1 (projectile mass range in g, collision velocity range in cm/s,
outcome labels), the microgravity column, the reference cell, the panels of
Fig. 11 each experiment is drawn on (Sect. 4) and the line style of its box.
Exp 18 also carries the Sect. 2.2.2 polygon.

This module only reads and validates the table; it does not draw anything.
Only YAML's safe loader is used (:mod:`dustmap.io.yamlfile`, which also rejects duplicate keys).  Every problem raises
:class:`ExperimentsError` with a one-line message naming the file, the
experiment (and row) and the field.

File layout::

    schema: dustmap-experiments/1      # optional
    name: ...                          # optional
    description: ...                   # optional
    panels:                            # optional; if given, all eight panels
      pp: {experiments: [1, 2], source: "quoted sentence"}
      ...
    experiments:
      - id: 1
        panels: [pp]
        rows:
          - {m_min: 7.2e-12, m_max: 7.2e-9, v_min: 0.1, v_max: 1.0, outcomes: [S1]}
        microgravity: true
        reference: '\\citet{...}'
        line: dashed                   # dashed | dotted
        note: ...                      # optional
        polygon: {v: [...], m: [...]}  # optional, >= 3 vertices

When the top-level ``panels`` mapping is present, each panel's
``experiments`` list must equal the experiments whose own ``panels`` contain
it.  Numbers may be integers, floats or float-like strings such as ``1e-4``
(which YAML 1.1 reads as a string); they are stored as floats and must be
finite and positive.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping

from ..io.yamlfile import as_number, read_yaml_file, short
from ..model.outcomes import LABELS as OUTCOMES
from ..model.params import configs_dir
from .settings import PANEL_ORDER as PANELS

__all__ = [
    "Experiment",
    "ExperimentRow",
    "ExperimentsError",
    "LINE_STYLES",
    "OUTCOMES",
    "PANELS",
    "default_experiments_path",
    "experiments_for_panel",
    "load_experiments",
]

#: Box line styles: dashed = microgravity, dotted = ground-based (see the YAML header).
LINE_STYLES: tuple[str, ...] = ("dashed", "dotted")

_TOP_KEYS = ("schema", "name", "description", "panels", "experiments")
_EXP_REQUIRED = ("id", "panels", "rows", "microgravity", "reference", "line")
_EXP_OPTIONAL = ("note", "polygon")
_ROW_KEYS = ("m_min", "m_max", "v_min", "v_max", "outcomes")
_PANEL_KEYS = ("experiments", "source")
_POLYGON_KEYS = ("v", "m")


class ExperimentsError(ValueError):
    """An experiment file is missing, malformed or fails validation."""


@dataclass(frozen=True)
class ExperimentRow:
    """One row of Table 1: a mass-velocity box and the outcomes seen in it.

    Attributes
    ----------
    m_min, m_max : float
        Projectile mass range [g]; equal for a single mass (Exp 12, 15).
    v_min, v_max : float
        Collision velocity range [cm s^-1].
    outcomes : tuple of str
        Outcome labels (subset of :data:`OUTCOMES`), in table order.
    """

    m_min: float
    m_max: float
    v_min: float
    v_max: float
    outcomes: tuple[str, ...]


@dataclass(frozen=True)
class Experiment:
    """One experiment of Table 1.

    Attributes
    ----------
    id : int
        Experiment number (1-19 in the paper).
    panels : tuple of str
        Panels of Fig. 11 the box is drawn on (subset of :data:`PANELS`).
    rows : tuple of ExperimentRow
        All sub-rows of the table entry (at least one).
    microgravity : bool
        Column 4 of Table 1.
    reference : str
        The table's reference cell (LaTeX source).
    line : str
        ``"dashed"`` or ``"dotted"``.
    note : str or None
        Free-text remark.
    polygon : tuple of (float, float) or None
        Vertices ``(v [cm/s], m [g])`` of an extra outline (Exp 18).
    """

    id: int
    panels: tuple[str, ...]
    rows: tuple[ExperimentRow, ...]
    microgravity: bool
    reference: str
    line: str
    note: str | None = None
    polygon: tuple[tuple[float, float], ...] | None = None

    @property
    def m_range(self) -> tuple[float, float]:
        """Smallest ``m_min`` and largest ``m_max`` over all rows [g]."""
        return (min(r.m_min for r in self.rows), max(r.m_max for r in self.rows))

    @property
    def v_range(self) -> tuple[float, float]:
        """Smallest ``v_min`` and largest ``v_max`` over all rows [cm s^-1]."""
        return (min(r.v_min for r in self.rows), max(r.v_max for r in self.rows))


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------
def _check_keys(raw: Mapping[str, Any], required: Iterable[str], optional: Iterable[str], where: str) -> None:
    required = tuple(required)
    allowed = set(required) | set(optional)
    unknown = sorted(str(k) for k in raw if k not in allowed)
    if unknown:
        raise ExperimentsError(f"{where}: unknown key '{unknown[0]}'")
    missing = [k for k in required if k not in raw]
    if missing:
        raise ExperimentsError(f"{where}: missing key '{missing[0]}'")


def _positive_float(value: Any, key: str, where: str) -> float:
    number = as_number(value)  # the one definition of a number (dustmap.io.yamlfile)
    if number is None:
        raise ExperimentsError(f"{where}: '{key}' must be a number, got {short(value)}")
    if not math.isfinite(number) or number <= 0.0:
        raise ExperimentsError(f"{where}: '{key}' must be a finite number > 0, got {short(number)}")
    return number


def _str_list(value: Any, key: str, allowed: tuple[str, ...], where: str, *, nonempty: bool) -> tuple[str, ...]:
    if not isinstance(value, list):
        raise ExperimentsError(f"{where}: '{key}' must be a list, got {short(value)}")
    if nonempty and not value:
        raise ExperimentsError(f"{where}: '{key}' must not be empty")
    for item in value:
        if not isinstance(item, str) or item not in allowed:
            raise ExperimentsError(
                f"{where}: '{key}' has unknown entry {short(item)} (allowed: {' '.join(allowed)})"
            )
    if len(set(value)) != len(value):
        raise ExperimentsError(f"{where}: '{key}' lists an entry twice: {short(value)}")
    return tuple(value)


def _parse_row(raw: Any, where: str) -> ExperimentRow:
    if not isinstance(raw, Mapping):
        raise ExperimentsError(f"{where}: a row must be a mapping, got {short(raw)}")
    _check_keys(raw, _ROW_KEYS, (), where)
    vals = {k: _positive_float(raw[k], k, where) for k in ("m_min", "m_max", "v_min", "v_max")}
    for lo, hi in (("m_min", "m_max"), ("v_min", "v_max")):
        if vals[lo] > vals[hi]:
            raise ExperimentsError(f"{where}: '{lo}' ({vals[lo]:g}) is larger than '{hi}' ({vals[hi]:g})")
    outcomes = _str_list(raw["outcomes"], "outcomes", OUTCOMES, where, nonempty=True)
    return ExperimentRow(outcomes=outcomes, **vals)


def _parse_polygon(raw: Any, where: str) -> tuple[tuple[float, float], ...] | None:
    if raw is None:
        return None
    if not isinstance(raw, Mapping):
        raise ExperimentsError(f"{where}: 'polygon' must be a mapping with 'v' and 'm' lists")
    _check_keys(raw, _POLYGON_KEYS, (), f"{where}: polygon")
    cols = {}
    for k in _POLYGON_KEYS:
        if not isinstance(raw[k], list):
            raise ExperimentsError(f"{where}: polygon '{k}' must be a list, got {short(raw[k])}")
        cols[k] = [_positive_float(x, f"polygon {k}", where) for x in raw[k]]
    if len(cols["v"]) != len(cols["m"]):
        raise ExperimentsError(
            f"{where}: polygon 'v' and 'm' differ in length ({len(cols['v'])} vs {len(cols['m'])})"
        )
    if len(cols["v"]) < 3:
        raise ExperimentsError(f"{where}: 'polygon' needs at least 3 vertices, got {len(cols['v'])}")
    return tuple(zip(cols["v"], cols["m"]))


def _parse_experiment(raw: Any, index: int, where: str) -> Experiment:
    label = f"{where}: experiment #{index + 1}"
    if not isinstance(raw, Mapping):
        raise ExperimentsError(f"{label}: must be a mapping, got {short(raw)}")
    exp_id = raw.get("id")
    if isinstance(exp_id, int) and not isinstance(exp_id, bool):
        label = f"{where}: experiment {exp_id}"
    _check_keys(raw, _EXP_REQUIRED, _EXP_OPTIONAL, label)
    if isinstance(exp_id, bool) or not isinstance(exp_id, int) or exp_id < 1:
        raise ExperimentsError(f"{label}: 'id' must be a positive integer, got {short(exp_id)}")
    panels = _str_list(raw["panels"], "panels", PANELS, label, nonempty=False)
    rows_raw = raw["rows"]
    if not isinstance(rows_raw, list) or not rows_raw:
        raise ExperimentsError(f"{label}: 'rows' must be a non-empty list")
    rows = tuple(_parse_row(r, f"{label}, row {j + 1}") for j, r in enumerate(rows_raw))
    micro = raw["microgravity"]
    if not isinstance(micro, bool):
        raise ExperimentsError(f"{label}: 'microgravity' must be true or false, got {short(micro)}")
    reference = raw["reference"]
    if not isinstance(reference, str) or not reference.strip():
        raise ExperimentsError(f"{label}: 'reference' must be a non-empty string")
    line = raw["line"]
    if line not in LINE_STYLES:
        raise ExperimentsError(f"{label}: 'line' must be one of {', '.join(LINE_STYLES)}; got {short(line)}")
    note = raw.get("note")
    if note is not None and not isinstance(note, str):
        raise ExperimentsError(f"{label}: 'note' must be a string, got {short(note)}")
    polygon = _parse_polygon(raw.get("polygon"), label)
    return Experiment(
        id=exp_id,
        panels=panels,
        rows=rows,
        microgravity=micro,
        reference=reference,
        line=line,
        note=note,
        polygon=polygon,
    )


def _check_panels_section(raw: Any, experiments: list[Experiment], where: str) -> None:
    """Cross-check the optional top-level ``panels`` mapping against the experiments."""
    if not isinstance(raw, Mapping):
        raise ExperimentsError(f"{where}: 'panels' must be a mapping of panel name to entry")
    unknown = sorted(str(k) for k in raw if k not in PANELS)
    if unknown:
        raise ExperimentsError(f"{where}: panels: unknown panel '{unknown[0]}' (allowed: {' '.join(PANELS)})")
    missing = [p for p in PANELS if p not in raw]
    if missing:
        raise ExperimentsError(f"{where}: panels: missing panel '{missing[0]}'")
    ids = {e.id for e in experiments}
    for panel in PANELS:
        pwhere = f"{where}: panels: {panel}"
        entry = raw[panel]
        if not isinstance(entry, Mapping):
            raise ExperimentsError(f"{pwhere}: must be a mapping with 'experiments' and 'source'")
        _check_keys(entry, _PANEL_KEYS, (), pwhere)
        listed = entry["experiments"]
        if not isinstance(listed, list) or any(isinstance(i, bool) or not isinstance(i, int) for i in listed):
            raise ExperimentsError(f"{pwhere}: 'experiments' must be a list of experiment ids")
        if not isinstance(entry["source"], str) or not entry["source"].strip():
            raise ExperimentsError(f"{pwhere}: 'source' must be a non-empty string")
        absent = sorted(set(listed) - ids)
        if absent:
            raise ExperimentsError(f"{pwhere}: 'experiments' names unknown experiment {absent[0]}")
        declared = sorted(e.id for e in experiments if panel in e.panels)
        if sorted(listed) != declared:
            raise ExperimentsError(
                f"{pwhere}: 'experiments' {sorted(listed)} disagrees with the experiments' "
                f"own 'panels' entries {declared}"
            )


# --------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------
def default_experiments_path() -> Path:
    """Path of the packaged experiment table (``experiments.yaml``).

    Returns
    -------
    Path
        ``dustmap/configs/experiments.yaml`` inside an installed wheel, else
        the top-level ``configs/experiments.yaml`` of a source checkout or
        editable install (same scheme as
        :func:`dustmap.model.params.default_params_path`).
    """
    return configs_dir() / "experiments.yaml"


def load_experiments(path: str | Path | None = None) -> list[Experiment]:
    """Load and validate an experiment table.

    Parameters
    ----------
    path : str or Path, optional
        A YAML experiment file.  ``None`` loads the packaged Table 1 of
        Güttler et al. (2010) (:func:`default_experiments_path`).

    Returns
    -------
    list of Experiment
        In file order.

    Raises
    ------
    ExperimentsError
        If the file is missing or malformed, or a key is unknown or missing,
        a number is not positive, ``m_min > m_max`` or ``v_min > v_max``, an
        outcome label, panel name or line style is unknown, ids repeat, or
        the ``panels`` section disagrees with the experiments.  The message
        names the file, the experiment (and row) and the field.
    """
    p = default_experiments_path() if path is None else Path(path)
    where = str(p)
    doc = read_yaml_file(p, "experiment file", ExperimentsError)
    if not isinstance(doc, Mapping):
        raise ExperimentsError(f"{where}: top level must be a mapping with an 'experiments' key")
    _check_keys(doc, ("experiments",), tuple(k for k in _TOP_KEYS if k != "experiments"), where)
    raw_list = doc["experiments"]
    if not isinstance(raw_list, list) or not raw_list:
        raise ExperimentsError(f"{where}: 'experiments' must be a non-empty list")
    experiments = [_parse_experiment(raw, i, where) for i, raw in enumerate(raw_list)]
    seen: set[int] = set()
    for e in experiments:
        if e.id in seen:
            raise ExperimentsError(f"{where}: experiment {e.id}: 'id' {e.id} is used twice")
        seen.add(e.id)
    if "panels" in doc:
        _check_panels_section(doc["panels"], experiments, where)
    return experiments


def experiments_for_panel(panel: str, experiments: list[Experiment] | None = None) -> list[Experiment]:
    """The experiments drawn on one panel of Fig. 11.

    Parameters
    ----------
    panel : str
        One of :data:`PANELS` (``"pp"``, ``"pP"``, ``"cc"``, ``"cC"``,
        ``"cp"``, ``"cP"``, ``"pc"``, ``"pC"``).
    experiments : list of Experiment, optional
        Defaults to :func:`load_experiments` of the packaged table.

    Returns
    -------
    list of Experiment
        Those whose ``panels`` contain ``panel``, in the given order (may be
        empty, e.g. for ``"cc"``).

    Raises
    ------
    ExperimentsError
        If ``panel`` is not a known panel name.
    """
    if panel not in PANELS:
        raise ExperimentsError(f"unknown panel {short(panel)} (allowed: {' '.join(PANELS)})")
    if experiments is None:
        experiments = load_experiments()
    return [e for e in experiments if panel in e.panels]

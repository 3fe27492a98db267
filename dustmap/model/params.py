"""Parameter sets: the generated :class:`Params`, named sets, loading, validation and overrides.

Every parameter of the model is declared once in
:data:`dustmap.model.parameters.PARAMETERS` (name, kind, CGS unit, bounds,
meaning and source); the immutable :class:`Params` class is generated from
that declaration here, and so are the validation and the unit check of
parameter files.

Named parameter sets are YAML files shipped with the package (the top-level
``configs/`` folder of a checkout, ``dustmap/configs/`` inside a wheel):
``load_params("guettler2010")`` (the default: Table 2 of Güttler et al. 2010
plus the fixed numbers of its Sects. 2-5), :func:`available_params` lists
them.  A set is read, validated and cached once per process (``Params`` is
immutable), so calling the library without ``params`` costs nothing extra.

A parameter file is a mapping with a ``parameters`` mapping whose entries are
either bare values or ``{value: ..., unit: ..., source: ...}`` mappings.  A
file must define every key (missing and unknown keys are rejected); a stated
unit must be dustmap's (no conversions); ``overrides`` change a few keys on
top of a set.  Files are read with YAML's safe loader only
(:mod:`dustmap.io.yamlfile`).
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import field, make_dataclass
from pathlib import Path
from typing import Any, Mapping

from ..io.yamlfile import as_number, read_yaml_file, safe_yaml_load, short, yaml_error_text
from .parameters import ORDERED_PAIRS, PARAM_SPECS, PARAMETERS, POS, ParamSpec

__all__ = [
    "Params",
    "ParamSpec",
    "ParameterError",
    "PARAMETERS",
    "PARAM_SPECS",
    "DEFAULT_SET",
    "available_params",
    "load_params",
    "default_params_path",
    "params_path",
    "parse_set_options",
    "validate_value",
]


class ParameterError(ValueError):
    """A parameter file or override is malformed or out of range."""



#: Schema tag of parameter files (optional in user files; checked when present).
SCHEMA = "dustmap-params/1"
#: Name of the default parameter set.
DEFAULT_SET = "guettler2010"
_SET_NAME = re.compile(r"^[A-Za-z0-9_-]+$")
#: Most vertices of the Exp 18 polygon (the paper's has 6): bounds the one-line check (quadratic in
#: the vertices) and the cost of every light pC collision (linear in them).
MAX_VERTICES = 1000
_PY_TYPE = {"float": float, "floats": tuple, "choice": str}


def _params_doc() -> str:
    lines = [
        "A validated, immutable parameter set (CGS units).",
        "",
        "Generated from :data:`PARAMETERS`; use :func:`load_params` to get one and",
        ":meth:`replace` to derive a modified copy.  ``source`` is the file the set",
        "was read from.",
        "",
        "Attributes",
        "----------",
    ]
    for s in PARAMETERS:
        unit = f" [{s.unit}]" if s.unit not in ("", "1") else ""
        lines += [f"{s.name} : {_PY_TYPE[s.kind].__name__}", f"    {s.doc}{unit}"]
    return "\n".join(lines)


def _kappa(self) -> float:
    """Mass-distribution index kappa = (lambda + 4) / 3 (Sect. 2.2.1, lambda = 3 kappa - 4)."""
    return (self.lambda_frag + 4.0) / 3.0


def _as_dict(self) -> dict[str, Any]:
    """All parameter values as a plain dict (no ``source``)."""
    return {k: getattr(self, k) for k in PARAM_SPECS}


def _with_origin(params, name: str, overrides: Mapping[str, Any]):
    """``params`` with its recorded origin: the set's name (or file) and the overrides on top of it."""
    import dataclasses

    return dataclasses.replace(params, name=name, overrides=tuple(sorted(overrides.items())))


def _replace(self, **overrides: Any):
    """Return a validated copy with ``overrides`` applied (recorded in :meth:`identity`)."""
    new = _build({**self.as_dict(), **_check_keys(overrides, self.source)}, self.source)
    return _with_origin(new, self.name, {**dict(self.overrides), **{k: getattr(new, k) for k in overrides}})


def _digest(self) -> str:
    """``"sha256:<hex>"`` of the effective values: two sets with equal values have equal digests.

    Canonical JSON of :meth:`as_dict` (sorted keys, floats as their shortest
    round-trip repr, tuples as lists); independent of the file, its comments,
    units or the order of keys.
    """
    import hashlib
    import json

    text = json.dumps({k: list(v) if isinstance(v, tuple) else v for k, v in self.as_dict().items()}, sort_keys=True, allow_nan=False)
    return "sha256:" + hashlib.sha256(text.encode("utf-8")).hexdigest()


def _identity(self) -> dict[str, Any]:
    """What an output records about the set: ``{"name", "overrides", "digest"}`` (JSON-able).

    ``name`` is the shipped set's name or the file's path as given;
    ``overrides`` the values changed on top of it (``--set``, ``--rm``,
    :meth:`replace`); ``digest`` identifies the effective values.
    """
    return {
        "name": self.name,
        "overrides": {k: list(v) if isinstance(v, tuple) else v for k, v in self.overrides},
        "digest": self.digest(),
    }


Params = make_dataclass(
    "Params",
    [(s.name, _PY_TYPE[s.kind]) for s in PARAMETERS]
    + [
        ("source", str, field(default="<defaults>", compare=False)),
        ("name", str, field(default="<defaults>", compare=False)),
        ("overrides", tuple, field(default=(), compare=False)),
    ],
    frozen=True,
    namespace={
        "kappa": property(_kappa),
        "as_dict": _as_dict,
        "replace": _replace,
        "digest": _digest,
        "identity": _identity,
        "__doc__": _params_doc(),
    },
)
Params.__module__ = __name__  # make_dataclass(module=...) needs Python 3.12; pickling looks the class up here


# --------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------
def _check_keys(mapping: Mapping[str, Any], where: str) -> dict[str, Any]:
    unknown = sorted(set(mapping) - set(PARAM_SPECS))
    if unknown:
        raise ParameterError(f"{where}: unknown parameter key {short(unknown[0])}")
    return dict(mapping)


def _coerce_float(key: str, value: Any, where: str) -> float:
    """A number (:func:`dustmap.io.yamlfile.as_number`), finite."""
    number = as_number(value)
    if number is None:
        raise ParameterError(f"{where}: parameter '{key}' must be a number, got {short(value)}")
    if not math.isfinite(number):
        raise ParameterError(f"{where}: parameter '{key}' must be finite, got {short(number)}")
    return number


def _check_bounds(key: str, value: float, bounds: tuple, where: str) -> None:
    lo, hi, lo_inc, hi_inc = bounds
    ok_lo = value >= lo if lo_inc else value > lo
    ok_hi = value <= hi if hi_inc else value < hi
    if not (ok_lo and ok_hi):
        if bounds == POS:
            raise ParameterError(f"{where}: parameter '{key}' must be > 0, got {value:g}")
        lo_s = ("[" if lo_inc else "(") + f"{lo:g}"
        hi_s = f"{hi:g}" + ("]" if hi_inc else ")")
        raise ParameterError(f"{where}: parameter '{key}' must lie in {lo_s}, {hi_s}, got {value:g}")


def _validate_one(key: str, value: Any, where: str) -> Any:
    spec = PARAM_SPECS[key]
    if isinstance(value, Mapping):
        if "value" not in value:
            raise ParameterError(f"{where}: parameter '{key}' is a mapping without 'value'")
        extra = sorted(set(value) - {"value", "unit", "source"})
        if extra:
            raise ParameterError(f"{where}: parameter '{key}' has unknown field '{extra[0]}'")
        value = value["value"]
    if spec.kind == "float":
        v = _coerce_float(key, value, where)
        _check_bounds(key, v, spec.bounds, where)
        return v
    if spec.kind == "floats":
        if not isinstance(value, (list, tuple)):
            raise ParameterError(f"{where}: parameter '{key}' must be a list of numbers, got {short(value)}")
        if not 3 <= len(value) <= MAX_VERTICES:
            raise ParameterError(f"{where}: parameter '{key}' needs 3 to {MAX_VERTICES} vertices, got {len(value)}")
        vals = tuple(_coerce_float(key, x, where) for x in value)
        for x in vals:
            _check_bounds(key, x, spec.bounds, where)
        return vals
    if not isinstance(value, str) or value not in spec.choices:
        raise ParameterError(f"{where}: parameter '{key}' must be one of {', '.join(spec.choices)}; got {short(value)}")
    return value


def validate_value(key: str, value: Any, where: str) -> Any:
    """``value`` of parameter ``key`` validated (number, list or choice, in its range), or a
    :class:`ParameterError` that starts with ``where`` (e.g. ``"--rm"``)."""
    _check_keys({key: value}, where)
    return _validate_one(key, value, where)


def _build(raw: Mapping[str, Any], where: str):
    missing = [k for k in PARAM_SPECS if k not in raw]
    if missing:
        raise ParameterError(f"{where}: missing parameter key '{missing[0]}'")
    vals = {k: _validate_one(k, raw[k], where) for k in PARAM_SPECS}
    # cross-key consistency (docs/model.md D23)
    _check_polygon(vals["exp18_polygon_v"], vals["exp18_polygon_m"], where)
    for small, large in ORDERED_PAIRS:
        if not vals[small] < vals[large]:
            raise ParameterError(
                f"{where}: parameter '{small}' must be smaller than '{large}', got {vals[small]:g} >= {vals[large]:g}"
            )
    return Params(**vals, source=where)


def _check_polygon(v: tuple, m: tuple, where: str) -> None:
    """The Exp 18 vertices must pair up and span an area in (log10 v, log10 m), the plane of D18.

    Vertices on one line would be no island at all: every light pC collision
    left of the line would silently become "below the polygon" (B1).
    """
    if len(v) != len(m):
        raise ParameterError(f"{where}: exp18_polygon_v and exp18_polygon_m must have the same length")
    x = [math.log10(a) - math.log10(v[0]) for a in v]
    y = [math.log10(b) - math.log10(m[0]) for b in m]
    span = (max(x) - min(x)) * (max(y) - min(y))
    cross = max(abs(x[i] * y[j] - x[j] * y[i]) for i in range(len(x)) for j in range(i))
    if not cross > 1e-9 * span:
        raise ParameterError(
            f"{where}: the Exp 18 polygon (exp18_polygon_v, exp18_polygon_m) has all vertices on one line "
            "in log10 v - log10 m; it needs an area"
        )


def _check_units(raw: Mapping[str, Any], where: str) -> None:
    """A stated unit must be the declared one (no conversions are done)."""
    for key, entry in raw.items():
        if isinstance(entry, Mapping) and "unit" in entry and key in PARAM_SPECS:
            unit = PARAM_SPECS[key].unit
            if str(entry["unit"]).strip() != unit:
                raise ParameterError(
                    f"{where}: parameter '{key}' is given in {short(entry['unit'])} but dustmap expects "
                    f"{unit!r} (CGS; convert the value)"
                )


# --------------------------------------------------------------------------
# files and named sets
# --------------------------------------------------------------------------
@functools.lru_cache(maxsize=1)
def configs_dir() -> Path:
    """The folder of the shipped YAML files: ``dustmap/configs`` in a wheel, else the checkout's ``configs/``.

    Found beside this file rather than through ``importlib.resources`` (which costs
    ~13 ms of every start-up: it imports tempfile, shutil and urllib); a wheel is
    installed as plain files, so the two agree.  Looked up once per process.
    """
    package = Path(__file__).resolve().parents[1]
    packaged = package / "configs"
    return packaged if packaged.is_dir() else package.parent / "configs"


def params_path(name: str) -> Path:
    """Path of the shipped parameter set ``name``.

    Raises
    ------
    ParameterError
        If no set of that name is shipped.
    """
    if name == DEFAULT_SET or (_SET_NAME.match(name) and name in available_params()):  # the default is always shipped
        return configs_dir() / f"{name}.yaml"
    raise ParameterError(f"unknown parameter set '{name}' (shipped: {', '.join(available_params())})")


def default_params_path() -> Path:
    """Path of the packaged default set (``guettler2010.yaml``)."""
    return params_path(DEFAULT_SET)


@functools.lru_cache(maxsize=1)
def available_params() -> tuple[str, ...]:
    """Names of the shipped parameter sets (files ``configs/*.yaml`` with ``schema: dustmap-params/1``;
    one that cannot be read as UTF-8 text is not one: loading it by its path says why)."""
    out = []
    for path in sorted(configs_dir().glob("*.yaml")):
        try:
            head = path.read_text(encoding="utf-8")[:4096]
        except (OSError, UnicodeDecodeError):
            continue
        if re.search(rf"^schema:\s*{re.escape(SCHEMA)}\s*$", head, re.M):
            out.append(path.stem)
    return tuple(out)


def _read_parameters(path: Path) -> dict[str, Any]:
    where = str(path)
    doc = read_yaml_file(path, "parameter file", ParameterError)
    if not isinstance(doc, dict):
        raise ParameterError(f"{where}: top level must be a mapping with a 'parameters' key")
    extra = sorted(set(doc) - {"schema", "name", "description", "parameters"})
    if extra:
        raise ParameterError(f"{where}: unknown top-level key '{extra[0]}'")
    if "schema" in doc and doc["schema"] != SCHEMA:
        raise ParameterError(f"{where}: schema must be '{SCHEMA}', got {short(doc['schema'])}")
    pars = doc.get("parameters")
    if not isinstance(pars, dict):
        raise ParameterError(f"{where}: 'parameters' must be a mapping")
    return pars


def _load_file(path: Path, name: str | None = None):
    raw = _read_parameters(path)
    _check_keys(raw, str(path))
    _check_units(raw, str(path))
    return _with_origin(_build(raw, str(path)), str(path) if name is None else name, {})


@functools.lru_cache(maxsize=None)
def _load_named(name: str):
    """A shipped set, read and validated once per process (Params is immutable)."""
    return _load_file(params_path(name), name)


def _is_set_name(source: str | Path) -> bool:
    return isinstance(source, str) and bool(_SET_NAME.match(source)) and source in available_params()


def _parse_override_value(key: str, value: Any) -> Any:
    """Values given as text (``--set KEY=VALUE``) are parsed as YAML scalars/lists."""
    if isinstance(value, str):
        import yaml

        try:
            parsed = safe_yaml_load(value)
        except yaml.YAMLError as exc:
            raise ParameterError(f"--set: cannot parse value for '{key}': {short(value)}{yaml_error_text(exc)}") from None
        if parsed is None:
            raise ParameterError(f"--set: empty value for '{key}'")
        return parsed
    return value


def load_params(source: str | Path | None = None, overrides: Mapping[str, Any] | None = None):
    """Load and validate a parameter set.

    Parameters
    ----------
    source : str or Path, optional
        The name of a shipped set (:func:`available_params`, e.g.
        ``"guettler2010"``) or the path of a complete parameter file.
        ``None`` is the default set, Güttler et al. (2010) Table 2.  A string
        that names a shipped set is the set; write ``./name`` for a file of
        that name.
    overrides : mapping, optional
        ``{key: value}`` applied on top of the set; string values are parsed
        as YAML (so ``"0.2"`` and ``"[1, 2, 3]"`` work).

    Returns
    -------
    Params
        Shipped sets are read once per process and shared (Params is immutable).
        ``params.identity()`` says where the values came from and their digest.

    Raises
    ------
    ParameterError
        Naming the file and key for unknown, missing, mistyped or out-of-range
        entries, or a malformed file.
    """
    if isinstance(source, str) and not source.strip():
        raise ParameterError("the parameter set is an empty name; give a shipped set's name or a file")
    if source is None:
        params = _load_named(DEFAULT_SET)
    elif _is_set_name(source):
        params = _load_named(source)
    else:
        params = _load_file(Path(source))
    if overrides:
        ov = _check_keys(overrides, "--set")
        ov = {k: _parse_override_value(k, v) for k, v in ov.items()}
        for k in ov:  # validate overrides with their own origin in the message
            _validate_one(k, ov[k], "--set")
        new = _build({**params.as_dict(), **ov}, f"{params.source} (+ overrides)")
        params = _with_origin(new, params.name, {k: getattr(new, k) for k in ov})
    return params


def parse_set_options(items: list[str] | tuple[str, ...]) -> dict[str, str]:
    """Turn ``["KEY=VALUE", ...]`` into a dict, rejecting malformed items and keys given twice."""
    out: dict[str, str] = {}
    for item in items:
        if "=" not in item:
            raise ParameterError(f"--set: expected KEY=VALUE, got {short(item)}")
        k, v = item.split("=", 1)
        k = k.strip()
        if k not in PARAM_SPECS:
            raise ParameterError(f"--set: unknown parameter key {short(k)}")
        if k in out:  # as a key given twice in a parameter file: an error, not "the last one wins"
            raise ParameterError(f"--set: parameter '{k}' is given twice ({short(out[k])} and {short(v.strip())})")
        out[k] = v.strip()
    return out

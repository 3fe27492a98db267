"""Reading YAML data files and numbers written as text: one reader for every file dustmap reads.

Parameter sets (:mod:`dustmap.model.params`) and the experiment table
(:mod:`dustmap.maps.experiments`) are YAML files; ``--set KEY=VALUE`` and CSV
cells are numbers written as text.  This module is a leaf (it imports nothing
else of dustmap), so every layer may use it.

* Files are only ever parsed with YAML's *safe* loader (libyaml's
  ``CSafeLoader`` where PyYAML was built with it, else PyYAML's
  ``SafeLoader``), so no tag can construct a Python object, and a mapping key
  given twice is an error instead of silently keeping the last value.
* Numbers are read one way everywhere (parameter files, ``--set``, the
  experiment table, CSV cells): a plain scalar is a number only if it is a
  decimal number in the YAML 1.2 sense (:data:`FLOAT_RE`: ``1``, ``-2.5``,
  ``.5``, ``1e-4``; integers are decimal, ``010`` = 10); YAML 1.1's other forms (octal ``010`` = 8,
  sexagesimal ``1:30`` = 90, ``1_000``, ``0x1F``, ``.inf``) and its
  ``yes``/``no``/``on``/``off`` booleans and dates stay text, which the
  validators then reject by name.  ``true``/``false`` are booleans.
  :func:`parse_number` is the one definition of a number written as text.
* Bounded input: a file larger than :data:`MAX_YAML_BYTES` is refused, and so
  are anchors and aliases (``&a`` / ``*a``: no dustmap file needs them, and
  nested aliases can expand a 6 KB file into gigabytes); error messages quote
  at most :data:`MAX_QUOTE` characters of a value (:func:`short`).
"""

from __future__ import annotations

import math
import numbers
import re
from pathlib import Path
from typing import Any

__all__ = [
    "FLOAT_RE",
    "MAX_YAML_BYTES",
    "MAX_QUOTE",
    "parse_number",
    "as_number",
    "short",
    "clip",
    "safe_yaml_load",
    "yaml_error_text",
    "read_yaml_file",
]

#: A decimal number as text: optional sign, digits with an optional decimal
#: point, optional exponent ("1e-4", "-2.5", ".5", "3.").  ASCII digits only.
FLOAT_RE = re.compile(r"^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$")
#: Largest YAML file read (parameter sets and the experiment table are a few kB).
MAX_YAML_BYTES = 1 << 20
#: Characters of a value quoted in an error message.
MAX_QUOTE = 60

_LOADERS: dict[str, Any] = {}


def parse_number(text: str) -> float | None:
    """The float written in ``text`` (surrounding blanks, spaces and tabs, ignored), or None if it is
    not a decimal number.

    A decimal number too large for a float is ``inf`` (the validators then say
    it must be finite).  Other white space (a no-break space, a vertical tab, a
    newline) is not a blank: Python's ``float`` would skip it, a reader of the
    file would not see it.
    """
    s = text.strip(" \t")
    return float(s) if FLOAT_RE.match(s) else None


def as_number(value: Any) -> float | None:
    """``value`` as a float if it is a number (int, float or decimal text), else None.

    Real numbers are ints, floats and their numpy kinds (``np.float32(7)``,
    ``np.int64(7)``); booleans (``np.bool_`` too) are not numbers; an integer too large for a float is ``inf`` (the
    callers then say it must be finite).  The one definition used by the
    parameter files, ``--set`` and the experiment table.
    """
    if isinstance(value, str):
        value = parse_number(value)
    if value is None or isinstance(value, bool) or not isinstance(value, numbers.Real):
        return None
    try:
        return float(value)
    except OverflowError:
        return math.inf


def clip(text: str, limit: int = MAX_QUOTE) -> str:
    """``text`` cut to ``limit`` characters with "..." (for one-line error messages)."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def short(value: Any, limit: int = MAX_QUOTE) -> str:
    """``repr(value)``, cut to ``limit`` characters with "..." (for one-line error messages)."""
    text = repr(value)
    if len(text) > limit:
        return text[: limit - 3] + "..."
    return text


def _strict_loader():
    """The safe loader with YAML 1.2 decimal numbers only, unique keys, and no anchors or aliases."""
    if "loader" in _LOADERS:
        return _LOADERS["loader"]
    import yaml

    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

    class StrictSafeLoader(base):  # type: ignore[misc, valid-type]
        yaml_implicit_resolvers: dict = {}

        def compose_node(self, parent, index):
            if self.check_event(yaml.AliasEvent):
                event = self.peek_event()
                raise yaml.composer.ComposerError(None, None, "YAML aliases are not allowed", event.start_mark)
            node = super().compose_node(parent, index)
            if getattr(node, "anchor", None):  # pragma: no cover - libyaml keeps no anchor on nodes
                raise yaml.composer.ComposerError(None, None, "YAML anchors are not allowed", node.start_mark)
            return node

        def construct_mapping(self, node, deep=False):
            seen = set()
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=deep)
                try:
                    dup = key in seen
                except TypeError:  # unhashable key: let SafeConstructor report it
                    break
                if dup:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key {short(key)}", key_node.start_mark
                    )
                seen.add(key)
            return super().construct_mapping(node, deep=deep)

    for tag, pattern, first in (
        ("tag:yaml.org,2002:bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
        ("tag:yaml.org,2002:int", r"^[-+]?[0-9]+$", "-+0123456789"),
        ("tag:yaml.org,2002:float", FLOAT_RE.pattern, "-+0123456789."),
        ("tag:yaml.org,2002:null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""]),
    ):
        StrictSafeLoader.add_implicit_resolver(tag, re.compile(pattern), list(first))
    # decimal only, also under an explicit tag ("!!int 0x10", "!!float 1:30" are errors, not numbers):
    # "010" is ten (SafeConstructor would read it as octal 8)
    StrictSafeLoader.add_constructor("tag:yaml.org,2002:int", _decimal_constructor(int))
    StrictSafeLoader.add_constructor("tag:yaml.org,2002:float", _decimal_constructor(float))
    _LOADERS["loader"] = StrictSafeLoader
    return StrictSafeLoader


_INT_RE = re.compile(r"^[-+]?[0-9]+$")
#: Digits of an integer read exactly; a longer one is read as a float (Python refuses to convert
#: more than 4300 digits, and no parameter needs them).
_MAX_INT_DIGITS = 400


def _decimal_constructor(kind):
    """The YAML constructor of ``!!int`` (``kind=int``) or ``!!float``: decimal text only (:data:`FLOAT_RE`)."""
    import yaml

    def construct(loader, node):
        text = str(loader.construct_scalar(node)).strip()
        if kind is int and _INT_RE.match(text):
            return int(text, 10) if len(text) <= _MAX_INT_DIGITS else float(text)
        if kind is float and FLOAT_RE.match(text):
            return float(text)
        what = "a decimal integer" if kind is int else "a decimal number"
        raise yaml.constructor.ConstructorError(None, None, f"{short(text)} is not {what}", node.start_mark)

    return construct


#: Where an anchor (``&name``) or alias (``*name``) could start: ``&``/``*`` followed by a character that
#: is not a space (a name has at least one), at the start of a line or after a space, a line break, a flow
#: indicator, a colon, a quote, a question mark (in a flow collection ``?`` starts a key even when a
#: property follows it directly: ``[?&a x]``) or a byte-order mark.  A node's properties can only start
#: there: after any other character the ``&`` or ``*`` is inside a plain scalar (``A&A``, ``2*x``) or a
#: tag; in a comment or a quoted scalar a match only costs the exact event scan.  A superset of the real
#: anchors and aliases (tests/io/test_yamlfile.py checks it on generated documents), so the packaged
#: files' "A&A" and "Blum & Wurm" skip that scan (~1 ms a file at start-up).
_MAY_ALIAS = re.compile(r"(?:^|[\s\[\]{},:?\"'\ufeff])[&*]\S", re.M)


def _refuse_aliases(text: str) -> None:
    """Raise before composing when the text uses anchors or aliases (the C composer would expand them)."""
    import yaml

    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    for event in yaml.parse(text, Loader=base):
        if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None):
            what = "aliases" if isinstance(event, yaml.AliasEvent) else "anchors"
            raise yaml.composer.ComposerError(None, None, f"YAML {what} are not allowed", event.start_mark)


def safe_yaml_load(text: str) -> Any:
    """Parse YAML with the *safe* loader only: decimal numbers, unique keys, no anchors or aliases.

    The loader is libyaml's C build of the SafeLoader (identical accepted
    subset, ~8x faster, which matters for CLI start-up), or PyYAML's
    SafeLoader without libyaml, with the implicit resolvers of this module
    (numbers as :data:`FLOAT_RE`, booleans ``true``/``false``, ``null``);
    problems raise ``yaml.YAMLError``.
    """
    import yaml

    if _MAY_ALIAS.search(text):  # cheap pre-check; the event scan is exact
        _refuse_aliases(text)
    try:
        return yaml.load(text, Loader=_strict_loader())  # noqa: S506 - a SafeLoader subclass
    except RecursionError:  # PyYAML's pure-Python composer on deep nesting (libyaml has a depth limit)
        raise yaml.composer.ComposerError(None, None, "exceeded maximum nesting depth", None) from None


def yaml_error_text(exc) -> str:
    """' at line N (problem)' for a yaml.YAMLError, as far as it says."""
    mark = getattr(exc, "problem_mark", None)
    loc = f" at line {mark.line + 1}" if mark is not None else ""
    problem = getattr(exc, "problem", None)
    return loc + (f" ({problem})" if problem else "")


def read_yaml_file(path: Path, what: str, error: type[Exception]) -> Any:
    """Read and safely parse the YAML file ``path``.

    Parameters
    ----------
    path : Path
    what : str
        What the file is, for messages ("parameter file", "experiment file").
    error : exception class
        Raised with a one-line message naming the file.
    """
    import yaml

    where = str(path)
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_YAML_BYTES + 1)
        if len(data) > MAX_YAML_BYTES:
            raise error(f"{where}: larger than {MAX_YAML_BYTES // 1024} KiB, not a {what}")
        text = data.decode("utf-8-sig")
    except FileNotFoundError:
        raise error(f"{where}: {what} not found") from None
    except IsADirectoryError:
        raise error(f"{where}: is a directory, not a {what}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise error(f"{where}: cannot read {what} ({exc.__class__.__name__})") from None
    try:
        return safe_yaml_load(text)
    except yaml.YAMLError as exc:
        raise error(f"{where}: malformed YAML{yaml_error_text(exc)}") from None

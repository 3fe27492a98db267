"""Reading YAML data files and numbers written as text: one reader for every file dustmap reads.

Parameter sets (:mod:`dustmap.model.params`) and the experiment table
(:mod:`dustmap.maps.experiments`) are YAML files; ``--set KEY=VALUE`` and CSV
cells are numbers written as text.  This module is a leaf (it imports nothing
else of dustmap), so every layer may use it.

* Files are only ever parsed with YAML's *safe* loader (libyaml's
  ``CSafeLoader`` where PyYAML was built with it, else PyYAML's
  ``SafeLoader``), so no tag can construct a Python object, and a mapping key
  given twice is an error instead of silently keeping the last value.
* :func:`parse_number` is the one definition of a number written as text.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

__all__ = ["FLOAT_RE", "parse_number", "safe_yaml_load", "yaml_error_text", "read_yaml_file"]

#: A decimal number as text: optional sign, digits with an optional decimal
#: point, optional exponent ("1e-4", "-2.5", ".5", "3.").
FLOAT_RE = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

_LOADERS: dict[str, Any] = {}


def parse_number(text: str) -> float | None:
    """The float written in ``text`` (surrounding blanks ignored), or None if it is not a decimal number."""
    s = text.strip()
    return float(s) if FLOAT_RE.match(s) else None


def _unique_key_loader():
    """A SafeLoader (libyaml's CSafeLoader where available) that rejects duplicate keys."""
    if "loader" in _LOADERS:
        return _LOADERS["loader"]
    import yaml

    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

    class UniqueKeySafeLoader(base):  # type: ignore[misc, valid-type]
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
                        None, None, f"duplicate key {key!r}", key_node.start_mark
                    )
                seen.add(key)
            return super().construct_mapping(node, deep=deep)

    _LOADERS["loader"] = UniqueKeySafeLoader
    return UniqueKeySafeLoader


def safe_yaml_load(text: str) -> Any:
    """Parse YAML with the *safe* loader only, rejecting duplicate mapping keys.

    The loader is libyaml's C build of the same SafeLoader that
    ``yaml.safe_load`` uses (identical accepted subset, ~8x faster, which
    matters for CLI start-up), or PyYAML's SafeLoader without libyaml; a key
    given twice raises a ``yaml.YAMLError`` (plain PyYAML keeps the last one
    silently).
    """
    import yaml

    return yaml.load(text, Loader=_unique_key_loader())  # noqa: S506 - a SafeLoader subclass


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
        text = path.read_text(encoding="utf-8")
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

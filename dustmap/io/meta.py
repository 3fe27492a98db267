"""What every machine-readable output says about itself: schema version, dustmap version, parameter set.

Each output carries a *meta* mapping::

    {"schema": "dustmap-classify/1", "dustmap": "0.1.0",
     "params": {"name": "guettler2010", "overrides": {"epsilon": 0.2}, "digest": "sha256:..."}}

* JSON and JSON lines: the three keys lead every record;
* CSV: a first line ``# dustmap {...}`` holding the meta as compact JSON
  (readers: ``pandas.read_csv(f, comment="#")``, ``numpy.loadtxt``'s default);
* ``.npz``: a member ``meta`` (a 0-d string array holding the JSON).

Schema names and versions (:data:`SCHEMAS`) are documented in docs/cli.md:
the number changes only when a key or column is removed, renamed, or changes
meaning or unit; added keys and columns keep it (consumers ignore what they
do not know).
"""

from __future__ import annotations

import json
from typing import Any

__all__ = ["SCHEMAS", "meta", "meta_json", "read_csv_meta", "CSV_META_PREFIX"]

#: output kind -> schema name/version.
SCHEMAS: dict[str, str] = {
    "classify": "dustmap-classify/1",  # a JSON record of dustmap classify
    "outcome": "dustmap-outcome/1",  # a JSON record of dustmap outcome (with products)
    "classify-table": "dustmap-classify-table/1",  # CSV / .npz columns of dustmap classify --input
    "outcome-table": "dustmap-outcome-table/1",  # CSV / .npz columns of dustmap outcome --input
    "census": "dustmap-census/1",  # the JSON document of dustmap census
}

#: The first line of a CSV output starts with this.
CSV_META_PREFIX = "# dustmap "


def meta(kind: str, params) -> dict[str, Any]:
    """The meta mapping of an output of ``kind`` (a key of :data:`SCHEMAS`) computed with ``params``."""
    from .. import __version__

    return {"schema": SCHEMAS[kind], "dustmap": __version__, "params": params.identity()}


def meta_json(kind: str, params) -> str:
    """:func:`meta` as compact JSON text."""
    return json.dumps(meta(kind, params), allow_nan=False)


def read_csv_meta(first_line: str) -> dict[str, Any] | None:
    """The meta of a CSV output from its first line, or None if the line is not a dustmap meta line."""
    if not first_line.startswith(CSV_META_PREFIX):
        return None
    try:
        doc = json.loads(first_line[len(CSV_META_PREFIX):])
    except ValueError:
        return None
    return doc if isinstance(doc, dict) else None

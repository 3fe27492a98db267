"""JSON Schemas of dustmap's JSON records (package data).

``classify-record-1.schema.json`` (schema ``dustmap-classify/1``) and
``outcome-record-1.schema.json`` (``dustmap-outcome/1``, which refers to the
first).  :func:`schema_path` gives a file; docs/cli.md describes the schema
versions.
"""

from importlib import resources
from pathlib import Path

__all__ = ["SCHEMA_FILES", "schema_path"]

#: schema name -> file name.
SCHEMA_FILES = {"dustmap-classify/1": "classify-record-1.schema.json", "dustmap-outcome/1": "outcome-record-1.schema.json"}


def schema_path(schema: str) -> Path:
    """The JSON Schema file of a record schema name such as ``"dustmap-classify/1"``."""
    return Path(str(resources.files(__name__) / SCHEMA_FILES[schema]))

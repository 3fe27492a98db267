"""``dustmap classify``: the type and outcome label(s) of one collision or a batch file."""

from __future__ import annotations

import sys

from ..model.classify import InputError, classify
from .batch import collision_command, route
from .common import console, fail, print_json

__all__ = ["classify_cmd"]


@collision_command("classify")
def classify_cmd(**opts):
    """Classify a collision: its type and outcome label(s) with probabilities.

    \b
    M1, M2  masses [g] (either body may be the heavier one)
    V       collision velocity [cm/s]
    PHI1, PHI2  volume filling factors in (0, 1]

    \b
    Examples:
      dustmap classify 1e-3 1e-3 10 0.15 0.15
      dustmap classify 1e-3 1 200 0.15 0.64 --format json
      dustmap classify --input collisions.csv --output result.npz

    Batch row numbers in error messages count data rows after the header
    (row 1 = first collision).
    """
    one = route("classify", **opts)
    if one is not None:
        _classify_one(*one, opts["r_m"], opts["fmt"], opts["jsonl"])


def _classify_one(parsed, params, r_m, fmt, jsonl) -> None:
    from ..io.meta import meta
    from ..io.records import classification_record

    try:
        c = classify(*([x] for x in parsed), params=params, r_m=r_m)
    except InputError as exc:
        raise fail(exc) from None
    if jsonl or fmt == "json":
        print_json(classification_record(c, 0, meta("classify", params)), compact=jsonl)
    elif fmt == "csv":
        import numpy as np

        from ..io.batch import Chunk
        from ..io.writers import BatchSpec, CsvWriter

        writer = CsvWriter(sys.stdout, BatchSpec("classify", params))
        writer.write(Chunk(1, *(np.array([x], dtype=float) for x in parsed)), c)
    else:
        from ..io.tables import render_classification

        render_classification(classification_record(c, 0), console())

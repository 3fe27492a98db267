"""``dustmap outcome``: one collision in full, with products and equations, or a batch file."""

from __future__ import annotations

import sys

from ..model.classify import InputError
from .batch import collision_command, route
from .common import console, fail, print_json

__all__ = ["outcome_cmd"]


@collision_command("outcome")
def outcome_cmd(**opts):
    """Report a collision in full: type, outcomes, products and equations.

    \b
    M1, M2  masses [g] (either body may be the heavier one)
    V       collision velocity [cm/s]
    PHI1, PHI2  volume filling factors in (0, 1]

    For each possible outcome: its probability, growth colour, the product
    bodies (mass, filling factor), the fragment population (mass, largest
    fragment, power-law index), transferred and eroded mass, and the
    equations of Güttler et al. (2010) used, by their labels.  With --input,
    every row of a batch file (CSV/JSON/JSON lines/.npz output; the columns
    are in docs/cli.md).

    \b
    Examples:
      dustmap outcome 1e-3 1 200 0.15 0.64
      dustmap outcome 1 1 50 0.3 0.3 --format json
      dustmap outcome --input collisions.csv --output products.npz
    """
    one = route("outcome", **opts)
    if one is not None:
        _outcome_one(*one, opts["r_m"], opts["fmt"], opts["jsonl"])


def _outcome_one(parsed, params, r_m, fmt, jsonl) -> None:
    from ..io.meta import meta
    from ..io.records import outcome_record
    from ..model.outcome import outcome

    try:
        o = outcome(*([x] for x in parsed), params=params, r_m=r_m)
    except InputError as exc:
        raise fail(exc) from None
    if jsonl or fmt == "json":
        print_json(outcome_record(o, params, 0, meta("outcome", params)), compact=jsonl)
    elif fmt == "csv":
        import numpy as np

        from ..io.batch import Chunk
        from ..io.writers import BatchSpec, CsvWriter

        CsvWriter(sys.stdout, BatchSpec("outcome", params)).write(Chunk(1, *(np.array([x], dtype=float) for x in parsed)), o)
    else:
        from ..io.tables import render_outcome

        render_outcome(outcome_record(o, params, 0), console())

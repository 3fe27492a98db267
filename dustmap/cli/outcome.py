"""``dustmap outcome``: one collision in full, with products and equations, or a batch file."""

from __future__ import annotations

import click

from ..model.classify import InputError
from .batch import batch_options, check_batch_options, run_batch
from .common import (
    COMMAND_CONTEXT,
    Command,
    OneLineUsageError,
    console,
    effective_params,
    fail,
    params_options,
    parse_values,
    print_json,
)

__all__ = ["outcome_cmd"]


@click.command("outcome", cls=Command, context_settings=COMMAND_CONTEXT)
@params_options
@click.argument("values", nargs=-1, metavar="M1 M2 V PHI1 PHI2")
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "json", "csv"]),
    default=None,
    help="Output format.  [default: table for one collision, csv for --input (or the --output suffix)]",
)
@click.option("--jsonl", is_flag=True, help="JSON lines: one compact JSON object per collision.")
@batch_options
def outcome_cmd(values, params_path, set_items, r_m, fmt, jsonl, input_path, output, chunk_size, no_echo, quiet):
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
    parsed = parse_values(values, allow_none=input_path is not None, batch_hint=True)
    if jsonl and fmt not in (None, "json"):
        raise OneLineUsageError(f"--jsonl conflicts with --format {fmt}")
    check_batch_options(input_path, output, chunk_size, no_echo)
    params = effective_params(params_path, set_items, r_m)
    if input_path is not None:
        if parsed is not None:
            raise OneLineUsageError("give either M1 M2 V PHI1 PHI2 or --input FILE, not both")
        if fmt == "table":
            raise OneLineUsageError("--format table is for one collision; with --input use csv, json or --jsonl")
        run_batch("outcome", input_path, output, fmt, jsonl, chunk_size, quiet, no_echo, params, r_m)
        return
    _outcome_one(parsed, params, r_m, fmt, jsonl)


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
        import sys

        import numpy as np

        from ..io.batch import Chunk
        from ..io.writers import BatchSpec, CsvWriter

        CsvWriter(sys.stdout, BatchSpec("outcome", params)).write(Chunk(1, *(np.array([x], dtype=float) for x in parsed)), o)
    else:
        from ..io.tables import render_outcome

        render_outcome(outcome_record(o, params, 0), console())

"""``dustmap classify``: the type and outcome label(s) of one collision or a batch file."""

from __future__ import annotations

import sys

import click

from ..model.classify import InputError, classify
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

__all__ = ["classify_cmd"]


@click.command("classify", cls=Command, context_settings=COMMAND_CONTEXT)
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
def classify_cmd(values, params_path, set_items, r_m, fmt, jsonl, input_path, output, chunk_size, no_echo, quiet):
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
    parsed = parse_values(values, allow_none=input_path is not None, batch_hint=True)
    if jsonl and fmt not in (None, "json"):
        raise OneLineUsageError(f"--jsonl conflicts with --format {fmt}")
    check_batch_options(input_path, output, chunk_size, no_echo)
    if input_path is not None:
        if parsed is not None:
            raise OneLineUsageError("give either M1 M2 V PHI1 PHI2 or --input FILE, not both")
        if fmt == "table":
            raise OneLineUsageError("--format table is for one collision; with --input use csv, json or --jsonl")
        params = effective_params(params_path, set_items, r_m)
        run_batch("classify", input_path, output, fmt, jsonl, chunk_size, quiet, no_echo, params, r_m)
        return
    _classify_one(parsed, effective_params(params_path, set_items, r_m), r_m, fmt, jsonl)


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

"""``dustmap classify``: the type and outcome label(s) of one collision or a batch file."""

from __future__ import annotations

import sys

import click

from ..model.classify import InputError, classify
from .common import (
    COMMAND_CONTEXT,
    Command,
    OneLineUsageError,
    console,
    fail,
    library_errors,
    params_options,
    parse_values,
    print_json,
    resolve_params,
    silence_stdout,
    stderr_isatty,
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
@click.option(
    "--input",
    "input_path",
    type=click.Path(dir_okay=False, allow_dash=True),
    default=None,
    metavar="FILE",
    help="Classify a batch: CSV with columns m1,m2,v,phi1,phi2 (- for stdin) or .npz with those arrays.",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, allow_dash=True),
    default=None,
    metavar="FILE",
    help="Write the batch result to FILE; the suffix (.csv, .json, .jsonl, .npz) names the format.  [default: stdout]",
)
@click.option(
    "--chunk-size",
    type=click.IntRange(min=1),
    default=None,
    metavar="N",
    help="Rows classified per chunk (memory bound).  [default: 100000]",
)
@click.option("-q", "--quiet", is_flag=True, help="No progress bar (it is shown on a terminal for multi-chunk runs only).")
def classify_cmd(values, params_path, set_items, r_m, fmt, jsonl, input_path, output, chunk_size, quiet):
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
    if input_path is not None:
        if parsed is not None:
            raise OneLineUsageError("give either M1 M2 V PHI1 PHI2 or --input FILE, not both")
        if fmt == "table":
            raise OneLineUsageError("--format table is for one collision; with --input use csv, json or --jsonl")
        params = resolve_params(params_path, set_items)
        _classify_batch(input_path, output, fmt, jsonl, chunk_size, quiet, params, r_m)
        return
    if output is not None:
        raise OneLineUsageError("--output needs --input FILE (a batch)")
    if chunk_size is not None:
        raise OneLineUsageError("--chunk-size needs --input FILE (a batch)")
    _classify_one(parsed, params_path, set_items, r_m, fmt, jsonl)


def _classify_one(parsed, params_path, set_items, r_m, fmt, jsonl) -> None:
    params = resolve_params(params_path, set_items)
    from ..io.records import classification_record

    try:
        c = classify(*([x] for x in parsed), params=params, r_m=r_m)
    except InputError as exc:
        raise fail(exc) from None
    if jsonl or fmt == "json":
        print_json(classification_record(c, 0), compact=jsonl)
    elif fmt == "csv":
        from ..io.batch import Chunk
        from ..io.writers import CsvWriter

        chunk = Chunk(1, *_one_row(parsed))
        CsvWriter(sys.stdout).write(chunk, c)
    else:
        from ..io.tables import render_classification

        render_classification(classification_record(c, 0), console())


def _one_row(parsed):
    import numpy as np

    return [np.array([x], dtype=float) for x in parsed]


class _Progress:
    """A rich progress bar on stderr, started only once a run needs a second chunk."""

    def __init__(self, reader, enabled: bool):
        self.reader = reader
        self.enabled = enabled
        self.bar = None
        self.rows = 0

    def update(self, n_rows: int, last_chunk_full: bool) -> None:
        self.rows += n_rows
        r = self.reader
        if not self.enabled:
            return
        if self.bar is None:
            more = (r.total is not None and r.done < r.total) or (r.total is None and last_chunk_full)
            if not more:
                return
            from rich.console import Console
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

            cols = [TextColumn("classifying"), BarColumn(), TextColumn("{task.fields[rows]} rows")]
            cols += [TimeElapsedColumn(), TimeRemainingColumn()]
            self.bar = Progress(*cols, console=Console(stderr=True, force_terminal=True), transient=True)
            self.task = self.bar.add_task("classify", total=r.total, rows=0)
            self.bar.start()
        self.bar.update(self.task, completed=r.done, rows=self.rows)

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _classify_batch(input_path, output, fmt, jsonl, chunk_size, quiet, params, r_m) -> None:
    from ..io import batch as batchio
    from ..io import writers

    try:
        out_fmt = writers.output_format(output, fmt, jsonl)
        reader = batchio.open_reader(
            input_path, chunk_size or batchio.DEFAULT_CHUNK, stdin=sys.stdin
        )
        progress = _Progress(reader, enabled=not quiet and stderr_isatty())
        try:
            with writers.open_writer(out_fmt, output, stdout=sys.stdout) as writer:
                for chunk, c in batchio.classify_chunks(reader, params, r_m):
                    writer.write(chunk, c)
                    progress.update(len(chunk), len(chunk) == reader.chunk_rows)
        finally:
            progress.stop()
    except library_errors() as exc:
        raise fail(exc) from None
    except BrokenPipeError:
        silence_stdout()
        sys.exit(1)
    except OSError as exc:
        where = output if output not in (None, "-") else "stdout"
        raise click.ClickException(f"{where}: cannot write output ({exc.strerror or exc.__class__.__name__})") from None

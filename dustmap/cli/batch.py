"""Batch files for ``dustmap classify`` and ``dustmap outcome``: read in chunks, evaluate, write, with a progress bar.

Shared by both commands: the options (``--input``, ``-o/--output``,
``--chunk-size``, ``--no-echo``, ``-q``), the check that the output is not the
input, and the run itself (:func:`run_batch`).  The output is complete or
absent (:class:`dustmap.io.atomic.AtomicOutput`), on errors and interrupts alike.
"""

from __future__ import annotations

import sys

import click

from .common import OneLineUsageError, fail, library_errors, output_is_input, silence_stdout, stderr_isatty

__all__ = ["collision_command", "batch_options", "check_batch_options", "run_batch"]


def collision_command(name: str):
    """The shared front of ``classify`` and ``outcome``: the values, ``--params/--set/--rm``,
    ``--format``, ``--jsonl`` and the batch options, in that order."""
    from .common import COMMAND_CONTEXT, Command, params_options

    def wrap(f):
        f = batch_options(f)
        f = click.option("--jsonl", is_flag=True, help="JSON lines: one compact JSON object per collision.")(f)
        f = click.option(
            "--format", "fmt", type=click.Choice(["table", "json", "csv"]), default=None,
            help="Output format.  [default: table for one collision, csv for --input (or the --output suffix)]",
        )(f)
        f = click.argument("values", nargs=-1, metavar="M1 M2 V PHI1 PHI2")(f)
        f = params_options(f)
        return click.command(name, cls=Command, context_settings=COMMAND_CONTEXT)(f)

    return wrap


def route(kind: str, values, params_path, set_items, r_m, fmt, jsonl, input_path, output, chunk_size, no_echo, quiet, with_support):
    """Check the options of a collision command; run a batch, or return (values, params) of one collision."""
    from .common import effective_params, parse_values, require_stdout

    parsed = parse_values(values, allow_none=input_path is not None, batch_hint=True)
    if jsonl and fmt not in (None, "json"):
        raise OneLineUsageError(f"--jsonl conflicts with --format {fmt}")
    check_batch_options(input_path, output, chunk_size, no_echo, with_support)
    if input_path is not None and parsed is not None:
        raise OneLineUsageError("give either M1 M2 V PHI1 PHI2 or --input FILE, not both")
    if input_path is not None and fmt == "table":
        raise OneLineUsageError("--format table is for one collision; with --input use csv, json or --jsonl")
    params = effective_params(params_path, set_items, r_m)
    if input_path is None or output in (None, "-"):
        require_stdout()
    if input_path is not None:
        run_batch(kind, input_path, output, fmt, jsonl, chunk_size, quiet, no_echo, params, r_m, with_support)
        return None
    return parsed, params


def batch_options(f):
    """``--input``, ``--output``, ``--chunk-size``, ``--no-echo``, ``--support`` and ``--quiet``."""
    f = click.option("-q", "--quiet", is_flag=True, help="No progress bar (it is shown on a terminal for multi-chunk runs only).")(f)
    f = click.option(
        "--support", "with_support", is_flag=True,
        help="Batch: add the distance to the nearest Table 1 experiment of each collision's panel "
        "(columns support_experiment, support_distance_dex; JSON: \"support\"). One collision always has it.",
    )(f)
    f = click.option(
        "--no-echo",
        "no_echo",
        is_flag=True,
        help="Leave out the echoed input (CSV/npz: the columns m1..phi2; JSON: v, input, projectile, target); rows keep their row numbers.",
    )(f)
    f = click.option(
        "--chunk-size", type=click.IntRange(min=1), default=None, metavar="N",
        help="Rows per chunk (memory bound).  [default: 65536]",
    )(f)
    f = click.option(
        "-o", "--output", type=click.Path(dir_okay=False, allow_dash=True), default=None, metavar="FILE",
        help="Write the batch result to FILE; the suffix (.csv, .json, .jsonl, .npz) names the format.  [default: stdout]",
    )(f)
    f = click.option(
        "--input", "input_path", type=click.Path(dir_okay=False, allow_dash=True), default=None, metavar="FILE",
        help="A batch: CSV with columns m1,m2,v,phi1,phi2 (- for stdin) or .npz with those arrays.",
    )(f)
    return f


def check_batch_options(input_path, output, chunk_size, no_echo, with_support=False) -> None:
    """Options that need ``--input`` without it are usage errors."""
    if input_path is None:
        for given, name in ((output, "--output"), (chunk_size, "--chunk-size"), (no_echo or None, "--no-echo"), (with_support or None, "--support")):
            if given is not None:
                raise OneLineUsageError(f"{name} needs --input FILE (a batch)")


class _Progress:
    """A rich progress bar on stderr, started only once a run needs a second chunk."""

    def __init__(self, reader, enabled: bool, verb: str):
        self.reader = reader
        self.enabled = enabled
        self.verb = verb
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

            cols = [TextColumn(self.verb), BarColumn(), TextColumn("{task.fields[rows]} rows")]
            cols += [TimeElapsedColumn(), TimeRemainingColumn()]
            self.bar = Progress(*cols, console=Console(stderr=True, force_terminal=True), transient=True)
            self.task = self.bar.add_task(self.verb, total=r.total, rows=0)
            self.bar.start()
        self.bar.update(self.task, completed=r.done, rows=self.rows)

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def run_batch(kind: str, input_path, output, fmt, jsonl, chunk_size, quiet, no_echo, params, r_m, with_support=False) -> None:
    """Evaluate a batch file with ``classify`` or ``outcome`` (``kind``) and write the result."""
    from ..io import batch, writers
    from ..model.classify import classify
    from ..model.outcome import outcome

    if output_is_input(input_path, output):
        what = "the file on stdin" if input_path == "-" else "the input file"
        raise click.ClickException(f"{output}: is {what}; write the result to another file")
    try:
        out_fmt = writers.output_format(output, fmt, jsonl)
        reader = batch.open_reader(input_path, chunk_size or batch.DEFAULT_CHUNK, stdin=sys.stdin)
        capacity = reader.capacity() if out_fmt == "npz" else None
        spec = writers.BatchSpec(kind, params, echo=not no_echo, support=with_support)
        progress = _Progress(reader, not quiet and stderr_isatty(), "classifying" if kind == "classify" else "computing outcomes")
        fn = classify if kind == "classify" else outcome
        try:
            with writers.open_writer(out_fmt, output, spec, capacity, stdout=sys.stdout) as writer:
                for chunk, result in batch.evaluate_chunks(reader, fn, params, r_m):
                    writer.write(chunk, result)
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

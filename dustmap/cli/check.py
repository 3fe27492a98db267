"""``dustmap check``: recompute a stored output and report what differs (exit 0 same, 1 differs, 2 unusable)."""

from __future__ import annotations

import errno
import math
import sys

import click

from .common import CONTEXT, Command, Decimal, one_line, params_options, silence_stdout

__all__ = ["check_cmd"]


class _Unusable(click.ClickException):
    """The file cannot be checked: one line, exit status 2."""

    exit_code = 2


def _rtol(ctx, param, value):
    if not (math.isfinite(value) and 0 <= value < 1):
        raise click.BadParameter(f"must be a number in [0, 1), got {value:g}")
    return value


@click.command("check", cls=Command, context_settings=CONTEXT)
@click.argument("file", type=click.Path(dir_okay=False), metavar="FILE")
@params_options
@click.option("--rtol", type=Decimal(), default=1e-9, show_default=True, callback=_rtol,
              help="Relative tolerance for numbers: |stored - now| <= rtol * max(|stored|, |now|).")
@click.option("--max-lines", type=click.IntRange(min=0), default=100, show_default=True, metavar="N",
              help="Differing records listed (all are counted).")
@click.option("--chunk-size", type=click.IntRange(min=1), default=100_000, show_default=True, metavar="N", help="Records per chunk.")
def check_cmd(file, params_path, set_items, r_m, rtol, max_lines, chunk_size):
    """Recompute every record of a stored dustmap output and report what differs.

    FILE is a JSON, JSON-lines, CSV or .npz output of `dustmap classify` or
    `dustmap outcome` (one collision or a batch).  It is recomputed with the
    parameter set recorded in it (or with --params/--set/--rm, and then a
    differing parameter digest is itself reported).  Labels, types, growth
    colours and flags must agree exactly, numbers to --rtol.  One line per
    differing record (row, field, stored, now), then a summary.

    \b
    Exit status: 0 nothing differs, 1 something differs, 2 the file cannot be checked.

    \b
    Examples:
      dustmap check pinned.jsonl
      dustmap check results.npz --rtol 1e-6
    """
    from ..io.check import CheckError, check_file
    from .common import effective_params

    try:
        given = effective_params(params_path, set_items, r_m) if (params_path or set_items or r_m is not None) else None
    except click.ClickException as exc:  # a bad --params/--set: nothing can be checked (status 1 would read "differs")
        raise _Unusable(exc.message) from None
    try:
        report = check_file(file, given, rtol, chunk_size, max_lines)
    except CheckError as exc:
        raise _Unusable(one_line(exc)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise _Unusable(f"{file}: cannot read ({getattr(exc, 'strerror', None) or exc.__class__.__name__})") from None
    try:
        _print_report(report)
    except OSError as exc:
        if exc.errno == errno.EPIPE:
            raise
        silence_stdout()
        raise _Unusable(f"stdout: cannot write the report ({exc.strerror or exc.__class__.__name__})") from None
    raise SystemExit(0 if report.ok else 1)


def _print_report(report) -> None:
    for note in ([report.params_note] if report.params_note else []) + report.notes:
        click.echo(note)
    for d in report.differences:
        click.echo(d.line())
    hidden = report.differing - len(report.differences)
    if hidden > 0:
        click.echo(f"... and {hidden} more differing records")
    click.echo(report.summary())
    if sys.stdout is not None:
        sys.stdout.flush()

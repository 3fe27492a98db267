"""What every dustmap command shares: one-line errors, the parameter options, value parsing, output helpers.

Exit codes: 0 = success; 1 = invalid input (out-of-range values, a bad
parameter or batch file, an unwritable output); 2 = the command line cannot be
parsed (unknown option, wrong number of values, a non-number, an invalid
option value or combination).  Every error is one ``Error: ...`` line on
stderr, never a traceback or a usage block.
"""

from __future__ import annotations

import json
import math
import os
import stat
import sys

import click

from ..io.yamlfile import parse_number as _decimal
from ..io.yamlfile import clip, short
from ..model.params import PARAM_SPECS, ParameterError, load_params, parse_set_options, validate_value

__all__ = [
    "CONTEXT",
    "COMMAND_CONTEXT",
    "OneLineUsageError",
    "Command",
    "fail",
    "library_errors",
    "params_options",
    "resolve_params",
    "effective_params",
    "parse_values",
    "is_number",
    "parse_number",
    "one_line",
    "Decimal",
    "require_stdout",
    "print_json",
    "console",
    "stderr_isatty",
    "silence_stdout",
]

CONTEXT = {"help_option_names": ["-h", "--help"]}
#: Negative numbers ("-1e-3") must reach the positional arguments (then the
#: library names them) instead of being taken for unknown options.
COMMAND_CONTEXT = {**CONTEXT, "ignore_unknown_options": True}
VALUE_NAMES = ("m1", "m2", "v", "phi1", "phi2")


def one_line(text) -> str:
    """``text`` as one line: runs of whitespace (newlines too) become one space, other control
    characters are escaped (a file name or a header cell may hold a newline, a NUL or an ESC)."""
    text = " ".join(str(text).split())
    return text if text.isprintable() else "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class OneLineUsageError(click.ClickException):
    """A usage error shown as a single ``Error: ...`` line (exit code 2, as click's)."""

    exit_code = 2

    def __init__(self, message: str):
        super().__init__(one_line(message))


class Command(click.Command):
    """A command whose usage errors print one ``Error: ...`` line, no usage dump."""

    def make_context(self, info_name, args, parent=None, **extra):
        try:
            return super().make_context(info_name, args, parent=parent, **extra)
        except click.UsageError as exc:
            raise OneLineUsageError(exc.format_message()) from None


def fail(exc: Exception) -> click.ClickException:
    """One-line ``Error: ...`` (exit 1) from a library exception.

    The message is shown as it is (whitespace runs to one space): it may
    quote the user's data, which must not be rewritten (a CSV cell
    ``np.float64(0.5)`` was shown as ``'0.5' is not a number``).
    """
    return click.ClickException(one_line(exc))


def library_errors() -> tuple[type[Exception], ...]:
    """The library's input errors, each turned into a one-line message by :func:`fail`."""
    from ..io.batch import BatchInputError
    from ..model.classify import InputError

    return (InputError, ParameterError, BatchInputError)


# ---------------------------------------------------------------------------
# --params / --set / --rm
# ---------------------------------------------------------------------------
class Decimal(click.ParamType):
    """A number option read like every number dustmap reads (:func:`parse_number`: ``1e-3``,
    ``.5``; not ``1_000`` or full-width digits); ``nan`` and ``inf`` are kept, for the callback
    to name them as not finite."""

    name = "float"

    def convert(self, value, param, ctx):
        if isinstance(value, float):
            return value
        number = parse_number(str(value))
        if number is None:
            self.fail(f"{short(str(value))} is not a number", param, ctx)
        return number


def _check_rm(ctx, param, value):
    if value is None:
        return None
    if not (math.isfinite(value) and value >= 1):
        raise click.BadParameter(f"the critical mass ratio must be a finite number >= 1, got {value:g}")
    return value


def _complete_set(ctx, param, incomplete):
    from click.shell_completion import CompletionItem

    return [CompletionItem(f"{k}=") for k in PARAM_SPECS if k.startswith(incomplete)]


def params_options(f):
    """The parameter options of every command: ``--params``, ``--set`` (repeatable) and ``--rm``."""
    f = click.option(
        "--rm",
        "r_m",
        type=Decimal(),
        default=None,
        callback=_check_rm,
        metavar="R",
        help="Critical mass ratio r_m (>= 1): different-sized if m_t > r_m m_p.  [default: r_m of the parameter set, 10]",
    )(f)
    f = click.option(
        "--set",
        "set_items",
        multiple=True,
        metavar="KEY=VALUE",
        shell_complete=_complete_set,
        help="Override one parameter of the set (repeatable), e.g. --set epsilon=0.2.",
    )(f)
    f = click.option(
        "--params",
        "params_path",
        default=None,
        metavar="NAME|FILE",
        help="Parameter set: a shipped set by name (dustmap params --list) or a YAML file.  [default: guettler2010, Table 2]",
    )(f)
    return f


def resolve_params(params_path, set_items, r_m=None):
    """The Params of ``--params`` and ``--set``, or a one-line error (``r_m``: the ``--rm`` given
    with them, which must not give r_m a second value)."""
    try:
        overrides = parse_set_options(list(set_items))
        if r_m is not None and "r_m" in overrides:
            raise ParameterError(f"--rm {r_m:g} and --set r_m={clip(overrides['r_m'])} give r_m twice; give one")
        return load_params(params_path, overrides or None)
    except ParameterError as exc:
        raise fail(exc) from None


def effective_params(params_path, set_items, r_m):
    """:func:`resolve_params` with ``--rm`` folded in, so an output's recorded parameter set
    (:meth:`~dustmap.Params.identity`) is the one in force."""
    params = resolve_params(params_path, set_items, r_m)
    if r_m is not None and r_m != params.r_m:
        try:  # the range of the parameter r_m (a traceback from Params.replace before)
            validate_value("r_m", r_m, "--rm")
        except ParameterError as exc:
            raise OneLineUsageError(f"Invalid value for '--rm': {str(exc).removeprefix('--rm: ')}") from None
        params = params.replace(r_m=r_m)
    return params


# ---------------------------------------------------------------------------
# positional values
# ---------------------------------------------------------------------------
def parse_number(s: str) -> float | None:
    """A positional value or option as a float, or None: decimal numbers only
    (:func:`dustmap.io.yamlfile.parse_number`), and the words ``nan``/``inf``/``infinity``
    (read as floats, so that the library names them as not finite)."""
    number = _decimal(s)
    if number is None and s.strip().lstrip("+-").lower() in ("nan", "inf", "infinity"):
        number = float(s)
    return number


def is_number(s: str) -> bool:
    return parse_number(s) is not None


def parse_values(values, allow_none: bool = False, batch_hint: bool = False):
    """Five numbers from the positional arguments, or None when absent and allowed."""
    from ..model.classify import InputError, validate_inputs

    for s in values:
        if s.startswith("-") and not is_number(s):
            raise OneLineUsageError(f"no such option: {s}")
    if not values and allow_none:
        return None
    if len(values) != 5:
        hint = " (or --input FILE)" if batch_hint else ""
        raise OneLineUsageError(f"expected 5 values M1 M2 V PHI1 PHI2{hint}, got {len(values)}")
    out = []
    for name, s in zip(VALUE_NAMES, values):
        number = parse_number(s)
        if number is None:  # "1_000" and "１" are floats to Python, not numbers to dustmap
            raise OneLineUsageError(f"{name} must be a number, got {short(s)}")
        out.append(number)
    try:
        validate_inputs(*out)  # scalar check: messages without array indices
    except InputError as exc:
        raise fail(exc) from None
    return out


# ---------------------------------------------------------------------------
# output
# ---------------------------------------------------------------------------
def same_file(a, b) -> bool:
    """Do the paths ``a`` and ``b`` name one regular file: the same existing file (also through a
    link or a hard link), or one path once the links are resolved (a file not created yet)?  Two
    names of one device (``/dev/null``) are not: writing it twice is harmless."""
    try:
        sa, sb = os.stat(a), os.stat(b)
    except (OSError, ValueError):
        missing = not (os.path.lexists(os.path.realpath(a)) or os.path.lexists(os.path.realpath(b)))
        return missing and os.path.realpath(a) == os.path.realpath(b)
    return stat.S_ISREG(sa.st_mode) and (sa.st_dev, sa.st_ino) == (sb.st_dev, sb.st_ino)


def output_is_input(input_path: str, output: str | None) -> bool:
    """Is ``output`` the input file (also through a link, or as the file on stdin: ``--input - < f -o f``)?"""
    if output in (None, "-"):
        return False
    if input_path != "-":
        return same_file(input_path, output)
    try:
        src, out = os.fstat(sys.stdin.fileno()), os.stat(output)
    except (OSError, ValueError, AttributeError):  # no such file, or no stdin
        return False
    return stat.S_ISREG(src.st_mode) and (src.st_dev, src.st_ino) == (out.st_dev, out.st_ino)


def echo_wrote(*paths) -> None:
    """``wrote PATH [and PATH]`` on stdout, unless an output is stdout itself (``-o out.pdf`` linked to
    /dev/stdout): the line would end up inside the file."""
    try:
        out = os.fstat(sys.stdout.fileno())
        if any((st.st_dev, st.st_ino) == (out.st_dev, out.st_ino) for st in map(os.stat, paths)):
            return
    except (OSError, ValueError, AttributeError):  # no real stdout (a test runner's), or a path gone
        pass
    click.echo("wrote " + " and ".join(map(str, paths)))


def require_stdout() -> None:
    """A result that goes to stdout needs one: with stdout closed (``>&-``) it would be lost
    while the command reports success."""
    if sys.stdout is None:
        raise click.ClickException("stdout: cannot write output (it is closed)")


def print_json(obj, compact: bool = False) -> None:
    click.echo(json.dumps(obj, allow_nan=False, indent=None if compact else 2))


def console():
    from rich.console import Console

    return Console(highlight=False, emoji=False, soft_wrap=False)


def stderr_isatty() -> bool:
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


def silence_stdout() -> None:
    """After a broken pipe (``| head``) keep Python from complaining at exit."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass

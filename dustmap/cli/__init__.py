"""Command-line interface: a thin shell over the library (parse, call, serialize).

One module per command (:mod:`~dustmap.cli.classify`, :mod:`~dustmap.cli.outcome`,
:mod:`~dustmap.cli.map`, :mod:`~dustmap.cli.params`) plus the shared
:mod:`~dustmap.cli.common` (one-line errors, the parameter options, value
parsing).  A command's module is imported only when that command runs, so
``dustmap classify`` never loads the maps or matplotlib; serialization is in
:mod:`dustmap.io`.  Documentation: ``docs/cli.md``.
"""

from __future__ import annotations

import errno
import importlib
import signal
import sys
import threading

import click

from .. import __version__
from .common import CONTEXT

__all__ = ["main"]


class _LazyGroup(click.Group):
    """A group whose commands are imported only when they are used (CLI start-up)."""

    _lazy = {
        "classify": ("dustmap.cli.classify", "classify_cmd"),
        "outcome": ("dustmap.cli.outcome", "outcome_cmd"),
        "map": ("dustmap.cli.map", "map_command"),
        "params": ("dustmap.cli.params", "params_cmd"),
        "check": ("dustmap.cli.check", "check_cmd"),
        "census": ("dustmap.cli.census", "census_cmd"),
    }

    def invoke(self, ctx):
        """Run the command; Ctrl-C exits 130, SIGTERM 143 and SIGHUP 129, after every ``with`` block has
        cleaned up.  Every error is one line; a failed write to stdout (a full disk) is an error, not a traceback."""
        from .common import one_line, silence_stdout

        with _terminate_as_exception():
            try:
                result = super().invoke(ctx)
                if sys.stdout is not None:
                    sys.stdout.flush()  # a write error shows now, not as "Exception ignored" at exit
                return result
            except KeyboardInterrupt:
                click.echo("Interrupted", err=True)
                ctx.exit(130)
            except _Terminated as exc:
                click.echo(_SIGNALS[exc.signum][0], err=True)
                ctx.exit(_SIGNALS[exc.signum][1])
            except click.ClickException as exc:
                exc.message = one_line(exc.message)
                raise
            except OSError as exc:
                if exc.errno == errno.EPIPE:
                    raise  # click's: a closed pipe (| head) ends quietly with status 1
                silence_stdout()
                where = exc.filename if exc.filename is not None else "stdout"
                raise click.ClickException(one_line(f"{where}: cannot write output ({exc.strerror or exc.__class__.__name__})")) from None

    def make_context(self, info_name, args, parent=None, **extra):
        """Usage errors of the group itself (unknown command or option) as one ``Error:`` line."""
        from .common import OneLineUsageError

        no_args = getattr(click.exceptions, "NoArgsIsHelpError", ())
        try:
            return super().make_context(info_name, args, parent=parent, **extra)
        except no_args:
            raise
        except click.UsageError as exc:
            raise OneLineUsageError(exc.format_message()) from None

    def resolve_command(self, ctx, args):
        from .common import OneLineUsageError

        try:
            return super().resolve_command(ctx, args)
        except click.UsageError as exc:
            raise OneLineUsageError(exc.format_message()) from None

    def list_commands(self, ctx):
        return sorted(set(super().list_commands(ctx)) | set(self._lazy))

    def get_command(self, ctx, cmd_name):
        if cmd_name in self._lazy and cmd_name not in self.commands:
            module, attr = self._lazy[cmd_name]
            self.add_command(getattr(importlib.import_module(module), attr), name=cmd_name)
        return super().get_command(ctx, cmd_name)


class _Terminated(BaseException):
    """SIGTERM or SIGHUP, raised where the process is, so that temporary files are removed on the way out."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


#: Signals that end a command like Ctrl-C does (cleaning up), with their message and exit status 128 + n.
_SIGNALS = {signal.SIGTERM: ("Terminated", 143)}
if hasattr(signal, "SIGHUP"):  # the terminal went away (a closed ssh session)
    _SIGNALS[signal.SIGHUP] = ("Hangup", 129)


class _terminate_as_exception:
    """While active (main thread only), SIGTERM and SIGHUP raise :class:`_Terminated` instead of killing the process."""

    def __enter__(self):
        self.old = {}
        if threading.current_thread() is threading.main_thread():
            for signum in _SIGNALS:
                previous = signal.getsignal(signum)
                if signum == getattr(signal, "SIGHUP", None) and previous == signal.SIG_IGN:
                    continue  # nohup: a hangup is to be ignored
                self.old[signum] = signal.signal(signum, self._raise)
        return self

    @staticmethod
    def _raise(signum, frame):
        raise _Terminated(signum)

    def __exit__(self, *exc):
        for signum, old in self.old.items():
            signal.signal(signum, old)
        return False


@click.group(cls=_LazyGroup, context_settings=CONTEXT)
@click.version_option(__version__, "--version", prog_name="dustmap")
def main() -> None:
    """dustmap: the Güttler et al. (2010) dust-collision model.

    Masses in g, velocities in cm/s, filling factors in (0, 1].  See
    docs/cli.md for examples, the JSON format and shell completion.
    """

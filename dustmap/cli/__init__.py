"""Command-line interface: a thin shell over the library (parse, call, serialize).

One module per command (:mod:`~dustmap.cli.classify`, :mod:`~dustmap.cli.outcome`,
:mod:`~dustmap.cli.map`, :mod:`~dustmap.cli.params`) plus the shared
:mod:`~dustmap.cli.common` (one-line errors, the parameter options, value
parsing).  A command's module is imported only when that command runs, so
``dustmap classify`` never loads the maps or matplotlib; serialization is in
:mod:`dustmap.io`.  Documentation: ``docs/cli.md``.
"""

from __future__ import annotations

import importlib
import signal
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
        """Run the command; Ctrl-C exits 130 and SIGTERM 143, after every ``with`` block has cleaned up."""
        with _terminate_as_exception():
            try:
                return super().invoke(ctx)
            except KeyboardInterrupt:
                click.echo("Interrupted", err=True)
                ctx.exit(130)
            except _Terminated:
                click.echo("Terminated", err=True)
                ctx.exit(143)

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
    """SIGTERM, raised where the process is, so that temporary files are removed on the way out."""


class _terminate_as_exception:
    """While active (main thread only), SIGTERM raises :class:`_Terminated` instead of killing the process."""

    def __enter__(self):
        self.old = None
        if threading.current_thread() is threading.main_thread():
            self.old = signal.signal(signal.SIGTERM, self._raise)
        return self

    @staticmethod
    def _raise(signum, frame):
        raise _Terminated()

    def __exit__(self, *exc):
        if self.old is not None:
            signal.signal(signal.SIGTERM, self.old)
        return False


@click.group(cls=_LazyGroup, context_settings=CONTEXT)
@click.version_option(__version__, "--version", prog_name="dustmap")
def main() -> None:
    """dustmap: the Güttler et al. (2010) dust-collision model.

    Masses in g, velocities in cm/s, filling factors in (0, 1].  See
    docs/cli.md for examples, the JSON format and shell completion.
    """

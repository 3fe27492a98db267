"""Output files that are complete or absent: write to a temporary file beside the target, rename on success.

The one place where dustmap creates an output file (batch results, figures,
boundary documents).  :class:`AtomicOutput` writes into a hidden temporary
file in the output's folder (so the final :func:`os.replace` is atomic on the
same file system) and only renames it onto the output name when the ``with``
block ends without an exception; on any exception (including
``KeyboardInterrupt``) the temporary file is removed and an existing output
is left untouched.

Conventions:

* an existing output keeps its permission bits, and its owner and group where
  the process may set them (as root, always); a new one gets the usual
  ``0666 & ~umask`` (``mkstemp`` would give 0600); an existing output we may
  not write is refused (``PermissionError``), not replaced;
* a symbolic link is followed: the file it points to is replaced, the link
  stays a link;
* an existing output that is not a regular file (``/dev/stdout``, a FIFO, a
  character device) is written directly, since it cannot be replaced;
* the temporary file is ``.NAME.xxxxxxxx.tmp``, with NAME cut to
  :data:`TMP_NAME_BYTES` bytes (an output name near the file system's limit
  of 255 bytes must still get a temporary name);
* creating, renaming and removing the temporary file are not interrupted:
  SIGINT, SIGTERM and SIGHUP arriving then are held until the step is done
  (:func:`signals_deferred`), so a second Ctrl-C during the cleanup cannot
  leave the temporary file behind.  Only SIGKILL (or a crash of the machine)
  can: then a hidden ``.NAME.xxxxxxxx.tmp`` stays beside the output.

This module is a leaf (no dustmap imports).
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import stat
import tempfile
import threading
from pathlib import Path
from typing import IO

__all__ = ["AtomicOutput", "new_file_mode", "signals_deferred", "TMP_NAME_BYTES"]

#: Bytes of the output's name kept in the temporary file's name (NAME_MAX is 255 on most file systems).
TMP_NAME_BYTES = 200
_DEFERRED = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))


@contextlib.contextmanager
def signals_deferred():
    """Hold SIGINT, SIGTERM and SIGHUP while the block runs; they are delivered when it ends.

    For the short steps that must not be cut in half (create the temporary
    file and remember its name; rename it; remove it).  The signals' handlers
    are replaced by one that only notes them, and the noted signals are raised
    again, to their own handlers, after the block (Python runs handlers in the
    main thread only, so a thread mask would not do: a progress-bar thread
    would still take the signal).  Outside the main thread, a no-op.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held: list[int] = []
    old = {}
    try:
        for signum in _DEFERRED:
            old[signum] = signal.signal(signum, lambda n, frame: held.append(n))
        yield
    finally:
        for signum, handler in old.items():
            signal.signal(signum, handler)
        for signum in held:
            signal.raise_signal(signum)


def _tmp_prefix(name: str) -> str:
    raw = os.fsencode(name)
    return "." + (name if len(raw) <= TMP_NAME_BYTES else os.fsdecode(raw[:TMP_NAME_BYTES])) + "."


def new_file_mode() -> int:
    """Permissions of a newly created file under the current umask (mkstemp makes 0600)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


class AtomicOutput:
    """Context manager for one output file.

    Parameters
    ----------
    path : str or Path
        The output file.
    binary : bool
        Open the temporary file in binary mode (else UTF-8 text, ``\\n`` newlines).
    open_file : bool
        False: only create the temporary file and expose its name as
        :attr:`path` (for writers that want a file name, such as ``savefig``).

    Attributes
    ----------
    target : Path
        Where the output ends up (symbolic links resolved).
    path : str
        The file to write now (the temporary file, or the target itself when
        it is not a regular file).
    file : file object or None
        The open temporary file (``open_file=True``).
    """

    def __init__(self, path: str | os.PathLike, binary: bool = False, open_file: bool = True):
        self._folder = os.fspath(path).endswith(("/", os.sep))  # Path() drops a trailing slash
        self.output = Path(path)
        self.target = Path(os.path.realpath(self.output))
        self.binary = binary
        self.open_file = open_file
        self.file: IO | None = None
        self._tmp: str | None = None
        self._mode: int | None = None
        self._owner: tuple[int, int] | None = None

    def __enter__(self) -> "AtomicOutput":
        if self._folder:  # "out.csv/" names a folder, as to the shell
            raise IsADirectoryError(21, "Is a directory", os.fspath(self.output))
        try:
            st = os.stat(self.target)
        except FileNotFoundError:
            st = None
        if st is None and os.path.exists(self.output):  # a link to /dev/stdout on a pipe: realpath gives
            st, self.target = os.stat(self.output), self.output  # "/proc/N/fd/pipe:[M]", no name; the link works
        if st is not None and not stat.S_ISREG(st.st_mode):  # /dev/stdout, a FIFO: write in place
            self.path = str(self.target)
            if self.open_file:
                self.file = open(self.path, "wb" if self.binary else "w", **({} if self.binary else {"encoding": "utf-8", "newline": "\n"}))
            return self
        if st is not None and not os.access(self.target, os.W_OK):
            raise PermissionError(13, "Permission denied", str(self.output))
        self._mode = stat.S_IMODE(st.st_mode) if st is not None else new_file_mode()
        self._owner = (st.st_uid, st.st_gid) if st is not None else None
        try:
            with signals_deferred():  # the file exists only with its name remembered
                fd, self._tmp = tempfile.mkstemp(prefix=_tmp_prefix(self.target.name), suffix=".tmp", dir=self.target.parent)
                self.path = self._tmp
                if self.open_file:
                    self.file = os.fdopen(fd, "wb") if self.binary else io.open(fd, "w", encoding="utf-8", newline="\n")
                else:
                    os.close(fd)
        except BaseException:  # a held signal arrives here: __exit__ will not run, so clean up now
            self.discard()
            raise
        return self

    def commit(self) -> None:
        """Close and rename the temporary file onto the target (called on a clean exit)."""
        if self.file is not None:
            self.file.close()
        if self._tmp is not None:
            with signals_deferred():
                self._keep_owner()
                os.chmod(self._tmp, self._mode)
                os.replace(self._tmp, self.target)
                self._tmp = None

    def _keep_owner(self) -> None:
        """Give the temporary file the replaced output's owner and group, where we may (root may; a
        user may keep a group of theirs): a file replaced by root must not become root's."""
        if self._owner is None or not hasattr(os, "chown"):
            return
        st = os.stat(self._tmp)
        if (st.st_uid, st.st_gid) != self._owner:
            try:
                os.chown(self._tmp, *self._owner)
            except OSError:
                try:
                    os.chown(self._tmp, -1, self._owner[1])
                except OSError:
                    pass

    def discard(self) -> None:
        """Close and remove the temporary file (called on any exception; not interrupted)."""
        with signals_deferred():
            try:
                if self.file is not None:
                    self.file.close()
            except OSError:
                pass
            if self._tmp is not None:
                try:
                    os.unlink(self._tmp)
                except OSError:
                    pass
                self._tmp = None

    def __exit__(self, exc_type, exc, tb) -> bool:
        if exc_type is None:
            try:
                self.commit()
            except BaseException:
                self.discard()
                raise
        else:
            self.discard()
        return False

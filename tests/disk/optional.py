"""The optional packages of the issue-11 tests: skip without them, except in CI (``DUSTMAP_REQUIRE_DUSTPY=1``, .ci/run)."""

from __future__ import annotations

import importlib
import os
import socket
import sys

import pytest

REASONS = {
    "dustpy": "DustPy is not installed (pip install dustpy; .ci/run installs it)",
    "h5py": "h5py is not installed (pip install 'dustmap[hdf5]'; .ci/run installs it)",
}


def _no_connect(self, address):
    self.close()  # closed: no ResourceWarning when it is collected
    raise OSError("no network in the tests")


def _real(mod):
    """``mod`` if it is an installed module, not a namespace package made of some folder of that name."""
    if getattr(mod, "__file__", None) is None:
        raise ImportError(f"{mod.__name__} is not installed (only a folder of that name is on sys.path)")
    return mod


def _import(module: str):
    """Import ``module``; DustPy without its version check.

    ``import dustpy`` asks PyPI for a newer version: it sets the process's
    default socket timeout to 0.5 s, connects an unclosed socket to 8.8.8.8:53
    (a ResourceWarning, an error under ``filterwarnings = error``, in whichever
    test the garbage collector happens to run) and sends a request.  Here the
    connection is refused (the socket closed first), the check gives up, and
    the timeout is restored.
    """
    if module != "dustpy" or "dustpy" in sys.modules:
        return _real(importlib.import_module(module))
    timeout, connect = socket.getdefaulttimeout(), socket.socket.connect
    socket.socket.connect = _no_connect
    try:
        return _real(importlib.import_module(module))
    finally:
        socket.socket.connect = connect
        socket.setdefaulttimeout(timeout)


def needs(module: str):
    """The module, or a skip with its reason; under DUSTMAP_REQUIRE_DUSTPY a missing module fails the test."""
    if os.environ.get("DUSTMAP_REQUIRE_DUSTPY"):
        return _import(module)
    try:
        return _import(module)
    except ImportError:
        pytest.skip(REASONS[module], allow_module_level=True)

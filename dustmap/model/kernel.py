"""The optional compiled kernel of :func:`dustmap.classify` for large batches (``pip install "dustmap[fast]"``).

:func:`dustmap.classify` asks :func:`wanted` for every batch; when it says
yes, :func:`classify_arrays` classifies the batch with a numba loop generated
from the rule tables (:mod:`dustmap.model.kernel_source`) and returns the very
arrays the numpy path returns (docs/model.md Sect. 8 has the argument;
``tests/model/test_kernel.py`` checks it).  The kernel decides a collision
only by comparisons whose outcome cannot differ from numpy's; the others --
the guard band of a threshold, the Exp 18 polygon, P_stick -- are computed
by the numpy code itself on the subset.

Which path (environment variable ``DUSTMAP_KERNEL``, read on every call):

* ``auto`` (default): the kernel for batches of at least :data:`COLD_MIN`
  collisions while it is not loaded in this process (its first use costs
  importing numba and loading or compiling the kernel, :data:`COLD_MIN` is
  where one batch pays for that), then for batches of at least
  :data:`WARM_MIN`; numpy if numba is not installed or the kernel cannot be
  built (with one warning).
* ``numpy``: never the kernel (numba is never imported).
* ``numba``: the kernel for every batch (an error if numba is missing).

numba is imported only by :func:`load`, never by ``import dustmap``, the CLI's
start-up or batches below the threshold.  The compiled code is cached on
disk under a name that is the hash of the generated source (and of the numba
version), so a change of the rule tables or the forms compiles anew instead
of loading a stale kernel: ``$DUSTMAP_CACHE_DIR``, else
``$XDG_CACHE_HOME/dustmap`` or ``~/.cache/dustmap``.
"""

from __future__ import annotations

import os
import sys
import threading
import warnings
from pathlib import Path

import numpy as np

__all__ = ["MODES", "COLD_MIN", "WARM_MIN", "PAIRS_COLD_MIN", "mode", "wanted", "available", "load", "loaded", "classify_arrays", "cache_dir"]

ENV = "DUSTMAP_KERNEL"
MODES = ("auto", "numpy", "numba")
#: ``auto``: smallest batch that loads the kernel.  Its first use in a process costs ~0.4 s (importing
#: numba, loading the compiled kernel from the disk cache) and it saves ~75 ns per collision, so one batch
#: repays that from ~5e6 collisions (benchmarks/bench_kernel.py, ``break_even_batch``); 2^23 = 8.4e6
#: leaves a margin for slower disks.  (A first compile on a new machine, ~5 s, is paid once.)
COLD_MIN = 1 << 23
#: ``auto``: smallest batch classified by the kernel once it is loaded: it is faster than the numpy
#: path at every batch size measured (2 to 1e7 collisions; ~40 us per call against ~200 us).
WARM_MIN = 1
#: ``auto`` for :class:`dustmap.Pairs`: pair classifications (summed over the calls of one object) after
#: which it loads the kernel (benchmarks/bench_kernel.py: the pass saves ~7-20 ns per pair and call).
PAIRS_COLD_MIN = 1 << 26

_STATE: dict = {"module": None, "failed": None, "installed": None}
_LOAD_LOCK = threading.Lock()


def mode() -> str:
    """The value of ``DUSTMAP_KERNEL`` (``auto`` if unset)."""
    m = os.environ.get(ENV, "auto").strip().lower() or "auto"
    if m not in MODES:
        raise ValueError(f"{ENV}={m!r}: expected one of {', '.join(MODES)}")
    return m


def available() -> bool:
    """True if numba is installed (without importing it)."""
    if _STATE["installed"] is None:
        import importlib.util  # here, not at import: the CLI's start-up does not need it

        _STATE["installed"] = importlib.util.find_spec("numba") is not None
    return _STATE["installed"]


def loaded() -> bool:
    """True once the kernel has been loaded in this process."""
    return _STATE["module"] is not None


def wanted(n: int, cold: int | None = None, warm: int | None = None) -> bool:
    """Whether to use the kernel for a batch of ``n`` collisions (``auto``: at least ``cold`` while the
    kernel is not loaded, at least ``warm`` once it is; defaults :data:`COLD_MIN`, :data:`WARM_MIN`)."""
    m = mode()
    if m == "numpy":
        return False
    if m == "numba":
        if _STATE["module"] is None and not available():
            raise ImportError(f'{ENV}=numba, but numba is not installed (pip install "dustmap[fast]")')
        return True
    if _STATE["module"] is not None:
        return n >= (WARM_MIN if warm is None else warm)
    if n < (COLD_MIN if cold is None else cold) or _STATE["failed"] is not None or not available():
        return False
    try:
        load()
    except Exception as e:  # noqa: BLE001 - any failure to build the kernel falls back to numpy
        _STATE["failed"] = e
        warnings.warn(f"dustmap: the numba kernel could not be built ({e!r}); using numpy", RuntimeWarning, stacklevel=3)
        return False
    return True


def cache_dir() -> Path:
    """Folder of the generated kernel modules and numba's cache of them."""
    d = os.environ.get("DUSTMAP_CACHE_DIR")
    if d:
        return Path(d)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "dustmap"


def _module_file(source: str, tag: str) -> Path:
    """Write ``source`` (once) as a content-addressed module file; a temporary folder if the cache is read-only."""
    import hashlib  # here, not at import: ~5 ms of every start-up

    name = "dustmap_kernel_" + hashlib.sha256((tag + "\n" + source).encode()).hexdigest()[:20] + ".py"
    for folder in (cache_dir() / "kernels", None):
        try:
            if folder is None:
                import tempfile

                folder = Path(tempfile.mkdtemp(prefix="dustmap-kernel-"))
            path = folder / name
            if not path.is_file() or path.read_text() != source:
                folder.mkdir(parents=True, exist_ok=True)
                tmp = folder / f".{name}.{os.getpid()}.{threading.get_ident()}.tmp"
                tmp.write_text(source)
                os.replace(tmp, path)  # atomic: concurrent processes write the same text
            return path
        except OSError:
            continue
    raise OSError("no writable folder for the kernel module")  # pragma: no cover - mkdtemp failed


def load():
    """Import numba, then load the compiled kernel from the disk cache or compile it (~20 s the first time).

    Returns the generated module (functions ``classify_pass`` and ``flags_pass``).
    """
    if _STATE["module"] is not None:
        return _STATE["module"]
    with _LOAD_LOCK:  # threads asking at once: one loads (or compiles), the others wait for it
        if _STATE["module"] is None:
            _STATE["module"] = _load()
    return _STATE["module"]


def _load():
    """Generate the kernel module, then import it (numba compiles it or loads its disk cache)."""
    import importlib.util

    import llvmlite
    import numba

    from .kernel_source import kernel_source

    source = kernel_source()
    path = _module_file(source, f"numba {numba.__version__} llvmlite {llvmlite.__version__} python {sys.version_info[:2]}")
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[path.stem] = module  # numba's cache finds the module's globals by name
    try:
        spec.loader.exec_module(module)  # compiles or loads the cache (explicit signatures)
    except BaseException:
        del sys.modules[path.stem]
        raise
    return module


def classify_arrays(m1, m2, v, phi1, phi2, p, r_m=None, module=None):
    """:func:`dustmap.classify` of broadcast float64 input arrays by the kernel: the same Classification.

    ``module``: the compiled passes (default :func:`load`; the tests also pass the plain-Python
    ones of :func:`~dustmap.model.kernel_source.python_namespace`).

    Raises
    ------
    InputError
        As :func:`dustmap.classify` for out-of-range inputs.
    """
    from .classify import classification_from
    from .kernel_batch import run

    out = run(module or load(), (m1, m2, v, phi1, phi2), p, r_m)
    return classification_from({k: x.reshape(m1.shape) for k, x in out.items()}, np.reshape(v, m1.shape), p)

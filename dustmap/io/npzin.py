"""Reading an ``.npz`` batch member by member, in chunks, never whole (``dustmap classify --input FILE.npz``)."""

from __future__ import annotations

import os
import stat
import zipfile
import zlib
from typing import Iterator

import numpy as np

from .batch import DEFAULT_CHUNK, REQUIRED, BatchInputError, BatchReader, Chunk
from .yamlfile import clip, short

__all__ = ["NpzReader"]

#: What a damaged archive raises while it is read (compression methods zipfile lacks raise
#: NotImplementedError, encrypted members RuntimeError).
_ZIP_ERRORS = (zipfile.BadZipFile, EOFError, OSError, NotImplementedError, RuntimeError, ValueError, zlib.error)


def _zip_problem(exc: BaseException) -> str:
    """What a zipfile error says about the archive, in a few words."""
    if isinstance(exc, NotImplementedError):
        return "an array uses a compression method this Python cannot read (use np.savez or np.savez_compressed)"
    if isinstance(exc, RuntimeError):
        return "an array is encrypted"
    return f"corrupt .npz file ({exc.__class__.__name__})"


class NpzReader(BatchReader):
    """Read the five arrays of an .npz file member by member, chunk by chunk."""

    def __init__(self, source: str, chunk_rows: int = DEFAULT_CHUNK, names: tuple[str, ...] = REQUIRED,
                 extra: tuple[str, ...] = ()):
        super().__init__(source, chunk_rows)
        self.unit = "rows"
        self.names = tuple(names)
        self.extra = tuple(extra)  # optional arrays, read where the archive has them

    def _err(self, msg: str) -> BatchInputError:
        return BatchInputError(f"{self.source}: {msg}")

    def _open(self):
        """The open archive, the member handles of :attr:`names`, their dtypes and the row count."""
        try:
            st = os.stat(self.source)
        except FileNotFoundError:
            raise self._err("input file not found") from None
        except OSError as exc:
            raise self._err(f"cannot open input file ({exc.strerror or exc.__class__.__name__})") from None
        if stat.S_ISDIR(st.st_mode):
            raise self._err("is a directory, not an input file")
        if not stat.S_ISREG(st.st_mode):  # zipfile reads /dev/zero to its (never) end, a FIFO has no directory
            raise self._err("not a regular file; an .npz input must be a file (zip archives are read from their end)")
        try:
            zf = zipfile.ZipFile(self.source)
        except FileNotFoundError:
            raise self._err("input file not found") from None
        except (zipfile.BadZipFile, OSError, ValueError):
            raise self._err("not a valid .npz file") from None
        handles = []
        try:
            names = [n for n in zf.namelist() if n.endswith(".npy")]
            members = {n[:-4]: n for n in names}
            self.names += tuple(c for c in self.extra if c in members and c not in self.names)
            twice = sorted(m for m in members if m in self.names and names.count(members[m]) > 1)
            if twice:  # which one numpy.load reads is an accident of the zip directory
                raise self._err(f"array '{twice[0]}' appears more than once in the archive")
            missing = [c for c in self.names if c not in members]
            if missing:
                found = clip(", ".join(sorted(members)) or "(none)", 200)
                raise self._err(f"missing array{'s' if len(missing) > 1 else ''} {', '.join(missing)} (found: {found})")
            dtypes, n = [], None
            for name in self.names:
                info = zf.getinfo(members[name])
                fh = zf.open(info)
                handles.append(fh)
                shape, dtype = self._header(fh, name)
                held = info.file_size - fh.tell()  # bytes of data the member holds, by its zip header
                if shape[0] * dtype.itemsize > held:  # a header promising more rows than the member has
                    raise self._err(f"array '{name}' is truncated: its header says {shape[0]} rows, it holds {max(held, 0) // max(dtype.itemsize, 1)}")
                if n is None:
                    n = shape[0]
                elif shape[0] != n:
                    raise self._err(f"arrays m1 and {name} have different lengths ({n} and {shape[0]})")
                dtypes.append(dtype)
        except BaseException as exc:
            for fh in handles:
                fh.close()
            zf.close()
            if isinstance(exc, _ZIP_ERRORS) and not isinstance(exc, BatchInputError):
                raise self._err(_zip_problem(exc)) from None
            raise
        return zf, handles, dtypes, n

    def capacity(self) -> int:
        """The number of rows (from the array headers)."""
        zf, handles, _, n = self._open()
        for fh in handles:
            fh.close()
        zf.close()
        return n

    def arrays(self) -> Iterator[dict[str, np.ndarray]]:
        """Chunks of every column of :attr:`names` (name -> array in its stored dtype)."""
        zf, handles, dtypes, n = self._open()
        try:
            self.total = n
            for s in range(0, n, self.chunk_rows):
                k = min(self.chunk_rows, n - s)
                out = {}
                for fh, dtype, name in zip(handles, dtypes, self.names):
                    buf = fh.read(k * dtype.itemsize)
                    if len(buf) != k * dtype.itemsize:
                        raise self._err(f"array '{name}' is truncated")
                    out[name] = np.frombuffer(buf, dtype=dtype)
                self.done = s + k
                yield out
        except BatchInputError:
            raise
        except _ZIP_ERRORS as exc:
            raise self._err(_zip_problem(exc)) from None
        finally:
            for fh in handles:
                fh.close()
            zf.close()

    def __iter__(self) -> Iterator[Chunk]:
        start = 1
        for arrays in self.arrays():
            extra = {k: arrays[k].astype(np.float64) for k in self.extra if k in arrays}
            chunk = Chunk(start, *(arrays[name].astype(np.float64) for name in REQUIRED), extra=extra)
            start += len(chunk)
            yield chunk

    def _header(self, fh, name):
        try:
            version = np.lib.format.read_magic(fh)
            if version == (1, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_1_0(fh)
            elif version == (2, 0):
                shape, fortran, dtype = np.lib.format.read_array_header_2_0(fh)
            else:
                raise self._err(f"array '{name}' uses unsupported .npy format version {version}")
        except (ValueError, SyntaxError, OverflowError) as exc:
            if isinstance(exc, BatchInputError):
                raise
            raise self._err(f"array '{name}' is not a valid .npy array") from None
        if dtype.hasobject or dtype.kind not in ("fiu" if name in REQUIRED else "fiub"):
            raise self._err(f"array '{name}' has dtype {short(str(dtype))}; expected numbers")
        if len(shape) != 1:
            raise self._err(f"array '{name}' must be 1-D, got shape {short(shape)}")
        if not (isinstance(shape[0], int) and shape[0] >= 0):
            raise self._err(f"array '{name}' has an invalid shape {short(shape)}")
        return shape, dtype

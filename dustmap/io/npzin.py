"""Reading an ``.npz`` batch member by member, in chunks, never whole (``dustmap classify --input FILE.npz``).

An uncompressed member (``numpy.savez``, dustmap's own outputs) is read
straight from its place in the file into the chunk's array (one copy, no
decompression), and its CRC-32 is computed chunk by chunk
(:func:`dustmap.io.crc32.update`) and checked against the archive's at the
member's end, as :mod:`zipfile` would; each chunk's
checksum goes with the chunk (:attr:`dustmap.io.batch.Chunk.crcs`), so the
.npz writer does not compute it again for the echoed input columns
(:mod:`dustmap.io.crc32`).  Compressed members are read through
:mod:`zipfile`.
"""

from __future__ import annotations

import os
import stat
import struct
import zipfile
import zlib
from dataclasses import dataclass
from typing import Iterator

import numpy as np

from . import crc32
from .batch import DEFAULT_CHUNK, REQUIRED, BatchInputError, BatchReader, Chunk
from .yamlfile import clip, short

__all__ = ["NpzReader"]

#: What a damaged archive raises while it is read (compression methods zipfile lacks raise
#: NotImplementedError, encrypted members RuntimeError).
_ZIP_ERRORS = (zipfile.BadZipFile, EOFError, OSError, NotImplementedError, RuntimeError, ValueError, zlib.error)
_LOCAL_HEADER = struct.Struct("<4s22xHH")  # signature ... name length, extra field length (30 bytes)
_TAIL_BLOCK = 1 << 20  # bytes of a member's tail (after the array) checksummed at a time
_PREADV = hasattr(os, "preadv")


def _zip_problem(exc: BaseException) -> str:
    """What a zipfile error says about the archive, in a few words."""
    if isinstance(exc, NotImplementedError):
        return "an array uses a compression method this Python cannot read (use np.savez or np.savez_compressed)"
    if isinstance(exc, RuntimeError):
        return "an array is encrypted"
    return f"corrupt .npz file ({exc.__class__.__name__})"


@dataclass
class _Member:
    """One array of the archive: where its data is and how it is read.

    ``offset`` is the file position of the array data of a stored (uncompressed,
    unencrypted) member, read directly; None for a member read through
    ``handle`` (a :mod:`zipfile` stream past the .npy header).  ``crc`` is the
    CRC-32 of the member read so far (from its .npy header), ``tail`` the bytes
    after the array that the member holds (e.g. a dustmap output's unused capacity).
    """

    name: str
    dtype: np.dtype
    rows: int
    info: zipfile.ZipInfo
    handle: object = None
    offset: int | None = None
    crc: int = 0
    tail: int = 0


def _read_into(fp, arr: np.ndarray, offset: int) -> bool:
    """Fill ``arr`` with the bytes of ``fp`` at ``offset``; False if the file ends first.

    One ``os.preadv`` into the array's buffer (no seek, the file position untouched), continued after a short read.
    """
    view = memoryview(arr.view(np.uint8))
    got = 0
    if _PREADV:
        fd = fp.fileno()
        while got < len(view):
            k = os.preadv(fd, [view[got:]], offset + got)
            if not k:
                return False
            got += k
        return True
    fp.seek(offset)  # pragma: no cover - a platform without preadv
    while got < len(view):  # pragma: no cover
        k = fp.readinto(view[got:])
        if not k:
            return False
        got += k
    return True  # pragma: no cover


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

    def _open_file(self):
        """The input opened for reading (binary), after checking it is a regular file."""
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
            return open(self.source, "rb")
        except FileNotFoundError:
            raise self._err("input file not found") from None
        except OSError as exc:
            raise self._err(f"cannot open input file ({exc.strerror or exc.__class__.__name__})") from None

    def _open(self):
        """The open file, its archive, the :class:`_Member` of each of :attr:`names` and the row count."""
        fp = self._open_file()
        try:
            zf = zipfile.ZipFile(fp)
        except BaseException as exc:
            fp.close()
            if isinstance(exc, (zipfile.BadZipFile, OSError, ValueError)):
                raise self._err("not a valid .npz file") from None
            raise
        members = []
        try:
            infos = self._infos(zf)
            n = None
            for name in self.names:
                m = self._member(zf, fp, name, infos[name])
                members.append(m)
                if n is None:
                    n = m.rows
                elif m.rows != n:
                    raise self._err(f"arrays m1 and {name} have different lengths ({n} and {m.rows})")
        except BaseException as exc:
            self._close(zf, fp, members)
            if isinstance(exc, _ZIP_ERRORS) and not isinstance(exc, BatchInputError):
                raise self._err(_zip_problem(exc)) from None
            raise
        return fp, zf, members, n

    def _infos(self, zf) -> dict:
        """The zip entry of each array of :attr:`names` (and of the :attr:`extra` ones present)."""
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
        return {c: zf.getinfo(members[c]) for c in self.names}

    def _member(self, zf, fp, name: str, info) -> _Member:
        """Open one array: check its .npy header; locate its data if it is stored uncompressed."""
        fh = zf.open(info)
        try:
            shape, dtype = self._header(fh, name)
            header_len = fh.tell()
            held = info.file_size - header_len  # bytes of data the member holds, by its zip header
            if shape[0] * dtype.itemsize > held:  # a header promising more rows than the member has
                raise self._err(f"array '{name}' is truncated: its header says {shape[0]} rows, it holds {max(held, 0) // max(dtype.itemsize, 1)}")
            start = self._stored_start(fp, info)
        except BaseException:
            fh.close()
            raise
        if start is None:
            return _Member(name, dtype, shape[0], info, handle=fh)
        fh.close()
        fp.seek(start)
        header = fp.read(header_len)  # the .npy header, as zipfile read it, for the member's CRC-32
        tail = held - shape[0] * dtype.itemsize
        return _Member(name, dtype, shape[0], info, offset=start + header_len, crc=zlib.crc32(header), tail=tail)

    @staticmethod
    def _stored_start(fp, info) -> int | None:
        """File position of a stored, unencrypted member's data (after its local header), else None."""
        if info.compress_type != zipfile.ZIP_STORED or info.flag_bits & 1 or info.compress_size != info.file_size:
            return None
        fp.seek(info.header_offset)
        raw = fp.read(_LOCAL_HEADER.size)
        if len(raw) != _LOCAL_HEADER.size:
            return None
        sig, name_len, extra_len = _LOCAL_HEADER.unpack(raw)
        if sig != b"PK\x03\x04":
            return None  # zipfile.open has checked it already; let zipfile read such a member
        return info.header_offset + _LOCAL_HEADER.size + name_len + extra_len

    @staticmethod
    def _close(zf, fp, members) -> None:
        for m in members:
            if m.handle is not None:
                m.handle.close()
        zf.close()
        fp.close()

    def capacity(self) -> int:
        """The number of rows (from the array headers)."""
        fp, zf, members, n = self._open()
        self._close(zf, fp, members)
        return n

    def arrays(self) -> Iterator[dict[str, np.ndarray]]:
        """Chunks of every column of :attr:`names` (name -> array in its stored dtype)."""
        for arrays, _ in self._chunks():
            yield arrays

    def _chunks(self) -> Iterator[tuple[dict, dict]]:
        """``(arrays, crcs)`` per chunk: the columns, and the CRC-32 of each directly read array's bytes."""
        fp, zf, members, n = self._open()
        try:
            self.total = n
            if n == 0:
                self._verify(fp, members, 0)
            for s in range(0, n, self.chunk_rows):
                k = min(self.chunk_rows, n - s)
                out, crcs = {}, {}
                for m in members:
                    out[m.name], crc = self._read(fp, m, s, k)
                    if crc is not None:
                        crcs[m.name] = crc
                if s + k == n:  # every member read to its end: check it, as zipfile does there
                    self._verify(fp, members, n)
                self.done = s + k
                yield out, crcs
        except BatchInputError:
            raise
        except _ZIP_ERRORS as exc:
            raise self._err(_zip_problem(exc)) from None
        finally:
            self._close(zf, fp, members)

    def _read(self, fp, m: _Member, start: int, k: int):
        """Rows ``start .. start + k`` of member ``m`` (read-only) and their CRC-32 (None via zipfile)."""
        size = k * m.dtype.itemsize
        if m.offset is None:
            buf = m.handle.read(size)
            if len(buf) != size:
                raise self._err(f"array '{m.name}' is truncated")
            return np.frombuffer(buf, dtype=m.dtype), None
        arr = np.empty(k, dtype=m.dtype)
        if not _read_into(fp, arr, m.offset + start * m.dtype.itemsize):
            raise self._err(f"array '{m.name}' is truncated")
        arr.flags.writeable = False  # its bytes must stay those its CRC-32 was computed of
        crc = crc32.update(arr)
        m.crc = crc32.combine(m.crc, crc, size)
        return arr, crc

    def _verify(self, fp, members, n: int) -> None:
        """Check the CRC-32 of every directly read member (its tail included) against the archive's."""
        for m in members:
            if m.offset is None:
                continue
            pos, left = m.offset + n * m.dtype.itemsize, m.tail
            while left > 0:
                fp.seek(pos)
                block = fp.read(min(left, _TAIL_BLOCK))
                if not block:
                    raise self._err(f"array '{m.name}' is truncated")
                m.crc = crc32.update(block, m.crc)
                pos, left = pos + len(block), left - len(block)
            if m.crc != m.info.CRC:
                raise self._err(f"corrupt .npz file (array '{m.name}' fails its CRC-32 check)")

    def __iter__(self) -> Iterator[Chunk]:
        start = 1
        for arrays, crcs in self._chunks():
            extra = {k: arrays[k].astype(np.float64, copy=False) for k in self.extra if k in arrays}
            cols = [arrays[name].astype(np.float64, copy=False) for name in REQUIRED]
            sums = {name: crcs[name] for name, a in zip(REQUIRED, cols) if name in crcs and a is arrays[name]}
            chunk = Chunk(start, *cols, extra=extra, crcs=sums)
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

"""An uncompressed ``.npz`` written in one pass, column chunks straight into their place in the archive.

``numpy.savez`` needs every column whole in memory; assembling the archive
from per-column temporary files writes the output twice.  When the number of
rows is known in advance (an upper bound suffices), every member's place in
the archive is known too: :class:`NpzStream` reserves, for each column, a
ZIP member of ``128 + capacity * itemsize`` bytes (a fixed-size ``.npy``
header and the data), writes each chunk of each column at its offset (one
``os.pwrite`` of the array's buffer), keeps the CRC-32 of every member's data
as it goes (:func:`dustmap.io.crc32.update`), and at the end writes the
``.npy`` headers (with the true row count), small extra members (legends,
meta), the ZIP headers and the central directory (ZIP64, stored, no
compression).  Unused capacity is zero padding at the end of a member, which
``numpy.load`` never reads.  Readers: ``numpy.load`` / ``zipfile``; the file
is a valid ZIP for ``unzip -t``.

A chunk of a column that is all zero bytes (an outcome's products of a branch
that no collision of the chunk takes) is not written into a file that was
empty at the start: the hole reads as zeros, and its CRC-32 is computed
without the bytes (:func:`dustmap.io.crc32.zeros`).
"""

from __future__ import annotations

import errno
import os
import stat
import struct
import zlib

import numpy as np

from . import crc32

__all__ = ["NpzStream"]

_NPY_HEADER = 128  # bytes of the fixed-size .npy v1.0 header (a multiple of 64)
_DOS_DATE = (0 << 9) | (1 << 5) | 1  # 1980-01-01, 00:00: reproducible archives


# --------------------------------------------------------------------------
# CRC-32: zero runs, and a member's CRC when its header changes
# --------------------------------------------------------------------------
def _crc_zeros(crc: int, count: int) -> int:
    """CRC-32 continued over ``count`` zero bytes (:func:`dustmap.io.crc32.zeros`, without the bytes)."""
    return crc32.zeros(crc, count)


def _replace_header_crc(crc: int, old: bytes, new: bytes, tail: int) -> int:
    """CRC-32 of ``new + D`` from ``crc = crc32(old + D)``, ``len(old) == len(new)``, ``len(D) == tail``.

    CRC-32 is affine: for equal-length messages crc(x ^ y ^ z) = crc(x) ^ crc(y) ^ crc(z);
    with x = old + D, y = (old ^ new) + zeros, z = zeros.
    """
    delta = bytes(a ^ b for a, b in zip(old, new))
    return crc ^ _crc_zeros(zlib.crc32(delta), tail) ^ _crc_zeros(0, len(old) + tail)


def _npy_header(dtype: np.dtype, n: int) -> bytes:
    """A .npy v1.0 header of exactly :data:`_NPY_HEADER` bytes for a 1-D (or 0-d, n < 0) array."""
    shape = "()" if n < 0 else f"({n},)"
    text = f"{{'descr': {np.lib.format.dtype_to_descr(dtype)!r}, 'fortran_order': False, 'shape': {shape}, }}"
    body = text.ljust(_NPY_HEADER - 10 - 1) + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(body)) + body.encode("latin1")


def _local_header(name: bytes, crc: int, size: int) -> bytes:
    extra = struct.pack("<HHQQ", 1, 16, size, size)  # ZIP64: uncompressed, compressed
    return struct.pack(
        "<IHHHHHIIIHH", 0x04034B50, 45, 0, 0, 0, _DOS_DATE, crc, 0xFFFFFFFF, 0xFFFFFFFF, len(name), len(extra)
    ) + name + extra


def _central_header(name: bytes, crc: int, size: int, offset: int) -> bytes:
    extra = struct.pack("<HHQQQ", 1, 24, size, size, offset)
    return struct.pack(
        "<IHHHHHHIIIHHHHHII", 0x02014B50, 45, 45, 0, 0, 0, _DOS_DATE, crc, 0xFFFFFFFF, 0xFFFFFFFF,
        len(name), len(extra), 0, 0, 0, 0o644 << 16, 0xFFFFFFFF,
    ) + name + extra


def _local_header_size(name: bytes) -> int:
    return 30 + len(name) + 20


def _empty_regular_file(fh) -> bool:
    """Whether ``fh`` is an empty regular file (where bytes never written read as zeros; not a device written in place)."""
    try:
        st = os.fstat(fh.fileno())
    except (AttributeError, OSError, ValueError):  # no file descriptor (an in-memory buffer)
        return False
    return stat.S_ISREG(st.st_mode) and st.st_size == 0


def _all_zero(buf: np.ndarray, crc: int | None = None, crc_after: int | None = None) -> bool:
    """Whether every byte of ``buf`` is zero.

    Its first and last bytes decide most chunks; then, where the caller has the CRC-32 of the bytes
    (``crc_after``, continued from ``crc``), one that is not the CRC-32 of zeros decides without a pass
    over the bytes.  The pass is a maximum of the bytes read as 8-byte words (SIMD; ``any`` converts
    each element).
    """
    b = buf.reshape(-1).view(np.uint8)
    if not b.size or b[0] or b[-1]:
        return False
    if crc_after is not None and crc_after != crc32.zeros(crc, b.size):
        return False
    return not (b.view(np.uint64) if b.size % 8 == 0 else b).max()


def _file_descriptor(fh) -> int | None:
    """The file descriptor of ``fh`` (its buffer flushed), for positioned writes; None for an in-memory buffer."""
    try:
        fd = fh.fileno()
    except (AttributeError, OSError, ValueError):
        return None
    fh.flush()
    return fd


def _pwrite(fd: int, data, at: int) -> None:
    """Write all of ``data`` (a buffer) at file position ``at`` (``os.pwrite`` until done; a short write is continued)."""
    view = memoryview(data).cast("B")
    while view:
        k = os.pwrite(fd, view, at)
        if k <= 0:  # pragma: no cover - a regular file or device writes something or raises (ENOSPC)
            raise OSError(errno.EIO, "short write")
        view, at = view[k:], at + k


class NpzStream:
    """Write named 1-D columns of known dtypes into an ``.npz``, chunk by chunk, in one pass.

    Parameters
    ----------
    fh : binary file object
        Seekable, opened for writing at position 0 (e.g. a temporary output file).
    columns : sequence of (name, dtype)
        The columns, in archive order.
    capacity : int
        An upper bound of the number of rows.

    Use :meth:`append` for each chunk (a mapping name -> array, rows in order),
    then :meth:`close` with the small extra arrays (any shape, e.g. legends).
    """

    def __init__(self, fh, columns, capacity: int):
        self.fh = fh
        self.capacity = int(capacity)
        self.n = 0
        self.members = []  # (name bytes, dtype, local header offset, data offset)
        offset = 0
        for name, dtype in columns:
            dtype = np.dtype(dtype)
            key = (name + ".npy").encode()
            data = offset + _local_header_size(key) + _NPY_HEADER
            self.members.append((key, dtype, offset, data))
            offset = data + self.capacity * dtype.itemsize
        self.end = offset
        # each member's CRC is streamed from its header as if the capacity were filled exactly
        # (the usual case: an .npz input has a known length); close() corrects it otherwise
        self.crc = [zlib.crc32(_npy_header(m[1], self.capacity)) for m in self.members]
        self.index = {m[0][:-4].decode(): k for k, m in enumerate(self.members)}
        self.holes = _empty_regular_file(fh)  # unwritten bytes read as zeros
        self.fd = _file_descriptor(fh)  # positioned writes (one system call each), where fh is a file

    def append(self, arrays, crcs=None) -> None:
        """Write the next rows of every column (equal lengths).

        Parameters
        ----------
        arrays : mapping name -> 1-D array
            The rows of each column, converted to the column's dtype if needed.
        crcs : mapping name -> int, optional
            The CRC-32 of an array's bytes where the caller knows it already (the
            reader verified its input with it): used instead of reading the bytes
            again, for an array that is written as it is (the column's dtype, contiguous).
        """
        k = None
        for name, a in arrays.items():
            j = self.index[name]
            key, dtype, _, data = self.members[j]
            buf = np.ascontiguousarray(a, dtype=dtype)  # the array itself where it already is the column
            k = buf.size if k is None else k
            if self.n + k > self.capacity:
                raise ValueError(f"more rows than the reserved capacity {self.capacity}")
            known = crcs.get(name) if crcs and buf is a and buf.ndim == 1 else None
            self._write(j, data + self.n * dtype.itemsize, buf, known)
        self.n += k or 0

    def _write(self, j: int, at: int, buf: np.ndarray, known: int | None) -> None:
        """Write ``buf`` at file position ``at`` into member ``j`` and continue its CRC-32.

        A chunk whose checksum the caller knows (the echoed input, never all zeros) is not tested for zeros;
        another one's checksum is computed first, and tells most chunks from zeros (:func:`_all_zero`).
        """
        if known is not None:
            self._put(buf, at)  # the array's buffer, no bytes copy
            self.crc[j] = crc32.combine(self.crc[j], known, buf.nbytes)
            return
        crc = crc32.update(buf, self.crc[j])
        if not (self.holes and _all_zero(buf, self.crc[j], crc)):  # else left a hole: it reads as zeros
            self._put(buf, at)
        self.crc[j] = crc

    def _put(self, data, at: int) -> None:
        """Write ``data`` (bytes or an array) at file position ``at``."""
        if self.fd is not None:
            _pwrite(self.fd, data, at)
        else:
            self.fh.seek(at)
            self.fh.write(data)

    def close(self, extra=None) -> None:
        """Write the headers, the ``extra`` members (name -> small array) and the central directory."""
        central = []
        for j, (key, dtype, local, data) in enumerate(self.members):
            header = _npy_header(dtype, self.n)
            length = self.capacity * dtype.itemsize
            pad = (self.capacity - self.n) * dtype.itemsize
            crc = self.crc[j]
            if pad:
                crc = _crc_zeros(crc, pad)
                self._put(b"\0", data + length - 1)  # the member's last byte: the zero padding exists on disk
                crc = _replace_header_crc(crc, _npy_header(dtype, self.capacity), header, length)
            size = _NPY_HEADER + length
            self._put(_local_header(key, crc, size) + header, local)
            central.append(_central_header(key, crc, size, local))
        offset = self.end
        pieces = []
        for name, arr in (extra or {}).items():
            arr = np.ascontiguousarray(arr)
            payload = _npy_header(arr.dtype, arr.size if arr.ndim else -1) + arr.tobytes()
            key = (name + ".npy").encode()
            crc = zlib.crc32(payload)
            pieces.append(_local_header(key, crc, len(payload)) + payload)
            central.append(_central_header(key, crc, len(payload), offset))
            offset += _local_header_size(key) + len(payload)
        self._put(b"".join(pieces), self.end)
        self._finish(central, offset)

    def _finish(self, central, cd_offset: int) -> None:
        """Write the central directory at ``cd_offset``, the ZIP64 end records, and end the file there."""
        cd = b"".join(central)
        z64 = cd_offset + len(cd)
        n = len(central)
        tail = (
            cd
            + struct.pack("<IQHHIIQQQQ", 0x06064B50, 44, 45, 45, 0, 0, n, n, len(cd), cd_offset)
            + struct.pack("<IIQI", 0x07064B50, 0, z64, 1)
            + struct.pack("<IHHHHIIH", 0x06054B50, 0, 0, min(n, 0xFFFF), min(n, 0xFFFF), 0xFFFFFFFF, 0xFFFFFFFF, 0)
        )
        self._put(tail, cd_offset)
        try:
            if self.fd is not None:
                os.ftruncate(self.fd, cd_offset + len(tail))
            else:
                self.fh.truncate()
        except OSError:  # a device written in place (-o x.npz -> /dev/null) cannot be truncated, nor needs to be
            pass

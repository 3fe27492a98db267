"""CRC-32 (the ZIP checksum, :func:`zlib.crc32`): a fast one of the bytes, and arithmetic without them.

:func:`update` is ``zlib.crc32`` with the same values, computed by the
system's libdeflate where it has one (Debian's ``libdeflate0``, loaded with
:mod:`ctypes`; carry-less multiplication, ~25 GB/s on this machine's cache-hot
chunks against ~5 GB/s for zlib 1.2's): the .npz writer and reader checksum
every byte they write or read (:mod:`dustmap.io.npzstream`,
:mod:`dustmap.io.npzin`).  Without libdeflate, or with the environment
variable ``DUSTMAP_CRC32=zlib``, it is :func:`zlib.crc32` itself; the
library is used only after it has given zlib's checksums on a test message.

CRC-32 is linear over GF(2): the checksum of ``A + B`` follows from those of
``A`` and ``B`` and the length of ``B`` (zlib's ``crc32_combine``, which
Python does not expose), and a run of zero bytes is a multiplication by a
power of x modulo the polynomial.  Both cost microseconds, whatever the
lengths (O(log n) products of 32-bit polynomials), where feeding the bytes to
:func:`zlib.crc32` costs ~0.3 ms per MB.  The .npz writer uses them to take a
column's checksum from the reader, which has computed it anyway to verify its
input (:mod:`dustmap.io.npzin`, :mod:`dustmap.io.npzstream`).

This module is a leaf (no dustmap imports).
"""

from __future__ import annotations

import os
import zlib
from functools import lru_cache

import numpy as np

__all__ = ["update", "combine", "zeros", "implementation"]

_POLY = 0xEDB88320  # CRC-32 (ISO-HDLC), bit-reflected
_ONE = 1 << 31  # the polynomial 1 in the reflected representation
_MASK = 0xFFFFFFFF
#: Buffers shorter than this go to zlib (a foreign call and its pointer cost ~1-2 us).
_FAST_MIN = 1 << 12
_UNSET = object()
_fast = _UNSET  # libdeflate_crc32, None (zlib), or not looked for yet


def _load_fast():
    """libdeflate's ``libdeflate_crc32`` as a ctypes function, or None (no such library, or DUSTMAP_CRC32=zlib)."""
    if os.environ.get("DUSTMAP_CRC32", "").strip().lower() == "zlib":
        return None
    try:
        import ctypes

        fn = ctypes.CDLL("libdeflate.so.0").libdeflate_crc32
    except (ImportError, OSError, AttributeError):
        return None
    fn.restype = ctypes.c_uint32
    fn.argtypes = [ctypes.c_uint32, ctypes.c_void_p, ctypes.c_size_t]
    probe = np.frombuffer(bytes(range(256)) * 64, np.uint8)  # longer than _FAST_MIN: its folding loop runs
    for seed in (0, 0x12345678):
        if fn(seed, probe.__array_interface__["data"][0], probe.size) != zlib.crc32(probe, seed):
            return None
    return fn


def implementation() -> str:
    """Which CRC-32 :func:`update` uses: ``"libdeflate"`` or ``"zlib"``."""
    global _fast
    if _fast is _UNSET:
        _fast = _load_fast()
    return "zlib" if _fast is None else "libdeflate"


def update(data, crc: int = 0) -> int:
    """``zlib.crc32(data, crc)``, by libdeflate where the system has it (the same value, ~5x faster).

    Parameters
    ----------
    data : bytes-like or numpy.ndarray
        C-contiguous bytes (an array's buffer is read in place, read-only arrays too).
    crc : int
        The CRC-32 so far (0 to start).

    Returns
    -------
    int
        The continued CRC-32.
    """
    global _fast
    if _fast is _UNSET:
        _fast = _load_fast()
    if _fast is not None:
        try:
            a = data if isinstance(data, np.ndarray) else np.frombuffer(data, np.uint8)
        except (TypeError, ValueError, BufferError):  # not a contiguous buffer: zlib says why
            a = None
        if a is not None and a.nbytes >= _FAST_MIN and a.flags.c_contiguous:
            return _fast(crc & _MASK, a.__array_interface__["data"][0], a.nbytes)
    return zlib.crc32(data, crc)


def _multiply(a: int, b: int) -> int:
    """a(x) * b(x) modulo the CRC polynomial (reflected representation, as zlib's ``multmodp``)."""
    m, p = _ONE, 0
    while a:
        if a & m:
            p ^= b
            a ^= m
        m >>= 1
        b = (b >> 1) ^ _POLY if b & 1 else b >> 1
    return p


def _squares() -> tuple[int, ...]:
    """x^(2^k) modulo the polynomial, k = 0..63."""
    out, p = [], _ONE >> 1  # x^1
    for _ in range(64):
        out.append(p)
        p = _multiply(p, p)
    return tuple(out)


_X2K = _squares()


@lru_cache(maxsize=64)
def _x8n(n: int) -> int:
    """x^(8 n) modulo the polynomial: the effect of ``n`` bytes on a CRC register (cached: chunks repeat lengths)."""
    p, k = _ONE, 3
    while n:
        if n & 1:
            p = _multiply(_X2K[k % 64], p)
        n >>= 1
        k += 1
    return p


def combine(crc1: int, crc2: int, len2: int) -> int:
    """``zlib.crc32(A + B)`` from ``crc1 = zlib.crc32(A)``, ``crc2 = zlib.crc32(B)`` and ``len2 = len(B)``.

    Parameters
    ----------
    crc1, crc2 : int
        The CRC-32 of the first and of the second part.
    len2 : int
        The length of the second part in bytes (>= 0).

    Returns
    -------
    int
        The CRC-32 of the concatenation.
    """
    if len2 < 0:
        raise ValueError("len2 must be >= 0")
    return _multiply(_x8n(len2), crc1 & _MASK) ^ (crc2 & _MASK)


def zeros(crc: int, count: int) -> int:
    """``zlib.crc32(bytes(count), crc)``: a CRC-32 continued over ``count`` zero bytes.

    Parameters
    ----------
    crc : int
        The CRC-32 so far.
    count : int
        Zero bytes to append (>= 0).

    Returns
    -------
    int
        The continued CRC-32.
    """
    if count < 0:
        raise ValueError("count must be >= 0")
    return _multiply(_x8n(count), (crc & _MASK) ^ _MASK) ^ _MASK

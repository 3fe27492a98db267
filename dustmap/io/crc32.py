"""CRC-32 (the ZIP checksum, :func:`zlib.crc32`) arithmetic without the data: combining and zero runs.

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

from functools import lru_cache

__all__ = ["combine", "zeros"]

_POLY = 0xEDB88320  # CRC-32 (ISO-HDLC), bit-reflected
_ONE = 1 << 31  # the polynomial 1 in the reflected representation
_MASK = 0xFFFFFFFF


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

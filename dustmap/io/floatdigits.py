"""Shortest round-trip digits of whole float64 arrays, vectorized: for every element the digits of ``repr(float(x))``.

Python writes a float as the shortest string that reads back as the same
float (of several, the one nearest the float), fixed-point when the decimal
exponent ``e`` (``10**e <= |x| < 10**(e+1)``) is in ``-4 <= e < 16``
(``0.0001``, ``123.0``), otherwise in scientific notation (``1e-05``,
``1.5e+16``).  This module finds those digits for a whole array with numpy
float64 arithmetic only, and hands the few elements it cannot prove right to
``repr`` itself.

The method, for a normal float ``x > 0`` (zeros are written directly;
subnormals, infinities and NaN go to ``repr``):

1. ``e = floor(log10(x))``; next to a power of ten that can be one off, which
   step 2 notices (``y`` out of range) and corrects.
2. ``y = x * 10**(16 - e)``, in ``[1e16, 1e17)``, to within ``5e-15``: the
   power of ten is held as ``2**t * (mh + ml)`` (``mh + ml`` its value to 106
   bits, from exact integers), ``x * 2**t * mh`` is formed exactly as a sum
   of two floats (Dekker's product), ``x * 2**t * ml`` added; ``y = M + f``
   with ``M`` an integer and ``0 <= f < 1``.  Every comparison below keeps a
   margin ``DELTA = 2**-40``, 200 times that error.
3. For ``k = 15, 16, 17`` digits: the nearest ``k``-digit mantissa and its
   distance ``d`` from ``y`` (in units of ``M``).  It reads back as ``x`` when
   ``d`` is below ``h``, half the gap from ``x`` to its neighbour on that
   side, scaled like ``y`` (``h = y * 2**-53 / m`` for the significand ``m`` of
   ``x``; the gap below a power of two is half the gap above).  A ``k`` is
   *taken* when that is proven with the margin to spare, *passed over* when the
   opposite is, and the element goes to ``repr`` when neither is.

Why the first ``k`` taken gives ``repr``'s digits.  Half a gap of a normal
float is at most ``2**-53 * x``, less than half a unit in the 15th digit
(``5e-15 * 10**e``).  So a string of at most 15 digits that reads back as
``x`` is within half a 15-digit unit of ``x``: it is the nearest 15-digit
grid point, padded with zeros.  Hence ``repr`` has at most 15 digits exactly
when the rounded 15-digit mantissa reads back, and then it is that mantissa,
trailing zeros stripped.  Otherwise ``repr`` has 16 or 17 digits and is, of
the strings of that length that read back, the nearest to ``x``: the rounded
mantissa, if it reads back and is not a near-tie (those go to ``repr``).
If the rounded 16-digit mantissa does not read back, no 16-digit string does
(the neighbour on the other side is farther and its gap no larger), except
next to a power of two, where the element goes to ``repr``.  Seventeen digits
always read back: the nearest integer to ``y`` is within ``1/2``, and ``h`` is
above ``0.555`` (``M >= 1e16``, ``m < 2``) away from a power of two (those go to
``repr`` if they need 17 digits), so only near-ties (``|f - 1/2| <= DELTA``)
are left to ``repr``; the 17 digits are then ``M + (f >= 1/2)``.

The digits are rendered as text by :mod:`dustmap.io.floatfmt`.
"""

from __future__ import annotations

import functools

import numpy as np

__all__ = ["DELTA", "E_LO", "E_HI", "shortest"]

#: The margin of every comparison in units of the 17th digit (the arithmetic is good to 5e-15).
DELTA = 2.0**-40
_MANT = np.uint64((1 << 52) - 1)
_ONE = np.uint64(1023 << 52)  # the exponent bits of 1.0
_SPLIT = 134217729.0  # 2**27 + 1 (Veltkamp's split)
E_LO, E_HI = -330, 310  # decimal exponents covered by the tables


def _pow10_parts(s: int) -> tuple[int, float, float, float]:
    """``10**s == 2**t * (mh + ml)`` to 106 bits, ``1 <= mh < 2``, and ``mh`` split in halves: ``(t, mh_hi, mh_lo, ml)``.

    Exact integer arithmetic: ``m = num / den`` with ``10**s = 2**t m``; Python's true division of
    two integers is correctly rounded, so ``mh = num / den`` is ``m`` rounded, and ``ml`` the
    rounded rest ``m - mh = (num 2**52 - k den) / (den 2**52)`` with ``mh = k / 2**52`` exactly.
    """
    num, den = (10**s, 1) if s >= 0 else (1, 10**-s)
    t = num.bit_length() - den.bit_length()  # 2**t <= 10**s < 2**(t + 2)
    if (num < den << t) if t >= 0 else ((num << -t) < den):
        t -= 1
    if t >= 0:
        den <<= t
    else:
        num <<= -t
    mh = num / den  # correctly rounded
    k = int(mh * (1 << 52))  # exact: 1 <= mh < 2 has 52 bits after the point
    ml = (num * (1 << 52) - k * den) / (den << 52)
    c = _SPLIT * mh
    hi = c - (c - mh)
    return t, hi, mh - hi, ml


@functools.lru_cache(maxsize=None)
def _pow10():
    """The powers of ten by ``s = 16 - e``: ``10**s = 2**t * (hi + lo + ml)``, as ``(t, hi, lo, hi + lo, ml)``."""
    parts = np.array([_pow10_parts(s) for s in range(16 - E_HI, 16 - E_LO + 1)])
    t, hi, lo, ml = (np.ascontiguousarray(parts[:, j]) for j in range(4))
    return t.astype(np.int32), hi, lo, hi + lo, ml


def _scaled(a: np.ndarray, e: np.ndarray):
    """``y = a * 10**(16 - e)`` as an integer part ``M`` (int64) and a fraction ``0 <= f < 1``."""
    t, m_hi, m_lo, mh, ml = _pow10()
    i = E_HI - e  # the row of s = 16 - e
    a2 = np.ldexp(a, t[i])  # exact: about 1e16
    hi, lo = m_hi[i], m_lo[i]
    p = mh[i]
    p *= a2
    a_hi = a2 * _SPLIT
    a_lo = a_hi - a2
    a_hi -= a_lo  # the high half of a2 (Veltkamp)
    np.subtract(a2, a_hi, out=a_lo)
    r = a_hi * hi  # Dekker: ((a_hi*m_hi - p) + a_hi*m_lo + a_lo*m_hi) + a_lo*m_lo, exactly a2*mh - p
    r -= p
    a_hi *= lo
    r += a_hi
    hi *= a_lo
    r += hi
    a_lo *= lo
    r += a_lo
    a2 *= ml[i]
    r += a2
    fl = np.floor(r)
    r -= fl
    M = p.astype(np.int64)
    M += fl.astype(np.int64)
    return M, r


def _outside(M: np.ndarray) -> np.ndarray:
    """Where ``M`` is not in ``[1e16, 1e17)``."""
    return (M - 10**16).view(np.uint64) >= np.uint64(9 * 10**16)


def _exponent_and_scaled(a: np.ndarray):
    """The decimal exponent ``e`` of positive normal floats and the scaled ``M + f`` (:func:`_scaled`).

    ``floor(log10(a))`` can be one off next to a power of ten; then ``M`` leaves
    ``[1e16, 1e17)`` and those few elements are scaled again with ``e`` corrected.
    Returns ``e, M, f, bad`` (``bad``: None, or where even that failed).
    """
    e = np.floor(np.log10(a)).astype(np.int64)
    M, f = _scaled(a, e)
    if M.min() >= 10**16 and M.max() < 10**17:
        return e, M, f, None
    i = np.flatnonzero(_outside(M))
    e[i] += np.where(M[i] >= 10**17, 1, -1)
    M[i], f[i] = _scaled(a[i], e[i])
    return e, M, f, _outside(M)


def _grid(c: np.ndarray, R: np.ndarray, f: np.ndarray, D: int):
    """For the multiples of ``D`` near ``y = M + f`` (``M = c + R``, ``c`` the multiple of ``D`` at or
    below ``M``, ``0 <= R < D``): the distance ``d`` to the nearest, that multiple, and whether it is
    above ``y``.  ``c`` is updated in place; no ``np.where`` (its branch per element mispredicts on
    random data).  The distance ``min(y - c, c + D - y)`` is good to ``2e-14`` beyond the error of ``y``
    (two roundings of numbers below ``D <= 100``), far inside the margin :data:`DELTA`."""
    d = R + f  # y - c, in [0, D)
    up = d >= 0.5 * D
    c += np.multiply(up, D, dtype=np.int64)
    np.minimum(d, D - d, out=d)
    return d, c, up


def _select(G: np.ndarray, other: np.ndarray, take: np.ndarray) -> np.ndarray:
    """``np.where(take, other, G)`` by arithmetic (``other`` is overwritten)."""
    other -= G
    other *= take
    other += G
    return other


def _limits(h: np.ndarray, pow2, below):
    """Half the gap on the candidate's side, minus and plus the margin (the gap below a power of two is half)."""
    if pow2 is not None:
        h = np.where(pow2 & below, 0.5 * h, h)
    return h - DELTA, h + DELTA


def shortest(a: np.ndarray):
    """Shortest round-trip digits of positive normal float64 values.

    Parameters
    ----------
    a : ndarray of float64
        Positive, normal (not subnormal), finite values.

    Returns
    -------
    G : ndarray of int64
        The digits as a 17-digit integer, zero-padded (``10**16 <= G < 10**17``).
    e : ndarray of int64
        The decimal exponent of the first digit.
    ok : ndarray of bool
        Where the digits are proven to be ``repr``'s (elsewhere, ask ``repr``).
    """
    e, M, f, bad = _exponent_and_scaled(a)
    mant = a.view(np.uint64) & _MANT
    h = M.astype(np.float64)
    h *= 2.0**-53
    h /= (mant | _ONE).view(np.float64)  # half the gap above, in units of M
    pow2 = mant == 0  # a power of two: the gap below is half the gap above
    pow2 = pow2 if pow2.any() else None
    if pow2 is None:
        h_ok = h - DELTA
        h_no = h + DELTA
    q10 = M // 10
    c16 = q10 * 10
    r10 = M - c16
    c15 = q10 // 10
    c15 *= 100
    r100 = M - c15
    d15, G, up = _grid(c15, r100, f, 100)
    if pow2 is not None:
        h_ok, h_no = _limits(h, pow2, ~up)
    ok = d15 < h_ok
    more = d15 > h_no
    d16, G16, up = _grid(c16, r10, f, 10)
    if pow2 is not None:
        h_ok, h_no = _limits(h, pow2, ~up)
    take16 = (d16 < h_ok) & (d16 < 5.0 - DELTA)  # and not a near-tie
    take16 &= more
    t = f - 0.5
    np.abs(t, out=t)
    take17 = (t > DELTA) & (d16 > h_no)  # not a near-tie; the nearest integer always reads back (h > 0.555)
    take17 &= more
    if pow2 is not None:
        take17 &= ~pow2  # next to a power of two another 16-digit string may read back
    ok |= take16
    ok |= take17
    G17 = M + (f >= 0.5)  # where taken f is not within DELTA of 0.5
    G = _select(_select(G, G17, take17), G16, take16)
    if bad is not None:
        ok &= ~bad
    if M.max() >= 10**17 - 100:  # rounded up to the next power of ten
        top = G == 10**17
        G[top] = 10**16
        e += top
    return G, e, ok

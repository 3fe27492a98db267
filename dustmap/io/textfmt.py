"""Columns to text, fast: the CSV and JSON-lines writers format whole columns, never cell by cell in Python loops of their own.

Floats are written as Python's shortest round-trip ``repr`` (what ``json``
writes too), so a number read back is the same float.  A column with few
distinct values (probabilities, mostly 0 and 1) is formatted once per
distinct value.
"""

from __future__ import annotations

import numpy as np

__all__ = ["float_texts", "code_texts", "bool_texts", "int_texts"]

_BOOL = np.array(["false", "true"], dtype=object)


def float_texts(a: np.ndarray) -> list[str]:
    """``repr`` of every element of a float64 array (a list of str)."""
    a = np.asarray(a, dtype=float)
    if a.size >= 256:
        head = np.unique(a[:256])
        if head.size <= 16:  # probably categorical: format each distinct value once
            u, inv = np.unique(a, return_inverse=True)
            if u.size <= a.size // 8:
                return np.array(list(map(repr, u.tolist())), dtype=object)[inv].tolist()
    return list(map(repr, a.tolist()))


def code_texts(codes: np.ndarray, legend: tuple[str, ...]) -> list[str]:
    """The legend names of integer codes (code -1 is the legend's last entry)."""
    return np.array(legend, dtype=object)[np.asarray(codes, dtype=np.intp)].tolist()


def bool_texts(b: np.ndarray) -> list[str]:
    """``true`` / ``false`` (CSV and JSON spelling)."""
    return _BOOL[np.asarray(b, dtype=bool).astype(np.intp)].tolist()


def int_texts(a: np.ndarray) -> list[str]:
    return list(map(str, np.asarray(a).tolist()))

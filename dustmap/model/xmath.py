"""Elementwise functions for numpy arrays *and* Python floats, bit-identical on both.

The model's equations (:mod:`dustmap.model.physics`), the panel thresholds
(:mod:`dustmap.model.panels`) and the products (:mod:`dustmap.model.products`)
are written once, in terms of these functions and the arithmetic operators,
and run unchanged on arrays (the vectorized path) and on Python floats (the
scalar path of :func:`dustmap.classify` / :func:`dustmap.outcome` for a single
collision).

Exactness: ``+ - * /`` and ``sqrt`` are correctly rounded IEEE operations in
Python and in numpy, so the same expression gives the same bits.  The
transcendental functions are not: numpy's ``cbrt``, ``power``, ``log10`` and
``exp`` use SIMD implementations (SVML on AVX-512 machines) that differ from
the C library's ``math.cbrt``/``pow``/``log10`` by up to 3 ulp.  For a float
these functions therefore call the numpy ufunc on the float (about 150 ns;
a numpy scalar call runs the same inner loop as an array element, checked by
``tests/model/test_scalar_path.py``), never ``math``.  ``x ** y`` with an
array ``x`` dispatches to ``np.power`` (also for y = 2, 0.5: the results are
the same bits, tested), so :func:`power` is the one spelling of a
non-constant power.  :func:`choose` selects between two equations: for one
collision only the chosen one is computed (numpy's functions on a float are
the expensive part of the scalar path: ~150 ns for one argument, ~550 ns for
``power``).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["asarray", "cbrt", "sqrt", "power", "log10", "exp", "minimum", "maximum", "where", "choose", "clip", "is_scalar"]

_np_cbrt = np.cbrt
_np_power = np.power
_np_log10 = np.log10
_np_exp = np.exp
_np_array = np.array


def is_scalar(x) -> bool:
    """True for a Python float (the scalar path's type)."""
    return type(x) is float


def asarray(x):
    """``x`` itself if it is a Python float, else ``np.asarray(x, dtype=float)``."""
    return x if type(x) is float else np.asarray(x, dtype=float)


def cbrt(x):
    """Cube root (numpy's, also for a float)."""
    return float(_np_cbrt(x)) if type(x) is float else _np_cbrt(x)


def sqrt(x):
    """Square root (correctly rounded: ``math.sqrt`` equals ``np.sqrt``)."""
    return math.sqrt(x) if type(x) is float else np.sqrt(x)


_EXPONENTS: dict[float, np.ndarray] = {}  # exponent -> the same as a 0-d array (at most 256 kept)


def power(x, y):
    """``x ** y`` with numpy's ``power`` (also for a float base).

    For a float base and exponent both go in as 0-d arrays (the exponent's made once): the same
    loop as for Python floats, which numpy converts to 0-d arrays itself, in ~3/4 of the time.
    """
    if type(x) is float:
        if type(y) is float:
            y0 = _EXPONENTS.get(y)
            if y0 is None:
                if len(_EXPONENTS) >= 256:
                    _EXPONENTS.clear()
                y0 = _np_array(y)
                y0.flags.writeable = False  # shared
                _EXPONENTS[y] = y0
            return float(_np_power(_np_array(x), y0))
        return float(_np_power(x, y))
    return _np_power(x, y)


def log10(x):
    """Decimal logarithm (numpy's, also for a float)."""
    return float(_np_log10(x)) if type(x) is float else _np_log10(x)


def exp(x):
    """Exponential (numpy's, also for a float)."""
    return float(_np_exp(x)) if type(x) is float else _np_exp(x)


def minimum(x, y):
    """Elementwise minimum (inputs are never NaN here)."""
    if type(x) is float and type(y) is float:
        return x if x <= y else y
    return np.minimum(x, y)


def maximum(x, y):
    """Elementwise maximum (inputs are never NaN here)."""
    if type(x) is float and type(y) is float:
        return x if x >= y else y
    return np.maximum(x, y)


def clip(x, lo, hi):
    """``np.clip`` (a float stays a float)."""
    if type(x) is float:
        return lo if x < lo else hi if x > hi else x
    return np.clip(x, lo, hi)


def where(cond, a, b):
    """``np.where``; for a Python bool condition the chosen operand itself."""
    if type(cond) is bool:
        return a if cond else b
    return np.where(cond, a, b)


def choose(cond, f, g, *args):
    """``where(cond, f(*args), g(*args))``, but for a Python bool condition only the chosen function is called.

    For two equations of which a collision takes one (a porous or a compact target, ...): one
    collision of floats computes only its own, a batch both (the values are the same bits).
    """
    if type(cond) is bool:
        return f(*args) if cond else g(*args)
    return np.where(cond, f(*args), g(*args))


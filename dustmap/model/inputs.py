"""Collision inputs: validation, the supported and the model's ranges (the first step of :func:`dustmap.classify`).

Every entry point (``classify``, ``outcome``, ``Pairs``, the compiled kernel)
checks its inputs here, so that a bad value gets the same one-line
:class:`InputError` whichever path takes it.
"""

from __future__ import annotations

import sys

import numpy as np

from .parameters import PARAM_SPECS

__all__ = [
    "MASS_LIMITS",
    "MODEL_MASS_RANGE",
    "MODEL_VELOCITY_RANGE",
    "PHI_MIN",
    "VELOCITY_LIMITS",
    "InputError",
    "check_r_m",
    "check_ranges",
    "in_model_domain",
    "input_arrays",
    "validate_inputs",
]


def in_model_domain(m1, m2, v, *, ordered: bool = False):
    """True where both masses lie in 1e-12..1e2 g and v in 1e-4..1e4 cm/s, the
    domain for which Güttler et al. (2010) built the model; outside it the
    results are extrapolations of its laws.

    ``ordered``: ``m1 <= m2`` everywhere (a Classification's ``mp``, ``mt``), so
    ``m1 >= low`` and ``m2 <= high`` put both masses in the range: four
    comparisons instead of six, the same result."""
    (mlo, mhi), (vlo, vhi) = MODEL_MASS_RANGE, MODEL_VELOCITY_RANGE
    m1, m2, v = (np.asarray(x, dtype=float) for x in (m1, m2, v))
    if ordered:
        ok = m1 >= mlo
        ok &= m2 <= mhi
    else:
        ok = (m1 >= mlo) & (m1 <= mhi) & (m2 >= mlo) & (m2 <= mhi)
    ok &= v >= vlo
    ok &= v <= vhi
    return ok


#: Accepted input ranges.  The model is meant for 1e-12..1e2 g and
#: 1e-4..1e4 cm/s (the paper's domain); inputs far beyond are accepted
#: while every intermediate (m v^2, (m/phi)^(1/3), phi^4, ...) stays a
#: finite float64, and rejected beyond these limits instead of overflowing.
MODEL_MASS_RANGE = (1e-12, 1e2)  # g, the paper's domain (abstract, Fig. 11)
MODEL_VELOCITY_RANGE = (1e-4, 1e4)  # cm/s
MASS_LIMITS = (1e-30, 1e30)  # g
VELOCITY_LIMITS = (1e-30, 1e30)  # cm/s
PHI_MIN = 1e-30


class InputError(ValueError):
    """Bad collision input (non-positive or non-finite mass or velocity, phi outside (0, 1])."""


def _first_bad(mask) -> str:
    """`` (first at index i)`` of a 1-D input, `` (first at index (r, j, i))`` of an n-D one (C order)."""
    if np.ndim(mask) == 0:
        return ""
    i = int(np.flatnonzero(np.ravel(mask))[0])
    if np.ndim(mask) == 1:
        return f" (first at index {i})"
    return f" (first at index {tuple(int(k) for k in np.unravel_index(i, np.shape(mask)))})"


def _raise_bad(name, a, is_phi):
    """Raise the InputError naming the first bad value of ``a`` (slow path only)."""
    bad = ~np.isfinite(a)
    if bad.any():
        raise InputError(f"{name} must be finite, got {float(a[bad].flat[0])}{_first_bad(bad)}")
    if is_phi:
        bad = (a <= 0) | (a > 1)
        if bad.any():
            raise InputError(f"{name} must lie in (0, 1], got {a[bad].flat[0]:g}{_first_bad(bad)}")
        bad = a < PHI_MIN
        raise InputError(f"{name} = {a[bad].flat[0]:g} is below the supported minimum {PHI_MIN:g}{_first_bad(bad)}")
    unit = "cm/s" if name == "v" else "g"
    bad = a <= 0
    if bad.any():
        raise InputError(f"{name} must be > 0 {unit}, got {a[bad].flat[0]:g}{_first_bad(bad)}")
    lo, hi = VELOCITY_LIMITS if name == "v" else MASS_LIMITS
    bad = (a < lo) | (a > hi)
    raise InputError(
        f"{name} = {a[bad].flat[0]:g} {unit} lies outside the supported range [{lo:g}, {hi:g}] {unit}{_first_bad(bad)}"
    )


def _is_masked(x) -> bool:
    """Whether ``x`` is a masked array with masked values (without importing numpy.ma, ~10 ms:
    no masked array exists unless numpy.ma was imported)."""
    ma = sys.modules.get("numpy.ma")
    return ma is not None and isinstance(x, ma.MaskedArray) and bool(ma.is_masked(x))


def _numeric(name: str, x) -> np.ndarray:
    """``x`` as float64, if it holds real numbers (ints or floats); booleans, complex numbers,
    dates, strings and objects are refused (a silent conversion would be wrong but plausible)."""
    if isinstance(x, (bool, np.bool_)):
        raise InputError(f"{name} must be a number, got a boolean")
    if _is_masked(x):  # np.asarray would drop the mask and compute the hidden values
        raise InputError(f"{name} has masked values; fill or remove them first")
    try:
        a = np.asarray(x)
    except (TypeError, ValueError):  # ragged lists and the like
        raise InputError(f"{name} must be numeric, got {_short(x)}") from None
    if a.dtype.kind in "fiu":
        with np.errstate(over="ignore"):  # float128 beyond float64: inf, then "must be finite"
            return a.astype(np.float64, copy=False)
    what = {"b": "booleans", "c": "complex numbers", "M": "dates", "m": "time differences", "U": "strings", "S": "bytes"}
    raise InputError(f"{name} must be real numbers (int or float), got {what.get(a.dtype.kind, f'dtype {a.dtype}')}")


def _short(x) -> str:
    text = repr(x)
    return text if len(text) <= 60 else text[:57] + "..."


def validate_inputs(m1, m2, v, phi1, phi2):
    """Check and broadcast collision inputs; return float64 1-D-or-0-D arrays.

    Raises
    ------
    InputError
        Naming the offending quantity: masses and velocity must be finite and
        > 0, filling factors finite and in (0, 1]; beyond that, masses and
        velocities must lie in :data:`MASS_LIMITS` / :data:`VELOCITY_LIMITS`
        and filling factors be >= :data:`PHI_MIN` (far outside the model's
        domain, but kept so that no intermediate overflows).
    """
    arrs = input_arrays(m1, m2, v, phi1, phi2)
    check_ranges(arrs)
    return arrs


_NAMES = ("m1", "m2", "v", "phi1", "phi2")


def input_arrays(m1, m2, v, phi1, phi2) -> list:
    """The inputs as float64 arrays broadcast together (the first half of :func:`validate_inputs`).

    Raises
    ------
    InputError
        For a non-numeric input or shapes that do not broadcast.
    """
    arrs = [_numeric(name, x) for name, x in zip(_NAMES, (m1, m2, v, phi1, phi2))]
    try:
        return np.broadcast_arrays(*arrs)
    except ValueError:
        shapes = ", ".join(f"{name} {a.shape}" for name, a in zip(_NAMES, arrs))
        raise InputError(f"m1, m2, v, phi1, phi2 must broadcast to one shape (the same length, or scalars); got {shapes}") from None


def check_ranges(arrs) -> None:
    """Raise the :class:`InputError` of :func:`validate_inputs` for the first input out of its range."""
    for k, (name, a) in enumerate(zip(_NAMES, arrs)):
        if a.size == 0:
            continue
        lo, hi = a.min(), a.max()  # two fast reductions; NaN makes both NaN
        lim = (PHI_MIN, 1.0) if k >= 3 else VELOCITY_LIMITS if k == 2 else MASS_LIMITS
        if lim[0] <= lo and hi <= lim[1]:
            continue
        _raise_bad(name, a, k >= 3)


def check_r_m(r_m) -> None:
    """An ``r_m`` override must be a real number (a scalar; not a boolean) in the range of the
    parameter ``r_m`` ([1, 1e5], docs/model.md): beyond it ``r_m * m_p`` overflows for the heaviest
    supported masses, and a parameter set could not hold it."""
    lo, hi = PARAM_SPECS["r_m"].bounds[:2]
    x = r_m[()] if isinstance(r_m, np.ndarray) and r_m.ndim == 0 else r_m
    ok = isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, (bool, np.bool_))
    try:
        ok = ok and bool(lo <= x <= hi)  # NaN fails
    except (TypeError, OverflowError):  # an int beyond float
        ok = False
    if not ok:
        raise InputError(f"r_m must be a finite number in [{lo:g}, {hi:g}], got {_short(r_m)}")

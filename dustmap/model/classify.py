"""Classification: input validation, collision type and outcome label(s) with probabilities.

``classify`` computes only what the classification needs (types and the
thresholds of each collision's own panel), never the products.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from .collision_types import TYPES, collision_type, order_bodies
from .outcomes import GROWTH, LABELS
from .panels import PanelInputs, evaluate_panel, label_growth
from .parameters import PARAM_SPECS
from .params import Params, load_params
from .products import breakup_is_target

__all__ = [
    "InputError",
    "Classification",
    "classify",
    "validate_inputs",
    "CHUNK",
    "MASS_LIMITS",
    "VELOCITY_LIMITS",
    "PHI_MIN",
    "MODEL_MASS_RANGE",
    "MODEL_VELOCITY_RANGE",
    "in_model_domain",
    "check_r_m",
    "as_floats",
    "scalar_path",
    "input_arrays",
    "check_ranges",
    "kernel_dispatch",
    "classification_from",
]


def in_model_domain(m1, m2, v):
    """True where both masses lie in 1e-12..1e2 g and v in 1e-4..1e4 cm/s, the
    domain for which Güttler et al. (2010) built the model; outside it the
    results are extrapolations of its laws."""
    (mlo, mhi), (vlo, vhi) = MODEL_MASS_RANGE, MODEL_VELOCITY_RANGE
    m1, m2, v = (np.asarray(x, dtype=float) for x in (m1, m2, v))
    return (m1 >= mlo) & (m1 <= mhi) & (m2 >= mlo) & (m2 <= mhi) & (v >= vlo) & (v <= vhi)

#: Collisions per internal chunk: keeps temporaries in cache and memory bounded.
CHUNK = 1 << 16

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
    idx = np.flatnonzero(np.ravel(mask))
    return "" if np.ndim(mask) == 0 else f" (first at index {int(idx[0])})"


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
        raise InputError("m1, m2, v, phi1, phi2 must have the same length (or be scalars)") from None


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


@dataclass(frozen=True)
class Classification:
    """Result of :func:`classify` (arrays of equal shape).

    Attributes
    ----------
    ctype : int8 codes into :data:`dustmap.TYPES`
    label : int8 codes into :data:`dustmap.LABELS` (first-listed outcome)
    alt_label : int8, -1 where the outcome is certain
    p_label : probability of ``label``; ``alt_label`` has ``1 - p_label``
    p_frag : breakup probability inside any B1 outcome (Sect. 3 B1)
    growth : growth colour code into :data:`dustmap.GROWTH` of ``label``
    alt_growth : growth code of ``alt_label`` (-1 where none)
    breakup_is_target : True where the target is the body that breaks in a B1 breakup (D10)
    first_is_projectile : True where body 1 is the projectile
    mp, mt, phip, phit, v : the collision in projectile/target order
    """

    ctype: np.ndarray
    label: np.ndarray
    alt_label: np.ndarray
    p_label: np.ndarray
    p_frag: float
    growth: np.ndarray
    alt_growth: np.ndarray
    breakup_is_target: np.ndarray
    first_is_projectile: np.ndarray
    mp: np.ndarray
    mt: np.ndarray
    phip: np.ndarray
    phit: np.ndarray
    v: np.ndarray

    def __len__(self) -> int:
        return int(np.size(self.ctype))

    @property
    def type_names(self) -> np.ndarray:
        """Collision type names (``"pp"`` ...)."""
        return np.asarray(TYPES)[self.ctype]

    @property
    def label_names(self) -> np.ndarray:
        """Label names of ``label``."""
        return np.asarray(LABELS)[self.label]

    def outcomes(self, i=None) -> list[dict]:
        """The outcomes of collision ``i`` (or of the scalar collision) as dicts.

        Each dict has ``label``, ``probability``, ``growth`` and ``variant``
        (``None``, or ``"breakup"`` for the P_frag part of B1).  Entries with
        zero probability are omitted; probabilities sum to 1; most probable
        first.
        """
        if np.ndim(self.label) == 0:
            if i not in (None, 0):
                raise IndexError("a scalar classification has only collision 0")
            idx = ()
        elif i is None:
            raise TypeError("outcomes() needs the collision index i for array input")
        else:
            idx = i
        lab = int(np.asarray(self.label)[idx])
        alt = int(np.asarray(self.alt_label)[idx])
        pl = float(np.asarray(self.p_label)[idx])
        g = int(np.asarray(self.growth)[idx])
        ag = int(np.asarray(self.alt_growth)[idx])
        brk_growth = "red" if bool(np.asarray(self.breakup_is_target)[idx]) else "yellow"
        entries = [(lab, pl, g)]
        if alt >= 0:
            entries.append((alt, 1.0 - pl, ag))
        out = []
        for code, prob, gcode in entries:
            name = LABELS[code]
            if name == "B1" and self.p_frag > 0:
                out.append({"label": name, "probability": prob * (1.0 - self.p_frag), "growth": GROWTH[gcode], "variant": None})
                out.append({"label": name, "probability": prob * self.p_frag, "growth": brk_growth, "variant": "breakup"})
            else:
                out.append({"label": name, "probability": prob, "growth": GROWTH[gcode], "variant": None})
        out = [o for o in out if o["probability"] > 0]
        out.sort(key=lambda o: -o["probability"])
        return out


def _classify_chunk(mp, mt, v, phip, phit, p: Params, r_m):
    """Type and panel outcome of one chunk of ordered collisions (1-D arrays).

    The chunk is sorted by type once, so each panel works on a contiguous
    slice; the results are scattered back with the same permutation.
    """
    ctype = collision_type(mp, mt, phip, phit, p, r_m)
    counts = np.bincount(ctype, minlength=len(TYPES))
    if counts.max() == mp.size:  # a single type: no permutation needed
        name = TYPES[int(np.argmax(counts))]
        label, alt, prob = evaluate_panel(name, PanelInputs(mp, mt, v, phip, phit, p))
        return ctype, label, alt, prob
    order = np.argsort(ctype, kind="stable")
    sm, st, sv, sp, spt = (x[order] for x in (mp, mt, v, phip, phit))
    s_label = np.empty(mp.shape, dtype=np.int8)
    s_alt = np.empty(mp.shape, dtype=np.int8)
    s_prob = np.empty(mp.shape, dtype=float)
    start = 0
    for code, name in enumerate(TYPES):
        stop = start + int(counts[code])
        if stop > start:
            sl = slice(start, stop)
            c = PanelInputs(sm[sl], st[sl], sv[sl], sp[sl], spt[sl], p)
            s_label[sl], s_alt[sl], s_prob[sl] = evaluate_panel(name, c)
        start = stop
    label = np.empty_like(s_label)
    alt = np.empty_like(s_alt)
    prob = np.empty_like(s_prob)
    label[order], alt[order], prob[order] = s_label, s_alt, s_prob
    return ctype, label, alt, prob


def _default_params(params=None) -> Params:
    """``params``, or the default parameter set (loaded once per process) when it is None."""
    global _DEFAULT
    if params is not None:
        if not isinstance(params, Params):
            raise TypeError(f"params must be a Params (dustmap.load_params(...)), got {_short(params)}")
        return params
    if _DEFAULT is None:
        _DEFAULT = load_params()
    return _DEFAULT


_DEFAULT: Params | None = None


_SCALAR_TYPES = (np.floating, np.integer)
_SCALAR = None


def scalar_path():
    """:mod:`dustmap.model.scalar`, imported on first use (it is not on the CLI's start-up path)."""
    global _SCALAR
    from . import scalar

    _SCALAR = scalar
    return scalar


_KERNEL = None


def kernel_dispatch():
    """:mod:`dustmap.model.kernel` (the dispatch rules; it imports numba only when the kernel is used)."""
    global _KERNEL
    from . import kernel

    _KERNEL = kernel
    return kernel


def as_floats(args):
    """The inputs as Python floats if every one is a scalar (float, int, numpy scalar, 0-d array), else None."""
    a, b, c, d, e = args
    if type(a) is float and type(b) is float and type(c) is float and type(d) is float and type(e) is float:
        return args
    out = []
    for x in args:
        t = type(x)
        if t is float:
            out.append(x)
        elif t is int or isinstance(x, _SCALAR_TYPES) or (t is np.ndarray and x.ndim == 0 and x.dtype.kind in "fiu"):
            try:
                out.append(float(x))
            except OverflowError:
                return None
        else:
            return None
    return out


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


def classify(m1, m2, v, phi1, phi2, params: Params | None = None, r_m: float | None = None) -> Classification:
    """Collision type and outcome(s) of collisions, vectorized.

    Parameters
    ----------
    m1, m2 : array_like
        Masses [g]; either may be the heavier.
    v : array_like
        Collision velocity [cm s^-1].
    phi1, phi2 : array_like
        Volume filling factors in (0, 1].
    params : Params, optional
        Parameter set; default Güttler et al. (2010) Table 2.
    r_m : float, optional
        Critical mass ratio, overriding ``params.r_m``; in [1, 1e5], the range of the parameter.

    Returns
    -------
    Classification
        Arrays of the broadcast input shape; for a single collision (every
        input a scalar) numpy scalars, computed by the scalar path
        (:mod:`dustmap.model.scalar`).

    Notes
    -----
    A large batch may be classified by the optional compiled kernel (``pip install
    "dustmap[fast]"``; ``DUSTMAP_KERNEL=auto|numpy|numba``, :mod:`dustmap.model.kernel`):
    the same arrays, bit for bit (docs/model.md Sect. 8).

    Raises
    ------
    InputError
        For non-positive, non-finite or out-of-range input.
    """
    p = params if type(params) is Params else _default_params(params)
    if r_m is not None:
        check_r_m(r_m)
    if type(m1) is float and type(m2) is float and type(v) is float and type(phi1) is float and type(phi2) is float:
        return (_SCALAR or scalar_path()).classify_floats(m1, m2, v, phi1, phi2, p, r_m)[0]  # as below, sooner
    one = as_floats((m1, m2, v, phi1, phi2))
    if one is not None:  # a single collision: the scalar path (same rules and equations, Python floats)
        return (_SCALAR or scalar_path()).classify_floats(*one, p, r_m)[0]
    return _classify_batch(input_arrays(m1, m2, v, phi1, phi2), p, r_m)


def _classify_batch(arrs: list, p: Params, r_m) -> Classification:
    """:func:`classify` of the broadcast float64 input arrays ``arrs`` (m1, m2, v, phi1, phi2), chunk by chunk."""
    kernel = _KERNEL or kernel_dispatch()
    if kernel.wanted(arrs[0].size):  # the optional compiled kernel (dustmap[fast]; docs/model.md Sect. 8)
        return kernel.classify_arrays(*arrs, p, r_m)
    check_ranges(arrs)
    m1, m2, v, phi1, phi2 = arrs
    shape = m1.shape
    n = m1.size
    flat = [np.ravel(x) for x in (m1, m2, v, phi1, phi2)]
    out = {k: np.empty(n, dtype=float) for k in ("mp", "mt", "phip", "phit", "prob")}
    out.update({k: np.empty(n, dtype=np.int8) for k in ("ctype", "label", "alt", "growth", "alt_growth")})
    out.update({k: np.empty(n, dtype=bool) for k in ("first", "brk")})
    for s in range(0, n, CHUNK):  # loop over chunks, not collisions: bounded temporaries
        e = min(s + CHUNK, n)
        a1, a2, vv, f1, f2 = (x[s:e] for x in flat)
        mp, mt, phip, phit, first = order_bodies(a1, a2, f1, f2)
        ctype, label, alt, prob = _classify_chunk(mp, mt, vv, phip, phit, p, r_m)
        out["mp"][s:e], out["mt"][s:e], out["phip"][s:e], out["phit"][s:e] = mp, mt, phip, phit
        out["first"][s:e], out["ctype"][s:e], out["label"][s:e] = first, ctype, label
        out["alt"][s:e], out["prob"][s:e] = alt, prob
        out["growth"][s:e] = label_growth(label, ctype, vv, p)
        out["alt_growth"][s:e] = label_growth(alt, ctype, vv, p)
        out["brk"][s:e] = breakup_is_target(phip, phit, p)
    return classification_from({k: x.reshape(shape) for k, x in out.items()}, np.reshape(v, shape), p)


def classification_from(r: dict, v, p: Params) -> Classification:
    """The :class:`Classification` of the result arrays ``r`` (keys ctype, label, alt, prob, growth,
    alt_growth, brk, first, mp, mt, phip, phit) and velocities ``v``."""
    return Classification(
        ctype=r["ctype"], label=r["label"], alt_label=r["alt"], p_label=r["prob"], p_frag=float(p.p_frag_b1),
        growth=r["growth"], alt_growth=r["alt_growth"], breakup_is_target=r["brk"], first_is_projectile=r["first"],
        mp=r["mp"], mt=r["mt"], phip=r["phip"], phit=r["phit"], v=v,
    )  # fmt: skip

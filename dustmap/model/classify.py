"""Classification: collision type and outcome label(s) with probabilities.

``classify`` computes only what the classification needs (types and the
thresholds of each collision's own panel), never the products.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .collision_types import TYPES, collision_type, order_bodies
from .inputs import (  # re-exported (in __all__): dustmap.model.classify is where callers have found them
    MASS_LIMITS,
    MODEL_MASS_RANGE,
    MODEL_VELOCITY_RANGE,
    PHI_MIN,
    VELOCITY_LIMITS,
    InputError,
    _numeric,  # noqa: F401 - private; pairs.py imports it from here
    _raise_bad,  # noqa: F401 - as _numeric
    _short,
    check_r_m,
    check_ranges,
    in_model_domain,
    input_arrays,
    validate_inputs,
)
from .outcomes import GROWTH, LABELS
from .panels import PanelInputs, evaluate_panel, label_growth
from .params import Params, load_params
from .products import breakup_is_target

__all__ = [
    "CHUNK",
    "MASS_LIMITS",
    "MODEL_MASS_RANGE",
    "MODEL_VELOCITY_RANGE",
    "PHI_MIN",
    "VELOCITY_LIMITS",
    "Classification",
    "InputError",
    "as_floats",
    "check_r_m",
    "check_ranges",
    "classification_from",
    "classify",
    "in_model_domain",
    "input_arrays",
    "kernel_dispatch",
    "scalar_path",
    "validate_inputs",
]

#: Collisions per internal chunk: keeps temporaries in cache and memory bounded.
CHUNK = 1 << 16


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

"""One batch through the compiled kernel: outputs, the kernel's passes, and the collisions it leaves open.

:func:`run` allocates the result arrays and calls ``classify_pass``
(:mod:`dustmap.model.kernel_source`) on parts of :data:`PART` collisions, each
finished (:func:`resolve`) while its outputs are still in cache.
``classify_pass`` copies its open
collisions, block by block while they are in cache, to compact buffers: their
index, kind and ordered inputs.  For those of kind
:data:`~dustmap.model.kernel_source.NEEDS_VALUES`, numpy computes the values
the rule tables need -- P_stick by :class:`~dustmap.model.panels.PanelInputs`,
log10 m_p and log10 v for the Exp 18 polygon, whose crossings ``values_pass``
counts with the operations of :mod:`dustmap.model.polygon` -- and
``values_pass`` finishes the tables; those of kind
:data:`~dustmap.model.kernel_source.NEEDS_NUMPY` (a guard band, a threshold
without a kernel form) are classified by the numpy path itself
(:func:`~dustmap.model.classify._classify_chunk`,
:func:`~dustmap.model.panels.label_growth`).  numpy's elementwise functions
give an element the same bits in any array, so computing on the compact
arrays gives the bits of the whole batch.
"""

from __future__ import annotations

import numpy as np

from .classify import CHUNK, MASS_LIMITS, PHI_MIN, VELOCITY_LIMITS, _classify_chunk, check_ranges
from .kernel_forms import CONSTANTS
from .kernel_source import BLOCK, NEEDS_NUMPY, NEEDS_VALUES, PROB_NAMES, VALUE_TYPES
from .panels import PanelInputs, label_growth
from .polygon import exp18_edges

__all__ = ["run", "resolve", "constants", "PART"]

#: Collisions per call of ``classify_pass``: the open ones are finished while the part's outputs are in cache.
PART = 1 << 18
#: Output arrays in the argument order of ``classify_pass``: name -> dtype.
OUTPUTS = {"label": np.int8, "alt": np.int8, "growth": np.int8, "alt_growth": np.int8, "ctype": np.int8, "prob": float,
           "brk": bool, "first": bool, "mp": float, "mt": float, "phip": float, "phit": float}  # fmt: skip


_K_CACHE: dict = {}


def constants(p, r_m, names) -> np.ndarray:
    """The vector ``K`` of the kernel (entries ``names``, the module's ``CONSTANT_NAMES``) for the
    parameter set ``p`` and the ``r_m`` override; computed once per parameter set."""
    r_m = None if r_m is None else float(r_m)  # a 0-d array (accepted by check_r_m) is not hashable
    key = (id(p), r_m, names)
    hit = _K_CACHE.get(key)
    if hit is not None and hit[0] is p:
        return hit[1]
    static = {
        "r_m": p.r_m if r_m is None else r_m,
        "phi_c": p.phi_c,
        "brk": {"target": 1.0, "projectile": 2.0}.get(p.b1_breakup_body, 0.0),
        "m_lo": MASS_LIMITS[0], "m_hi": MASS_LIMITS[1], "v_lo": VELOCITY_LIMITS[0], "v_hi": VELOCITY_LIMITS[1], "phi_lo": PHI_MIN,
    }  # fmt: skip
    vals = [static[k] if k in static else getattr(p, k[2:]) if k.startswith("p_") else CONSTANTS[k](p) for k in names]
    K = np.array([float(x) for x in vals], dtype=np.float64)
    if len(_K_CACHE) > 64:
        _K_CACHE.clear()
    _K_CACHE[key] = (p, K)
    return K


def _grown(x: np.ndarray, used: int) -> np.ndarray:
    new = np.empty(x.shape[:-1] + (2 * x.shape[-1],), dtype=x.dtype)
    new[..., :used] = x[..., :used]
    return new


def run(mod, arrays, p, r_m, stats: dict | None = None) -> dict:
    """Classify the broadcast input arrays with the kernel module ``mod``; returns the flat result arrays.

    ``stats``, if given, counts the open collisions: ``values`` (flags or a probability from numpy)
    and ``numpy`` (recomputed by the numpy path).

    Raises
    ------
    InputError
        As :func:`dustmap.classify` (the kernel checks the ranges, :func:`~dustmap.model.inputs.check_ranges`
        names the first bad value).
    """
    flat = [np.ravel(x) for x in arrays]  # contiguous (a copy only where broadcast)
    n = flat[0].size
    out = {k: np.empty(n, dtype=t) for k, t in OUTPUTS.items()}
    K = constants(p, r_m, mod.CONSTANT_NAMES)
    buf = (np.empty(8 * BLOCK, dtype=np.int64), np.empty(8 * BLOCK, dtype=np.int8), np.empty((5, 8 * BLOCK)))
    for s in range(0, n, PART):
        e = min(s + PART, n)
        part, outs = [x[s:e] for x in flat], [x[s:e] for x in out.values()]
        pos = j = 0
        while True:
            pos, nbad, j = mod.classify_pass(*part, K, *outs, pos, *buf, j)
            if nbad:
                check_ranges(arrays)
                raise AssertionError("the kernel found an invalid input that validation accepts")  # pragma: no cover
            if pos >= e - s:
                break
            buf = tuple(_grown(x, j) for x in buf)  # the compact buffers are full: double them
        if j:
            counts = resolve(mod, dict(zip(out, outs)), K, p, r_m, buf[0][:j], buf[1][:j], buf[2][:, :j])
            if stats is not None:
                stats.update({k: stats.get(k, 0) + x for k, x in zip(("values", "numpy"), counts)})
    return out

_V_OUT = ("label", "alt", "growth", "alt_growth", "prob")


def polygon_edges(p) -> np.ndarray:
    """The non-horizontal Exp 18 polygon edges as rows x1, y1, y2, x2 - x1, y2 - y1 (as polygon.py computes them)."""
    return np.ascontiguousarray(np.array(exp18_edges(p), dtype=float).reshape(-1, 5).T)


def _probabilities(out: dict, p, at, cols) -> list[np.ndarray]:
    """The probabilities (P_stick) of the compact collisions ``cols`` (at ``at``), computed by numpy only for
    the collisions whose rule table uses them (the others get 1, never read)."""
    ctype = out["ctype"][at]
    arrays = []
    for name in PROB_NAMES:
        x = np.ones(at.size)
        types = VALUE_TYPES[name]
        sel = np.flatnonzero(ctype == types[0]) if len(types) == 1 else np.flatnonzero(np.isin(ctype, types))
        if sel.size:
            x[sel] = getattr(PanelInputs(*(c[sel] for c in cols), p), name)
        arrays.append(x)
    return arrays


def _values(mod, out: dict, K, p, idx, vals) -> tuple[np.ndarray, np.ndarray]:
    """``values_pass`` on the compact collisions ``vals`` (at ``idx``); returns those it leaves to numpy."""
    edges = polygon_edges(p)
    outs = [out[k] for k in _V_OUT]
    left = []
    for s in range(0, idx.size, CHUNK):
        at = idx[s : s + CHUNK]
        cols = [np.ascontiguousarray(x) for x in vals[:, s : s + CHUNK]]
        lm, lv = np.log10(cols[0]), np.log10(cols[2])  # numpy's, as PanelInputs' polygon flags use
        if mod.values_pass(*cols, K, lm, lv, edges, *_probabilities(out, p, at, cols), at, *outs):
            left.append(s + np.flatnonzero(out["label"][at] == NEEDS_NUMPY))
    sel = np.concatenate(left) if left else np.zeros(0, dtype=np.intp)
    return idx[sel], vals[:, sel]


def _numpy(out: dict, p, r_m, idx, vals) -> None:
    """Classify the compact collisions ``vals`` (at ``idx``) with the numpy path and store the results."""
    for s in range(0, idx.size, CHUNK):
        at = idx[s : s + CHUNK]
        mp, mt, v, php, pht = (np.ascontiguousarray(x) for x in vals[:, s : s + CHUNK])
        ctype, label, alt, prob = _classify_chunk(mp, mt, v, php, pht, p, r_m)
        out["label"][at], out["alt"][at], out["prob"][at] = label, alt, prob
        out["growth"][at] = label_growth(label, ctype, v, p)
        out["alt_growth"][at] = label_growth(alt, ctype, v, p)


def resolve(mod, out: dict, K: np.ndarray, p, r_m, idx: np.ndarray, kind: np.ndarray, vals: np.ndarray) -> tuple[int, int]:
    """Finish the open collisions: flat indices ``idx`` into ``out``, their ``kind`` and (5, n) ordered inputs.

    Returns the numbers finished by ``values_pass`` and by the numpy path.
    """
    need = kind == NEEDS_VALUES
    if need.all():
        fix_idx, fix_vals = _values(mod, out, K, p, idx, vals)
    else:
        fix_idx, fix_vals = idx[~need], vals[:, ~need]
        if need.any():
            more_idx, more_vals = _values(mod, out, K, p, idx[need], vals[:, need])
            fix_idx, fix_vals = np.concatenate([fix_idx, more_idx]), np.concatenate([fix_vals, more_vals], axis=1)
    if fix_idx.size:
        _numpy(out, p, r_m, fix_idx, fix_vals)
    return int(idx.size - fix_idx.size), int(fix_idx.size)

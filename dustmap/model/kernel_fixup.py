"""The collisions the compiled kernel leaves open: Exp 18 polygon flags and exact recomputation, by numpy.

``classify_pass`` (:mod:`dustmap.model.kernel_source`) copies its open
collisions, block by block while they are in cache, to compact buffers: their
index, kind and ordered inputs.  A collision of kind
:data:`~dustmap.model.kernel_source.NEEDS_FLAGS` gets its polygon flags from
:class:`~dustmap.model.panels.PanelInputs` (numpy's log10 and the polygon
code of :func:`dustmap.classify`: the same bits) and ``flags_pass`` finishes
its rule table; one of kind :data:`~dustmap.model.kernel_source.NEEDS_NUMPY`
(a guard band, a probabilistic rule) is classified by the numpy path itself
(:func:`~dustmap.model.classify._classify_chunk`,
:func:`~dustmap.model.panels.label_growth`).  numpy's elementwise functions
give an element the same bits in any array, so the compact arrays give the
results of the whole batch.  Work is done in chunks of
:data:`~dustmap.model.classify.CHUNK` collisions.
"""

from __future__ import annotations

import numpy as np

from .classify import CHUNK, _classify_chunk
from .kernel_source import FLAG_NAMES, NEEDS_FLAGS, NEEDS_NUMPY
from .panels import PanelInputs, label_growth

__all__ = ["resolve"]


def _flags(mod, out: dict, K, p, idx, vals) -> tuple[np.ndarray, np.ndarray]:
    """``flags_pass`` on the compact collisions ``vals`` (at ``idx``); returns those it leaves to numpy."""
    left_idx, left_vals = [], []
    for s in range(0, idx.size, CHUNK):
        at, cv = idx[s : s + CHUNK], vals[:, s : s + CHUNK]
        mp, mt, v, php, pht = (np.ascontiguousarray(x) for x in cv)
        c = PanelInputs(mp, mt, v, php, pht, p)
        flags = [np.broadcast_to(np.asarray(getattr(c, f), dtype=bool), at.shape).copy() for f in FLAG_NAMES]
        res = [np.empty(at.size, dtype=np.int8) for _ in range(4)]
        if mod.flags_pass(mp, mt, v, php, pht, K, *flags, *res):
            left = res[0] == NEEDS_NUMPY
            left_idx.append(at[left])
            left_vals.append(cv[:, left])
        for k, x in zip(("label", "alt", "growth", "alt_growth"), res):
            out[k][at] = x  # those left to numpy are overwritten next
    if not left_idx:
        return np.zeros(0, dtype=np.int64), np.zeros((5, 0))
    return np.concatenate(left_idx), np.concatenate(left_vals, axis=1)


def _numpy(out: dict, p, r_m, idx, vals) -> None:
    """Classify the compact collisions ``vals`` (at ``idx``) with the numpy path and store the results."""
    for s in range(0, idx.size, CHUNK):
        at = idx[s : s + CHUNK]
        mp, mt, v, php, pht = (np.ascontiguousarray(x) for x in vals[:, s : s + CHUNK])
        ctype, label, alt, prob = _classify_chunk(mp, mt, v, php, pht, p, r_m)
        out["label"][at], out["alt"][at], out["prob"][at] = label, alt, prob
        out["growth"][at] = label_growth(label, ctype, v, p)
        out["alt_growth"][at] = label_growth(alt, ctype, v, p)


def resolve(mod, out: dict, K: np.ndarray, p, r_m, idx: np.ndarray, kind: np.ndarray, vals: np.ndarray) -> None:
    """Finish the open collisions (flat indices ``idx`` into ``out``, their ``kind`` and (5, n) ordered inputs)."""
    flags = kind == NEEDS_FLAGS
    fix_idx, fix_vals = idx[~flags], vals[:, ~flags]
    if flags.any():
        more_idx, more_vals = _flags(mod, out, K, p, idx[flags], vals[:, flags])
        fix_idx, fix_vals = np.concatenate([fix_idx, more_idx]), np.concatenate([fix_vals, more_vals], axis=1)
    if fix_idx.size:
        _numpy(out, p, r_m, fix_idx, fix_vals)

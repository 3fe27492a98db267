"""Where the model is backed by experiment: the distance of a collision to the nearest Table 1 box of its panel.

The paper's Discussion (3): "the error of each extrapolation grows with the
distance to the experimentally confirmed domains (i.e. the boxes in
Fig. 11)".  :func:`support` gives, for any collisions, the distance in dex to
the nearest experiment drawn on the panel of their collision type
(Sect. 4 paragraphs, ``configs/experiments.yaml``), and which experiment it
is.  How the distance is measured (docs/maps.md Sect. 9):

* in the (log10 v, log10 m_p) plane of Fig. 11 (m_p = projectile mass),
  Euclidean, one decade of either counting 1: the maps are log-log, the
  model's laws are power laws, so a decade is the natural step of an
  extrapolation; no weighting by the (arbitrary) axis ranges;
* to the true Table 1 ranges, not to the outlines as clipped to an axis
  (Exp 12's 3.5e-15 g row lies 2.5 dex below the 1e-12 g floor and is that
  far from a collision at 1e-12 g);
* a box is the closed rectangle [v_min, v_max] x [m_min, m_max]; a
  single-mass row (Exp 15) is a segment; Exp 18 is its polygon (as drawn,
  even-odd inside as D18); inside (or on) any of them the distance is 0;
* the nearest experiment wins, and on a tie (e.g. inside two boxes) the
  lower experiment number;
* a panel without boxes (cc, "Our knowledge ... is rather limited") has no
  support: experiment 0 and distance +inf (JSON: ``null``).

The experiment table is loaded on first use (never at import), so
``dustmap classify`` pays for it only when it reports a single collision.
No matplotlib here.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import NamedTuple, Sequence

import numpy as np

from ..model.collision_types import TYPES

__all__ = ["SupportBox", "Support", "support_boxes", "support", "support_record"]

_BLOCK = 1 << 16


@dataclass(frozen=True)
class SupportBox:
    """One experiment outline in (log10 v, log10 m), unclipped.

    Attributes
    ----------
    exp_id : int
    row : int or None
        Table 1 row (``None`` for a polygon).
    x0, x1, y0, y1 : float
        log10 of v_min, v_max, m_min, m_max (the polygon's bounding box).
    polygon : ndarray (k, 2) or None
        Vertices (log10 v, log10 m) of a polygon outline (Exp 18).
    """

    exp_id: int
    row: int | None
    x0: float
    x1: float
    y0: float
    y1: float
    polygon: np.ndarray | None = None


class Support(NamedTuple):
    """Result of :func:`support` (arrays of the broadcast input shape).

    Attributes
    ----------
    experiment : ndarray of int
        Number of the nearest experiment of the collision's panel; 0 if the
        panel has none.
    distance_dex : ndarray of float
        Distance to it in dex (0 inside a box; +inf if the panel has none).
    """

    experiment: np.ndarray
    distance_dex: np.ndarray


@functools.lru_cache(maxsize=1)
def _packaged_experiments() -> tuple:
    from .experiments import load_experiments

    return tuple(load_experiments())


def support_boxes(panel: str, experiments: Sequence | None = None) -> list[SupportBox]:
    """The outlines of the experiments drawn on ``panel``, in log10 coordinates, by experiment number.

    Parameters
    ----------
    experiments : sequence of Experiment, optional
        Default: the packaged Table 1 (:func:`dustmap.maps.experiments.load_experiments`).
    """
    from .experiments import experiments_for_panel

    exps = list(_packaged_experiments() if experiments is None else experiments)
    out = []
    for e in sorted(experiments_for_panel(panel, exps), key=lambda e: e.id):
        if e.polygon is not None:
            P = np.log10(np.asarray(e.polygon, dtype=float))
            out.append(SupportBox(e.id, None, float(P[:, 0].min()), float(P[:, 0].max()), float(P[:, 1].min()), float(P[:, 1].max()), P))
            continue
        for k, r in enumerate(e.rows):
            out.append(SupportBox(e.id, k, math.log10(r.v_min), math.log10(r.v_max), math.log10(r.m_min), math.log10(r.m_max)))
    return out


def _box_distance(b: SupportBox, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    if b.polygon is not None:
        from .planar import signed_distance

        out = np.empty(x.size)
        for i in range(0, x.size, _BLOCK):
            out[i : i + _BLOCK] = np.maximum(-signed_distance([b.polygon], x[i : i + _BLOCK], y[i : i + _BLOCK]), 0.0)
        return out
    dx = np.maximum(np.maximum(b.x0 - x, x - b.x1), 0.0)
    dy = np.maximum(np.maximum(b.y0 - y, y - b.y1), 0.0)
    return np.hypot(dx, dy)


def _panel_support(panel: str, x: np.ndarray, y: np.ndarray, experiments) -> tuple[np.ndarray, np.ndarray]:
    best = np.full(x.size, np.inf)
    which = np.zeros(x.size, dtype=np.int64)
    for b in support_boxes(panel, experiments):  # by experiment number: ties keep the lower one
        d = _box_distance(b, x, y)
        closer = d < best
        best = np.where(closer, d, best)
        which = np.where(closer, b.exp_id, which)
    return which, best


def _type_codes(ctype) -> np.ndarray:
    """Type names or integer codes as codes 0 .. 7; anything else is a ValueError (a code -1 would
    silently have been cC, TYPES[-1]; 1.5 would have been pc)."""
    a = np.asarray(ctype)
    if a.dtype.kind in "US":
        bad = sorted(t for t in set(a.ravel().tolist()) if t not in TYPES)  # (no np.unique: a lazy import)
        if bad:
            raise ValueError(f"support: unknown collision type {bad[0]!r} (allowed: {' '.join(TYPES)})")
        return np.vectorize(TYPES.index, otypes=[np.int64])(a) if a.size else np.zeros(a.shape, dtype=np.int64)
    if a.dtype.kind not in "iu" or (a.size and not (a.min() >= 0 and a.max() < len(TYPES))):
        raise ValueError(f"support: collision types must be names or integer codes 0 .. {len(TYPES) - 1} "
                         f"(Classification.ctype), got {a.dtype} {a.ravel()[:3].tolist()}")
    return a.astype(np.int64)


def support(ctype, mp, v, experiments: Sequence | None = None) -> Support:
    """Distance (dex) of collisions to the nearest experiment box of their panel, and its number.

    Parameters
    ----------
    ctype : str, int or array
        Collision type(s): a name (``"pC"``) or codes into :data:`dustmap.TYPES`
        (``Classification.ctype``); broadcasts with ``mp`` and ``v``.
    mp : float or array
        Projectile mass [g] (> 0).
    v : float or array
        Collision velocity [cm s^-1] (> 0).
    experiments : sequence of Experiment, optional
        Default: the packaged Table 1.

    Returns
    -------
    Support
        ``experiment`` (0: the panel has no box) and ``distance_dex`` (0
        inside a box, +inf without a box), see the module docstring.
    """
    codes, mp, v = np.broadcast_arrays(_type_codes(ctype), np.asarray(mp, dtype=float), np.asarray(v, dtype=float))
    if np.any(mp <= 0) or np.any(v <= 0) or not (np.all(np.isfinite(mp)) and np.all(np.isfinite(v))):
        raise ValueError("support: masses and velocities must be finite and > 0")
    x, y, c = np.log10(v).ravel(), np.log10(mp).ravel(), codes.ravel()
    exp = np.zeros(c.size, dtype=np.int64)
    dist = np.full(c.size, np.inf)
    for code in sorted(set(c.tolist())):  # (a set, not np.unique: no lazy numpy import on a one-collision call)
        sel = np.flatnonzero(c == code)
        exp[sel], dist[sel] = _panel_support(TYPES[int(code)], x[sel], y[sel], experiments)
    return Support(exp.reshape(codes.shape), dist.reshape(codes.shape))


def support_record(ctype: str, mp: float, v: float) -> dict:
    """The ``"support"`` entry of a single-collision JSON record (``null``s where the panel has no box)."""
    s = support(ctype, mp, v)
    exp, dist = int(s.experiment), float(s.distance_dex)
    if exp == 0:
        return {"panel": ctype, "experiment": None, "distance_dex": None}
    return {"panel": ctype, "experiment": exp, "distance_dex": dist}

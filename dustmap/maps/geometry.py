"""Geometry of a raster regime map: region boundaries (threshold lines) and label anchors.

:func:`panel_boundaries` finds where the region (label, alternative, growth
colour) changes between neighbouring pixels and chains those pixel edges into
polylines for drawing; :func:`region_labels` gives one text anchor per
connected region.  Pure numpy, no matplotlib.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.outcomes import GROWTH, LABELS
from .grid import PanelMap

__all__ = ["Boundaries", "Region", "panel_boundaries", "region_labels"]

@dataclass(frozen=True)
class Boundaries:
    """Threshold lines of a panel: where the region changes between neighbouring pixels.

    Attributes
    ----------
    vertical : ndarray, shape (k, 3)
        Exact pixel-edge segments at constant velocity: rows
        ``(v, m_lo, m_hi)``; the region changes between the pixel columns left
        and right of ``v`` for every mass in [m_lo, m_hi].  Collinear pieces
        are merged, so a threshold at constant velocity is one segment.
    horizontal : ndarray, shape (k, 3)
        Exact pixel-edge segments at constant mass: rows ``(m, v_lo, v_hi)``.
    polylines : tuple of ndarray
        The same boundaries chained into lines, each an (k, 2) array of
        ``(v, m)`` points, for drawing.  A pixel staircase is replaced by the
        midpoints of its steps (each midpoint lies exactly halfway between a
        pixel of either region), so a sloped threshold is drawn straight;
        ends (at junctions and the axes edges) are kept exactly; collinear
        points are dropped.
    """

    vertical: np.ndarray
    horizontal: np.ndarray
    polylines: tuple = ()

    def __len__(self) -> int:
        return len(self.vertical) + len(self.horizontal)


def _runs(change: np.ndarray):
    """Maximal runs of True along axis 0 of a 2-D bool array.

    Returns (column, start, stop) arrays, stop exclusive.
    """
    pad = np.zeros((1, change.shape[1]), dtype=bool)
    c = np.concatenate([pad, change, pad], axis=0).astype(np.int8)
    d = np.diff(c, axis=0)
    # transpose so np.nonzero walks column by column: starts and stops pair up
    s_col, s_row = np.nonzero(d.T == 1)
    _, e_row = np.nonzero(d.T == -1)
    return s_col, s_row, e_row


def _chain(a: list[int], b: list[int]) -> list[tuple[list[int], bool]]:
    """Chain unit edges (vertex ids a[e]-b[e]) into paths between junctions.

    Returns (vertex ids, closed) per path.  Vertices of degree != 2 (line
    ends, junctions of three or four regions) end a path.
    """
    adj: dict[int, list[int]] = {}
    for e, (x, y) in enumerate(zip(a, b)):
        adj.setdefault(x, []).append(e)
        adj.setdefault(y, []).append(e)
    used = bytearray(len(a))

    def walk(start: int, e: int) -> list[int]:
        path = [start]
        v = start
        while True:
            used[e] = 1
            v = b[e] if a[e] == v else a[e]
            path.append(v)
            nbrs = adj[v]
            if len(nbrs) != 2:
                return path
            e = nbrs[1] if nbrs[0] == e else nbrs[0]
            if used[e]:
                return path

    paths = []
    for v, es in adj.items():
        if len(es) != 2:
            for e in es:
                if not used[e]:
                    paths.append((walk(v, e), False))
    for e in range(len(a)):
        if not used[e]:
            paths.append((walk(a[e], e), True))
    return paths


def _smooth(points: np.ndarray, closed: bool) -> np.ndarray:
    """Step midpoints of a staircase path (ends kept), collinear points dropped.

    ``points`` are in doubled lattice units (integers), so collinearity is exact.
    """
    mids = (points[:-1] + points[1:]) // 2
    if closed:
        pts = np.concatenate([mids, mids[:1]])
    else:
        pts = np.concatenate([points[:1], mids, points[-1:]])
    if len(pts) > 2:
        d1 = pts[1:-1] - pts[:-2]
        d2 = pts[2:] - pts[1:-1]
        keep = (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) != 0
        pts = np.concatenate([pts[:1], pts[1:-1][keep], pts[-1:]])
    return pts


def panel_boundaries(pm: PanelMap) -> Boundaries:
    """Where the region (label, alternative, growth) changes between neighbouring pixels.

    Each boundary runs along pixel edges, within half a pixel of the exact
    threshold; see :class:`Boundaries`.
    """
    key = pm.region_key()
    me, ve = pm.mass_edges, pm.velocity_edges
    n_m, n_v = key.shape
    ch_v = key[:, 1:] != key[:, :-1]  # between columns j and j+1 of row i
    ch_h = key[1:, :] != key[:-1, :]  # between rows i and i+1 of column j
    col, r0, r1 = _runs(ch_v)
    vertical = np.column_stack([ve[col + 1], me[r0], me[r1]]) if col.size else np.empty((0, 3))
    row, c0, c1 = _runs(ch_h.T)
    horizontal = np.column_stack([me[row + 1], ve[c0], ve[c1]]) if row.size else np.empty((0, 3))

    # unit edges on the (n_m + 1) x (n_v + 1) vertex lattice, id = r (n_v + 1) + c
    w = n_v + 1
    vi, vj = np.nonzero(ch_v)
    hi, hj = np.nonzero(ch_h)
    a = np.concatenate([vi * w + vj + 1, (hi + 1) * w + hj]).tolist()
    b = np.concatenate([(vi + 1) * w + vj + 1, (hi + 1) * w + hj + 1]).tolist()
    lm = np.log10(me[[0, -1]])
    lv = np.log10(ve[[0, -1]])
    polylines = []
    for ids, closed in _chain(a, b):
        ids = np.asarray(ids)
        pts = np.column_stack([ids % w, ids // w]) * 2  # (column, row) doubled
        sm = _smooth(pts, closed) / 2.0
        v = 10.0 ** (lv[0] + sm[:, 0] * (lv[1] - lv[0]) / n_v)
        m = 10.0 ** (lm[0] + sm[:, 1] * (lm[1] - lm[0]) / n_m)
        polylines.append(np.column_stack([v, m]))
    return Boundaries(vertical=vertical, horizontal=horizontal, polylines=tuple(polylines))


# --------------------------------------------------------------------------
# region labels
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class Region:
    """One connected region of a panel and the point to write its label at.

    Attributes
    ----------
    label, alt : str or None
        Outcome name and alternative (``None`` where certain).
    growth : str
        ``green``, ``yellow`` or ``red``.
    text : str
        What to write: ``"S2"``, or ``"S2/B2"`` in a striped region.
    v, m : float
        Anchor [cm s^-1], [g]: the region's most interior point.
    x, y : float
        The same point in axes fractions (0..1).
    depth : float
        Distance from the anchor to the region's border (or the axes edge), as
        a fraction of the axes size (Chebyshev distance).
    area : float
        Fraction of the panel the region covers.
    """

    label: str
    alt: str | None
    growth: str
    text: str
    v: float
    m: float
    x: float
    y: float
    depth: float
    area: float


def _components(key: np.ndarray) -> np.ndarray:
    """4-connected components of equal ``key``: int32 ids (pure numpy, no scipy).

    Min-label propagation with pointer jumping until stable.
    """
    n_r, n_c = key.shape
    ids = np.arange(n_r * n_c, dtype=np.int32).reshape(n_r, n_c)
    same_r = key[:, 1:] == key[:, :-1]
    same_d = key[1:, :] == key[:-1, :]
    while True:
        new = ids.copy()
        np.minimum(new[:, 1:], np.where(same_r, ids[:, :-1], new[:, 1:]), out=new[:, 1:])
        np.minimum(new[:, :-1], np.where(same_r, ids[:, 1:], new[:, :-1]), out=new[:, :-1])
        np.minimum(new[1:, :], np.where(same_d, ids[:-1, :], new[1:, :]), out=new[1:, :])
        np.minimum(new[:-1, :], np.where(same_d, ids[1:, :], new[:-1, :]), out=new[:-1, :])
        flat = new.ravel()
        flat = flat[flat]  # pointer jumping: follow the id to its current root
        new = flat.reshape(n_r, n_c)
        if np.array_equal(new, ids):
            return ids
        ids = new


def _depth(key: np.ndarray) -> np.ndarray:
    """Chebyshev distance (in pixels) to the nearest pixel of another region or the grid edge.

    0 on a region's border; computed by repeated 8-neighbour erosion.
    """
    n_r, n_c = key.shape
    shifts = [(di, dj) for di in (0, 1, 2) for dj in (0, 1, 2) if (di, dj) != (1, 1)]
    pad = np.pad(key, 1, mode="constant", constant_values=-1)  # keys are >= 1
    alive = np.ones(key.shape, dtype=bool)
    for di, dj in shifts:
        alive &= pad[di : di + n_r, dj : dj + n_c] == key
    depth = np.zeros(key.shape, dtype=np.int32)
    while alive.any():
        depth += alive
        a = np.pad(alive, 1)
        nxt = alive.copy()
        for di, dj in shifts:
            nxt &= a[di : di + n_r, dj : dj + n_c]
        alive = nxt
    return depth


def region_labels(pm: PanelMap, max_pixels: int = 240, min_area: float = 0.0) -> list[Region]:
    """One text anchor per connected region, at its most interior point.

    The region grid is subsampled to at most ``max_pixels`` per axis (the
    anchors only need to be readable, not exact); the anchor is the pixel of
    largest Chebyshev distance to the region's border, ties broken by the
    pixel nearest to the region's centroid.  Regions covering less than
    ``min_area`` of the panel are left out.

    Returns
    -------
    list of Region
        Sorted by decreasing area.
    """
    key_full = pm.region_key()
    n_m, n_v = key_full.shape
    si = max(1, math.ceil(n_m / max_pixels))
    sj = max(1, math.ceil(n_v / max_pixels))
    ii = np.arange(si // 2, n_m, si)
    jj = np.arange(sj // 2, n_v, sj)
    key = key_full[np.ix_(ii, jj)]
    comp = _components(key)
    depth = _depth(key)
    nr, nc = key.shape
    yy, xx = np.mgrid[0:nr, 0:nc]
    out = []
    roots, counts = np.unique(comp, return_counts=True)
    for root, count in zip(roots, counts):
        area = count / key.size
        if area < min_area:
            continue
        sel = comp == root
        d = np.where(sel, depth, -1)
        best = d.max()
        cand = np.argwhere(d == best)
        cy, cx = yy[sel].mean(), xx[sel].mean()
        k = np.argmin((cand[:, 0] - cy) ** 2 + (cand[:, 1] - cx) ** 2)
        r, c = cand[k]
        i, j = ii[r], jj[c]
        lab = int(pm.label[i, j])
        alt = int(pm.alt[i, j])
        name = LABELS[lab]
        alt_name = LABELS[alt] if alt >= 0 else None
        text = name if alt_name is None else f"{name}/{alt_name}"
        out.append(
            Region(
                label=name,
                alt=alt_name,
                growth=GROWTH[int(pm.growth[i, j])],
                text=text,
                v=float(pm.velocity[j]),
                m=float(pm.mass[i]),
                x=(j + 0.5) / n_v,
                y=(i + 0.5) / n_m,
                depth=float(best) / max(nr, nc),
                area=float(area),
            )
        )
    out.sort(key=lambda r: -r.area)
    return out

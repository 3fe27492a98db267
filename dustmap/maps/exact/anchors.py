"""Label anchors: the centre of the largest circle inside a polygon (pole of inaccessibility).

Computed in axes fractions (both axes 0..1), so that "largest" means
"largest on the drawn panel".  A convex polygon without holes is solved
exactly (:func:`chebyshev_convex`: every optimum touches three edges, or two
parallel ones); anything else by a vectorized branch-and-bound over square
cells (the polylabel algorithm of Mapbox), to a precision of 1e-3 of the axes.
"""

from __future__ import annotations

import math

import numpy as np

from ..planar import RingEdges, next_points

__all__ = ["polylabel", "polylabel_search", "chebyshev_convex"]


def _signed_area(P) -> float:
    x, y = P[:, 0], P[:, 1]
    Q = next_points(P)
    return 0.5 * float(np.dot(x, Q[:, 1]) - np.dot(Q[:, 0], y))


def _convex(ring) -> bool:
    """True if a counter-clockwise ring is convex (within rounding)."""
    pts = ring.tolist()
    n = len(pts)
    scale = max(max(abs(bx - ax), abs(by - ay)) for (ax, ay), (bx, by) in zip(pts, pts[1:] + pts[:1]))
    tol = -1e-12 * scale * scale
    for q in range(n):
        (ax, ay), (bx, by), (cx, cy) = pts[q - 1], pts[q], pts[(q + 1) % n]
        if (bx - ax) * (cy - by) - (by - ay) * (cx - bx) < tol:
            return False
    return True


def _edge_lines(pts):
    """Inward unit normals and offsets (n . p = c) of a counter-clockwise ring's edges."""
    lines = []
    for (ax, ay), (bx, by) in zip(pts, pts[1:] + pts[:1]):
        dx, dy = bx - ax, by - ay
        L = math.hypot(dx, dy)
        if L > 0:
            nx, ny = -dy / L, dx / L
            lines.append((nx, ny, nx * ax + ny * ay))
    return lines


def chebyshev_convex(ring):
    """Largest inscribed circle of a convex counter-clockwise ring, exactly.

    All triples of edge lines n.p - r = c are solved for the point at equal
    distance r from the three; the feasible solution of largest r wins; when
    several tie (a band of optimal centres, e.g. in a rectangle) their mean is
    taken, which lies in the band.  Pure Python: the rings have a handful of edges.

    Returns
    -------
    (x, y), r
    """
    pts = ring.tolist()
    lines = _edge_lines(pts)
    centre = (sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts))
    best, cands = -1.0, []
    n = len(lines)
    for i in range(n):
        nxi, nyi, ci = lines[i]
        for j in range(i + 1, n):
            a1, b1, r1 = nxi - lines[j][0], nyi - lines[j][1], ci - lines[j][2]
            for k in range(j + 1, n):
                a2, b2, r2 = nxi - lines[k][0], nyi - lines[k][1], ci - lines[k][2]
                det = a1 * b2 - a2 * b1
                if abs(det) <= 1e-12:
                    continue
                px, py = (r1 * b2 - r2 * b1) / det, (a1 * r2 - a2 * r1) / det
                r = nxi * px + nyi * py - ci
                if r < 0 or r < best - 1e-9:
                    continue
                if all(nx * px + ny * py - c >= r - 1e-10 for nx, ny, c in lines):
                    cands.append((r, px, py))
                    best = max(best, r)
    cands = [c for c in cands if c[0] >= best - 1e-9]
    if not cands:
        return centre, 0.0
    return (sum(c[1] for c in cands) / len(cands), sum(c[2] for c in cands) / len(cands)), best


def polylabel(rings, precision: float = 1e-3, max_cells: int = 256):
    """Label anchor of a polygon: exact for a small convex ring, else :func:`polylabel_search`.

    Parameters
    ----------
    rings : list of ndarray (k, 2)
        Exterior (counter-clockwise) then holes (not closed).

    Returns
    -------
    (x, y), distance
    """
    rings = [np.asarray(r, dtype=float) for r in rings]
    if len(rings) == 1 and len(rings[0]) <= 12 and _signed_area(rings[0]) > 0 and _convex(rings[0]):
        return chebyshev_convex(rings[0])
    return polylabel_search(rings, precision, max_cells)


def _centroid(ex):
    ar = _signed_area(ex)
    if ar == 0:
        return float(ex[0, 0]), float(ex[0, 1])
    xx, yy = ex[:, 0], ex[:, 1]
    nx, ny = next_points(xx), next_points(yy)
    cr = xx * ny - nx * yy
    return float(np.sum((xx + nx) * cr) / (6 * ar)), float(np.sum((yy + ny) * cr) / (6 * ar))


def polylabel_search(rings, precision: float = 1e-3, max_cells: int = 256):
    """Pole of inaccessibility of a polygon with holes (Mapbox polylabel, batched per level).

    Square cells covering the exterior's bounding box are refined level by
    level; a cell is kept while its centre's distance plus its half diagonal
    could beat the best distance by more than ``precision``; at most
    ``max_cells`` of the most promising cells are kept per level.

    Returns
    -------
    (x, y), distance
        The point and its distance to the polygon's border.
    """
    P = [np.asarray(r, dtype=float) for r in rings]
    edges = RingEdges(P)
    (x0, y0), (x1, y1) = P[0].min(axis=0), P[0].max(axis=0)
    w, h = x1 - x0, y1 - y0
    if max(w, h) <= 0:
        return (float(x0), float(y0)), 0.0
    half = max(w, h) / 32
    gx = x0 + half + 2 * half * np.arange(math.ceil(w / (2 * half)) or 1)
    gy = y0 + half + 2 * half * np.arange(math.ceil(h / (2 * half)) or 1)
    cx, cy = [a.ravel() for a in np.meshgrid(gx, gy)]
    best = _centroid(P[0])
    best_d = float(edges.signed_distance(np.array([best[0]]), np.array([best[1]]))[0])
    off = np.array([[-1, -1], [1, -1], [-1, 1], [1, 1]], dtype=float)
    while cx.size:
        d = edges.signed_distance(cx, cy)
        i = int(np.argmax(d))
        if d[i] > best_d:
            best_d, best = float(d[i]), (float(cx[i]), float(cy[i]))
        potential = d + half * math.sqrt(2.0)
        keep = potential > best_d + precision
        if not np.any(keep):
            break
        cx, cy, potential = cx[keep], cy[keep], potential[keep]
        if cx.size > max_cells:
            o = np.argpartition(-potential, max_cells)[:max_cells]
            cx, cy = cx[o], cy[o]
        half /= 2
        cx = (cx[:, None] + half * off[:, 0]).ravel()
        cy = (cy[:, None] + half * off[:, 1]).ravel()
    return best, best_d

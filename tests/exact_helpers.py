"""Helpers of the exact-geometry tests: keys at points, boundary segments, distances to them."""

from __future__ import annotations

import numpy as np

from dustmap.maps.exact import PanelFrame, PanelGeometry


def key_at(g: PanelGeometry, x, y) -> np.ndarray:
    """The library's region key at log10 v = x, log10 m = y, on the maps' inputs (D2)."""
    return PanelFrame.of(g).keys_log(x, y)


def boundary_segments_px(g: PanelGeometry, n: int) -> np.ndarray:
    """All boundary segments in pixel units of an n x n grid: rows (x0, y0, x1, y1)."""
    x0, x1, y0, y1 = g.log_extent
    segs = []
    for b in g.boundaries:
        L = np.log10(b.points)
        pts = np.column_stack([(L[:, 0] - x0) / (x1 - x0) * n, (L[:, 1] - y0) / (y1 - y0) * n])
        if b.closed:
            pts = np.vstack([pts, pts[:1]])
        segs.append(np.column_stack([pts[:-1], pts[1:]]))
    return np.concatenate(segs) if segs else np.empty((0, 4))


def distance_to_segments(px, py, segs, block: int = 4096) -> np.ndarray:
    """Distance of points to the nearest segment (same units)."""
    out = np.empty(np.size(px))
    ax, ay, bx, by = (segs[:, i][None, :] for i in range(4))
    dx, dy = bx - ax, by - ay
    L2 = np.where(dx * dx + dy * dy > 0, dx * dx + dy * dy, 1.0)
    px, py = np.ravel(px), np.ravel(py)
    for i in range(0, px.size, block):
        qx, qy = px[i : i + block, None], py[i : i + block, None]
        t = np.clip(((qx - ax) * dx + (qy - ay) * dy) / L2, 0, 1)
        out[i : i + block] = np.sqrt(np.min((ax + t * dx - qx) ** 2 + (ay + t * dy - qy) ** 2, axis=1))
    return out


def mismatch_distance(g: PanelGeometry, codes: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """Distances (in pixels) from every pixel centre where ``codes != expected`` to the nearest boundary."""
    n = codes.shape[0]
    bad = np.argwhere(codes != expected)
    if not bad.size:
        return np.zeros(0)
    return distance_to_segments(bad[:, 1] + 0.5, bad[:, 0] + 0.5, boundary_segments_px(g, n))

"""Distances to polygons in a plane: the signed distance of points to the border of a polygon with holes.

A leaf module (numpy only), shared by the label anchors of the exact
geometry (:mod:`dustmap.maps.exact.anchors`) and the experiment support
(:mod:`dustmap.maps.support`).  Inside uses the even-odd rule, which is also
how the model decides "inside the Exp 18 polygon" (D18).
"""

from __future__ import annotations

import numpy as np

__all__ = ["RingEdges", "signed_distance", "next_points"]


def next_points(ring: np.ndarray) -> np.ndarray:
    """The ring's points shifted by one (each point's successor; ``np.roll(ring, -1, axis=0)``, cheaper)."""
    return np.concatenate((ring[1:], ring[:1]))


class RingEdges:
    """The edges of some rings, with what the signed distance needs per edge."""

    def __init__(self, rings):
        A = np.concatenate(rings)
        B = np.concatenate([next_points(r) for r in rings])
        self.ax, self.ay = A[:, 0], A[:, 1]
        self.dx, self.dy = B[:, 0] - A[:, 0], B[:, 1] - A[:, 1]
        L2 = self.dx * self.dx + self.dy * self.dy
        self.inv = np.where(L2 > 0, 1.0 / np.where(L2 > 0, L2, 1.0), 0.0)
        self.ylo = np.minimum(A[:, 1], B[:, 1])
        self.yhi = np.maximum(A[:, 1], B[:, 1])
        self.slope = np.where(self.dy != 0, self.dx / np.where(self.dy != 0, self.dy, 1.0), 0.0)

    def signed_distance(self, px, py):
        """Distance of points to the edges, positive inside (even-odd rule)."""
        rx = px[:, None] - self.ax
        ry = py[:, None] - self.ay
        t = np.clip((rx * self.dx + ry * self.dy) * self.inv, 0.0, 1.0)
        qx = rx - t * self.dx
        qy = ry - t * self.dy
        d = np.sqrt(np.min(qx * qx + qy * qy, axis=1))
        span = (py[:, None] >= self.ylo) & (py[:, None] < self.yhi)
        inside = (np.count_nonzero(span & (ry * self.slope > rx), axis=1) & 1).astype(bool)
        return np.where(inside, d, -d)


def signed_distance(rings, px, py) -> np.ndarray:
    """Distance of points (px, py) to the border of a polygon given by its rings; positive inside."""
    edges = RingEdges([np.asarray(r, dtype=float) for r in rings])
    return edges.signed_distance(np.atleast_1d(np.asarray(px, float)), np.atleast_1d(np.asarray(py, float)))

"""The Exp 18 polygon of the pC panel (Sect. 2.2.2, Fig. 11; decision D18).

Its vertices (``exp18_polygon_v``, ``exp18_polygon_m``) are joined by
straight lines in the (log10 v, log10 m) plane; "inside" is decided by the
even-odd rule on a ray towards higher velocity.  The crossing of each edge
with a mass line depends on the mass only (:func:`exp18_edge_crossings`), the
count on the velocity (:func:`exp18_count`), so a map row or a prepared pair
(:class:`dustmap.Pairs`) computes the first part once.  Works on arrays and on
Python floats alike (bit-identical, :mod:`dustmap.model.xmath`).
"""

from __future__ import annotations

import numpy as np

from . import xmath as xm
from .params import Params

__all__ = ["exp18_vertices", "exp18_edges", "exp18_edge_crossings", "exp18_count", "exp18_polygon_crossings"]

_VERTEX_CACHE: dict[int, tuple] = {}


def exp18_vertices(p: Params) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """log10 of the Exp 18 polygon vertices (velocities, masses), computed once per parameter set."""
    hit = _VERTEX_CACHE.get(id(p))
    if hit is not None and hit[0] is p:
        return hit[1]
    xs = tuple(np.log10(np.asarray(p.exp18_polygon_v, dtype=float)).tolist())
    ys = tuple(np.log10(np.asarray(p.exp18_polygon_m, dtype=float)).tolist())
    if len(_VERTEX_CACHE) > 64:
        _VERTEX_CACHE.clear()
    _VERTEX_CACHE[id(p)] = (p, (xs, ys))
    return xs, ys


def exp18_edges(p: Params) -> tuple[tuple[float, float, float, float, float], ...]:
    """The non-horizontal Exp 18 polygon edges as (x1, y1, y2, x2 - x1, y2 - y1) in (log10 v, log10 m),
    from :func:`exp18_vertices`; computed once per parameter set (horizontal edges never satisfy the
    half-open rule of :func:`exp18_edge_crossings`)."""
    hit = _EDGE_CACHE.get(id(p))
    if hit is not None and hit[0] is p:
        return hit[1]
    xs, ys = exp18_vertices(p)
    n = len(xs)
    edges = tuple((xs[i], ys[i], ys[(i + 1) % n], xs[(i + 1) % n] - xs[i], ys[(i + 1) % n] - ys[i]) for i in range(n) if ys[i] != ys[(i + 1) % n])
    if len(_EDGE_CACHE) > 64:
        _EDGE_CACHE.clear()
    _EDGE_CACHE[id(p)] = (p, edges)
    return edges


_EDGE_CACHE: dict[int, tuple] = {}


def exp18_edge_crossings(log_m, p: Params) -> list[tuple]:
    """Where each non-horizontal Exp 18 polygon edge crosses the mass line log10 m (mass only).

    Returns ``[(spans, x_cross), ...]``: ``spans`` is True where the edge
    spans ``log_m`` (half-open rule on the mass coordinate), ``x_cross`` the
    edge's log10 v at that mass, x1 + (log m - y1) (x2 - x1) / (y2 - y1).  The
    vertices are joined by straight lines in (log10 v, log10 m) (D18).
    """
    # loop over the polygon's edges, not over collisions
    return [((y1 > log_m) != (y2 > log_m), x1 + (log_m - y1) * dx / dy) for x1, y1, y2, dx, dy in exp18_edges(p)]


def exp18_count(edges: list[tuple], log_v):
    """Number of the edges of :func:`exp18_edge_crossings` that a ray from log10 v towards higher v crosses."""
    if type(log_v) is float:
        return sum(1 for spans, x_cross in edges if spans and x_cross > log_v)
    shape = np.broadcast_shapes(np.shape(log_v), *(np.shape(s) for s, _ in edges))
    count = np.zeros(shape, dtype=np.int8)
    for spans, x_cross in edges:
        count += spans & (x_cross > log_v)
    return count


def exp18_polygon_crossings(log_m, log_v, p: Params):
    """Number of Exp 18 polygon edges crossed by a ray from (v, m) towards higher v.

    The polygon's vertices (``exp18_polygon_v``, ``exp18_polygon_m``) are
    joined by straight lines in (log10 v, log10 m).  Odd count: inside; even
    and > 0: below the polygon (it lies at higher velocity); 0: above or
    beside it.  Edges use the half-open rule on the mass coordinate, so a
    point on a horizontal edge or vertex is counted consistently.
    ``log_m`` and ``log_v`` broadcast; the per-edge crossing velocity depends
    on mass only (:func:`exp18_edge_crossings`), so a (n_m, 1) x (1, n_v)
    grid costs one comparison per edge and pixel.
    """
    return exp18_count(exp18_edge_crossings(xm.asarray(log_m), p), xm.asarray(log_v))

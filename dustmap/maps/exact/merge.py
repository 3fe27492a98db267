"""From classified trapezoids to regions (polygons with holes), boundaries and axes pieces.

* Each trapezoid contributes its counter-clockwise edges as unit edges
  between consecutive vertices of a slab line (horizontal edges are split at
  every vertex of their line: T-junctions).
* A directed edge whose reverse belongs to a trapezoid of the same key
  cancels; what is left is traced into rings per key (at a pinch vertex the
  smallest clockwise turn keeps touching pieces apart).  Collinear vertices
  are dropped; positive-area rings are exteriors, negative-area rings holes,
  each hole assigned to the innermost exterior that contains it.
* Edges between two keys are chained into :class:`Boundary` polylines,
  breaking at junctions; each keeps the names of the curves it lies on.
  Edges without a reverse are the axes edges (:class:`FramePiece`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..planar import next_points
from .shapes import Boundary, FramePiece, GeometryError, Polygon, RegionGeometry

__all__ = ["EdgeSet", "directed_edges", "region_rings", "assemble_region", "chain_boundaries", "frame_pieces"]


@dataclass(frozen=True)
class EdgeSet:
    """The unit edges of all trapezoids, sorted into region rings, boundaries and axes edges.

    Attributes
    ----------
    region_edges : dict
        key code -> list of directed (u, w) vertex-id edges with the region on the left.
    boundary : list of (u, w, left code, right code)
    frame : list of (u, w, code)
    names : dict
        (min(u, w), max(u, w)) -> names of the curves a boundary edge lies on.
    """

    region_edges: dict
    boundary: list
    frame: list
    names: dict


def _runs(faces, n):
    """Face id and index within the run for runs of length n per face."""
    tot = int(n.sum())
    return np.repeat(faces, n), np.arange(tot) - np.repeat(np.cumsum(n) - n, n)


def directed_edges(tz, vt, bp, cv) -> EdgeSet:
    """Every trapezoid's boundary as counter-clockwise unit edges, matched with their reverses."""
    tk, T = tz.slab, len(tz)
    jl0, jr0 = vt.J[tz.left, tk], vt.J[tz.right, tk]
    jl1, jr1 = vt.J[tz.left, tk + 1], vt.J[tz.right, tk + 1]
    ob, ot = vt.offset[tk], vt.offset[tk + 1]
    faces = np.arange(T)
    fb, sb = _runs(faces, jr0 - jl0)
    ub = np.repeat(ob + jl0, jr0 - jl0) + sb
    ft, st = _runs(faces, jr1 - jl1)
    ut = np.repeat(ot + jr1, jr1 - jl1) - st
    U = np.concatenate([ub, ob + jr0, ut, ot + jl1])
    W = np.concatenate([ub + 1, ot + jr1, ut - 1, ob + jl0])
    F = np.concatenate([fb, faces, ft, faces])
    side = np.concatenate([np.zeros(fb.size, np.int8), np.ones(T, np.int8), np.full(ft.size, 2, np.int8), np.full(T, 3, np.int8)])
    nv = vt.x.size
    fwd = U * nv + W
    srt = np.argsort(fwd)
    fs = fwd[srt]
    if np.any(fs[1:] == fs[:-1]):  # pragma: no cover - overlapping trapezoids
        raise GeometryError(f"{cv.frame.panel}: overlapping trapezoids")
    pos = np.minimum(np.searchsorted(fs, W * nv + U), fs.size - 1)
    has = fs[pos] == W * nv + U
    other = np.where(has, F[srt[pos]], -1)
    cf = tz.code[F].astype(np.int64)
    co = np.where(has, tz.code[other], -1).astype(np.int64)
    keep = np.flatnonzero(~has | (co != cf))
    keep = keep[np.argsort(cf[keep], kind="stable")]
    ck = cf[keep]
    cut = np.flatnonzero(np.r_[True, ck[1:] != ck[:-1], True])
    Ul, Wl = U[keep].tolist(), W[keep].tolist()
    region_edges = {int(ck[i0]): list(zip(Ul[i0:i1], Wl[i0:i1])) for i0, i1 in zip(cut[:-1], cut[1:])}
    frame = list(zip(U[~has].tolist(), W[~has].tolist(), cf[~has].tolist()))
    bsel = np.flatnonzero(has & (cf < co))
    boundary = list(zip(U[bsel].tolist(), W[bsel].tolist(), cf[bsel].tolist(), co[bsel].tolist()))
    names = _edge_names(bsel, U, W, F, side, tz, vt, bp, cv)
    return EdgeSet(region_edges, boundary, frame, names)


def _edge_names(bsel, U, W, F, side, tz, vt, bp, cv) -> dict:
    """Names of the curves each boundary edge lies on (a mass line, or the curves of a trapezoid side)."""
    K = bp.y.size - 1
    out: dict = {}
    cache: dict = {}
    J = vt.J.tolist()
    Fl, sl, tkl, trl, tll = F.tolist(), side.tolist(), tz.slab.tolist(), tz.right.tolist(), tz.left.tolist()
    for e, u, w in zip(bsel.tolist(), U[bsel].tolist(), W[bsel].tolist()):
        t = Fl[e]
        k, sd = tkl[t], sl[e]
        if sd in (0, 2):  # bottom or top: a horizontal line
            line = k if sd == 0 else k + 1
            names = bp.horizontal[line] or (("m_min",) if line == 0 else ("m_max",) if line == K else ())
        else:
            c0 = trl[t] if sd == 1 else tll[t]
            key = (k, J[c0][k], J[c0][k + 1])
            names = cache.get(key)
            if names is None:
                names = cache[key] = tuple(
                    cv.names[c] for c in vt.order[k].tolist() if J[c][k] == key[1] and J[c][k + 1] == key[2]
                )
        out[(min(u, w), max(u, w))] = names
    return out


# --------------------------------------------------------------------------
# rings
# --------------------------------------------------------------------------
def _next_edge(xy, u, w, cands):
    """The outgoing edge w -> z (z in cands) with the smallest clockwise turn from w -> u."""
    a0 = math.atan2(xy[u][1] - xy[w][1], xy[u][0] - xy[w][0])
    best, bz = None, None
    for z in cands:
        ang = (a0 - math.atan2(xy[z][1] - xy[w][1], xy[z][0] - xy[w][0])) % (2 * math.pi) or 2 * math.pi
        if best is None or ang < best:
            best, bz = ang, z
    return bz


def region_rings(edges, xy) -> list[list[int]]:
    """Closed rings (lists of vertex ids) from directed edges with the region on the left."""
    out: dict = {}
    for u, w in edges:
        out.setdefault(u, []).append(w)
    rings = []
    for u0 in list(out):
        while out[u0]:
            w0 = out[u0].pop()
            ring = [u0]
            u, w = u0, w0
            while True:
                lst = out.get(w)
                if w == u0 and (not lst or _next_edge(xy, u, w, lst + [w0]) == w0):
                    break
                if not lst:  # pragma: no cover - an open chain: a bug upstream
                    raise GeometryError("a region boundary is not closed")
                ring.append(w)
                if len(lst) == 1:
                    z = lst.pop()
                else:
                    z = _next_edge(xy, u, w, lst)
                    lst.remove(z)
                u, w = w, z
            rings.append(ring)
    return rings


def _straight(a, b, c) -> bool:
    """True if b lies on the straight way from a to c (or repeats a point)."""
    d1x, d1y = b[0] - a[0], b[1] - a[1]
    if d1x == 0 and d1y == 0:
        return True
    d2x, d2y = c[0] - b[0], c[1] - b[1]
    cross = d1x * d2y - d1y * d2x
    return abs(cross) <= 1e-12 * math.hypot(d1x, d1y) * math.hypot(d2x, d2y) and d1x * d2x + d1y * d2y >= 0


def simplify(pts: list, closed: bool = True) -> list:
    """Drop collinear points (in log-log) and repeats; the ends of an open line are kept."""
    if len(pts) < 3:
        return pts
    st = [pts[0]]
    for c in pts[1:]:
        while len(st) >= 2 and _straight(st[-2], st[-1], c):
            st.pop()
        if c != st[-1]:
            st.append(c)
    if closed:  # the seam between the last and the first point
        while len(st) >= 3 and _straight(st[-2], st[-1], st[0]):
            st.pop()
        while len(st) >= 3 and _straight(st[-1], st[0], st[1]):
            st.pop(0)
    return st


def ring_area(pts) -> float:
    """Signed (shoelace) area of a ring of (x, y) points; positive counter-clockwise."""
    a = 0.0
    px, py = pts[-1]
    for x, y in pts:
        a += px * y - x * py
        px, py = x, y
    return 0.5 * a


def _point_in_ring(pt, ring) -> bool:
    x, y = pt
    P = np.asarray(ring)
    x1, y1 = P[:, 0], P[:, 1]
    x2, y2 = next_points(x1), next_points(y1)
    span = (y1 > y) != (y2 > y)
    xc = x1[span] + (y - y1[span]) * (x2[span] - x1[span]) / (y2[span] - y1[span])
    return bool(np.count_nonzero(xc > x) % 2)


def assemble_region(key, rings, xy, extent, probability) -> RegionGeometry:
    """Simplify the rings of one key and sort them into exteriors and holes."""
    x0, x1, y0, y1 = extent
    total = (x1 - x0) * (y1 - y0)
    polys = [(P, ring_area(P)) for P in (simplify([xy[i] for i in r], True) for r in rings) if len(P) >= 3]
    exteriors = sorted([pa for pa in polys if pa[1] > 0], key=lambda pa: pa[1])  # innermost first
    holes: dict = {i: [] for i in range(len(exteriors))}
    for H, _ in (pa for pa in polys if pa[1] < 0):
        (hx0, hy0), (hx1, hy1) = H[0], H[1]
        L = math.hypot(hx1 - hx0, hy1 - hy0)
        inner = (0.5 * (hx0 + hx1) + 1e-9 * (hy1 - hy0) / L, 0.5 * (hy0 + hy1) - 1e-9 * (hx1 - hx0) / L)
        owner = next((i for i, (P, _) in enumerate(exteriors) if _point_in_ring(inner, P)), None)
        if owner is None:  # pragma: no cover
            raise GeometryError("a hole lies in no exterior ring")
        holes[owner].append(H)
    out = []
    for i, (P, A) in enumerate(exteriors):
        area = (A + sum(ring_area(H) for H in holes[i])) / total
        out.append(Polygon(10.0 ** np.asarray(P), tuple(10.0 ** np.asarray(H) for H in holes[i]), float(area), extent))
    out.sort(key=lambda pg: -pg.area)
    return RegionGeometry(key, tuple(out), probability)


# --------------------------------------------------------------------------
# boundaries and axes pieces
# --------------------------------------------------------------------------
def _walk(e, bnd, deg, nxt, used, names):
    """Follow boundary edges of the same (left, right) pair from edge e through degree-2 vertices."""
    u, w, cl, cr = bnd[e]
    path = [u, w]
    curves = list(names[(min(u, w), max(u, w))])
    used[e] = True
    while deg.get(w, 0) == 2:
        cand = [f for f in nxt.get((w, cl, cr), []) if not used[f]]
        if len(cand) != 1:
            break
        used[cand[0]] = True
        u, w = bnd[cand[0]][0], bnd[cand[0]][1]
        path.append(w)
        curves.extend(names[(min(u, w), max(u, w))])
    return path, tuple(dict.fromkeys(curves))


def chain_boundaries(es: EdgeSet, xy, keys: dict) -> list[Boundary]:
    """Chain boundary edges (u, w, left, right) into polylines between junctions (and closed loops)."""
    bnd = es.boundary
    deg: dict = {}
    nxt: dict = {}
    for e, (u, w, cl, cr) in enumerate(bnd):
        deg[u] = deg.get(u, 0) + 1
        deg[w] = deg.get(w, 0) + 1
        nxt.setdefault((u, cl, cr), []).append(e)
    used = [False] * len(bnd)
    ends = {(w, cl, cr) for u, w, cl, cr in bnd}
    starts = [e for e, (u, w, cl, cr) in enumerate(bnd) if deg.get(u) != 2 or (u, cl, cr) not in ends]
    out = []
    open_starts = set(starts)
    for e in starts + list(range(len(bnd))):  # open lines first, then what is left: closed loops
        if used[e]:
            continue
        path, curves = _walk(e, bnd, deg, nxt, used, es.names)
        closed = e not in open_starts and path[0] == path[-1]
        pts = simplify([xy[i] for i in (path[:-1] if closed else path)], closed=closed)
        out.append(Boundary(10.0 ** np.asarray(pts), keys[bnd[e][2]], keys[bnd[e][3]], curves, closed))
    return out


def _side(a, b, extent) -> str:
    x0, x1, y0, y1 = extent
    for name, i, value in (("left", 0, x0), ("right", 0, x1), ("bottom", 1, y0), ("top", 1, y1)):
        if a[i] == value and b[i] == value:
            return name
    raise GeometryError("an unmatched edge lies off the axes edges")  # pragma: no cover - a hole in the cells


def frame_pieces(es: EdgeSet, xy, extent, keys: dict) -> list[FramePiece]:
    """Axes-edge pieces per region and side (each straight: its two ends)."""
    groups: dict = {}
    for u, w, c in es.frame:
        groups.setdefault((c, _side(xy[u], xy[w], extent)), []).append((u, w))
    out = []
    for (c, side), edges in groups.items():
        nxt = dict(edges)
        for s0 in sorted(set(nxt) - set(nxt.values())):
            path = [s0]
            while path[-1] in nxt:
                path.append(nxt[path[-1]])
            out.append(FramePiece(10.0 ** np.array([xy[path[0]], xy[path[-1]]]), keys[c], side))
    return out

"""Trapezoids of a slab decomposition, each classified by the library's rules.

In each slab the curves that lie inside the axes are sorted by velocity at
mid-slab; the cell between two neighbours is a trapezoid in log-log (zero
width cells are dropped).  All vertices lie on slab lines; they are snapped
per line (the lowest-prio value wins) and numbered, so that vertex identity
is combinatorial, not by float hashing.  Every trapezoid is classified at
its centre by one vectorized :meth:`PanelFrame.evaluate`; four inset points
must agree, else a rule has a threshold that is not among the candidates
(:class:`~dustmap.maps.exact.GeometryError`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .breakpoints import SNAP, Breakpoints
from .curves import CandidateCurves
from .shapes import GeometryError, ProbabilityRule

__all__ = ["Vertices", "Trapezoids", "snap_vertices", "build_trapezoids", "probability_rules"]

_INSETS = ((0.2, 0.2), (0.8, 0.2), (0.2, 0.8), (0.8, 0.8))


@dataclass(frozen=True)
class Vertices:
    """The snapped vertices of all slab lines.

    Attributes
    ----------
    x, y : ndarray
        log10 v and log10 m of each vertex (numbered line by line, by velocity).
    offset : ndarray
        Id of the first vertex of each slab line (``offset[line] + J[curve, line]``).
    J : ndarray of int (n_curves, n_lines)
        Index of a curve's vertex on a line, -1 where the curve does not touch it.
    order : list of ndarray
        Per slab: the ids of the curves inside the axes, by velocity.
    """

    x: np.ndarray
    y: np.ndarray
    offset: np.ndarray
    J: np.ndarray
    order: list

    def id(self, curves, lines) -> np.ndarray:
        """Global vertex ids of (curve, line) pairs."""
        return self.offset[lines] + self.J[curves, lines]


def snap_vertices(cv: CandidateCurves, bp: Breakpoints) -> Vertices:
    """Order the curves in every slab and number the vertices on every slab line."""
    x0, x1 = cv.frame.lx
    n_slabs = bp.y.size - 1
    with np.errstate(invalid="ignore"):
        inside = bp.active & (bp.Xm > x0 + SNAP) & (bp.Xm < x1 - SNAP)
    inside[0] = inside[1] = True  # the axes' velocity edges
    order = []
    for k in range(n_slabs):
        cs = np.flatnonzero(inside[:, k])
        order.append(cs[np.lexsort((cv.prio[cs], bp.Xm[cs, k]))])
    touch = np.zeros((cv.n, n_slabs + 1), dtype=bool)  # active in the slab below or above the line
    touch[:, :-1] |= inside
    touch[:, 1:] |= inside
    tc, tb = np.nonzero(touch)
    tv = np.clip(bp.X[tc, tb], x0, x1)
    o = np.lexsort((cv.prio[tc], tv, tb))
    tc, tb, tv = tc[o], tb[o], tv[o]
    new = np.ones(tv.size, dtype=bool)
    new[1:] = (tb[1:] != tb[:-1]) | (tv[1:] - tv[:-1] > SNAP)
    gid = np.cumsum(new) - 1
    o2 = np.lexsort((cv.prio[tc], gid))  # each cluster's value: its lowest-prio member's
    first = np.ones(o2.size, dtype=bool)
    first[1:] = gid[o2][1:] != gid[o2][:-1]
    vline = tb[o2][first]
    offset = np.searchsorted(vline, np.arange(n_slabs + 2))
    J = np.full((cv.n, n_slabs + 1), -1, dtype=np.int64)
    J[tc, tb] = gid - offset[tb]
    return Vertices(tv[o2][first], bp.y[vline], offset, J, order)


@dataclass(frozen=True)
class Trapezoids:
    """The classified cells of the decomposition (arrays of length n).

    Attributes
    ----------
    slab, left, right : ndarray of int
        Slab index and the curves bounding each cell on the left and right.
    xl0, xl1, xr0, xr1 : ndarray
        log10 v of the left / right sides at the bottom (0) and top (1) line.
    y0, y1 : ndarray
        log10 m of the bottom and top line.
    code : ndarray
        Region key code at the centre.
    keys : dict
        code -> (label code, alt code, growth code, growth code of the alternative or -1).
    prob, sample_y : ndarray (5, n)
        p(label) and log10 m at the centre and the four inset points.
    """

    slab: np.ndarray
    left: np.ndarray
    right: np.ndarray
    xl0: np.ndarray
    xl1: np.ndarray
    xr0: np.ndarray
    xr1: np.ndarray
    y0: np.ndarray
    y1: np.ndarray
    code: np.ndarray
    keys: dict
    prob: np.ndarray
    sample_y: np.ndarray

    def __len__(self) -> int:
        return int(self.slab.size)


def _cells(vt: Vertices):
    """(slab, left curve, right curve) of every cell of non-zero width."""
    cells = []
    J = vt.J
    for k, o in enumerate(vt.order):
        for cl, cr in zip(o[:-1], o[1:]):
            if J[cl, k] == J[cr, k] and J[cl, k + 1] == J[cr, k + 1]:
                continue
            cells.append((k, cl, cr))
    return np.array(cells, dtype=np.int64).reshape(-1, 3).T


def build_trapezoids(cv: CandidateCurves, bp: Breakpoints, vt: Vertices, check: bool = True) -> Trapezoids:
    """The cells between neighbouring curves, classified at their centres (and checked at four insets)."""
    tk, tl, tr = _cells(vt)
    xl0, xl1 = vt.x[vt.id(tl, tk)], vt.x[vt.id(tl, tk + 1)]
    xr0, xr1 = vt.x[vt.id(tr, tk)], vt.x[vt.id(tr, tk + 1)]
    y0, y1 = bp.y[tk], bp.y[tk + 1]
    pts = ((0.5, 0.5),) + (_INSETS if check else ())
    sx, sy = [], []
    for fs, ft in pts:
        xa, xb = xl0 + ft * (xl1 - xl0), xr0 + ft * (xr1 - xr0)
        sx.append(xa + fs * (xb - xa))
        sy.append(y0 + ft * (y1 - y0))
    ev = cv.frame.evaluate(10.0 ** np.concatenate(sy), 10.0 ** np.concatenate(sx))
    n = tk.size
    codes = ev.code.reshape(len(pts), n)
    if check and n:
        _check_uniform(cv, codes, tl, tr, xl0, xl1, xr0, xr1, y0, y1)
    return Trapezoids(
        tk, tl, tr, xl0, xl1, xr0, xr1, y0, y1, codes[0], _keys(cv, ev),
        ev.prob.reshape(len(pts), n), np.concatenate(sy).reshape(len(pts), n),
    )


def _keys(cv, ev) -> dict:
    """code -> (label, alt, growth, alt growth) codes; the alternative's colour must be one per region."""
    codes, first = np.unique(ev.code, return_index=True)
    if np.unique(ev.code.astype(np.int64) * 8 + ev.alt_growth).size != codes.size:
        raise GeometryError(f"{cv.frame.panel}: a region's alternative changes growth colour inside it (not drawable)")
    rows = zip(codes.tolist(), ev.label[first].tolist(), ev.alt[first].tolist(), ev.growth[first].tolist(),
               ev.alt_growth[first].tolist())
    return {c: (lab, alt, g, ag) for c, lab, alt, g, ag in rows}


def _check_uniform(cv, codes, tl, tr, xl0, xl1, xr0, xr1, y0, y1) -> None:
    """Raise if the inset points of a (not degenerate) cell disagree with its centre."""
    width = np.minimum(xr0 + 0.2 * (xr1 - xr0) - xl0 - 0.2 * (xl1 - xl0), xr0 + 0.8 * (xr1 - xr0) - xl0 - 0.8 * (xl1 - xl0))
    bad = np.any(codes != codes[0], axis=0) & (width > 1e-9) & (y1 - y0 > 1e-9)
    if np.any(bad):
        t = int(np.flatnonzero(bad)[0])
        raise GeometryError(
            f"{cv.frame.panel}: the cell in log10 m [{y0[t]:.6g}, {y1[t]:.6g}] between {cv.names[tl[t]]} and "
            f"{cv.names[tr[t]]} is not uniform (keys {sorted(set(codes[:, t].tolist()))}): a rule threshold "
            "is missing from the candidate curves"
        )


def probability_rules(cv: CandidateCurves, tz: Trapezoids) -> dict[int, ProbabilityRule]:
    """Per region key: a constant p, or p(m_p) matched to a ``PanelInputs`` ``p_*`` attribute."""
    codes = np.broadcast_to(tz.code, tz.prob.shape).ravel()
    pv, ys = tz.prob.ravel(), tz.sample_y.ravel()
    o = np.lexsort((pv, codes))
    cs, ps, ys = codes[o], pv[o], ys[o]
    start = np.flatnonzero(np.r_[True, cs[1:] != cs[:-1]])
    stop = np.r_[start[1:], cs.size]
    out = {}
    for i0, i1 in zip(start.tolist(), stop.tolist()):
        p0, p1 = float(ps[i0]), float(ps[i1 - 1])
        if p0 == p1:
            out[int(cs[i0])] = ProbabilityRule("constant", p0, None, f"p = {p0:g}" if p0 < 1 else "certain")
        else:
            out[int(cs[i0])] = _mass_rule(cv, ys[i0:i1], ps[i0:i1])
    return out


def _mass_rule(cv: CandidateCurves, ys, ps) -> ProbabilityRule:
    c = cv.frame.inputs(10.0**ys, 1.0)
    for attr in cv.discovery.probabilities:
        ref = np.broadcast_to(np.asarray(getattr(c, attr), dtype=float), ys.shape)
        if np.allclose(ref, ps, rtol=0, atol=1e-15):
            text = f"p = PanelInputs.{attr}(m_p)"
            if attr == "p_stick_pP":
                text = "P_stick(m_p) = log10(m_max / m_p) / log10(m_max / m_min) (Sect. 4 pP, D9)"
            return ProbabilityRule("mass", None, attr, text)
    return ProbabilityRule("mass", None, None, "p varies with m_p")

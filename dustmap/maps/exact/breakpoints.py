"""The slab lines of the decomposition: masses where the order of the candidate curves can change.

Between two consecutive breakpoints (a *slab*) no two candidate curves cross
and every curve is straight in log-log, so the regions inside a slab are
trapezoids.  The breakpoints are

* the mass range ends, the constant masses (:attr:`CandidateCurves.mass_lines`),
  the Exp 18 polygon vertices and the kinks of the thresholds
  (:func:`~dustmap.maps.exact.curves.straight_pieces`);
* every pairwise crossing of the curves inside a slab (a sign change of
  their difference), found by linear interpolation and polished with the
  library's own functions (regula falsi / bisection) to |Δ| <= 1e-14 dex.

:func:`find_breakpoints` repeats this until no pair crosses inside a slab and
every curve passes a midpoint straightness test on every slab (a failed test
bisects the slab and flags the curve as sampled).  Breakpoints closer than
:data:`SNAP` are merged, keeping the exact one (axis edge, then constant,
then kink, then crossing).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .curves import SAMPLE_TOL, STRAIGHT_TOL, CandidateCurves, straight_pieces
from .shapes import GeometryError

__all__ = ["SNAP", "Breakpoints", "find_breakpoints"]

#: Snapping tolerance [dex]: breakpoints, and vertices on one slab line,
#: closer than this are one point.  Crossings are solved to ~1e-15 dex.
SNAP = 1e-11
#: Rounds of crossing search before giving up.
_MAX_ROUNDS = 12


@dataclass(frozen=True)
class Breakpoints:
    """The converged slab lines and the curves evaluated on them.

    Attributes
    ----------
    y : ndarray
        log10 m of the slab lines, increasing.
    sources : list of tuple of str
        What put each line there.
    horizontal : list of tuple of str
        Names of the mass lines (horizontal boundaries) on each line.
    X, Xm : ndarray (n_curves, n_lines), (n_curves, n_slabs)
        log10 v of every curve on the lines and at the slab midpoints.
    active : ndarray of bool (n_curves, n_slabs)
        Where a curve exists over the whole slab.
    kinks : dict
        threshold name -> its kinks (log10 m).
    sampled : set of str
        Curves that needed chord sampling.
    """

    y: np.ndarray
    sources: list
    horizontal: list
    X: np.ndarray
    Xm: np.ndarray
    active: np.ndarray
    kinks: dict
    sampled: set


def _merge(items):
    """Sort (y, prio, name, horizontal) items, merge those within SNAP (the lowest prio's y wins)."""
    items = sorted(items, key=lambda t: t[0])
    ys, srcs, hor = [], [], []
    cluster: list = []

    def flush():
        best = min(cluster, key=lambda t: t[1])
        ys.append(best[0])
        srcs.append(tuple(dict.fromkeys(t[2] for t in cluster)))
        hor.append(tuple(dict.fromkeys(t[2] for t in cluster if t[3])))

    for it in items:
        if cluster and it[0] - cluster[-1][0] > SNAP:
            flush()
            cluster = []
        cluster.append(it)
    if cluster:
        flush()
    return np.array(ys), srcs, hor


def _initial(cv: CandidateCurves):
    """Range ends, mass lines, polygon vertices and threshold kinks: (items, kinks, sampled)."""
    y0, y1 = cv.frame.ly
    items = [(y0, 0, "m_min", False), (y1, 0, "m_max", False)]
    items += [(yv, 1, name, True) for yv, name in cv.mass_lines if y0 < yv < y1]
    items += [(yv, 1, name, False) for yv, name in cv.vertices if y0 < yv < y1]
    kinks = {a: [] for _, a in cv.thresholds}
    sampled = set()
    disc = cv.discovery
    t = (disc.y - disc.y[0]) / (disc.y[-1] - disc.y[0])
    for _, a in cv.thresholds:
        f = disc.values[a]  # one straightness test over the whole range, from the discovery run
        if np.max(np.abs(f - (f[0] + t * (f[-1] - f[0])))) <= STRAIGHT_TOL:
            continue
        kinks[a], smp = straight_pieces(cv.threshold_func(a), y0, y1)
        if smp:
            sampled.add(a)
        items += [(k, 2, f"kink {a}", False) for k in kinks[a]]
    return items, kinks, sampled


def _polish(cv: CandidateCurves, ci, cj, yc, lo, hi, flo, fhi):
    """Refine crossings y of curves ci, cj by regula falsi (every other step a bisection).

    For straight pieces the linear estimate is exact to rounding already and
    one batched evaluation confirms it.
    """
    idx = np.arange(yc.size)
    for it in range(60):
        X = cv.evaluate(yc)
        f = X[ci, idx] - X[cj, idx]
        done = ~np.isfinite(f) | (np.abs(f) <= 1e-14 * np.maximum(1.0, np.abs(X[ci, idx])))
        if np.all(done):
            break
        left = (np.sign(f) == np.sign(flo)) & ~done
        right = ~left & ~done
        lo, flo = np.where(left, yc, lo), np.where(left, f, flo)
        hi, fhi = np.where(right, yc, hi), np.where(right, f, fhi)
        with np.errstate(invalid="ignore", divide="ignore"):
            rf = lo + (hi - lo) * flo / (flo - fhi)
        bis = 0.5 * (lo + hi)
        nxt = bis if it % 2 else np.where((rf > lo) & (rf < hi), rf, bis)
        yc = np.where(done, yc, nxt)
        if np.all(done | (hi - lo <= 4 * np.finfo(float).eps * np.maximum(1.0, np.abs(lo)))):
            break
    return yc


def _crossings(cv: CandidateCurves, bps, a, b, act) -> list:
    """Pairwise crossings of the curves strictly inside a slab (and inside the axes), polished."""
    x0, x1 = cv.frame.lx
    iu = cv.pairs
    with np.errstate(invalid="ignore"):
        d0 = a[iu[0]] - a[iu[1]]
        d1 = b[iu[0]] - b[iu[1]]
        both = act[iu[0]] & act[iu[1]]
        cross = both & (((d0 > SNAP) & (d1 < -SNAP)) | ((d0 < -SNAP) & (d1 > SNAP)))
    pi, ks = np.nonzero(cross)
    if not pi.size:
        return []
    ci, cj = iu[0][pi], iu[1][pi]
    flo, fhi = d0[pi, ks], d1[pi, ks]
    t = flo / (flo - fhi)
    yc = bps[ks] + t * (bps[ks + 1] - bps[ks])
    xc = a[ci, ks] + t * (b[ci, ks] - a[ci, ks])
    keep = (xc >= x0 - SNAP) & (xc <= x1 + SNAP)
    ci, cj, ks, yc = ci[keep], cj[keep], ks[keep], yc[keep]
    if not yc.size:
        return []
    yc = _polish(cv, ci, cj, yc, bps[ks].copy(), bps[ks + 1].copy(), flo[keep], fhi[keep])
    return [(float(y), 3, f"crossing {cv.names[c1]} x {cv.names[c2]}", False) for c1, c2, y in zip(ci, cj, yc)]


def _not_straight(cv: CandidateCurves, bps, a, b, Xm, act, sampled: set) -> list:
    """Slab midpoints of curves that bend inside a slab near the axes (bisect those slabs)."""
    x0, x1 = cv.frame.lx
    chord = 0.5 * (a + b)
    with np.errstate(invalid="ignore"):
        near = act & (np.maximum(np.maximum(a, b), Xm) > x0 - 1.0) & (np.minimum(np.minimum(a, b), Xm) < x1 + 1.0)
        bad = near & (np.abs(Xm - chord) > STRAIGHT_TOL)
    out = []
    for c, k in zip(*np.nonzero(bad)):
        sampled.add(cv.names[c])
        if bps[k + 1] - bps[k] > 1e-9 and abs(Xm[c, k] - chord[c, k]) > SAMPLE_TOL:
            out.append((0.5 * (bps[k] + bps[k + 1]), 4, f"sample {cv.names[c]}", False))
    return out


def _pin_crossings(cv: CandidateCurves, X, srcs) -> None:
    """Put both curves of every crossing found on a line at one point there: the crossing is exact by
    construction.  A steep curve (an almost horizontal Exp 18 edge, |dx/dy| ~ 1e5) misses its partner
    by |dx/dy| x one rounding of y, more than SNAP, and the crossing was found again every round.  The
    point is the more exact curve's (an axis edge, then a constant, then a polygon edge: ``cv.prio``),
    the mean of two of one kind."""
    index = {name: c for c, name in enumerate(cv.names)}
    for line, names in enumerate(srcs):
        for name in names:
            if not name.startswith("crossing "):
                continue
            ci, cj = (index[n] for n in name[len("crossing "):].split(" x "))
            xi, xj = X[ci, line], X[cj, line]
            if not (np.isfinite(xi) and np.isfinite(xj)):
                continue
            pi, pj = cv.prio[ci], cv.prio[cj]
            X[ci, line] = X[cj, line] = xi if pi < pj else xj if pj < pi else 0.5 * (xi + xj)


def find_breakpoints(cv: CandidateCurves) -> Breakpoints:
    """Iterate crossings and straightness until every slab is crossing-free and straight.

    Raises
    ------
    GeometryError
        If the search does not converge in a dozen rounds.
    """
    items, kinks, sampled = _initial(cv)
    for _ in range(_MAX_ROUNDS):
        bps, srcs, hor = _merge(items)
        mids = 0.5 * (bps[:-1] + bps[1:])
        XX = cv.evaluate(np.concatenate([bps, mids]))
        X, Xm = XX[:, : bps.size], XX[:, bps.size :]
        _pin_crossings(cv, X, srcs)
        a, b = X[:, :-1], X[:, 1:]
        act = np.isfinite(a) & np.isfinite(b) & np.isfinite(Xm)
        new = _not_straight(cv, bps, a, b, Xm, act, sampled) + _crossings(cv, bps, a, b, act)
        if not new:
            return Breakpoints(bps, srcs, hor, X, Xm, act, kinks, sampled)
        items.extend(new)
    raise GeometryError(f"{cv.frame.panel}: the breakpoints did not converge")

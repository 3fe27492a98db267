"""The candidate curves of a panel: read from its rule table, evaluated with the library's functions.

A boundary of a panel region can only lie where one of the panel's rule
conditions changes.  The rules are data (:data:`dustmap.model.panels.PANEL_RULES`,
written in the condition language of :mod:`dustmap.model.conditions`), so
:func:`discover` reads every atom of the panel's conditions and of its growth
exceptions (:data:`dustmap.model.panels.GROWTH_EXCEPTIONS`) and
:class:`CandidateCurves` holds, as curves x = g(y) in the plane
x = log10 v, y = log10 m:

* ``V <op> T.<name>``: the threshold ``PanelInputs.<name>`` as a function of
  mass (Eqs. S1_threshold, S2_threshold, centrifugal, S3_threshold_compact,
  S3_threshold_porous_2, the Eq. F3_mass_trans cut-off of the pc colour, D17);
* ``V <op> P.<name>``: a constant velocity (Eqs. canonic_frag_threshold,
  25ms, the 350 cm/s erosion onset, the 200 cm/s Exp 4 limit);
* ``MP <op> P.<name>``: a horizontal mass line (the pP, pC and Exp 4 limits);
* ``Flag("exp18_...")``: the Exp 18 polygon edges (D18);
* the two velocity edges of the axes.

Nothing is coded per panel.  A condition the geometry cannot draw (a mass
compared with a threshold, a flag other than the polygon's) raises
:class:`~dustmap.maps.exact.GeometryError`.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from ...model.conditions import Cmp, Flag, Ref
from ...model.panels import GROWTH_EXCEPTIONS, PANEL_RULES
from .frame import PanelFrame
from .shapes import GeometryError

__all__ = ["STRAIGHT_TOL", "SAMPLE_TOL", "MAX_PIECES", "Discovery", "discover", "CandidateCurves", "straight_pieces"]

#: A curve is straight on an interval when its interior values deviate from
#: the chord by at most this [dex of v].
STRAIGHT_TOL = 1e-12
#: Largest chord deviation [dex] accepted for a curve that is *not* piecewise
#: straight (adaptive sampling; never needed at the maps' settings).
SAMPLE_TOL = 1e-7
#: Largest number of pieces of one sampled curve.
MAX_PIECES = 4096
#: Flags of the rules that the Exp 18 polygon decides (D18).
POLYGON_FLAGS = ("exp18_inside", "exp18_below")


@dataclass(frozen=True)
class Discovery:
    """What a panel's conditions compare (see :func:`discover`).

    Attributes
    ----------
    thresholds : list of str
        ``PanelInputs`` thresholds compared with the velocity.
    velocities, masses : list of str
        Parameters compared with the velocity / with the projectile mass.
    probabilities : list of str
        ``PanelInputs`` attributes that give a rule's probability (``p_stick_pP``).
    polygon : bool
        Whether a rule uses the Exp 18 polygon flags.
    y : ndarray
        7 log10 masses over the panel.
    values : dict
        log10 of every threshold at those masses.
    """

    thresholds: list
    velocities: list
    masses: list
    probabilities: list
    polygon: bool
    y: np.ndarray
    values: dict


def _atoms(panel: str) -> list:
    """Every atom of the panel's rule conditions and growth exceptions."""
    conds = [r.when for r in PANEL_RULES[panel]] + [c for t, _, c, _ in GROWTH_EXCEPTIONS if t == panel]
    return [a for c in conds for a in c.atoms]


def discover(frame: PanelFrame) -> Discovery:
    """Sort the atoms of a panel's conditions into thresholds, constant velocities, mass lines and the polygon."""
    thresholds, velocities, masses, polygon = set(), set(), set(), False
    for a in _atoms(frame.panel):
        if isinstance(a, Flag) and a.name in POLYGON_FLAGS:
            polygon = True
        elif isinstance(a, Cmp) and a.lhs.name == "v":
            (thresholds if a.rhs.kind == "threshold" else velocities).add(a.rhs.name)
        elif isinstance(a, Cmp) and a.lhs.name == "mp" and a.rhs.kind == "param":
            masses.add(a.rhs.name)
        else:
            raise GeometryError(f"{frame.panel}: the exact geometry cannot draw the condition {a!r}")
    probs = {r.p.name for r in PANEL_RULES[frame.panel] if isinstance(r.p, Ref) and r.p.kind == "threshold"}
    y = np.linspace(frame.ly[0], frame.ly[1], 7)
    c = frame.inputs(10.0**y, 1.0)
    values = {a: np.log10(np.broadcast_to(np.asarray(getattr(c, a), dtype=float), y.shape)) for a in sorted(thresholds)}
    return Discovery(sorted(thresholds), sorted(velocities), sorted(masses), sorted(probs), polygon, y, values)


def _scalar_params(p, names) -> list[tuple[str, float]]:
    """(name, log10 value) of the parameters ``names``."""
    return [(name, math.log10(float(getattr(p, name)))) for name in names]


class CandidateCurves:
    """The candidate curves x = g(y) of a panel, evaluated in batches.

    Curve order: frames (v_min, v_max), constants, polygon edges, thresholds.
    ``prio`` decides which value wins when vertices are snapped (lower wins:
    an axis edge or a constant is exact, a crossing is computed).

    Attributes
    ----------
    names, kinds, aliases : lists, one entry per curve
    prio : ndarray
    const : list of float or None
        log10 v of a constant curve.
    lo, hi : ndarray
        The mass range (log10) on which each curve exists (polygon edges).
    mass_lines : list of (log10 m, name)
    vertices : list of (log10 m, name)
        Exp 18 polygon vertices.
    edges : list of (curve index, x1, y1, x2, y2)
    thresholds : list of (curve index, attribute name)
    """

    def __init__(self, frame: PanelFrame, disc: Discovery):
        self.frame = frame
        self.discovery = disc
        self.names, self.kinds, self.aliases, self.const = [], [], [], []
        self._prio: list[int] = []
        self.mass_lines, self.vertices, self.edges, self.thresholds = [], [], [], []
        for name, xv in (("v_min", frame.lx[0]), ("v_max", frame.lx[1])):
            self._add(name, "frame", 0, xv)
        self._add_constant_velocities()
        self.mass_lines += [(yv, name) for name, yv in _scalar_params(frame.params, disc.masses)]
        if disc.polygon:
            self._add_polygon()
        for attr in disc.thresholds:
            self._add(attr, "threshold", 3, None)
            self.thresholds.append((len(self.names) - 1, attr))
        self.prio = np.array(self._prio)
        self.n = len(self.names)
        self.pairs = np.triu_indices(self.n, 1)
        self.lo = np.full(self.n, -np.inf)
        self.hi = np.full(self.n, np.inf)
        for i, x1, y1, x2, y2 in self.edges:
            self.lo[i], self.hi[i] = min(y1, y2), max(y1, y2)

    def _add(self, name: str, kind: str, prio: int, const) -> None:
        self.names.append(name)
        self.kinds.append(kind)
        self._prio.append(prio)
        self.const.append(const)
        self.aliases.append([])

    def _add_constant_velocities(self) -> None:
        for name, xv in _scalar_params(self.frame.params, self.discovery.velocities):
            same = [i for i, xo in enumerate(self.const) if xo is not None and xo == xv]
            if same:  # the same value as an earlier curve (or an axis edge): an alias
                self.aliases[same[0]].append(name)
            else:
                self._add(name, "constant", 1, xv)

    def _add_polygon(self) -> None:
        """Exp 18 polygon edges (D18), joined as in :func:`dustmap.model.physics.exp18_polygon_crossings`."""
        p = self.frame.params
        xs = np.log10(np.asarray(p.exp18_polygon_v, dtype=float))
        ys = np.log10(np.asarray(p.exp18_polygon_m, dtype=float))
        n = len(xs)
        for i in range(n):
            self.vertices.append((float(ys[i]), f"exp18_vertex_{i}"))
            x1, y1, x2, y2 = xs[i], ys[i], xs[(i + 1) % n], ys[(i + 1) % n]
            if y1 == y2:
                self.mass_lines.append((float(y1), f"exp18_edge_{i}"))
                continue
            self._add(f"exp18_edge_{i}", "polygon_edge", 2, None)
            self.edges.append((len(self.names) - 1, x1, y1, x2, y2))

    def threshold_values(self, y, attrs) -> dict:
        """log10 v of the named thresholds at log10 m = y."""
        y = np.asarray(y, dtype=float)
        c = self.frame.inputs(10.0**y, 1.0)
        out = {}
        for a in attrs:
            val = np.asarray(getattr(c, a), dtype=float)
            out[a] = np.log10(val if val.shape == y.shape else np.broadcast_to(val, y.shape))
        return out

    def threshold_func(self, attr: str):
        """The function y -> log10 v of one threshold."""
        return lambda y: self.threshold_values(y, [attr])[attr]

    def evaluate(self, y) -> np.ndarray:
        """x = log10 v of every curve at log10 m = y: array (n_curves, len(y)), NaN off a curve's range."""
        y = np.asarray(y, dtype=float)
        out = np.full((self.n, y.size), np.nan)
        for i, xv in enumerate(self.const):
            if xv is not None:
                out[i] = xv
        for i, x1, y1, x2, y2 in self.edges:
            ok = (y >= self.lo[i]) & (y <= self.hi[i])
            xc = x1 + (y - y1) * (x2 - x1) / (y2 - y1)
            xc = np.where(y == y1, x1, np.where(y == y2, x2, xc))
            out[i] = np.where(ok, xc, np.nan)
        if self.thresholds:
            vals = self.threshold_values(y, [a for _, a in self.thresholds])
            for i, a in self.thresholds:
                out[i] = vals[a]
        return out


# --------------------------------------------------------------------------
# straight pieces and kinks of one curve
# --------------------------------------------------------------------------
def _chord_deviation(f, lo, hi, flo, fhi, n=3):
    """Largest |f - chord| at ``n`` interior points of [lo, hi], with the points and values."""
    t = np.linspace(0.0, 1.0, n + 2)[1:-1]
    ys = lo + t * (hi - lo)
    fx = f(ys)
    return float(np.max(np.abs(fx - (flo + t * (fhi - flo))))), ys, fx


def _kink(f, lo, hi, flo, fhi, ys, fx):
    """The kink of a max/min of two straight lines on [lo, hi], or None.

    The straight lines through the piece's ends and its quarter points are
    intersected; the kink is kept if both sides then test straight, and
    polished with the longer baselines through the half points (exact to
    rounding, ~1e-15 dex).
    """
    s1 = (fx[0] - flo) / (ys[0] - lo)
    s2 = (fhi - fx[2]) / (hi - ys[2])
    if s1 == s2:
        return None
    k = (fhi - flo + s1 * lo - s2 * hi) / (s1 - s2)
    if not lo < k < hi:
        return None
    fk = flo + s1 * (k - lo)
    if _chord_deviation(f, lo, k, flo, fk, 5)[0] > STRAIGHT_TOL or _chord_deviation(f, k, hi, fk, fhi, 5)[0] > STRAIGHT_TOL:
        return None
    yl, yr = lo + 0.5 * (k - lo), k + 0.5 * (hi - k)
    fl, fr = f(np.array([yl, yr]))
    t1, t2 = (fl - flo) / (yl - lo), (fhi - fr) / (hi - yr)
    if t1 != t2:
        k2 = (fhi - flo + t1 * lo - t2 * hi) / (t1 - t2)
        if lo < k2 < hi:
            k = k2
    return float(k)


def straight_pieces(f, a: float, b: float) -> tuple[list[float], bool]:
    """Breakpoints (kinks, or chord ends) of a curve x = f(y) on [a, b].

    A piece is straight when three interior points lie on its chord within
    :data:`STRAIGHT_TOL`.  Otherwise a single kink is sought (:func:`_kink`);
    failing that the piece is halved, worst piece first.  A piece that is not
    straight but within :data:`SAMPLE_TOL` of its chord, shorter than 1e-9
    dex, or left when :data:`MAX_PIECES` are used up, stays a chord.

    Returns
    -------
    kinks : list of float
        Interior breakpoints, sorted.
    sampled : bool
        True if some piece is a chord of a curved stretch.
    """
    kinks: list[float] = []
    sampled = False
    ends = f(np.array([a, b], dtype=float))
    fval = {a: float(ends[0]), b: float(ends[1])}
    d, ys, fx = _chord_deviation(f, a, b, fval[a], fval[b])
    heap = [(-d, a, b, ys, fx)]
    pieces = 1
    while heap:
        nd, lo, hi, ys, fx = heapq.heappop(heap)
        if -nd <= STRAIGHT_TOL:
            continue
        k = _kink(f, lo, hi, fval[lo], fval[hi], ys, fx)
        if k is not None:
            kinks.append(k)
            pieces += 1
            continue
        if -nd <= SAMPLE_TOL or hi - lo < 1e-9 or pieces >= MAX_PIECES:
            sampled = True
            continue
        mid = 0.5 * (lo + hi)
        fval[mid] = float(f(np.array([mid]))[0])
        kinks.append(mid)
        pieces += 1
        for l2, h2 in ((lo, mid), (mid, hi)):
            d2, ys2, fx2 = _chord_deviation(f, l2, h2, fval[l2], fval[h2])
            heapq.heappush(heap, (-d2, l2, h2, ys2, fx2))
    return sorted(kinks), sampled

"""The candidate curves of a panel: discovered from what its rules read, evaluated with the library's functions.

A boundary of a panel region can only lie on a quantity the panel's rules
compare the velocity or the mass with.  :func:`discover` runs the rules once
on a small grid with a recording :class:`~dustmap.model.panels.PanelInputs`
subclass and a recording proxy of the :class:`~dustmap.model.params.Params`;
:class:`CandidateCurves` then holds, as curves x = g(y) in the plane
x = log10 v, y = log10 m:

* the ``PanelInputs`` thresholds named ``v_*`` that were read (the Sect. 3
  thresholds: Eqs. S1_threshold, S2_threshold, centrifugal,
  S3_threshold_compact, S3_threshold_porous_2);
* every scalar parameter read whose declared unit
  (:data:`dustmap.model.parameters.PARAM_SPECS`) is ``cm s^-1``: a constant
  velocity (Eqs. canonic_frag_threshold, 25ms, the 350 cm/s erosion onset,
  the 200 cm/s Exp 4 limit);
* the Eq. F3_mass_trans cut-off f3_a / f3_b when its coefficients were read
  (the pc growth colour, D17);
* the Exp 18 polygon edges when ``exp18_crossings`` was read (D18);
* the two velocity edges of the axes.

Scalar parameters of unit ``g`` read by the rules are horizontal mass lines
(the pP, pC and Exp 4 limits of Sect. 4).  Nothing is coded per panel.
"""

from __future__ import annotations

import heapq
import inspect
import math
from dataclasses import dataclass
import numpy as np

from ...model import physics as ph
from ...model.panels import PanelInputs, evaluate_panel, label_growth
from ...model.parameters import PARAM_SPECS
from .frame import PanelFrame

__all__ = ["STRAIGHT_TOL", "SAMPLE_TOL", "MAX_PIECES", "Discovery", "discover", "CandidateCurves", "straight_pieces"]

#: A curve is straight on an interval when its interior values deviate from
#: the chord by at most this [dex of v].
STRAIGHT_TOL = 1e-12
#: Largest chord deviation [dex] accepted for a curve that is *not* piecewise
#: straight (adaptive sampling; never needed at the maps' settings).
SAMPLE_TOL = 1e-7
#: Largest number of pieces of one sampled curve.
MAX_PIECES = 4096

_VELOCITY_UNIT = "cm s^-1"
_MASS_UNIT = "g"


class _RecordingParams:
    """Proxy of a Params that records which attributes are read."""

    def __init__(self, p):
        object.__setattr__(self, "_p", p)
        object.__setattr__(self, "_seen", set())

    def __getattr__(self, name):
        self._seen.add(name)
        return getattr(self._p, name)


class _RecordingInputs(PanelInputs):
    """PanelInputs that records which public attributes the rules read."""

    def __getattribute__(self, name):
        if name[0] != "_":
            object.__getattribute__(self, "__dict__").setdefault("_seen_attrs", set()).add(name)
        return super().__getattribute__(name)


def _is_derived(name: str) -> bool:
    """A computed attribute of PanelInputs (a descriptor such as ``lazy`` or a property, not a method)."""
    attr = inspect.getattr_static(PanelInputs, name, None)
    return attr is not None and hasattr(type(attr), "__get__") and not inspect.isfunction(attr) \
        and not isinstance(attr, (staticmethod, classmethod))


@dataclass(frozen=True)
class Discovery:
    """What a panel's rules read (see :func:`discover`).

    Attributes
    ----------
    thresholds : list of str
        ``PanelInputs`` properties named ``v_*`` that were computed.
    probabilities : list of str
        ``PanelInputs`` properties named ``p_*`` (``p_stick_pP``).
    params_read : set of str
        Parameter names read.
    polygon : bool
        Whether the Exp 18 polygon test (``exp18_crossings``) was used.
    y : ndarray
        The 7 log10 masses of the discovery grid.
    values : dict
        log10 of every threshold at those masses.
    """

    thresholds: list
    probabilities: list
    params_read: set
    polygon: bool
    y: np.ndarray
    values: dict


def discover(frame: PanelFrame) -> Discovery:
    """Run the panel's rules and growth colours once on a 7 x 3 grid, recording what they read."""
    rec = _RecordingParams(frame.params)
    y = np.linspace(frame.ly[0], frame.ly[1], 7)[:, None]
    x = np.linspace(frame.lx[0], frame.lx[1], 3)[None, :]
    m, v = 10.0**y, 10.0**x
    c = _RecordingInputs(m, m * frame.ratio, v, frame.phi_p, frame.phi_t, rec, m_mu_s1=m)
    lab, alt, _ = evaluate_panel(frame.panel, c)
    label_growth(np.stack([lab, np.where(alt >= 0, alt, lab)]), frame.ctype, v, rec)
    derived = {a for a in c.__dict__.get("_seen_attrs", set()) if _is_derived(a)}
    thresholds = sorted(a for a in derived if a.startswith("v_"))
    values = {a: np.log10(np.broadcast_to(np.asarray(getattr(c, a), dtype=float), y.shape)[:, 0]) for a in thresholds}
    return Discovery(
        thresholds=thresholds,
        probabilities=sorted(a for a in derived if a.startswith("p_")),
        params_read=set(rec._seen),
        polygon="exp18_crossings" in derived,
        y=y[:, 0],
        values=values,
    )


def _scalar_params(p, names, unit: str) -> list[tuple[str, float]]:
    """(name, log10 value) of the float parameters among ``names`` declared in ``unit``."""
    out = []
    for name in sorted(names):
        spec = PARAM_SPECS.get(name)
        value = getattr(p, name, None)
        if spec is not None and spec.unit == unit and spec.kind == "float" and isinstance(value, float):
            out.append((name, math.log10(value)))
    return out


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
        p = frame.params
        self.mass_lines += [(yv, name) for name, yv in _scalar_params(p, disc.params_read, _MASS_UNIT)]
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
        p, seen = self.frame.params, self.discovery.params_read
        found = _scalar_params(p, seen, _VELOCITY_UNIT)
        if "f3_a" in seen or "f3_b" in seen:
            cut = float(ph.f3_cutoff_velocity(p))
            if cut > 0:
                found.append(("f3_cutoff", math.log10(cut)))
        for name, xv in found:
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

"""The exact reference of the speed-accuracy study: region boundaries located along lines to machine precision.

``ref_lines`` mass rows are scanned in velocity at ``ref_scan + 1`` points,
and every change of the region key (label, alternative, growth colour;
:func:`dustmap.model.outcomes.region_key`) between two scan points is bisected
(:data:`BISECT_STEPS` steps) with the panel rules evaluated at single points;
the same for velocity columns scanned in mass.  See :mod:`benchmarks.accuracy`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from dustmap import TYPES
from dustmap.maps import MapSettings, panel_filling_factors, validate_settings
from dustmap.model.outcomes import region_key
from dustmap.model.panels import PanelInputs, evaluate_panel, label_growth

__all__ = ["BISECT_STEPS", "Scan", "Reference", "exact_scan", "reference"]

#: Bisection steps per breakpoint: 2^-34 of a scan step, < 1e-13 of the axis.
BISECT_STEPS = 34
#: Points per evaluation block (as dustmap.maps.grid.CHUNK_PIXELS).
_BLOCK = 1 << 18


# --------------------------------------------------------------------------
# panel evaluation on grids and points (library functions only)
# --------------------------------------------------------------------------
class _Panel:
    """One panel with the quantities the maps hold fixed (docs/model.md D2)."""

    def __init__(self, panel: str, params, settings: MapSettings):
        self.panel = panel
        self.params = params
        self.settings = settings
        validate_settings(settings, params)
        self.ratio = float(settings.ratio_different if panel[1].isupper() else settings.ratio_similar)
        self.phip, self.phit = panel_filling_factors(panel, settings)
        self.ctype = TYPES.index(panel)
        self.lm = (math.log10(settings.m_range[0]), math.log10(settings.m_range[1]))
        self.lv = (math.log10(settings.v_range[0]), math.log10(settings.v_range[1]))

    def mass(self, y):
        """Axis fraction (0..1) -> projectile mass [g]."""
        return 10.0 ** (self.lm[0] + np.asarray(y, dtype=float) * (self.lm[1] - self.lm[0]))

    def vel(self, x):
        """Axis fraction (0..1) -> velocity [cm/s]."""
        return 10.0 ** (self.lv[0] + np.asarray(x, dtype=float) * (self.lv[1] - self.lv[0]))

    def keys(self, mp, v) -> np.ndarray:
        """Region key at broadcast (mp, v): (n, 1) x (1, k) grids or 1-D points."""
        mp = np.asarray(mp, dtype=float)
        v = np.asarray(v, dtype=float)
        c = PanelInputs(mp, mp * self.ratio, v, self.phip, self.phit, self.params, m_mu_s1=mp)
        lab, alt, _ = evaluate_panel(self.panel, c)
        vb = np.broadcast_to(v, lab.shape)
        g = label_growth(lab, self.ctype, vb, self.params)
        return region_key(lab, alt, g)

    def grid_keys(self, mp: np.ndarray, v: np.ndarray) -> np.ndarray:
        """(len(mp), len(v)) region keys, in blocks of rows."""
        out = np.empty((mp.size, v.size), dtype=np.int16)
        step = max(1, _BLOCK // v.size)
        for i in range(0, mp.size, step):
            out[i : i + step] = self.keys(mp[i : i + step, None], v[None, :])
        return out

    def point_keys(self, mp: np.ndarray, v: np.ndarray) -> np.ndarray:
        out = np.empty(mp.size, dtype=np.int16)
        for i in range(0, mp.size, _BLOCK):
            out[i : i + _BLOCK] = self.keys(mp[i : i + _BLOCK], v[i : i + _BLOCK])
        return out


# --------------------------------------------------------------------------
# the reference: exact breakpoints along lines
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class Scan:
    """Exact region changes along ``n`` parallel lines (rows or columns).

    Positions are axis fractions (0..1).  ``line_pos[l]`` is where line l
    crosses the other axis; breakpoints are sorted by (line, pos).
    """

    axis: str  # "row": lines of constant mass, positions in velocity; "col": the reverse
    line_pos: np.ndarray
    start_key: np.ndarray
    bp_line: np.ndarray
    bp_pos: np.ndarray
    bp_left: np.ndarray
    bp_right: np.ndarray
    dex: float  # decades spanned by the position axis

    @property
    def n(self) -> int:
        return int(self.line_pos.size)


def exact_scan(pan: _Panel, n_lines: int, n_scan: int, axis: str) -> Scan:
    """Scan ``n_lines`` lines (at the centres of ``n_lines`` equal bands) at
    ``n_scan + 1`` points each, then bisect every change of region key."""
    lines = (np.arange(n_lines) + 0.5) / n_lines
    pos = np.arange(n_scan + 1) / n_scan
    if axis == "row":
        grid = pan.grid_keys(pan.mass(lines), pan.vel(pos))  # (lines, scan)
        dex = pan.lv[1] - pan.lv[0]
    else:
        grid = pan.grid_keys(pan.mass(pos), pan.vel(lines)).T.copy()  # -> (lines, scan)
        dex = pan.lm[1] - pan.lm[0]
    li, jj = np.nonzero(grid[:, 1:] != grid[:, :-1])
    k_lo = grid[li, jj]
    k_hi = grid[li, jj + 1]
    lo = pos[jj].copy()
    hi = pos[jj + 1].copy()
    li = li.astype(np.int64)
    for _ in range(BISECT_STEPS):
        mid = 0.5 * (lo + hi)
        fixed = lines[li]
        if axis == "row":
            k = pan.point_keys(pan.mass(fixed), pan.vel(mid))
        else:
            k = pan.point_keys(pan.mass(mid), pan.vel(fixed))
        left = k == k_lo
        right = (k == k_hi) & ~left
        third = ~left & ~right  # a region between the two: the bracket holds two changes, split it
        lo_n = np.where(left, mid, lo)
        hi_n = np.where(left, hi, mid)
        kh_n = np.where(third, k, k_hi)
        t = np.flatnonzero(third)
        lo = np.concatenate([lo_n, mid[t]])
        hi = np.concatenate([hi_n, hi[t]])
        k_lo = np.concatenate([k_lo, k[t]])
        k_hi = np.concatenate([kh_n, k_hi[t]])
        li = np.concatenate([li, li[t]])
    bp = 0.5 * (lo + hi)
    order = np.lexsort((bp, li))
    li, bp, k_lo, k_hi = li[order], bp[order], k_lo[order], k_hi[order]
    return Scan(
        axis=axis,
        line_pos=lines,
        start_key=grid[:, 0].copy(),
        bp_line=li,
        bp_pos=bp,
        bp_left=k_lo,
        bp_right=k_hi,
        dex=float(dex),
    )


@dataclass(frozen=True)
class Reference:
    rows: Scan
    cols: Scan
    seconds: float


def reference(panel: str, params, settings: MapSettings, n_lines: int, n_scan: int) -> Reference:
    pan = _Panel(panel, params, settings)
    t0 = time.perf_counter()
    rows = exact_scan(pan, n_lines, n_scan, "row")
    cols = exact_scan(pan, n_lines, n_scan, "col")
    return Reference(rows, cols, time.perf_counter() - t0)

"""The exact geometry of one panel, :class:`PanelGeometry`, and its queries (locate, probability, names).

Built by :func:`dustmap.maps.exact.exact_panel`; the parts are
:mod:`dustmap.maps.exact.shapes`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..planar import next_points
from ..settings import panel_is_different
from .frame import PanelFrame
from .shapes import RegionGeometry

__all__ = ["PanelGeometry"]


@dataclass(frozen=True, eq=False)
class PanelGeometry(PanelFrame):
    """The exact geometry of one panel (:func:`dustmap.maps.exact.exact_panel`).

    A :class:`PanelFrame` (the panel, its parameters and held-fixed settings,
    so ``g.evaluate(m, v)`` runs the panel's rules) with its regions and
    boundaries.  The attributes a figure needs are the same as
    :class:`dustmap.maps.PanelMap`'s (``panel``, ``settings``, ``params``,
    ``r_m``, ``ratio``, ``phi_p``, ``phi_t``, ``extent``, ``is_different``),
    so the figure layouts take either.

    Attributes
    ----------
    extent : (float, float, float, float)
        (v_min, v_max, m_min, m_max): the axis limits.
    regions : tuple of RegionGeometry
        One per region key, by decreasing area.
    boundaries : tuple of Boundary
        The threshold lines (no axes edges).
    frame : tuple of FramePiece
        The axes-edge pieces of every region.
    curves : tuple of CurveInfo
        Every candidate curve (whether or not it bounds a region).
    breakpoints : ndarray
        log10 m of the slab lines of the decomposition.
    breakpoint_sources : tuple of tuple of str
        What put each slab line there.
    n_trapezoids : int
    sampled : bool
        True if some curve needed chord sampling.
    """

    extent: tuple
    regions: tuple
    boundaries: tuple
    frame: tuple
    curves: tuple
    breakpoints: np.ndarray
    breakpoint_sources: tuple
    n_trapezoids: int
    sampled: bool
    _slabs: tuple = field(repr=False, default=())

    @property
    def is_different(self) -> bool:
        return panel_is_different(self.panel)

    @property
    def log_extent(self) -> tuple:
        """(log10 v_min, log10 v_max, log10 m_min, log10 m_max)."""
        v0, v1, m0, m1 = self.extent
        return (math.log10(v0), math.log10(v1), math.log10(m0), math.log10(m1))

    def outcomes(self) -> set[str]:
        """Names of every outcome that occurs (as label or as alternative)."""
        return {r.label for r in self.regions} | {r.alt for r in self.regions if r.alt}

    def region(self, text: str, growth: str | None = None) -> RegionGeometry:
        """The region whose text is ``"S2"`` / ``"S2/B1"`` (and growth colour, if given)."""
        hits = [r for r in self.regions if r.text == text and (growth is None or r.growth == growth)]
        if len(hits) != 1:
            raise KeyError(f"{len(hits)} regions of {self.panel} match {text!r} {growth or ''}".rstrip())
        return hits[0]

    def region_names(self) -> dict[int, str]:
        """Key code -> name unique in this panel: the text (``"S2/B1"``), with
        `` (growth)`` added where two regions share a text (pc's ``"S4 (green)"``)."""
        texts = [r.text for r in self.regions]
        return {r.key.code: r.text if texts.count(r.text) == 1 else r.key.description for r in self.regions}

    def locate(self, v, m) -> np.ndarray:
        """Region key codes at points (v, m), from the trapezoid decomposition (0 outside the panel).

        Vectorized; points on a boundary get the region left of it in
        velocity order (the trapezoid found first).
        """
        x, y = np.broadcast_arrays(np.log10(np.asarray(v, dtype=float)), np.log10(np.asarray(m, dtype=float)))
        out = np.zeros(x.shape, dtype=np.int16)
        bps = self.breakpoints
        k = np.searchsorted(bps, y, side="right") - 1
        k = np.where(y == bps[-1], len(bps) - 2, k)
        for s, (lo, hi, xl0, xl1, xr0, xr1, codes) in enumerate(self._slabs):
            sel = k == s
            if not np.any(sel):
                continue
            t = (y[sel] - lo) / (hi - lo)
            xs = x[sel]
            res = np.zeros(xs.shape, dtype=np.int16)
            for a0, a1, b0, b1, c in zip(xl0, xl1, xr0, xr1, codes):
                inside = (xs >= a0 + t * (a1 - a0)) & (xs <= b0 + t * (b1 - b0)) & (res == 0)
                res = np.where(inside, c, res)
            out[sel] = res
        return out

    def probability(self, region: RegionGeometry, m) -> np.ndarray:
        """p(m_p) of a region's first outcome, from the library's rules; NaN where the region is absent.

        Evaluated at the middle of the region's widest horizontal cross-section at each mass.
        """
        m = np.atleast_1d(np.asarray(m, dtype=float))
        v = np.full(m.shape, np.nan)
        for i, yy in enumerate(np.log10(m)):
            spans = _cross_section(region, float(yy))
            if spans:
                a, b = max(spans, key=lambda ab: ab[1] - ab[0])
                v[i] = 10.0 ** (0.5 * (a + b))
        out = np.full(m.shape, np.nan)
        ok = np.isfinite(v)
        if np.any(ok):
            out[ok] = self.evaluate(m[ok], v[ok]).prob
        return out


def _cross_section(region: RegionGeometry, y: float) -> list:
    """x-intervals (log10 v) of a region at log10 m = y (even-odd rule)."""
    xs: list[float] = []
    for pg in region.polygons:
        for r in pg.log_rings():
            x1, y1 = r[:, 0], r[:, 1]
            x2, y2 = next_points(x1), next_points(y1)
            span = (y1 > y) != (y2 > y)
            xs.extend((x1[span] + (y - y1[span]) * (x2[span] - x1[span]) / (y2[span] - y1[span])).tolist())
    xs.sort()
    return [(xs[i], xs[i + 1]) for i in range(0, len(xs) - 1, 2)]

"""What the exact geometry of a panel is made of: region keys, polygons, regions, boundaries, curves.

Plain data (frozen dataclasses); the panel that holds them is
:class:`dustmap.maps.exact.geometry.PanelGeometry`.  Coordinates are
(v [cm s^-1], m [g]) pairs; every ring and polyline is straight between its
points in the (log10 v, log10 m) plane of Fig. 11.  Rings are not closed
(the first point is not repeated); exteriors run counter-clockwise and holes
clockwise in that plane.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

__all__ = [
    "GeometryError",
    "RegionKey",
    "ProbabilityRule",
    "Polygon",
    "RegionGeometry",
    "Boundary",
    "FramePiece",
    "CurveInfo",
]


class GeometryError(RuntimeError):
    """The panel's rules have a boundary that no candidate curve describes (or the decomposition failed)."""


@dataclass(frozen=True)
class RegionKey:
    """What distinguishes a region: first outcome, alternative, growth colour (Sect. 4, Fig. 11).

    Attributes
    ----------
    code : int
        :func:`dustmap.model.outcomes.region_key` of the three, as
        :meth:`dustmap.maps.PanelMap.region_key` (so rasters and polygons compare).
    label : str
        First outcome (``"S2"``).
    alt : str or None
        Alternative outcome of a striped region (``"B1"``), else ``None``.
    growth : str
        ``green``, ``yellow`` or ``red`` (Fig. 11 caption; D17).
    alt_growth : str or None
        Growth colour of the alternative (the colour of the stripes), else ``None``.
    """

    code: int
    label: str
    alt: str | None
    growth: str
    alt_growth: str | None = None

    @property
    def text(self) -> str:
        """``"S2"`` or ``"S2/B1"``: what Fig. 11 writes into the region."""
        return self.label if self.alt is None else f"{self.label}/{self.alt}"

    @property
    def description(self) -> str:
        """Text and growth colour, e.g. ``"S4 (yellow)"``: unique per key."""
        return f"{self.text} ({self.growth})"


@dataclass(frozen=True)
class ProbabilityRule:
    """Probability of a region's first outcome (the alternative has 1 - p).

    Attributes
    ----------
    kind : str
        ``"constant"`` (``value`` holds p; 1.0 for a certain outcome) or
        ``"mass"`` (p varies with m_p only, e.g. pP's P_stick, Sect. 4 pP, D9).
    value : float or None
        The constant p.
    source : str or None
        For ``"mass"``: the :class:`~dustmap.model.panels.PanelInputs`
        attribute that gives p(m_p) (``"p_stick_pP"``), when one matches.
    text : str
        Human-readable rule.
    """

    kind: str
    value: float | None
    source: str | None
    text: str


@dataclass(frozen=True, eq=False)
class Polygon:
    """One connected piece of a region.

    Attributes
    ----------
    exterior : ndarray, shape (k, 2)
        Outer ring of (v, m) points, counter-clockwise in log-log, not closed.
    holes : tuple of ndarray
        Inner rings, clockwise in log-log.
    area : float
        Area as a fraction of the panel (in log-log), holes subtracted.
    extent : (float, float, float, float)
        (log10 v_min, log10 v_max, log10 m_min, log10 m_max) of the panel.
    """

    exterior: np.ndarray
    holes: tuple
    area: float
    extent: tuple = field(repr=False)

    @property
    def rings(self) -> tuple:
        """Exterior, then the holes."""
        return (self.exterior,) + tuple(self.holes)

    def log_rings(self) -> list[np.ndarray]:
        """The rings in (log10 v, log10 m)."""
        return [np.log10(r) for r in self.rings]

    def frac_rings(self) -> list[np.ndarray]:
        """The rings in axes fractions (0..1 on both axes)."""
        x0, x1, y0, y1 = self.extent
        scale = np.array([x1 - x0, y1 - y0])
        return [(np.log10(r) - np.array([x0, y0])) / scale for r in self.rings]

    @cached_property
    def _anchor(self):
        from .anchors import polylabel

        (fx, fy), depth = polylabel(self.frac_rings())
        x0, x1, y0, y1 = self.extent
        return (10.0 ** (x0 + fx * (x1 - x0)), 10.0 ** (y0 + fy * (y1 - y0))), (fx, fy), depth

    @property
    def anchor(self) -> tuple[float, float]:
        """Label anchor (v, m): the centre of the largest inscribed circle in axes fractions."""
        return self._anchor[0]

    @property
    def anchor_xy(self) -> tuple[float, float]:
        """The anchor in axes fractions (x, y)."""
        return self._anchor[1]

    @property
    def anchor_depth(self) -> float:
        """Radius of that circle (axes fraction): the distance from the anchor to the border."""
        return self._anchor[2]


@dataclass(frozen=True, eq=False)
class RegionGeometry:
    """All polygons of one region key.

    Attributes
    ----------
    key : RegionKey
    polygons : tuple of Polygon
        Disjoint pieces (they may touch at single points), largest first.
    probability : ProbabilityRule
    """

    key: RegionKey
    polygons: tuple
    probability: ProbabilityRule

    @property
    def label(self) -> str:
        return self.key.label

    @property
    def alt(self) -> str | None:
        return self.key.alt

    @property
    def growth(self) -> str:
        return self.key.growth

    @property
    def text(self) -> str:
        return self.key.text

    @property
    def area(self) -> float:
        """Fraction of the panel (log-log) the region covers."""
        return float(sum(pg.area for pg in self.polygons))


@dataclass(frozen=True, eq=False)
class Boundary:
    """A threshold line: a polyline between two regions.

    Attributes
    ----------
    points : ndarray, shape (k, 2)
        (v, m) vertices; straight in log-log between them.
    left, right : RegionKey
        The regions left and right of the line, walking along ``points`` in
        (log10 v, log10 m).
    curves : tuple of str
        Names of the candidate curves its pieces lie on (``"v_s2"``,
        ``"v_frag"``, ``"exp18_edge_2"``, ``"pP_s2_mass_max"``, ...); a piece
        on several coincident curves names them all.
    closed : bool
        True for a closed loop (an island of one region inside another).
    """

    points: np.ndarray
    left: RegionKey
    right: RegionKey
    curves: tuple
    closed: bool = False

    @property
    def between(self) -> tuple[str, str]:
        """(left, right) descriptions, e.g. ``("S2/B1 (green)", "B1 (yellow)")``."""
        return (self.left.description, self.right.description)


@dataclass(frozen=True, eq=False)
class FramePiece:
    """A piece of the axes edge bounding one region (not a threshold).

    Attributes
    ----------
    points : ndarray, shape (2, 2)
        Its two ends (v, m).
    region : RegionKey
    side : str
        ``"left"`` (v_min), ``"right"`` (v_max), ``"bottom"`` (m_min) or ``"top"`` (m_max).
    """

    points: np.ndarray
    region: RegionKey
    side: str


@dataclass(frozen=True)
class CurveInfo:
    """A candidate curve and what was found about it.

    Attributes
    ----------
    name : str
        ``"v_s1"``, ``"v_s2"``, ``"v_cent"``, ``"v_s3_porous"``, ... (a
        ``PanelInputs`` threshold), a parameter name (a constant velocity or
        mass), ``"exp18_edge_<i>"``, ``"v_min"`` / ``"v_max"``.
    aliases : tuple of str
        Other candidates with the identical curve (two parameters of equal value).
    kind : str
        ``"threshold"``, ``"constant"``, ``"polygon_edge"``, ``"frame"`` or ``"mass_line"``.
    pieces : tuple of (y0, y1, slope, x0)
        Straight pieces in log-log: log10 v = x0 + slope (log10 m - y0) for
        y0 <= log10 m <= y1; the slope is the power-law exponent
        d log v / d log m (a mass line has slope inf and x0 NaN).
    sampled : bool
        True if the curve was not piecewise straight on some stretch and was
        approximated by chords there (:data:`dustmap.maps.exact.SAMPLE_TOL`).
    """

    name: str
    aliases: tuple
    kind: str
    pieces: tuple
    sampled: bool = False

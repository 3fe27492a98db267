"""Exact regime-map geometry: the regions of a Fig. 11 panel as polygons, the thresholds as polylines.

A panel (Güttler et al. 2010, Fig. 11, ``fig:colored_regimes``) shows one
collision type over projectile mass m (vertical) and velocity v
(horizontal), with the target at m_t = ratio x m_p and fixed filling
factors (docs/model.md D2).  At a fixed ratio every threshold of Sect. 3 is a
power law in m, i.e. a straight line in the plane x = log10 v, y = log10 m
(Eq. S1_threshold: slope -1/2; Eq. S2_threshold: -5/18; Eq. centrifugal: 0;
Eq. S3_threshold_porous_2: -1/2 then +1/6, one kink; the constants; the
Exp 18 polygon, straight by D18).  None of this is assumed: every curve is
evaluated with the library's own functions, its straightness is *verified*
on every slab, and a curve that is not piecewise straight for some setting is
sampled by bisection to :data:`SAMPLE_TOL` (flagged ``sampled``).

Algorithm (a vertical-slab / trapezoid decomposition, docs/maps.md Sect. 7):

1. read the candidate curves from the atoms of the panel's rule conditions
   (:mod:`~dustmap.maps.exact.curves`);
2. find the slab lines: mass limits, vertices, kinks, pairwise crossings
   polished to 1e-14 dex (:mod:`~dustmap.maps.exact.breakpoints`);
3. classify the trapezoids between neighbouring curves with the library's
   rules (:mod:`~dustmap.maps.exact.trapezoids`, :mod:`~dustmap.maps.exact.frame`);
4. merge them into polygons with holes, boundary polylines with the regions
   on either side, and axes pieces (:mod:`~dustmap.maps.exact.merge`);
5. label anchors by the largest inscribed circle (:mod:`~dustmap.maps.exact.anchors`).

Usage::

    from dustmap.maps.exact import exact_panel
    g = exact_panel("pC")
    for r in g.regions:          # r.key.text, r.growth, r.probability, r.polygons
        ...
    for b in g.boundaries:       # b.points (v, m), b.left / b.right (RegionKey), b.curves
        ...

No matplotlib here.
"""

from .anchors import polylabel
from .breakpoints import SNAP
from .curves import MAX_PIECES, SAMPLE_TOL, STRAIGHT_TOL
from .document import SCHEMA as BOUNDARIES_SCHEMA
from .document import boundaries_document
from .frame import PanelFrame
from .geometry import PanelGeometry
from .panel import exact_all, exact_panel
from .raster import rasterize
from . import shapes
from .shapes import Boundary, CurveInfo, FramePiece, GeometryError, Polygon, ProbabilityRule, RegionGeometry, RegionKey

__all__ = [
    "SNAP",
    "STRAIGHT_TOL",
    "SAMPLE_TOL",
    "MAX_PIECES",
    "PanelGeometry",
    "PanelFrame",
    "exact_panel",
    "exact_all",
    "BOUNDARIES_SCHEMA",
    "boundaries_document",
    "polylabel",
    "rasterize",
    *shapes.__all__,
]

"""The vector layers of a panel (a :class:`dustmap.maps.exact.PanelGeometry`): filled paths, stripes, exact lines, labels.

The regions are drawn as filled paths (one compound path per growth colour,
so regions of one colour show no seam where they meet), the probabilistic
regions are hatched in the colour of the alternative outcome (one compound
path per stripe colour), the boundaries are the exact polylines.  Nothing is
rasterized: a PDF or SVG contains paths only.  Each function adds its
artists to the Axes and returns them.
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import PathPatch
from matplotlib.path import Path

from ..maps.exact import PanelGeometry
from ..maps.geometry import Region
from ..model.outcomes import GROWTH
from .style import GROWTH_COLOURS, HATCH, LINE_COLOUR, LINE_WIDTH

__all__ = ["polygons_path", "vector_fill", "vector_hatch", "vector_lines", "vector_regions"]


def polygons_path(polygons) -> Path:
    """One compound path of polygons (exteriors and holes; nonzero winding keeps the holes open)."""
    verts, codes = [], []
    for pg in polygons:
        for ring in pg.rings:
            verts.extend(ring.tolist() + [ring[0].tolist()])
            codes.extend([Path.MOVETO] + [Path.LINETO] * (len(ring) - 1) + [Path.CLOSEPOLY])
    return Path(np.asarray(verts, dtype=float).reshape(-1, 2), codes)


def _by_colour(g: PanelGeometry, colour_of) -> dict[str, list]:
    groups: dict[str, list] = {}
    for r in g.regions:
        c = colour_of(r)
        if c is not None:
            groups.setdefault(c, []).extend(r.polygons)
    return groups


def vector_fill(ax, g: PanelGeometry) -> list[PathPatch]:
    """The growth colours: one filled compound path per colour (Fig. 11 caption)."""
    out = []
    for name, polys in sorted(_by_colour(g, lambda r: r.growth).items(), key=lambda kv: GROWTH.index(kv[0])):
        patch = PathPatch(polygons_path(polys), facecolor=GROWTH_COLOURS[name], edgecolor="none", linewidth=0.0, zorder=0)
        ax.add_patch(patch)
        out.append(patch)
    return out


def vector_hatch(ax, g: PanelGeometry) -> list[PathPatch]:
    """Striped regions (a probability < 1): hatch in the colour of the alternative outcome."""
    out = []
    for name, polys in sorted(_by_colour(g, lambda r: r.key.alt_growth).items(), key=lambda kv: GROWTH.index(kv[0])):
        patch = PathPatch(polygons_path(polys), facecolor="none", edgecolor=GROWTH_COLOURS[name], linewidth=0.0,
                          hatch=HATCH, zorder=1)
        ax.add_patch(patch)
        out.append(patch)
    return out


def vector_lines(ax, g: PanelGeometry) -> LineCollection:
    """The exact boundaries (threshold lines), closed loops closed."""
    lines = [np.vstack([b.points, b.points[:1]]) if b.closed else b.points for b in g.boundaries]
    lc = LineCollection(lines, colors=LINE_COLOUR, linewidths=LINE_WIDTH, capstyle="round", joinstyle="round", zorder=3)
    ax.add_collection(lc, autolim=False)
    return lc


def vector_regions(g: PanelGeometry, min_area: float) -> list[Region]:
    """One label anchor per polygon (the centre of its largest inscribed circle), largest first."""
    out = []
    for r in g.regions:
        for pg in r.polygons:
            if pg.area < min_area:
                continue
            (v, m), (x, y) = pg.anchor, pg.anchor_xy
            out.append(Region(r.label, r.alt, r.growth, r.text, float(v), float(m), float(x), float(y),
                              float(pg.anchor_depth), float(pg.area)))
    out.sort(key=lambda reg: -reg.area)
    return out

"""The raster layers of a panel (a :class:`dustmap.maps.PanelMap`): image fill, pixel-run stripes, traced lines, labels.

The previous drawing method, kept for ``dustmap map --raster`` and as the
independent picture of the exact geometry (:mod:`dustmap.plot.vector`).
Each function adds its artists to the Axes and returns them.
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.image import AxesImage
from matplotlib.patches import PathPatch
from matplotlib.path import Path

from ..maps.geometry import panel_boundaries, region_labels
from ..maps.grid import PanelMap
from ..model.outcomes import GROWTH
from .style import GROWTH_COLOURS, HATCH, LINE_COLOUR, LINE_WIDTH, PALETTE

__all__ = ["raster_fill", "raster_hatch", "raster_lines", "raster_regions"]


def raster_fill(ax, pm: PanelMap) -> AxesImage:
    """The growth colours as an image spanning the axes.

    The grid is uniform in log10 m and log10 v and spans exactly the axis
    limits, so on log axes it is uniform in axes coordinates: the image is
    placed with ``ax.transAxes`` (one image pixel per grid pixel, no
    resampling of a log grid in data space).
    """
    im = AxesImage(ax, interpolation="nearest", origin="lower", extent=(0.0, 1.0, 0.0, 1.0), transform=ax.transAxes)
    im.set_data(PALETTE[pm.growth])
    im.set_zorder(0)
    ax.add_image(im)
    return im


def _row_rectangles(mask: np.ndarray) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """Pixel-row runs of a mask, identical runs of consecutive rows merged: ((j0, j1), (i0, i1))."""
    padded = np.zeros((mask.shape[0], mask.shape[1] + 2), dtype=np.int8)
    padded[:, 1:-1] = mask
    d = np.diff(padded, axis=1)
    rows_s, cols_s = np.nonzero(d == 1)
    _, cols_e = np.nonzero(d == -1)
    runs: dict[tuple[int, int], list[int]] = {}
    order = []
    for i, j0, j1 in zip(rows_s, cols_s, cols_e):
        k = (int(j0), int(j1))
        if k in runs and runs[k][1] == i:
            runs[k][1] = i + 1
        else:
            if k in runs:
                order.append((k, tuple(runs[k])))
            runs[k] = [int(i), int(i) + 1]
    return order + [(k, tuple(v)) for k, v in runs.items()]


def raster_hatch(ax, pm: PanelMap) -> list[PathPatch]:
    """Striped regions: one compound path per alternative colour, built from pixel-row runs."""
    out = []
    me, ve = pm.mass_edges, pm.velocity_edges
    for code, name in enumerate(GROWTH):
        mask = pm.hatched & (pm.alt_growth == code)
        if not mask.any():
            continue
        verts = []
        for (j0, j1), (i0, i1) in _row_rectangles(mask):
            x0, x1, y0, y1 = ve[j0], ve[j1], me[i0], me[i1]
            verts.extend([(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)])
        codes = [Path.MOVETO, Path.LINETO, Path.LINETO, Path.LINETO, Path.CLOSEPOLY] * (len(verts) // 5)
        patch = PathPatch(Path(np.asarray(verts), codes), facecolor="none", edgecolor=GROWTH_COLOURS[name],
                          linewidth=0.0, hatch=HATCH, zorder=1)
        ax.add_patch(patch)
        out.append(patch)
    return out


def raster_lines(ax, pm: PanelMap) -> LineCollection:
    """Threshold lines traced from the raster (:func:`dustmap.maps.panel_boundaries`)."""
    lines = panel_boundaries(pm).polylines
    lc = LineCollection(lines, colors=LINE_COLOUR, linewidths=LINE_WIDTH, capstyle="round", joinstyle="round", zorder=3)
    ax.add_collection(lc, autolim=False)
    return lc


def raster_regions(pm: PanelMap, min_area: float):
    """Label anchors of the raster's connected regions (:func:`dustmap.maps.region_labels`)."""
    return region_labels(pm, min_area=min_area)

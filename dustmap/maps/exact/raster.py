"""The polygons of an exact geometry rasterized on :func:`dustmap.maps.compute_panel`'s pixel grid.

For comparisons of the exact geometry with the raster (tests, benchmarks):
the same grid (uniform in log10, pixel centres midway between edges) and the
same region key codes as :meth:`dustmap.maps.PanelMap.region_key`.
"""

from __future__ import annotations

import numpy as np

from ..planar import next_points
from .geometry import PanelGeometry

__all__ = ["rasterize"]


def _toggles(region, yc: np.ndarray, xc: np.ndarray) -> np.ndarray:
    """Per pixel row, +1 at the first pixel centre right of every ring crossing (even-odd fill)."""
    n_m, n_v = yc.size, xc.size
    tog = np.zeros((n_m, n_v + 1), dtype=np.int8)
    for pg in region.polygons:
        for ring in pg.log_rings():
            x1, y1 = ring[:, 0], ring[:, 1]
            x2, y2 = next_points(x1), next_points(y1)
            for a, b, c, d in zip(x1, y1, x2, y2):
                if b == d:
                    continue
                lo, hi = (b, d) if b < d else (d, b)
                rows = np.flatnonzero((yc >= lo) & (yc < hi))
                if rows.size:
                    cols = np.searchsorted(xc, a + (yc[rows] - b) * (c - a) / (d - b), side="left")
                    np.add.at(tog, (rows, cols), 1)
    return tog


def rasterize(geom: PanelGeometry, resolution: int) -> np.ndarray:
    """Region key codes at the pixel centres of a ``resolution`` x ``resolution`` grid, from the polygons.

    Scanline even-odd fill of every region's rings.  A pixel covered by no
    polygon is 0, one covered by two regions' polygons is -1 (neither
    happens for a correct geometry).

    Returns
    -------
    ndarray of int16, shape (resolution, resolution)
        Row = mass, column = velocity, as :class:`dustmap.maps.PanelMap`.
    """
    x0, x1, y0, y1 = geom.log_extent
    n = int(resolution)
    le_v = np.linspace(x0, x1, n + 1)
    le_m = np.linspace(y0, y1, n + 1)
    xc = 0.5 * (le_v[:-1] + le_v[1:])
    yc = 0.5 * (le_m[:-1] + le_m[1:])
    out = np.zeros((n, n), dtype=np.int16)
    count = np.zeros((n, n), dtype=np.int8)
    for r in geom.regions:
        inside = (np.cumsum(_toggles(r, yc, xc)[:, :-1], axis=1) % 2).astype(bool)
        out[inside] = r.key.code
        count += inside
    out[count > 1] = -1
    return out

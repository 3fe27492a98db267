"""Where the model is backed by experiment, on a panel: contours of the distance to the nearest Table 1 box.

``dustmap map --support``.  The distance (dex, in the log10 v - log10 m_p
plane, :func:`dustmap.maps.support.support`) is evaluated on a
:data:`SUPPORT_GRID` x :data:`SUPPORT_GRID` grid of the axes and contoured
(linear interpolation between grid points; the distance itself is exact at
every grid point).  A panel without boxes (cc) gets no contours.
"""

from __future__ import annotations

import numpy as np

from ..maps.support import support, support_boxes
from .style import SUPPORT_COLOUR, SUPPORT_LEVELS, SUPPORT_WIDTH, TICK_SIZE

__all__ = ["SUPPORT_GRID", "draw_support"]

#: Grid points per axis on which the distance is evaluated for the contours.
SUPPORT_GRID = 401


def draw_support(ax, panel, experiments=None, text: bool = True, levels=SUPPORT_LEVELS):
    """Contours of the distance to the nearest experiment box of ``panel`` (its scales must be set).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    panel : PanelGeometry or PanelMap
        Gives the panel name and the axes (``extent``).
    experiments : sequence of Experiment, optional
        Default: the packaged Table 1.
    text : bool
        Label the contours ("1 dex").
    levels : sequence of float
        Contour levels [dex].

    Returns
    -------
    ContourSet or None
        None when the panel has no experiment box; the labels (if any) are
        in its ``labelTexts``.
    """
    if not support_boxes(panel.panel, experiments):
        return None
    v0, v1, m0, m1 = panel.extent
    f = np.linspace(0.0, 1.0, SUPPORT_GRID)
    fx, fy = np.meshgrid(f, f)
    v = 10.0 ** (np.log10(v0) + fx * np.log10(v1 / v0))
    m = 10.0 ** (np.log10(m0) + fy * np.log10(m1 / m0))
    d = support(panel.panel, m, v, experiments).distance_dex
    cs = ax.contour(fx, fy, d, levels=list(levels), colors=SUPPORT_COLOUR, linewidths=SUPPORT_WIDTH,
                    linestyles="solid", transform=ax.transAxes, zorder=2)
    if text:
        ax.clabel(cs, fmt=lambda x: f"{x:g} dex", fontsize=TICK_SIZE - 1.5, inline=True, inline_spacing=2)
    return cs

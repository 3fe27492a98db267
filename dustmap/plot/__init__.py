"""Drawing the regime maps (Fig. 11) with matplotlib: the only package of dustmap that imports it.

It never imports :mod:`matplotlib.pyplot`: the functions draw onto a Figure /
Axes the caller passes in and return the artists they made::

    from dustmap.maps import exact_panel, exact_all
    from dustmap.plot import panel_figure, draw_single, composite_figure, draw_all

    fig = panel_figure()                      # one panel with title, labels, key
    draw_single(fig, exact_panel("pC"))       # the exact geometry, as vector paths
    fig.savefig("pC.png")

    fig = composite_figure()                  # the eight-panel Fig. 11
    draw_all(fig, exact_all())
    fig.savefig("fig11.pdf")

    # or onto your own Axes: draw_panel(ax, exact_panel("pP"), text=True);
    # a raster (dustmap.maps.compute_panel) is drawn as an image instead

* :mod:`~dustmap.plot.style` -- colours, sizes, fonts.
* :mod:`~dustmap.plot.panel` -- one panel onto an Axes (:func:`draw_panel`).
* :mod:`~dustmap.plot.vector` / :mod:`~dustmap.plot.raster` -- the layers of an exact / a raster panel.
* :mod:`~dustmap.plot.support` -- distance contours to the experiment boxes (``--support``).
* :mod:`~dustmap.plot.types` -- Fig. 10, the collision types (:func:`draw_types`).
* :mod:`~dustmap.plot.experiments` -- the Table 1 outlines and numbers.
* :mod:`~dustmap.plot.figures` -- figure layouts (:func:`draw_single`, :func:`draw_all`).
"""

from .figures import composite_figure, draw_all, draw_key, draw_single, panel_figure, save_metadata, settings_text
from .panel import draw_panel
from .types import TYPES_SIZE, draw_types, types_figure
from .style import BOX_DASHES, COMPOSITE_SIZE, DPI, GROWTH_COLOURS, HATCH, PANEL_AXES_RECT, PANEL_SIZE

__all__ = [
    "BOX_DASHES",
    "GROWTH_COLOURS",
    "HATCH",
    "PANEL_SIZE",
    "PANEL_AXES_RECT",
    "COMPOSITE_SIZE",
    "DPI",
    "panel_figure",
    "composite_figure",
    "draw_panel",
    "draw_key",
    "draw_all",
    "draw_single",
    "save_metadata",
    "settings_text",
    "TYPES_SIZE",
    "types_figure",
    "draw_types",
]

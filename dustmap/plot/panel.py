"""Drawing one regime-map panel (Fig. 11) onto a matplotlib Axes: fill, stripes, lines, labels, boxes.

Nothing here computes physics: the regions, boundaries, label anchors and
clipped experiment outlines all come from :mod:`dustmap.maps`.  The function
takes the Axes and returns the artists it made.

What is drawn (docs/maps.md): the growth colour of every region (green /
yellow / red, Fig. 11 caption), stripes in the colour of the alternative
outcome where a probability applies, black threshold lines where the regions
meet, the outcome name inside each region, and the Table 1 experiments as
numbered boxes (dashed: microgravity, dotted: ground-based; Exp 18 as its
polygon).  A panel is either the exact geometry
(:class:`dustmap.maps.exact.PanelGeometry`: vector paths,
:mod:`dustmap.plot.vector`) or a raster (:class:`dustmap.maps.PanelMap`: an
image, :mod:`dustmap.plot.raster`).  ``text=False`` draws the geometry only
(no text, ticks or axis labels), which renders identically across matplotlib
versions and is what the golden-image tests compare exactly.
"""

from __future__ import annotations

import numpy as np
from matplotlib.ticker import FixedLocator, LogFormatterMathtext, NullFormatter

from ..maps.boxes import experiment_shapes
from ..maps.grid import PanelMap
from ..maps.settings import panel_description
from .experiments import experiment_artists
from .style import AXIS_LABEL_SIZE, HALO, LABEL_SIZE, TICK_SIZE, XLABEL, YLABEL

__all__ = ["draw_panel", "LABEL_MIN_AREA"]

#: Regions (connected pieces) smaller than this fraction of the panel get no label.
LABEL_MIN_AREA = 2e-3


def _layers(ax, panel, text: bool) -> dict:
    """fill, hatch, lines and label anchors of a PanelGeometry (vector) or a PanelMap (raster)."""
    if isinstance(panel, PanelMap):
        from . import raster as layers

        fill, hatch, lines = layers.raster_fill(ax, panel), layers.raster_hatch(ax, panel), layers.raster_lines(ax, panel)
        regions = layers.raster_regions(panel, LABEL_MIN_AREA) if text else []
    else:
        from . import vector as layers

        fill, hatch, lines = layers.vector_fill(ax, panel), layers.vector_hatch(ax, panel), layers.vector_lines(ax, panel)
        regions = layers.vector_regions(panel, LABEL_MIN_AREA) if text else []
    return {"fill": fill, "hatch": hatch, "lines": lines, "labels": _labels(ax, regions)}


def _labels(ax, regions) -> list:
    out = []
    for r in regions:
        t = ax.text(r.x, r.y, r.text, transform=ax.transAxes, ha="center", va="center", fontsize=LABEL_SIZE,
                    fontweight="bold", color="black", zorder=6, path_effects=HALO)
        t.region = r
        out.append(t)
    return out

def _decades(lo: float, hi: float, step: int) -> list[float]:
    a, b = int(np.ceil(np.log10(lo) - 1e-9)), int(np.floor(np.log10(hi) + 1e-9))
    return [10.0**k for k in range(a, b + 1) if (k - a) % step == 0 or step == 1]


def _axes_style(ax, pm, text: bool, xlabel: bool, ylabel: bool, xticklabels: bool, yticklabels: bool):
    v0, v1, m0, m1 = pm.extent
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(v0, v1)
    ax.set_ylim(m0, m1)
    ax.set_autoscale_on(False)
    if not text:
        ax.set_axis_off()
        return
    for axis, lo, hi, step in ((ax.xaxis, v0, v1, 2), (ax.yaxis, m0, m1, 2)):
        axis.set_major_locator(FixedLocator(_decades(lo, hi, step)))
        axis.set_minor_locator(FixedLocator(_decades(lo, hi, 1)))
        axis.set_major_formatter(LogFormatterMathtext())
        axis.set_minor_formatter(NullFormatter())
    ax.tick_params(which="both", direction="in", top=True, right=True, labelsize=TICK_SIZE)
    ax.tick_params(which="major", length=3.5, width=0.6)
    ax.tick_params(which="minor", length=2.0, width=0.5)
    ax.tick_params(labelbottom=xticklabels, labelleft=yticklabels)
    for sp in ax.spines.values():
        sp.set_linewidth(0.7)
    if xlabel:
        ax.set_xlabel(XLABEL, fontsize=AXIS_LABEL_SIZE, labelpad=2)
    if ylabel:
        ax.set_ylabel(YLABEL, fontsize=AXIS_LABEL_SIZE, labelpad=2)


def _support(ax, pm, experiments, text: bool):
    """The distance contours to the boxes of the given (or the packaged) Table 1."""
    from .support import draw_support

    return draw_support(ax, pm, None if isinstance(experiments, str) or experiments is None else experiments, text)


def _title(ax, pm, title):
    """The panel name and its description (``title=True``), or the given text."""
    if title is True:
        size = "different-sized" if pm.is_different else "similar-sized"
        title = rf"$\mathbf{{{pm.panel}}}$: {panel_description(pm.panel)} ({size})"
    return ax.set_title(title, fontsize=AXIS_LABEL_SIZE, pad=3)


def _resolve_experiments(pm, experiments):
    """``None`` -> no boxes; ``"default"`` -> the packaged Table 1; else a list of Experiment."""
    if experiments is None:
        return []
    if isinstance(experiments, str):
        if experiments != "default":
            raise ValueError(f"experiments must be None, 'default' or a list of Experiment, got {experiments!r}")
        experiments = None
    return experiment_shapes(pm.panel, pm.settings, experiments)


# --------------------------------------------------------------------------
# public drawing function
# --------------------------------------------------------------------------
def draw_panel(
    ax,
    panel_map,
    experiments="default",
    text: bool = True,
    *,
    title: bool | str = True,
    xlabel: bool = True,
    ylabel: bool = True,
    xticklabels: bool = True,
    yticklabels: bool = True,
    legend: bool = False,
    support: bool = False,
) -> dict:
    """Draw one panel of Fig. 11 onto ``ax`` (its scales and limits are set here).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    panel_map : PanelGeometry or PanelMap
        The exact geometry (:func:`dustmap.maps.exact_panel`; drawn as vector
        paths) or a raster (:func:`dustmap.maps.compute_panel`; drawn as an image).
    experiments : ``"default"``, None or list of Experiment
        Boxes to draw: the packaged Table 1 (default), none, or the given
        experiments (only those assigned to this panel are drawn).
    text : bool
        False: geometry only (fill, stripes, lines, outlines; no text, ticks,
        labels, numbers, title or legend).
    title : bool or str
        True: the panel name and its description; a string: that text.
    xlabel, ylabel, xticklabels, yticklabels : bool
        Axis labels and tick labels (for shared-axes layouts).
    legend : bool
        Add the colour / hatch / box key below the axes.
    support : bool
        Add contours of the distance to the nearest experiment box
        (:func:`dustmap.plot.support.draw_support`; docs/maps.md Sect. 9).

    Returns
    -------
    dict
        ``fill`` (list of PathPatch, one per growth colour; an AxesImage for a
        raster), ``hatch`` (list of PathPatch), ``lines``
        (LineCollection), ``labels`` (list of Text, each with a ``region``
        attribute), ``experiments`` ({id: [artists]}, outlines carry a
        ``shape`` attribute), ``support`` (ContourSet or None), ``title``
        (Text or None), ``legend`` (Legend or None).
    """
    pm = panel_map
    _axes_style(ax, pm, text, xlabel, ylabel, xticklabels, yticklabels)
    artists: dict = _layers(ax, pm, text)
    artists["experiments"] = experiment_artists(ax, _resolve_experiments(pm, experiments), text)
    artists["support"] = _support(ax, pm, experiments, text) if support else None
    artists["title"] = _title(ax, pm, title) if (text and title) else None
    from .figures import draw_key  # the key belongs to the figure layouts

    key = dict(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, support=support)
    artists["legend"] = draw_key(ax, **key) if (text and legend) else None
    return artists

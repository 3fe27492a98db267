"""Drawing one regime-map panel (Fig. 11) onto a matplotlib Axes: fill, stripes, lines, labels, boxes.

Nothing here computes physics: the grids, region boundaries, label anchors
and clipped experiment outlines all come from :mod:`dustmap.maps`.  The
function takes the Axes and returns the artists it made.

What is drawn (docs/maps.md): the growth colour of every pixel (green /
yellow / red, Fig. 11 caption), stripes in the colour of the alternative
outcome where a probability applies, black threshold lines where the regions
meet, the outcome name at each region's most interior point, and the Table 1
experiments as numbered boxes (dashed: microgravity, dotted: ground-based;
Exp 18 as its polygon).  ``text=False`` draws the geometry only (no text,
ticks or axis labels), which renders identically across matplotlib versions
and is what the golden-image tests compare exactly.
"""

from __future__ import annotations

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.image import AxesImage
from matplotlib.patches import PathPatch
from matplotlib.path import Path
from matplotlib.ticker import FixedLocator, LogFormatterMathtext, NullFormatter

from ..maps.boxes import experiment_shapes
from ..maps.geometry import panel_boundaries, region_labels
from ..maps.grid import PanelMap
from ..maps.settings import panel_description
from ..model.outcomes import GROWTH
from .experiments import experiment_artists
from .style import (
    AXIS_LABEL_SIZE,
    GROWTH_COLOURS,
    HALO,
    HATCH,
    LABEL_SIZE,
    LINE_COLOUR,
    LINE_WIDTH,
    PALETTE,
    TICK_SIZE,
    XLABEL,
    YLABEL,
)

__all__ = ["draw_panel"]


# --------------------------------------------------------------------------
# pieces
# --------------------------------------------------------------------------
def _fill(ax, pm: PanelMap) -> AxesImage:
    """The growth colours as an image spanning the axes.

    The grid is uniform in log10 m and log10 v and spans exactly the axis
    limits, so on log axes it is uniform in axes coordinates: the image is
    placed with ``ax.transAxes`` (one image pixel per grid pixel, no
    resampling of a log grid in data space).
    """
    rgb = PALETTE[pm.growth]
    im = AxesImage(ax, interpolation="nearest", origin="lower", extent=(0.0, 1.0, 0.0, 1.0), transform=ax.transAxes)
    im.set_data(rgb)
    im.set_zorder(0)
    ax.add_image(im)
    return im


def _hatch(ax, pm: PanelMap) -> list[PathPatch]:
    """Striped regions: one compound path per alternative colour, built from pixel-row runs."""
    out = []
    me, ve = pm.mass_edges, pm.velocity_edges
    for code, name in enumerate(GROWTH):
        mask = pm.hatched & (pm.alt_growth == code)
        if not mask.any():
            continue
        verts = []
        padded = np.zeros((mask.shape[0], mask.shape[1] + 2), dtype=np.int8)
        padded[:, 1:-1] = mask
        d = np.diff(padded, axis=1)
        rows_s, cols_s = np.nonzero(d == 1)
        _, cols_e = np.nonzero(d == -1)
        # merge identical runs of consecutive rows into one rectangle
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
        order.extend((k, tuple(v)) for k, v in runs.items())
        for (j0, j1), (i0, i1) in order:
            x0, x1, y0, y1 = ve[j0], ve[j1], me[i0], me[i1]
            verts.extend([(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)])
        codes = [Path.MOVETO, Path.LINETO, Path.LINETO, Path.LINETO, Path.CLOSEPOLY] * (len(verts) // 5)
        patch = PathPatch(
            Path(np.asarray(verts), codes),
            facecolor="none",
            edgecolor=GROWTH_COLOURS[name],
            linewidth=0.0,
            hatch=HATCH,
            zorder=1,
        )
        ax.add_patch(patch)
        out.append(patch)
    return out


def _lines(ax, pm: PanelMap) -> LineCollection:
    """Threshold lines: where the regions meet (:func:`dustmap.maps.panel_boundaries`)."""
    lines = panel_boundaries(pm).polylines
    lc = LineCollection(lines, colors=LINE_COLOUR, linewidths=LINE_WIDTH, capstyle="round", joinstyle="round", zorder=3)
    ax.add_collection(lc, autolim=False)
    return lc


def _labels(ax, pm: PanelMap, min_area: float = 2e-3) -> list:
    out = []
    for r in region_labels(pm, min_area=min_area):
        t = ax.text(
            r.x,
            r.y,
            r.text,
            transform=ax.transAxes,
            ha="center",
            va="center",
            fontsize=LABEL_SIZE,
            fontweight="bold",
            color="black",
            zorder=6,
            path_effects=HALO,
        )
        t.region = r
        out.append(t)
    return out

def _decades(lo: float, hi: float, step: int) -> list[float]:
    a, b = int(np.ceil(np.log10(lo) - 1e-9)), int(np.floor(np.log10(hi) + 1e-9))
    return [10.0**k for k in range(a, b + 1) if (k - a) % step == 0 or step == 1]


def _axes_style(ax, pm: PanelMap, text: bool, xlabel: bool, ylabel: bool, xticklabels: bool, yticklabels: bool):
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


def _resolve_experiments(pm: PanelMap, experiments):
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
    panel_map: PanelMap,
    experiments="default",
    text: bool = True,
    *,
    title: bool | str = True,
    xlabel: bool = True,
    ylabel: bool = True,
    xticklabels: bool = True,
    yticklabels: bool = True,
    legend: bool = False,
) -> dict:
    """Draw one panel of Fig. 11 onto ``ax`` (its scales and limits are set here).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    panel_map : PanelMap
        From :func:`dustmap.maps.compute_panel`.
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

    Returns
    -------
    dict
        ``fill`` (AxesImage), ``hatch`` (list of PathPatch), ``lines``
        (LineCollection), ``labels`` (list of Text, each with a ``region``
        attribute), ``experiments`` ({id: [artists]}, outlines carry a
        ``shape`` attribute), ``title`` (Text or None), ``legend`` (Legend or
        None).
    """
    pm = panel_map
    _axes_style(ax, pm, text, xlabel, ylabel, xticklabels, yticklabels)
    artists: dict = {}
    artists["fill"] = _fill(ax, pm)
    artists["hatch"] = _hatch(ax, pm)
    artists["lines"] = _lines(ax, pm)
    artists["labels"] = _labels(ax, pm) if text else []
    artists["experiments"] = experiment_artists(ax, _resolve_experiments(pm, experiments), text)
    artists["title"] = None
    if text and title:
        if title is True:
            size = "different-sized" if pm.is_different else "similar-sized"
            title = rf"$\mathbf{{{pm.panel}}}$: {panel_description(pm.panel)} ({size})"
        artists["title"] = ax.set_title(title, fontsize=AXIS_LABEL_SIZE, pad=3)
    from .figures import draw_key  # the key belongs to the figure layouts

    artists["legend"] = draw_key(ax, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2) if (text and legend) else None
    return artists

"""Drawing collisions onto the regime maps: a weighted density over a panel, with a log colour bar and the held-fixed note.

:func:`draw_overlay` draws one :class:`~dustmap.maps.overlay.PanelDensity`
onto an Axes that already shows the panel's map (the axes are log v by log
m_p, as :func:`dustmap.plot.panel.draw_panel` sets them up);
:func:`overlay_figure` does it for every panel of a figure drawn by
:func:`~dustmap.plot.figures.draw_single` or
:func:`~dustmap.plot.figures.draw_all` and states the background's held-fixed
assumption on the figure.  Bins without collisions stay transparent;
densities more than ``dynamic_range`` below a panel's maximum are drawn in
the lowest colour.  No pyplot: the functions take the Axes/Figure and return
their artists.
"""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import ListedColormap, LogNorm

from ..maps.overlay import PanelDensity, background_note
from .style import HALO, TICK_SIZE

__all__ = ["OVERLAY_CMAP", "OVERLAY_ALPHA", "DYNAMIC_RANGE", "NOTE_HEIGHT", "draw_overlay", "make_room_on_top", "overlay_figure"]

#: Colour map and opacity of the density: blues (a hue the growth colours do not use), from a
#: mid-light blue (least weight) to a dark one (most), so that every bin stands out on the pastel background.
OVERLAY_CMAP = ListedColormap(colormaps["Blues"](np.linspace(0.3, 1.0, 256)), name="dustmap_overlay")
OVERLAY_ALPHA = 0.9
#: Densities below max / DYNAMIC_RANGE share the lowest colour.
DYNAMIC_RANGE = 1e6
#: The colour bar: inset of the panel's axes (axes fractions), vertical, in the lower right corner
#: (high velocities of small masses, where a disk's collisions are rare).
_CBAR_RECT = (0.905, 0.05, 0.028, 0.42)
#: Below this panel maximum the density is drawn relative to it (matplotlib's colour bar treats a range
#: of values below ~1e-287 as singular).
_TINY = 1e-250
#: Height [inches] added on top of a figure for the held-fixed note.
NOTE_HEIGHT = 0.42


def draw_overlay(ax, density: PanelDensity, *, cax=None, dynamic_range: float = DYNAMIC_RANGE,
                 label: str = "weight share per dex$^2$", colorbar: bool = True) -> dict:
    """Draw ``density`` onto ``ax``; return ``{"mesh", "colorbar", "cax"}`` (mesh None if the panel has no collisions).

    ``cax``: the Axes of the colour bar (default: an inset at the right edge of ``ax``).
    """
    d = np.asarray(density.density, dtype=float)
    if not (np.all(np.isfinite(d)) and np.all(d >= 0)):
        raise ValueError(f"{density.panel}: the density must be finite and >= 0")
    if not (np.isfinite(dynamic_range) and dynamic_range >= 1):
        raise ValueError(f"dynamic_range must be a finite number >= 1, got {dynamic_range!r}")
    out = {"mesh": None, "colorbar": None, "cax": None}
    if not (d > 0).any():
        return out
    vmax = float(d.max())
    if vmax < _TINY:  # a panel of a tiny share of the weight: matplotlib's colour bar takes a range that
        d = d / vmax  # small for a singular one (-0.1 .. 0.1, "Invalid vmin or vmax"); draw it relative
        label = f"{label} / {vmax:.3g}"
        vmax = 1.0
    norm = LogNorm(vmin=vmax / dynamic_range, vmax=vmax, clip=True)
    masked = np.ma.masked_where(d <= 0, d)
    mesh = ax.pcolormesh(density.v_edges, density.m_edges, masked, cmap=OVERLAY_CMAP, norm=norm,
                         alpha=OVERLAY_ALPHA, shading="flat", zorder=6, rasterized=True, linewidth=0)
    out["mesh"] = mesh
    if colorbar:
        cax = ax.inset_axes(_CBAR_RECT) if cax is None else cax
        cb = ax.figure.colorbar(mesh, cax=cax, orientation="vertical")
        cb.ax.tick_params(labelsize=TICK_SIZE - 1.5, direction="in", left=True, right=False, labelleft=True,
                          labelright=False)
        for t in cb.ax.get_yticklabels():
            t.set_path_effects(HALO)
        cb.set_label(label, fontsize=TICK_SIZE - 1.5, labelpad=1.5)
        cb.ax.yaxis.set_label_position("left")
        cb.ax.set_zorder(9)
        out["colorbar"], out["cax"] = cb, cax
    return out


def _axes_of(artists: dict, panels) -> dict:
    """panel -> Axes of the artists of draw_single (one panel) or draw_all (all)."""
    if "axes" in artists:
        (name,) = panels
        return {name: artists["axes"]}
    return {name: artists[name]["axes"] for name in panels}


def make_room_on_top(fig, inches: float) -> None:
    """Make ``fig`` taller by ``inches`` at the top, keeping everything drawn at its place in inches."""
    w, h = fig.get_size_inches()
    f = h / (h + inches)
    fig.set_size_inches(w, h + inches)
    for ax in fig.axes:
        if ax.get_axes_locator() is None and getattr(ax, "_colorbar", None) is None and ax.get_label() != "<colorbar>":
            x0, y0, aw, ah = ax.get_position().bounds
            ax.set_position((x0, y0 * f, aw, ah * f))
    for t in fig.texts:
        x, y = t.get_position()
        t.set_position((x, y * f))
    for leg in fig.legends:
        box = leg.get_bbox_to_anchor().transformed(fig.transFigure.inverted())
        leg.set_bbox_to_anchor((box.x0, box.y0 * f, box.width, box.height * f), transform=fig.transFigure)


def overlay_figure(fig, artists: dict, overlay, panels, *, dynamic_range: float = DYNAMIC_RANGE,
                   source: str = "") -> dict:
    """Overlay every panel of ``panels`` of a figure drawn by draw_single / draw_all, and state the background.

    ``overlay``: a :class:`~dustmap.maps.overlay.Overlay`; ``source``: text
    naming the collisions and their weight, put first in the note.  The
    figure is made :data:`NOTE_HEIGHT` taller for the note, everything else
    keeps its place.  Returns panel -> the :func:`draw_overlay` artists,
    plus ``"note"``.
    """
    axes = _axes_of(artists, list(panels))
    make_room_on_top(fig, NOTE_HEIGHT)
    out = {name: draw_overlay(ax, overlay.panel(name), dynamic_range=dynamic_range) for name, ax in axes.items()}
    note = background_note(axes, overlay.settings)
    if source:
        note = f"Collisions: {source}. " + note
    h = fig.get_size_inches()[1]
    out["note"] = fig.text(0.02, 1.0 - 0.04 / h, note, ha="left", va="top", fontsize=TICK_SIZE - 1.5, color="0.2",
                           wrap=True)
    return out

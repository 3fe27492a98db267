"""Figure layouts of the regime maps: one panel with its key, and the eight-panel Fig. 11.

This package never imports :mod:`matplotlib.pyplot`: the functions draw onto a
Figure the caller passes in and return the artists they made.  Use
:func:`panel_figure` / :func:`composite_figure` for a bare
:class:`matplotlib.figure.Figure` of the fixed size, and ``fig.savefig`` to
write it (the format follows the file suffix).  Fixed manual layout (figure
fractions; no tight or constrained layout), so the golden images are stable.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..maps.settings import PANEL_GRID, PANEL_ORDER
from .panel import draw_panel
from .style import (
    BOX_COLOUR,
    BOX_DASHES,
    BOX_WIDTH,
    COMPOSITE_SIZE,
    DPI,
    GROWTH_COLOURS,
    HATCH,
    LINE_COLOUR,
    LINE_WIDTH,
    PANEL_AXES_RECT,
    PANEL_SIZE,
    SUPPORT_COLOUR,
    SUPPORT_WIDTH,
    TICK_SIZE,
)

__all__ = [
    "panel_figure",
    "composite_figure",
    "draw_key",
    "draw_all",
    "draw_single",
    "settings_text",
    "save_metadata",
]


def panel_figure(dpi: float = DPI) -> Figure:
    """A bare Figure of :data:`PANEL_SIZE` for one panel (add the axes at :data:`PANEL_AXES_RECT`)."""
    return Figure(figsize=PANEL_SIZE, dpi=dpi)


def composite_figure(dpi: float = DPI) -> Figure:
    """A bare Figure of :data:`COMPOSITE_SIZE` for :func:`draw_all`."""
    return Figure(figsize=COMPOSITE_SIZE, dpi=dpi)


def _key_handles(support: bool = False):
    h = [
        Patch(facecolor=GROWTH_COLOURS["green"], edgecolor=LINE_COLOUR, linewidth=0.5, label="growth: target gains mass"),
        Patch(facecolor=GROWTH_COLOURS["yellow"], edgecolor=LINE_COLOUR, linewidth=0.5, label="neutral: target mass conserved"),
        Patch(facecolor=GROWTH_COLOURS["red"], edgecolor=LINE_COLOUR, linewidth=0.5, label="mass loss: target loses mass"),
        Patch(facecolor=GROWTH_COLOURS["green"], edgecolor=GROWTH_COLOURS["red"], hatch=HATCH, linewidth=0.0,
              label="striped: probability P < 1\n(stripes: colour of the alternative)"),
        Line2D([], [], color=LINE_COLOUR, linewidth=LINE_WIDTH, label="threshold between outcomes"),
        Line2D([], [], color=BOX_COLOUR, linewidth=BOX_WIDTH, linestyle=BOX_DASHES["dashed"], label="experiment (microgravity)"),
        Line2D([], [], color=BOX_COLOUR, linewidth=BOX_WIDTH, linestyle=BOX_DASHES["dotted"], label="experiment (ground-based)"),
    ]
    if support:
        h.append(Line2D([], [], color=SUPPORT_COLOUR, linewidth=SUPPORT_WIDTH, linestyle="solid",
                        label="distance to the nearest experiment [dex]"))
    return h


def draw_key(target, support: bool = False, **kwargs):
    """Legend of growth colours, stripes, threshold lines and box styles (and the support contours) on an Axes or Figure."""
    opts = dict(fontsize=TICK_SIZE, frameon=False, handlelength=2.2, handleheight=1.1, columnspacing=1.5, borderaxespad=0.0)
    opts.update(kwargs)
    return target.legend(handles=_key_handles(support), **opts)


def _grid_rects(left=0.105, right=0.985, bottom=0.095, top=0.945, wspace=0.05, hspace=0.034):
    """Axes rectangles (figure fractions) of the 4 x 2 grid, row by row."""
    w = (right - left - wspace) / 2
    h = (top - bottom - 3 * hspace) / 4
    rects = []
    for r in range(4):
        y = top - (r + 1) * h - r * hspace
        for c in range(2):
            rects.append((left + c * (w + wspace), y, w, h))
    return rects


def draw_all(fig: Figure, maps: Mapping, experiments="default", text: bool = True, support: bool = False) -> dict:
    """The eight-panel Fig. 11 on ``fig`` (use :func:`composite_figure`).

    ``maps`` holds the eight panels as exact geometries
    (:func:`dustmap.maps.exact_all`, drawn as vector paths) or rasters
    (:func:`dustmap.maps.compute_all`); ``support`` adds the distance contours.

    Layout as the paper: similar-sized types in the left column,
    different-sized in the right, each row pairing a type with its
    different-sized counterpart (pp | pP, cc | cC, cp | cP, pc | pC).  Fixed
    manual layout (figure fractions; no tight/constrained layout).

    Returns
    -------
    dict
        panel name -> the :func:`draw_panel` artists (plus ``"axes"``), and
        ``"legend"`` / ``"headers"`` for the figure-level key and column
        titles.
    """
    missing = [p for p in PANEL_ORDER if p not in maps]
    if missing:
        raise ValueError(f"draw_all needs all eight panels; missing {', '.join(missing)}")
    out: dict = {}
    rects = _grid_rects()
    for k, name in enumerate(PANEL_ORDER):
        r, c = divmod(k, 2)
        ax = fig.add_axes(rects[k])
        arts = draw_panel(
            ax, maps[name], experiments, text, title=False,
            xlabel=(r == 3), ylabel=(c == 0), xticklabels=(r == 3), yticklabels=(c == 0), support=support,
        )
        if text:
            arts["title"] = ax.text(
                0.025, 0.975, name, transform=ax.transAxes, ha="left", va="top", fontsize=9, fontweight="bold",
                zorder=8, bbox=dict(boxstyle="square,pad=0.2", facecolor="white", edgecolor=LINE_COLOUR, linewidth=0.5),
            )
        arts["axes"] = ax
        out[name] = arts
    out["legend"] = None
    out["headers"] = []
    if text:
        pm_s, pm_d = maps[PANEL_GRID[0][0]], maps[PANEL_GRID[0][1]]
        for c, pm in enumerate((pm_s, pm_d)):
            x0, y0, w, h = rects[c]
            ratio = _ratio_text(pm.ratio)
            sep = r"\," if ratio else ""
            kind = "different-sized" if pm.is_different else "similar-sized"
            out["headers"].append(
                fig.text(x0 + w / 2, y0 + h + 0.006, rf"{kind} ($m_\mathrm{{t}} = {ratio}{sep}m_\mathrm{{p}}$)",
                         ha="center", va="bottom", fontsize=9)
            )
        out["legend"] = draw_key(fig, support=support, loc="lower center", bbox_to_anchor=(0.545, 0.004), ncol=3)
        out["settings"] = fig.text(0.545, 0.988, settings_text(pm_s), ha="center", va="top", fontsize=7.5, color="0.25")
    return out


def settings_text(pm) -> str:
    """The assumptions a map holds fixed, for its caption (docs/model.md D2, D5)."""
    p = pm.params
    return (
        rf"$\phi_\mathrm{{porous}} = {pm.settings.phi_porous:g}$, $\phi_\mathrm{{compact}} = {pm.settings.phi_compact:g}$, "
        rf"$r_\mathrm{{m}} = {pm.r_m:g}$, $\varepsilon = {p.epsilon:g}$, $\phi_\mathrm{{c}} = {p.phi_c:g}$"
        + ("" if p.source.endswith("guettler2010.yaml") else " (custom parameters)")
    )


def _ratio_text(ratio: float) -> str:
    if ratio == 1:
        return ""
    k = np.log10(ratio)
    if abs(k - round(k)) < 1e-12:
        return rf"10^{{{int(round(k))}}}"
    return f"{ratio:g}"


def draw_single(fig: Figure, panel_map, experiments="default", text: bool = True, support: bool = False) -> dict:
    """One panel (a PanelGeometry or a PanelMap) with title, axis labels and the key on ``fig`` (use :func:`panel_figure`)."""
    ax = fig.add_axes(PANEL_AXES_RECT)
    arts = draw_panel(ax, panel_map, experiments, text, legend=text, support=support)
    arts["axes"] = ax
    if text:
        ratio = _ratio_text(panel_map.ratio)
        sep = r"\," if ratio else ""
        mt = rf"$m_\mathrm{{t}} = {ratio}{sep}m_\mathrm{{p}}$"
        arts["settings"] = fig.text(0.5, 0.006, mt + ", " + settings_text(panel_map), ha="center", va="bottom", fontsize=7, color="0.25")
    return arts


def save_metadata(fmt: str) -> dict:
    """``savefig`` metadata that keeps the written file reproducible (no creation date)."""
    return {"pdf": {"CreationDate": None}, "svg": {"Date": None}}.get(fmt, {})

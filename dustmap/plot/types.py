"""Fig. 10 of the paper, quantitative: the collision type of a pair (phi_p, phi_t), similar- and different-sized.

``dustmap map --types``.  Two panels of projectile against target filling
factor: left for m_p <= m_t <= r_m m_p (similar-sized), right for
m_t > r_m m_p (different-sized), Sect. 4 and ``fig:categorization``.  The
regions come from :func:`dustmap.maps.types.type_regions` (split at phi_c of
the parameter set, named by the library's ``collision_type``), so the
figure follows ``--params``, ``--set`` and ``--rm``; the filling factors the
maps hold fixed (D2) are marked.  Drawn onto a Figure passed in; the
artists are returned.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from ..maps.settings import MapSettings
from ..maps.types import TypeMap, type_regions
from .style import AXIS_LABEL_SIZE, BOX_COLOUR, DPI, HALO, LINE_COLOUR, TICK_SIZE, TYPE_COLOURS

__all__ = ["TYPES_SIZE", "types_figure", "draw_types"]

#: Figure size of ``--types`` (inches).
TYPES_SIZE = (7.2, 4.0)
_RECTS = ((0.085, 0.2, 0.4, 0.62), (0.565, 0.2, 0.4, 0.62))


def types_figure(dpi: float = DPI) -> Figure:
    """A bare Figure of :data:`TYPES_SIZE` for :func:`draw_types`."""
    return Figure(figsize=TYPES_SIZE, dpi=dpi)


def _panel(ax, tm: TypeMap, regions, text: bool) -> dict:
    """One panel: the four type rectangles, the phi_c lines, the maps' filling factors."""
    arts: dict = {"quadrants": [], "labels": [], "phi_c": [], "maps": None}
    for r in regions:
        (x0, x1), (y0, y1) = r.phi_p, r.phi_t
        rect = Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor=TYPE_COLOURS[r.name.lower()], edgecolor="none", zorder=0)
        rect.type_name = r.name
        ax.add_patch(rect)
        arts["quadrants"].append(rect)
        if text:
            t = ax.text(0.5 * (x0 + x1), y0 + 0.75 * (y1 - y0), rf"$\mathbf{{{r.name}}}$" + "\n" + r.description.replace(", ", ",\n"),
                        ha="center", va="center", fontsize=TICK_SIZE, zorder=3, path_effects=HALO)
            t.type_name = r.name
            arts["labels"].append(t)
    arts["phi_c"] = [ax.axvline(tm.phi_c, color=LINE_COLOUR, lw=0.9, ls="--", zorder=2),
                     ax.axhline(tm.phi_c, color=LINE_COLOUR, lw=0.9, ls="--", zorder=2)]
    fx, fy = np.meshgrid([tm.phi_porous, tm.phi_compact], [tm.phi_porous, tm.phi_compact])
    arts["maps"] = ax.scatter(fx.ravel(), fy.ravel(), s=14, color=BOX_COLOUR, marker="o", zorder=4)
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(0.0, 1.0)
    ax.set_autoscale_on(False)
    if not text:
        ax.set_axis_off()
        return arts
    ax.set_xlabel(r"projectile filling factor $\phi_\mathrm{p}$", fontsize=AXIS_LABEL_SIZE)
    ax.set_ylabel(r"target filling factor $\phi_\mathrm{t}$", fontsize=AXIS_LABEL_SIZE)
    ax.tick_params(labelsize=TICK_SIZE, direction="in", top=True, right=True)
    ax.text(tm.phi_c, 1.01, rf"$\phi_\mathrm{{c}} = {tm.phi_c:g}$", ha="center", va="bottom", fontsize=TICK_SIZE,
            transform=ax.get_xaxis_transform())
    return arts


def draw_types(fig: Figure, params=None, settings: MapSettings | None = None, text: bool = True) -> dict:
    """Fig. 10 on ``fig`` (use :func:`types_figure`): the eight collision types over (phi_p, phi_t).

    Parameters
    ----------
    fig : Figure
    params : Params, optional
        phi_c and r_m come from here (``settings.r_m`` overrides r_m, as ``--rm``); default the Güttler et al. (2010) set.
    settings : MapSettings, optional
        The maps' mass ratios (each panel is evaluated at one) and filling
        factors (marked); validated against ``params``.
    text : bool
        False: the quadrants and lines only.

    Returns
    -------
    dict
        ``"similar"`` and ``"different"``: per panel ``axes``, ``quadrants``
        (Rectangles with a ``type_name``), ``labels``, ``phi_c`` (the two
        lines), ``maps`` (the marked filling factors); ``"titles"``,
        ``"note"`` and ``"types"`` (the :class:`~dustmap.maps.types.TypeMap` drawn).
    """
    s = MapSettings() if settings is None else settings
    tm = type_regions(params, s)
    r_m = tm.r_m
    out: dict = {"titles": [], "note": None, "types": tm}
    heads = {
        "similar": rf"similar-sized: $m_\mathrm{{p}} \leq m_\mathrm{{t}} \leq r_\mathrm{{m}}\,m_\mathrm{{p}}$ ($r_\mathrm{{m}} = {r_m:g}$)",
        "different": rf"different-sized: $m_\mathrm{{t}} > r_\mathrm{{m}}\,m_\mathrm{{p}}$ ($r_\mathrm{{m}} = {r_m:g}$)",
    }
    for rect, key in zip(_RECTS, ("similar", "different")):
        ax = fig.add_axes(rect)
        out[key] = {"axes": ax, **_panel(ax, tm, getattr(tm, key), text)}
        if text:
            out["titles"].append(ax.set_title(heads[key], fontsize=AXIS_LABEL_SIZE, pad=14))
    if text:
        out["note"] = fig.text(
            0.5, 0.03,
            r"porous: $\phi < \phi_\mathrm{c}$, compact: $\phi \geq \phi_\mathrm{c}$ (Sect. 4).  Dots: the filling "
            rf"factors of the maps ({s.phi_porous:g}, {s.phi_compact:g}; D2).  At $m_\mathrm{{t}} = m_\mathrm{{p}}$ the "
            "more porous body is the projectile (D16),\nso cp needs $m_\\mathrm{t} > m_\\mathrm{p}$.  "
            "The projectile is the less massive body (Sect. 3).",
            ha="center", va="bottom", fontsize=TICK_SIZE - 0.5, color="0.25",
        )
    return out

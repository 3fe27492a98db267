"""Fig. 10 of the paper, quantitative: the collision type of a pair (phi_p, phi_t), similar- and different-sized.

``dustmap map --types``.  Two panels of projectile against target filling
factor: left for m_p <= m_t <= r_m m_p (similar-sized), right for
m_t > r_m m_p (different-sized), Sect. 4 and ``fig:categorization``.  The
quadrants are split at phi_c of the parameter set; each is labelled with the
type :func:`dustmap.model.collision_types.collision_type` gives at its centre
(with the maps' mass ratios), so the figure follows ``--params``, ``--set``
and ``--rm``.  The filling factors the maps hold fixed (D2) are marked.
Drawn onto a Figure passed in; the artists are returned.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from ..maps.settings import MapSettings, validate_settings
from ..model.collision_types import TYPES, collision_type, type_description
from .style import AXIS_LABEL_SIZE, BOX_COLOUR, DPI, HALO, LINE_COLOUR, TICK_SIZE, TYPE_COLOURS

__all__ = ["TYPES_SIZE", "types_figure", "draw_types"]

#: Figure size of ``--types`` (inches).
TYPES_SIZE = (7.2, 4.0)
_RECTS = ((0.085, 0.2, 0.4, 0.62), (0.565, 0.2, 0.4, 0.62))


def types_figure(dpi: float = DPI) -> Figure:
    """A bare Figure of :data:`TYPES_SIZE` for :func:`draw_types`."""
    return Figure(figsize=TYPES_SIZE, dpi=dpi)


def _quadrants(phi_c: float):
    """(x0, x1, y0, y1) of the four porosity quadrants of (phi_p, phi_t) in [0, 1]^2."""
    cuts = ((0.0, phi_c), (phi_c, 1.0))
    return [(x0, x1, y0, y1) for (x0, x1) in cuts for (y0, y1) in cuts if x1 > x0 and y1 > y0]


def _panel(ax, p, r_m: float, ratio: float, settings: MapSettings, text: bool) -> dict:
    """One panel: the four quadrants at mass ratio ``ratio``, phi_c lines, the maps' filling factors."""
    arts: dict = {"quadrants": [], "labels": [], "phi_c": [], "maps": None}
    for x0, x1, y0, y1 in _quadrants(p.phi_c):
        name = TYPES[int(collision_type(1.0, ratio, 0.5 * (x0 + x1), 0.5 * (y0 + y1), p, r_m))]
        rect = Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor=TYPE_COLOURS[name.lower()], edgecolor="none", zorder=0)
        rect.type_name = name
        ax.add_patch(rect)
        arts["quadrants"].append(rect)
        if text:
            words = type_description(name, size=False).replace(", ", ",\n")
            t = ax.text(0.5 * (x0 + x1), y0 + 0.75 * (y1 - y0), rf"$\mathbf{{{name}}}$" + "\n" + words, ha="center",
                        va="center", fontsize=TICK_SIZE, zorder=3, path_effects=HALO)
            t.type_name = name
            arts["labels"].append(t)
    arts["phi_c"] = [ax.axvline(p.phi_c, color=LINE_COLOUR, lw=0.9, ls="--", zorder=2),
                     ax.axhline(p.phi_c, color=LINE_COLOUR, lw=0.9, ls="--", zorder=2)]
    phis = np.array([settings.phi_porous, settings.phi_compact])
    fx, fy = np.meshgrid(phis, phis)
    arts["maps"] = ax.scatter(fx.ravel(), fy.ravel(), s=14, color=BOX_COLOUR, marker="o", zorder=4)
    ax.set_xlim(0.0, 1.0)
    ax.set_ylim(0.0, 1.0)
    ax.set_autoscale_on(False)
    if text:
        ax.set_xlabel(r"projectile filling factor $\phi_\mathrm{p}$", fontsize=AXIS_LABEL_SIZE)
        ax.set_ylabel(r"target filling factor $\phi_\mathrm{t}$", fontsize=AXIS_LABEL_SIZE)
        ax.tick_params(labelsize=TICK_SIZE, direction="in", top=True, right=True)
        ax.text(p.phi_c, 1.01, rf"$\phi_\mathrm{{c}} = {p.phi_c:g}$", ha="center", va="bottom", fontsize=TICK_SIZE,
                transform=ax.get_xaxis_transform())
    else:
        ax.set_axis_off()
    return arts


def draw_types(fig: Figure, params, settings: MapSettings | None = None, text: bool = True) -> dict:
    """Fig. 10 on ``fig`` (use :func:`types_figure`): the eight collision types over (phi_p, phi_t).

    Parameters
    ----------
    fig : Figure
    params : Params
        phi_c and r_m come from here (``settings.r_m`` overrides r_m, as ``--rm``).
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
        lines), ``maps`` (the marked filling factors); ``"titles"``, ``"note"``.
    """
    s = MapSettings() if settings is None else settings
    r_m = validate_settings(s, params)
    out: dict = {"titles": [], "note": None}
    heads = {
        "similar": rf"similar-sized: $m_\mathrm{{p}} \leq m_\mathrm{{t}} \leq r_\mathrm{{m}}\,m_\mathrm{{p}}$ ($r_\mathrm{{m}} = {r_m:g}$)",
        "different": rf"different-sized: $m_\mathrm{{t}} > r_\mathrm{{m}}\,m_\mathrm{{p}}$ ($r_\mathrm{{m}} = {r_m:g}$)",
    }
    for rect, key, ratio in zip(_RECTS, ("similar", "different"), (s.ratio_similar, s.ratio_different)):
        ax = fig.add_axes(rect)
        out[key] = {"axes": ax, **_panel(ax, params, r_m, float(ratio), s, text)}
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

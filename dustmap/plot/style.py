"""Fixed style of the regime maps: colours, hatch, line widths, figure sizes, fonts.

Constants only (plus the text halo); every drawing module of :mod:`dustmap.plot`
takes its look from here, so a figure's appearance is changed in one place.
"""

from __future__ import annotations

import numpy as np
from matplotlib import patheffects

from ..model.outcomes import GROWTH

__all__ = [
    "GROWTH_COLOURS",
    "HATCH",
    "LINE_COLOUR",
    "LINE_WIDTH",
    "BOX_COLOUR",
    "BOX_WIDTH",
    "BOX_DASHES",
    "PANEL_SIZE",
    "PANEL_AXES_RECT",
    "COMPOSITE_SIZE",
    "DPI",
    "PALETTE",
    "LABEL_SIZE",
    "NUMBER_SIZE",
    "TICK_SIZE",
    "AXIS_LABEL_SIZE",
    "XLABEL",
    "YLABEL",
    "HALO",
    "SUPPORT_COLOUR",
    "SUPPORT_WIDTH",
    "SUPPORT_LEVELS",
    "TYPE_COLOURS",
]

#: Fill colour per growth class (Fig. 11 caption: green growth, yellow
#: neutral, red mass loss).
GROWTH_COLOURS: dict[str, str] = {"green": "#8fcf7f", "yellow": "#f5e07a", "red": "#ee8a78"}
#: Hatch of the striped (probabilistic) regions; stripes in the colour of the
#: alternative outcome.
HATCH = "////"
#: Threshold lines.
LINE_COLOUR = "#202020"
LINE_WIDTH = 0.7
#: Experiment outlines.
BOX_COLOUR = "#1b2a6b"
BOX_WIDTH = 0.9
BOX_DASHES = {"dashed": (0, (4.0, 2.0)), "dotted": (0, (1.0, 1.5))}
#: Contours of the distance to the nearest experiment box (``--support``), in dex.
SUPPORT_COLOUR = "#6a3d9a"
SUPPORT_WIDTH = 0.55
SUPPORT_LEVELS = (0.5, 1.0, 2.0, 4.0)
#: Fig. 10 (``--types``): one fill per porosity combination (projectile, target).
TYPE_COLOURS = {"pp": "#cfe3f4", "pc": "#f6dcc4", "cp": "#e2d4ef", "cc": "#d9d9d9"}

#: Single-panel figure (inches), its axes rectangle (figure fractions) and
#: the composite figure size; all drawn at :data:`DPI` by default.
PANEL_SIZE = (5.0, 5.2)
PANEL_AXES_RECT = (0.14, 0.265, 0.82, 0.68)
COMPOSITE_SIZE = (7.2, 10.6)
DPI = 200

RGB = {name: tuple(int(c[i : i + 2], 16) for i in (1, 3, 5)) for name, c in GROWTH_COLOURS.items()}
PALETTE = np.array([RGB[g] for g in GROWTH], dtype=np.uint8)  # index = growth code
LABEL_SIZE = 8.0
NUMBER_SIZE = 6.0
TICK_SIZE = 7.0
AXIS_LABEL_SIZE = 8.0
XLABEL = r"collision velocity $v$ [cm s$^{-1}$]"
YLABEL = r"projectile mass $m_\mathrm{p}$ [g]"
HALO = [patheffects.withStroke(linewidth=2.0, foreground="white")]


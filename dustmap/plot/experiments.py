"""Drawing the Table 1 experiments on a panel: outlines (dashed: microgravity, dotted: ground-based), numbers, off-scale arrows.

The shapes come from :func:`dustmap.maps.boxes.experiment_shapes`; numbers are
placed at a free corner of each (cluster of) outline(s).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon, Rectangle
from matplotlib.transforms import ScaledTranslation

from ..maps.boxes import ExperimentShape
from .style import BOX_COLOUR, BOX_DASHES, BOX_WIDTH, HALO, NUMBER_SIZE

__all__ = ["experiment_artists"]


def experiment_artists(ax, shapes: Sequence[ExperimentShape], text: bool, occupied: list | None = None) -> dict[int, list]:
    """Outlines of the experiments (and, with ``text``, their numbers)."""
    out: dict[int, list] = {}
    by_id: dict[int, list[ExperimentShape]] = {}
    for s in shapes:
        by_id.setdefault(s.exp_id, []).append(s)
    occupied = [] if occupied is None else occupied
    for exp_id, group in by_id.items():
        arts = []
        for s in group:
            style = dict(
                edgecolor=BOX_COLOUR,
                linewidth=BOX_WIDTH,
                linestyle=BOX_DASHES[s.line],
                fill=False,
                zorder=4,
            )
            if s.kind == "box":
                (v0, m0), _, (v1, m1), _ = s.vertices
                a = Rectangle((v0, m0), v1 - v0, m1 - m0, **style)
                ax.add_patch(a)
            elif s.kind == "polygon":
                a = Polygon(np.asarray(s.vertices), closed=True, **style)
                ax.add_patch(a)
            else:  # a single-mass line, or a row beyond an axis drawn on the edge
                (v0, m0), (v1, m1) = s.vertices
                a = Line2D(
                    [v0, v1],
                    [m0, m1],
                    color=BOX_COLOUR,
                    linewidth=1.5 * BOX_WIDTH if s.kind == "edge" else BOX_WIDTH,
                    linestyle=BOX_DASHES[s.line],
                    zorder=4,
                    dash_capstyle="butt",
                )
                if s.kind == "edge":  # just inside the axes, off the spine
                    dx, dy = {"below": (0, 1), "above": (0, -1), "left": (1, 0), "right": (-1, 0)}[s.offscale]
                    a.set_transform(ax.transData + ScaledTranslation(1.5 * dx / 72, 1.5 * dy / 72, ax.figure.dpi_scale_trans))
                ax.add_line(a)
            a.shape = s
            arts.append(a)
            if s.kind == "edge":
                arts.append(_offscale_arrow(ax, s))
        if text:
            for cluster in _clusters(group):
                arts.append(_number(ax, exp_id, cluster, occupied))
        out[exp_id] = arts
    return out


def _offscale_arrow(ax, s: ExperimentShape):
    """An arrow at an edge-drawn row, pointing off the axes where the row really lies."""
    (v0, m0), (v1, m1) = s.vertices
    vx = float(np.sqrt(v0 * v1))
    my = float(np.sqrt(m0 * m1))
    direction = {"below": (0, -1), "above": (0, 1), "left": (-1, 0), "right": (1, 0)}[s.offscale]
    tail = (-10.0 * direction[0], -10.0 * direction[1])
    a = ax.annotate(
        "",
        xy=(vx, my),
        xytext=tail,
        textcoords="offset points",
        arrowprops=dict(arrowstyle="-|>", color=BOX_COLOUR, linewidth=0.9, mutation_scale=6, shrinkA=0, shrinkB=0),
        annotation_clip=False,
        zorder=5,
    )
    a.shape = s
    return a


def _touch(a, b) -> bool:
    return a[0] <= b[1] and b[0] <= a[1] and a[2] <= b[3] and b[2] <= a[3]


def _clusters(group: Sequence[ExperimentShape]) -> list[list[ExperimentShape]]:
    """Rows of one experiment that overlap or touch share one number; disjoint rows get their own."""
    clusters: list[list[ExperimentShape]] = []
    for s in group:
        hits = [c for c in clusters if any(_touch(s.bbox, t.bbox) for t in c)]
        merged = [s] + [t for c in hits for t in c]
        clusters = [c for c in clusters if c not in hits] + [merged]
    return sorted(clusters, key=lambda c: min(t.row if t.row is not None else -1 for t in c))


def _text_box(x, y, w, h, ha, va):
    x0 = x if ha == "left" else x - w
    y0 = y if va == "bottom" else y - h
    return (x0, y0, x0 + w, y0 + h)


def _overlaps(a, b) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _number(ax, exp_id: int, group: Sequence[ExperimentShape], occupied: list):
    """The experiment number next to a corner of its (topmost) outline.

    Corners are tried in the order top-right, top-left, bottom-right,
    bottom-left (outside the outline); the first whose text does not overlap
    an earlier number and stays inside the axes is used.
    """
    fig = ax.figure
    px = fig.dpi / 72.0
    label = str(exp_id)
    w = (0.62 * NUMBER_SIZE * len(label) + 3.0) * px  # with a gap, so "14" "13" never read "1413"
    h = 0.8 * NUMBER_SIZE * px
    off = 1.0 * px
    axbox = ax.get_position().transformed(fig.transFigure).extents
    if all(s.kind == "edge" for s in group):
        (v0, m0), (v1, _) = group[0].vertices
        x, y = ax.transData.transform((float(np.sqrt(v0 * v1)), m0))
        cands = [(x + 3 * px, y + 2 * px, "left", "bottom"), (x - 3 * px, y + 2 * px, "right", "bottom")]
    else:
        # the topmost outline of the cluster (rightmost on a tie) carries the number
        top = max(group, key=lambda s: (s.bbox[3], s.bbox[1]))
        b = top.bbox
        (x0, y0) = ax.transData.transform((b[0], b[2]))
        (x1, y1) = ax.transData.transform((b[1], b[3]))
        cands = [
            (x1 + off, y1, "left", "bottom"),
            (x0 - off, y1, "right", "bottom"),
            (x1 + off, y0, "left", "top"),
            (x0 - off, y0, "right", "top"),
            (x1 - off, y1 - off, "right", "top"),
        ]
    choice = cands[0]
    for c in cands:
        box = _text_box(c[0], c[1], w, h, c[2], c[3])
        inside = box[0] >= axbox[0] and box[2] <= axbox[2] and box[1] >= axbox[1] and box[3] <= axbox[3]
        if inside and not any(_overlaps(box, o) for o in occupied):
            choice = c
            break
    x, y, ha, va = choice
    occupied.append(_text_box(x, y, w, h, ha, va))
    xy = ax.transData.inverted().transform((x, y))
    return ax.text(
        xy[0], xy[1], label, fontsize=NUMBER_SIZE, color=BOX_COLOUR, ha=ha, va=va, zorder=7, path_effects=HALO,
    )

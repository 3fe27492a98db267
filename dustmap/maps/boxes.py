"""The experiments of Table 1 as shapes on a panel: boxes, lines and the Exp 18 polygon, clipped to the axes.

The table itself (loading and validation) is :mod:`dustmap.maps.experiments`;
drawing is :mod:`dustmap.plot.experiments`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

from .settings import MapSettings, check_panel

__all__ = ["ExperimentShape", "experiment_shapes"]

@dataclass(frozen=True)
class ExperimentShape:
    """An experiment's outline on one panel, clipped to the axes.

    Attributes
    ----------
    exp_id : int
    row : int or None
        Index of the Table 1 row (``None`` for a polygon).
    kind : str
        ``"box"`` (rectangle), ``"line"`` (a single-mass row: zero height),
        ``"polygon"`` (Exp 18) or ``"edge"`` (the row lies beyond the axes in
        mass and is drawn on that edge).
    vertices : tuple of (v, m)
        Outline, clipped to the axes (closed implicitly for box/polygon).
    line : str
        ``"dashed"`` or ``"dotted"``.
    offscale : str or None
        ``"below"`` / ``"above"`` (mass) or ``"left"`` / ``"right"``
        (velocity) when the row lies outside the axes in that direction and
        is drawn on that edge; ``None`` when it lies (partly) inside.
    v_range, m_range : (float, float)
        The row's true ranges from Table 1 (not clipped).
    """

    exp_id: int
    row: int | None
    kind: str
    vertices: tuple[tuple[float, float], ...]
    line: str
    offscale: str | None
    v_range: tuple[float, float]
    m_range: tuple[float, float]

    @property
    def bbox(self) -> tuple[float, float, float, float]:
        """(v_min, v_max, m_min, m_max) of the clipped outline."""
        vs = [v for v, _ in self.vertices]
        ms = [m for _, m in self.vertices]
        return (min(vs), max(vs), min(ms), max(ms))


def _clip(x: float, lo: float, hi: float) -> float:
    return min(max(x, lo), hi)


def experiment_shapes(panel: str, settings: MapSettings | None = None, experiments: Sequence | None = None) -> list[ExperimentShape]:
    """The experiment boxes of one panel (Table 1, Sect. 4), clipped to its axes.

    Every Table 1 row of an experiment assigned to ``panel`` is a box from
    (v_min, m_min) to (v_max, m_max); a single-mass row (m_min = m_max, Exps
    12 and 15) is a horizontal line.  Exp 18 (an experiment with a
    ``polygon``) is drawn as its polygon instead of its rows.  A row lying
    entirely beyond an axis limit (Exp 12 at 3.5e-15 g, below the 1e-12 g
    floor) is drawn on that edge (``kind="edge"``, ``offscale`` naming the
    side) so that it stays visible; the plotting adds an arrow pointing off
    the axes.

    Parameters
    ----------
    experiments : sequence of Experiment, optional
        Default: :func:`dustmap.experiments.load_experiments` ().
    """
    from .experiments import experiments_for_panel, load_experiments

    check_panel(panel)
    s = MapSettings() if settings is None else settings
    exps = load_experiments() if experiments is None else list(experiments)
    v_lo, v_hi = s.v_range
    m_lo, m_hi = s.m_range
    out: list[ExperimentShape] = []
    for e in experiments_for_panel(panel, exps):
        if e.polygon is not None:
            verts = tuple((_clip(v, v_lo, v_hi), _clip(m, m_lo, m_hi)) for v, m in e.polygon)
            vs = [v for v, _ in e.polygon]
            ms = [m for _, m in e.polygon]
            out.append(
                ExperimentShape(e.id, None, "polygon", verts, e.line, None, (min(vs), max(vs)), (min(ms), max(ms)))
            )
            continue
        for k, r in enumerate(e.rows):
            off = None
            if r.m_max < m_lo:
                off = "below"
            elif r.m_min > m_hi:
                off = "above"
            elif r.v_max < v_lo:
                off = "left"
            elif r.v_min > v_hi:
                off = "right"
            v0, v1 = _clip(r.v_min, v_lo, v_hi), _clip(r.v_max, v_lo, v_hi)
            m0, m1 = _clip(r.m_min, m_lo, m_hi), _clip(r.m_max, m_lo, m_hi)
            if off in ("below", "above"):
                kind, verts = "edge", ((v0, m0), (v1, m0))
            elif off in ("left", "right"):
                kind, verts = "edge", ((v0, m0), (v0, m1))
            elif m0 == m1:
                kind, verts = "line", ((v0, m0), (v1, m0))
            else:
                kind, verts = "box", ((v0, m0), (v1, m0), (v1, m1), (v0, m1))
            out.append(ExperimentShape(e.id, k, kind, verts, e.line, off, (r.v_min, r.v_max), (r.m_min, r.m_max)))
    return out

"""The exact geometry of a Fig. 11 panel: :func:`exact_panel` (and :func:`exact_all`).

Steps (all in the plane x = log10 v, y = log10 m; see the package docstring):
read the candidate curves from the rules (:mod:`~dustmap.maps.exact.curves`), find the
slab lines (:mod:`~dustmap.maps.exact.breakpoints`), classify the
trapezoids between neighbouring curves (:mod:`~dustmap.maps.exact.trapezoids`),
merge them into regions, boundaries and axes pieces
(:mod:`~dustmap.maps.exact.merge`).
"""

from __future__ import annotations

import math

import numpy as np

from ...model.outcomes import GROWTH, LABELS
from ...model.params import Params, load_params
from ..settings import PANEL_ORDER, MapSettings
from .breakpoints import Breakpoints, find_breakpoints
from .curves import CandidateCurves, discover
from .frame import PanelFrame
from .merge import assemble_region, chain_boundaries, directed_edges, frame_pieces, region_rings
from .geometry import PanelGeometry
from .shapes import CurveInfo, RegionKey
from .trapezoids import Trapezoids, build_trapezoids, probability_rules, snap_vertices

__all__ = ["exact_panel", "exact_all"]


def _region_keys(tz: Trapezoids) -> dict[int, RegionKey]:
    """code -> RegionKey from the (label, alt, growth) codes the rules returned."""
    out = {}
    for code, (lab, alt, g, ag) in tz.keys.items():
        out[code] = RegionKey(code, LABELS[lab], LABELS[alt] if alt >= 0 else None, GROWTH[g], GROWTH[ag] if ag >= 0 else None)
    return out


def _merge_collinear(pieces):
    out = [list(pieces[0])]
    for y0, y1, slope, x0 in pieces[1:]:
        if abs(slope - out[-1][2]) <= 1e-9:
            out[-1][1] = y1
        else:
            out.append([y0, y1, slope, x0])
    return tuple(tuple(o) for o in out)


def _curve_report(cv: CandidateCurves, bp: Breakpoints) -> tuple[CurveInfo, ...]:
    """Straight pieces (slopes = power-law exponents) of every candidate curve."""
    y0, y1 = cv.frame.ly
    allk = sorted({y0, y1, *[k for ks in bp.kinks.values() for k in ks]})
    kv = cv.threshold_values(np.array(allk), list(bp.kinks)) if bp.kinks else {}
    kpos = {k: i for i, k in enumerate(allk)}
    edges = {e[0]: e[1:] for e in cv.edges}
    infos = []
    for c, (name, kind) in enumerate(zip(cv.names, cv.kinds)):
        if kind == "threshold":
            ks = [y0] + bp.kinks[name] + [y1]
            vals = kv[name][[kpos[k] for k in ks]]
            pieces = _merge_collinear(tuple(
                (ks[i], ks[i + 1], float((vals[i + 1] - vals[i]) / (ks[i + 1] - ks[i])), float(vals[i]))
                for i in range(len(ks) - 1)
            ))
        elif kind == "polygon_edge":
            xa, ya, xb, yb = edges[c]
            (lo, xlo), hi = ((ya, xa), yb) if ya < yb else ((yb, xb), ya)
            pieces = ((float(lo), float(hi), float((xb - xa) / (yb - ya)), float(xlo)),)
        else:
            pieces = ((y0, y1, 0.0, float(cv.const[c])),)
        infos.append(CurveInfo(name, tuple(cv.aliases[c]), kind, pieces, name in bp.sampled))
    infos += [CurveInfo(name, (), "mass_line", ((yv, yv, math.inf, math.nan),), False) for yv, name in cv.mass_lines]
    return tuple(infos)


def exact_panel(panel: str, params: Params | None = None, settings: MapSettings | None = None, *, check: bool = True) -> PanelGeometry:
    """The exact region geometry of one Fig. 11 panel.

    Parameters
    ----------
    panel : str
        The collision type (:data:`dustmap.maps.PANEL_ORDER`).
    params : Params, optional
        The parameter set; ``None`` loads the packaged one (Table 2).
    settings : MapSettings, optional
        What the map holds fixed (D2) and its axes; ``resolution`` is not used.
    check : bool
        Classify four extra interior points per trapezoid and raise
        :class:`GeometryError` if any disagrees (a rule boundary that is not a
        candidate curve).

    Returns
    -------
    PanelGeometry

    Raises
    ------
    ValueError
        Unknown panel or invalid settings (:func:`dustmap.maps.validate_settings`).
    GeometryError
        The rules have a boundary the candidate curves do not describe.
    """
    p = load_params() if params is None else params
    s = MapSettings() if settings is None else settings
    frame = PanelFrame.build(panel, p, s)
    cv = CandidateCurves(frame, discover(frame))
    bp = find_breakpoints(cv)
    vt = snap_vertices(cv, bp)
    tz = build_trapezoids(cv, bp, vt, check)
    keys = _region_keys(tz)
    es = directed_edges(tz, vt, bp, cv)
    xy = np.column_stack([vt.x, vt.y]).tolist()
    extent = (*frame.lx, *frame.ly)
    rules = probability_rules(cv, tz)
    regions = [assemble_region(keys[c], region_rings(e, xy), xy, extent, rules[c]) for c, e in es.region_edges.items()]
    regions.sort(key=lambda r: -r.area)
    slabs = []
    for k in range(bp.y.size - 1):
        sel = tz.slab == k
        slabs.append((bp.y[k], bp.y[k + 1], tz.xl0[sel], tz.xl1[sel], tz.xr0[sel], tz.xr1[sel], tz.code[sel]))
    return PanelGeometry(
        **frame.frame_fields(),
        extent=(float(s.v_range[0]), float(s.v_range[1]), float(s.m_range[0]), float(s.m_range[1])),
        regions=tuple(regions),
        boundaries=tuple(chain_boundaries(es, xy, keys)),
        frame=tuple(frame_pieces(es, xy, extent, keys)),
        curves=_curve_report(cv, bp),
        breakpoints=bp.y,
        breakpoint_sources=tuple(bp.sources),
        n_trapezoids=len(tz),
        sampled=bool(bp.sampled),
        _slabs=tuple(slabs),
    )


def exact_all(params: Params | None = None, settings: MapSettings | None = None) -> dict[str, PanelGeometry]:
    """:func:`exact_panel` for all eight panels, keyed by name in :data:`PANEL_ORDER`."""
    p = load_params() if params is None else params
    return {name: exact_panel(name, p, settings) for name in PANEL_ORDER}

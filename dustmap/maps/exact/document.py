"""The exact geometry of a panel as a JSON document (schema ``dustmap-boundaries/1``, docs/maps.md Sect. 8).

:func:`boundaries_document` returns plain dicts, lists, strings and floats
(``json.dumps`` writes every float as its shortest round-trip repr, so the
numbers are exact); ``dustmap map --panel P --boundaries FILE.json`` writes
it beside the figure.
"""

from __future__ import annotations

import json
from typing import Any

from ..settings import panel_description
from .geometry import PanelGeometry
from .shapes import Polygon

__all__ = ["SCHEMA", "boundaries_document", "dumps"]

#: Schema tag of the document.
SCHEMA = "dustmap-boundaries/1"

_COORDINATES = (
    "points are [v, m] (v in cm s^-1, m in g), joined by straight lines in (log10 v, log10 m); "
    "rings are not closed (the first point is not repeated); polygon exteriors run counter-clockwise "
    "and holes clockwise in that plane; 'between' is [region left, region right] walking along 'points'"
)


def _points(a) -> list[list[float]]:
    return [[float(v), float(m)] for v, m in a]


def _settings(g: PanelGeometry) -> dict[str, Any]:
    s = g.settings
    return {
        "m_range": [float(x) for x in s.m_range],
        "v_range": [float(x) for x in s.v_range],
        "ratio": g.ratio,
        "phi_p": g.phi_p,
        "phi_t": g.phi_t,
        "r_m": g.r_m,
        "ratio_similar": float(s.ratio_similar),
        "ratio_different": float(s.ratio_different),
        "phi_porous": float(s.phi_porous),
        "phi_compact": float(s.phi_compact),
        "s1_reduced_mass": "m_p (D2)",
    }


def _params(g: PanelGeometry) -> dict[str, Any]:
    """The parameter set's identity (name, overrides, digest: as every output, docs/cli.md), its file and values."""
    values = {k: (list(v) if isinstance(v, tuple) else v) for k, v in g.params.as_dict().items()}
    return {**g.params.identity(), "source": str(g.params.source), "values": values}


def _region_entry(name: str, r, k: int, pg: Polygon) -> dict[str, Any]:
    pr = r.probability
    return {
        "name": name,
        "label": r.label,
        "alt": r.alt,
        "growth": r.growth,
        "alt_growth": r.key.alt_growth,
        "probability": {"kind": pr.kind, "value": pr.value, "source": pr.source, "text": pr.text},
        "piece": k,
        "pieces": len(r.polygons),
        "area_fraction": pg.area,
        "anchor": [float(x) for x in pg.anchor],
        "polygon": _points(pg.exterior),
        "holes": [_points(h) for h in pg.holes],
    }


def boundaries_document(g: PanelGeometry, version: str | None = None) -> dict[str, Any]:
    """The JSON-able document of a panel's exact geometry.

    Parameters
    ----------
    g : PanelGeometry
        From :func:`dustmap.maps.exact.exact_panel`.
    version : str, optional
        dustmap version to record (default: :data:`dustmap.__version__`).

    Returns
    -------
    dict
        ``schema``, ``dustmap`` (and, as first written, ``dustmap_version``), ``panel``, ``description``, ``units``,
        ``coordinates``, ``settings``, ``params``, ``sampled``, ``regions``
        (one entry per connected piece: ``name``, ``label``, ``alt``,
        ``growth``, ``alt_growth``, ``probability``, ``piece`` / ``pieces``,
        ``area_fraction``, ``anchor``, ``polygon``, ``holes``) and
        ``segments`` (``between``, ``curves``, ``closed``, ``points``).
        Region names are unique in the panel (:meth:`PanelGeometry.region_names`).
    """
    if version is None:
        from ... import __version__ as version
    names = g.region_names()
    size = "different-sized" if g.is_different else "similar-sized"
    return {
        "schema": SCHEMA,
        "dustmap": version,  # the key of every other output (docs/cli.md)
        "dustmap_version": version,  # the first key of schema 1, kept: keys are added, never renamed
        "panel": g.panel,
        "description": f"{panel_description(g.panel)}, {size}",
        "units": {"v": "cm s^-1", "m": "g"},
        "coordinates": _COORDINATES,
        "settings": _settings(g),
        "params": _params(g),
        "sampled": g.sampled,
        "regions": [_region_entry(names[r.key.code], r, k, pg) for r in g.regions for k, pg in enumerate(r.polygons)],
        "segments": [
            {
                "between": [names[b.left.code], names[b.right.code]],
                "curves": list(b.curves),
                "closed": b.closed,
                "points": _points(b.points),
            }
            for b in g.boundaries
        ],
    }


def dumps(doc: dict[str, Any]) -> str:
    """The document as JSON text (two-space indent, no NaN, newline at the end)."""
    return json.dumps(doc, indent=2, allow_nan=False) + "\n"

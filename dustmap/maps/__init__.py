"""Regime maps (Fig. 11) as data: settings, rasters, refinement, exact geometry, experiment boxes, support.

No matplotlib here; drawing is :mod:`dustmap.plot`.

* :mod:`~dustmap.maps.settings` -- what a map holds fixed (D2) and the panel layout.
* :mod:`~dustmap.maps.grid` -- the raster map, :func:`compute_panel`.
* :mod:`~dustmap.maps.refine` -- adaptive (quadtree) refinement, :func:`refine_panel`.
* :mod:`~dustmap.maps.geometry` -- boundaries and label anchors of a raster map.
* :mod:`~dustmap.maps.exact` -- the exact geometry: regions as polygons, thresholds as
  polylines (:func:`exact_panel`), and its JSON document (:func:`boundaries_document`).
* :mod:`~dustmap.maps.experiments` -- Table 1 as data (loading and validation).
* :mod:`~dustmap.maps.boxes` -- the experiments as shapes on a panel.
* :mod:`~dustmap.maps.support` -- distance of a collision to the nearest experiment box
  (:func:`dustmap.maps.support.support`).

The names below are imported on first use (PEP 562), so that importing one
submodule (``dustmap.maps.support`` for ``dustmap classify``) does not load
the others.
"""

from __future__ import annotations

import importlib

#: public name -> submodule that defines it
_WHERE = {
    "ExperimentShape": "boxes",
    "experiment_shapes": "boxes",
    "PanelGeometry": "exact",
    "boundaries_document": "exact",
    "exact_all": "exact",
    "exact_panel": "exact",
    "Boundaries": "geometry",
    "Region": "geometry",
    "panel_boundaries": "geometry",
    "region_labels": "geometry",
    "PanelMap": "grid",
    "compute_all": "grid",
    "compute_panel": "grid",
    "MAX_RESOLUTION": "settings",
    "PANEL_GRID": "settings",
    "PANEL_ORDER": "settings",
    "MapSettings": "settings",
    "panel_description": "settings",
    "panel_filling_factors": "settings",
    "panel_is_different": "settings",
    "validate_settings": "settings",
    "MAX_REFINED_RESOLUTION": "refine",
    "RefinedLevel": "refine",
    "RefinedPanel": "refine",
    "refine_panel": "refine",
}

__all__ = list(_WHERE)


def __getattr__(name: str):
    if name not in _WHERE:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))

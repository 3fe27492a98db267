"""Regime maps (Fig. 11) as data: settings, rasters, refinement, boundaries and experiment shapes.

No matplotlib here; drawing is :mod:`dustmap.plot`.

* :mod:`~dustmap.maps.settings` -- what a map holds fixed (D2) and the panel layout.
* :mod:`~dustmap.maps.grid` -- the raster map, :func:`compute_panel`.
* :mod:`~dustmap.maps.refine` -- adaptive (quadtree) refinement, :func:`refine_panel`.
* :mod:`~dustmap.maps.geometry` -- boundaries and label anchors of a raster map.
* :mod:`~dustmap.maps.exact` -- the exact geometry: regions as polygons, thresholds as
  polylines (:func:`exact_panel`), and its JSON document (:func:`boundaries_document`).
* :mod:`~dustmap.maps.experiments` -- Table 1 as data (loading and validation).
* :mod:`~dustmap.maps.boxes` -- the experiments as shapes on a panel.
"""

from .boxes import ExperimentShape, experiment_shapes
from .exact import PanelGeometry, boundaries_document, exact_all, exact_panel
from .geometry import Boundaries, Region, panel_boundaries, region_labels
from .grid import PanelMap, compute_all, compute_panel
from .settings import (
    MAX_RESOLUTION,
    PANEL_GRID,
    PANEL_ORDER,
    MapSettings,
    panel_description,
    panel_filling_factors,
    panel_is_different,
    validate_settings,
)
from .refine import MAX_REFINED_RESOLUTION, RefinedLevel, RefinedPanel, refine_panel

__all__ = [
    "MAX_RESOLUTION",
    "PANEL_ORDER",
    "PANEL_GRID",
    "MapSettings",
    "PanelMap",
    "Boundaries",
    "Region",
    "ExperimentShape",
    "panel_description",
    "panel_filling_factors",
    "panel_is_different",
    "validate_settings",
    "compute_panel",
    "compute_all",
    "RefinedLevel",
    "RefinedPanel",
    "MAX_REFINED_RESOLUTION",
    "refine_panel",
    "panel_boundaries",
    "region_labels",
    "experiment_shapes",
    "PanelGeometry",
    "exact_panel",
    "exact_all",
    "boundaries_document",
]

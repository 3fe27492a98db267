"""One panel with what the map holds fixed, evaluated at points: the library's rules, nothing else.

:class:`PanelFrame` is the only place where the exact geometry calls the
model: :func:`dustmap.model.panels.evaluate_panel` and
:func:`dustmap.model.panels.label_growth` on the maps' inputs (D2: m_t =
ratio x m_p, the held-fixed filling factors, S1 with m_mu = m_p), exactly as
:func:`dustmap.maps.compute_panel` evaluates its pixels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import NamedTuple

import numpy as np

from ...model.collision_types import TYPES
from ...model.outcomes import region_key
from ...model.panels import PanelInputs, evaluate_panel, label_growth
from ...model.params import Params
from ..settings import MapSettings, check_panel, panel_filling_factors, panel_ratio, validate_settings

__all__ = ["PanelFrame", "Evaluation"]


class Evaluation(NamedTuple):
    """The rules' result at some points: label / alt codes, p(label), growth codes of both, region key code."""

    label: np.ndarray
    alt: np.ndarray
    prob: np.ndarray
    growth: np.ndarray
    alt_growth: np.ndarray
    code: np.ndarray


@dataclass(frozen=True, eq=False)
class PanelFrame:
    """A panel, its parameter set and its held-fixed settings (docs/model.md D2).

    Attributes
    ----------
    panel : str
    params : Params
    settings : MapSettings
    r_m : float
        Critical mass ratio in force (validated).
    ratio, phi_p, phi_t : float
        m_t / m_p and the filling factors of this panel.
    lx, ly : (float, float)
        The axes in log10 v and log10 m.
    """

    panel: str
    params: Params
    settings: MapSettings
    r_m: float
    ratio: float
    phi_p: float
    phi_t: float
    lx: tuple
    ly: tuple

    @classmethod
    def build(cls, panel: str, params: Params, settings: MapSettings) -> "PanelFrame":
        """Validate the settings against ``params`` and fix the panel's inputs."""
        check_panel(panel)
        r_m = validate_settings(settings, params)
        phi_p, phi_t = panel_filling_factors(panel, settings)
        lx = (math.log10(settings.v_range[0]), math.log10(settings.v_range[1]))
        ly = (math.log10(settings.m_range[0]), math.log10(settings.m_range[1]))
        return cls(panel, params, settings, r_m, panel_ratio(panel, settings), phi_p, phi_t, lx, ly)

    @classmethod
    def of(cls, panel) -> "PanelFrame":
        """The frame of a :class:`~dustmap.maps.exact.PanelGeometry` (itself) or of a PanelMap."""
        if isinstance(panel, PanelFrame):
            return panel
        return cls.build(panel.panel, panel.params, panel.settings)

    def frame_fields(self) -> dict:
        """The frame's own fields by name (to build a geometry on it)."""
        return {f.name: getattr(self, f.name) for f in fields(PanelFrame)}

    @property
    def ctype(self) -> int:
        return TYPES.index(self.panel)

    def inputs(self, m, v, params=None) -> PanelInputs:
        """The maps' :class:`PanelInputs` at broadcast (m_p, v) (S1 with m_mu = m_p, D2)."""
        m = np.asarray(m, dtype=float)
        p = self.params if params is None else params
        return PanelInputs(m, m * self.ratio, v, self.phi_p, self.phi_t, p, m_mu_s1=m)

    def evaluate(self, m, v) -> Evaluation:
        """The panel's rules and growth colours at broadcast (m_p [g], v [cm s^-1])."""
        v = np.asarray(v, dtype=float)
        lab, alt, prob = evaluate_panel(self.panel, self.inputs(m, v))
        vb = np.broadcast_to(v, lab.shape)
        growth = label_growth(lab, self.ctype, vb, self.params)
        alt_growth = label_growth(alt, self.ctype, vb, self.params)  # -1 where there is no alternative
        return Evaluation(lab, alt, prob, growth, alt_growth, region_key(lab, alt, growth))

    def keys_log(self, x, y) -> np.ndarray:
        """Region key codes at log10 v = x, log10 m = y."""
        return self.evaluate(10.0 ** np.asarray(y, dtype=float), 10.0 ** np.asarray(x, dtype=float)).code

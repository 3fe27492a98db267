"""Collisions on the regime maps as data: a weighted 2-D density per panel in the panel's (log v, log m_p) axes.

Each collision belongs to the panel of its own collision type (Fig. 10) and
is put at its own velocity and projectile mass.  :class:`Overlay` adds up
the weights of classified collisions chunk by chunk in a histogram per
panel over the panel's axes (:class:`~dustmap.maps.settings.MapSettings`
``v_range`` and ``m_range``, uniform in log10); :meth:`Overlay.panel` gives
the :class:`PanelDensity` of one panel: the weight per dex^2 as a fraction
of the weight of *all* collisions, so that the panels of one file share one
scale.  Weight off a panel's axes is counted, not dropped silently.

The background a map draws holds the target mass and the filling factors
fixed (docs/model.md D2); the collisions keep their own.  A collision is
therefore on the right panel but, where its m_t or phi differ from the
held-fixed values, its outcome can differ from the background's colour at
its point: :func:`background_note` says so on the figure.  No matplotlib here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.collision_types import TYPES
from .census import add_total
from .settings import MapSettings, check_panel, panel_is_different

__all__ = ["DEFAULT_BINS", "PanelDensity", "Overlay", "background_note", "check_bins"]

#: Histogram bins along each axis (about 0.2 dex per bin on the default axes).
DEFAULT_BINS = 60


@dataclass(frozen=True)
class PanelDensity:
    """The weighted density of one panel's collisions; ``density`` has shape (n_m, n_v) like a PanelMap.

    Attributes
    ----------
    panel : collision type
    v_edges, m_edges : bin edges [cm/s], [g] (log-spaced; the first and last are the axis limits)
    density : weight per dex^2 over the weight of all collisions of the overlay (0 where none)
    weight : weight of this panel's collisions on its axes
    off_axes : weight of this panel's collisions outside its axes
    total : weight of all collisions of the overlay (every panel)
    collisions : number of this panel's collisions
    """

    panel: str
    v_edges: np.ndarray
    m_edges: np.ndarray
    density: np.ndarray
    weight: float
    off_axes: float
    total: float
    collisions: int

    @property
    def share(self) -> float:
        """This panel's share of the overlay's total weight (on and off its axes)."""
        return (self.weight + self.off_axes) / self.total if self.total > 0 else 0.0


def check_bins(bins) -> int:
    """The number of bins per axis, an integer in [2, 1000] (ValueError otherwise)."""
    if isinstance(bins, bool) or not isinstance(bins, (int, np.integer)) or not 2 <= bins <= 1000:
        raise ValueError(f"bins must be an integer in [2, 1000], got {bins!r}")
    return int(bins)


class Overlay:
    """Per-panel weighted histograms of classified collisions (add chunks, then read panels)."""

    def __init__(self, settings: MapSettings | None = None, bins: int = DEFAULT_BINS):
        s = MapSettings() if settings is None else settings
        self.settings, self.bins = s, check_bins(bins)
        self._lv = np.linspace(math.log10(s.v_range[0]), math.log10(s.v_range[1]), self.bins + 1)
        self._lm = np.linspace(math.log10(s.m_range[0]), math.log10(s.m_range[1]), self.bins + 1)
        nt = len(TYPES)
        self._hist = np.zeros((nt, self.bins, self.bins))
        self._off = np.zeros(nt)
        self._count = np.zeros(nt, dtype=np.int64)
        self.total = 0.0

    def add(self, c, weights) -> None:
        """Add the collisions of Classification ``c`` (its type, projectile mass and velocity) with ``weights``."""
        w = np.ravel(np.asarray(weights, dtype=float))
        ctype = np.ravel(c.ctype)
        if w.shape != ctype.shape:
            raise ValueError(f"{w.size} weights for {ctype.size} collisions")
        lm, lv = np.log10(np.ravel(c.mp)), np.log10(np.ravel(c.v))
        inside = (lm >= self._lm[0]) & (lm <= self._lm[-1]) & (lv >= self._lv[0]) & (lv <= self._lv[-1])
        with np.errstate(over="ignore"):
            self.total = add_total(self.total, w)
        self._count += np.bincount(ctype, minlength=len(TYPES))
        self._off += np.bincount(ctype[~inside], weights=w[~inside], minlength=len(TYPES))
        for code in np.unique(ctype[inside]):
            sel = inside & (ctype == code)
            h, _, _ = np.histogram2d(lm[sel], lv[sel], bins=(self._lm, self._lv), weights=w[sel])
            self._hist[code] += h

    def panel(self, name: str) -> PanelDensity:
        """The :class:`PanelDensity` of panel ``name`` (raises ValueError for an unknown panel)."""
        check_panel(name)
        k = TYPES.index(name)
        area = (self._lv[1] - self._lv[0]) * (self._lm[1] - self._lm[0])
        h = self._hist[k]
        density = h / self.total / area if self.total > 0 else np.zeros_like(h)  # total * area may underflow
        return PanelDensity(
            panel=name, v_edges=10.0**self._lv, m_edges=10.0**self._lm, density=density,
            weight=float(h.sum()), off_axes=float(self._off[k]), total=self.total, collisions=int(self._count[k]),
        )


def background_note(panels, settings: MapSettings | None = None) -> str:
    """The held-fixed assumption of the background of ``panels`` (names), for the figure (plain text)."""
    s = MapSettings() if settings is None else settings
    panels = list(panels)
    for p in panels:
        check_panel(p)
    if len(panels) == 1:
        ratio = s.ratio_different if panel_is_different(panels[0]) else s.ratio_similar
        held = f"the {panels[0]} map at m_t = {ratio:g} m_p"
        whose = f"the {panels[0]} collisions"
    else:
        held = f"the maps at m_t = {s.ratio_similar:g} m_p (similar-sized) / {s.ratio_different:g} m_p (different-sized)"
        whose = "the collisions of each panel's type"
    return (f"Background: {held}, phi = {s.phi_porous:g} (porous) / {s.phi_compact:g} (compact) held fixed. "
            f"Shading: {whose} at their own (v, m_p), with their own m_t and phi "
            "(where those differ from the held values, a collision's outcome can differ from the colour under it).")

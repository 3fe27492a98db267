"""Regime maps (Fig. 11 of Güttler et al. 2010) as data: the raster of one panel, :func:`compute_panel`.

A *panel map* is one collision type evaluated on a log-spaced grid of
projectile mass (rows, the vertical axis of Fig. 11) and collision velocity
(columns, the horizontal axis; the reading guide: the "horizontal upper limit
for S2" of the pP paragraph is a mass limit, so mass is vertical).  Everything
is computed by the library's own panel rules
(:func:`dustmap.model.panels.evaluate_panel`) and growth colours
(:func:`dustmap.model.panels.label_growth`); this module only chooses the grid
and the quantities the maps hold fixed (docs/model.md D2):

* target mass m_t = ratio x m_p, ratio = ``ratio_similar`` (default 1) in the
  similar-sized panels and ``ratio_different`` (default 1e6) in the
  different-sized ones;
* filling factor ``phi_porous`` (0.15) for a porous body, ``phi_compact``
  (0.64) for a compact one;
* S1 evaluated with m_mu = m_p in every panel, so that the S1 region is the
  same in all eight panels (Sect. 4).

Mass is passed to :class:`~dustmap.model.panels.PanelInputs` as an (n_m, 1)
column and velocity as a (1, n_v) row, so every threshold is computed once per
mass row and each pixel costs only the rule comparisons.  The settings (what a
map holds fixed) are :mod:`dustmap.maps.settings`.  No matplotlib here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model.collision_types import TYPES
from ..model.outcomes import LABELS, region_key
from ..model.panels import PanelInputs, evaluate_panel, label_growth
from ..model.params import Params, load_params
from .settings import (
    PANEL_ORDER,
    MapSettings,
    check_panel,
    log_grid,
    panel_filling_factors,
    panel_is_different,
    panel_ratio,
    validate_settings,
)

__all__ = ["CHUNK_PIXELS", "PanelMap", "compute_panel", "compute_all"]


# --------------------------------------------------------------------------
# the panel grid
# --------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class PanelMap:
    """One panel of Fig. 11 on a grid; all 2-D arrays have shape (n_m, n_v).

    Row i is projectile mass ``mass[i]`` (increasing upwards in the figure),
    column j is velocity ``velocity[j]``.

    Attributes
    ----------
    panel : str
        Collision type, one of :data:`dustmap.TYPES`.
    settings : MapSettings
    params : Params
    r_m : float
        Critical mass ratio in force.
    ratio : float
        m_t / m_p held fixed in this panel.
    phi_p, phi_t : float
        Filling factors held fixed in this panel.
    mass, velocity : ndarray
        Pixel centres [g], [cm s^-1] (log-spaced).
    mass_edges, velocity_edges : ndarray
        Pixel edges (n + 1 values; the first and last are the axis limits).
    label : int8 ndarray
        Outcome code into :data:`dustmap.LABELS` (the first-listed outcome).
    alt : int8 ndarray
        Alternative outcome code, -1 where the outcome is certain.
    p_label : float ndarray
        Probability of ``label`` (``alt`` has ``1 - p_label``).
    growth, alt_growth : int8 ndarray
        Growth colour code into :data:`dustmap.GROWTH` of ``label`` / ``alt``
        (-1 where there is no alternative).
    hatched : bool ndarray
        Where a probability < 1 applies (an alternative outcome exists): the
        striped regions of Fig. 11.
    """

    panel: str
    settings: MapSettings
    params: Params
    r_m: float
    ratio: float
    phi_p: float
    phi_t: float
    mass: np.ndarray
    velocity: np.ndarray
    mass_edges: np.ndarray
    velocity_edges: np.ndarray
    label: np.ndarray
    alt: np.ndarray
    p_label: np.ndarray
    growth: np.ndarray
    alt_growth: np.ndarray
    hatched: np.ndarray = field(repr=False)

    @property
    def shape(self) -> tuple[int, int]:
        return self.label.shape

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(v_min, v_max, m_min, m_max): the axis limits."""
        return (
            float(self.velocity_edges[0]),
            float(self.velocity_edges[-1]),
            float(self.mass_edges[0]),
            float(self.mass_edges[-1]),
        )

    @property
    def is_different(self) -> bool:
        return panel_is_different(self.panel)

    def outcomes(self) -> set[str]:
        """Names of every outcome that occurs (as label or as alternative)."""
        codes = set(np.unique(self.label).tolist()) | set(np.unique(self.alt).tolist())
        return {LABELS[c] for c in codes if c >= 0}

    def region_key(self) -> np.ndarray:
        """int16 grid that differs exactly where a region boundary runs.

        Two pixels share a region when they have the same label, the same
        alternative and the same growth colour (S4 in pc changes colour at the
        Eq. F3_mass_trans cut-off without changing label);
        :func:`dustmap.model.outcomes.region_key`.
        """
        return region_key(self.label, self.alt, self.growth)


#: Pixels per evaluation block in :func:`compute_panel` (rows x n_v).
CHUNK_PIXELS = 1 << 18


def _growth_table(ctype: int, velocity: np.ndarray, params: Params):
    """Growth code per (label code + 1, velocity run), from :func:`label_growth`.

    Growth depends on the label, the (constant) type and, for pc, the
    velocity (the Eq. F3_mass_trans cut-off).  ``label_growth`` is evaluated
    on every label code x velocity column; columns with identical entries
    form runs.  Row 0 stands for "no label" (code -1) and maps to -1.

    Returns
    -------
    list of (j0, j1, lut)
        Velocity column run [j0, j1) and its lookup table (int8, one entry per label code + 1).
    """
    codes = np.arange(len(LABELS), dtype=np.int8)[:, None]
    table = label_growth(codes, ctype, velocity[None, :], params).astype(np.int8)
    table = np.concatenate([np.full((1, table.shape[1]), -1, dtype=np.int8), table], axis=0)
    change = np.flatnonzero(np.any(table[:, 1:] != table[:, :-1], axis=0)) + 1
    bounds = np.concatenate(([0], change, [table.shape[1]]))
    return [(int(j0), int(j1), np.ascontiguousarray(table[:, j0])) for j0, j1 in zip(bounds[:-1], bounds[1:])]


def _apply_growth(g_table, codes: np.ndarray, out: np.ndarray) -> None:
    """Fill ``out`` with the growth codes of label ``codes`` (-1 stays -1)."""
    idx = codes + np.int8(1)
    for j0, j1, lut in g_table:
        out[:, j0:j1] = np.take(lut, idx[:, j0:j1])


def compute_panel(panel: str, params: Params | None = None, settings: MapSettings | None = None) -> PanelMap:
    """Evaluate one panel of Fig. 11 on the settings' grid.

    Parameters
    ----------
    panel : str
        One of ``pp pP cc cC cp cP pc pC``.
    params : Params, optional
        Default: the packaged Güttler et al. (2010) set.
    settings : MapSettings, optional
        Default: :class:`MapSettings` ().

    Returns
    -------
    PanelMap

    Raises
    ------
    ValueError
        Unknown panel or settings that would show another collision type
        (see :func:`validate_settings`).
    """
    check_panel(panel)
    p = load_params() if params is None else params
    s = MapSettings() if settings is None else settings
    r_m = validate_settings(s, p)
    n = int(s.resolution)
    m_edges, m = log_grid(*s.m_range, n)
    v_edges, v = log_grid(*s.v_range, n)
    ratio = panel_ratio(panel, s)
    phip, phit = panel_filling_factors(panel, s)
    fields = _evaluate_grid(panel, p, m, v, ratio, phip, phit)
    return PanelMap(
        panel=panel,
        settings=s,
        params=p,
        r_m=r_m,
        ratio=ratio,
        phi_p=phip,
        phi_t=phit,
        mass=m,
        velocity=v,
        mass_edges=m_edges,
        velocity_edges=v_edges,
        hatched=fields["alt"] >= 0,
        **fields,
    )


def _evaluate_grid(panel: str, p: Params, m, v, ratio: float, phip: float, phit: float) -> dict[str, np.ndarray]:
    """label, alt, p_label, growth, alt_growth on the (len(m), len(v)) grid, in blocks of mass rows.

    The blocks keep the per-pixel temporaries in cache; each block is one
    PanelInputs with an (n_rows, 1) mass column and the (1, n_v) velocity row.
    """
    n_m, n_v = m.size, v.size
    out = {k: np.empty((n_m, n_v), dtype=np.int8) for k in ("label", "alt", "growth", "alt_growth")}
    out["p_label"] = np.empty((n_m, n_v), dtype=float)
    g_table = _growth_table(TYPES.index(panel), v, p)
    vrow = v[None, :]
    step = max(1, CHUNK_PIXELS // n_v)
    for i0 in range(0, n_m, step):
        i1 = min(i0 + step, n_m)
        mcol = m[i0:i1, None]
        lab, al, pl = evaluate_panel(panel, PanelInputs(mcol, mcol * ratio, vrow, phip, phit, p, m_mu_s1=mcol))
        out["label"][i0:i1], out["alt"][i0:i1], out["p_label"][i0:i1] = lab, al, pl
        _apply_growth(g_table, lab, out["growth"][i0:i1])
        _apply_growth(g_table, al, out["alt_growth"][i0:i1])
    return out


def compute_all(params: Params | None = None, settings: MapSettings | None = None) -> dict[str, PanelMap]:
    """All eight panels, keyed by name in :data:`PANEL_ORDER`."""
    p = load_params() if params is None else params
    s = MapSettings() if settings is None else settings
    return {name: compute_panel(name, p, s) for name in PANEL_ORDER}

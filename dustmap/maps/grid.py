"""Regime maps (Fig. 11 of Güttler et al. 2010) as data: the settings, the raster and the panel grid.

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
mass row and each pixel costs only the rule comparisons.  No matplotlib here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..model.collision_types import TYPES, type_description
from ..model.outcomes import LABELS, region_key
from ..model.panels import PanelInputs, evaluate_panel, label_growth
from ..model.params import Params, load_params

__all__ = [
    "MAX_RESOLUTION",
    "PANEL_ORDER",
    "PANEL_GRID",
    "CHUNK_PIXELS",
    "MapSettings",
    "PanelMap",
    "panel_description",
    "panel_filling_factors",
    "panel_is_different",
    "panel_ratio",
    "log_grid",
    "validate_settings",
    "check_panel",
    "compute_panel",
    "compute_all",
]


#: Fig. 11 layout, row by row: similar-sized type (left column) next to its
#: different-sized counterpart (right column), in the order of the Sect. 4
#: panel paragraphs (pp/pP, cc/cC, cp/cP, pc/pC).
PANEL_GRID: tuple[tuple[str, str], ...] = (("pp", "pP"), ("cc", "cC"), ("cp", "cP"), ("pc", "pC"))
#: The eight panels in reading order of the composite figure.
PANEL_ORDER: tuple[str, ...] = tuple(name for row in PANEL_GRID for name in row)

#: Largest grid accepted (10^8 pixels per panel, about 1.2 GB of arrays).
MAX_RESOLUTION = 10000


def panel_is_different(panel: str) -> bool:
    """True for the different-sized panels (capital target letter)."""
    check_panel(panel)
    return panel[1].isupper()


def panel_description(panel: str) -> str:
    """Plain-words name of a panel, e.g. ``"porous projectile, compact target"``."""
    check_panel(panel)
    return type_description(panel, size=False)


def check_panel(panel: str) -> None:
    if panel not in TYPES:
        raise ValueError(f"unknown panel {panel!r} (allowed: {' '.join(PANEL_ORDER)})")


# --------------------------------------------------------------------------
# settings
# --------------------------------------------------------------------------
@dataclass(frozen=True)
class MapSettings:
    """What a regime map holds fixed, and its grid (docs/model.md D2, docs/maps.md).

    Attributes
    ----------
    resolution : int
        Pixels along each axis (n_m = n_v = resolution), 2 ... MAX_RESOLUTION.
    m_range : (float, float)
        Projectile mass range [g] of the vertical axis (default 1e-12 .. 1e2).
    v_range : (float, float)
        Collision velocity range [cm s^-1] of the horizontal axis (1e-4 .. 1e4).
    ratio_similar : float
        m_t / m_p in the similar-sized panels; must lie in [1, r_m].
    ratio_different : float
        m_t / m_p in the different-sized panels; must exceed r_m.
    phi_porous : float
        Filling factor of a porous body; must lie in (0, phi_c).
    phi_compact : float
        Filling factor of a compact body; must lie in [phi_c, 1].
    r_m : float or None
        Critical mass ratio; ``None`` uses the parameter set's ``r_m``.
    """

    resolution: int = 1000
    m_range: tuple[float, float] = (1.0e-12, 1.0e2)
    v_range: tuple[float, float] = (1.0e-4, 1.0e4)
    ratio_similar: float = 1.0
    ratio_different: float = 1.0e6
    phi_porous: float = 0.15
    phi_compact: float = 0.64
    r_m: float | None = None

    def replace(self, **changes) -> "MapSettings":
        """A copy with ``changes`` applied (not validated until used)."""
        return replace(self, **changes)


def _finite_positive(name: str, value) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x) or x <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return x


def validate_settings(settings: MapSettings, params: Params) -> float:
    """Check the held-fixed assumptions against the parameter set.

    A ratio or filling factor on the wrong side of r_m or phi_c would make a
    panel silently show another collision type, so this is an error.

    Returns
    -------
    float
        The critical mass ratio r_m in force.

    Raises
    ------
    ValueError
        With a one-line message naming the setting.
    """
    res = settings.resolution
    if isinstance(res, bool) or not isinstance(res, (int, np.integer)) or not 2 <= res <= MAX_RESOLUTION:
        raise ValueError(f"resolution must be an integer in [2, {MAX_RESOLUTION}], got {res!r}")
    for name, rng in (("m_range", settings.m_range), ("v_range", settings.v_range)):
        try:
            lo, hi = rng
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be a pair (min, max), got {rng!r}") from None
        lo = _finite_positive(f"{name} min", lo)
        hi = _finite_positive(f"{name} max", hi)
        if not lo < hi:
            raise ValueError(f"{name} must have min < max, got {rng!r}")
    r_m = params.r_m
    if settings.r_m is not None:
        try:
            r_m = float(settings.r_m)
        except (TypeError, ValueError):
            raise ValueError(f"r_m must be a finite number >= 1, got {settings.r_m!r}") from None
    if not (math.isfinite(r_m) and r_m >= 1):
        raise ValueError(f"r_m must be a finite number >= 1, got {r_m:g}")
    rs = _finite_positive("ratio_similar", settings.ratio_similar)
    rd = _finite_positive("ratio_different", settings.ratio_different)
    if not 1.0 <= rs <= r_m:
        raise ValueError(
            f"ratio_similar must lie in [1, r_m = {r_m:g}] for the similar-sized panels, got {rs:g}"
        )
    if not rd > r_m:
        raise ValueError(
            f"ratio_different must exceed r_m = {r_m:g} for the different-sized panels, got {rd:g}"
        )
    pp = _finite_positive("phi_porous", settings.phi_porous)
    pc = _finite_positive("phi_compact", settings.phi_compact)
    if not pp < params.phi_c:
        raise ValueError(f"phi_porous must be below phi_c = {params.phi_c:g} (porous), got {pp:g}")
    if not params.phi_c <= pc <= 1.0:
        raise ValueError(f"phi_compact must lie in [phi_c = {params.phi_c:g}, 1] (compact), got {pc:g}")
    return float(r_m)


def panel_filling_factors(panel: str, settings: MapSettings) -> tuple[float, float]:
    """(phi_p, phi_t) a panel is drawn with."""
    check_panel(panel)
    phi = {"p": settings.phi_porous, "c": settings.phi_compact}
    return float(phi[panel[0]]), float(phi[panel[1].lower()])


def panel_ratio(panel: str, settings: MapSettings) -> float:
    return float(settings.ratio_different if panel_is_different(panel) else settings.ratio_similar)


def log_grid(lo: float, hi: float, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Pixel edges and centres, uniform in log10 (centres = geometric means of edges)."""
    le = np.linspace(math.log10(lo), math.log10(hi), n + 1)
    lc = 0.5 * (le[:-1] + le[1:])
    return 10.0**le, 10.0**lc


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
    ctype = TYPES.index(panel)
    label = np.empty((n, n), dtype=np.int8)
    alt = np.empty((n, n), dtype=np.int8)
    p_label = np.empty((n, n), dtype=float)
    growth = np.empty((n, n), dtype=np.int8)
    alt_growth = np.empty((n, n), dtype=np.int8)
    g_table = _growth_table(ctype, v, p)
    vrow = v[None, :]
    # blocks of mass rows keep the per-pixel temporaries in cache; each block
    # is one PanelInputs with an (n_rows, 1) mass column and the (1, n_v) row
    step = max(1, CHUNK_PIXELS // n)
    for i0 in range(0, n, step):
        i1 = min(i0 + step, n)
        mcol = m[i0:i1, None]
        inputs = PanelInputs(mcol, mcol * ratio, vrow, phip, phit, p, m_mu_s1=mcol)
        lab, al, pl = evaluate_panel(panel, inputs)
        label[i0:i1], alt[i0:i1], p_label[i0:i1] = lab, al, pl
        _apply_growth(g_table, lab, growth[i0:i1])
        _apply_growth(g_table, al, alt_growth[i0:i1])
    hatched = alt >= 0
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
        label=label,
        alt=alt,
        p_label=p_label,
        growth=growth,
        alt_growth=alt_growth,
        hatched=hatched,
    )


def compute_all(params: Params | None = None, settings: MapSettings | None = None) -> dict[str, PanelMap]:
    """All eight panels, keyed by name in :data:`PANEL_ORDER`."""
    p = load_params() if params is None else params
    s = MapSettings() if settings is None else settings
    return {name: compute_panel(name, p, s) for name in PANEL_ORDER}

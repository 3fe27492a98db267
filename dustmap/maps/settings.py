"""What a regime map holds fixed and its axes (docs/model.md D2, docs/maps.md): :class:`MapSettings` and the panel layout.

A panel of Fig. 11 is drawn over projectile mass and velocity; the
thresholds also depend on the target mass and both filling factors, which a
map holds fixed: m_t = ratio x m_p (``ratio_similar`` 1 in the
similar-sized panels, ``ratio_different`` 1e6 in the different-sized ones),
phi = ``phi_porous`` (0.15) or ``phi_compact`` (0.64).  Settings on the wrong
side of r_m or phi_c would make a panel silently show another collision
type, so :func:`validate_settings` refuses them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..model.classify import MASS_LIMITS, PHI_MIN, VELOCITY_LIMITS
from ..model.collision_types import TYPES, type_description
from ..model.parameters import PARAM_SPECS
from ..model.params import Params

__all__ = [
    "MAX_RESOLUTION",
    "MIN_SPAN_DEX",
    "PANEL_ORDER",
    "PANEL_GRID",
    "MapSettings",
    "panel_description",
    "panel_filling_factors",
    "panel_is_different",
    "panel_ratio",
    "log_grid",
    "validate_settings",
    "check_panel",
]

#: Fig. 11 layout, row by row: similar-sized type (left column) next to its
#: different-sized counterpart (right column), in the order of the Sect. 4
#: panel paragraphs (pp/pP, cc/cC, cp/cP, pc/pC).
PANEL_GRID: tuple[tuple[str, str], ...] = (("pp", "pP"), ("cc", "cC"), ("cp", "cP"), ("pc", "pC"))
#: The eight panels in reading order of the composite figure.
PANEL_ORDER: tuple[str, ...] = tuple(name for row in PANEL_GRID for name in row)

#: Largest grid accepted (10^8 pixels per panel, about 1.2 GB of arrays).
MAX_RESOLUTION = 10000
#: Narrowest axis window [dex]: the exact geometry merges lines closer than 1e-11 dex
#: (``dustmap.maps.exact`` SNAP) and polishes crossings to 1e-14 dex, so a window must be far wider.
MIN_SPAN_DEX = 1e-6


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
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a number, got {value!r}")  # not "1_0", which float() reads as 10
    x = float(value)
    if not math.isfinite(x) or x <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return x


def _num(x: float) -> str:
    """A value as given, short where that is exact: 10.000001 must not read "10" next to a limit of 10."""
    return f"{x:g}" if float(f"{x:g}") == x else repr(float(x))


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
    if not isinstance(params, Params):
        raise TypeError(f"params must be a Params (dustmap.load_params(...)), got {params!r}")
    if not isinstance(settings, MapSettings):
        raise TypeError(f"settings must be a MapSettings, got {settings!r}")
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
        limits, unit = (MASS_LIMITS, "g") if name == "m_range" else (VELOCITY_LIMITS, "cm/s")
        if not (limits[0] <= lo and hi <= limits[1]):
            raise ValueError(f"{name} must lie within the inputs dustmap.classify accepts, "
                             f"{limits[0]:g} .. {limits[1]:g} {unit}, got {rng!r}")
        if not math.log10(hi) - math.log10(lo) >= MIN_SPAN_DEX:
            raise ValueError(f"{name} must span at least {MIN_SPAN_DEX:g} dex, got {rng!r}")
    r_m = params.r_m
    if settings.r_m is not None:
        try:
            r_m = float(settings.r_m)
        except (TypeError, ValueError):
            raise ValueError(f"r_m must be a finite number >= 1, got {settings.r_m!r}") from None
    lo, hi = PARAM_SPECS["r_m"].bounds[:2]
    if not (math.isfinite(r_m) and lo <= r_m <= hi):  # the parameter's range (D23), as classify's
        raise ValueError(f"r_m must be a finite number in [{lo:g}, {hi:g}] (the range of the parameter r_m), got {r_m:g}")
    rs = _finite_positive("ratio_similar", settings.ratio_similar)
    rd = _finite_positive("ratio_different", settings.ratio_different)
    if not 1.0 <= rs <= r_m:
        raise ValueError(
            f"ratio_similar must lie in [1, r_m = {r_m:g}] for the similar-sized panels, got {_num(rs)}"
        )
    if not rd > r_m:
        raise ValueError(
            f"ratio_different must exceed r_m = {r_m:g} for the different-sized panels, got {_num(rd)}"
        )
    m_max = float(settings.m_range[1])
    if not rd * m_max <= MASS_LIMITS[1]:  # the targets of the top row must be collisions classify accepts
        raise ValueError(
            f"ratio_different times the largest projectile mass {m_max:g} g must stay within {MASS_LIMITS[1]:g} g "
            f"(the largest target dustmap.classify accepts), i.e. at most {_num(MASS_LIMITS[1] / m_max)}, got {_num(rd)}"
        )
    pp = _finite_positive("phi_porous", settings.phi_porous)
    pc = _finite_positive("phi_compact", settings.phi_compact)
    if not pp < params.phi_c:
        raise ValueError(f"phi_porous must be below phi_c = {params.phi_c:g} (porous), got {_num(pp)}")
    if not pp >= PHI_MIN:
        raise ValueError(f"phi_porous must be >= {PHI_MIN:g} (the smallest filling factor dustmap.classify "
                         f"accepts), got {_num(pp)}")
    if not params.phi_c <= pc <= 1.0:
        raise ValueError(f"phi_compact must lie in [phi_c = {params.phi_c:g}, 1] (compact), got {_num(pc)}")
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

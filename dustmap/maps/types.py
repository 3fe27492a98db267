"""Fig. 10 as data: which collision type a pair (phi_p, phi_t) has, similar- and different-sized.

Sect. 4 and ``fig:categorization``: porous if phi < phi_c, compact if
phi >= phi_c; similar-sized if m_p <= m_t <= r_m m_p, different-sized if
m_t > r_m m_p.  :func:`type_regions` splits the (phi_p, phi_t) square
(0, 1]^2 at phi_c of the parameter set and names every part by the library's
:func:`dustmap.model.collision_types.collision_type` at its centre, with the
mass ratio the maps hold fixed on that side of r_m (D2), so the result
follows the parameter set and r_m.  Drawing: :mod:`dustmap.plot.types`.
No matplotlib here.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..model.collision_types import TYPES, collision_type, type_description
from ..model.params import load_params
from .settings import MapSettings, validate_settings

__all__ = ["TypeRegion", "TypeMap", "type_regions"]


@dataclass(frozen=True)
class TypeRegion:
    """One collision type in the (phi_p, phi_t) square.

    Attributes
    ----------
    name : str
        ``"pp"`` ... ``"cC"``.
    description : str
        ``"porous projectile, compact target"``.
    phi_p, phi_t : (float, float)
        The filling-factor ranges [lo, hi) (hi = 1 included) of the rectangle.
    """

    name: str
    description: str
    phi_p: tuple[float, float]
    phi_t: tuple[float, float]


@dataclass(frozen=True)
class TypeMap:
    """Both panels of Fig. 10.

    Attributes
    ----------
    phi_c, r_m : float
        The critical filling factor and mass ratio in force.
    similar, different : tuple of TypeRegion
        The four types for m_p <= m_t <= r_m m_p and for m_t > r_m m_p.
    ratio_similar, ratio_different : float
        The mass ratios at which each panel was evaluated (the maps').
    phi_porous, phi_compact : float
        The filling factors the maps hold fixed (D2), for marking.
    """

    phi_c: float
    r_m: float
    similar: tuple
    different: tuple
    ratio_similar: float
    ratio_different: float
    phi_porous: float
    phi_compact: float


def _regions(params, r_m: float, ratio: float) -> tuple[TypeRegion, ...]:
    cuts = ((0.0, params.phi_c), (params.phi_c, 1.0))
    out = []
    for xp in cuts:
        for yt in cuts:
            if xp[1] <= xp[0] or yt[1] <= yt[0]:
                continue  # phi_c = 1: no compact range
            name = TYPES[int(collision_type(1.0, ratio, 0.5 * sum(xp), 0.5 * sum(yt), params, r_m))]
            out.append(TypeRegion(name, type_description(name, size=False), xp, yt))
    return tuple(out)


def type_regions(params=None, settings: MapSettings | None = None) -> TypeMap:
    """The eight collision types over (phi_p, phi_t), as Fig. 10.

    Parameters
    ----------
    params : Params, optional
        phi_c and r_m (``settings.r_m`` overrides r_m, as ``--rm``); default the Güttler et al. (2010) set.
    settings : MapSettings, optional
        The maps' mass ratios (one per panel) and filling factors; validated.
    """
    s = MapSettings() if settings is None else settings
    params = load_params() if params is None else params
    r_m = validate_settings(s, params)
    return TypeMap(
        phi_c=float(params.phi_c),
        r_m=r_m,
        similar=_regions(params, r_m, float(s.ratio_similar)),
        different=_regions(params, r_m, float(s.ratio_different)),
        ratio_similar=float(s.ratio_similar),
        ratio_different=float(s.ratio_different),
        phi_porous=float(s.phi_porous),
        phi_compact=float(s.phi_compact),
    )

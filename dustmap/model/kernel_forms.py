"""The threshold comparisons of the compiled kernel: a second, division-light form of each (guarded).

The compiled kernel (:mod:`dustmap.model.kernel`) never computes a threshold
velocity the way :class:`~dustmap.model.panels.PanelInputs` does (numpy's SIMD
``cbrt``/``power`` are not available in numba).  It decides each comparison
``v op t`` of a rule table by an equivalent comparison ``lhs op rhs`` of two
products of powers, ``lhs = v**k * L`` and ``rhs = t**k * L`` in exact
arithmetic (for example ``v <= v_S1`` as ``v^2 m_p m_t <= 5 pi a0 F_roll (m_p + m_t)``),
built from ``+ - * /``, ``sqrt`` and the cube root :data:`CBRT_SOURCE`.

Exactness (docs/model.md Sect. 8).  Both sides are within a relative ~1e-13
of their exact values (each correctly rounded operation adds 2^-53, the cube
root at most 10 ulp, ``tests/model/test_kernel_forms.py`` measures them), and
numpy's thresholds are within ~1e-14 of theirs.  So wherever
``|lhs - rhs| > k * GUARD * rhs`` the comparison has the same outcome as
numpy's ``v op t``; inside that band (a relative 1e-12 in v, the band of the
scalar path) the kernel does not decide and the collision is recomputed by
the numpy code.  Every operand stays a normal float for all accepted inputs
and parameters (docs/model.md Sect. 8 gives the ranges), so the relative
bounds hold everywhere.

A threshold is the maximum of one or more *parts* (Eq. S3_threshold_porous_2
is ``max(v_Emin, v_crater)``): ``v >= max(a, b)`` is ``v >= a and v >= b``.
Thresholds without a form here (P_stick, the Exp 18 polygon) are never
compared in the kernel: a rule that needs one sends its collisions to the
numpy code.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from .physics import f3_cutoff_velocity

__all__ = ["Form", "FORMS", "EXACT", "FLAG_FORMS", "GUARD_LOG", "INTERMEDIATES", "CONSTANTS", "CBRT_SOURCE", "CBRT_MAX_ULP"]


class Form(NamedTuple):
    """``v op t``  <=>  ``lhs op rhs`` for every part (``t`` = the maximum of the parts' thresholds).

    Attributes
    ----------
    parts : tuple of (lhs, rhs, k)
        Python/numba source of ``v**k L`` and ``t**k L`` (both > 0) and the power ``k``.
    needs : tuple of str
        Keys of :data:`INTERMEDIATES` the sources use.
    """

    parts: tuple
    needs: tuple = ()


#: Shared intermediates of the forms: name -> (source, names it needs).  Locals of the
#: kernel's loop body: ``vv`` (velocity), ``mp``, ``mt``, ``php``, ``pht`` (ordered bodies),
#: constants ``k_<name>`` (:data:`CONSTANTS`).  With the radii a = (m / (4/3 pi rho0 phi))^(1/3),
#: ``a3p`` = a_p^3 and ``s1p`` = 1 + a_p / a_t, so that a_mu = a_p / (1 + a_p / a_t) gives
#: a_mu^3 = a_p^3 / s1p^3 and a_mu^2 = (a_p^3)^(2/3) / s1p^2: one cube root in all.
INTERMEDIATES: dict[str, tuple[str, tuple]] = {
    "v2": ("vv * vv", ()),
    "mm": ("mp * mt", ()),
    "ms": ("mp + mt", ()),
    "m_mu": ("mm / ms", ("mm", "ms")),  # the reduced mass
    "a3p": ("mp * k_inv_rho_volume / php", ()),  # a_p^3
    "s1p": ("1.0 + _cbrt((mp * pht) / (mt * php))", ()),  # 1 + a_p / a_t
    "phs": ("(min(php, pht) if k_s2_phi == 0.0 else php if k_s2_phi == 1.0 else pht if k_s2_phi == 2.0 else 0.5 * (php + pht))", ()),
    "r_s2": ("vv * v2 * (m_mu * math.sqrt(m_mu)) * (s1p * s1p) * k_inv_s2", ("v2", "m_mu", "s1p")),
    # the Exp 18 polygon's bounding box, widened / narrowed by GUARD_LOG (FLAG_FORMS)
    "e18_in_span": ("(mp >= k_e18_m_lo_in) & (mp <= k_e18_m_hi_in)", ()),
    "e18_v_below": ("vv < k_e18_v_lo", ()),
    "e18_known": ("(mp < k_e18_m_lo_out) | (mp >= k_e18_m_hi_out) | (e18_in_span & (e18_v_below | (vv > k_e18_v_hi)))", ("e18_in_span", "e18_v_below")),
}

#: threshold name -> its kernel form.
#:
#: * v_S1 = sqrt(C1 / m_mu), C1 = s1_energy_factor pi a0 F_roll:  v^2 m_p m_t  vs  C1 (m_p + m_t).
#: * v_S2 = hertz (C2 phi^(2/3) / m_mu)^(5/6), hertz = (15/32 m_mu a_mu^2 / G)^(1/3)
#:   = Ks m_mu^(-1/2) a_mu^(2/3) phi^(5/9); cubed twice with a_mu^2 = (a_p^3)^(2/3) / s1p^2:
#:   R^3  vs  (a_p^3)^2 phi^5, R = v^3 m_mu^(3/2) s1p^2 / Ks^3.  (R^3 may overflow or underflow
#:   only far from the threshold, where the comparison's outcome is the same.)
#: * v_cent = hertz (2 pi T a_mu / (m_mu eps^2))^(5/6) = Kc m_mu^(-1/2) a_mu^(3/2), with
#:   a_mu^3 = a_p^3 / s1p^3:  v^2 m_p m_t s1p^3 phi_p  vs  Kc^2 m_p (m_p + m_t) / (4/3 pi rho0).
#: * v_S3 (compact) = 1 / (4/3 gamma rho0 phi_p):  v (4/3 gamma rho0) phi_p  vs  1.
#: * v_S3 (porous) = max(sqrt(2 E_min / m_p), (m_p E_t^3 / (2 rho0^4 phi_p^4))^(1/6)):
#:   v^2 m_p  vs  2 E_min, and  v^6 phi_p^4  vs  E_t^3 / (2 rho0^4) m_p.
FORMS: dict[str, Form] = {
    "v_s1": Form((("v2 * mm", "k_s1 * ms", 2),), ("v2", "mm", "ms")),
    "v_s2": Form((("r_s2 * r_s2 * r_s2", "(a3p * a3p) * (phs * phs * phs * phs * phs)", 9),), ("r_s2", "a3p", "phs")),
    "v_cent": Form((("v2 * mm * (s1p * s1p * s1p) * php", "k_cent * mp * ms", 2),), ("v2", "mm", "ms", "s1p")),
    "v_s3_compact": Form((("vv * k_s3_compact * php", "1.0", 1),)),
    "v_s3_porous": Form((("v2 * mp", "k_s3_emin", 2), ("(v2 * v2) * (v2 * ((php * php) * (php * php)))", "k_s3_crater * mp", 6)), ("v2",)),
}

#: Relative margin of the polygon's bounding box: numpy's log10 of a mass or velocity and of a
#: vertex are within 1e-13 of the exact logarithms, far inside log10(1 + 1e-9) = 4.3e-10.
GUARD_LOG = 1e-9

#: Polygon flags decided in the kernel where that is exact: name -> (value, decided), sources.
#: Outside the polygon's mass span no edge spans the mass line: 0 crossings.  Strictly inside
#: it, the mass line crosses the closed polygon an even number (>= 2) of times, every crossing
#: at a log10 v between the vertices' smallest and largest: below all of them every crossing
#: counts (even, > 0: ``exp18_below``), above all of them none does.  Elsewhere (inside the
#: bounding box) numpy computes the flags (:mod:`dustmap.model.kernel_fixup`).
FLAG_FORMS: dict[str, tuple[str, str, tuple]] = {
    "exp18_inside": ("False", "e18_known", ("e18_known",)),
    "exp18_below": ("e18_in_span & e18_v_below", "e18_known", ("e18_known", "e18_in_span", "e18_v_below")),
}

#: Thresholds that are constants of the parameter set, computed by the same function as
#: PanelInputs (so compared exactly, no guard): name -> constant name.
EXACT: dict[str, str] = {"v_f3_cutoff": "v_f3_cutoff"}


def _hertz(p) -> float:
    return (15.0 / 32.0 / p.G) ** (1.0 / 3.0)


#: Constants of the forms (any rounding: guarded) and of EXACT (the very value numpy uses).
CONSTANTS: dict = {
    "s1": lambda p: p.s1_energy_factor * math.pi * p.a0 * p.F_roll,
    "inv_rho_volume": lambda p: 1.0 / (4.0 / 3.0 * math.pi * p.rho0),
    "s2_phi": lambda p: float({"min": 0, "projectile": 1, "target": 2}.get(p.s2_phi, 3)),
    "inv_s2": lambda p: 1.0 / (_hertz(p) * (2.0 * p.E0 / (p.a0**2 * p.epsilon**2)) ** (5.0 / 6.0)) ** 3,
    "cent": lambda p: (_hertz(p) * (2.0 * math.pi * p.T / p.epsilon**2) ** (5.0 / 6.0)) ** 2 / (4.0 / 3.0 * math.pi * p.rho0),
    "s3_compact": lambda p: 4.0 / 3.0 * p.gamma * p.rho0,
    "s3_emin": lambda p: 2.0 * p.E_min,
    "s3_crater": lambda p: p.E_t**3 / (2.0 * p.rho0**4),
    "v_f3_cutoff": lambda p: float(f3_cutoff_velocity(p)),
    "e18_m_lo_out": lambda p: min(p.exp18_polygon_m) * (1.0 - GUARD_LOG),
    "e18_m_lo_in": lambda p: min(p.exp18_polygon_m) * (1.0 + GUARD_LOG),
    "e18_m_hi_in": lambda p: max(p.exp18_polygon_m) * (1.0 - GUARD_LOG),
    "e18_m_hi_out": lambda p: max(p.exp18_polygon_m) * (1.0 + GUARD_LOG),
    "e18_v_lo": lambda p: min(p.exp18_polygon_v) * (1.0 - GUARD_LOG),
    "e18_v_hi": lambda p: max(p.exp18_polygon_v) * (1.0 + GUARD_LOG),
}


#: Largest error of :data:`CBRT_SOURCE`'s ``_cbrt`` against the correctly rounded cube root
#: that the tests accept (ulp); the guard assumes 10.
CBRT_MAX_ULP = 10

#: The cube root of a positive normal double without a division or a libm call (vectorizable).
#: ``f2i``/``i2f`` reinterpret the bits.  The high word's exponent divided by 3 gives
#: 2^(-e/3) to within 3.5% (checked exhaustively over mantissas by the tests); four
#: Newton steps y <- y (4/3 - x/3 y^3) for x^(-1/3) take the relative error e to
#: -2 e^2 each (3.5e-2, 2.5e-3, 1.3e-5, 3.2e-10, 2e-19); cbrt(x) = x y^2.
CBRT_SOURCE = '''
@njit(inline="always", error_model="numpy")
def _cbrt_start(x):
    return i2f((0x553EF0FF - ((((f2i(x) >> 32) & 0xFFFFFFFF) * 2863311531) >> 33)) << 32)


@njit(inline="always", error_model="numpy")
def _cbrt(x):
    y = _cbrt_start(x)
    x3 = x * (1.0 / 3.0)
    y = y * (4.0 / 3.0 - x3 * (y * y * y))
    y = y * (4.0 / 3.0 - x3 * (y * y * y))
    y = y * (4.0 / 3.0 - x3 * (y * y * y))
    y = y * (4.0 / 3.0 - x3 * (y * y * y))
    return x * y * y
'''

"""The scalar path: one collision given as Python floats, at plain-Python speed.

:func:`dustmap.classify` and :func:`dustmap.outcome` come here when every
input is a scalar (a Python float or int, a numpy scalar or a 0-d array).
The same code runs as for a batch -- the same rule tables
(:func:`~dustmap.model.panels.first_rule` reads :data:`PANEL_RULES`), the
same equations (:mod:`dustmap.model.physics`) and products
(:mod:`dustmap.model.products`) on Python floats -- but only the collision's
own panel is consulted and its rules are tried in order, so only the
thresholds up to the deciding rule are computed.

Exactness.  The classification computes its thresholds in
:class:`ScalarInputs` with ``math`` (a numpy call on a float costs ~150 ns,
``math.cbrt`` ~30 ns).  Those built only from ``+ - * / sqrt`` (v_S1, the
S3 threshold of a compact projectile, the reduced mass) are the same bits as
numpy's; the three with cube roots and fractional powers (v_S2, v_cent,
v_S3 of a porous projectile, :data:`APPROX`) differ from numpy's by at most
~20 ulp.  Their comparisons are *guarded*
(:meth:`~dustmap.model.conditions.Cond.compile_guarded`): within a relative
1e-12 of such a threshold the scalar path does not decide but recomputes the
collision with :class:`~dustmap.model.panels.PanelInputs` on floats, which
uses numpy's functions (:mod:`dustmap.model.xmath`) and so gives the batch
path's bits.  Probabilities (P_stick), the Exp 18 polygon and all products
are computed by the shared code itself (numpy's transcendental functions on
floats), so they are the same bits as for a batch.  These math formulas are
the only second form of an equation in the package; ``tests/model/
test_scalar_path.py`` compares each with :class:`PanelInputs` to 1e-14 and
the whole scalar path with the batch path on the golden grid, the stability
cases and 1e5 random collisions, so any drift fails.

Result types: the fields of :class:`~dustmap.Classification` and the scalar
fields of :class:`~dustmap.Products` are numpy scalars (``np.int8``,
``np.float64``, ``np.bool_``) rather than 0-d arrays: they have the same
dtype, ``shape == ()``, ``ndim == 0`` and behave the same in every documented
use (indexing a name table, ``int()``/``float()``, comparisons, arithmetic,
``np.asarray``, ``outcomes()``, ``type_names``); they cost ~80 ns to make
instead of ~200 ns (docs/performance.md).  Only in-place assignment
(``c.label[...] = 3``) is not possible.  ``mass`` and ``phi`` are (3,) arrays.
"""

from __future__ import annotations

import math

import numpy as np

from .collision_types import TYPES
from . import physics as ph
from .conditions import Undecided
from .outcomes import LABEL_CODES, OUTCOMES
from .classify import MASS_LIMITS, PHI_MIN, VELOCITY_LIMITS, Classification, validate_inputs
from .panels import PanelInputs, compile_first_rule, first_rule, growth_code, lazy
from .products import Products, b1_breakup, breakup_is_target

__all__ = ["ScalarInputs", "APPROX", "classify_floats", "classification_of", "outcome_of"]

_I8 = {k: np.int8(k) for k in range(-1, 128)}  # immutable, so shared
_BOOL = (np.False_, np.True_)
_F64 = np.float64
_ONE = np.float64(1.0)  # immutable, so shared
_ZERO = np.float64(0.0)
_SET_DICT = object.__setattr__
_B1 = LABEL_CODES["B1"]
(_MLO, _MHI), (_VLO, _VHI) = MASS_LIMITS, VELOCITY_LIMITS


# --------------------------------------------------------------------------
# thresholds of one collision in plain math (see the module docstring)
# --------------------------------------------------------------------------
_FOUR_THIRDS_PI = 4.0 / 3.0 * math.pi
_cbrt = math.cbrt
_sqrt = math.sqrt


def _s2_group(c, name):
    """a_mu, hertz, v_s2 and v_cent at once (Eqs. S2_threshold and centrifugal, as ph.v_s2 / ph.v_centrifugal)."""
    p, m_mu = c.p, c.m_mu
    k = _FOUR_THIRDS_PI * p.rho0
    ap, at = _cbrt(c.mp / (k * c.phip)), _cbrt(c.mt / (k * c.phit))
    a_mu = ap / (1.0 + ap / at)
    hertz = _cbrt((15.0 / 32.0) * m_mu * a_mu * a_mu / p.G)
    phi23 = _cbrt(ph.s2_phi(c.phip, c.phit, p))
    inner_s2 = (2.0 * p.E0 / (p.a0**2 * p.epsilon**2)) * (phi23 * phi23) / m_mu
    inner_cent = (2.0 * math.pi * p.T / p.epsilon**2) * a_mu / m_mu
    d = c.__dict__
    d["a_mu"], d["hertz"] = a_mu, hertz
    d["v_s2"], d["v_cent"] = hertz * inner_s2 ** (5.0 / 6.0), hertz * inner_cent ** (5.0 / 6.0)
    return d[name]


def _v_s3_compact(c):
    p = c.p
    return 1.0 / (4.0 / 3.0 * p.gamma * p.rho0 * c.phip)  # Eq. S3_threshold_compact, as ph.v_s3_compact


def _v_s3_porous(c):
    p, mp = c.p, c.mp
    v_emin = _sqrt(2.0 * p.E_min / mp)
    v_crater = (mp * p.E_t**3 / (2.0 * p.rho0**4 * c.phip**4.0)) ** (1.0 / 6.0)
    return v_emin if v_emin >= v_crater else v_crater  # Eq. S3_threshold_porous_2, as ph.v_s3_porous


_MATH = {
    "a_mu": lambda c: _s2_group(c, "a_mu"),
    "hertz": lambda c: _s2_group(c, "hertz"),
    "v_s2": lambda c: _s2_group(c, "v_s2"),
    "v_cent": lambda c: _s2_group(c, "v_cent"),
    "v_s3_compact": _v_s3_compact,
    "v_s3_porous": _v_s3_porous,
}
#: Thresholds that ScalarInputs computes to a few ulp only (their comparisons are guarded).
APPROX = frozenset({"a_mu", "hertz", "v_s2", "v_cent", "v_s3_porous"})


class ScalarInputs:
    """One collision (Python floats) for the guarded compiled panel functions.

    Thresholds of :data:`_MATH` are computed with ``math`` on first use; every
    other quantity (P_stick, the Exp 18 polygon, v_f3_cutoff) is taken from
    :class:`~dustmap.model.panels.PanelInputs` on the same floats (numpy's bits).
    """

    def __init__(self, mp, mt, v, phip, phit, p):
        self.mp, self.mt, self.v, self.phip, self.phit, self.p = mp, mt, v, phip, phit, p
        # every panel starts with S1: its threshold is always needed (ph.reduced_mass, ph.v_s1: the same bits)
        self.m_mu = m_mu = mp / (1.0 + mp / mt)
        self.v_s1 = _sqrt(p.s1_energy_factor * math.pi * p.a0 * p.F_roll / m_mu)

    @lazy
    def _exact(self) -> PanelInputs:
        return self.exact()

    def exact(self) -> PanelInputs:
        """The same collision as :class:`PanelInputs` (numpy's functions on floats: the batch path's bits)."""
        c = PanelInputs.__new__(PanelInputs)
        c.mp, c.mt, c.v, c.phip, c.phit, c.p, c._m_mu_s1 = self.mp, self.mt, self.v, self.phip, self.phit, self.p, None
        return c


def _delegate(name):
    def get(self):
        return getattr(self._exact, name)

    return get


for _name, _x in vars(PanelInputs).items():
    if isinstance(_x, lazy):
        setattr(ScalarInputs, _name, lazy(_MATH.get(_name) or _delegate(_name), name=_name))

class _Guarded(dict):
    """panel -> the guarded compiled rule function, compiled on first use."""

    def __missing__(self, panel):
        fn = self[panel] = compile_first_rule(panel, APPROX)
        return fn


_GUARDED_RULE = _Guarded()


def classify_floats(m1, m2, v, phi1, phi2, p, r_m):
    """Validate, order, type and classify one collision of Python floats.

    Returns the tuple (ctype, label, alt, p_label, growth, alt_growth,
    breakup_is_target, first_is_projectile, mp, mt, phip, phit) of Python
    numbers, as :func:`dustmap.model.classify._classify_chunk` and
    :func:`~dustmap.model.collision_types.order_bodies` would give.
    """
    if not (_MLO <= m1 <= _MHI and _MLO <= m2 <= _MHI and _VLO <= v <= _VHI and PHI_MIN <= phi1 <= 1.0 and PHI_MIN <= phi2 <= 1.0):
        validate_inputs(m1, m2, v, phi1, phi2)  # raises the InputError naming the quantity
    if m1 < m2 or (m1 == m2 and phi1 <= phi2):  # D16
        first, mp, mt, phip, phit = True, m1, m2, phi1, phi2
    else:
        first, mp, mt, phip, phit = False, m2, m1, phi2, phi1
    phi_c = p.phi_c
    ctype = 4 * (mt > (p.r_m if r_m is None else r_m) * mp) + 2 * (phip >= phi_c) + (phit >= phi_c)
    panel = TYPES[ctype]
    c = ScalarInputs(mp, mt, v, phip, phit, p)
    try:
        label, alt, prob = _GUARDED_RULE[panel](c)
    except Undecided:  # within 1e-12 of an approximate threshold: decide with numpy's bits
        c = c.exact()
        label, alt, prob = first_rule(panel, c)
    growth = growth_code(label, ctype, c)
    alt_growth = growth_code(alt, ctype, c) if alt >= 0 else -1
    return ctype, label, alt, prob, growth, alt_growth, breakup_is_target(phip, phit, p), first, mp, mt, phip, phit


def classification_of(fields, v, p):
    """A :class:`~dustmap.Classification` of numpy scalars from :func:`classify_floats`'s tuple."""
    ctype, label, alt, prob, growth, alt_growth, brk, first, mp, mt, phip, phit = fields
    c = object.__new__(Classification)  # a frozen dataclass: set its __dict__ at once (no per-field __setattr__)
    _SET_DICT(c, "__dict__", {
        "ctype": _I8[ctype], "label": _I8[label], "alt_label": _I8[alt], "p_label": _ONE if prob == 1.0 else _F64(prob),
        "p_frag": float(p.p_frag_b1), "growth": _I8[growth], "alt_growth": _I8[alt_growth],
        "breakup_is_target": _BOOL[brk], "first_is_projectile": _BOOL[first],
        "mp": _F64(mp), "mt": _F64(mt), "phip": _F64(phip), "phit": _F64(phit), "v": _F64(v),
    })  # fmt: skip
    return c


def _products(f: dict, shared: dict, phip: float, phit: float) -> Products:
    """A Products of numpy scalars from the fields ``f`` a products function set (the rest empty, as
    :func:`~dustmap.model.products.empty_fields`); ``shared`` holds the immutable values common to the branches."""
    out = object.__new__(Products)  # a frozen dataclass: set its __dict__ at once
    d = shared.copy()
    get = f.get
    d["mass"] = np.array((get("mass0", 0.0), get("mass1", 0.0), get("mass2", 0.0)))
    d["phi"] = np.array((get("phi0", phit), get("phi1", phip), get("phi2", phit)))
    for k in _SCALAR_FIELDS:
        x = get(k)
        if x is not None and (x != 0.0 or _copysign(1.0, x) < 0):  # zeros (not -0.0) stay the shared default
            d[k] = _F64(x)
    x = get("frag_phi")
    if x is not None and x != phip:
        d["frag_phi"] = _F64(x)
    _SET_DICT(out, "__dict__", d)
    return out


_SCALAR_FIELDS = ("frag_mass", "frag_largest", "mass_transferred", "mass_eroded", "target_mass_change")
_copysign = math.copysign
_SHARED: dict = {}


def _shared(p, phip: float) -> dict:
    """The immutable Products values of one collision's three branches (per parameter set: frag_index, kappa)."""
    base = _SHARED.get(id(p))
    if base is None or base[0] is not p:
        if len(_SHARED) > 64:
            _SHARED.clear()
        base = _SHARED[id(p)] = (p, {**dict.fromkeys(_SCALAR_FIELDS, _ZERO), "frag_index": float(p.lambda_frag), "frag_kappa": float(p.kappa)})
    d = base[1].copy()
    d["frag_phi"] = _F64(phip)
    return d


class _Bodies:
    """One collision for the products functions (the attributes of :class:`~dustmap.model.products.Bodies`)."""

    __slots__ = ("ctype", "mp", "mt", "v", "phip", "phit", "vol_p", "vol_t")

    def __init__(self, ctype, mp, mt, v, phip, phit, rho0):
        self.ctype, self.mp, self.mt, self.v, self.phip, self.phit = ctype, mp, mt, v, phip, phit
        self.vol_p, self.vol_t = mp / (rho0 * phip), mt / (rho0 * phit)  # ph.volume


def outcome_of(fields, v, p, cls):
    """The :class:`~dustmap.Outcome` of one classified collision: classification and three product branches."""
    ctype, label, alt = fields[0], fields[1], fields[2]
    mp, mt, phip, phit = fields[8:12]
    b = _Bodies(ctype, mp, mt, v, phip, phit, p.rho0)
    made = {}
    for code in (label, alt):
        if code >= 0 and code not in made:
            made[code] = OUTCOMES[code].products(b, p, False)
    if _B1 in made:  # the B1 breakup variant, from the B1 products already made (D10)
        made["breakup"] = b1_breakup(made[_B1], b, p)
    shared = _shared(p, phip)
    none: dict = {}
    out = object.__new__(cls)
    _SET_DICT(out, "__dict__", {
        "classification": classification_of(fields, v, p),
        "primary": _products(made[label], shared, phip, phit),
        "alternative": _products(made[alt] if alt >= 0 else none, shared, phip, phit),
        "breakup": _products(made.get("breakup", none), shared, phip, phit),
    })  # fmt: skip
    return out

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
(:meth:`~dustmap.model.conditions.Cmp.atom_code`): within a relative
1e-12 of such a threshold the scalar path does not decide but recomputes the
collision with :class:`~dustmap.model.panels.PanelInputs` on floats, which
uses numpy's functions (:mod:`dustmap.model.xmath`) and so gives the batch
path's bits.  Probabilities (P_stick), the Exp 18 polygon and v_f3_cutoff
(:data:`SAME_ON_FLOATS`) are computed by PanelInputs' own functions on the
floats, and all products by the shared products code (numpy's transcendental
functions on floats), so they are the same bits as for a batch.  These math
formulas are the only second form of an equation in the package;
``tests/model/test_scalar_path.py`` compares each with :class:`PanelInputs`
to 1e-14 and the whole scalar path with the batch path on the golden grid,
the stability cases and 1e5 random collisions, so any drift fails.

Speed (docs/performance.md).  A call's cost is Python object work, not the
model: validation, a :class:`ScalarInputs`, the rule function, a
Classification of 14 numpy scalars (~1 us); an Outcome adds the products
functions (numpy's ``power``/``log10``/``exp`` on a float, ~0.1-0.4 us a call,
to stay bit-identical) and three Products of two (3,) arrays each (~1 us
each).  The products functions all run in the call; the Products objects
holding their values are made when a branch is first read
(:mod:`dustmap.model.pending`: the fields each branch's function set wait in
the Outcome), so a caller reading only ``primary`` does not pay for the
other two.  What can be done once is done once: per parameter set
(:func:`setup_of`: constants of Eqs. S1_threshold, S2_threshold and
centrifugal, multiplied in the physics functions' order, so the same bits;
the fields of an empty Products), per panel (the compiled rule function) and
per collision (the ScalarInputs also serves as the products functions'
bodies).  Numpy scalars are made as ``_ONE * x`` (1.0 * x is exact), faster
than ``np.float64(x)``.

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
from .panels import PanelInputs, compile_first_rule, first_rule, growth_by_type, growth_code, lazy
from .pending import PENDING
from .products import Products, b1_breakup, breakup_is_target

__all__ = ["ScalarInputs", "scalar_inputs", "APPROX", "SAME_ON_FLOATS", "setup_of", "classify_floats", "outcome_floats"]

_I8 = tuple(np.int8(k) for k in range(128)) + (np.int8(-1),)  # index -1 gives np.int8(-1); immutable, so shared
_BOOL = (np.False_, np.True_)
_ONE = np.float64(1.0)  # immutable, so shared
_ZERO = np.float64(0.0)
_new = object.__new__
_SET_DICT = object.__setattr__
_B1 = LABEL_CODES["B1"]
_GROWTH = growth_by_type()  # [ctype][label]: growth code, None where growth_code decides
(_MLO, _MHI), (_VLO, _VHI) = MASS_LIMITS, VELOCITY_LIMITS


# --------------------------------------------------------------------------
# what the scalar path takes from a parameter set, once per set
# --------------------------------------------------------------------------
_FOUR_THIRDS_PI = 4.0 / 3.0 * math.pi
_SCALAR_FIELDS = ("frag_mass", "frag_largest", "mass_transferred", "mass_eroded", "target_mass_change")
_SCALAR_SET = frozenset(_SCALAR_FIELDS)


class _Setup:
    """The values of one parameter set the scalar path uses on every call (:func:`setup_of`).

    Each constant is multiplied in the order of the expression of :mod:`~dustmap.model.physics`
    it is taken from (a parenthesised or leading factor there), so using it changes no bit.

    Attributes
    ----------
    p : Params
    s1 : float
        5 pi a0 F_roll, the numerator of Eq. S1_threshold (:func:`~dustmap.model.physics.v_s1`).
    k_radius : float
        4/3 pi rho0 of :func:`~dustmap.model.physics.radius`.
    k_s2, k_cent : float
        The constant factors of the inner terms of :func:`~dustmap.model.physics.v_s2`
        (2 E0 / (a0^2 eps^2)) and :func:`~dustmap.model.physics.v_centrifugal` (2 pi T / eps^2).
    phi_c, r_m, G : float
    p_frag : float
        ``Classification.p_frag``.
    empty : dict
        The immutable fields of an empty :class:`~dustmap.Products` (zeros; frag_index, frag_kappa).
    """

    __slots__ = ("p", "s1", "k_radius", "k_s2", "k_cent", "phi_c", "r_m", "G", "p_frag", "empty")

    def __init__(self, p):
        self.p, self.phi_c, self.r_m, self.G, self.p_frag = p, p.phi_c, p.r_m, p.G, float(p.p_frag_b1)
        self.s1 = p.s1_energy_factor * math.pi * p.a0 * p.F_roll
        self.k_radius = _FOUR_THIRDS_PI * p.rho0
        self.k_s2 = 2.0 * p.E0 / (p.a0**2 * p.epsilon**2)
        self.k_cent = 2.0 * math.pi * p.T / p.epsilon**2
        self.empty = {**dict.fromkeys(_SCALAR_FIELDS, _ZERO), "frag_index": float(p.lambda_frag), "frag_kappa": float(p.kappa)}


_SETUPS: dict[int, _Setup] = {}


def setup_of(p) -> _Setup:
    """The :class:`_Setup` of ``p``, made on first use (held by ``id``, checked by identity; at most 64 kept)."""
    s = _SETUPS.get(id(p))
    if s is None or s.p is not p:
        if len(_SETUPS) >= 64:
            _SETUPS.clear()
        s = _SETUPS[id(p)] = _Setup(p)
    return s


# --------------------------------------------------------------------------
# thresholds of one collision in plain math (see the module docstring)
# --------------------------------------------------------------------------
_cbrt = math.cbrt
_sqrt = math.sqrt


def _s2_group(c):
    """a_mu, hertz, v_s2 and v_cent at once (Eqs. S2_threshold and centrifugal, as ph.v_s2 / ph.v_centrifugal)."""
    s, m_mu = c.s, c.m_mu
    k = s.k_radius
    ap = _cbrt(c.mp / (k * c.phip))  # ph.radius
    at = _cbrt(c.mt / (k * c.phit))
    a_mu = ap / (1.0 + ap / at)  # ph.reduced_radius
    hertz = _cbrt((15.0 / 32.0) * m_mu * a_mu * a_mu / s.G)  # ph.hertz_factor
    phi23 = _cbrt(ph.s2_phi(c.phip, c.phit, c.p))
    d = c.__dict__
    d["a_mu"] = a_mu
    d["hertz"] = hertz
    d["v_s2"] = hertz * (s.k_s2 * (phi23 * phi23) / m_mu) ** (5.0 / 6.0)
    d["v_cent"] = hertz * (s.k_cent * a_mu / m_mu) ** (5.0 / 6.0)
    return d


def _v_s3_compact(c):
    p = c.p
    return 1.0 / (4.0 / 3.0 * p.gamma * p.rho0 * c.phip)  # Eq. S3_threshold_compact, as ph.v_s3_compact


def _v_s3_porous(c):
    p, mp = c.p, c.mp
    v_emin = _sqrt(2.0 * p.E_min / mp)
    v_crater = (mp * p.E_t**3 / (2.0 * p.rho0**4 * c.phip**4.0)) ** (1.0 / 6.0)
    return v_emin if v_emin >= v_crater else v_crater  # Eq. S3_threshold_porous_2, as ph.v_s3_porous


_MATH = {
    "a_mu": lambda c: _s2_group(c)["a_mu"],
    "hertz": lambda c: _s2_group(c)["hertz"],
    "v_s2": lambda c: _s2_group(c)["v_s2"],
    "v_cent": lambda c: _s2_group(c)["v_cent"],
    "v_s3_compact": _v_s3_compact,
    "v_s3_porous": _v_s3_porous,
}
#: Thresholds that ScalarInputs computes to a few ulp only (their comparisons are guarded).
APPROX = frozenset({"a_mu", "hertz", "v_s2", "v_cent", "v_s3_porous"})
#: Quantities that ScalarInputs computes with :class:`PanelInputs`'s own functions on its floats: they
#: read only the inputs, the parameters and each other, never an :data:`APPROX` threshold (tested), so
#: they are numpy's bits.  Every other quantity is delegated to a :class:`PanelInputs` of the collision.
SAME_ON_FLOATS = frozenset({"p_stick_pP", "v_f3_cutoff", "exp18_edges", "exp18_crossings", "exp18_inside", "exp18_below"})


class ScalarInputs:
    """One collision (Python floats) for the guarded compiled panel functions.

    Thresholds of :data:`_MATH` are computed with ``math`` on first use; the
    quantities of :data:`SAME_ON_FLOATS` (P_stick, the Exp 18 polygon,
    v_f3_cutoff) by :class:`~dustmap.model.panels.PanelInputs`'s functions,
    any other one is taken from a PanelInputs of the same floats: numpy's bits.
    Made by :func:`scalar_inputs`.
    """

    @lazy
    def _exact(self) -> PanelInputs:
        return self.exact()

    def exact(self) -> PanelInputs:
        """The same collision as :class:`PanelInputs` (numpy's functions on floats: the batch path's bits)."""
        c = _new(PanelInputs)  # as PanelInputs(mp, mt, v, phip, phit, p) of floats, without its conversions
        c.mp, c.mt, c.v, c.phip, c.phit, c.p, c._m_mu_s1 = self.mp, self.mt, self.v, self.phip, self.phit, self.p, None
        return c


def scalar_inputs(mp, mt, v, phip, phit, p, s=None) -> ScalarInputs:
    """The :class:`ScalarInputs` of one ordered collision of floats (``s``: the :class:`_Setup` of ``p``).

    The reduced mass and v_S1 are set at once: every panel starts with S1.
    """
    c = _new(ScalarInputs)  # no __init__: a plain function call is cheaper than a class call
    c.mp = mp
    c.mt = mt
    c.v = v
    c.phip = phip
    c.phit = phit
    c.p = p
    c.s = s = setup_of(p) if s is None else s
    c.m_mu = m_mu = mp / (1.0 + mp / mt)  # ph.reduced_mass: the same bits
    c.v_s1 = _sqrt(s.s1 / m_mu)  # ph.v_s1: the same bits
    return c


def _delegate(name):
    def get(self):
        return getattr(self._exact, name)

    return get


for _name, _x in vars(PanelInputs).items():
    if isinstance(_x, lazy):
        _fn = _MATH.get(_name) or (_x.fn if _name in SAME_ON_FLOATS else _delegate(_name))
        setattr(ScalarInputs, _name, lazy(_fn, name=_name))


#: Per collision type code, the guarded compiled rule function of its panel (compiled on first use).
_GUARDED_RULE: list = [None] * len(TYPES)


def _guarded_rule(ctype):
    fn = _GUARDED_RULE[ctype] = compile_first_rule(TYPES[ctype], APPROX)
    return fn


# --------------------------------------------------------------------------
# one collision: classification, then products
# --------------------------------------------------------------------------
def classify_floats(m1, m2, v, phi1, phi2, p, r_m):
    """Validate, order, type and classify one collision of Python floats.

    Body order as :func:`~dustmap.model.collision_types.order_bodies`, type as
    :func:`~dustmap.model.collision_types.collision_type`, outcome as
    :func:`~dustmap.model.classify._classify_chunk`.

    Returns
    -------
    cls : Classification
        Of numpy scalars (the module docstring).
    c : ScalarInputs or PanelInputs
        The ordered collision (``mp``, ``mt``, ``v``, ``phip``, ``phit``: Python floats).
    ctype, label, alt : int
        Type and label codes (``alt`` -1 where the outcome is certain).
    s : _Setup
        Of ``p``.
    """
    if not (_MLO <= m1 <= _MHI and _MLO <= m2 <= _MHI and _VLO <= v <= _VHI and PHI_MIN <= phi1 <= 1.0 and PHI_MIN <= phi2 <= 1.0):
        validate_inputs(m1, m2, v, phi1, phi2)  # raises the InputError naming the quantity
    s = _SETUPS.get(id(p))
    if s is None or s.p is not p:
        s = setup_of(p)
    if m1 < m2 or (m1 == m2 and phi1 <= phi2):  # D16
        first, mp, mt, phip, phit = True, m1, m2, phi1, phi2
    else:
        first, mp, mt, phip, phit = False, m2, m1, phi2, phi1
    phi_c = s.phi_c
    ctype = 4 * (mt > (s.r_m if r_m is None else float(r_m)) * mp) + 2 * (phip >= phi_c) + (phit >= phi_c)  # an int
    c = scalar_inputs(mp, mt, v, phip, phit, p, s)
    try:
        label, alt, prob = (_GUARDED_RULE[ctype] or _guarded_rule(ctype))(c)
    except Undecided:  # within 1e-12 of an approximate threshold: decide with numpy's bits
        c = c.exact()
        label, alt, prob = first_rule(TYPES[ctype], c)
    row = _GROWTH[ctype]
    growth, alt_growth = row[label], row[alt]
    if growth is None:
        growth = growth_code(label, ctype, c)
    if alt_growth is None:
        alt_growth = growth_code(alt, ctype, c)
    cls = _new(Classification)  # a frozen dataclass: set its __dict__ at once (no per-field __setattr__)
    _SET_DICT(cls, "__dict__", {
        "ctype": _I8[ctype], "label": _I8[label], "alt_label": _I8[alt], "p_label": _ONE if prob == 1.0 else _ONE * prob,
        "p_frag": s.p_frag, "growth": _I8[growth], "alt_growth": _I8[alt_growth],
        "breakup_is_target": _BOOL[breakup_is_target(phip, phit, p)], "first_is_projectile": _BOOL[first],
        "mp": _ONE * mp, "mt": _ONE * mt, "phip": _ONE * phip, "phit": _ONE * phit, "v": _ONE * v,
    })  # fmt: skip  (_ONE * x: x as an np.float64, exactly; faster than np.float64(x))
    return cls, c, ctype, label, alt, s


def outcome_floats(m1, m2, v, phi1, phi2, p, r_m, cls):
    """The :class:`~dustmap.Outcome` (class ``cls``) of one collision of Python floats.

    The classification (:func:`classify_floats`), then the products of each branch by
    the label's products function (:data:`~dustmap.model.outcomes.OUTCOMES`), and the
    B1 breakup variant from the B1 products (D10), as :func:`dustmap.model.outcome.outcome_of`.
    """
    klass, c, ctype, label, alt, s = classify_floats(m1, m2, v, phi1, phi2, p, r_m)
    # the collision's inputs serve as the products functions' Bodies (the attributes of products.Bodies)
    mp, mt, phip, phit, rho0 = c.mp, c.mt, c.phip, c.phit, p.rho0
    b = c
    b.ctype = ctype
    b.vol_p = mp / (rho0 * phip)  # ph.volume: the same bits
    b.vol_t = mt / (rho0 * phit)
    f = OUTCOMES[label].products(b, p, False)
    fa = OUTCOMES[alt].products(b, p, False) if alt >= 0 else None
    fb = b1_breakup(f, b, p) if label == _B1 else b1_breakup(fa, b, p) if alt == _B1 else None
    out = _new(cls)  # a frozen dataclass: fill its __dict__ (no per-field __setattr__)
    d = out.__dict__
    d["classification"] = klass
    d[PENDING] = (_branch, (f, fa, fb, s, phip, phit))  # each branch's Products: made on its first access (pending.py)
    return out


_copysign = math.copysign
_array = np.array
_Z3 = np.zeros(3)  # only ever copied
_SLOT_INDEX = {f"{name}{i}": k * 3 + i for k, name in enumerate(("mass", "phi")) for i in range(3)}
_BRANCH = {"primary": 0, "alternative": 1, "breakup": 2}


def _branch(arg: tuple, name: str) -> Products:
    """The Products of the branch ``name`` (of numpy scalars and two (3,) arrays of its own).

    ``arg`` is ``(f, fa, fb, setup, phip, phit)`` of :func:`outcome_floats`: the fields each
    branch's products function set (None: an empty branch).  The fields it does not set keep
    the values of :func:`~dustmap.model.products.empty_fields` (``setup.empty``: shared numpy
    scalars, immutable; phi's placeholders phi_t, phi_p, phi_t).
    """
    f, s, phip, phit = arg[_BRANCH[name]], arg[3], arg[4], arg[5]
    out = _new(Products)  # a frozen dataclass: fill its __dict__
    d = out.__dict__
    d.update(s.empty)
    d["frag_phi"] = _ONE * phip
    d["mass"] = mass = _Z3.copy()
    d["phi"] = phi = _array((phit, phip, phit))
    if f is None:
        return out
    for k, x in f.items():
        i = _SLOT_INDEX.get(k)
        if i is not None:  # mass0 .. phi2
            if i < 3:
                mass[i] = x
            else:
                phi[i - 3] = x
        elif k in _SCALAR_SET:
            if x != 0.0 or _copysign(1.0, x) < 0.0:  # zeros (not -0.0) keep the shared default
                d[k] = _ONE * x
        elif k == "frag_phi" and x != phip:
            d[k] = _ONE * x
    return out

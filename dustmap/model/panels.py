"""The panel rules of Sect. 4 (Fig. 11): one ordered rule table per collision type.

The eight panels are ordered rule tables, written once as data in
:data:`PANEL_RULES`: the first :class:`Rule` whose condition holds decides
the outcome (precedence: decision D1 of ``docs/model.md``).  A rule may carry
a probability: "S2 with P_stick, otherwise B2".  Conditions are written in
the small language of :mod:`dustmap.model.conditions` (``V``, ``MP``,
``T.<threshold>``, ``P.<parameter>``).  The thresholds a panel needs are
computed lazily by :class:`PanelInputs`, so a panel computes only what it
uses, and a map can pass (n_m, 1) mass columns against a (1, n_v) velocity
row: the thresholds are then evaluated once per mass column.

Every path reads these tables: :func:`evaluate_panel` (arrays, every rule's
condition at once), :func:`first_rule` (one collision of Python floats: the
first rule that holds, computing only the thresholds it reaches),
:class:`dustmap.Pairs` and the compiled kernel (:mod:`dustmap.model.kernel`).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from . import physics as ph
from . import xmath as xm
from .collision_types import TYPES
from .conditions import ALWAYS, CODE_GLOBALS, MP, V, Cond, Flag, P, Ref, T
from .outcomes import GROWTH, LABEL_CODES, NO_LABEL, label_growth_table
from .regions import EXP4, PC_LIGHT

__all__ = [
    "Rule",
    "PANEL_RULES",
    "GROWTH_EXCEPTIONS",
    "PanelInputs",
    "evaluate_panel",
    "first_rule",
    "compile_first_rule",
    "label_growth",
    "growth_code",
    "growth_by_type",
]

_L = LABEL_CODES
_LABEL_GROWTH_OR_NONE = label_growth_table()  # index label + 1


class Rule(NamedTuple):
    """One line of a panel's rule table.

    Attributes
    ----------
    when : Cond
        Where the rule applies (the first applicable rule of a table decides).
    label : str
        The outcome.
    alt : str or None
        The alternative outcome of a probabilistic rule.
    p : float or Ref
        Probability of ``label`` (``alt`` has ``1 - p``); 1 for a certain
        outcome; ``T.<name>`` / ``P.<name>`` for a computed one.
    """

    when: Cond
    label: str
    alt: str | None = None
    p: Any = 1.0

    def probability(self, c):
        """The rule's probability for the inputs ``c`` (array or float)."""
        return self.p.value(c) if isinstance(self.p, Ref) else self.p


# ---------------------------------------------------------------------------
# The conditions (Sect. 3) and the eight rule tables (Sect. 4).
# ---------------------------------------------------------------------------
S1 = V <= T.v_s1  # Eq. S1_threshold
FRAG = V > P.v_frag  # Eq. canonic_frag_threshold: v > 100 cm/s
S2 = (V <= T.v_s2) & (V < T.v_cent)  # Eqs. S2_threshold and centrifugal
HEAVY = ~PC_LIGHT  # pC: m_p >= 1.6e-4 g
INSIDE = Flag("exp18_inside")  # inside the Exp 18 polygon (D18)
BELOW = Flag("exp18_below")  # outside, at lower velocity than the polygon

PANEL_RULES: dict[str, tuple[Rule, ...]] = {
    # pp: S1; S2 up to Eq. S2_threshold; B1 above; F1 above 100 cm/s.
    "pp": (Rule(S1, "S1"), Rule(FRAG, "F1"), Rule(S2, "S2"), Rule(ALWAYS, "B1")),
    # pc: S1, S2, B1; above 100 cm/s the porous projectile fragments: S4 (D17).
    "pc": (Rule(S1, "S1"), Rule(FRAG, "S4"), Rule(S2, "S2"), Rule(ALWAYS, "B1")),
    # cp: S1, S2, B1; above 100 cm/s the porous target fragments: F3.
    "cp": (Rule(S1, "S1"), Rule(FRAG, "F3"), Rule(S2, "S2"), Rule(ALWAYS, "B1")),
    # cc: S1; B1; F1 above 100 cm/s ("We omit the S2 in this regime").
    "cc": (Rule(S1, "S1"), Rule(FRAG, "F1"), Rule(ALWAYS, "B1")),
    # pP: S1; F2 from 350 cm/s; S3 above Eq. S3_threshold_porous_2; below Eq. S2_threshold
    # S2 (m_p < 1e-4 g), striped S2/B2 with P_stick (1e-4..0.1 g), B2 (> 0.1 g); B2.
    "pP": (
        Rule(S1, "S1"),
        Rule(V >= P.v_erosion_porous, "F2"),
        Rule(V >= T.v_s3_porous, "S3"),
        Rule(S2 & (MP < P.pP_s2_mass_max), "S2"),
        Rule(S2 & (MP <= P.pP_b2_mass_min), "S2", "B2", T.p_stick_pP),
        Rule(ALWAYS, "B2"),
    ),
    # pC: S1, S2, B1; S4 above 100 cm/s for m_p >= 1.6e-4 g; below that mass the Exp 4
    # region (S2 up to 200 cm/s, m_p <= 8e-10 g) and the Exp 18 polygon (P_stick = 0.5
    # inside, B1 below, S4 above).
    "pC": (
        Rule(S1, "S1"),
        Rule(HEAVY & FRAG, "S4"),
        Rule(HEAVY & S2, "S2"),
        Rule(HEAVY, "B1"),
        Rule(EXP4, "S2"),
        Rule(INSIDE, "S2", "B1", P.exp18_p_stick),
        Rule(BELOW, "B1"),
        Rule(ALWAYS, "S4"),
    ),
    # cP: S1; B2; S3 from Eq. S3_threshold_compact; F2 above 350 cm/s.
    "cP": (Rule(S1, "S1"), Rule(V >= P.v_erosion_porous, "F2"), Rule(V >= T.v_s3_compact, "S3"), Rule(ALWAYS, "B2")),
    # cC: S1; B1; S4 above 100 cm/s; F2 from 2500 cm/s (Eq. 25ms: v_er >= 2500 cm/s).
    "cC": (Rule(S1, "S1"), Rule(V >= P.v_erosion_compact, "F2"), Rule(FRAG, "S4"), Rule(ALWAYS, "B1")),
}

#: Growth colours that differ from the label's (Sect. 4, D17): (panel, label,
#: condition, colour).  S4 in pc at or above the Eq. F3_mass_trans cut-off is
#: neutral: "this region is neutral in terms of growth".
GROWTH_EXCEPTIONS: tuple[tuple[str, str, Cond, str], ...] = (("pc", "S4", V >= T.v_f3_cutoff, "yellow"),)


class lazy:
    """A computed attribute stored on first use (like ``functools.cached_property``, without its lock).

    ``velocity=True`` marks a quantity that depends on v:
    :meth:`PanelInputs.with_velocity` drops those and keeps the rest.
    """

    def __init__(self, fn=None, velocity=False, name=None):
        self.velocity, self.name = velocity, name
        if fn is not None:
            self(fn)

    def __call__(self, fn):
        self.fn, self.__doc__ = fn, fn.__doc__
        self.name = self.name or fn.__name__
        return self

    def __get__(self, obj, cls=None):
        if obj is None:
            return self
        value = obj.__dict__[self.name] = self.fn(obj)
        return value


def _in(x):
    return None if x is None else xm.asarray(x)


class PanelInputs:
    """Inputs of one panel evaluation and the thresholds derived from them.

    Arrays broadcast; Python floats give Python floats (the scalar path), with
    the same bits (:mod:`dustmap.model.xmath`).  ``m_mu_s1`` replaces the
    reduced mass in the S1 criterion (the maps use m_p there, decision D2);
    by default it is the true reduced mass.
    """

    def __init__(self, mp, mt, v, phip, phit, p, m_mu_s1=None):
        self.mp, self.mt, self.v, self.phip, self.phit = _in(mp), _in(mt), _in(v), _in(phip), _in(phit)
        self.p = p
        self._m_mu_s1 = m_mu_s1

    def with_velocity(self, v) -> "PanelInputs":
        """The same collisions at velocity ``v``, keeping every velocity-independent quantity computed so far."""
        new = object.__new__(PanelInputs)
        keep = {k: x for k, x in self.__dict__.items() if not getattr(getattr(PanelInputs, k, None), "velocity", False)}
        new.__dict__.update(keep)
        new.v = _in(v)
        return new

    # -- derived quantities ---------------------------------------------
    @lazy
    def m_mu(self):
        return ph.reduced_mass(self.mp, self.mt)

    @lazy
    def a_mu(self):
        return ph.reduced_radius(ph.radius(self.mp, self.phip, self.p), ph.radius(self.mt, self.phit, self.p))

    # -- thresholds (Sect. 3) --------------------------------------------
    @lazy
    def v_s1(self):
        return ph.v_s1(self.m_mu if self._m_mu_s1 is None else self._m_mu_s1, self.p)

    @lazy
    def hertz(self):
        return ph.hertz_factor(self.m_mu, self.a_mu, self.p)

    @lazy
    def v_s2(self):
        return ph.v_s2(self.m_mu, self.a_mu, ph.s2_phi(self.phip, self.phit, self.p), self.p, hertz=self.hertz)

    @lazy
    def v_cent(self):
        return ph.v_centrifugal(self.m_mu, self.a_mu, self.p, hertz=self.hertz)

    @lazy
    def v_s3_compact(self):
        return ph.v_s3_compact(self.phip, self.p)

    @lazy
    def v_s3_porous(self):
        return ph.v_s3_porous(self.mp, self.phip, self.p)

    @lazy
    def p_stick_pP(self):
        return ph.p_stick_pP(self.mp, self.p)

    @lazy
    def v_f3_cutoff(self):
        return ph.f3_cutoff_velocity(self.p)

    # -- the Exp 18 polygon (D18) -----------------------------------------
    @lazy
    def exp18_edges(self):
        """Per polygon edge: (spans, log10 v of the crossing) at this mass (velocity-independent)."""
        return ph.exp18_edge_crossings(xm.log10(self.mp), self.p)

    @lazy(velocity=True)
    def exp18_crossings(self):
        """Polygon edges above v (0 for a batch without a light pC collision: only those consult it)."""
        if type(self.v) is not float and not np.any(PC_LIGHT.array(self)):
            return 0
        return ph.exp18_count(self.exp18_edges, xm.log10(self.v))

    @lazy(velocity=True)
    def exp18_inside(self):
        return self.exp18_crossings % 2 == 1

    @lazy(velocity=True)
    def exp18_below(self):
        n = self.exp18_crossings
        return (n > 0) & (n % 2 == 0)


def evaluate_panel(panel: str, c: PanelInputs):
    """Apply a panel's rules to broadcast inputs.

    Returns
    -------
    label, alt : ndarray of int8
        Label codes into :data:`dustmap.LABELS`; ``alt`` is -1 where the outcome is
        certain.
    p_label : ndarray of float
        Probability of ``label`` (``alt`` has ``1 - p_label``).
    """
    rules = PANEL_RULES[panel]
    shape = np.broadcast_shapes(*(np.shape(x) for x in (c.mp, c.mt, c.v, c.phip, c.phit)))
    # Index of the first rule that holds: walk the rules from last to first,
    # an earlier rule overwriting a later one wherever its condition holds.
    # Integer arithmetic instead of np.where: with data-dependent masks
    # np.where costs ~4 ns per element, this ~0.15 ns (branch-free).
    which = np.full(shape, len(rules) - 1, dtype=np.int8)
    for k in range(len(rules) - 2, -1, -1):
        cond = np.asarray(rules[k].when.array(c), dtype=bool)
        if cond.ndim == 0:
            if cond:
                which[...] = k
            continue
        which -= cond.view(np.int8) * (which - np.int8(k))  # which = k where cond
    labels = np.array([_L[r.label] for r in rules], dtype=np.int8)
    alts = np.array([NO_LABEL if r.alt is None else _L[r.alt] for r in rules], dtype=np.int8)
    label = labels[which]
    alt = alts[which]
    prob = np.ones(shape, dtype=float)
    if all(r.alt is None for r in rules):
        return label, alt, prob
    for k, r in enumerate(rules):
        if r.alt is not None:
            prob = np.where(which == k, r.probability(c), prob)
    # a probability of exactly 0 or 1 is a certain outcome (e.g. pP at m_p = 0.1 g is B2)
    certain0 = (alt >= 0) & (prob <= 0.0)
    if np.any(certain0):
        label = np.where(certain0, alt, label)
        prob = np.where(certain0, 1.0, prob)
    alt = np.where(prob >= 1.0, np.int8(NO_LABEL), alt)
    return label, alt, prob


def compile_first_rule(panel: str, approx: frozenset = frozenset()):
    """Compile a panel's rule table into one Python function of ONE collision (floats).

    The function tries the rules in order (``if cond: return ...``, conditions
    short-circuit), so the thresholds of later rules are never computed, and
    returns ``(label, alt, p_label)`` codes as :func:`evaluate_panel` does
    element by element (D22 included).  Comparisons with the thresholds named
    in ``approx`` are guarded (:meth:`~dustmap.model.conditions.Cond.code`).
    The source is kept as the function's ``source`` attribute.
    """
    lines = [f"def first_rule_{panel}(c):", "    v, mp, p = c.v, c.mp, c.p"]
    for r in PANEL_RULES[panel]:
        if r.alt is None:
            result = f"({_L[r.label]}, {NO_LABEL}, 1.0)"
        else:
            prob = r.p.local if isinstance(r.p, Ref) else repr(float(r.p))
            result = f"_probabilistic({_L[r.label]}, {_L[r.alt]}, {prob})"
        cond = r.when.code(approx)
        lines.append(f"    return {result}" if cond == "True" else f"    if {cond}:\n        return {result}")
    if PANEL_RULES[panel][-1].when.atoms:
        lines.append(f"    raise AssertionError('panel {panel} has no rule that always holds')")
    source = "\n".join(lines) + "\n"
    namespace = {**CODE_GLOBALS, "_probabilistic": _probabilistic}
    exec(source, namespace)  # noqa: S102 - source generated above from PANEL_RULES
    fn = namespace[f"first_rule_{panel}"]
    fn.source = source
    return fn


def _probabilistic(label: int, alt: int, prob: float) -> tuple[int, int, float]:
    if prob <= 0.0:  # certain alternative (D22), as evaluate_panel
        return alt, NO_LABEL, 1.0
    return label, (NO_LABEL if prob >= 1.0 else alt), prob


_FIRST_RULE: dict = {}  # panel -> compiled function, on first use


def first_rule(panel: str, c) -> tuple[int, int, float]:
    """The outcome of ONE collision (``c``: a :class:`PanelInputs` of Python floats).

    Same rules and the same result as :func:`evaluate_panel`, but the rules are
    tried in order and the thresholds of later rules are never computed
    (:func:`compile_first_rule`).

    Returns
    -------
    label, alt : int
        Label codes (``alt`` -1 where the outcome is certain).
    p_label : float
    """
    fn = _FIRST_RULE.get(panel)
    if fn is None:
        fn = _FIRST_RULE[panel] = compile_first_rule(panel)
    return fn(c)


_EXCEPTIONS = [(TYPES.index(t), _L[lab], cond, GROWTH.index(col)) for t, lab, cond, col in GROWTH_EXCEPTIONS]
_GROWTH_OF = tuple(int(g) for g in _LABEL_GROWTH_OR_NONE[1:])
_EXCEPTION_OF = {(t, lab): (cond, g) for t, lab, cond, g in _EXCEPTIONS}


def growth_code(label: int, ctype: int, c) -> int:
    """Growth colour code of one collision's label (``c`` holds Python floats, at least ``v`` and ``p``)."""
    if label < 0:
        return -1
    exc = _EXCEPTION_OF.get((ctype, label))
    if exc is not None and exc[0].scalar(c):
        return exc[1]
    return _GROWTH_OF[label]


def growth_by_type() -> tuple[tuple[int | None, ...], ...]:
    """Per collision type code, the growth code of each label code, as :func:`growth_code` gives it.

    ``table[ctype][label]``; the last entry of each row (index -1) is -1 for "no label".  An
    entry is None where a :data:`GROWTH_EXCEPTIONS` condition may apply: call :func:`growth_code`.
    """
    return tuple(
        tuple(None if (t, lab) in _EXCEPTION_OF else g for lab, g in enumerate(_GROWTH_OF)) + (-1,)
        for t in range(len(TYPES))
    )


def label_growth(label, ctype, v, p):
    """Growth colour code (into :data:`dustmap.GROWTH`) of a label for the target (Sect. 4).

    S1-S4 green, B1 yellow, B2/F1/F2/F3 red; the exceptions of
    :data:`GROWTH_EXCEPTIONS` (S4 in pc at or above the Eq. F3_mass_trans
    cut-off is yellow, D17).  Label -1 (no outcome) gives -1.
    """
    label = np.asarray(label)
    g = _LABEL_GROWTH_OR_NONE[label.astype(np.intp) + 1]
    ctype = np.asarray(ctype)
    for t, lab, cond, code in _EXCEPTIONS:
        sel = ctype == t
        if np.any(sel):
            hit = sel & (label == lab) & cond.array(PanelInputs(None, None, v, None, None, p))
            g = np.where(hit, np.int8(code), g)
    shape = np.broadcast_shapes(label.shape, ctype.shape, np.shape(v))
    return np.broadcast_to(g, shape).astype(np.int8, copy=g.shape != shape)

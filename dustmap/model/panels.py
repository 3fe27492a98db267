"""The panel rules of Sect. 4 (Fig. 11): one ordered rule table per collision type.

The eight panels are written as ordered rule tables, one function each: the
first :class:`Rule` whose condition holds decides the outcome (precedence:
decision D1 of ``docs/model.md``).  A rule may carry a probability: "S2 with
P_stick, otherwise B2".  The thresholds a panel needs are computed lazily by
:class:`PanelInputs`, so a panel computes only what it uses, and a map can
pass (n_m, 1) mass columns against a (1, n_v) velocity row: the thresholds
are then evaluated once per mass column.
"""

from __future__ import annotations

from functools import cached_property
from typing import Any, NamedTuple

import numpy as np

from . import physics as ph
from .collision_types import TYPES
from .outcomes import LABEL_CODES, NO_LABEL, label_growth_table
from .regions import in_exp4_region, pc_exp18_mass

__all__ = [
    "Rule",
    "PANEL_RULES",
    "PanelInputs",
    "evaluate_panel",
    "label_growth",
]

_L = LABEL_CODES
_LABEL_GROWTH_OR_NONE = label_growth_table()  # index label + 1


class Rule(NamedTuple):
    """One line of a panel's rule table.

    Attributes
    ----------
    when : bool or bool array
        Where the rule applies (the first applicable rule of a table decides).
    label : str
        The outcome.
    alt : str or None
        The alternative outcome of a probabilistic rule.
    p : float or array
        Probability of ``label`` (``alt`` has ``1 - p``); 1 for a certain outcome.
    """

    when: Any
    label: str
    alt: str | None = None
    p: Any = 1.0


class PanelInputs:
    """Inputs of one panel evaluation and the thresholds derived from them.

    All arrays broadcast.  ``m_mu_s1`` replaces the reduced mass in the S1
    criterion (the maps use m_p there, decision D2); by default it is the
    true reduced mass.
    """

    def __init__(self, mp, mt, v, phip, phit, p, m_mu_s1=None):
        self.mp = np.asarray(mp, dtype=float)
        self.mt = np.asarray(mt, dtype=float)
        self.v = np.asarray(v, dtype=float)
        self.phip = np.asarray(phip, dtype=float)
        self.phit = np.asarray(phit, dtype=float)
        self.p = p
        self._m_mu_s1 = m_mu_s1

    # -- derived quantities ---------------------------------------------
    @cached_property
    def m_mu(self):
        return ph.reduced_mass(self.mp, self.mt)

    @cached_property
    def a_mu(self):
        return ph.reduced_radius(ph.radius(self.mp, self.phip, self.p), ph.radius(self.mt, self.phit, self.p))

    # -- thresholds (Sect. 3) --------------------------------------------
    @cached_property
    def v_s1(self):
        m = self.m_mu if self._m_mu_s1 is None else self._m_mu_s1
        return ph.v_s1(m, self.p)

    @cached_property
    def hertz(self):
        return ph.hertz_factor(self.m_mu, self.a_mu, self.p)

    @cached_property
    def v_s2(self):
        return ph.v_s2(self.m_mu, self.a_mu, ph.s2_phi(self.phip, self.phit, self.p), self.p, hertz=self.hertz)

    @cached_property
    def v_cent(self):
        return ph.v_centrifugal(self.m_mu, self.a_mu, self.p, hertz=self.hertz)

    @cached_property
    def v_s3_compact(self):
        return ph.v_s3_compact(self.phip, self.p)

    @cached_property
    def v_s3_porous(self):
        return ph.v_s3_porous(self.mp, self.phip, self.p)

    @cached_property
    def p_stick_pP(self):
        return ph.p_stick_pP(self.mp, self.p)

    @cached_property
    def exp18_crossings(self):
        return ph.exp18_polygon_crossings(np.log10(self.mp), np.log10(self.v), self.p)

    # -- conditions ------------------------------------------------------
    @property
    def s1(self):
        """Eq. S1_threshold: v <= v_S1."""
        return self.v <= self.v_s1

    @property
    def s2(self):
        """Eq. S2_threshold and Eq. centrifugal: v <= v_S2 and v < v_cent."""
        return (self.v <= self.v_s2) & (self.v < self.v_cent)

    @property
    def fragmenting(self):
        """Eq. canonic_frag_threshold: v > 100 cm/s."""
        return self.v > self.p.v_frag


# ---------------------------------------------------------------------------
# The panel rules (Sect. 4).  Each returns the panel's ordered list of Rule.
# ---------------------------------------------------------------------------
def rules_pp(c: PanelInputs):
    """pp: S1; S2 up to Eq. S2_threshold; B1 above; F1 above 100 cm/s."""
    return [
        Rule(c.s1, "S1"),
        Rule(c.fragmenting, "F1"),
        Rule(c.s2, "S2"),
        Rule(True, "B1"),
    ]


def rules_cc(c: PanelInputs):
    """cc: S1; B1; F1 above 100 cm/s ("We omit the S2 in this regime")."""
    return [
        Rule(c.s1, "S1"),
        Rule(c.fragmenting, "F1"),
        Rule(True, "B1"),
    ]


def rules_cC(c: PanelInputs):
    """cC: S1; B1; S4 above 100 cm/s; F2 from 2500 cm/s (Eq. 25ms: v_er >= 2500 cm/s)."""
    return [
        Rule(c.s1, "S1"),
        Rule(c.v >= c.p.v_erosion_compact, "F2"),
        Rule(c.fragmenting, "S4"),
        Rule(True, "B1"),
    ]


def rules_cp(c: PanelInputs):
    """cp: S1, S2, B1; above 100 cm/s the porous target fragments: F3."""
    return [
        Rule(c.s1, "S1"),
        Rule(c.fragmenting, "F3"),
        Rule(c.s2, "S2"),
        Rule(True, "B1"),
    ]


def rules_pc(c: PanelInputs):
    """pc: S1, S2, B1; above 100 cm/s the porous projectile fragments: S4 (D17)."""
    return [
        Rule(c.s1, "S1"),
        Rule(c.fragmenting, "S4"),
        Rule(c.s2, "S2"),
        Rule(True, "B1"),
    ]


def rules_pP(c: PanelInputs):
    """pP: S1; F2 from 350 cm/s; S3 above Eq. S3_threshold_porous_2;
    below Eq. S2_threshold S2 (m_p < 1e-4 g), striped S2/B2 (1e-4..0.1 g), B2 (> 0.1 g); B2."""
    p = c.p
    s2 = c.s2
    return [
        Rule(c.s1, "S1"),
        Rule(c.v >= p.v_erosion_porous, "F2"),
        Rule(c.v >= c.v_s3_porous, "S3"),
        Rule(s2 & (c.mp < p.pP_s2_mass_max), "S2"),
        Rule(s2 & (c.mp <= p.pP_b2_mass_min), "S2", "B2", c.p_stick_pP),
        Rule(True, "B2"),
    ]


def rules_cP(c: PanelInputs):
    """cP: S1; B2; S3 from Eq. S3_threshold_compact; F2 above 350 cm/s."""
    p = c.p
    return [
        Rule(c.s1, "S1"),
        Rule(c.v >= p.v_erosion_porous, "F2"),
        Rule(c.v >= c.v_s3_compact, "S3"),
        Rule(True, "B2"),
    ]


def rules_pC(c: PanelInputs):
    """pC: S1, S2, B1; S4 above 100 cm/s for m_p >= 1.6e-4 g; below that mass
    the Exp 4 region (S2 up to 200 cm/s, m_p <= 8e-10 g) and the Exp 18 polygon
    (P_stick = 0.5 inside, B1 below, S4 above)."""
    p = c.p
    light = pc_exp18_mass(c.mp, p)
    heavy = ~light
    n = c.exp18_crossings if np.any(light) else 0
    inside = (n % 2) == 1
    below = (n > 0) & ~inside
    return [
        Rule(c.s1, "S1"),
        Rule(heavy & c.fragmenting, "S4"),
        Rule(heavy & c.s2, "S2"),
        Rule(heavy, "B1"),
        Rule(in_exp4_region(c.mp, c.v, p), "S2"),
        Rule(inside, "S2", "B1", p.exp18_p_stick),
        Rule(below, "B1"),
        Rule(True, "S4"),
    ]


#: Panel name -> rule function.
PANEL_RULES = {
    "pp": rules_pp,
    "pc": rules_pc,
    "cp": rules_cp,
    "cc": rules_cc,
    "pP": rules_pP,
    "pC": rules_pC,
    "cP": rules_cP,
    "cC": rules_cC,
}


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
    rules = PANEL_RULES[panel](c)
    shape = np.broadcast_shapes(c.mp.shape, c.mt.shape, c.v.shape, c.phip.shape, c.phit.shape)
    # Index of the first rule that holds: walk the rules from last to first,
    # an earlier rule overwriting a later one wherever its condition holds.
    # Integer arithmetic instead of np.where: with data-dependent masks
    # np.where costs ~4 ns per element, this ~0.15 ns (branch-free).
    which = np.full(shape, len(rules) - 1, dtype=np.int8)
    for k in range(len(rules) - 2, -1, -1):
        cond = np.asarray(rules[k].when, dtype=bool)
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
            prob = np.where(which == k, r.p, prob)
    # a probability of exactly 0 or 1 is a certain outcome (e.g. pP at m_p = 0.1 g is B2)
    certain0 = (alt >= 0) & (prob <= 0.0)
    if np.any(certain0):
        label = np.where(certain0, alt, label)
        prob = np.where(certain0, 1.0, prob)
    alt = np.where(prob >= 1.0, np.int8(NO_LABEL), alt)
    return label, alt, prob


def label_growth(label, ctype, v, p):
    """Growth colour code (into :data:`dustmap.GROWTH`) of a label for the target (Sect. 4).

    S1-S4 green, B1 yellow, B2/F1/F2/F3 red; S4 in pc at or above the
    Eq. F3_mass_trans cut-off is yellow (D17).  Label -1 (no outcome) gives -1.
    """
    label = np.asarray(label)
    g = _LABEL_GROWTH_OR_NONE[label.astype(np.intp) + 1]
    ctype = np.asarray(ctype)
    pc = ctype == TYPES.index("pc")
    if np.any(pc):
        pc_neutral = pc & (label == _L["S4"]) & (np.asarray(v) >= ph.f3_cutoff_velocity(p))
        g = np.where(pc_neutral, np.int8(1), g)
    shape = np.broadcast_shapes(label.shape, ctype.shape, np.shape(v))
    return np.broadcast_to(g, shape).astype(np.int8, copy=g.shape != shape)

"""Where weighted collisions fall on the maps: the share per collision type, per outcome and per growth colour.

A :class:`Census` adds up the weights of classified collisions
(:meth:`Census.add`, chunk by chunk):

* per **type** (the panel of Fig. 11 a collision belongs to);
* per **outcome**: a collision with outcome ``label`` of probability P and
  an alternative adds ``w P`` to ``label`` and ``w (1 - P)`` to the
  alternative (B1 includes its breakup variant);
* per **growth colour** of the target (Fig. 11 caption), the B1 breakup
  part ``P_frag`` in its own colour (red where the target breaks, D10), as
  :meth:`dustmap.Classification.outcomes` lists it;
* per type and outcome together;
* optionally, DustPy's own channels of the same collisions (a snapshot's
  ``p.stick``, ``p.frag``; the rest bounces), :meth:`Census.add_channels`.

The shares are the sums divided by the total weight.  Nothing here reads
files (:mod:`dustmap.io.collisions`) or draws.
"""

from __future__ import annotations

import numpy as np

from ..model.collision_types import TYPES
from ..model.outcomes import GROWTH, LABELS

__all__ = ["Census", "add_total"]

_B1 = LABELS.index("B1")
_RED, _YELLOW = GROWTH.index("red"), GROWTH.index("yellow")


def _branch_growth(w, code, growth, p_breakup, breakup_is_target, n_growth):
    """Weights per growth colour of one outcome branch (``code`` < 0: none)."""
    out = np.zeros(n_growth)
    has = code >= 0
    is_b1 = code == _B1
    keep = np.where(is_b1, 1.0 - p_breakup, 1.0) * w
    np.add.at(out, growth[has], keep[has])
    brk = np.where(breakup_is_target, _RED, _YELLOW)
    sel = has & is_b1
    np.add.at(out, brk[sel], (p_breakup * w)[sel])
    return out


def add_total(total: float, w: np.ndarray) -> float:
    """``total + w.sum()``; a ValueError where it is not finite (finite weights whose sum exceeds 1.8e308).
    The shares do not depend on the weights' scale, so scaled-down weights give the same result."""
    new = total + float(np.sum(w)) if np.all(np.isfinite(w)) else np.inf
    if not np.isfinite(new):
        raise ValueError("the weights sum to more than the largest float (1.8e308); scale them down "
                         "(the shares do not depend on the scale)")
    return new


class Census:
    """Running weighted sums of classified collisions; :meth:`shares` gives the fractions."""

    def __init__(self):
        nt, nl = len(TYPES), len(LABELS)
        self.collisions = 0
        self.total = 0.0
        self.types = np.zeros(nt)
        self.outcomes = np.zeros(nl)
        self.growth = np.zeros(len(GROWTH))
        self.type_outcomes = np.zeros((nt, nl))
        self.channels = None  # DustPy's own stick / frag / bounce weights, if given (add_channels)

    def add(self, c, weights) -> None:
        """Add the collisions of Classification ``c`` with ``weights`` (finite, >= 0, one per collision)."""
        w = np.ravel(np.asarray(weights, dtype=float))
        ctype, lab, alt = (np.ravel(x).astype(np.intp) for x in (c.ctype, c.label, c.alt_label))
        p = np.ravel(c.p_label)
        if w.shape != p.shape:
            raise ValueError(f"{w.size} weights for {p.size} collisions")
        with np.errstate(over="ignore"):
            self.total = add_total(self.total, w)
        self.collisions += int(w.size)
        self.types += np.bincount(ctype, weights=w, minlength=len(TYPES))
        w1 = w * p
        w2 = np.where(alt >= 0, w * (1.0 - p), 0.0)
        nl = len(LABELS)
        for code, wb in ((lab, w1), (alt, w2)):
            has = code >= 0
            flat = ctype[has] * nl + code[has]
            self.type_outcomes += np.bincount(flat, weights=wb[has], minlength=len(TYPES) * nl).reshape(len(TYPES), nl)
        self.outcomes = self.type_outcomes.sum(axis=0)
        brk = np.ravel(c.breakup_is_target)
        for code, growth, wb in ((lab, np.ravel(c.growth), w1), (alt, np.ravel(c.alt_growth), w2)):
            self.growth += _branch_growth(wb, code, growth.astype(np.intp), float(c.p_frag), brk, len(GROWTH))

    def add_channels(self, weights, p_stick, p_frag) -> None:
        """Add the weights split by DustPy's own channels of the same collisions (a snapshot's p.stick, p.frag)."""
        w = np.ravel(np.asarray(weights, dtype=float))
        s, f = np.ravel(p_stick), np.ravel(p_frag)
        got = np.array([(w * s).sum(), (w * f).sum(), (w * np.clip(1.0 - s - f, 0.0, None)).sum()])  # rest: bounce (>= 0 up to round-off)
        self.channels = got if self.channels is None else self.channels + got

    def shares(self) -> dict:
        """The fractions of the total weight: ``types``, ``outcomes``, ``growth`` and ``types_outcomes``.

        Raises ValueError when nothing (or only weight 0) was added.
        """
        if not self.total > 0:
            raise ValueError("no collisions with a weight > 0")
        t = self.total  # x / t, not x * (1 / t): 1 / t overflows for a subnormal total

        def share(x) -> float:
            return float(x / t)

        out = {
            "types": {k: share(x) for k, x in zip(TYPES, self.types)},
            "outcomes": {k: share(x) for k, x in zip(LABELS, self.outcomes)},
            "growth": {g: share(x) for g, x in zip(GROWTH, self.growth)},
            "types_outcomes": {
                k: {o: share(x) for o, x in zip(LABELS, row) if x > 0} for k, row in zip(TYPES, self.type_outcomes)
            },
        }
        if self.channels is not None:
            out["dustpy"] = {k: share(x) for k, x in zip(("stick", "frag", "bounce"), self.channels)}
        return out

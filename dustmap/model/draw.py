"""One outcome per collision, drawn with its probability: the step a Monte Carlo code takes.

:class:`~dustmap.Outcome` holds every branch a collision can take with its
probability (:meth:`~dustmap.Classification.outcomes`): the first-listed
outcome ``label`` with ``p_label``, the alternative ``alt_label`` with
``1 - p_label`` (Sect. 4: S2/B2 of Eq. P_stick, the B1 probability of
Sect. 3), and inside any B1 the breakup variant with ``P_frag`` (Sect. 3 B1,
D10).  A Monte Carlo code (the paper's Paper II) needs one of them per
collision and what it leaves behind; :func:`draw` picks it from a uniform
number ``u`` in [0, 1) and returns that branch's products.

The branches are taken in the order (first-listed outcome, its breakup part,
alternative, its breakup part); branch ``k`` is drawn where
``P_0 + ... + P_{k-1} <= u < P_0 + ... + P_k``, and the last branch of
positive probability takes the rest, so a rounding gap below 1 never draws
a branch of probability 0.  With the same ``u`` the draw is deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .outcome import Outcome
from .outcomes import GROWTH, LABEL_CODES
from .products import PRODUCT_FIELDS, Products

__all__ = ["Draw", "draw", "branch_probabilities"]

_B1 = LABEL_CODES["B1"]
_YELLOW, _RED = GROWTH.index("yellow"), GROWTH.index("red")

#: The branches of :func:`branch_probabilities`, in drawing order.
BRANCHES = ("primary", "primary_breakup", "alternative", "alternative_breakup")
#: The Outcome field holding each branch's products.
_BRANCH_FIELD = ("primary", "breakup", "alternative", "breakup")


@dataclass(frozen=True)
class Draw:
    """The drawn outcome of each collision (arrays of the input's shape).

    Attributes
    ----------
    label : int8 codes into :data:`dustmap.LABELS` of the drawn outcome
    breakup : True where the drawn branch is the B1 breakup variant (D10)
    growth : int8 codes into :data:`dustmap.GROWTH` of the drawn branch
    probability : the drawn branch's probability
    branch : int8, 0 first-listed outcome, 1 its breakup part, 2 alternative, 3 its breakup part
    products : :class:`~dustmap.Products` of the drawn branch (``mass``/``phi`` with the trailing 3 slots);
        for a single collision the Outcome's own branch object (shared, not copied), for arrays new arrays
    """

    label: np.ndarray
    breakup: np.ndarray
    growth: np.ndarray
    probability: np.ndarray
    branch: np.ndarray
    products: Products


def branch_probabilities(c) -> np.ndarray:
    """Probability of each branch of :data:`BRANCHES` per collision of a Classification ``c``: shape (..., 4).

    Sums to 1 over the last axis (up to rounding); the same numbers as
    :meth:`~dustmap.Classification.outcomes` lists.
    """
    pl = np.asarray(c.p_label, dtype=np.float64)
    lab, alt = np.asarray(c.label), np.asarray(c.alt_label)
    pf = float(c.p_frag)
    p_alt = np.where(alt >= 0, 1.0 - pl, 0.0)
    b1, b1_alt = (lab == _B1) & (pf > 0), (alt == _B1) & (pf > 0)
    return np.stack([
        np.where(b1, pl * (1.0 - pf), pl), np.where(b1, pl * pf, 0.0),
        np.where(b1_alt, p_alt * (1.0 - pf), p_alt), np.where(b1_alt, p_alt * pf, 0.0),
    ], axis=-1)


def _uniforms(u, shape) -> np.ndarray:
    if isinstance(u, np.random.Generator):
        return u.random(shape)
    a = np.asarray(u, dtype=np.float64)
    if not np.all((a >= 0.0) & (a < 1.0)):  # also refuses NaN
        raise ValueError("draw: u must be uniform numbers in [0, 1)")
    try:
        return np.broadcast_to(a, shape)
    except ValueError:
        raise ValueError(f"draw: u of shape {a.shape} does not broadcast to the collisions' shape {shape}") from None


def draw(o, u) -> Draw:
    """Draw one outcome branch per collision of an :class:`~dustmap.Outcome`, with its probability.

    Parameters
    ----------
    o : Outcome
        From :func:`dustmap.outcome` (or ``Pairs.outcome``), any shape.
    u : array_like or numpy.random.Generator
        Uniform numbers in [0, 1), broadcastable to the collisions' shape, or a
        Generator to draw them from (``rng.random(shape)``).

    Returns
    -------
    Draw
        The drawn label, breakup flag, growth colour, probability, branch and
        the :class:`~dustmap.Products` of that branch (total mass m1 + m2, as
        in every branch).

    Examples
    --------
    >>> import numpy as np, dustmap
    >>> o = dustmap.outcome(1e-3, 5e-2, 50.0, 0.15, 0.15)   # pP: S2 (2/3) or B2 (1/3)
    >>> dustmap.LABELS[int(dustmap.draw(o, 0.5).label)], dustmap.LABELS[int(dustmap.draw(o, 0.9).label)]
    ('S2', 'B2')
    """
    if not isinstance(o, Outcome):
        raise TypeError(f"draw: needs an Outcome (dustmap.outcome or Pairs.outcome), got {type(o).__name__}")
    c = o.classification
    if not isinstance(c.label, np.ndarray):  # one collision (the scalar path's numpy scalars)
        return _draw_one(o, u)
    shape = c.label.shape
    prob = branch_probabilities(c)
    cum = np.cumsum(prob, axis=-1)
    last = 3 - np.argmax(prob[..., ::-1] > 0, axis=-1)  # the last branch of positive probability
    cum = np.where(np.arange(4) >= last[..., None], np.inf, cum)
    uu = _uniforms(u, shape)
    k = np.sum(uu[..., None] >= cum, axis=-1)  # first branch whose cumulative probability exceeds u
    alt = k >= 2
    brk = (k == 1) | (k == 3)
    label = np.where(alt, c.alt_label, c.label).astype(np.int8)
    brk_growth = np.where(np.asarray(c.breakup_is_target), _RED, _YELLOW)
    growth = np.where(brk, brk_growth, np.where(alt, c.alt_growth, c.growth)).astype(np.int8)
    p = np.take_along_axis(prob, k[..., None], axis=-1)[..., 0]
    src = (o.primary, o.breakup, o.alternative, o.breakup)
    fields = {}
    for name in PRODUCT_FIELDS:
        arrays = [np.asarray(getattr(s, name)) for s in src]
        kk = k[..., None] if arrays[0].ndim > len(shape) else k
        fields[name] = np.choose(kk, arrays)
    products = Products(frag_index=o.primary.frag_index, frag_kappa=o.primary.frag_kappa, **fields)
    return Draw(label=label, breakup=brk, growth=growth, probability=p, branch=k.astype(np.int8), products=products)


_I8 = {i: np.int8(i) for i in range(-1, 16)}
_BOOL = (np.False_, np.True_)


def _draw_one(o, u) -> Draw:
    """:func:`draw` of a single collision (numpy scalars, as the scalar path returns them): the same
    floating-point operations in Python floats, and the drawn branch's own Products object."""
    c = o.classification
    if type(u) is not float:
        u = u.random() if isinstance(u, np.random.Generator) else float(_uniforms(u, ()))
    if not 0.0 <= u < 1.0:
        raise ValueError("draw: u must be uniform numbers in [0, 1)")
    pl, pf = float(c.p_label), c.p_frag
    lab, alt = int(c.label), int(c.alt_label)
    p_alt = 1.0 - pl if alt >= 0 else 0.0
    b1, b1_alt = lab == _B1 and pf > 0, alt == _B1 and pf > 0
    prob = (pl * (1.0 - pf) if b1 else pl, pl * pf if b1 else 0.0,
            p_alt * (1.0 - pf) if b1_alt else p_alt, p_alt * pf if b1_alt else 0.0)
    last = 3 if prob[3] > 0 else 2 if prob[2] > 0 else 1 if prob[1] > 0 else 0
    k, cum = 0, prob[0]
    while k < last and u >= cum:  # as the cumulative sums of the array path
        k += 1
        cum += prob[k]
    if k == 1 or k == 3:
        growth = _RED if c.breakup_is_target else _YELLOW
    else:
        growth = int(c.alt_growth if k >= 2 else c.growth)
    d = object.__new__(Draw)  # a frozen dataclass, filled as its __init__ would (without its per-field setattr)
    d.__dict__.update(
        label=_I8[alt if k >= 2 else lab], breakup=_BOOL[k == 1 or k == 3], growth=_I8[growth],
        probability=np.float64(prob[k]), branch=_I8[k],
        products=getattr(o, _BRANCH_FIELD[k]),  # only the drawn branch is read (a single Outcome makes it on first read)
    )
    return d

"""The full outcome of collisions: classification plus the products of every outcome branch.

:func:`outcome` classifies (:func:`dustmap.model.classify.classify`) and then
calls, for every branch (the first-listed outcome, its alternative and the B1
breakup variant), the products function of each label from the outcome
registry (:data:`dustmap.model.outcomes.OUTCOMES`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import classify as _cl
from .classify import CHUNK, Classification, _default_params, as_floats, check_r_m, classify, scalar_path
from .outcomes import LABEL_CODES, OUTCOMES
from .params import Params
from .pending import pending_fields
from .products import PRODUCT_FIELDS, Bodies, Products, empty_products, store_fields

__all__ = ["Outcome", "outcome", "outcome_of", "compute_products"]

_B1 = LABEL_CODES["B1"]


def _products(fields: dict, p: Params) -> Products:
    return Products(frag_index=float(p.lambda_frag), frag_kappa=float(p.kappa), **fields)


def _fill(label, b: Bodies, p: Params, breakup: bool) -> dict[str, np.ndarray]:
    """Product arrays of 1-D collisions ``b`` whose outcome is ``label`` (codes; < 0: none)."""
    out = empty_products(b.mp.size, b.phip, b.phit)
    for code, spec in enumerate(OUTCOMES):
        i = np.flatnonzero(label == code)
        if i.size:
            store_fields(out, i, spec.products(b.take(i), p, breakup))
    return out


def compute_products(label, ctype, mp, mt, v, phip, phit, p: Params, breakup: bool = False) -> Products:
    """Products of the outcome ``label`` (codes) for 1-D arrays of collisions.

    ``breakup=True`` computes the P_frag variant of B1 (D10) where ``label``
    is B1.  Labels < 0 (no such branch) give empty products.
    """
    b = Bodies.of(ctype, mp, mt, v, phip, phit, p)
    return _products(_fill(np.asarray(label).ravel(), b, p, breakup), p)


@dataclass(frozen=True)
class Outcome:
    """Classification plus the products of each outcome branch.

    ``primary`` holds the products of ``classification.label``,
    ``alternative`` those of ``classification.alt_label`` (empty where there
    is none) and ``breakup`` those of the B1 breakup variant of whichever
    branch is B1 (empty elsewhere).  Every product array has the shape of the
    input (``mass`` and ``phi`` with a trailing axis of 3 slots).

    An Outcome of one collision (the scalar path) makes each branch's Products
    when it is first read (:mod:`dustmap.model.pending`; the values are computed
    in the call): the same objects and values, only ``vars()`` shows the pending
    ones until then.
    """

    classification: Classification
    primary: Products
    alternative: Products
    breakup: Products

    def __len__(self) -> int:
        return len(self.classification)


pending_fields(Outcome, "primary", "alternative", "breakup")  # one collision's: made on first access (scalar path)


def _branches(c: Classification, p: Params, s: int, e: int) -> dict[str, dict]:
    """Product arrays of the three branches for the flat collisions s:e of ``c``."""
    b = Bodies.of(*(np.ravel(x)[s:e] for x in (c.ctype, c.mp, c.mt, c.v, c.phip, c.phit)), p)
    label, alt = np.ravel(c.label)[s:e], np.ravel(c.alt_label)[s:e]
    b1 = np.where((label == _B1) | (alt == _B1), _B1, -1)
    return {
        "primary": _fill(label, b, p, breakup=False),
        "alternative": _fill(alt, b, p, breakup=False),
        "breakup": _fill(b1, b, p, breakup=True),
    }


def outcome(m1, m2, v, phi1, phi2, params: Params | None = None, r_m: float | None = None) -> Outcome:
    """Full collision outcome: type, outcomes with probabilities, and products.

    Parameters are as for :func:`dustmap.classify`.  Mass is conserved in
    every branch: ``branch.total_mass == m1 + m2``.  Large inputs are
    processed in chunks of :data:`dustmap.model.classify.CHUNK` collisions so
    that the temporaries stay in cache.  Products have the input's shape
    (``mass`` and ``phi`` with a trailing axis of length 3).
    """
    p = params if type(params) is Params else _default_params(params)
    if type(m1) is float and type(m2) is float and type(v) is float and type(phi1) is float and type(phi2) is float:
        one = (m1, m2, v, phi1, phi2)  # as as_floats gives them, sooner
    else:
        one = as_floats((m1, m2, v, phi1, phi2))
    if one is not None:  # a single collision: the scalar path
        if r_m is not None:
            check_r_m(r_m)
        return (_cl._SCALAR or scalar_path()).outcome_floats(*one, p, r_m, Outcome)
    return outcome_of(classify(m1, m2, v, phi1, phi2, p, r_m), p)


def outcome_of(c: Classification, p: Params) -> Outcome:
    """The :class:`Outcome` of classified collisions (arrays): the products of every branch, chunk by chunk."""
    shape = np.shape(c.label)
    n = int(np.size(c.label))
    store: dict[str, dict[str, np.ndarray]] = {k: {} for k in ("primary", "alternative", "breakup")}
    for s in range(0, n, CHUNK):  # loop over chunks, not collisions
        e = min(s + CHUNK, n)
        for name, fields in _branches(c, p, s, e).items():
            for f, x in fields.items():
                if f not in store[name]:
                    store[name][f] = np.empty((n,) + x.shape[1:], dtype=x.dtype)
                store[name][f][s:e] = x
    if n == 0:
        store = {k: empty_products(0, np.zeros(0), np.zeros(0)) for k in store}
    made = {}
    for name, fields in store.items():
        made[name] = _products({f: fields[f].reshape(shape + fields[f].shape[1:]) for f in PRODUCT_FIELDS}, p)
    return Outcome(classification=c, **made)

"""The compiled pass of :class:`dustmap.Pairs` (``dustmap[fast]``): comparisons and bitwise operations only, exact by construction.

``pairs_pass`` (:data:`~dustmap.model.kernel_template.PAIRS_PASS`, compiled
with the kernel) does what the numpy pass (:mod:`dustmap.model.pairs_pass`)
does, in one loop per block of pairs: copy and check the velocities, start
the packed outputs from the lowest interval's, XOR in the breakpoint rows
whose ``v >= bp[r]`` holds (:class:`~dustmap.model.pairs_table.PairTable`)
and unpack them.  ``pairs_bands`` finds the polygon pairs whose velocity lies
in a crossing's guard band; numpy gives them their outcome from log10 v
(:meth:`~dustmap.model.pairs_table.Polygon.exact`, as the numpy pass does).
``pairs_prob`` sets the probabilities where ``alt_label`` is set.  So every
output is the numpy pass's, bit for bit (tests/model/test_kernel.py).
"""

from __future__ import annotations

import numpy as np

from .classify import VELOCITY_LIMITS
from .pairs_pass import fix_bands

__all__ = ["classify_pairs"]


def _arrays(table) -> dict:
    """The subsets of ``table`` in the passes' layout (empty arrays if there are no polygon pairs)."""
    poly = table.polygon
    a = {"pidx": table.pidx.astype(np.int64)}
    if poly is None:
        return a | {"f": np.zeros(0, dtype=np.int64), "lo": np.zeros((0, 0)), "hi": np.zeros((0, 0)), "found": np.zeros(0, dtype=np.int64)}
    return a | {"f": poly.f.astype(np.int64), "lo": poly.lo, "hi": poly.hi, "found": np.empty(poly.f.size, dtype=np.int64)}


def classify_pairs(table, v, vout, outs, prob) -> bool:
    """Fill the flat outputs (``outs``: label, alt_label, growth, alt_growth; ``prob``; ``vout``) for the
    flat velocities ``v`` (None: ``vout`` holds them) with the compiled passes; False for a velocity
    outside :data:`~dustmap.model.classify.VELOCITY_LIMITS` or NaN (the outputs then partly written)."""
    from .kernel import load

    if table.compiled is None:
        table.compiled = _arrays(table)
    a, module = table.compiled, load()
    if v is not None and not v.flags.writeable:  # the compiled signatures take writeable arrays
        np.copyto(vout, v)
        v = None
    if not module.pairs_pass(vout if v is None else v, vout, table.bp, table.p0, table.x, *outs, prob, *VELOCITY_LIMITS):
        return False
    nb = module.pairs_bands(vout, a["f"], a["lo"], a["hi"], a["found"])
    if nb:  # a velocity within a relative 1e-9 of a polygon crossing: the count from numpy's log10 v
        fix_bands(table.polygon, vout, outs, a["found"][:nb].astype(np.intp))
    module.pairs_prob(a["pidx"], table.pval, outs[1], prob)
    return True

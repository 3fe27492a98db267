"""The compiled pass of :class:`dustmap.Pairs` (``dustmap[fast]``): comparisons and bitwise operations only, exact by construction.

``pairs_pass`` (:data:`~dustmap.model.kernel_template.PAIRS_PASS`, compiled
with the kernel) does what the numpy pass (:mod:`dustmap.model.pairs_pass`)
does, in one loop per block of pairs: copy and check the velocities, set
``p_label`` to 1, start the packed outputs from the lowest interval's, XOR
in the breakpoint rows whose ``v >= bp[r]`` holds
(:class:`~dustmap.model.pairs_table.PairTable`) and unpack them.  It reads the breakpoints as float32 (half the bytes: the pass
is bound by memory traffic), which decides ``v >= bp`` exactly unless v and
bp round to the same or to neighbouring float32s; such a pair (v within
~1e-7 of a breakpoint) is redone with the float64 breakpoints.  Every
polygon crossing is kept among the breakpoints, and its guard band (a
relative 1e-9) lies inside that zone, so the polygon pairs redone are the
only ones whose count numpy may have to take from log10 v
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
    """The arrays of the compiled passes: the breakpoints' float32 bits, index arrays as int64."""
    with np.errstate(over="ignore"):  # beyond float32's range: inf, still ordered
        bpi = table.bp.astype(np.float32).view(np.int32)
    return {"bpi": bpi, "pidx": table.pidx.astype(np.int64)}


def classify_pairs(table, v, vout, outs, prob) -> bool:
    """Fill the flat outputs (``outs``: label, alt_label, growth, alt_growth; ``prob``; ``vout``) for the
    flat velocities ``v`` (None: ``vout`` holds them) with the compiled passes; False for a velocity
    outside :data:`~dustmap.model.classify.VELOCITY_LIMITS` or NaN (the outputs then partly written)."""
    from .kernel import load

    if table.compiled is None:
        table.compiled = _arrays(table)
    a, module = table.compiled, load()
    if v is None or not v.flags.writeable:  # (the compiled signature takes writeable arrays)
        if v is not None:
            np.copyto(vout, v)
        v = vout
    found = np.empty(table.n, dtype=np.int64)  # pages touched only for the (rare) pairs found
    nf = module.pairs_pass(v, vout, prob, a["bpi"], table.bp, table.p0, table.x, *outs, *VELOCITY_LIMITS, found)
    if nf < 0:
        return False
    if nf and table.polygon is not None:  # near a breakpoint: in a crossing's guard band, the count from log10 v
        poly, found = table.polygon, found[:nf]
        at = np.minimum(np.searchsorted(poly.f, found), poly.f.size - 1)
        hit = poly.f[at] == found
        if hit.any():
            fix_bands(poly, vout, outs, at[hit])
    module.pairs_prob(a["pidx"], table.pval, outs[1], prob)
    return True

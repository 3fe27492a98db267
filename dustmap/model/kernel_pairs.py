"""The compiled pass of :class:`dustmap.Pairs` (``dustmap[fast]``): comparisons and look-ups only, exact by construction.

:meth:`dustmap.Pairs.classify` counts, for every pair, its velocity
breakpoints at or below v and looks up the outcome of that interval
(:class:`~dustmap.model.pairs._BreakpointTable`).  ``pairs_pass``
(:data:`~dustmap.model.kernel_template.PAIRS_PASS`, compiled with the kernel)
does the same in one loop: the same ``v >= breakpoint`` comparisons, the same
tables.  For the pairs whose outcome depends on the Exp 18 polygon it counts
the polygon edges crossed above log10 v exactly as
:func:`~dustmap.model.polygon.exp18_count` does -- numpy computes log10 v, the
pass only compares it with each pair's stored crossings -- and picks the
outcome tabulated for inside, below or outside.  So every output is the numpy
pass's, bit for bit (tests/model/test_kernel.py).
"""

from __future__ import annotations

import numpy as np

__all__ = ["classify_pairs"]


def _arrays(table) -> dict:
    """The polygon pairs of ``table`` in the pass's layout: slot per pair, crossings (edges, pairs), codes."""
    n = table.n
    slot = np.full(n, -1, dtype=np.int32)
    if len(table.flags) != 1:  # none, or several tables with polygon pairs: numpy counts them (not the case today)
        return {"slot": slot, "f": np.zeros(0, dtype=np.intp), "spans": np.zeros((0, 0), dtype=bool), "xc": np.zeros((0, 0)),
                "fcodes": np.zeros(0, dtype=np.int8), "numpy_flags": table.flags}  # fmt: skip
    f, codes, _, c = table.flags[0]
    slot[f] = np.arange(f.size, dtype=np.int32)
    edges = c.exp18_edges
    spans = np.array([np.broadcast_to(sp, f.shape) for sp, _ in edges], dtype=bool).reshape(len(edges), f.size)
    xc = np.array([np.broadcast_to(x, f.shape) for _, x in edges], dtype=float).reshape(len(edges), f.size)
    return {"slot": slot, "f": f, "spans": spans, "xc": xc, "fcodes": codes.astype(np.int8), "numpy_flags": []}


def classify_pairs(table, v, label, alt, prob, growth, alt_growth) -> list:
    """Fill the flat outputs for the flat velocities ``v`` with the compiled pass; returns the polygon
    groups still to be done by numpy (``_BreakpointTable._flag_pairs``), normally none."""
    from .kernel import load

    if table.compiled is None:
        table.compiled = _arrays(table)
    a = table.compiled
    lv = np.log10(v[a["f"]])  # numpy's log10, as exp18_count's caller computes it
    luts = table.luts
    load().pairs_pass(v, table.bp, table.codes, *luts, table.prob, a["slot"], lv, a["spans"], a["xc"], a["fcodes"], label, alt, growth, alt_growth, prob)
    return a["numpy_flags"]

"""The numpy pass of :meth:`dustmap.Pairs.classify`: comparisons and bitwise operations on the prepared tables.

The pairs are done in chunks that stay in cache (:data:`CHUNK`).  For each
chunk, :func:`main_pass`

1. copies the velocities into the result's ``v`` and checks them (two
   reductions of the chunk);
2. starts the two packed output bytes from the lowest interval's (``p0``,
   broadcast from one column where all pairs of the chunk share it) and, per
   breakpoint row r, XORs in ``x[r]`` where ``v >= bp[r]``: the comparison
   as a byte is 0 or 1, so ``out ^= x[r] * (v >= bp[r])`` is branch-free
   (:class:`~dustmap.model.pairs_table.PairTable` explains why that is the
   interval's outcome).  A row that no pair of the chunk fills is skipped, a
   row that few pairs fill at all (:data:`SPARSE`) is done on those pairs
   only;
3. for the pairs whose outcome depends on the Exp 18 polygon, checks that no
   velocity lies in a crossing's guard band, and takes the outcome of those
   that do from numpy's log10 v (:meth:`~dustmap.model.pairs_table.Polygon.exact`);
4. unpacks the four int8 outputs (:func:`~dustmap.model.pairs_table.unpack`);
5. sets ``p_label`` to 1, and that of the pairs with a probability to it
   where their ``alt_label`` is set (as classify).

Comparisons, XORs, products by 0 or 1 and copies only: every output is the
table's, bit for bit.  The subsets of steps 2, 3 and 5 are indexed within the
chunk, so that their gathers and scatters hit the cache (:class:`ChunkPlan`).

Measured and not adopted (1e6 pairs, interleaved with classify): comparing
16-bit keys of v and of the breakpoints (the top half of their float32
roundings, exact by monotonicity, float64 redo where the keys are equal,
polygon bands found through those ties) or the float32 roundings themselves
gave 0.97x-1.08x of this pass's time.  The breakpoint bytes fall from 8 to 2
or 4 per row, but numpy needs a second pass per row to find the equal keys
(an ``==`` as large as the ``>=``, then a search of its result), and the
keys of v cost two more passes per chunk; the few redone pairs gather their
breakpoints from memory (~1 us each).  The float32 variant also adds 4 bytes
per pair and row to the plan.  Doing the 7.8%-filled row of the benchmark
on its pairs only (SPARSE 0.1, 1-D gathers and scatters instead of this
module's 2-D ones) measured 0.96x-1.03x, mean 0.98x: within the noise.
One masked XOR per row instead of the product and the XOR
(``np.bitwise_xor(acc, x[r], out=acc, where=v >= bp[r])``) measured 4.7x this
pass's time: numpy's masked inner loops are element by element.
"""

from __future__ import annotations

import numpy as np

from .classify import VELOCITY_LIMITS
from .pairs_table import unpack

__all__ = ["CHUNK", "SPARSE", "ChunkPlan", "main_pass", "fix_bands"]

#: Pairs per chunk: the chunk's velocities (512 kB) and temporaries (~0.3 MB) stay in L2 while the
#: ~40 numpy calls of a chunk (~40 us of overhead) cost ~0.6 ns per pair (2^15 to 2^17 measure the
#: same within the noise of a shared machine).
CHUNK = 1 << 16

#: A breakpoint row filled (finite) for fewer than this share of the pairs is done on those pairs only.
SPARSE = 0.05

_VLO, _VHI = VELOCITY_LIMITS


class _Subset:
    """Indices ``idx`` (ascending) of some pairs: ``start[c]:start[c + 1]`` are the ones in chunk c,
    ``local`` their indices within it (``local2``: within both rows of the work buffer, flat)."""

    def __init__(self, idx, n, chunk):
        self.idx = idx
        self.start = np.searchsorted(idx, np.arange(0, n + chunk, chunk)).tolist()
        self.local = (idx % chunk).astype(np.intp)
        self.local2 = np.stack([self.local, self.local + min(n, chunk)])  # both rows of the work buffer, flat


class ChunkPlan:
    """How :func:`main_pass` splits a :class:`~dustmap.model.pairs_table.PairTable` into chunks.

    Attributes
    ----------
    dense : list of int
        The breakpoint rows done on whole chunks.
    rows : list of list of int
        For each chunk, its dense rows that some pair of the chunk fills (a row
        all +inf there changes nothing and is skipped).
    p0 : list of ndarray or None
        For each chunk, the one lowest-interval outcome (2, 1) of all its pairs
        (then broadcast instead of reading ``table.p0``), or None.
    sparse : list of (_Subset, bp, x)
        The other rows: their pairs, breakpoints and XOR bytes (2, size).
    polygon, prob : _Subset or None
        The polygon pairs and the pairs with a probability.
    """

    def __init__(self, table, chunk):
        n = table.n
        self.chunk = chunk
        starts = list(range(0, n, chunk))
        finite = np.isfinite(table.bp)
        filled = finite.sum(axis=1)
        self.dense = [r for r in range(table.k) if filled[r] >= SPARSE * n]
        some = np.logical_or.reduceat(finite[self.dense], starts, axis=1) if self.dense and n else np.zeros((0, len(starts)), bool)
        self.rows = [[r for i, r in enumerate(self.dense) if some[i, c]] for c in range(len(starts))]
        self.p0 = [table.p0[:, s : s + 1] if np.all(table.p0[:, s : s + chunk] == table.p0[:, s : s + 1]) else None for s in starts]
        self.sparse = []
        for r in range(table.k):
            if r not in self.dense and filled[r]:
                idx = np.flatnonzero(finite[r])
                self.sparse.append((_Subset(idx, n, chunk), table.bp[r, idx], np.ascontiguousarray(table.x[r][:, idx])))
        self.polygon = None if table.polygon is None else _Subset(table.polygon.f, n, chunk)
        self.prob = _Subset(table.pidx, n, chunk) if table.pidx.size else None


def main_pass(table, v, vout, outs, prob) -> bool:
    """Fill the flat outputs ``outs`` (label, alt_label, growth, alt_growth), ``prob`` and ``vout``.

    ``v``: the flat velocities, or None if ``vout`` already holds them.
    Returns False (having stopped) at the first chunk with a velocity outside
    :data:`~dustmap.model.classify.VELOCITY_LIMITS` or NaN; the outputs are
    then partly written.
    """
    plan = table.plan
    if plan is None or plan.chunk != CHUNK:
        plan = table.plan = ChunkPlan(table, CHUNK)
    n = table.n
    size = min(n, CHUNK)
    mask, work = np.empty(size, dtype=np.uint8), np.empty((2, 2, size), dtype=np.uint8)
    flat = work[0].reshape(-1)  # the two output bytes of the chunk, row after row
    for c, s in enumerate(range(0, n, CHUNK)):
        e = min(s + CHUNK, n)
        m = e - s
        vv = vout[s:e]
        if v is not None:
            np.copyto(vv, v[s:e])
        if not (_VLO <= vv.min() and vv.max() <= _VHI):  # NaN fails both
            return False
        acc, tmp, mk = work[0, :, :m], work[1, :, :m], mask[:m]
        hit = mk.view(bool)
        start = table.p0[:, s:e] if plan.p0[c] is None else plan.p0[c]
        for r in plan.rows[c]:  # the outputs of interval j: p0 ^ x[0] ^ ... ^ x[j-1]
            np.greater_equal(vv, table.bp[r, s:e], out=hit)
            np.multiply(table.x[r, :, s:e], mk, out=tmp)  # x[r] where v >= bp[r] (mk is 1), else 0
            np.bitwise_xor(start, tmp, out=acc)
            start = acc
        if start is not acc:
            np.copyto(acc, start)
        for sub, bp, x in plan.sparse:
            _sparse_row(sub, c, bp, x, vv, flat)
        if plan.polygon is not None:
            _bands(table.polygon, plan.polygon, c, vv, acc)
        unpack(acc, [o[s:e] for o in outs])
        pc = prob[s:e]
        pc.fill(1.0)
        if plan.prob is not None:
            _probability(plan.prob, c, table.pval, outs[1][s:e], pc)
    return True


def _sparse_row(sub, c, bp, x, vv, flat) -> None:
    """One breakpoint row on the pairs of chunk ``c`` that fill it: XOR in ``x`` where ``v >= bp``."""
    a, b = sub.start[c], sub.start[c + 1]
    if a < b:
        hit = np.flatnonzero(vv.take(sub.local[a:b]) >= bp[a:b])
        if hit.size:
            at = sub.local2[:, a:b][:, hit]
            flat[at] ^= x[:, a:b][:, hit]


def _bands(poly, sub, c, vv, acc) -> None:
    """The chunk's polygon pairs with a velocity in a crossing's guard band: their outcome from log10 v."""
    a, b = sub.start[c], sub.start[c + 1]
    if a < b:
        vf = vv.take(sub.local[a:b])
        inband = (vf >= poly.lo[:, a:b]) != (vf >= poly.hi[:, a:b])
        if inband.any():
            sel = a + np.flatnonzero(inband.any(axis=0))
            acc[:, sub.local[sel]] = poly.exact(sel, vv.take(sub.local[sel]))


def fix_bands(poly, vout, outs, sel) -> None:
    """The int8 outputs of the polygon pairs ``sel`` (positions in ``poly.f``) from numpy's log10 v, after the
    compiled pass (which found their velocities within a float32 step of a breakpoint)."""
    got = [np.empty(sel.size, dtype=np.int8) for _ in outs]
    unpack(poly.exact(sel, vout.take(poly.f[sel])), got)
    for o, g in zip(outs, got):
        o[poly.f[sel]] = g


def _probability(sub, c, pval, alt, pc) -> None:
    """``p_label`` of the chunk's pairs with a probability: theirs where ``alt_label`` is set (else the 1 of the fill)."""
    a, b = sub.start[c], sub.start[c + 1]
    if a < b:
        loc = sub.local[a:b]
        hit = np.flatnonzero(alt.take(loc) >= 0)
        pc[loc[hit]] = pval[a:b][hit]

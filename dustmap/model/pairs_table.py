"""The velocity-independent part of :class:`dustmap.Pairs`: each pair's breakpoints and the outcome between them.

Every condition on v in a rule table (:data:`~dustmap.model.panels.PANEL_RULES`
and the growth exception of pc, :data:`~dustmap.model.panels.GROWTH_EXCEPTIONS`)
is ``v op t`` with a threshold t of the pair (Eqs. S1_threshold,
S2_threshold, centrifugal, S3_threshold_compact, S3_threshold_porous_2, the
cut-off of Eq. F3_mass_trans, the parameters' velocities).  Written as
``v >= b`` (b = t, or the next float above t for ``v > t`` and ``v <= t``) it
is true exactly from a breakpoint b on.  Sorted, the K breakpoints of a pair
cut the velocity axis into K + 1 intervals on each of which every condition,
and so the outcome, is constant.  :class:`PairTable` evaluates the rule table
(:func:`~dustmap.model.panels.evaluate_panel`, the very code of
:func:`dustmap.classify`) once per interval, at its lowest velocity, and
drops the breakpoints with the same outcome on both sides.

The Exp 18 polygon (pC, D18) counts the polygon edges that cross the pair's
mass line above log10 v (:func:`~dustmap.model.polygon.exp18_count`).  A
crossing at log10 v = x is a breakpoint too, at b = 10^x, *outside a guard
band*: numpy's log10 is within ~1e-15 of the exact logarithm, so
``x > log10(v)`` holds for every v below b (1 - 1e-9) and for none at or
above b (1 + 1e-9) (the margin of the compiled kernel's polygon box,
:data:`~dustmap.model.kernel_forms.GUARD_LOG`).  The pairs whose outcome
depends on the polygon get their crossings among their breakpoints, with the
outcome of each interval taken from the flag state its count gives
(:class:`Polygon` keeps the guard bands and the exact look-up for a velocity
inside one: numpy's log10 v compared with the crossings, as classify does).

The layout read by the passes (:mod:`dustmap.model.pairs_pass`,
:mod:`dustmap.model.kernel_pairs`): the four int8 outputs (label,
alt_label, growth, alt_growth) of an interval are two bytes, each code + 1 in
a nibble (:func:`pack`, :func:`unpack`): ``p0[:, i]`` on pair i's lowest
interval and ``x[r, :, i]`` the XOR of the bytes on both sides of breakpoint
r (0 at the +inf padding).  As ``v >= bp[r]`` holds exactly for the r below
the interval's index j (the breakpoints are sorted), ``p0`` XOR the ``x``
rows whose comparison holds is interval j's: no index arithmetic, no look-up,
the same bits.
"""

from __future__ import annotations

import numpy as np

from .classify import VELOCITY_LIMITS
from .collision_types import TYPES
from .conditions import Cmp, Flag
from .kernel_forms import GUARD_LOG
from .panels import GROWTH_EXCEPTIONS, PANEL_RULES, PanelInputs, evaluate_panel, label_growth

__all__ = ["PairTable", "Polygon", "OUTPUTS", "pack", "unpack"]

_VLO, _VHI = VELOCITY_LIMITS

#: The int8 outputs, in the order of :func:`pack`.
OUTPUTS = ("label", "alt_label", "growth", "alt_growth")

#: States of the velocity-dependent polygon flags tried at preparation: outside, inside, below.
_FLAG_STATES = ({"exp18_inside": False, "exp18_below": False}, {"exp18_inside": True, "exp18_below": False}, {"exp18_inside": False, "exp18_below": True})


def pack(label, alt, growth, alt_growth) -> np.ndarray:
    """The four codes (each -1..14) as two bytes: (label + 1) * 16 + alt + 1, (growth + 1) * 16 + alt_growth + 1."""
    lab, a, g, ag = (np.asarray(x, dtype=np.int16) + 1 for x in (label, alt, growth, alt_growth))
    if min(x.min(initial=0) for x in (lab, a, g, ag)) < 0 or max(x.max(initial=0) for x in (lab, a, g, ag)) > 15:
        raise NotImplementedError("an output code outside -1..14")  # pragma: no cover - 9 labels, 3 colours
    return np.stack([lab * 16 + a, g * 16 + ag]).astype(np.uint8)


def unpack(packed, outs) -> None:
    """Write the four int8 outputs ``outs`` from the two packed byte rows (uint8 arrays, any shape)."""
    for q, (row, high) in enumerate(((0, True), (0, False), (1, True), (1, False))):
        dst = outs[q].view(np.uint8)
        if high:
            np.right_shift(packed[row], 4, out=dst)
        else:
            np.bitwise_and(packed[row], 15, out=dst)
        np.subtract(dst, 1, out=dst)  # 0 -> 255, i.e. -1 as int8


def _velocity_atoms(panel: str) -> list[Cmp]:
    """The comparisons of v in the panel's rules and growth exceptions."""
    conds = [r.when for r in PANEL_RULES[panel]] + [cond for t, _, cond, _ in GROWTH_EXCEPTIONS if t == panel]
    return [a for cond in conds for a in cond.atoms if isinstance(a, Cmp) and a.lhs.name == "v"]


def _flags(panel: str) -> list[str]:
    return sorted({a.name for r in PANEL_RULES[panel] for a in r.when.atoms if isinstance(a, Flag)})


def _state_of_count(c) -> np.ndarray:
    """Polygon flag state of crossing counts (PanelInputs.exp18_inside/_below): 1 odd, 2 even > 0, 0 none."""
    c = np.asarray(c)
    return np.where(c % 2 == 1, 1, np.where(c > 0, 2, 0))


class Polygon:
    """The pairs whose outcome depends on the Exp 18 polygon: guard bands and the exact look-up.

    Attributes
    ----------
    f : ndarray of intp
        Their indices among the pairs (ascending).
    lo, hi : ndarray (e, nf)
        The guard band ``lo <= v < hi`` of each crossing (empty, +inf, for an
        edge that does not span the mass line): there the count is taken
        from numpy's log10 v (:meth:`exact`).
    xc : ndarray (e, nf)
        log10 v of the crossings of the spanning edges
        (:func:`~dustmap.model.polygon.exp18_edge_crossings`), -inf elsewhere.
    k, bp : int, ndarray (k, nf)
        Their velocity breakpoints (without the crossings).
    out : ndarray (2, nf * (e + 1) * (k + 1)) uint8
        The packed outputs of (pair, crossings above log10 v, interval), at
        ``base + crossings * (k + 1) + interval``.
    """

    def __init__(self, groups):
        f = np.concatenate([g[0] for g in groups])
        order = np.argsort(f, kind="stable")
        self.f = f[order].astype(np.intp)
        xc = np.sort(_side_by_side([g[1] for g in groups], -np.inf)[:, order], axis=0)[::-1]  # spanning edges first
        self.e = int(np.isfinite(xc).sum(axis=0).max(initial=0))
        self.xc = np.ascontiguousarray(xc[: self.e])
        self.bp = np.ascontiguousarray(_side_by_side([g[2] for g in groups], np.inf)[:, order])
        self.k = self.bp.shape[0]
        b = np.where(np.isfinite(self.xc), np.power(10.0, self.xc), np.inf)
        self.lo, self.hi = b * (1.0 - GUARD_LOG), b * (1.0 + GUARD_LOG)
        states = _state_of_count(np.arange(self.e + 1))
        packed = []
        for g in groups:  # (2, 3 states, n_g, K + 1) -> (2, n_g, e + 1, k + 1): outputs per crossing count and interval
            q = g[3][:, states].transpose(0, 2, 1, 3)
            packed.append(np.concatenate([q, np.repeat(q[..., -1:], self.k + 1 - q.shape[-1], axis=-1)], axis=-1))
        self.out = np.ascontiguousarray(np.concatenate(packed, axis=1)[:, order].reshape(2, -1))
        self.base = np.arange(self.f.size, dtype=np.intp) * ((self.e + 1) * (self.k + 1))

    def exact(self, sel, v) -> np.ndarray:
        """Packed outputs (2, len(sel)) of the polygon pairs ``sel`` (positions in :attr:`f`) at their
        velocities ``v``: crossings above numpy's log10 v (compared as in exp18_count) and the interval."""
        idx = self.base[sel] + (np.log10(v) < self.xc[:, sel]).sum(axis=0) * (self.k + 1)
        idx += (v >= self.bp[:, sel]).sum(axis=0)
        return self.out[:, idx]


class PairTable:
    """For each pair, the velocities at which its outcome can change, and the outcome between them.

    Attributes
    ----------
    n, k : int
        Number of pairs, most breakpoints of a pair.
    bp : ndarray (k, n)
        Each pair's breakpoints, ascending, padded with +inf.
    p0 : ndarray (2, n) uint8
        The packed outputs (:func:`pack`) on each pair's lowest interval.
    x : ndarray (k, 2, n) uint8
        XOR of the packed outputs on both sides of each breakpoint.
    pidx, pval : ndarray
        The pairs whose outcome can carry a probability other than 1 and that
        probability (``p_label`` where ``alt_label >= 0``, else 1).
    polygon : Polygon or None
        The pairs whose outcome depends on the Exp 18 polygon.
    """

    def __init__(self, mp, mt, phip, phit, ctype, p):
        n = mp.size
        self.p, self.n = p, n
        combos: dict[tuple, int] = {}
        parts = [
            (idx, self._panel(panel, code, PanelInputs(mp[idx], mt[idx], None, phip[idx], phit[idx], p), combos))
            for code, panel in enumerate(TYPES)
            if (idx := np.flatnonzero(ctype == code)).size
        ]
        luts = pack(*np.array(sorted(combos, key=combos.get) or [(0, 0, 0, 0)], dtype=np.int16).T)  # combo -> 2 bytes
        k = self.k = max([bp.shape[0] for _, (bp, *_) in parts], default=0)
        self.bp = np.full((k, n), np.inf)
        codes = np.zeros((n, k + 1), dtype=np.intp)
        prob = np.ones(n)
        groups = []
        for idx, (bp, cd, pr, poly) in parts:
            self.bp[: bp.shape[0], idx] = bp
            codes[idx, : bp.shape[0] + 1] = cd
            codes[idx, bp.shape[0] + 1 :] = cd[:, -1:]
            prob[idx] = pr
            if poly is not None:
                sel, xc, vbp, pcodes = poly
                groups.append((idx[sel], xc, vbp, luts[:, pcodes]))
        outs = luts[:, codes]  # (2, n, k + 1)
        self.p0 = np.ascontiguousarray(outs[:, :, 0])
        self.x = np.ascontiguousarray((outs[:, :, 1:] ^ outs[:, :, :-1]).transpose(2, 0, 1))
        self.x *= np.isfinite(self.bp)[:, None, :]  # the padding (+inf) is never crossed
        self.polygon = Polygon(groups) if groups else None
        sometimes = _sometimes_alt(self.p0, self.x, self.bp)
        if self.polygon is not None:
            sometimes[self.polygon.f] = True  # inside a guard band, any state's outcome
        self.pidx = np.flatnonzero((prob != 1.0) & sometimes)
        self.pval = prob[self.pidx]
        self.work = 0  # pairs classified so far (DUSTMAP_KERNEL=auto loads the kernel after PAIRS_COLD_MIN)
        self.plan = None  # set on the numpy pass's first use (dustmap.model.pairs_pass.ChunkPlan)
        self.compiled = None  # set on the compiled pass's first use (dustmap.model.kernel_pairs)

    def _panel(self, panel, code, c, combos):
        """Merged breakpoints (K, n) and combo codes (n, K + 1), pair probability and polygon pairs of one panel."""
        n = c.mp.size
        atoms = {(a.op, a.rhs.kind, a.rhs.name): a for a in _velocity_atoms(panel)}.values()  # each comparison once
        bps = []
        for a in atoms:
            t = np.broadcast_to(np.asarray(a.rhs.value(c), dtype=float), (n,))
            bps.append(t if a.op in (">=", "<") else np.nextafter(t, np.inf))
        bp = np.sort(np.array(bps).reshape(len(bps), n), axis=0)
        flags = _flags(panel)
        codes, prob = self._codes(panel, code, c, bp, flags, combos)
        if not flags:
            return (*_merge(bp, codes[0]), prob, None)
        spans = np.zeros(n, dtype=bool)
        for sp, _ in c.exp18_edges:  # velocity-independent, computed once
            spans |= sp
        codes[:, ~spans] = codes[0, ~spans]  # no polygon edge at this mass: never inside or below
        sel = np.flatnonzero(spans & np.any(codes != codes[:1], axis=(0, 2)))
        if not sel.size:
            return (*_merge(bp, codes[0]), prob, None)
        xc = np.array([np.where(np.broadcast_to(sp, (n,))[sel], np.broadcast_to(x, (n,))[sel], -np.inf) for sp, x in c.exp18_edges])
        xc = xc.reshape(-1, sel.size)
        cb, ccodes, crossing = _with_crossings(bp[:, sel], codes[:, sel], xc)
        e = cb.shape[0] - bp.shape[0]
        allbp = np.concatenate([bp, np.full((e, n), np.inf)])
        allcodes = np.concatenate([codes[0], np.repeat(codes[0][:, -1:], e, axis=1)], axis=1)
        keep = np.zeros(allbp.shape, dtype=bool)
        allbp[:, sel], allcodes[sel], keep[:, sel] = cb, ccodes, crossing
        return (*_merge(allbp, allcodes, keep), prob, (sel, xc, bp[:, sel], codes[:, sel]))

    def _codes(self, panel, code, c, bp, flags, combos):
        """Combo codes (states, n, K + 1) of each interval in each polygon flag state, and the pair probability."""
        n = c.mp.size
        reps = [np.full(n, _VLO)] + [np.clip(b, _VLO, _VHI) for b in bp]
        states = _FLAG_STATES if flags else ({},)
        codes = np.empty((len(states), n, len(reps)), dtype=np.intp)
        prob = np.ones(n)
        for j, vrep in enumerate(reps):
            for s, state in enumerate(states):
                cs = c.with_velocity(vrep)
                cs.__dict__.update({f: np.full(n, state[f]) for f in flags})
                lab, alt, pl = evaluate_panel(panel, cs)
                codes[s, :, j] = _combo_codes(combos, lab, alt, label_growth(lab, code, vrep, self.p), label_growth(alt, code, vrep, self.p))
                isprob = alt >= 0
                if np.any(isprob & (prob != 1.0) & (prob != pl)):
                    raise NotImplementedError(f"panel {panel}: a pair with two different probabilities")  # pragma: no cover
                prob = np.where(isprob, pl, prob)
        return codes, prob


def _side_by_side(arrays, fill) -> np.ndarray:
    """2-d arrays (rows, n_i) side by side, the shorter ones padded with rows of ``fill``."""
    rows = max(a.shape[0] for a in arrays)
    return np.concatenate([np.concatenate([a, np.full((rows - a.shape[0], a.shape[1]), fill)]) for a in arrays], axis=1)


def _sometimes_alt(p0, x, bp) -> np.ndarray:
    """Whether a pair has an alternative outcome (alt_label >= 0: the low nibble of byte 0) on some interval it can reach."""
    cur = p0[0].copy()
    some = (cur & 15) != 0
    for r in range(bp.shape[0]):
        cur ^= x[r, 0]
        some |= ((cur & 15) != 0) & np.isfinite(bp[r])
    return some


def _with_crossings(bp, codes, xc):
    """Breakpoints (K + E, m) and codes (m, K + E + 1) of polygon pairs with their crossings b = 10^xc added,
    and where the crossings are among the breakpoints (K + E, m).

    On the interval starting at velocity s, j = #(bp <= s) and the count of
    crossings above is #(b > s); its code is the one of j in the flag state of
    that count (``codes``: (3 states, m, K + 1)).
    """
    m = bp.shape[1]
    b = np.where(np.isfinite(xc), np.power(10.0, xc), np.inf)  # an edge that does not span the mass line: none
    both = np.concatenate([bp, b])
    order = np.argsort(both, axis=0, kind="stable")
    allbp = np.take_along_axis(both, order, axis=0)
    crossing = (order >= bp.shape[0]) & np.isfinite(allbp)
    starts = np.concatenate([np.full((1, m), -np.inf), allbp])  # each interval's lowest velocity
    j = (bp[None, :, :] <= starts[:, None, :]).sum(axis=1)  # (K + E + 1, m)
    count = ((b[None, :, :] > starts[:, None, :]) & np.isfinite(xc)[None, :, :]).sum(axis=1)
    out = codes[_state_of_count(count), np.arange(m)[None, :], j].T  # (m, K + E + 1)
    return allbp, out, crossing


def _combo_codes(combos: dict, lab, alt, g, ag) -> np.ndarray:
    """The code of each (label, alt, growth, alt_growth) combination, new ones added to ``combos``."""
    lab32, alt32, g32, ag32 = (x.astype(np.int32) + 1 for x in (lab, alt, g, ag))
    packed = ((lab32 * 32 + alt32) * 32 + g32) * 32 + ag32  # each code in -1..30
    uniq, inverse = np.unique(packed, return_inverse=True)
    ids = [combos.setdefault(_unpack(int(u)), len(combos)) for u in uniq]
    return np.asarray(ids, dtype=np.intp)[inverse.reshape(-1)]


def _unpack(u: int) -> tuple[int, int, int, int]:
    """(label, alt, growth, alt_growth) from the packed key of :func:`_combo_codes`."""
    return (u >> 15) - 1, ((u >> 10) & 31) - 1, ((u >> 5) & 31) - 1, (u & 31) - 1


def _merge(bp, codes, force=None):
    """Drop the breakpoints with the same outcome on both sides (codes (n, K + 1)), except where ``force``
    (the polygon crossings: their guard bands are found by the compiled pass's check on the kept ones);
    pad with +inf."""
    keep = (codes[:, 1:] != codes[:, :-1]).T  # (K, n)
    if force is not None:
        keep |= force
    keep &= np.isfinite(bp)  # +inf is never crossed
    kk = int(keep.sum(axis=0).max(initial=0))
    order = np.argsort(~keep, axis=0, kind="stable")[:kk]  # kept breakpoints first, in order
    new_bp = np.take_along_axis(np.where(keep, bp, np.inf), order, axis=0)
    after = np.take_along_axis(codes[:, 1:], order.T, axis=1)  # code right of each kept breakpoint
    new_codes = np.concatenate([codes[:, :1], after], axis=1)
    return new_bp, new_codes

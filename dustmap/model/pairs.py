"""Fixed pairs, changing velocities: :class:`Pairs`, the way to use dustmap inside a grid code.

A coagulation code (DustPy-like) classifies the same mass/filling-factor
pairs at every time step with new velocities.  Everything that does not
depend on the velocity -- projectile/target order, the collision type, the
per-type index sets, every threshold velocity (Eqs. S1_threshold,
S2_threshold, centrifugal, S3_threshold_*), P_stick of pP, the Exp 18
polygon's crossing of each pair's mass line -- is computed once by the
constructor with the very functions :func:`dustmap.classify` uses
(:class:`~dustmap.model.panels.PanelInputs`).  Each :meth:`Pairs.classify`
then only compares the new velocities with the stored thresholds and walks
the same rule tables (:data:`~dustmap.model.panels.PANEL_RULES`), so its
result is the same, array for array, as ``dustmap.classify(m1, m2, v, phi1,
phi2, params, r_m)`` (tested on the golden grid, the stability cases and 1e6
random collisions).  See docs/grid-codes.md.
"""

from __future__ import annotations

import numpy as np

from .classify import (
    CHUNK,
    kernel_dispatch,
    VELOCITY_LIMITS,
    Classification,
    InputError,
    _default_params,
    _numeric,
    _raise_bad,
    check_r_m,
    validate_inputs,
)
from .collision_types import TYPES, collision_type, order_bodies
from .outcome import Outcome, outcome_of
from .panels import GROWTH_EXCEPTIONS, PANEL_RULES, PanelInputs, evaluate_panel, label_growth
from .conditions import Cmp, Flag
from .params import Params
from . import physics as ph
from .products import breakup_is_target

__all__ = ["Pairs"]

_VLO, _VHI = VELOCITY_LIMITS

_V_FIELDS = ("label", "alt_label", "p_label", "growth", "alt_growth", "v")
_V_DTYPES = {"label": np.int8, "alt_label": np.int8, "p_label": float, "growth": np.int8, "alt_growth": np.int8, "v": float}


def _readonly(x: np.ndarray) -> np.ndarray:
    x.setflags(write=False)
    return x


class Pairs:
    """Collision pairs prepared once, classified for new velocities many times.

    Parameters
    ----------
    m1, m2 : array_like
        Masses [g] (either may be the heavier).
    phi1, phi2 : array_like
        Volume filling factors in (0, 1].  All four broadcast together, e.g.
        to a grid code's (Nr, Nm, Nm).
    params : Params, optional
        Parameter set; default Güttler et al. (2010) Table 2.
    r_m : float, optional
        Critical mass ratio, overriding ``params.r_m``; in [1, 1e5], the range of the parameter.

    Attributes
    ----------
    shape : tuple
        The broadcast shape of the pairs; velocities must broadcast to it.
    params : Params

    Raises
    ------
    InputError
        As :func:`dustmap.classify` for the masses, filling factors and ``r_m``.

    Notes
    -----
    The velocity-independent fields of every :class:`~dustmap.Classification`
    it returns (``ctype``, ``mp``, ``mt``, ``phip``, ``phit``,
    ``first_is_projectile``, ``breakup_is_target``) are the same read-only
    arrays, shared by all results; the others are new arrays per call, or
    the arrays of ``out``.
    """

    def __init__(self, m1, m2, phi1, phi2, params: Params | None = None, r_m: float | None = None):
        p = _default_params(params)
        if r_m is not None:
            check_r_m(r_m)
        m1, m2, _, phi1, phi2 = validate_inputs(m1, m2, 1.0, phi1, phi2)
        self.params, self.r_m, self.shape = p, r_m, m1.shape
        mp, mt, phip, phit, first = order_bodies(*(np.ravel(x) for x in (m1, m2, phi1, phi2)))
        ctype = collision_type(mp, mt, phip, phit, p, r_m)
        brk = breakup_is_target(phip, phit, p)
        self._static = {
            k: _readonly(np.reshape(x, self.shape))
            for k, x in (("ctype", ctype), ("mp", mp), ("mt", mt), ("phip", phip), ("phit", phit), ("first_is_projectile", first), ("breakup_is_target", brk))
        }
        self._ctype = ctype
        self._table = _BreakpointTable(mp, mt, phip, phit, ctype, p)

    def __len__(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    def __repr__(self) -> str:
        return f"Pairs(shape={self.shape}, params={self.params.source!r}, r_m={self.r_m!r})"

    def empty(self) -> Classification:
        """A Classification of this shape to pass as ``out`` (velocity-dependent arrays uninitialized)."""
        fields = {k: np.empty(self.shape, dtype=_V_DTYPES[k]) for k in _V_FIELDS}
        return Classification(p_frag=float(self.params.p_frag_b1), **fields, **self._static)

    def _velocity(self, v) -> np.ndarray:
        a = _numeric("v", v)  # as classify: booleans, strings, dates, objects are refused
        try:
            ok = np.broadcast_shapes(a.shape, self.shape) == self.shape
        except ValueError:
            ok = False
        if not ok:
            raise InputError(f"v of shape {a.shape} does not broadcast to the pairs' shape {self.shape}")
        if a.size:
            lo, hi = a.min(), a.max()
            if not (VELOCITY_LIMITS[0] <= lo and hi <= VELOCITY_LIMITS[1]):
                _raise_bad("v", np.broadcast_to(a, self.shape), False)
        return np.broadcast_to(a, self.shape)

    def classify(self, v, out: Classification | None = None) -> Classification:
        """Classify every pair at velocities ``v`` [cm/s] (broadcastable to :attr:`shape`).

        Returns what ``dustmap.classify(m1, m2, v, phi1, phi2, params, r_m)``
        returns.  ``out``: a Classification from :meth:`empty` or an earlier
        call of this object; its velocity-dependent arrays are overwritten and
        it is returned (a time loop then allocates no result arrays).

        Raises
        ------
        InputError
            For non-finite, non-positive or out-of-range velocities, or a shape
            that does not broadcast to :attr:`shape`.
        """
        v = self._velocity(v)
        if out is None:
            out = self.empty()
        else:
            self._check_out(out)
        out.v[...] = v
        self._table.classify(out.v.reshape(-1), *(getattr(out, k).reshape(-1) for k in ("label", "alt_label", "p_label", "growth", "alt_growth")))
        return out

    def _check_out(self, out) -> None:
        """``out`` must be a Classification of this object whose velocity-dependent arrays can take the result
        in place (a replaced array of another shape, dtype or layout would be filled partly or not at all)."""
        if not isinstance(out, Classification) or out.mp is not self._static["mp"]:
            raise ValueError("out must be a Classification made by this Pairs object (Pairs.empty() or Pairs.classify())")
        for k in _V_FIELDS:
            a = getattr(out, k)
            if not (
                isinstance(a, np.ndarray) and a.shape == self.shape and a.dtype == _V_DTYPES[k]
                and a.flags.c_contiguous and a.flags.writeable
            ):
                raise ValueError(
                    f"out.{k} must be a writeable C-contiguous {np.dtype(_V_DTYPES[k])} array of shape {self.shape}"
                )

    def outcome(self, v) -> Outcome:
        """Classification and products at velocities ``v``: what :func:`dustmap.outcome` returns."""
        return outcome_of(self.classify(v), self.params)


# --------------------------------------------------------------------------
# the per-pair breakpoint table
# --------------------------------------------------------------------------
def _velocity_atoms(panel: str) -> list[Cmp]:
    """The comparisons of v in the panel's rules and growth exceptions."""
    conds = [r.when for r in PANEL_RULES[panel]] + [cond for t, _, cond, _ in GROWTH_EXCEPTIONS if t == panel]
    return [a for cond in conds for a in cond.atoms if isinstance(a, Cmp) and a.lhs.name == "v"]


def _flags(panel: str) -> list[str]:
    return sorted({a.name for r in PANEL_RULES[panel] for a in r.when.atoms if isinstance(a, Flag)})


#: States of the velocity-dependent flags tried at preparation (the Exp 18 polygon: outside/inside/below).
_FLAG_STATES = ({"exp18_inside": False, "exp18_below": False}, {"exp18_inside": True, "exp18_below": False}, {"exp18_inside": False, "exp18_below": True})


class _BreakpointTable:
    """For each pair, the velocities at which its outcome can change, and the outcome between them.

    Every condition on v in a rule table is ``v op t`` with a threshold t of
    the pair; written as ``v >= b`` (b = t, or the next float above t for
    ``v > t`` and ``v <= t``), it is true exactly from a breakpoint b on.
    Sorted, the K breakpoints of a pair cut the velocity axis into K + 1
    intervals on each of which every condition, and so the outcome, is
    constant.  The outcome of interval j is computed once, by evaluating the
    rule table (:func:`~dustmap.model.panels.evaluate_panel`, the same code as
    classify) at the interval's lowest velocity; breakpoints with the same
    outcome on both sides are dropped.  A call counts the breakpoints at or
    below v and looks the outcome up: exact by construction.  The Exp 18
    polygon's flags depend on log10 v and are not breakpoints: pairs whose
    outcome depends on them (light pC masses inside the polygon's mass span)
    count the polygon crossings per call (:func:`~dustmap.model.physics.exp18_count`,
    as classify) and pick among the outcomes tabulated for each flag state.
    """

    def __init__(self, mp, mt, phip, phit, ctype, p):
        n = mp.size
        self.p, self.n = p, n
        combos: dict[tuple, int] = {}
        parts = []
        for code, panel in enumerate(TYPES):
            idx = np.flatnonzero(ctype == code)
            if idx.size:
                parts.append((idx, self._panel(panel, code, PanelInputs(mp[idx], mt[idx], None, phip[idx], phit[idx], p), combos)))
        if len(combos) > 127:
            raise NotImplementedError("more than 127 distinct outcomes")  # pragma: no cover
        k = self.k = max([part[0].shape[0] for _, part in parts], default=0)
        self.bp = np.full((k, n), np.inf)
        codes_all = np.zeros((n, k + 1), dtype=np.intp)
        self.prob = np.ones(n)
        flags = []
        for idx, (bp, codes, prob, fl) in parts:
            kk = bp.shape[0]
            self.bp[:kk, idx] = bp
            codes_all[idx, : kk + 1] = codes[0]
            codes_all[idx, kk + 1 :] = codes[0][:, -1:]
            self.prob[idx] = prob
            if fl is not None:
                sel, c = fl
                full = np.concatenate([codes[:, sel], np.repeat(codes[:, sel, -1:], k - kk, axis=2)], axis=2)
                flags.append((idx[sel], full.transpose(1, 0, 2).reshape(sel.size, -1), c))
        # a combo code -> (label, alt, growth, alt_growth)
        table = np.zeros((128, 4), dtype=np.int8)
        for key, i in combos.items():
            table[i] = key
        self.luts = tuple(table[:, i].copy() for i in range(4))  # label, alt, growth, alt_growth
        # per pair and interval: label, alt, growth, alt_growth (flat, row i = pair i)
        self.tables = tuple(lut.take(codes_all).reshape(-1) for lut in self.luts)
        self.codes = codes_all.astype(np.int8).reshape(-1)  # the same, as combo codes (the compiled pass)
        self.base = np.arange(min(n, CHUNK), dtype=np.intp) * (k + 1)
        self.flags = [(f, codes.reshape(-1), self.bp[:, f].copy(), c) for f, codes, c in flags]
        self.work = 0  # pairs classified so far (DUSTMAP_KERNEL=auto loads the kernel after PAIRS_COLD_MIN)
        self.compiled = None  # the compiled pass's arrays (dustmap.model.kernel_pairs), on first use

    def _panel(self, panel, code, c, combos):
        """Breakpoints (K, n), codes (states, n, K + 1), pair probability and the flag pairs of one panel."""
        n = c.mp.size
        atoms = {(a.op, a.rhs.kind, a.rhs.name): a for a in _velocity_atoms(panel)}.values()  # each comparison once
        bps = []
        for a in atoms:
            t = np.broadcast_to(np.asarray(a.rhs.value(c), dtype=float), (n,))
            bps.append(t if a.op in (">=", "<") else np.nextafter(t, np.inf))
        bp = np.sort(np.array(bps).reshape(len(bps), n), axis=0)
        reps = [np.full(n, _VLO)] + [np.clip(b, _VLO, _VHI) for b in bp]
        flags = _flags(panel)
        states = _FLAG_STATES if flags else ({},)
        codes = np.empty((len(states), n, len(reps)), dtype=np.int8)
        prob = np.ones(n)
        for j, vrep in enumerate(reps):
            for s, state in enumerate(states):
                cs = c.with_velocity(vrep)
                cs.__dict__.update({f: np.full(n, state[f]) for f in flags})
                lab, alt, pl = evaluate_panel(panel, cs)
                g, ag = label_growth(lab, code, vrep, self.p), label_growth(alt, code, vrep, self.p)
                lab32, alt32, g32, ag32 = (x.astype(np.int32) + 1 for x in (lab, alt, g, ag))
                packed = ((lab32 * 32 + alt32) * 32 + g32) * 32 + ag32  # each code in -1..30
                uniq, inverse = np.unique(packed, return_inverse=True)
                ids = [combos.setdefault(_unpack(int(u)), len(combos)) for u in uniq]
                codes[s, :, j] = np.asarray(ids, dtype=np.int8)[inverse]
                isprob = alt >= 0
                if np.any(isprob & (prob != 1.0) & (prob != pl)):
                    raise NotImplementedError(f"panel {panel}: a pair with two different probabilities")  # pragma: no cover
                prob = np.where(isprob, pl, prob)
        fl = None
        if flags:
            c.exp18_edges  # noqa: B018 - velocity-independent, computed once
            spans = np.zeros(n, dtype=bool)
            for sp, _ in c.exp18_edges:
                spans |= sp
            sel = np.flatnonzero(spans & np.any(codes != codes[:1], axis=(0, 2)))
            codes[:, ~spans] = codes[0, ~spans]  # no polygon edge at this mass: never inside or below
            if sel.size:
                csub = PanelInputs(c.mp[sel], c.mt[sel], None, c.phip[sel], c.phit[sel], self.p)
                csub.__dict__["exp18_edges"] = [(sp[sel], x[sel]) for sp, x in c.exp18_edges]
                fl = (sel, csub)
        return (*_merge(bp, codes), prob, fl)

    def classify(self, v, label, alt, prob, growth, alt_growth) -> None:
        """Fill the output arrays (flat) for the flat velocities ``v``."""
        self.work += self.n
        kernel = kernel_dispatch()
        if kernel.wanted(self.work, cold=kernel.PAIRS_COLD_MIN, warm=0):  # the compiled pass (dustmap[fast])
            from .kernel_pairs import classify_pairs

            flags = classify_pairs(self, v, label, alt, prob, growth, alt_growth)
        else:
            self._numpy(v, label, alt, prob, growth, alt_growth)
            flags = self.flags
        for f, codes, bp, c in flags:
            self._flag_pairs(f, codes, bp, c, v, label, alt, prob, growth, alt_growth)

    def _numpy(self, v, label, alt, prob, growth, alt_growth) -> None:
        size = min(self.n, CHUNK)
        j, idx, tmp = np.empty(size, dtype=np.int8), np.empty(size, dtype=np.intp), np.empty(size, dtype=bool)
        for s in range(0, self.n, CHUNK):
            e = min(s + CHUNK, self.n)
            m = e - s
            jj, ii, tt, vv = j[:m], idx[:m], tmp[:m], v[s:e]
            jj[...] = 0
            for r in range(self.k):  # number of breakpoints at or below v
                np.greater_equal(vv, self.bp[r, s:e], out=tt)
                jj += tt
            np.add(self.base[:m], jj, out=ii)
            ii += s * (self.k + 1)
            for table, arr in zip(self.tables, (label, alt, growth, alt_growth)):
                np.take(table, ii, out=arr[s:e])
            pr = prob[s:e]
            pr.fill(1.0)
            np.copyto(pr, self.prob[s:e], where=np.greater_equal(alt[s:e], 0, out=tt))

    def _fill(self, code, at, label, alt, prob, growth, alt_growth) -> None:
        code = code.astype(np.intp)
        for lut, arr in zip(self.luts, (label, alt, growth, alt_growth)):
            arr[at] = lut.take(code)
        prob[at] = np.where(self.luts[1].take(code) >= 0, self.prob[at], 1.0)

    def _flag_pairs(self, f, codes, bp, c, v, label, alt, prob, growth, alt_growth) -> None:
        """Pairs whose outcome depends on the Exp 18 polygon: count the crossings at log10 v, as classify does."""
        vf = v[f]
        j = np.zeros(f.size, dtype=np.intp)
        for r in range(self.k):
            j += vf >= bp[r]
        n = ph.exp18_count(c.exp18_edges, np.log10(vf))  # the count of PanelInputs.exp18_crossings
        state = np.where(n % 2 == 1, 1, np.where((n > 0) & (n % 2 == 0), 2, 0))
        self._fill(codes.take((np.arange(f.size) * 3 + state) * (self.k + 1) + j), f, label, alt, prob, growth, alt_growth)


def _unpack(u: int) -> tuple[int, int, int, int]:
    """(label, alt, growth, alt_growth) from the packed key of _BreakpointTable._panel."""
    return (u >> 15) - 1, ((u >> 10) & 31) - 1, ((u >> 5) & 31) - 1, (u & 31) - 1


def _merge(bp, codes):
    """Drop the breakpoints with the same outcome (in every flag state) on both sides; pad with +inf."""
    keep = np.any(codes[:, :, 1:] != codes[:, :, :-1], axis=0).T  # (K, n)
    kk = int(keep.sum(axis=0).max(initial=0))
    order = np.argsort(~keep, axis=0, kind="stable")[:kk]  # kept breakpoints first, in order
    new_bp = np.take_along_axis(np.where(keep, bp, np.inf), order, axis=0)
    after = np.take_along_axis(codes[:, :, 1:], order.T[None], axis=2)  # code right of each kept breakpoint
    new_codes = np.concatenate([codes[:, :, :1], after], axis=2)
    return new_bp, new_codes

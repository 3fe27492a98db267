"""dustmap's p_stick and p_frag on a DustPy-like mass grid: :class:`Coupling` (plain arrays, no DustPy).

A coagulation code asks, at every time step, what each pair of mass bins
does at the current relative velocities.  The masses never change and the
filling factors rarely do, so :class:`Coupling` prepares the pairs once
(:class:`dustmap.Pairs`: order, collision type and every threshold velocity)
and re-classifies them for each new velocity array; it prepares them again
only when the filling factors change.  The outcome of each pair becomes
DustPy's (p_stick, p_frag) by the table of :mod:`dustmap.dustpy.mapping`
(docs/dustpy.md, docs/model.md D24).

Shapes follow DustPy: masses (Nm,), filling factors (Nr, Nm), velocities and
the results (Nr, Nm, Nm).  Only the upper triangle j <= i is classified (the
projectile is bin j); the results are mirrored, ``p[r, i, j] = p[r, j, i]``.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..model.classify import MODEL_MASS_RANGE, MODEL_VELOCITY_RANGE, VELOCITY_LIMITS
from ..model.classify import classify as _classify
from ..model.outcome import compute_products
from ..model.outcomes import LABELS
from ..model.parameters import PARAM_SPECS
from ..model.params import Params, load_params
from .mapping import B1_BREAKUP, WEIGHTINGS, BranchProducts, branch_products, branch_weights, clipped, combine, needs_products

__all__ = ["Coupling", "CouplingStats", "CouplingWarning", "R_M_TOLERANCE", "DOMAIN_POLICIES", "grid_r_m", "prepare_pairs"]

#: Relative widening of r_m on a grid: pairs whose mass ratio is r_m up to
#: round-off (10 +- 1 ulp on a grid with a whole number of bins per decade)
#: are similar-sized, as m_t <= r_m m_p says in exact arithmetic (D24).
R_M_TOLERANCE = 1e-9


def grid_r_m(r_m: float) -> float:
    """r_m widened by :data:`R_M_TOLERANCE` for a mass grid (D24), at most the top of the
    parameter's range (1e5), which is the largest r_m :func:`dustmap.classify` accepts: at
    r_m = 1e5 a ratio of 1e5 + 1 ulp stays different-sized."""
    return min(float(r_m) * (1.0 + R_M_TOLERANCE), max(float(r_m), PARAM_SPECS["r_m"].bounds[1]))


#: What to do when a colliding pair has a mass outside the model's domain (1e-12 .. 1e2 g).
DOMAIN_POLICIES = ("warn", "refuse", "ignore")


class CouplingWarning(UserWarning):
    """Something DustPy and dustmap disagree on, or an extrapolation beyond the model's domain."""


@dataclass
class CouplingStats:
    """What a :class:`Coupling` has done (filled on every call).

    Attributes
    ----------
    calls : number of calls
    seconds : time spent in them [s]
    pairs : pairs classified, summed over the calls
    preparations : times the pairs were prepared (the first call, and whenever the filling factors changed)
    labels : outcome label -> number of active pairs with it as first-listed outcome, in the last call
    clipped : active erosion pairs of the last call whose outcome removes more than X m_p from the target
    outside_velocity : active pairs of the last call with v outside the model's 1e-4 .. 1e4 cm/s
    outside_mass : active pairs of the last call with a mass outside the model's 1e-12 .. 1e2 g
    """

    calls: int = 0
    seconds: float = 0.0
    pairs: int = 0
    preparations: int = 0
    labels: dict = field(default_factory=dict)
    clipped: int = 0
    outside_velocity: int = 0
    outside_mass: int = 0

    def __str__(self) -> str:
        n = max(self.calls, 1)
        return (f"{self.calls} calls, {self.seconds:.2f} s ({1e3 * self.seconds / n:.1f} ms per call, "
                f"{self.pairs / n:.0f} pairs per call), prepared {self.preparations} time(s)")


class _Unprepared:
    """:class:`dustmap.Pairs`'s ``classify(v)`` on :func:`dustmap.classify`, for one call (nothing to prepare)."""

    def __init__(self, m1, m2, phi1, phi2, params, r_m):
        self._args = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in (m1, m2, phi1, phi2)))
        self._params, self._r_m = params, r_m

    def classify(self, v, out=None):
        m1, m2, phi1, phi2 = self._args
        return _classify(m1, m2, v, phi1, phi2, params=self._params, r_m=self._r_m)


def prepare_pairs(m1, m2, phi1, phi2, params, r_m, prepared: bool = True):
    """Fixed pairs to classify for new velocities: :class:`dustmap.Pairs` (order, type and thresholds
    computed once, ~10 classify calls) if ``prepared``, else a stand-in calling :func:`dustmap.classify`."""
    if not prepared:
        return _Unprepared(m1, m2, phi1, phi2, params, r_m)
    from ..model.pairs import Pairs

    return Pairs(m1, m2, phi1, phi2, params=params, r_m=r_m)


def _real(x, name: str) -> np.ndarray:
    """``x`` as a float array; complex, strings and objects that are not numbers are a ValueError
    (numpy would drop an imaginary part with only a warning)."""
    a = np.asarray(x)
    if a.dtype.kind not in "biuf":
        try:
            a = np.asarray(x, dtype=float) if a.dtype.kind == "O" else None
        except (TypeError, ValueError):
            a = None
        if a is None:
            raise ValueError(f"{name} must be an array of real numbers, got dtype {np.asarray(x).dtype}")
    return np.asarray(a, dtype=float)


def _check_choice(name, value, allowed):
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}, got {value!r}")


class Coupling:
    """dustmap's (p_stick, p_frag) of every bin pair of a fixed mass grid.

    Parameters
    ----------
    m : (Nm,) array_like
        The mass grid [g], strictly increasing (DustPy's ``sim.grid.m``).
    params : Params, optional
        dustmap parameter set; default Güttler et al. (2010) Table 2.
    r_m : float, optional
        Critical mass ratio; default ``grid_r_m(params.r_m)``, ``params.r_m * (1 + R_M_TOLERANCE)`` (D24).
    erosion : (Nm, Nm) bool array_like, optional
        True at [j, i] (j < i) where DustPy's frag channel is erosion rather
        than full fragmentation.  Default: dustmap's different-sized pairs,
        m_i > r_m m_j, which is DustPy's split when ``erosionMassRatio`` = r_m.
    excavated_mass : float
        DustPy's ``excavatedMass`` X (default 1, DustPy's default).
    weighting : {"mass", "event"}
        The mapping of :mod:`dustmap.dustpy.mapping` (docs/dustpy.md).
    b1_breakup : {"bounce", "frag"}
        Where B1's breakup part goes (default: it bounces with the rest of B1).
    domain : {"warn", "refuse", "ignore"}
        When an active pair has a mass outside 1e-12 .. 1e2 g (dustmap then
        extrapolates its laws): a :class:`CouplingWarning` once, a
        ValueError, or nothing.
    prepared : bool
        Prepare the pairs with :class:`dustmap.Pairs` (worth it from about a
        dozen calls on: docs/grid-codes.md); False classifies from scratch
        every call (what a single :func:`probabilities` call does).
    """

    def __init__(self, m, params: Params | None = None, r_m: float | None = None, *, erosion=None,
                 excavated_mass: float = 1.0, weighting: str = "mass", b1_breakup: str = "bounce",
                 domain: str = "warn", prepared: bool = True):
        _check_choice("weighting", weighting, WEIGHTINGS)
        _check_choice("b1_breakup", b1_breakup, B1_BREAKUP)
        _check_choice("domain", domain, DOMAIN_POLICIES)
        m = np.asarray(m, dtype=float)
        if m.ndim != 1 or m.size < 1 or not np.all(np.isfinite(m)) or not np.all(m > 0) or np.any(np.diff(m) <= 0):
            raise ValueError("m must be a 1-D grid of finite, positive, strictly increasing masses [g]")
        X = float(excavated_mass)
        if not (np.isfinite(X) and X >= 0):
            raise ValueError(f"excavated_mass must be a finite number >= 0, got {excavated_mass!r}")
        self.params = load_params() if params is None else params
        self.r_m = grid_r_m(self.params.r_m) if r_m is None else float(r_m)
        self.m, self.excavated_mass = m, X
        self.weighting, self.b1_breakup, self.domain, self.prepared = weighting, b1_breakup, domain, prepared
        self._ju, self._iu = np.triu_indices(m.size)
        self.erosion = self._erosion(erosion)
        outside = (m < MODEL_MASS_RANGE[0]) | (m > MODEL_MASS_RANGE[1])
        self._outside_mass = outside[self._ju] | outside[self._iu]
        self.stats = CouplingStats()
        self._pairs = self._out = self._fill = None
        self._warned = False

    def _erosion(self, erosion) -> np.ndarray:
        """DustPy's erosion pairs on the upper triangle (1-D over the pairs)."""
        m, ju, iu = self.m, self._ju, self._iu
        if erosion is None:
            return m[iu] > self.r_m * m[ju]
        e = np.asarray(erosion, dtype=bool)
        if e.shape != (m.size, m.size):
            raise ValueError(f"erosion must have shape (Nm, Nm) = {(m.size, m.size)}, got {e.shape}")
        return e[ju, iu] & (iu > ju)

    def __getstate__(self):  # DustPy's dumps (dill) need not carry the prepared pairs
        state = self.__dict__.copy()
        state["_pairs"] = state["_out"] = state["_fill"] = None
        return state

    def __call__(self, fill, vrel, active=None, *, first_cell: int = 0):
        """p_stick, p_frag of every pair of every cell, (Nr, Nm, Nm) each.

        Parameters
        ----------
        fill : (Nr, Nm) array_like
            Volume filling factors in (0, 1] (DustPy's ``sim.dust.fill``).
        vrel : (Nr, Nm, Nm) array_like
            Relative velocities [cm/s] (``sim.dust.v.rel.tot``).
        active : (Nr, Nm, Nm) bool array_like, optional
            Pairs that collide (DustPy: ``kernel > 0``); the others get 0, 0
            and their velocities are not looked at.  Default: all pairs.
        first_cell : int
            The index of the first cell given, for error messages (a simulation's interior starts at 1).

        Raises
        ------
        ValueError
            An active pair with a non-finite or negative velocity (v = 0 is
            the v -> 0 limit, hit-and-stick: p_stick = 1, as DustPy's own
            p_frag(0) = 0), or with a mass outside the model's domain under
            ``domain="refuse"``.
        """
        t0 = time.perf_counter()
        fill, v, act = self._inputs(fill, vrel, active, first_cell)
        go = self._check_velocities(v, act, first_cell)
        self._check_domain(act)
        p_stick = np.where(act & (v == 0), 1.0, 0.0)
        p_frag = np.zeros(v.shape)
        idx = np.flatnonzero(go)
        if idx.size:
            pairs = self._pairs_for(fill)
            c = pairs.classify(np.where(go, np.clip(v, *VELOCITY_LIMITS), 1.0), out=self._out)
            p_stick.flat[idx], p_frag.flat[idx] = self._weights(c, idx)
        st = self.stats
        st.calls += 1
        st.pairs += idx.size
        vlo, vhi = MODEL_VELOCITY_RANGE
        st.outside_velocity = int((go & ((v < vlo) | (v > vhi))).sum())
        st.outside_mass = int((act & self._outside_mass).sum())
        st.seconds += time.perf_counter() - t0
        return self._mirror(p_stick), self._mirror(p_frag)

    # ------------------------------------------------------------------
    def _inputs(self, fill, vrel, active, first_cell: int = 0):
        nm = self.m.size
        fill, vrel = (_real(x, name) for x, name in ((fill, "fill"), (vrel, "vrel")))
        if fill.ndim != 2 or fill.shape[1] != nm:
            raise ValueError(f"fill must have shape (Nr, Nm) with Nm = {nm}, got {fill.shape}")
        bad = ~((fill > 0) & (fill <= 1))  # NaN too
        if bad.any():
            r, k = np.unravel_index(int(np.flatnonzero(bad)[0]), fill.shape)
            raise ValueError(f"filling factor {float(fill[r, k])!r} of mass bin {int(k)} in cell {int(r) + first_cell} "
                             "must lie in (0, 1]")
        shape = (fill.shape[0], nm, nm)
        if vrel.shape != shape:
            raise ValueError(f"vrel must have shape (Nr, Nm, Nm) = {shape}, got {vrel.shape}")
        v = vrel[:, self._ju, self._iu]
        if active is None:
            act = np.ones(v.shape, dtype=bool)
        else:
            active = np.asarray(active, dtype=bool)
            if active.shape != shape:
                raise ValueError(f"active must have shape (Nr, Nm, Nm) = {shape}, got {active.shape}")
            act = active[:, self._ju, self._iu]
        return fill, v, act

    def _check_velocities(self, v, act, first_cell: int = 0) -> np.ndarray:
        """The active pairs with v > 0; a ValueError naming the first active pair with a bad velocity."""
        bad = act & ~(v >= 0)  # NaN, -inf, negative
        bad |= act & np.isinf(v)
        if bad.any():
            r, k = np.unravel_index(int(np.flatnonzero(bad)[0]), v.shape)
            raise ValueError(f"relative velocity {float(v[r, k])} cm/s of the colliding pair (j, i) = "
                             f"({int(self._ju[k])}, {int(self._iu[k])}) in cell {int(r) + first_cell} "
                             "must be finite and >= 0")
        return act & (v > 0)

    def _check_domain(self, act) -> None:
        if self.domain == "ignore" or self._warned:
            return
        hit = act & self._outside_mass
        if not hit.any():
            return
        k = np.flatnonzero(hit.any(axis=0))
        mmax = float(self.m[self._iu[k]].max())
        msg = (f"colliding pairs with masses outside the model's domain {MODEL_MASS_RANGE[0]:g} .. "
               f"{MODEL_MASS_RANGE[1]:g} g (up to {mmax:.3g} g): dustmap extrapolates its laws there")
        if self.domain == "refuse":
            raise ValueError(msg + " (domain='refuse')")
        self._warned = True
        warnings.warn(msg + " (domain='refuse' stops, domain='ignore' silences)", CouplingWarning, stacklevel=3)

    def _pairs_for(self, fill):
        """The prepared pairs of these filling factors (prepared again when they changed)."""
        if self._pairs is None or self._fill is None or not np.array_equal(fill, self._fill):
            ju, iu = self._ju, self._iu
            m1, m2 = self.m[ju][None, :], self.m[iu][None, :]
            self._pairs = prepare_pairs(m1, m2, fill[:, ju], fill[:, iu], self.params, self.r_m, self.prepared)
            self._out = self._pairs.empty() if hasattr(self._pairs, "empty") else None
            self._fill = fill.copy()
            self.stats.preparations += 1
        return self._pairs

    def _weights(self, c, idx):
        """(p_stick, p_frag) of the pairs at flat indices ``idx`` of the classification ``c``."""
        keys = ("ctype", "label", "alt_label", "p_label", "mp", "mt", "phip", "phit", "v")
        take = {k: np.ravel(getattr(c, k))[idx] for k in keys}
        lab, alt = take["label"], take["alt_label"]
        ero = np.broadcast_to(self.erosion, c.label.shape).ravel()[idx]
        mass = self.weighting == "mass"
        first, second = (self._products(take, lab), self._products(take, alt)) if mass else (None, None)
        opts = dict(X=self.excavated_mass, weighting=self.weighting, b1_breakup=self.b1_breakup, p_breakup=float(c.p_frag))
        w1 = branch_weights(lab, ero, products=first, **opts)
        w2 = branch_weights(alt, ero, products=second, **opts)
        self.stats.labels = {LABELS[k]: int(n) for k, n in enumerate(np.bincount(lab, minlength=len(LABELS))) if n}
        self.stats.clipped = int(clipped(first, lab, ero, self.excavated_mass).sum()) if mass else 0
        return combine(take["p_label"], alt >= 0, w1, w2)

    def _products(self, take, label) -> BranchProducts:
        """BranchProducts of the outcome branch ``label`` where it is S4, B2, F2 or F3 (the mass weights
        need them), from the model's own products functions; zeros elsewhere."""
        need = needs_products(label)
        n = label.size
        out = BranchProducts(np.zeros(n), np.ones(n, dtype=bool), np.zeros(n))
        if need.any():
            sub = {k: take[k][need] for k in ("ctype", "mp", "mt", "v", "phip", "phit")}
            prod = compute_products(label[need], sub["ctype"], sub["mp"], sub["mt"], sub["v"], sub["phip"],
                                    sub["phit"], self.params)
            got = branch_products(prod, sub["mp"], sub["mt"])
            out.e[need], out.consumed[need], out.frag_fraction[need] = got.e, got.consumed, got.frag_fraction
        return out

    def _mirror(self, x) -> np.ndarray:
        out = np.zeros((x.shape[0], self.m.size, self.m.size))
        out[:, self._ju, self._iu] = x
        out[:, self._iu, self._ju] = x
        return out

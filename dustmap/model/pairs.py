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
    VELOCITY_LIMITS,
    Classification,
    InputError,
    _default_params,
    _raise_bad,
    check_r_m,
    validate_inputs,
)
from .collision_types import TYPES, collision_type, order_bodies
from .outcome import Outcome, outcome_of
from .panels import PanelInputs, evaluate_panel, label_growth
from .params import Params
from .products import breakup_is_target

__all__ = ["Pairs"]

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
        Critical mass ratio, overriding ``params.r_m``.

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
        p = _default_params() if params is None else params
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
        self._groups = []  # (panel, index chunk, PanelInputs holding every velocity-independent quantity)
        for code, panel in enumerate(TYPES):
            idx = np.flatnonzero(ctype == code)
            for s in range(0, idx.size, CHUNK):  # chunks keep each call's temporaries in cache
                i = idx[s : s + CHUNK]
                self._groups.append((panel, i, self._prepare(panel, PanelInputs(mp[i], mt[i], None, phip[i], phit[i], p))))

    @staticmethod
    def _prepare(panel: str, c: PanelInputs) -> PanelInputs:
        """Compute every velocity-independent quantity the panel's rules use, by evaluating them once."""
        probe = c.with_velocity(np.ones(c.mp.shape))
        evaluate_panel(panel, probe)
        for k, x in probe.__dict__.items():
            if k not in c.__dict__ and not getattr(getattr(PanelInputs, k, None), "velocity", False):
                c.__dict__[k] = x
        return c

    def __len__(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    def __repr__(self) -> str:
        return f"Pairs(shape={self.shape}, params={self.params.source!r}, r_m={self.r_m!r})"

    def empty(self) -> Classification:
        """A Classification of this shape to pass as ``out`` (velocity-dependent arrays uninitialized)."""
        fields = {k: np.empty(self.shape, dtype=_V_DTYPES[k]) for k in _V_FIELDS}
        return Classification(p_frag=float(self.params.p_frag_b1), **fields, **self._static)

    def _velocity(self, v) -> np.ndarray:
        try:
            a = np.asarray(v, dtype=np.float64)
        except (TypeError, ValueError):
            raise InputError(f"v must be numeric, got {v!r}") from None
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
        elif not isinstance(out, Classification) or out.mp is not self._static["mp"]:
            raise ValueError("out must be a Classification made by this Pairs object (Pairs.empty() or Pairs.classify())")
        out.v[...] = v
        vflat = out.v.reshape(-1)
        label, alt, prob = (getattr(out, k).reshape(-1) for k in ("label", "alt_label", "p_label"))
        for panel, i, c in self._groups:
            label[i], alt[i], prob[i] = evaluate_panel(panel, c.with_velocity(vflat[i]))
        p = self.params
        for s in range(0, vflat.size, CHUNK):
            e = min(s + CHUNK, vflat.size)
            out.growth.reshape(-1)[s:e] = label_growth(label[s:e], self._ctype[s:e], vflat[s:e], p)
            out.alt_growth.reshape(-1)[s:e] = label_growth(alt[s:e], self._ctype[s:e], vflat[s:e], p)
        return out

    def outcome(self, v) -> Outcome:
        """Classification and products at velocities ``v``: what :func:`dustmap.outcome` returns."""
        return outcome_of(self.classify(v), self.params)

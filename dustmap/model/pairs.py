"""Fixed pairs, changing velocities: :class:`Pairs`, the way to use dustmap inside a grid code.

A coagulation code (DustPy-like) classifies the same mass/filling-factor
pairs at every time step with new velocities.  Everything that does not
depend on the velocity -- projectile/target order, the collision type, the
per-type index sets, every threshold velocity (Eqs. S1_threshold,
S2_threshold, centrifugal, S3_threshold_*), P_stick of pP, the Exp 18
polygon's crossing of each pair's mass line -- is computed once by the
constructor with the very functions :func:`dustmap.classify` uses
(:class:`~dustmap.model.panels.PanelInputs`), as each pair's velocity
breakpoints and the outcome between them
(:class:`~dustmap.model.pairs_table.PairTable`).  Each :meth:`Pairs.classify`
then only compares the new velocities with the breakpoints
(:mod:`dustmap.model.pairs_pass`, or the compiled pass of
:mod:`dustmap.model.kernel_pairs`), so its result is the same, array for
array, as ``dustmap.classify(m1, m2, v, phi1, phi2, params, r_m)`` (tested on
the golden grid, the stability cases, random pairs at random velocities, at
every breakpoint and the floats beside it, in the polygon's guard bands).
See docs/grid-codes.md.
"""

from __future__ import annotations

import numpy as np

from .classify import (
    VELOCITY_LIMITS,
    Classification,
    InputError,
    _default_params,
    _numeric,
    _raise_bad,
    check_r_m,
    classify as classify_collisions,
    kernel_dispatch,
    validate_inputs,
)
from .collision_types import collision_type, order_bodies
from .outcome import Outcome, outcome as outcome_collisions, outcome_of
from .pairs_pass import main_pass
from .pairs_table import OUTPUTS, PairTable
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
    arrays, shared by all results; the others (``label``, ``alt_label``,
    ``p_label``, ``growth``, ``alt_growth`` and a copy of ``v``) are new
    arrays per call, or the arrays of ``out``, which belong to the caller and
    are rewritten by every call that gets them.
    """

    def __init__(self, m1, m2, phi1, phi2, params: Params | None = None, r_m: float | None = None):
        p = _default_params(params)
        if r_m is not None:
            check_r_m(r_m)
        try:
            np.broadcast_shapes(*(np.shape(x) for x in (m1, m2, phi1, phi2)))
        except ValueError:
            shapes = ", ".join(f"{k} {np.shape(x)}" for k, x in zip(("m1", "m2", "phi1", "phi2"), (m1, m2, phi1, phi2)))
            raise InputError(f"m1, m2, phi1, phi2 must broadcast to one shape; got {shapes}") from None
        m1, m2, _, phi1, phi2 = validate_inputs(m1, m2, 1.0, phi1, phi2)
        self.params, self.r_m, self.shape = p, r_m, m1.shape
        mp, mt, phip, phit, first = order_bodies(*(np.ravel(x) for x in (m1, m2, phi1, phi2)))
        ctype = collision_type(mp, mt, phip, phit, p, r_m)
        brk = breakup_is_target(phip, phit, p)
        self._static = {
            k: _readonly(np.reshape(x, self.shape))
            for k, x in (("ctype", ctype), ("mp", mp), ("mt", mt), ("phip", phip), ("phit", phit), ("first_is_projectile", first), ("breakup_is_target", brk))
        }
        self._table = PairTable(mp, mt, phip, phit, ctype, p)

    def __len__(self) -> int:
        return int(np.prod(self.shape, dtype=np.int64))

    def __repr__(self) -> str:
        return f"Pairs(shape={self.shape}, params={self.params.source!r}, r_m={self.r_m!r})"

    def empty(self) -> Classification:
        """A Classification of this shape to pass as ``out`` (velocity-dependent arrays uninitialized)."""
        fields = {k: np.empty(self.shape, dtype=_V_DTYPES[k]) for k in _V_FIELDS}
        return Classification(p_frag=float(self.params.p_frag_b1), **fields, **self._static)

    def _velocity(self, v) -> np.ndarray:
        """``v`` as float64 (refused as by classify), of a shape that broadcasts to :attr:`shape`."""
        a = _numeric("v", v)  # as classify: booleans, strings, dates, objects are refused
        try:
            ok = np.broadcast_shapes(a.shape, self.shape) == self.shape
        except ValueError:
            ok = False
        if not ok:
            raise InputError(f"v of shape {a.shape} does not broadcast to the pairs' shape {self.shape}")
        return a

    def classify(self, v, out: Classification | None = None) -> Classification:
        """Classify every pair at velocities ``v`` [cm/s] (broadcastable to :attr:`shape`).

        Returns what ``dustmap.classify(m1, m2, v, phi1, phi2, params, r_m)``
        returns.  ``out``: a Classification from :meth:`empty` or an earlier
        call of this object; its velocity-dependent arrays (``label``,
        ``alt_label``, ``p_label``, ``growth``, ``alt_growth``, ``v``) are
        overwritten and it is returned, so a time loop allocates no result
        arrays.  Those arrays then belong to the caller and change with every
        call that gets them as ``out``; without ``out`` each call returns new
        ones.  If the call raises, their contents are unspecified.

        Raises
        ------
        InputError
            For non-finite, non-positive or out-of-range velocities, or a shape
            that does not broadcast to :attr:`shape`.
        """
        a = self._velocity(v)
        if self.shape == () and out is None:  # one pair: dustmap.classify's scalar path, numpy scalars as it gives
            return classify_collisions(*self._one(a), self.params, self.r_m)
        if out is None:
            out = self.empty()
        else:
            self._check_out(out)
        vout = out.v.reshape(-1)
        if a.shape == self.shape and a.flags.c_contiguous:
            src = a.reshape(-1)  # copied chunk by chunk, checked in cache
        else:  # a scalar or a smaller array: checked before it is broadcast
            if a.size and not (VELOCITY_LIMITS[0] <= a.min() and a.max() <= VELOCITY_LIMITS[1]):
                _raise_bad("v", np.broadcast_to(a, self.shape), False)
            np.copyto(out.v, a)
            src = None
        if not self._run(src, vout, [getattr(out, k).reshape(-1) for k in OUTPUTS], out.p_label.reshape(-1)):
            _raise_bad("v", np.broadcast_to(a, self.shape), False)
        return out

    def _run(self, v, vout, outs, prob) -> bool:
        """Fill the flat outputs with the compiled pass or the numpy pass; False for a bad velocity."""
        t = self._table
        t.work += t.n
        kernel = kernel_dispatch()
        if kernel.wanted(t.work, cold=kernel.PAIRS_COLD_MIN, warm=0):  # the compiled pass (dustmap[fast])
            from .kernel_pairs import classify_pairs

            return classify_pairs(t, v, vout, outs, prob)
        return main_pass(t, v, vout, outs, prob)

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
        if self.shape == ():
            return outcome_collisions(*self._one(self._velocity(v)), self.params, self.r_m)
        return outcome_of(self.classify(v), self.params)

    def _one(self, v: np.ndarray) -> tuple[float, ...]:
        """``(m1, m2, v, phi1, phi2)`` of the one pair of a Pairs of shape ``()`` as Python floats, in the
        caller's order (undoing :func:`~dustmap.model.collision_types.order_bodies`)."""
        s = self._static
        mp, mt, fp, ft = (float(s[k]) for k in ("mp", "mt", "phip", "phit"))
        if bool(s["first_is_projectile"]):
            return mp, mt, float(v), fp, ft
        return mt, mp, float(v), ft, fp



"""Issue 9, model side: single collisions against the oracle, default parameters, prepared pairs.

* ``run_single``: ``dustmap.classify`` / ``dustmap.outcome`` called with Python
  floats, one collision per call (the scalar path), against ``tests/oracle.py``
  on the same collisions, interleaved in one run; and ``classify`` without
  ``params`` against with it.
* ``run_pairs``: :class:`dustmap.Pairs` re-classifying 1e6 prepared pairs
  against a full ``classify`` of the same collisions, and the DustPy-shaped
  case (57k pairs, new velocities each step) in ns per pair per step.
* The compiled kernel is measured by benchmarks/bench_kernel.py.
"""

from __future__ import annotations

import math
import time

import numpy as np

import dustmap

from benchmarks.context import Context

__all__ = ["run_single", "run_pairs", "interleaved"]


def interleaved(fns: dict, rounds: int, inner: int) -> dict:
    """Best time per call of each function, the functions taking turns ``rounds`` times (noise hits all alike)."""
    best = dict.fromkeys(fns, math.inf)
    for _ in range(rounds):
        for name, fn in fns.items():
            t0 = time.perf_counter()
            fn()
            best[name] = min(best[name], (time.perf_counter() - t0) / inner)
    return best


def run_single(ctx: Context) -> dict:
    """Scalar path vs oracle (classify, outcome) and default vs explicit parameters, per collision."""
    from oracle import oracle_classify

    p, pd = ctx.params, ctx.params.as_dict()
    k = 2_000 if ctx.quick else 20_000
    rows = list(zip(*(x[:k].tolist() for x in ctx.sample)))
    classify, outcome, draw = dustmap.classify, dustmap.outcome, dustmap.draw

    def oracle():
        for r in rows:
            oracle_classify(*r, pd)

    def cls():
        for r in rows:
            classify(*r, p)

    def cls_default():
        for r in rows:
            classify(*r)

    def out():
        for r in rows:
            outcome(*r, p)

    us = np.random.default_rng(1).random(k).tolist()

    def out_drawn():  # a Monte Carlo step: the outcome, one branch drawn, its products read
        for r, u in zip(rows, us):
            d = draw(outcome(*r, p), u)
            d.products.mass, d.products.frag_mass

    def out_all():  # every branch's products read
        for r in rows:
            o = outcome(*r, p)
            o.primary.mass, o.alternative.mass, o.breakup.mass

    cls(), out(), out_drawn(), out_all()  # warm-up
    t = interleaved({"oracle": oracle, "classify": cls, "classify_default": cls_default, "outcome": out,
                     "outcome_drawn": out_drawn, "outcome_all_read": out_all}, 3 if ctx.quick else 7, k)
    res = {
        "n": k,
        "per_call_s": t,
        "classify_vs_oracle": t["classify"] / t["oracle"],
        "outcome_vs_oracle": t["outcome"] / t["oracle"],
        "outcome_drawn_vs_oracle": t["outcome_drawn"] / t["oracle"],
        "outcome_all_read_vs_oracle": t["outcome_all_read"] / t["oracle"],
        "default_vs_explicit": t["classify_default"] / t["classify"],
        "scalar_per_second": 1.0 / t["classify"],
        "what": "one collision per call with Python floats (the scalar path), the first collisions of the sample, "
        "the four loops taking turns, best of several rounds",
    }
    ctx.log(
        f"single calls: oracle {t['oracle'] * 1e6:.2f} us, classify {t['classify'] * 1e6:.2f} us "
        f"({res['classify_vs_oracle']:.2f}x), outcome {t['outcome'] * 1e6:.2f} us ({res['outcome_vs_oracle']:.2f}x), "
        f"default params {res['default_vs_explicit']:.2f}x; outcome + draw + the drawn products read "
        f"{res['outcome_drawn_vs_oracle']:.2f}x, outcome + all three branches read {res['outcome_all_read_vs_oracle']:.2f}x"
    )
    return res


def run_pairs(ctx: Context) -> dict:
    """Pairs.classify on prepared pairs against a full classify of the same collisions."""
    p = ctx.params
    n = 100_000 if ctx.quick else 1_000_000
    m1, m2, v, f1, f2 = (x[:n] for x in ctx.sample)
    t0 = time.perf_counter()
    pairs = dustmap.Pairs(m1, m2, f1, f2, p)
    t_prep = time.perf_counter() - t0
    out = pairs.empty()
    rng = np.random.default_rng(0)
    vs = [v, v * 10 ** rng.uniform(-0.3, 0.3, n)]
    pairs.classify(v, out=out), dustmap.classify(m1, m2, v, f1, f2, p)
    t = interleaved({"classify": lambda: dustmap.classify(m1, m2, vs[1], f1, f2, p), "pairs": lambda: pairs.classify(vs[1], out=out)}, 3 if ctx.quick else 7, n)
    # DustPy-shaped: 57600 pairs (a 240 x 240 mass grid), new velocities each step
    nm = 240
    mg = np.logspace(-12, 2, nm)
    dm1, dm2 = (x.ravel() for x in np.meshgrid(mg, mg, indexing="ij"))
    dphi1 = np.where(dm1 < 1e-6, 0.64, 0.15)
    dphi2 = np.where(dm2 < 1e-6, 0.64, 0.15)
    dpairs = dustmap.Pairs(dm1, dm2, dphi1, dphi2, p)
    dout = dpairs.empty()
    dv = 10 ** rng.uniform(-2, 3, dm1.size)
    steps = 20 if ctx.quick else 200
    t_d = interleaved({"dustpy": lambda: [dpairs.classify(dv, out=dout) for _ in range(steps)],
                       "dustpy_classify": lambda: [dustmap.classify(dm1, dm2, dv, dphi1, dphi2, p) for _ in range(steps)]},
                      3, steps * dm1.size)  # fmt: skip
    res = {
        "n": n,
        "prepare_s": t_prep,
        "per_pair_s": t,
        "ratio": t["pairs"] / t["classify"],
        "breakpoints_max": int(pairs._table.k),
        "polygon_pairs": int(0 if pairs._table.polygon is None else pairs._table.polygon.f.size),
        "dustpy": {"pairs": int(dm1.size), "steps": steps, "ns_per_pair_step": t_d["dustpy"] * 1e9,
                   "classify_ns_per_pair_step": t_d["dustpy_classify"] * 1e9, "ratio": t_d["dustpy"] / t_d["dustpy_classify"]},
    }  # fmt: skip
    ctx.log(
        f"pairs: prepare {t_prep:.2f} s for {n:.0e}; classify {t['classify'] * 1e9:.1f} ns/pair, Pairs.classify "
        f"{t['pairs'] * 1e9:.1f} ns/pair -> {res['ratio']:.3f}x; DustPy-shaped {res['dustpy']['ns_per_pair_step']:.1f} ns "
        f"per pair and step (full classify {res['dustpy']['classify_ns_per_pair_step']:.1f})"
    )
    return res

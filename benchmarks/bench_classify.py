"""Classification throughput on a large batch, and the vectorized path against the scalar oracle."""

from __future__ import annotations

import numpy as np

import dustmap

from benchmarks.common import best_of, make_sample
from benchmarks.context import Context

__all__ = ["run_classify", "run_oracle"]


def run_classify(ctx: Context) -> dict:
    """``dustmap.classify`` on the whole sample (best of ``classify_repeats``), and its type/label mix."""
    p, sample = ctx.params, ctx.sample
    n = sample[0].size
    c = dustmap.classify(*sample, p)  # warm-up, and the type/label mix
    types = np.bincount(c.ctype, minlength=len(dustmap.TYPES)) / n
    labels = np.bincount(c.label, minlength=len(dustmap.LABELS)) / n
    del c
    t_cls, ts = best_of(lambda: dustmap.classify(*sample, p), ctx.cfg["classify_repeats"])
    ctx.log(f"classify: {n:.0e} in {t_cls:.3f} s = {n / t_cls / 1e6:.2f} M/s (best of {len(ts)})")
    return {
        "n": n,
        "best_s": t_cls,
        "times_s": ts,
        "per_second": n / t_cls,
        "type_mix": {name: float(types[i]) for i, name in enumerate(dustmap.TYPES)},
        "label_mix": {name: float(labels[i]) for i, name in enumerate(dustmap.LABELS)},
        "sample": make_sample.__doc__.split("\n\n")[1].strip().replace("\n    ", " "),
    }


def _agreement(sub, cols, pd, p) -> float:
    """Share of the subsample where the oracle and dustmap agree on type and outcome labels (not timed)."""
    from oracle import oracle_classify

    k = sub[0].size
    cs = dustmap.classify(*sub, p)
    names = cs.type_names
    agree = 0
    for i in range(k):
        t_name, outs = oracle_classify(cols[0][i], cols[1][i], cols[2][i], cols[3][i], cols[4][i], pd)
        if t_name == names[i] and {o["label"] for o in cs.outcomes(i)} == {lab for lab, _ in outs}:
            agree += 1
    return agree / k


def run_oracle(ctx: Context) -> dict:
    """The scalar oracle (tests/oracle.py) on the head of the sample, against the vectorized per-collision time."""
    from oracle import oracle_classify

    p = ctx.params
    k = ctx.cfg["n_oracle"]
    sub = [x[:k] for x in ctx.sample]  # the sample is i.i.d.: its head is a random subsample
    cols = [x.tolist() for x in sub]
    pd = p.as_dict()

    def oracle_all():
        for i in range(k):
            oracle_classify(cols[0][i], cols[1][i], cols[2][i], cols[3][i], cols[4][i], pd)

    t_or, _ = best_of(oracle_all, 3)
    t_sub, _ = best_of(lambda: dustmap.classify(*sub, p), 5)
    cl = ctx.results["classify"]
    per_or, per_vec = t_or / k, cl["best_s"] / cl["n"]
    agree = _agreement(sub, cols, pd, p)
    ctx.log(f"oracle: {per_or * 1e6:.2f} us/collision; vectorized {per_vec * 1e9:.1f} ns -> ratio {per_or / per_vec:.1f}x; agreement {agree:.4f}")
    return {
        "n": k,
        "best_s": t_or,
        "per_collision_s": per_or,
        "per_second": 1.0 / per_or,
        "vectorized_per_collision_s": per_vec,
        "ratio": per_or / per_vec,
        "ratio_at_oracle_batch": per_or / (t_sub / k),
        "agreement": agree,
    }

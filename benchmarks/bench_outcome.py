"""Outcome (classification plus the products of every branch) throughput."""

from __future__ import annotations

import dustmap

from benchmarks.common import best_of
from benchmarks.context import Context

__all__ = ["run"]


def run(ctx: Context) -> dict:
    """``dustmap.outcome`` on the first ``n_outcome`` collisions of the sample, best of 3."""
    no = ctx.cfg["n_outcome"]
    osample = [x[:no] for x in ctx.sample]
    dustmap.outcome(*osample, ctx.params)
    t_out, ts_out = best_of(lambda: dustmap.outcome(*osample, ctx.params), 3)
    ctx.log(f"outcome: {no:.0e} in {t_out:.3f} s = {no / t_out / 1e6:.2f} M/s")
    return {"n": no, "best_s": t_out, "times_s": ts_out, "per_second": no / t_out}

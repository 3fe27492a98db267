"""Throughput against batch size: where the per-call overhead stops dominating."""

from __future__ import annotations

import math
import time

import dustmap

from benchmarks.context import Context

__all__ = ["throughput_vs_batch", "run"]


def throughput_vs_batch(sample, params, sizes, fn, min_time: float = 0.25, best_of: int = 3) -> list[dict]:
    """Collisions per second of ``fn(m1, m2, v, phi1, phi2, params)`` against batch size.

    For each size the batch is the first ``n`` collisions of ``sample``; calls
    are repeated until ``min_time`` has passed, the best of ``best_of`` such
    groups is kept.
    """
    m1, m2, v, f1, f2 = sample
    out = []
    for n in sizes:
        args = (m1[:n], m2[:n], v[:n], f1[:n], f2[:n])
        fn(*args, params)
        best = math.inf
        for _ in range(best_of):
            k = 0
            t0 = time.perf_counter()
            while True:
                fn(*args, params)
                k += 1
                dt = time.perf_counter() - t0
                if dt >= min_time or (n >= 1_000_000 and k >= 1):
                    break
            best = min(best, dt / k)
        out.append({"batch": int(n), "seconds_per_call": best, "per_second": n / best})
    return out


def run(ctx: Context) -> dict:
    """``classify`` and ``outcome`` throughput at every batch size of ``cfg["batch_sizes"]``."""
    p, cfg = ctx.params, ctx.cfg
    sizes = [b for b in cfg["batch_sizes"] if b <= ctx.sample[0].size]
    opts = {"min_time": 0.02 if ctx.quick else 0.25, "best_of": 1 if ctx.quick else 3}
    thr_c = throughput_vs_batch(ctx.sample, p, sizes, dustmap.classify, **opts)
    thr_o = throughput_vs_batch(ctx.sample, p, [b for b in sizes if b <= cfg["outcome_batch_max"]], dustmap.outcome, **opts)
    peak = max(r["per_second"] for r in thr_c)
    res = {
        "classify": thr_c,
        "outcome": thr_o,
        "oracle_per_second": ctx.results["oracle"]["per_second"],
        "scalar_per_second": ctx.results.get("single", {}).get("scalar_per_second"),
        "peak_per_second": peak,
        "peak_batch": max(thr_c, key=lambda r: r["per_second"])["batch"],
        "overhead_per_call_s": thr_c[0]["seconds_per_call"],
        "half_peak_batch": thr_c[0]["seconds_per_call"] * peak,
        "note": "half_peak_batch = (time of a 1-collision call) x (peak throughput): the batch size at which the fixed per-call cost equals the per-collision work",
    }
    ctx.log(
        f"batch scaling: peak {peak / 1e6:.2f} M/s at {res['peak_batch']}; per-call overhead "
        f"{res['overhead_per_call_s'] * 1e6:.0f} us -> half of peak at ~{res['half_peak_batch']:.0f} collisions"
    )
    return res

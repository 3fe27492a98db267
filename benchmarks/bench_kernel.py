"""The optional compiled kernel (numba, ``dustmap[fast]``) against classify's numpy path.

* speed: ``dustmap.classify`` with ``DUSTMAP_KERNEL=numba`` and ``=numpy`` on
  the same collisions (1e6 and the whole sample, 1e7 in a full run), the two
  taking turns, best of several; throughput against batch size (the chart);
* exactness: every field of the two Classifications compared on the whole
  sample (the tests prove it for every input; this counts mismatches here);
* what the kernel leaves open: collisions finished with numpy's polygon flags
  or P_stick, and those recomputed by the numpy path;
* :class:`dustmap.Pairs` with the compiled pass against its numpy pass and
  a full ``classify`` of the same collisions (1e6 pairs);
* first-use costs, each in a fresh process: ``import numba``, compiling the
  kernel into an empty cache folder, loading it from the cache; and from them
  the batch size at which one batch pays for the first use (``kernel.COLD_MIN``).

Without numba the step reports ``available: False`` and no target is measured.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np

import dustmap
from dustmap.model import kernel

from benchmarks.bench_speed import interleaved
from benchmarks.context import Context

__all__ = ["run", "FIELDS"]

#: The Classification fields compared (arrays).
FIELDS = ("ctype", "label", "alt_label", "p_label", "growth", "alt_growth", "breakup_is_target", "first_is_projectile", "mp", "mt", "phip", "phit", "v")

_CHILD = (
    "import sys, time\n"
    "sys.path.insert(0, {repo!r})\n"
    "import numpy\n"
    "t0 = time.perf_counter()\n"
    "{body}\n"
    "print('SECONDS', time.perf_counter() - t0)\n"
)


def _child_seconds(body: str, cache: str) -> float:
    """Wall time of ``body`` in a fresh Python process (numpy already imported), cache folder ``cache``."""
    from benchmarks.common import REPO

    env = dict(os.environ, DUSTMAP_CACHE_DIR=cache)
    proc = subprocess.run([sys.executable, "-c", _CHILD.format(repo=str(REPO), body=body)], env=env, capture_output=True, text=True, timeout=900)
    if proc.returncode != 0:
        raise RuntimeError(f"kernel child failed: {proc.stderr.strip()[-2000:]}")
    return float(proc.stdout.split("SECONDS")[-1])


def first_use_costs(cache: str, repeats: int) -> dict:
    """Seconds for ``import numba``, a compile into the empty cache folder ``cache`` and loads from it (fresh processes)."""
    compile_s = _child_seconds("from dustmap.model import kernel; kernel.load()", cache)
    load = [_child_seconds("from dustmap.model import kernel; kernel.load()", cache) for _ in range(repeats)]
    imp = [_child_seconds("import numba", cache) for _ in range(repeats)]
    return {"import_numba_s": float(np.median(imp)), "compile_s": compile_s, "cached_load_s": float(np.median(load))}


def _mode(m: str):
    def call(*args):
        os.environ["DUSTMAP_KERNEL"] = m
        try:
            return dustmap.classify(*args)
        finally:
            os.environ["DUSTMAP_KERNEL"] = "numpy"

    return call


def _mismatches(sample, p) -> dict:
    a, b = _mode("numba")(*sample, p), _mode("numpy")(*sample, p)
    return {f: int(np.count_nonzero(getattr(a, f) != getattr(b, f))) for f in FIELDS}


def _speed(sample, p, n: int, rounds: int) -> dict:
    sub = tuple(x[:n] for x in sample)
    numba_, numpy_ = _mode("numba"), _mode("numpy")
    t = interleaved({"numpy": lambda: numpy_(*sub, p), "kernel": lambda: numba_(*sub, p)}, rounds, n)
    return {"n": n, "numpy_ns": t["numpy"] * 1e9, "kernel_ns": t["kernel"] * 1e9, "speedup": t["numpy"] / t["kernel"]}


def _open_shares(sample, p) -> dict:
    from dustmap.model.classify import input_arrays
    from dustmap.model.kernel_batch import run as run_batch

    stats: dict = {}
    run_batch(kernel.load(), input_arrays(*sample), p, None, stats)
    n = sample[0].size
    return {"values": stats.get("values", 0) / n, "numpy": stats.get("numpy", 0) / n}


def _pairs(ctx: Context) -> dict:
    """Pairs.classify(v, out=) with the compiled pass against its numpy pass and a full classify (numpy), 1e6 pairs."""
    p = ctx.params
    n = min(ctx.sample[0].size, 100_000 if ctx.quick else 1_000_000)
    m1, m2, v, f1, f2 = (x[:n] for x in ctx.sample)
    pairs = dustmap.Pairs(m1, m2, f1, f2, p)
    out = pairs.empty()
    w = v * 10 ** np.random.default_rng(0).uniform(-0.3, 0.3, n)

    def pairs_with(m):
        os.environ["DUSTMAP_KERNEL"] = m
        try:
            pairs.classify(w, out=out)
        finally:
            os.environ["DUSTMAP_KERNEL"] = "numpy"

    same = {}
    for m in ("numba", "numpy"):
        pairs_with(m)
        same[m] = [getattr(out, k).copy() for k in ("label", "alt_label", "p_label", "growth", "alt_growth")]
    t = interleaved({"kernel": lambda: pairs_with("numba"), "numpy": lambda: pairs_with("numpy"),
                     "classify": lambda: _mode("numpy")(m1, m2, w, f1, f2, p)}, 3 if ctx.quick else 7, n)  # fmt: skip
    return {
        "n": n, "per_pair_s": t, "ratio": t["kernel"] / t["classify"], "numpy_ratio": t["numpy"] / t["classify"],
        "mismatches": int(sum(np.count_nonzero(a != b) for a, b in zip(same["numba"], same["numpy"]))),
    }  # fmt: skip


def _throughput(ctx: Context) -> list[dict]:
    from benchmarks.bench_scaling import throughput_vs_batch

    sizes = [b for b in ctx.cfg["batch_sizes"] if b <= ctx.sample[0].size]
    return throughput_vs_batch(ctx.sample, ctx.params, sizes, _mode("numba"), min_time=0.02 if ctx.quick else 0.25, best_of=1 if ctx.quick else 3)


def run(ctx: Context) -> dict:
    """Kernel against numpy: speed at 1e6 and the whole sample, exactness, open shares, first-use costs."""
    if not kernel.available():
        ctx.log("kernel: numba is not installed, skipped")
        return {"available": False}
    p, sample = ctx.params, ctx.sample
    cache = tempfile.mkdtemp(prefix="dustmap-bench-kernel-")
    try:
        costs = first_use_costs(cache, 1 if ctx.quick else 5)
        os.environ["DUSTMAP_CACHE_DIR"] = cache
        kernel.load()  # from the cache the children filled
    finally:
        os.environ.pop("DUSTMAP_CACHE_DIR", None)
        shutil.rmtree(cache, ignore_errors=True)
    n_all = sample[0].size
    rounds = 2 if ctx.quick else 5
    speed = [_speed(sample, p, min(n_all, 1_000_000), rounds)] + ([_speed(sample, p, n_all, rounds)] if n_all > 1_000_000 else [])
    big = speed[-1]
    saved = (big["numpy_ns"] - big["kernel_ns"]) * 1e-9  # seconds per collision
    first_use = costs["cached_load_s"]
    res = {
        "available": True,
        "numba": __import__("numba").__version__,
        "speed": speed,
        "speedup_large": big["speedup"],
        "n_large": big["n"],
        "mismatches": _mismatches(sample, p),
        "open_share": _open_shares(sample, p),
        "first_use": costs,
        "break_even_batch": first_use / saved if saved > 0 else None,
        "cold_min": kernel.COLD_MIN,
        "warm_min": kernel.WARM_MIN,
        "throughput": _throughput(ctx),
        "pairs": _pairs(ctx),
    }
    ctx.log(
        "kernel: " + ", ".join(f"{s['n']:.0e}: numpy {s['numpy_ns']:.1f} ns, kernel {s['kernel_ns']:.1f} ns -> {s['speedup']:.2f}x" for s in speed)
        + f"; mismatches {sum(res['mismatches'].values())}; first use: import numba {costs['import_numba_s']:.2f} s, compile "
        f"{costs['compile_s']:.1f} s, cached load {costs['cached_load_s']:.2f} s; Pairs.classify {res['pairs']['ratio']:.3f}x of classify "
        f"(numpy pass {res['pairs']['numpy_ratio']:.3f}x)"
    )
    return res

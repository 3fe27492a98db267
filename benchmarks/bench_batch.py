"""CLI batch files against the library: ``dustmap classify --input big.npz --output out.<fmt>`` per output format.

Each format's time is the in-process command (start-up excluded: the
command's ``main`` is called with ``standalone_mode=False``) on the same rows
as one library ``classify`` call; the ratio is library time / command time
(1 = as fast as the library).  Input: an ``.npz`` of the benchmark sample.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
import time
from pathlib import Path

import numpy as np

import dustmap

from benchmarks.context import Context

__all__ = ["FORMATS", "run"]

#: name -> (output suffix, extra options)
FORMATS = {
    "npz": (".npz", []),
    "csv": (".csv", []),
    "csv --no-echo": (".csv", ["--no-echo"]),
    "jsonl": (".jsonl", []),
    "jsonl --no-echo": (".jsonl", ["--no-echo"]),
}


def _cli(args) -> float:
    from dustmap.cli import main

    t0 = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        main(args, prog_name="dustmap", standalone_mode=False)
    return time.perf_counter() - t0


def run(ctx: Context) -> dict:
    """Library classify vs the command per format on ``n_batch`` rows (best of ``batch_repeats``)."""
    n = ctx.cfg["n_batch"]
    rows = [x[:n] for x in ctx.sample]
    reps = ctx.cfg["batch_repeats"]
    with tempfile.TemporaryDirectory(prefix="dustmap-batch-") as d:
        src = Path(d) / "in.npz"
        np.savez(src, **dict(zip(("m1", "m2", "v", "phi1", "phi2"), rows)))
        dustmap.classify(*rows, ctx.params)
        # warm-up of the command too (its modules imported once, as the library's are before it is timed)
        small = Path(d) / "small.npz"
        np.savez(small, **dict(zip(("m1", "m2", "v", "phi1", "phi2"), [x[:1000] for x in rows])))
        for suffix in (".npz", ".csv", ".jsonl"):
            _cli(["classify", "--input", str(small), "-o", os.path.join(d, "warm" + suffix), "-q"])
        _cli(["outcome", "--input", str(small), "-o", os.path.join(d, "warm.npz"), "-q"])
        lib = min(_timed(lambda: dustmap.classify(*rows, ctx.params)) for _ in range(reps))
        out = {"n": n, "library_s": lib, "formats": {}}
        for name, (suffix, extra) in FORMATS.items():
            target = os.path.join(d, "out" + suffix)
            times = [_cli(["classify", "--input", str(src), "-o", target, "-q", *extra]) for _ in range(reps)]
            size = os.path.getsize(target)
            out["formats"][name] = {"seconds": min(times), "ratio": lib / min(times), "bytes_per_row": size / n}
            ctx.log(f"batch {name}: {min(times):.2f} s for {n:.0e} rows = {lib / min(times):.3f} x the library, {size / n:.0f} B/row")
        t_out = min(_cli(["outcome", "--input", str(src), "-o", os.path.join(d, "o.npz"), "-q"]) for _ in range(reps))
        t_lib_out = min(_timed(lambda: dustmap.outcome(*rows, ctx.params)) for _ in range(reps))
        out["outcome_npz"] = {"seconds": t_out, "library_outcome_s": t_lib_out, "ratio": t_lib_out / t_out}
        ctx.log(f"batch outcome npz: {t_out:.2f} s = {t_lib_out / t_out:.3f} x library outcome")
    return out


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0

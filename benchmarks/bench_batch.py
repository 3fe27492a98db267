"""CLI batch files against the library: ``dustmap classify --input big.npz --output out.<fmt>`` per output format.

Each format's time is the in-process command (start-up excluded: the
command's ``main`` is called with ``standalone_mode=False``) on the same rows
as one library ``classify`` call; the ratio is library time / command time
(1 = as fast as the library).  Input: an ``.npz`` of the benchmark sample.
Each run writes a new file (the previous run's output is deleted, untimed:
on this machine's ext4 with ``discard`` replacing a large file costs its
unlink).  Per format the **write floor** is also measured: the same bytes,
already in memory, written to a new file in the same folder and renamed
(best of the same repeats), the I/O alone without any formatting; the
ratio a format could reach at most is library time / write floor.

Each command's user and system CPU time (``getrusage``) is recorded with
its wall time: the system time is the kernel's share, page faults of new
memory and the page-cache copies of the write.  :func:`page_cost` measures
what the first touch of a page costs on this machine, for pages freed just
before and for pages freed a few seconds earlier (on a VM with free page
reporting, the virtio-balloon ``REPORTING`` feature, the guest hands pages
free for ~2 s back to the host, and touching them again is a fault in the
host as well): it is why a command that runs for more than ~2 s pays several
times the warm write floor for its output (docs/performance.md).
"""

from __future__ import annotations

import contextlib
import io
import os
import resource
import tempfile
import time
from pathlib import Path

import numpy as np

import dustmap

from benchmarks.context import Context

__all__ = ["FORMATS", "run", "page_cost"]

#: name -> (output suffix, extra options)
FORMATS = {
    "npz": (".npz", []),
    "csv": (".csv", []),
    "csv --no-echo": (".csv", ["--no-echo"]),
    "jsonl": (".jsonl", []),
    "jsonl --no-echo": (".jsonl", ["--no-echo"]),
}


def _cli(args) -> tuple[float, float, float]:
    """Wall, user and system seconds of one in-process command."""
    from dustmap.cli import main

    r0 = resource.getrusage(resource.RUSAGE_SELF)
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        main(args, prog_name="dustmap", standalone_mode=False)
    t = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_SELF)
    return t, r1.ru_utime - r0.ru_utime, r1.ru_stime - r0.ru_stime


def run(ctx: Context) -> dict:
    """Library classify vs the command per format on ``n_batch`` rows (best of ``batch_repeats`` each, the
    library's runs interleaved with each format's; ``library_s`` is the best of all of them)."""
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
        out = {"n": n, "library_s": float("inf"), "formats": {}}
        for name, (suffix, extra) in FORMATS.items():
            target = os.path.join(d, "out" + suffix)
            lib, (t, user, system) = _turns(lambda: dustmap.classify(*rows, ctx.params),
                                            ["classify", "--input", str(src), "-o", target, "-q", *extra], target, reps)
            out["library_s"] = min(out["library_s"], lib)
            size = os.path.getsize(target)
            floor = _write_floor(target, reps)
            out["formats"][name] = {"seconds": t, "library_s": lib, "ratio": lib / t, "bytes_per_row": size / n,
                                    "user_s": user, "system_s": system, "write_floor_s": floor, "ratio_at_most": lib / floor}
            ctx.log(f"batch {name}: {t:.2f} s for {n:.0e} rows = {lib / t:.3f} x the library, {size / n:.0f} B/row "
                    f"(user {user:.2f} s, system {system:.2f} s); writing those bytes alone {floor:.2f} s (at most {lib / floor:.3f} x)")
            os.unlink(target)
        o_npz = os.path.join(d, "o.npz")
        t_lib_out, (t_out, _, _) = _turns(lambda: dustmap.outcome(*rows, ctx.params),
                                          ["outcome", "--input", str(src), "-o", o_npz, "-q"], o_npz, reps)
        out["outcome_npz"] = {"seconds": t_out, "library_outcome_s": t_lib_out, "ratio": t_lib_out / t_out}
        ctx.log(f"batch outcome npz: {t_out:.2f} s = {t_lib_out / t_out:.3f} x library outcome")
        out["outcome_text"] = {}
        for suffix in (".csv", ".jsonl"):  # informational (no target): one run each, they take seconds
            target = os.path.join(d, "o" + suffix)
            t = _fresh(["outcome", "--input", str(src), "-o", target, "-q"], target, 1)[0][0]
            size = os.path.getsize(target)
            out["outcome_text"][suffix[1:]] = {"seconds": t, "ratio": t_lib_out / t, "bytes_per_row": size / n}
            ctx.log(f"batch outcome {suffix[1:]}: {t:.2f} s = {t_lib_out / t:.3f} x library outcome, {size / n:.0f} B/row")
            os.unlink(target)
        out["pages"] = page_cost(d, ctx.cfg["pages_bytes"], ctx.cfg["pages_idle_s"])
        ctx.log(f"batch pages: writing {out['pages']['bytes'] / 1e6:.0f} MB into pages freed just before "
                f"{out['pages']['warm_ns_per_byte']:.2f} ns/B, into pages freed {out['pages']['idle_s']:g} s before "
                f"{out['pages']['cold_ns_per_byte']:.2f} ns/B")
    return out


def page_cost(folder: str, size: int = 1 << 28, idle: float = 3.0) -> dict:
    """What writing ``size`` new bytes to a file costs right after ``size`` bytes of page cache were freed
    (those pages are reused) and ``idle`` seconds after (best of two each).

    On most machines the two are the same (~0.2-0.3 ns a byte, a memory copy).  On a VM whose balloon
    reports free pages to the host (Linux ``page_reporting``: free blocks are reported after ~2 s), the
    pages freed ``idle`` s before have been given back, and the first touch of each is a host fault."""
    block = os.urandom(min(1 << 22, size))
    path = os.path.join(folder, "pages.bin")

    def write() -> float:
        t0 = time.perf_counter()
        with open(path, "wb") as fh:
            for _ in range(max(1, size // len(block))):
                fh.write(block)
        t = time.perf_counter() - t0
        os.unlink(path)
        return t

    write()
    warm = min(write() for _ in range(2))
    cold = []
    for _ in range(2):
        time.sleep(idle)
        cold.append(write())
    return {"bytes": size, "idle_s": idle, "warm_ns_per_byte": 1e9 * warm / size, "cold_ns_per_byte": 1e9 * min(cold) / size}


def _turns(library, args: list, target: str, reps: int) -> tuple[float, tuple[float, float, float]]:
    """The library call and the command take ``reps`` turns (a drift of the machine hits both): the best
    library time and the best (wall, user, system) of the command."""
    lib, runs = [], []
    for _ in range(reps):
        lib.append(_timed(library))
        runs += _fresh(args, target, 1)
    return min(lib), min(runs)


def _fresh(args: list, target: str, reps: int) -> list:
    """(wall, user, system) seconds of ``reps`` runs of the command, each writing ``target`` anew (the old
    one deleted, untimed)."""
    times = []
    for _ in range(reps):
        with contextlib.suppress(FileNotFoundError):
            os.unlink(target)
        times.append(_cli(args))
    return times


def _write_floor(path: str, reps: int) -> float:
    """Best time to write the bytes of ``path`` (read into memory first) to a new file beside it and rename it."""
    data = Path(path).read_bytes()
    tmp, dst = path + ".floor.tmp", path + ".floor"
    best = float("inf")
    for _ in range(reps):
        t0 = time.perf_counter()
        with open(tmp, "wb") as fh:
            view = memoryview(data)
            for lo in range(0, len(view), 1 << 22):  # 4 MiB writes, as the command writes pieces
                fh.write(view[lo: lo + (1 << 22)])
        os.replace(tmp, dst)
        best = min(best, time.perf_counter() - t0)
        os.unlink(dst)
    return best


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0

"""Peak memory of a chunked batch through the CLI, and of the library with and without caller-side chunks."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import numpy as np

from benchmarks.common import REPO, RSS_CLI, RSS_LIB, child_env, make_sample, run_rss
from benchmarks.context import Context
from dustmap.io.batch import DEFAULT_CHUNK

__all__ = ["run"]


def run(ctx: Context) -> dict:
    """Peak RSS of ``dustmap classify --input in.npz --output out.npz`` on ``n_memory`` collisions, and references."""
    p, nm = ctx.params, ctx.cfg["n_memory"]
    tmp = Path(tempfile.mkdtemp(prefix="dustmap-bench-"))
    try:
        msample = ctx.sample if nm == ctx.sample[0].size else make_sample(nm, r_m=p.r_m, phi_c=p.phi_c)
        inp = tmp / "in.npz"
        np.savez(inp, **dict(zip(("m1", "m2", "v", "phi1", "phi2"), msample)))
        del msample
        env = child_env()
        rss_cli, wall_cli = run_rss(RSS_CLI, ["classify", "--input", str(inp), "--output", str(tmp / "out.npz"), "-q"], env)
        out_size = (tmp / "out.npz").stat().st_size
        in_size = inp.stat().st_size
        (tmp / "out.npz").unlink()
        rss_lib_chunk, _ = run_rss(RSS_LIB.format(repo=str(REPO), n=nm, chunk=100_000), [], env)
        rss_lib_whole, _ = run_rss(RSS_LIB.format(repo=str(REPO), n=nm, chunk=0), [], env)
        rss_idle, _ = run_rss(RSS_CLI, ["classify", "1e-3", "1e-3", "10", "0.15", "0.15", "--format", "json"], env)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    ctx.log(f"memory: CLI batch {nm:.0e}: peak {rss_cli:.0f} MiB ({wall_cli:.1f} s wall); library chunked {rss_lib_chunk:.0f} MiB, whole {rss_lib_whole:.0f} MiB")
    return {
        "n": nm,
        "cli_batch_peak_mib": rss_cli,
        "cli_chunk_rows": DEFAULT_CHUNK,
        "cli_batch_wall_s": wall_cli,
        "cli_batch_per_second": nm / wall_cli,
        "cli_input_mib": in_size / 2**20,
        "cli_output_mib": out_size / 2**20,
        "cli_single_collision_peak_mib": rss_idle,
        "library_chunked_peak_mib": rss_lib_chunk,
        "library_whole_batch_peak_mib": rss_lib_whole,
        "what": (
            "peak RSS (VmHWM of /proc/self/status, read inside the child at exit) of `dustmap classify --input in.npz --output out.npz` "
            f"on {nm:.0e} collisions: the .npz input is read member by member in chunks of {DEFAULT_CHUNK} rows "
            "(dustmap/io/batch.py), each chunk classified and appended to the output columns"
        ),
    }

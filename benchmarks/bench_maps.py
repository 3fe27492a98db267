"""Map timing: one panel at 2000 x 2000, and ``dustmap map --all`` as a fresh process."""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time

from dustmap.maps import PANEL_ORDER, MapSettings, compute_panel

from benchmarks.common import CLI, best_of, child_env
from benchmarks.context import Context

__all__ = ["run_panels", "run_map_all"]


def run_panels(ctx: Context) -> dict:
    """``compute_panel`` of every panel at ``panel_res``, median of ``panel_repeats``."""
    s = MapSettings(resolution=ctx.cfg["panel_res"])
    panels = {}
    for name in PANEL_ORDER:
        compute_panel(name, ctx.params, s)
        _, ts_p = best_of(lambda: compute_panel(name, ctx.params, s), ctx.cfg["panel_repeats"])
        panels[name] = {"median_s": statistics.median(ts_p), "best_s": min(ts_p)}
    slow = max(panels, key=lambda k: panels[k]["median_s"])
    ctx.log("panels 2000: " + ", ".join(f"{k} {v['median_s'] * 1e3:.0f} ms" for k, v in panels.items()))
    return {
        "resolution": ctx.cfg["panel_res"],
        "repeats": ctx.cfg["panel_repeats"],
        "per_panel": panels,
        "slowest": slow,
        "slowest_median_s": panels[slow]["median_s"],
    }


def run_map_all(ctx: Context) -> dict:
    """Wall time of ``dustmap map --all -o all.png`` in a fresh process (after a warm-up run)."""
    with tempfile.TemporaryDirectory(prefix="dustmap-map-") as d:
        argv = [sys.executable, "-c", CLI, "map", "--all", "-o", os.path.join(d, "all.png")]
        if not ctx.quick:
            subprocess.run(argv, env=child_env(), check=True, capture_output=True)  # warm-up (file cache, .pyc)
        walls = []
        for _ in range(ctx.cfg["map_repeats"]):
            t0 = time.perf_counter()
            subprocess.run(argv, env=child_env(), check=True, capture_output=True)
            walls.append(time.perf_counter() - t0)
    ctx.log(f"map --all: {statistics.median(walls):.2f} s wall")
    return {"median_s": statistics.median(walls), "times_s": walls, "command": "dustmap map --all -o all.png (exact geometry, 200 dpi)"}

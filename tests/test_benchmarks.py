"""Smoke test of the benchmark suite: `python benchmarks/run.py --quick --out DIR`.

Checks the structure of results.json (every target has a number and a
verdict), that performance.md and the chart are written, and that the
committed results are not touched.  No timing assertions.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
TARGETS = (
    "classify_throughput",
    "classify_vs_scalar",
    "outcome_throughput",
    "peak_memory_batch",
    "panel_2000",
    "map_all_png",
    "exact_all_panels",
    "exact_boundary_error",
    "startup_ratio",
    "single_classify_vs_oracle",
    "single_outcome_vs_oracle",
    "default_params_overhead",
    "pairs_vs_classify",
)


def test_quick_benchmark(tmp_path):
    committed = [REPO / "benchmarks/results.json", REPO / "docs/performance.md", REPO / "figures/speed_accuracy.png"]
    before = {p: p.stat().st_mtime_ns for p in committed if p.exists()}
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)
    proc = subprocess.run(
        [sys.executable, str(REPO / "benchmarks/run.py"), "--quick", "--out", str(tmp_path)],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "Warning" not in proc.stderr, proc.stderr[-3000:]
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["mode"] == "quick"
    for key in TARGETS:
        t = res["targets"][key]
        assert isinstance(t["value"], (int, float)) and math.isfinite(t["value"]) and t["value"] > 0, key
        assert isinstance(t["target"], (int, float)) and t["target"] > 0, key
        assert t["verdict"] in ("pass", "MISS") and isinstance(t["pass"], bool), key
        assert t["pass"] == (t["verdict"] == "pass"), key
        assert t["margin"] and ("above" in t["margin"] or "below" in t["margin"]), key
        assert t["kind"] in ("min", "max"), key
    try:
        import numba  # noqa: F401
    except ImportError:
        assert res["kernel"] == {"available": False} and "kernel_speedup" not in res["targets"]
    else:  # the compiled kernel: measured, and the same results as the numpy path
        k = res["kernel"]
        assert res["targets"]["kernel_speedup"]["value"] > 0 and res["targets"]["pairs_kernel_vs_classify"]["value"] > 0
        assert sum(k["mismatches"].values()) == 0 and k["pairs"]["mismatches"] == 0
    m = res["machine"]
    for k in ("cpu", "cores", "python", "numpy", "matplotlib", "date"):
        assert m[k], k
    assert abs(sum(res["classify"]["type_mix"].values()) - 1) < 1e-9
    assert min(res["classify"]["type_mix"].values()) > 0.05  # all eight types well represented
    assert res["oracle"]["agreement"] == 1.0
    acc = res["accuracy"]
    for panel in ("pP", "pC"):
        for method in ("raster", "refine"):
            rows = acc["panels"][panel][method]
            assert rows and all(r["seconds"] > 0 and 0 <= r["misclassified"] < 1 for r in rows)
    for panel in ("pP", "pC"):  # the exact geometry on the same reference: exact to the reference's precision
        (ex,) = acc["panels"][panel]["exact"]
        assert ex["seconds"] > 0 and ex["resolution"] is None and ex["n_trapezoids"] > 10
        assert ex["misclassified"] < 1e-9 and ex["err_max_dex"] < 1e-9 and ex["unmatched"] == 0.0
    ex = res["exact"]
    assert ex["all_seconds"] > 0 and ex["all_best_seconds"] <= ex["all_seconds"]
    assert set(ex["panels"]) == {"pP", "pC"} and ex["err_max_dex"] < 1e-9
    assert res["batch_scaling"]["classify"][0]["batch"] == 1
    for name, f in res["batch_formats"]["formats"].items():  # each format's I/O floor, and no leftovers
        assert 0 < f["write_floor_s"] and f["ratio_at_most"] > 0 and f["bytes_per_row"] > 10, name
        assert 0 <= f["system_s"] and 0 < f["user_s"] < 10 * f["seconds"], name  # CPU seconds of the command itself
    pages = res["batch_formats"]["pages"]
    assert pages["bytes"] == 1 << 22 and pages["warm_ns_per_byte"] > 0 and pages["cold_ns_per_byte"] > 0
    md = (tmp_path / "performance.md").read_text()
    assert "| benchmark | measured | target | verdict | margin |" in md
    assert "python benchmarks/run.py" in md
    assert "| exact | (exact) |" in md and "exact geometry of all eight panels" in md
    assert "## CLI batch by format" in md and "| jsonl |" in md  # the section docs/cli.md points to
    assert "(missed). \n" not in md and "(met). \n" not in md  # every target is explained
    png = (tmp_path / "speed_accuracy.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    after = {p: p.stat().st_mtime_ns for p in committed if p.exists()}
    assert before == after  # --out leaves the committed results alone

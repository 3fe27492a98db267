"""dustmap benchmark suite: throughput, memory, map timing, start-up, speed against accuracy.

Run from the repository root::

    python benchmarks/run.py            # full run, a few minutes
    python benchmarks/run.py --quick    # smoke mode (small sizes, seconds)
    python benchmarks/run.py --out DIR  # write results.json, performance.md, speed_accuracy.png into DIR
    python benchmarks/run.py --replot   # redraw the chart and docs from an existing results.json

The full run writes ``benchmarks/results.json`` (numbers, targets, verdicts,
machine), ``docs/performance.md`` (:mod:`benchmarks.report`) and
``figures/speed_accuracy.png`` (:mod:`benchmarks.chart`).  Each benchmark is
its own module (``bench_*.py``, ``startup.py``, ``accuracy.py``,
``profiles.py``) with a ``run(ctx)``-style entry point taking a
:class:`benchmarks.context.Context`; :data:`STEPS` is the order they run in
and :data:`TARGETS` what each is measured against.  The process pins itself
to one core and sets the BLAS/OpenMP thread counts to 1 before numpy is
imported; every ratio is measured within one run, since absolute times on a
shared machine drift.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # before numpy is imported (OPENBLAS_CORETYPE is left alone)
# every benchmark measures classify's numpy path; bench_kernel.py compares the compiled kernel with it
os.environ["DUSTMAP_KERNEL"] = "numpy"
try:
    _CPU = 0 if 0 in os.sched_getaffinity(0) else min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {_CPU})
    _PINNED = f"cpu {_CPU}"
except (AttributeError, OSError):  # pragma: no cover - not Linux
    _PINNED = None

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
sys.path.insert(1, str(REPO / "tests"))  # the scalar oracle

import dustmap  # noqa: E402

from benchmarks import (  # noqa: E402
    accuracy,
    bench_batch,
    bench_classify,
    bench_exact,
    bench_kernel,
    bench_maps,
    bench_memory,
    bench_outcome,
    bench_scaling,
    bench_speed,
    chart,
    common,
    profiles,
    startup,
)
from benchmarks.context import Context  # noqa: E402
from benchmarks.report import fmt, render_markdown  # noqa: E402

common.PINNED = _PINNED

FULL = {
    "n_classify": 10_000_000,
    "n_oracle": 20_000,
    "n_outcome": 1_000_000,
    "n_memory": 10_000_000,
    "panel_res": 2000,
    "panel_repeats": 7,
    "classify_repeats": 5,
    "map_repeats": 3,
    "startup_repeats": 7,
    "batch_sizes": [1, 3, 10, 30, 100, 300, 1000, 3000, 10_000, 30_000, 100_000, 300_000, 1_000_000, 3_000_000, 10_000_000],
    "outcome_batch_max": 1_000_000,
    "n_batch": 1_000_000,
    "batch_repeats": 3,
    "pages_bytes": 1 << 28,
    "pages_idle_s": 3.0,
    "acc": {
        "panels": None,  # all eight
        "raster": (64, 128, 256, 512, 1024, 2048, 4096),
        "base": 64,
        "levels": (0, 1, 2, 3, 4, 5, 6, 7),
        "ref_lines": 16384,
        "ref_scan": 4096,
        "repeats": 5,
    },
}
QUICK = {
    "n_classify": 200_000,
    "n_oracle": 2_000,
    "n_outcome": 50_000,
    "n_memory": 200_000,
    "panel_res": 2000,
    "panel_repeats": 1,
    "classify_repeats": 2,
    "map_repeats": 1,
    "startup_repeats": 1,
    "batch_sizes": [1, 100, 10_000, 200_000],
    "outcome_batch_max": 10_000,
    "n_batch": 50_000,
    "batch_repeats": 1,
    "pages_bytes": 1 << 22,
    "pages_idle_s": 0.2,
    "acc": {
        "panels": ("pP", "pC"),
        "raster": (32, 64, 128),
        "base": 32,
        "levels": (0, 1, 2),
        "ref_lines": 512,
        "ref_scan": 256,
        "repeats": 1,
    },
}


def _accuracy(ctx: Context) -> dict:
    from dustmap.maps import PANEL_ORDER

    a = ctx.cfg["acc"]
    t0 = time.perf_counter()
    res = accuracy.study(
        ctx.params, panels=a["panels"] or PANEL_ORDER, raster=a["raster"], base=a["base"], levels=a["levels"],
        ref_lines=a["ref_lines"], ref_scan=a["ref_scan"], repeats=a["repeats"], log=ctx.log,
    )
    res["seconds"] = time.perf_counter() - t0
    return res


#: (result key, benchmark) in the order they run; later ones may read earlier results (ctx.results).
STEPS = (
    ("classify", bench_classify.run_classify),
    ("oracle", bench_classify.run_oracle),
    ("outcome", bench_outcome.run),
    ("single", bench_speed.run_single),
    ("pairs", bench_speed.run_pairs),
    ("kernel", bench_kernel.run),
    ("memory", bench_memory.run),
    ("batch_formats", bench_batch.run),
    ("panels", bench_maps.run_panels),
    ("map_all", bench_maps.run_map_all),
    ("startup", startup.run),
    ("batch_scaling", bench_scaling.run),
    ("accuracy", _accuracy),
    ("exact", bench_exact.run),
    ("profiles", profiles.run),
    ("numpy_op_ns", lambda ctx: common.numpy_op_costs()),
)

#: target key -> (target, kind, unit, description, value from the results).
TARGETS = {
    "classify_throughput": (10e6, "min", "collisions/s", "batch classification, 1e7 collisions, one core", lambda r: r["classify"]["per_second"]),
    "classify_vs_scalar": (100.0, "min", "x", "vectorized vs scalar oracle, per collision, same sample", lambda r: r["oracle"]["ratio"]),
    "outcome_throughput": (2e6, "min", "collisions/s", "outcome with products, 1e6 collisions", lambda r: r["outcome"]["per_second"]),
    "peak_memory_batch": (1024.0, "max", "MiB", "peak RSS of a chunked 1e7-collision batch run", lambda r: r["memory"]["cli_batch_peak_mib"]),
    "panel_2000": (0.1, "max", "s", "one panel at 2000 x 2000 (slowest of the eight)", lambda r: r["panels"]["slowest_median_s"]),
    "map_all_png": (3.0, "max", "s", "`dustmap map --all` to PNG, wall incl. start-up", lambda r: r["map_all"]["median_s"]),
    "exact_all_panels": (0.020, "max", "s", "exact geometry of all eight panels, with label anchors", lambda r: r["exact"]["all_seconds"]),
    "exact_boundary_error": (1e-9, "max", "dex", "exact geometry: worst boundary point vs the bisected reference", lambda r: r["exact"]["err_max_dex"]),
    "batch_npz": (0.6, "min", "x", "CLI batch .npz output / library classify, same rows, start-up excluded", lambda r: r["batch_formats"]["formats"]["npz"]["ratio"]),
    "batch_csv": (0.1, "min", "x", "CLI batch CSV output / library classify", lambda r: r["batch_formats"]["formats"]["csv"]["ratio"]),
    "batch_csv_no_echo": (0.25, "min", "x", "CLI batch CSV output without the input echo / library classify", lambda r: r["batch_formats"]["formats"]["csv --no-echo"]["ratio"]),
    "batch_jsonl": (0.1, "min", "x", "CLI batch JSON lines output / library classify", lambda r: r["batch_formats"]["formats"]["jsonl"]["ratio"]),
    "startup_ratio": (1.5, "max", "x", "CLI start-up / `python -c \"import numpy, click, yaml, rich\"` (worst case)", lambda r: r["startup"]["worst_ratio"]),
    "single_classify_vs_oracle": (1.0, "max", "x", "`classify` of one collision (Python floats) / scalar oracle", lambda r: r["single"]["classify_vs_oracle"]),
    "single_outcome_vs_oracle": (3.0, "max", "x", "`outcome` with all products of one collision / scalar oracle", lambda r: r["single"]["outcome_vs_oracle"]),
    "default_params_overhead": (1.2, "max", "x", "one `classify` call without `params` / with it", lambda r: r["single"]["default_vs_explicit"]),
    "pairs_vs_classify": (0.1, "max", "x", "`Pairs.classify` of 1e6 prepared pairs / full `classify`", lambda r: r["pairs"]["ratio"]),
    "kernel_speedup": (5.0, "min", "x", "compiled kernel (numba) / numpy path of `classify`, 1e7 collisions", lambda r: r["kernel"].get("speedup_large")),
    "pairs_kernel_vs_classify": (0.1, "max", "x", "`Pairs.classify` with the compiled pass, 1e6 pairs / full `classify`", lambda r: r["kernel"].get("pairs", {}).get("ratio")),
}


def _targets(res: dict, quick: bool) -> dict:
    out = _targets_partial(res)
    if quick:
        for v in out.values():
            v["note"] = "quick mode: smaller sizes, not comparable with the targets"
    return out


def _chart_targets() -> dict:
    return {"classify": TARGETS["classify_throughput"][0], "outcome": TARGETS["outcome_throughput"][0]}


def _paths(out: Path | None) -> tuple[Path, Path, Path]:
    if out is None:
        return REPO / "benchmarks/results.json", REPO / "docs/performance.md", REPO / "figures/speed_accuracy.png"
    out.mkdir(parents=True, exist_ok=True)
    return out / "results.json", out / "performance.md", out / "speed_accuracy.png"


def _write(res: dict, json_path: Path, md_path: Path, png_path: Path) -> None:
    if "accuracy" in res:
        chart.plot(res["accuracy"], res["batch_scaling"], png_path, targets=_chart_targets(), kernel=res.get("kernel", {}).get("throughput"))
        res["figure"] = str(png_path.relative_to(REPO)) if png_path.is_relative_to(REPO) else str(png_path)
    json_path.write_text(json.dumps(common.clean(res), indent=1) + "\n")
    md_path.write_text(render_markdown(res))


def _only(keys: list[str], quick: bool) -> int:
    """Run a few steps (with the ones they read first: batch_formats needs nothing, kernel reads pairs) and print their results."""
    steps = dict(STEPS)
    unknown = [k for k in keys if k not in steps]
    if unknown:
        common.log(f"unknown step {unknown[0]!r}; steps: {', '.join(steps)}")
        return 2
    cfg = QUICK if quick else FULL
    p = dustmap.load_params()
    ctx = Context(cfg, p, common.make_sample(cfg["n_classify"], r_m=p.r_m, phi_c=p.phi_c), quick, common.log)
    for key in keys:
        ctx.results[key] = steps[key](ctx)
    for key, v in _targets(ctx.results, quick).items():
        common.log(f"  {v['verdict']:4s} {key}: {fmt(v['value'], v['unit'])} (target {'>=' if v['kind'] == 'min' else '<'} {fmt(v['target'], v['unit'])}; {v['margin']})")
    return 0


def _targets_partial(res: dict) -> dict:
    """The targets whose values the steps run give (the others, e.g. the kernel's without numba, are skipped)."""
    out = {}
    for key, (target, kind, unit, desc, value) in TARGETS.items():
        try:
            v = value(res)
        except (KeyError, TypeError):
            continue
        if v is not None:
            out[key] = {"description": desc, "unit": unit, **common.verdict(float(v), target, kind)}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smoke mode: small sizes, a few seconds")
    ap.add_argument("--out", type=Path, default=None, help="write results.json, performance.md and speed_accuracy.png into this folder")
    ap.add_argument("--no-accuracy", action="store_true", help="skip the speed-accuracy study (and the chart)")
    ap.add_argument("--replot", action="store_true", help="only redraw the chart and rewrite performance.md from an existing results.json")
    ap.add_argument("--only", default=None, metavar="STEP[,STEP]", help="run only these steps (keys of STEPS, e.g. single,pairs) and print them; writes nothing")
    args = ap.parse_args(argv)
    if args.only is not None:
        return _only(args.only.split(","), args.quick)
    json_path, md_path, png_path = _paths(args.out)
    if args.replot:
        _write(json.loads(json_path.read_text()), json_path, md_path, png_path)
        common.log(f"redrew {png_path} and rewrote {md_path} from {json_path}")
        return 0
    t_start = time.perf_counter()
    cfg = QUICK if args.quick else FULL
    p = dustmap.load_params()
    ctx = Context(cfg, p, common.make_sample(cfg["n_classify"], r_m=p.r_m, phi_c=p.phi_c), args.quick, common.log)
    res = ctx.results
    res.update(mode="quick" if args.quick else "full", command="python benchmarks/run.py" + (" --quick" if args.quick else ""), machine=common.machine())
    common.log(f"dustmap benchmarks ({res['mode']}) on {res['machine']['cpu']}, pinned to {_PINNED}")
    for key, step in STEPS:
        if key == "accuracy" and args.no_accuracy:
            continue
        res[key] = step(ctx)
    res["targets"] = _targets(res, args.quick)
    res["total_seconds"] = time.perf_counter() - t_start
    _write(res, json_path, md_path, png_path)
    common.log(f"wrote {json_path}, {md_path}" + (f", {png_path}" if "accuracy" in res else "") + f" in {res['total_seconds']:.0f} s")
    for key, v in res["targets"].items():
        common.log(f"  {v['verdict']:4s} {key}: {fmt(v['value'], v['unit'])} (target {'>=' if v['kind'] == 'min' else '<'} {fmt(v['target'], v['unit'])}; {v['margin']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

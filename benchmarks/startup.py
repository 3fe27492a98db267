"""Start-up time of ``dustmap classify`` / ``dustmap outcome`` against the bare imports.

Each command is run as a fresh subprocess ``repeats`` times (after one warm-up
run that fills the OS file cache; the cases take turns, so that a change of
machine load affects all alike); the median wall-clock time is reported and
divided by the median of ``python -c "import numpy, click, yaml, rich"``, the
floor any dustmap command pays.  Target: ratio < 1.5.

The dustmap commands are run as ``python -c "from dustmap.cli import main; ..."``,
exactly what the ``dustmap`` console script does, so the numbers do not
depend on whether the package is installed (the repository root is put on
PYTHONPATH).

Usage::

    python benchmarks/startup.py [--repeats 7]

or, from another benchmark suite::

    from benchmarks.startup import measure_startup
    result = measure_startup()   # {"baseline_s": ..., "cases": {...}, "ratios": {...}}
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
_CLI = "import sys; from dustmap.cli import main; sys.exit(main(prog_name='dustmap'))"

#: name -> argv after the Python executable
CASES: dict[str, list[str]] = {
    "import numpy": ["-c", "import numpy"],
    "import numpy, click, yaml, rich": ["-c", "import numpy, click, yaml, rich"],
    "dustmap classify (table)": ["-c", _CLI, "classify", "1e-3", "1e-3", "10", "0.15", "0.15"],
    "dustmap classify --format json": ["-c", _CLI, "classify", "1e-3", "1e-3", "10", "0.15", "0.15", "--format", "json"],
    "dustmap outcome (table)": ["-c", _CLI, "outcome", "1e-3", "1", "200", "0.15", "0.64"],
    "dustmap outcome --format json": ["-c", _CLI, "outcome", "1e-3", "1", "200", "0.15", "0.64", "--format", "json"],
}
BASELINE = "import numpy, click, yaml, rich"


def _env(pycache: str | None) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    env.pop("PYTHONSTARTUP", None)
    if pycache is not None:
        # Byte-code cached as in a normal install, but outside the repository.
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = pycache
    return env


def _time_once(argv: list[str], env: dict[str, str]) -> float:
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, *argv], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    dt = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"{argv!r} failed: {proc.stderr.decode(errors='replace').strip()}")
    return dt


def measure_startup(repeats: int = 7, cases: dict[str, list[str]] | None = None, bytecode_cache: bool = True) -> dict:
    """Median start-up times [s] of :data:`CASES` and their ratio to the baseline.

    Parameters
    ----------
    repeats : timed runs per case (after one warm-up run)
    cases : name -> argv after the interpreter; default :data:`CASES`
        (the baseline is always added)
    bytecode_cache : run with byte-code caching enabled in a temporary
        ``PYTHONPYCACHEPREFIX`` (as an installed package would have .pyc files),
        even if ``PYTHONDONTWRITEBYTECODE`` is set; False measures the
        environment as it is.

    Returns
    -------
    dict
        ``{"python": version, "repeats": n, "bytecode_cache": bool, "baseline": name,
        "baseline_s": t, "cases": {name: median_s}, "ratios": {name: median_s / baseline_s}}``
    """
    cases = dict(CASES if cases is None else cases)
    cases.setdefault(BASELINE, CASES[BASELINE])
    with tempfile.TemporaryDirectory(prefix="dustmap-pycache-") as tmp:
        env = _env(tmp if bytecode_cache else None)
        for argv in cases.values():
            _time_once(argv, env)  # warm-up (fills the OS and byte-code caches)
        times: dict[str, list[float]] = {name: [] for name in cases}
        for _ in range(repeats):  # round-robin, so that load drift hits every case alike
            for name, argv in cases.items():
                times[name].append(_time_once(argv, env))
        medians = {name: statistics.median(t) for name, t in times.items()}
    base = medians[BASELINE]
    return {
        "python": sys.version.split()[0],
        "repeats": repeats,
        "bytecode_cache": bytecode_cache,
        "baseline": BASELINE,
        "baseline_s": base,
        "cases": medians,
        "ratios": {k: v / base for k, v in medians.items()},
    }


def run(ctx) -> dict:
    """The benchmark-suite entry (:mod:`benchmarks.run`): start-up ratios and the worst dustmap case."""
    quick_cases = {k: CASES[k] for k in CASES if "json" in k}
    if hasattr(os, "sync"):  # the earlier steps' output files (GBs) are not written back while processes start
        os.sync()
    st = measure_startup(repeats=ctx.cfg["startup_repeats"], cases=quick_cases if ctx.quick else None)
    st["source"] = "benchmarks/startup.py measure_startup()"
    worst = max((v, k) for k, v in st["ratios"].items() if k.startswith("dustmap"))
    st["worst"], st["worst_ratio"] = worst[1], worst[0]
    ctx.log(f"start-up: worst {worst[1]} {worst[0]:.2f}x the bare imports ({st['baseline_s'] * 1e3:.0f} ms)")
    return st


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--json", action="store_true", help="print the result dict as JSON")
    ap.add_argument(
        "--no-bytecode-cache", action="store_true", help="do not enable .pyc caching (measure the environment as is)"
    )
    args = ap.parse_args(argv)
    res = measure_startup(args.repeats, bytecode_cache=not args.no_bytecode_cache)
    if args.json:
        print(json.dumps(res, indent=2))
        return 0
    cache = "with" if res["bytecode_cache"] else "without"
    print(f"python {res['python']}, {cache} byte-code cache, median of {res['repeats']} runs; ratio to '{res['baseline']}'")
    width = max(map(len, res["cases"]))
    for name, t in res["cases"].items():
        print(f"  {name:<{width}}  {t * 1e3:7.1f} ms  {res['ratios'][name]:5.2f}x")
    worst = max(v for k, v in res["ratios"].items() if k.startswith("dustmap"))
    print(f"worst dustmap ratio {worst:.2f}x (target < 1.5x): {'OK' if worst < 1.5 else 'TOO SLOW'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""dustmap benchmark suite: throughput, memory, map timing, start-up, speed against accuracy.

Run from the repository root::

    python benchmarks/run.py            # full run, a few minutes
    python benchmarks/run.py --quick    # smoke mode (small sizes, seconds)
    python benchmarks/run.py --out DIR  # write results.json, performance.md, speed_accuracy.png into DIR

The full run writes ``benchmarks/results.json`` (numbers, targets, verdicts,
machine), ``docs/performance.md`` (the readable table and profiles) and
``figures/speed_accuracy.png`` (the speed-accuracy chart,
:mod:`benchmarks.accuracy`).  The process pins itself to one core and sets
the BLAS/OpenMP thread counts to 1 before numpy is imported; every ratio
(vectorized against scalar, dustmap start-up against the bare imports) is
measured within one run, since absolute times on a shared machine drift.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # before numpy is imported (OPENBLAS_CORETYPE is left alone)
try:
    _CPU = 0 if 0 in os.sched_getaffinity(0) else min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {_CPU})
    PINNED = f"cpu {_CPU}"
except (AttributeError, OSError):  # pragma: no cover - not Linux
    PINNED = None

import argparse
import contextlib
import cProfile
import datetime as _dt
import io
import json
import math
import platform
import pstats
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
sys.path.insert(1, str(REPO / "tests"))  # the scalar oracle

import numpy as np  # noqa: E402

import dustmap  # noqa: E402
from dustmap.maps import PANEL_ORDER, MapSettings, compute_panel  # noqa: E402

from benchmarks import accuracy  # noqa: E402

_CLI = "import sys; from dustmap.cli import main; sys.exit(main(prog_name='dustmap'))"
# Peak RSS of the child itself: VmHWM of /proc/self/status.  (getrusage's
# ru_maxrss is not usable here: Linux carries the parent's peak over fork/exec
# into the child's ru_maxrss, so a child of a 1.3 GB parent "peaks" at 1.3 GB.)
_PEAK = (
    "def _peak_kb():\n"
    "    try:\n"
    "        for line in open('/proc/self/status'):\n"
    "            if line.startswith('VmHWM:'):\n"
    "                return int(line.split()[1])\n"
    "    except OSError:\n"
    "        pass\n"
    "    import resource\n"
    "    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
)
_RSS_CLI = _PEAK + (
    "import sys\n"
    "from dustmap.cli import main\n"
    "try:\n"
    "    main(sys.argv[1:], prog_name='dustmap')\n"
    "except SystemExit as e:\n"
    "    code = e.code or 0\n"
    "else:\n"
    "    code = 0\n"
    "print('MAXRSS_KB', _peak_kb(), file=sys.stderr)\n"
    "sys.exit(code)\n"
)
_RSS_LIB = _PEAK + (
    "import sys\n"
    "sys.path.insert(0, {repo!r})\n"
    "from benchmarks.run import make_sample\n"
    "import dustmap\n"
    "n, chunk = {n}, {chunk}\n"
    "p = dustmap.load_params()\n"
    "if chunk:\n"
    "    # caller-side chunks, generated on the fly: no 1e7 arrays exist at any time\n"
    "    for s in range(0, n, chunk):\n"
    "        dustmap.classify(*make_sample(min(chunk, n - s), seed=1000 + s // chunk), p)\n"
    "else:\n"
    "    c = dustmap.classify(*make_sample(n, seed=1), p)\n"
    "print('MAXRSS_KB', _peak_kb(), file=sys.stderr)\n"
)


def log(*a) -> None:
    print(*a, flush=True)


# --------------------------------------------------------------------------
# the sample
# --------------------------------------------------------------------------
def make_sample(n: int, seed: int = 20100101, r_m: float = 10.0, phi_c: float = 0.4):
    """``n`` random collisions covering the whole domain, all eight types in equal shares.

    Masses 1e-12 .. 1e2 g and velocities 1e-4 .. 1e4 cm/s, log-uniform within
    each type's mass-ratio condition; the type is drawn first (1/8 each): porous phi uniform in [0.01, phi_c),
    compact phi uniform in [phi_c, 1]; similar-sized pairs have
    log10(m_t/m_p) uniform in [0, log10 r_m], different-sized pairs are
    uniform on the triangle log10 m_t - log10 m_p > log10 r_m.  Body 1 is the
    projectile or the target with probability 1/2 each.

    Returns m1, m2, v, phi1, phi2 (float64 arrays).
    """
    rng = np.random.default_rng(seed)
    lo, hi = -12.0, 2.0
    lr = math.log10(r_m)
    t = rng.integers(0, 8, n)  # type code of dustmap.TYPES: 4 different + 2 proj compact + targ compact
    different = t >= 4
    pc = (t & 2) > 0
    tc = (t & 1) > 0

    def phi(compact):
        return np.where(compact, rng.uniform(phi_c, 1.0, n), rng.uniform(0.01, phi_c, n))

    phip, phit = phi(pc), phi(tc)
    # similar-sized: gap uniform in [0, lr], projectile mass uniform below 2 - gap
    gap = rng.uniform(0.0, lr, n)
    xp = lo + rng.random(n) * (hi - gap - lo)
    xt = xp + gap
    # different-sized: uniform on the triangle xt - xp > lr (rejection)
    idx = np.flatnonzero(different)
    a = np.empty(idx.size)
    b = np.empty(idx.size)
    todo = np.arange(idx.size)
    while todo.size:
        u = rng.uniform(lo, hi, (2, todo.size))
        u.sort(axis=0)
        ok = u[1] - u[0] > lr * (1 + 1e-9)
        a[todo[ok]], b[todo[ok]] = u[0][ok], u[1][ok]
        todo = todo[~ok]
    xp[idx], xt[idx] = a, b
    mp, mt = 10.0**xp, 10.0**xt
    v = 10.0 ** rng.uniform(-4.0, 4.0, n)
    swap = rng.random(n) < 0.5
    m1 = np.where(swap, mt, mp)
    m2 = np.where(swap, mp, mt)
    phi1 = np.where(swap, phit, phip)
    phi2 = np.where(swap, phip, phit)
    return m1, m2, v, phi1, phi2


# --------------------------------------------------------------------------
# helpers
# --------------------------------------------------------------------------
def best_of(fn, n: int):
    """Best wall time of ``n`` calls of ``fn`` (the caller does any warm-up)."""
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return min(ts), ts


def machine() -> dict:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:  # pragma: no cover
        pass
    from importlib.metadata import PackageNotFoundError, version

    import matplotlib
    import yaml

    def _version(dist):
        try:
            return version(dist)
        except PackageNotFoundError:  # pragma: no cover
            return "?"

    try:
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True).stdout.strip()
        dirty = bool(subprocess.run(["git", "status", "--porcelain"], cwd=REPO, capture_output=True, text=True).stdout.strip())
    except OSError:  # pragma: no cover
        commit, dirty = "", False
    try:
        mem_gb = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    except (ValueError, OSError, AttributeError):  # pragma: no cover
        mem_gb = None
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "pinned_to": PINNED,
        "memory_gb": round(mem_gb, 1) if mem_gb else None,
        "os": platform.platform(),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "matplotlib": matplotlib.__version__,
        "click": _version("click"),
        "pyyaml": yaml.__version__,
        "dustmap": dustmap.__version__,
        "git_commit": commit + ("+dirty" if dirty else ""),
        "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "threads": {k: os.environ.get(k) for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_CORETYPE")},
    }


def profile(fn, top: int = 10, stages: dict | None = None) -> dict:
    """cProfile of one call of ``fn``: the ``top`` functions by own time.

    ``stages``: label -> (file suffix, function name); their cumulative times
    are reported as a breakdown (``rest`` = total - their sum; the stages must
    not call each other).
    """
    pr = cProfile.Profile()
    t0 = time.perf_counter()
    pr.enable()
    fn()
    pr.disable()
    wall = time.perf_counter() - t0
    st = pstats.Stats(pr, stream=io.StringIO())
    total = st.total_tt
    rows = []
    for (file, line, func), (cc, nc, tt, ct, _) in st.stats.items():
        rows.append((tt, ct, nc, file, line, func))
    rows.sort(reverse=True)
    out = []
    for tt, ct, nc, file, line, func in rows[:top]:
        f = str(file)
        for prefix in (str(REPO) + os.sep, os.path.dirname(np.__file__) + os.sep):
            if f.startswith(prefix):
                f = ("numpy/" if "numpy" in prefix else "") + f[len(prefix):]
        f = "site-packages/" + f.split("site-packages/")[-1] if "site-packages/" in f else f
        where = f"{f}:{line}({func})" if line else func
        out.append({"function": where, "calls": int(nc), "tottime_s": tt, "cumtime_s": ct, "share": tt / total if total else 0.0})
    res = {"wall_s": wall, "profiled_s": total, "top": out}
    if stages:
        br = {}
        for label, (suffix, name) in stages.items():
            br[label] = sum(ct for (file, _, func), (_, _, _, ct, _) in st.stats.items() if func == name and str(file).endswith(suffix))
        br["rest"] = max(0.0, total - sum(br.values()))
        res["stages"] = {k: {"seconds": v, "share": v / total if total else 0.0} for k, v in br.items()}
    return res


CLASSIFY_STAGES = {
    "input validation (validate_inputs)": ("classify.py", "validate_inputs"),
    "projectile/target order (order_bodies)": ("collision_types.py", "order_bodies"),
    "collision type (collision_type)": ("collision_types.py", "collision_type"),
    "sort by type (argsort)": ("~", "<method 'argsort' of 'numpy.ndarray' objects>"),
    "thresholds and rule cascades (evaluate_panel)": ("panels.py", "evaluate_panel"),
    "growth colours (label_growth)": ("panels.py", "label_growth"),
    "breakup body (breakup_is_target)": ("products.py", "breakup_is_target"),
}
MAP_STAGES = {
    "eight 1000 x 1000 panels (compute_all)": ("grid.py", "compute_all"),
    "region labels (region_labels)": ("geometry.py", "region_labels"),
    "threshold lines (panel_boundaries)": ("geometry.py", "panel_boundaries"),
    "rendering and PNG encoding (savefig)": ("figure.py", "savefig"),
}
OUTCOME_STAGES = {
    "classification (classify)": ("classify.py", "classify"),
    "products (compute_products)": ("outcome.py", "_fill"),
}


def numpy_op_costs(n: int = 65536) -> dict:
    """ns per element of a few elementwise numpy operations on ``n`` doubles (in cache), for scale."""
    rng = np.random.default_rng(0)
    x = rng.random(n) + 0.5
    y = rng.random(n) + 0.5
    mask = x < 1.0
    idx = rng.permutation(n)
    ops = {
        "x * y": lambda: x * y,
        "x < y": lambda: x < y,
        "x ** (1/3)": lambda: x ** (1.0 / 3.0),
        "np.sqrt(x)": lambda: np.sqrt(x),
        "np.log10(x)": lambda: np.log10(x),
        "np.where(mask, x, y)": lambda: np.where(mask, x, y),
        "x[permutation]": lambda: x[idx],
    }
    out = {}
    for name, f in ops.items():
        f()
        best = math.inf
        for _ in range(5):
            t0 = time.perf_counter()
            for _ in range(20):
                f()
            best = min(best, (time.perf_counter() - t0) / 20)
        out[name] = best / n * 1e9
    return out


def verdict(value: float, target: float, kind: str) -> dict:
    """Pass/fail and margin.  kind: 'min' (value >= target) or 'max' (value < target)."""
    if kind == "min":
        ok = value >= target
        pct = (value / target - 1.0) * 100.0
        margin = f"{abs(pct):.{0 if abs(pct) >= 9.5 else 1}f}% {'above' if pct >= 0 else 'below'} target"
        factor = target / value if value > 0 else math.inf
    else:
        ok = value < target
        pct = (value / target - 1.0) * 100.0
        margin = f"{abs(pct):.{0 if abs(pct) >= 9.5 else 1}f}% {'below' if pct < 0 else 'above'} the limit"
        factor = value / target
    return {
        "value": value,
        "target": target,
        "kind": kind,
        "pass": bool(ok),
        "verdict": "pass" if ok else "MISS",
        "margin_pct": pct,
        "margin": margin,
        "missed_by_factor": None if ok else factor,
    }


def run_rss(code: str, args: list[str], env=None) -> tuple[float, float]:
    """Run ``python -c code args`` and return (peak RSS [MiB], wall [s])."""
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"memory child failed ({proc.returncode}): {proc.stderr.strip()[-2000:]}")
    kb = [line.split()[1] for line in proc.stderr.splitlines() if line.startswith("MAXRSS_KB")]
    return int(kb[-1]) / 1024.0, wall


def _child_env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    return env


def _get_measure_startup(wait_s: float = 0.0):
    """``benchmarks/startup.py``'s ``measure_startup`` (polling for it up to ``wait_s``)."""
    t_end = time.time() + wait_s
    while True:
        try:
            from benchmarks.startup import measure_startup

            return measure_startup
        except ImportError:
            if time.time() >= t_end:
                return None
            time.sleep(10)


def _own_startup(repeats: int) -> dict:
    """Fallback start-up measurement (same definition as benchmarks/startup.py)."""
    cases = {
        "import numpy, click, yaml, rich": ["-c", "import numpy, click, yaml, rich"],
        "dustmap classify --format json": ["-c", _CLI, "classify", "1e-3", "1e-3", "10", "0.15", "0.15", "--format", "json"],
        "dustmap outcome --format json": ["-c", _CLI, "outcome", "1e-3", "1", "200", "0.15", "0.64", "--format", "json"],
    }
    env = _child_env()
    times = {k: [] for k in cases}
    for k, a in cases.items():
        subprocess.run([sys.executable, *a], env=env, capture_output=True)
    for _ in range(repeats):
        for k, a in cases.items():
            t0 = time.perf_counter()
            subprocess.run([sys.executable, *a], env=env, capture_output=True, check=True)
            times[k].append(time.perf_counter() - t0)
    med = {k: statistics.median(v) for k, v in times.items()}
    base = med["import numpy, click, yaml, rich"]
    return {"baseline": "import numpy, click, yaml, rich", "baseline_s": base, "cases": med, "ratios": {k: v / base for k, v in med.items()}, "source": "benchmarks/run.py fallback"}


# --------------------------------------------------------------------------
# the suite
# --------------------------------------------------------------------------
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
    "acc": {
        "panels": PANEL_ORDER,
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

TARGETS = {
    "classify_throughput": (10e6, "min", "collisions/s", "batch classification, 1e7 collisions, one core"),
    "classify_vs_scalar": (100.0, "min", "x", "vectorized vs scalar oracle, per collision, same sample"),
    "outcome_throughput": (2e6, "min", "collisions/s", "outcome with products, 1e6 collisions"),
    "peak_memory_batch": (1024.0, "max", "MiB", "peak RSS of a chunked 1e7-collision batch run"),
    "panel_2000": (0.1, "max", "s", "one panel at 2000 x 2000 (slowest of the eight)"),
    "map_all_png": (3.0, "max", "s", "`dustmap map --all` to PNG, wall incl. start-up"),
    "startup_ratio": (1.5, "max", "x", "CLI start-up / `python -c \"import numpy, click, yaml, rich\"` (worst case)"),
}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smoke mode: small sizes, a few seconds")
    ap.add_argument("--out", type=Path, default=None, help="write results.json, performance.md and speed_accuracy.png into this folder")
    ap.add_argument("--no-accuracy", action="store_true", help="skip the speed-accuracy study (and the chart)")
    ap.add_argument("--wait-startup", type=float, default=0.0, help="seconds to wait for benchmarks/startup.py to appear")
    ap.add_argument("--replot", action="store_true", help="only redraw the chart and rewrite performance.md from an existing results.json")
    args = ap.parse_args(argv)
    cfg = QUICK if args.quick else FULL
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        json_path, md_path, png_path = args.out / "results.json", args.out / "performance.md", args.out / "speed_accuracy.png"
    else:
        json_path, md_path, png_path = REPO / "benchmarks/results.json", REPO / "docs/performance.md", REPO / "figures/speed_accuracy.png"
    if args.replot:
        res = json.loads(json_path.read_text())
        if "accuracy" in res:
            accuracy.plot(res["accuracy"], res["batch_scaling"], png_path, targets={"classify": TARGETS["classify_throughput"][0], "outcome": TARGETS["outcome_throughput"][0]})
        md_path.write_text(render_markdown(res))
        log(f"redrew {png_path} and rewrote {md_path} from {json_path}")
        return 0
    t_start = time.perf_counter()
    p = dustmap.load_params()
    res: dict = {"mode": "quick" if args.quick else "full", "command": "python benchmarks/run.py" + (" --quick" if args.quick else ""), "machine": machine()}
    log(f"dustmap benchmarks ({res['mode']}) on {res['machine']['cpu']}, pinned to {PINNED}")

    # ---- classification throughput ------------------------------------
    n = cfg["n_classify"]
    sample = make_sample(n, r_m=p.r_m, phi_c=p.phi_c)
    c = dustmap.classify(*sample, p)  # warm-up, and the type/label mix
    types = np.bincount(c.ctype, minlength=8) / n
    labels = np.bincount(c.label, minlength=len(dustmap.LABELS)) / n
    t_cls, ts = best_of(lambda: dustmap.classify(*sample, p), cfg["classify_repeats"])
    del c
    res["classify"] = {
        "n": n,
        "best_s": t_cls,
        "times_s": ts,
        "per_second": n / t_cls,
        "type_mix": {name: float(types[i]) for i, name in enumerate(dustmap.TYPES)},
        "label_mix": {name: float(labels[i]) for i, name in enumerate(dustmap.LABELS)},
        "sample": make_sample.__doc__.split("\n\n")[1].strip().replace("\n    ", " "),
    }
    log(f"classify: {n:.0e} in {t_cls:.3f} s = {n / t_cls / 1e6:.2f} M/s (best of {len(ts)})")

    # ---- the scalar oracle on a subsample ------------------------------
    from oracle import oracle_classify

    k = cfg["n_oracle"]
    sub = [x[:k] for x in sample]  # the sample is i.i.d.: its head is a random subsample
    cols = [x.tolist() for x in sub]
    pd = p.as_dict()

    def run_oracle():
        for i in range(k):
            oracle_classify(cols[0][i], cols[1][i], cols[2][i], cols[3][i], cols[4][i], pd)

    t_or, ts_or = best_of(run_oracle, 3)
    t_sub, _ = best_of(lambda: dustmap.classify(*sub, p), 5)
    # agreement (not timed): type and set of outcome labels
    cs = dustmap.classify(*sub, p)
    names = cs.type_names
    agree = 0
    for i in range(k):
        t_name, outs = oracle_classify(cols[0][i], cols[1][i], cols[2][i], cols[3][i], cols[4][i], pd)
        if t_name == names[i] and {o["label"] for o in cs.outcomes(i)} == {lab for lab, _ in outs}:
            agree += 1
    per_or = t_or / k
    per_vec = t_cls / n
    res["oracle"] = {
        "n": k,
        "best_s": t_or,
        "per_collision_s": per_or,
        "per_second": 1.0 / per_or,
        "vectorized_per_collision_s": per_vec,
        "ratio": per_or / per_vec,
        "ratio_at_oracle_batch": per_or / (t_sub / k),
        "agreement": agree / k,
    }
    log(f"oracle: {per_or * 1e6:.2f} us/collision; vectorized {per_vec * 1e9:.1f} ns -> ratio {per_or / per_vec:.1f}x; agreement {agree}/{k}")

    # ---- outcome with products -----------------------------------------
    no = cfg["n_outcome"]
    osample = [x[:no] for x in sample]
    dustmap.outcome(*osample, p)
    t_out, ts_out = best_of(lambda: dustmap.outcome(*osample, p), 3)
    res["outcome"] = {"n": no, "best_s": t_out, "times_s": ts_out, "per_second": no / t_out}
    log(f"outcome: {no:.0e} in {t_out:.3f} s = {no / t_out / 1e6:.2f} M/s")

    # ---- peak memory -----------------------------------------------------
    nm = cfg["n_memory"]
    tmp = Path(tempfile.mkdtemp(prefix="dustmap-bench-"))
    try:
        msample = sample if nm == n else make_sample(nm, r_m=p.r_m, phi_c=p.phi_c)
        inp = tmp / "in.npz"
        np.savez(inp, **dict(zip(("m1", "m2", "v", "phi1", "phi2"), msample)))
        del msample
        env = _child_env()
        rss_cli, wall_cli = run_rss(_RSS_CLI, ["classify", "--input", str(inp), "--output", str(tmp / "out.npz"), "-q"], env)
        out_size = (tmp / "out.npz").stat().st_size
        in_size = inp.stat().st_size
        (tmp / "out.npz").unlink()
        rss_lib_chunk, _ = run_rss(_RSS_LIB.format(repo=str(REPO), n=nm, chunk=100_000), [], env)
        rss_lib_whole, _ = run_rss(_RSS_LIB.format(repo=str(REPO), n=nm, chunk=0), [], env)
        rss_idle, _ = run_rss(_RSS_CLI, ["classify", "1e-3", "1e-3", "10", "0.15", "0.15", "--format", "json"], env)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    res["memory"] = {
        "n": nm,
        "cli_batch_peak_mib": rss_cli,
        "cli_batch_wall_s": wall_cli,
        "cli_batch_per_second": nm / wall_cli,
        "cli_input_mib": in_size / 2**20,
        "cli_output_mib": out_size / 2**20,
        "cli_single_collision_peak_mib": rss_idle,
        "library_chunked_peak_mib": rss_lib_chunk,
        "library_whole_batch_peak_mib": rss_lib_whole,
        "what": (
            "peak RSS (VmHWM of /proc/self/status, read inside the child at exit) of `dustmap classify --input in.npz --output out.npz` "
            f"on {nm:.0e} collisions: the .npz input is read member by member in chunks of 100000 rows "
            "(dustmap/batchio.py), each chunk classified and appended to the output columns"
        ),
    }
    log(f"memory: CLI batch {nm:.0e}: peak {rss_cli:.0f} MiB ({wall_cli:.1f} s wall); library chunked {rss_lib_chunk:.0f} MiB, whole {rss_lib_whole:.0f} MiB")

    # ---- one panel at 2000 x 2000 -----------------------------------------
    s = MapSettings(resolution=cfg["panel_res"])
    panels = {}
    for name in PANEL_ORDER:
        compute_panel(name, p, s)
        _, ts_p = best_of(lambda: compute_panel(name, p, s), cfg["panel_repeats"])
        panels[name] = {"median_s": statistics.median(ts_p), "best_s": min(ts_p)}
    slow = max(panels, key=lambda k: panels[k]["median_s"])
    res["panels"] = {"resolution": cfg["panel_res"], "repeats": cfg["panel_repeats"], "per_panel": panels, "slowest": slow, "slowest_median_s": panels[slow]["median_s"]}
    log("panels 2000: " + ", ".join(f"{k} {v['median_s'] * 1e3:.0f} ms" for k, v in panels.items()))

    # ---- dustmap map --all -------------------------------------------------
    with tempfile.TemporaryDirectory(prefix="dustmap-map-") as d:
        out_png = os.path.join(d, "all.png")
        argv_map = [sys.executable, "-c", _CLI, "map", "--all", "-o", out_png]
        if not args.quick:
            subprocess.run(argv_map, env=_child_env(), check=True, capture_output=True)  # warm-up (file cache, .pyc)
        walls = []
        for _ in range(cfg["map_repeats"]):
            t0 = time.perf_counter()
            subprocess.run(argv_map, env=_child_env(), check=True, capture_output=True)
            walls.append(time.perf_counter() - t0)
    res["map_all"] = {"median_s": statistics.median(walls), "times_s": walls, "command": "dustmap map --all -o all.png (resolution 1000, 200 dpi)"}
    log(f"map --all: {statistics.median(walls):.2f} s wall")

    # ---- CLI start-up -------------------------------------------------------
    ms = _get_measure_startup(args.wait_startup)
    if ms is not None:
        if args.quick:
            from benchmarks.startup import CASES

            st = ms(repeats=cfg["startup_repeats"], cases={k: CASES[k] for k in CASES if "json" in k})
        else:
            st = ms(repeats=cfg["startup_repeats"])
        st["source"] = "benchmarks/startup.py measure_startup()"
    else:
        st = _own_startup(cfg["startup_repeats"])
    worst = max((v, k) for k, v in st["ratios"].items() if k.startswith("dustmap"))
    st["worst"], st["worst_ratio"] = worst[1], worst[0]
    res["startup"] = st
    log(f"start-up: worst {worst[1]} {worst[0]:.2f}x the bare imports ({st['baseline_s'] * 1e3:.0f} ms)")

    # ---- throughput against batch size --------------------------------------
    sizes = [b for b in cfg["batch_sizes"] if b <= n]
    thr_c = accuracy.throughput_vs_batch(sample, p, sizes, dustmap.classify, min_time=0.25 if not args.quick else 0.02, best_of=3 if not args.quick else 1)
    thr_o = accuracy.throughput_vs_batch(sample, p, [b for b in sizes if b <= cfg["outcome_batch_max"]], dustmap.outcome, min_time=0.25 if not args.quick else 0.02, best_of=3 if not args.quick else 1)
    peak = max(r["per_second"] for r in thr_c)
    t_call1 = thr_c[0]["seconds_per_call"] / max(thr_c[0]["batch"], 1)
    res["batch_scaling"] = {
        "classify": thr_c,
        "outcome": thr_o,
        "oracle_per_second": res["oracle"]["per_second"],
        "peak_per_second": peak,
        "peak_batch": max(thr_c, key=lambda r: r["per_second"])["batch"],
        "overhead_per_call_s": thr_c[0]["seconds_per_call"],
        "half_peak_batch": thr_c[0]["seconds_per_call"] * peak,
        "note": "half_peak_batch = (time of a 1-collision call) x (peak throughput): the batch size at which the fixed per-call cost equals the per-collision work",
    }
    del t_call1
    log(f"batch scaling: peak {peak / 1e6:.2f} M/s at {res['batch_scaling']['peak_batch']}; per-call overhead {thr_c[0]['seconds_per_call'] * 1e6:.0f} us -> half of peak at ~{res['batch_scaling']['half_peak_batch']:.0f} collisions")

    # ---- speed against accuracy ---------------------------------------------
    if not args.no_accuracy:
        a = cfg["acc"]
        t0 = time.perf_counter()
        res["accuracy"] = accuracy.study(p, panels=a["panels"], raster=a["raster"], base=a["base"], levels=a["levels"], ref_lines=a["ref_lines"], ref_scan=a["ref_scan"], repeats=a["repeats"], log=log)
        res["accuracy"]["seconds"] = time.perf_counter() - t0

    # ---- profiles ------------------------------------------------------------
    nprof = min(1_000_000, n)
    psample = [x[:nprof] for x in sample]
    res["profiles"] = {
        "classify": {"n": nprof, "what": f"dustmap.classify on {nprof:.0e} collisions of the sample", **profile(lambda: dustmap.classify(*psample, p), stages=CLASSIFY_STAGES)},
        "outcome": {"n": min(nprof, no), "what": f"dustmap.outcome on {min(nprof, no):.0e} collisions", **profile(lambda: dustmap.outcome(*[x[: min(nprof, no)] for x in sample], p), stages=OUTCOME_STAGES)},
        "panel": {"what": f"compute_panel('{slow}') at {cfg['panel_res']} x {cfg['panel_res']}", **profile(lambda: compute_panel(slow, p, s))},
    }
    if not args.quick:
        with tempfile.TemporaryDirectory(prefix="dustmap-map-") as d:
            from dustmap.cli import main as cli_main

            def _map():
                with contextlib.redirect_stdout(io.StringIO()):
                    cli_main(["map", "--all", "-o", os.path.join(d, "all.png")], prog_name="dustmap", standalone_mode=False)

            res["profiles"]["map_all"] = {"what": "`dustmap map --all -o all.png` in-process (start-up excluded; the rest includes importing matplotlib)", **profile(_map, stages=MAP_STAGES)}

    res["numpy_op_ns"] = numpy_op_costs()

    # ---- targets -------------------------------------------------------------
    values = {
        "classify_throughput": res["classify"]["per_second"],
        "classify_vs_scalar": res["oracle"]["ratio"],
        "outcome_throughput": res["outcome"]["per_second"],
        "peak_memory_batch": res["memory"]["cli_batch_peak_mib"],
        "panel_2000": res["panels"]["slowest_median_s"],
        "map_all_png": res["map_all"]["median_s"],
        "startup_ratio": res["startup"]["worst_ratio"],
    }
    res["targets"] = {}
    for key, (target, kind, unit, desc) in TARGETS.items():
        res["targets"][key] = {"description": desc, "unit": unit, **verdict(float(values[key]), target, kind)}
    if args.quick:
        for v in res["targets"].values():
            v["note"] = "quick mode: smaller sizes, not comparable with the targets"
    res["total_seconds"] = time.perf_counter() - t_start

    # ---- output ---------------------------------------------------------------
    if "accuracy" in res:
        accuracy.plot(res["accuracy"], res["batch_scaling"], png_path, targets={"classify": TARGETS["classify_throughput"][0], "outcome": TARGETS["outcome_throughput"][0]})
        res["figure"] = str(png_path.relative_to(REPO)) if png_path.is_relative_to(REPO) else str(png_path)
    json_path.write_text(json.dumps(_clean(res), indent=1) + "\n")
    md_path.write_text(render_markdown(res))
    log(f"wrote {json_path}, {md_path}" + (f", {png_path}" if "accuracy" in res else "") + f" in {res['total_seconds']:.0f} s")
    for key, v in res["targets"].items():
        log(f"  {v['verdict']:4s} {key}: {_fmt(v['value'], v['unit'])} (target {'>=' if v['kind'] == 'min' else '<'} {_fmt(v['target'], v['unit'])}; {v['margin']})")
    return 0


def _clean(x):
    """JSON-safe copy (tuples to lists, numpy scalars to floats, NaN/inf to None)."""
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_clean(v) for v in x]
    if isinstance(x, (np.floating, float)):
        f = float(x)
        return f if math.isfinite(f) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x


# --------------------------------------------------------------------------
# docs/performance.md
# --------------------------------------------------------------------------
def _fmt(v: float, unit: str) -> str:
    if unit == "collisions/s":
        return f"{v / 1e6:.2f} M/s"
    if unit == "s":
        return f"{v * 1e3:.0f} ms" if v < 1 else f"{v:.2f} s"
    if unit == "MiB":
        return f"{v:.0f} MiB"
    if unit == "x":
        return f"{v:.2f}x" if v < 10 else f"{v:.0f}x"
    return f"{v:g} {unit}"


def _prof_table(pr: dict) -> str:
    lines = [f"{pr['what']}: {pr['profiled_s'] * 1e3:.0f} ms under cProfile ({pr['wall_s'] * 1e3:.0f} ms wall with profiling)."]
    if pr.get("stages"):
        lines += ["", "| stage | time | share |", "|---|---:|---:|"]
        for k, v in pr["stages"].items():
            lines.append(f"| {k} | {v['seconds'] * 1e3:.1f} ms | {v['share'] * 100:.0f}% |")
    lines += ["", "Top 10 by own time:", "", "| own time | share | calls | function |", "|---:|---:|---:|---|"]
    for r in pr["top"]:
        lines.append(f"| {r['tottime_s'] * 1e3:.1f} ms | {r['share'] * 100:.0f}% | {r['calls']} | `{r['function']}` |")
    return "\n".join(lines)


def _stages_text(pr: dict, n: int) -> str:
    st = pr.get("stages") or {}
    return "; ".join(f"{k} {v['seconds'] / n * 1e9:.0f} ns ({v['share'] * 100:.0f}%)" for k, v in st.items())


def _outcome_batch_note(bs: dict) -> str:
    rows = bs.get("outcome") or []
    if len(rows) < 2:
        return ""
    best = max(rows, key=lambda r: r["per_second"])
    last = rows[-1]
    if best["batch"] == last["batch"] or best["per_second"] < 1.15 * last["per_second"]:
        return ""
    return (
        f"  Against batch size it peaks at {best['per_second'] / 1e6:.1f} M/s for {best['batch']:.0e} collisions per call "
        f"and falls to {last['per_second'] / 1e6:.1f} M/s at {last['batch']:.0e} (factor "
        f"{best['per_second'] / last['per_second']:.1f}): `outcome` works in chunks of `dustmap.classify.CHUNK` "
        "collisions like `classify`, so the drop is the cost of allocating and first touching the result "
        "arrays of all three branches (about 0.3 kB per collision) and the out-of-cache copies into them."
    )


def _explain(res: dict) -> dict[str, str]:
    """Where the time goes / why a target is missed, per target (from the measured numbers)."""
    t = res["targets"]
    cl, orc = res["classify"], res["oracle"]
    bsc = res["batch_scaling"]
    ops = res.get("numpy_op_ns", {})
    ns = 1e9 / cl["per_second"]
    nprof = res["profiles"]["classify"]["n"]
    opstxt = ", ".join(f"`{k}` {v:.2f}" for k, v in ops.items())
    e = {}
    e["classify_throughput"] = (
        f"{ns:.0f} ns per collision.  Per collision (profile of {nprof:.0e}, cProfile adds a little): "
        f"{_stages_text(res['profiles']['classify'], nprof)}.  "
        "`classify` works chunk by chunk: order the bodies, type them, sort the chunk by type, evaluate each "
        "type's thresholds (radii, reduced mass and radius, fractional powers) and its rule cascade with whole-array "
        "numpy operations, scatter back, add growth colours.  No single numpy operation dominates: the largest "
        "stage, the thresholds and cascades, is itself spread over about ten threshold functions and the "
        "rule cascade; the time is the sum of a few dozen elementwise passes.  For scale, on this machine "
        "one pass costs (ns per element, 65536 "
        f"doubles): {opstxt}."
        + ("" if t["classify_throughput"]["pass"] else
           f"  The target needs {1e9 / t['classify_throughput']['target']:.0f} ns, {ns - 1e9 / t['classify_throughput']['target']:.0f} ns less.")
        + (f"  The same code reaches {bsc['peak_per_second'] / 1e6:.1f} M/s on batches of {bsc['peak_batch']:.0e} "
           "(right panel of the chart): a batch of 1e7 also allocates and first touches ~0.5 GB of result "
           "arrays and works out of cache when it copies the chunks' results into them."
           if bsc["peak_per_second"] > cl["per_second"] * 1.03 else "")
    )
    need = orc["per_collision_s"] / 100 * 1e9
    e["classify_vs_scalar"] = (
        f"The oracle is plain Python at {orc['per_collision_s'] * 1e6:.2f} us per collision "
        f"({orc['per_second'] / 1e3:.0f} k/s): it computes only the thresholds of the collision's own panel and stops "
        "at the first rule that holds, so it is a lean scalar baseline.  The ratio is the vectorized per-collision "
        f"time ({ns:.0f} ns) against it: {orc['ratio']:.0f}x"
        + (f".  100x means {need:.0f} ns per collision ({100 / orc['per_collision_s'] / 1e6:.0f} M/s), "
           f"{ns / need:.1f}x faster than now.  The fractional powers alone (two cube roots for the radii, "
           "three powers for Eqs. S2_threshold/centrifugal: ~5 passes of `x ** (1/3)`, "
           f"{5 * ops.get('x ** (1/3)', float('nan')):.0f} ns) would take a large part of that budget, and every other "
           "stage of the table would have to nearly vanish; within numpy that is not realistic, a compiled "
           "kernel is (see below)."
           if not t["classify_vs_scalar"]["pass"] else ".")
        + f"  Agreement of the two on the subsample (type and outcome labels): {orc['agreement'] * 100:.2f}%."
    )
    no = res["outcome"]["n"]
    e["outcome_throughput"] = (
        f"{1e9 / res['outcome']['per_second']:.0f} ns per collision: `outcome` is `classify` plus the products of every "
        "branch (both outcomes of a probabilistic rule and the B1 breakup variant), each branch computed on the "
        f"collisions that have it.  Per collision: {_stages_text(res['profiles']['outcome'], res['profiles']['outcome']['n'])}."
        + _outcome_batch_note(bsc)
    )
    m = res["memory"]
    e["peak_memory_batch"] = (
        f"The CLI batch path holds one chunk of 100000 rows at a time: {m['cli_batch_peak_mib']:.0f} MiB peak for "
        f"{m['n']:.0e} collisions ({m['cli_input_mib']:.0f} MiB input, {m['cli_output_mib']:.0f} MiB output file), against "
        f"{m['cli_single_collision_peak_mib']:.0f} MiB for a single-collision command (the interpreter and imports).  "
        f"A library loop over caller-made chunks of 100000 peaks at {m['library_chunked_peak_mib']:.0f} MiB; one "
        f"`classify` call on all {m['n']:.0e} in-memory arrays at {m['library_whole_batch_peak_mib']:.0f} MiB (inputs "
        "and outputs are whole arrays; the temporaries stay chunked)."
    )
    pn = res["panels"]
    e["panel_2000"] = (
        f"Slowest panel {pn['slowest']} ({pn['slowest_median_s'] * 1e3:.0f} ms, median of {pn['repeats']}); "
        + ", ".join(f"{k} {v['median_s'] * 1e3:.0f}" for k, v in pn["per_panel"].items())
        + " ms.  Thresholds are computed once per mass row; per pixel only the rule comparisons and the growth lookup remain."
    )
    mp = res["profiles"].get("map_all")
    e["map_all_png"] = (
        f"{res['map_all']['median_s']:.2f} s wall for start-up, eight 1000 x 1000 panels, region labels, threshold "
        "lines, experiment boxes and the PNG"
        + (": " + "; ".join(f"{k} {v['seconds']:.2f} s ({v['share'] * 100:.0f}%)" for k, v in mp["stages"].items()) + "."
           if mp else " (quick mode: not profiled).")
    )
    st = res["startup"]
    e["startup_ratio"] = (
        f"Baseline `python -c \"import numpy, click, yaml, rich\"` {st['baseline_s'] * 1e3:.0f} ms; worst case "
        f"{st['worst']} at {st['worst_ratio']:.2f}x (median of {st.get('repeats', '?')} fresh processes, {st.get('source', '')})."
    )
    return e


def render_markdown(res: dict) -> str:
    mc = res["machine"]
    t = res["targets"]
    quick = res["mode"] == "quick"
    L = []
    L.append("# Performance")
    L.append("")
    L.append(
        "Generated by `python benchmarks/run.py` (this file, `benchmarks/results.json` and "
        "`figures/speed_accuracy.png` are rewritten on every full run; `--quick` is a smoke mode, "
        "`--out DIR` writes elsewhere).  The benchmark pins itself to one core and sets "
        "OMP/OPENBLAS/MKL_NUM_THREADS=1 before importing numpy.  Ratios are measured in the same run."
    )
    if quick:
        L.append("")
        L.append("**Quick mode: small sizes; the numbers are not comparable with the targets.**")
    L.append("")
    L.append(f"Machine: {mc['cpu']}, {mc['cores']} cores (pinned to {mc['pinned_to']}), {mc['memory_gb']} GB; "
             f"{mc['os']}; Python {mc['python']}, numpy {mc['numpy']}, matplotlib {mc['matplotlib']}, "
             f"click {mc['click']}, PyYAML {mc['pyyaml']}; dustmap {mc['dustmap']} ({mc['git_commit']}); {mc['date']}.  "
             f"Full run: {res['total_seconds']:.0f} s.")
    L.append("")
    L.append("## Targets")
    L.append("")
    L.append("| benchmark | measured | target | verdict | margin |")
    L.append("|---|---:|---:|:---:|---|")
    for key, v in t.items():
        op = ">=" if v["kind"] == "min" else "<"
        miss = f"; missed by a factor {v['missed_by_factor']:.2f}" if v["missed_by_factor"] else ""
        L.append(f"| {v['description']} | {_fmt(v['value'], v['unit'])} | {op} {_fmt(v['target'], v['unit'])} | "
                 f"{'pass' if v['pass'] else '**MISS**'} | {v['margin']}{miss} |")
    L.append("")
    cl = res["classify"]
    L.append("## What was measured")
    L.append("")
    L.append(f"* **Sample** ({cl['n']:.0e} collisions): {cl['sample']}  Type mix: "
             + ", ".join(f"{k} {v * 100:.1f}%" for k, v in cl["type_mix"].items())
             + ".  Outcome-label mix: " + ", ".join(f"{k} {v * 100:.1f}%" for k, v in cl["label_mix"].items()) + ".")
    L.append(f"* **Classification**: `dustmap.classify(m1, m2, v, phi1, phi2, params)` on the whole sample, best of "
             f"{len(cl['times_s'])}: {cl['best_s']:.3f} s ({', '.join(f'{x:.3f}' for x in cl['times_s'])} s).")
    o = res["oracle"]
    L.append(f"* **Scalar oracle** (`tests/oracle.py`, one collision per call) on the first {o['n']} collisions of "
             f"the same sample, best of 3: {o['per_collision_s'] * 1e6:.2f} us per collision.  Ratio to the vectorized "
             f"per-collision time of the 1e7 batch: {o['ratio']:.1f}x (at the oracle's batch of {o['n']}: "
             f"{o['ratio_at_oracle_batch']:.1f}x).  Agreement (type and outcome labels): {o['agreement'] * 100:.2f}%.")
    L.append(f"* **Outcome**: `dustmap.outcome` (all products) on the first {res['outcome']['n']:.0e} collisions, best of 3: "
             f"{res['outcome']['best_s']:.3f} s.")
    m = res["memory"]
    L.append(f"* **Peak memory**: {m['what']}.  Peak RSS {m['cli_batch_peak_mib']:.0f} MiB, {m['cli_batch_wall_s']:.1f} s wall "
             f"({m['cli_batch_per_second'] / 1e6:.2f} M collisions/s through the CLI including .npz I/O).  For comparison: "
             f"a single-collision command {m['cli_single_collision_peak_mib']:.0f} MiB; library loop over chunks of 100000 "
             f"{m['library_chunked_peak_mib']:.0f} MiB; one `classify` call on all {m['n']:.0e} in-memory arrays "
             f"{m['library_whole_batch_peak_mib']:.0f} MiB (not chunked by the caller, so not the target's case).")
    pn = res["panels"]
    L.append(f"* **Panels** at {pn['resolution']} x {pn['resolution']}: `compute_panel`, median of {pn['repeats']} per panel: "
             + ", ".join(f"{k} {v['median_s'] * 1e3:.0f} ms" for k, v in pn["per_panel"].items()) + ".")
    L.append(f"* **`dustmap map --all`**: {res['map_all']['command']} as a fresh process, median of "
             f"{len(res['map_all']['times_s'])} after a warm-up run: {res['map_all']['median_s']:.2f} s.")
    st = res["startup"]
    L.append(f"* **Start-up** ({st.get('source', '')}, median of {st.get('repeats', '?')} fresh processes, ratio to "
             f"`{st['baseline']}` = {st['baseline_s'] * 1e3:.0f} ms): "
             + ", ".join(f"{k} {st['ratios'][k]:.2f}x" for k in st["cases"] if k.startswith("dustmap")) + ".")
    L.append("")
    L.append("## Where the time goes")
    L.append("")
    ex = _explain(res)
    for key, v in t.items():
        L.append(f"* **{v['description']}** ({'met' if v['pass'] else 'missed'}). {ex[key]}")
    L.append("")
    for key, title in (("classify", "classify"), ("outcome", "outcome"), ("panel", "one panel"), ("map_all", "map --all")):
        pr = res["profiles"].get(key)
        if pr is None:
            continue
        L.append(f"### Profile: {title}")
        L.append("")
        L.append(_prof_table(pr))
        L.append("")
    L.extend(_proposals(res))
    if "accuracy" in res:
        L.extend(_accuracy_md(res))
    return "\n".join(L).rstrip() + "\n"


def _proposals(res: dict) -> list[str]:
    t = res["targets"]
    if t["classify_throughput"]["pass"] and t["classify_vs_scalar"]["pass"]:
        return []
    top = res["profiles"]["classify"]["top"][0]
    ops = res.get("numpy_op_ns", {})
    ns = 1e9 / res["classify"]["per_second"]
    gap = ns - 1e9 / t["classify_throughput"]["target"]
    L = [
        "### Missed classification target(s): what would close the gap",
        "",
        "The benchmark does not change the classification code.  In the profile no single function has more than "
        f"{top['share'] * 100:.0f}% of the own time (`{top['function'].split('(')[-1].rstrip(')')}`); the cost is the sum of "
        "many whole-array passes.  Options for the owner of `dustmap/classify.py` and `dustmap/panels.py`:",
        "",
    ]
    if not t["classify_throughput"]["pass"]:
        L.append(
            f"* 10 M/s: the gap is {gap:.0f} ns per collision, the cost of about {gap / ops.get('np.where(mask, x, y)', math.nan):.1f} "
            f"`np.where` or {gap / ops.get('x ** (1/3)', math.nan):.1f} `x ** (1/3)` passes (see the costs above).  Candidates from the stage table: input validation, body ordering "
            "(`order_bodies`: two `np.where` and two min/max), the growth colours, and the gathers and scatters "
            "of the sort by type.  Two other changes were tried once during development on this machine (not "
            "part of this run) and changed the throughput by 2% or less: a branch-free rule cascade "
            "(`np.maximum` over `condition * (K - k)`) in place of the `np.where` chain of `evaluate_panel`, and "
            "internal chunk sizes from 8192 to 1048576 instead of 65536."
        )
    if not t["classify_vs_scalar"]["pass"]:
        L.append(
            "* 100x the scalar oracle: trimming passes is not enough.  It needs a compiled per-collision kernel "
            "(numba, or a small C/Cython extension; a new dependency) that walks each collision's rule list with "
            "early exit, as the oracle does, and computes only the thresholds that the rules reach."
        )
    L.append("")
    return L


def _accuracy_md(res: dict) -> list[str]:
    a = res["accuracy"]
    L = ["## Speed against accuracy of the map computation", ""]
    L.append("![speed-accuracy chart](../figures/speed_accuracy.png)")
    L.append("")
    L.append(
        "Two ways to compute a panel: **raster** (`dustmap.maps.compute_panel`, every pixel evaluated) at "
        f"{', '.join(str(r) for r in a['raster_resolutions'])} pixels per axis, and **refine** "
        f"(`dustmap.maps.refine_panel`): a {a['refine_base']} x {a['refine_base']} raster, then only pixels with a differing "
        "neighbour are split 2 x 2 and evaluated, level after level (quadtree), with the same panel rules at the refined "
        "points; effective resolution "
        f"{a['refine_base']} x 2^levels, levels {a['refine_levels'][0]} ... {a['refine_levels'][-1]}.  Times are the median of "
        "several calls; refine's time is for the quadtree (`RefinedPanel`), without expanding it to a dense grid."
    )
    L.append("")
    L.append(
        f"**Reference**: {a['reference']['description']}, i.e. the region boundaries along each line to ~1e-13 of the "
        "axis.  **Misclassified fraction**: the share of the log-log panel area where the method's region (label, "
        "alternative, growth colour) differs from the exact one, computed exactly along each reference line "
        "(mean of the row and the column estimate; `area_uncertainty` in the JSON is half their difference). "
        "**Boundary error**: for every exact boundary point of the reference lines, the distance in dex in the "
        "(log10 v, log10 m) plane to the nearest boundary point of the method between the same two regions "
        "(the method's boundary points are its pixel rows' and columns' crossings); mean and maximum.  The JSON also "
        "has the one-dimensional version (|Δ log10 v| along each mass row, `err_row_*`), whose maximum is "
        "dominated by boundaries that run nearly parallel to the rows and therefore does not shrink with resolution."
    )
    L.append("")
    for name in [k for k in ("pP", "pC") if k in a["panels"]] + (["all"] if "all" in a else []):
        data = a["all"] if name == "all" else a["panels"][name]
        title = "all eight panels (times summed, accuracy averaged, max over panels)" if name == "all" else f"panel {name}"
        L.append(f"**{title}**")
        L.append("")
        L.append("| method | pixels/axis | time | evaluations | misclassified | boundary error mean / max [dex] |")
        L.append("|---|---:|---:|---:|---:|---:|")
        for method in ("raster", "refine"):
            for r in data[method]:
                L.append(
                    f"| {method} | {r['resolution']} | {r['seconds'] * 1e3:.1f} ms | {r['evaluations']:.3g} | "
                    f"{r['misclassified']:.2e} | {r['err_mean_dex']:.2g} / {r['err_max_dex']:.2g} |"
                )
        L.append("")
    L.extend(_accuracy_summary(res))
    return L


def _accuracy_summary(res: dict) -> list[str]:
    a = res["accuracy"]
    data = a.get("all") or a["panels"][next(iter(a["panels"]))]
    ras, ref = data["raster"], data["refine"]
    by_res = {r["resolution"]: r for r in ras}
    L = ["**Reading the chart.**"]
    txt = []
    best_r = ras[-1]
    match = [r for r in ref if r["misclassified"] <= best_r["misclassified"] * 1.05]
    if match:
        r0 = match[0]
        txt.append(
            ("For all panels together, t" if "all" in a else "T")
            + f"he finest raster ({best_r['resolution']} pixels per axis, {best_r['seconds']:.2f} s) misclassifies "
            f"{best_r['misclassified']:.1e} of the area; refinement reaches that accuracy at effective resolution "
            f"{r0['resolution']} in {r0['seconds']:.3f} s ({best_r['seconds'] / r0['seconds']:.0f}x faster, with "
            f"{r0['evaluations'] / best_r['evaluations'] * 100:.1f}% of the evaluations)."
        )
    fin = ref[-1]
    txt.append(
        f"At its finest level ({fin['resolution']}) refinement gives {fin['misclassified']:.1e} misclassified and "
        f"{fin['err_mean_dex'] * 1e3:.2f} mdex mean boundary error in {fin['seconds']:.3f} s."
    )
    speed = [(r["resolution"], by_res[r["resolution"]]["seconds"] / r["seconds"]) for r in ref if r["resolution"] in by_res]
    faster = [n for n, x in speed if x > 1.0]
    if speed:
        txt.append(
            "Speed-up of refinement over the raster at equal resolution: "
            + ", ".join(f"{n}: {x:.1f}x" for n, x in speed if n >= 256)
            + (f"; refinement is the faster method from {faster[0]} pixels per axis on." if faster else ".")
        )
    r_lo, r_hi = ras[0], ras[-1]
    order = math.log(r_lo["misclassified"] / r_hi["misclassified"]) / math.log(r_hi["resolution"] / r_lo["resolution"])
    txt.append(
        f"Both methods give the same map where refinement found every boundary, and the error falls as "
        f"resolution^-{order:.2f} (a boundary is displaced by up to half a pixel; for the thresholds at constant "
        "velocity the displacement depends on where the threshold falls within a pixel, so the curves are not "
        "smooth).  Raster time grows with the area (resolution^2), refinement time with the boundary length "
        "(resolution).  The risk of refinement is a feature that no pixel centre of the coarse grid sees: it is "
        "missed entirely rather than displaced (the open markers: the worst boundary point)."
    )
    pans = a["panels"]
    k0, k1 = 0, len(next(iter(pans.values()))["raster"]) - 1
    rmax0 = max(pans[p]["raster"][k0]["err_row_max_dex"] for p in pans)
    rmax1 = max(pans[p]["raster"][k1]["err_row_max_dex"] for p in pans)
    unc = max(r["area_uncertainty"] for p in pans for m in ("raster", "refine") for r in pans[p][m])
    txt.append(
        f"The reference's own uncertainty of the misclassified fraction is at most {unc:.1e} (half the "
        "difference of the row and column estimates, from boundaries parallel to the scan lines), so the finest "
        "values are known to about that."
    )
    txt.append(
        "The one-dimensional error along mass rows (`err_row_*` in the JSON) has a maximum that does not fall "
        f"with resolution ({rmax0:.2f} dex at {ras[0]['resolution']} and {rmax1:.2f} dex at {ras[-1]['resolution']} "
        "pixels, worst panel): near a boundary that runs almost parallel to the rows, a small displacement is a "
        "large velocity difference.  The two-dimensional distance of the chart has no such artefact."
    )
    bs = res["batch_scaling"]
    rows = bs["classify"]
    near = [r["batch"] for r in rows if r["per_second"] >= 0.9 * bs["peak_per_second"]]
    txt.append(
        f"Right: a `classify` call costs {bs['overhead_per_call_s'] * 1e6:.0f} us however small.  The per-call "
        f"overhead is more than half of the time below about {bs['half_peak_batch']:.0f} collisions per call "
        f"(where throughput is half its peak of {bs['peak_per_second'] / 1e6:.1f} M/s, reached at "
        f"{bs['peak_batch']:.0e} per call)"
        + (f"; throughput is within 10% of the peak from {near[0]:.0e} collisions per call on." if near else ".")
    )
    L.append(" ".join(txt))
    L.append("")
    return L


if __name__ == "__main__":
    sys.exit(main())

"""Shared pieces of the benchmark suite: the sample, timing, machine description, profiles, verdicts.

Importing this module does not pin the process; ``benchmarks/run.py`` pins
itself to one core and sets the thread counts before numpy is imported.
"""

from __future__ import annotations

import cProfile
import datetime as _dt
import io
import math
import os
import platform
import pstats
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import dustmap

REPO = Path(__file__).resolve().parent.parent
CLI = "import sys; from dustmap.cli import main; sys.exit(main(prog_name='dustmap'))"
PINNED: str | None = None  # set by run.py after pinning

__all__ = [
    "REPO",
    "CLI",
    "RSS_CLI",
    "RSS_LIB",
    "log",
    "make_sample",
    "best_of",
    "machine",
    "profile",
    "numpy_op_costs",
    "verdict",
    "run_rss",
    "child_env",
    "clean",
]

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
RSS_CLI = _PEAK + (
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
RSS_LIB = _PEAK + (
    "import sys\n"
    "sys.path.insert(0, {repo!r})\n"
    "from benchmarks.common import make_sample\n"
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


def child_env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    return env


def clean(x):
    """JSON-safe copy (tuples to lists, numpy scalars to floats, NaN/inf to None)."""
    if isinstance(x, dict):
        return {str(k): clean(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [clean(v) for v in x]
    if isinstance(x, (np.floating, float)):
        f = float(x)
        return f if math.isfinite(f) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x

"""The compiled kernel (numba, ``dustmap[fast]``): exactly classify's numpy path, its dispatch and its cache.

Skipped where numba is not installed; tests/model/test_kernel_source.py runs the
same generated code as plain Python everywhere.  The kernel is compiled once
per session into a fresh cache folder (what CI pays on a new machine).
"""

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
from test_kernel_source import assert_same
from test_regression import golden_grid
from test_param_sweep import CASES, DEFAULT, collision_batch
from test_scalar_path import _stability_points

pytest.importorskip("numba", reason="the compiled kernel needs numba (pip install 'dustmap[fast]')")

import dustmap  # noqa: E402
from dustmap import Pairs, classify  # noqa: E402
from dustmap.model import kernel  # noqa: E402
from dustmap.model import kernel_source as ks  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))
from benchmarks.common import make_sample  # noqa: E402


@pytest.fixture(scope="session")
def compiled(tmp_path_factory):
    """The kernel, compiled into a fresh cache folder for this session."""
    folder = tmp_path_factory.mktemp("kernel-cache")
    old = os.environ.get("DUSTMAP_CACHE_DIR")
    os.environ["DUSTMAP_CACHE_DIR"] = str(folder)
    kernel._STATE["module"] = None
    try:
        yield kernel.load(), folder
    finally:
        if old is None:
            os.environ.pop("DUSTMAP_CACHE_DIR", None)
        else:
            os.environ["DUSTMAP_CACHE_DIR"] = old


def both(monkeypatch, *args, **kw):
    """(kernel, numpy) results of classify for the same arguments."""
    monkeypatch.setenv("DUSTMAP_KERNEL", "numba")
    a = classify(*args, **kw)
    monkeypatch.setenv("DUSTMAP_KERNEL", "numpy")
    return a, classify(*args, **kw)


def check(monkeypatch, *args, **kw):
    a, b = both(monkeypatch, *args, **kw)
    assert_same(a, b)
    return a


def test_golden_grid(compiled, monkeypatch, params):
    check(monkeypatch, *golden_grid(), params)


def test_stability_cases(compiled, monkeypatch, params):
    check(monkeypatch, *np.array(list(_stability_points(params))).T, params)


def test_one_million_random(compiled, monkeypatch, params):
    check(monkeypatch, *make_sample(1_000_000, seed=9), params)


def test_at_every_threshold_and_its_neighbours(compiled, monkeypatch, params):
    # the velocities where an outcome changes (the breakpoints of dustmap.Pairs) and the floats beside them
    m1, m2, v, phi1, phi2 = make_sample(200_000, seed=21)
    t = Pairs(m1, m2, phi1, phi2, params)._table
    rng = np.random.default_rng(2)
    at = t.bp[rng.integers(0, t.k, v.size), np.arange(v.size)]
    at = np.where(np.isfinite(at) & (at >= 1e-30) & (at <= 1e30), at, v)
    for w in (at, np.nextafter(at, 0), np.nextafter(at, np.inf), at * (1 + 1e-12), at * (1 - 1e-12)):
        check(monkeypatch, m1, m2, w, phi1, phi2, params)


@pytest.mark.parametrize(
    "over",
    [{"s2_phi": "mean", "b1_breakup_body": "target"}, {"s2_phi": "projectile", "b1_breakup_body": "projectile"}, {"s2_phi": "target"},
     {"exp18_p_stick": 0.0}, {"exp18_p_stick": 1.0}, {"epsilon": 0.2, "T": 1e-2, "r_m": 1000.0},
     {"exp18_polygon_v": (30.0, 300.0, 3000.0, 100.0), "exp18_polygon_m": (1e-9, 1e-9, 1e-5, 1e-4)}],
)  # fmt: skip
def test_other_parameters(compiled, monkeypatch, params, over):
    p = params.replace(**over)
    m1, m2, v, phi1, phi2 = make_sample(100_000, seed=13)
    check(monkeypatch, m1, m2, v, phi1, phi2, p)
    check(monkeypatch, m1, m2, v, phi1, phi2, p, r_m=100.0)


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_parameter_sweep(compiled, monkeypatch, case):
    # every parameter at both ends of its range, every choice, other polygons: over the whole input domain
    p = DEFAULT.replace(**case[1])
    check(monkeypatch, *collision_batch(p, n_random=5_000), p)


def test_domain_corners(compiled, monkeypatch, params):
    m = np.array([1e-30, 1e-12, 1.0, 1e2, 1e30])
    v = np.array([1e-30, 1e-4, 1.0, 1e4, 1e30])
    phi = np.array([1e-30, 1e-3, params.phi_c, 0.99, 1.0])
    g = [x.ravel() for x in np.meshgrid(m, m, v, phi, phi, indexing="ij")]
    check(monkeypatch, *g, params)
    check(monkeypatch, *g, params.replace(G=1.0, E0=1e-4, a0=1e-7, epsilon=1e-3, T=1e10, rho0=0.1, E_t=1e10, E_min=1e-8, gamma=1e-6))
    check(monkeypatch, *g, params.replace(G=1e12, E0=1e-12, a0=1e-2, epsilon=1.0, T=1e-3, rho0=30.0, E_t=1.0, E_min=1e4, gamma=10.0))


def test_shapes_dtypes_and_broadcasting(compiled, monkeypatch, params):
    m = np.logspace(-12, 2, 40)
    c = check(monkeypatch, m[:, None], m[None, :], 30.0, 0.15, np.float32(0.64), params)
    assert c.label.shape == (40, 40)
    check(monkeypatch, m.astype(np.float32), 1.0, np.arange(1, 41), 0.3, 0.3, params)
    check(monkeypatch, np.ones((0, 3)), 1.0, 1.0, 0.5, 0.5, params)
    check(monkeypatch, m[::2], m[1::2], np.full(20, 50.0), 0.2, 0.7, params)  # non-contiguous inputs


def test_many_open_collisions(compiled, monkeypatch, params):
    # light pC inside the polygon's box: every one needs numpy's flags; the compact buffers grow
    rng = np.random.default_rng(3)
    mp = 10 ** rng.uniform(-8, -5, 100_000)
    check(monkeypatch, mp, mp * 1e6, 10 ** rng.uniform(1.5, 2.6, mp.size), 0.15, 0.64, params)


@pytest.mark.parametrize("pos, bad, message", [(0, -1.0, "m1 must be > 0 g"), (2, np.nan, "v must be finite"), (4, 1.5, "phi2 must lie in"), (1, 1e31, "m2 = 1e\\+31 g lies outside")])
def test_invalid_inputs_raise_as_numpy(compiled, monkeypatch, params, pos, bad, message):
    args = [np.full(5000, x) for x in (1e-3, 1.0, 10.0, 0.3, 0.6)]
    args[pos][1234] = bad
    for mode in ("numba", "numpy"):
        monkeypatch.setenv("DUSTMAP_KERNEL", mode)
        with pytest.raises(dustmap.InputError, match=message + ".*first at index 1234"):
            classify(*args, params)


def test_outcome_uses_the_kernel_too(compiled, monkeypatch, params):
    args = make_sample(20_000, seed=4)
    monkeypatch.setenv("DUSTMAP_KERNEL", "numba")
    a = dustmap.outcome(*args, params)
    monkeypatch.setenv("DUSTMAP_KERNEL", "numpy")
    b = dustmap.outcome(*args, params)
    assert_same(a.classification, b.classification)
    np.testing.assert_array_equal(a.primary.mass, b.primary.mass)


def test_the_loop_is_vectorized(compiled):
    mod, _ = compiled
    ir = mod._block.inspect_llvm(mod._block.signatures[0])
    assert " x double>" in ir  # SIMD: LLVM vectorized the branch-free loop over collisions


# --------------------------------------------------------------------------
# dispatch and cache
# --------------------------------------------------------------------------
def test_modes(monkeypatch):
    monkeypatch.setenv("DUSTMAP_KERNEL", "numpy")
    assert not kernel.wanted(10**9)
    monkeypatch.setenv("DUSTMAP_KERNEL", "numba")
    assert kernel.wanted(1)
    monkeypatch.setenv("DUSTMAP_KERNEL", "fast")
    with pytest.raises(ValueError, match="DUSTMAP_KERNEL='fast': expected one of auto, numpy, numba"):
        kernel.wanted(1)


def test_auto_thresholds(compiled, monkeypatch):
    monkeypatch.delenv("DUSTMAP_KERNEL", raising=False)
    assert kernel.loaded()
    assert not kernel.wanted(kernel.WARM_MIN - 1) and kernel.wanted(kernel.WARM_MIN)
    monkeypatch.setitem(kernel._STATE, "module", None)
    monkeypatch.setitem(kernel._STATE, "installed", False)  # as without numba
    assert not kernel.wanted(10 * kernel.COLD_MIN)


def test_cache_is_content_addressed(compiled, tmp_path, monkeypatch):
    _, folder = compiled
    files = list((folder / "kernels").glob("dustmap_kernel_*.py"))
    assert len(files) == 1 and files[0].read_text() == ks.kernel_source()
    monkeypatch.setenv("DUSTMAP_CACHE_DIR", str(tmp_path))
    a = kernel._module_file("x = 1\n", "numba 1")
    assert a == kernel._module_file("x = 1\n", "numba 1") and a.read_text() == "x = 1\n"
    assert kernel._module_file("x = 2\n", "numba 1") != a  # another source: another module, another numba cache
    assert kernel._module_file("x = 1\n", "numba 2") != a


def test_unusable_cache_falls_back_to_a_temporary_folder(monkeypatch, tmp_path):
    blocked = tmp_path / "a-file"
    blocked.write_text("")  # the cache folder cannot be created
    monkeypatch.setenv("DUSTMAP_CACHE_DIR", str(blocked))
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    path = kernel._module_file("x = 3\n", "t")
    assert path.read_text() == "x = 3\n" and blocked not in path.parents


def test_second_process_loads_from_the_cache(compiled):
    _, folder = compiled
    code = "import time; t = time.perf_counter(); from dustmap.model import kernel; kernel.load(); print(time.perf_counter() - t)"
    env = dict(os.environ, DUSTMAP_CACHE_DIR=str(folder), PYTHONPATH=str(REPO))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    index = list((folder / "kernels" / "__pycache__").glob("*.nbi"))
    assert index, "numba wrote no cache index"


# --------------------------------------------------------------------------
# dustmap.Pairs with the compiled pass
# --------------------------------------------------------------------------
def _pairs_both(monkeypatch, pairs, w):
    monkeypatch.setenv("DUSTMAP_KERNEL", "numba")
    a = pairs.classify(w)
    monkeypatch.setenv("DUSTMAP_KERNEL", "numpy")
    return a, pairs.classify(w)


@pytest.mark.parametrize("over", [{}, {"exp18_p_stick": 0.0}, {"s2_phi": "mean", "r_m": 1000.0}, {"exp18_polygon_v": (30.0, 300.0, 3000.0, 100.0), "exp18_polygon_m": (1e-9, 1e-9, 1e-5, 1e-4)}])
def test_pairs_pass(compiled, monkeypatch, params, over):
    p = params.replace(**over)
    m1, m2, v, phi1, phi2 = make_sample(300_000, seed=23)
    pairs = Pairs(m1, m2, phi1, phi2, p)
    t = pairs._table
    rng = np.random.default_rng(4)
    at = t.bp[rng.integers(0, max(t.k, 1), v.size), np.arange(v.size)] if t.k else v
    at = np.where(np.isfinite(at) & (at >= 1e-30) & (at <= 1e30), at, v)
    for w in (v, 10 ** rng.uniform(-4, 4, v.size), at, np.nextafter(at, 0), np.nextafter(at, np.inf)):
        assert_same(*_pairs_both(monkeypatch, pairs, w))
    assert t.compiled is not None and t.polygon is not None and t.polygon.f.size > 0  # polygon pairs went through the pass


def test_pairs_pass_within_float32_of_breakpoints_and_in_guard_bands(compiled, monkeypatch, params):
    # the compiled pass compares float32 bits: velocities on both sides of the float32 roundings of the
    # breakpoints, within one float32 step (redone in float64), and in the polygon crossings' bands
    from test_pairs_pass import at_breakpoints, near_crossings

    m1, m2, v, phi1, phi2 = make_sample(200_000, seed=29)
    pairs = Pairs(m1, m2, phi1, phi2, params)
    rng = np.random.default_rng(11)
    at = at_breakpoints(pairs._table, v, rng)
    b32 = at.astype(np.float32).astype(float)
    ws = [b32, np.nextafter(b32, 0), np.nextafter(b32, np.inf), at * (1 + 6e-8), at * (1 - 6e-8), at * (1 + 2.4e-7), at * (1 - 2.4e-7)]
    for w in ws + near_crossings(pairs._table, v, rng):
        w = np.clip(w, 1e-30, 1e30)
        a, b = _pairs_both(monkeypatch, pairs, w)
        assert_same(a, b)
        assert_same(a, classify(m1, m2, w, phi1, phi2, params))


def test_pairs_golden_grid_and_stability(compiled, monkeypatch, params):
    for args in (golden_grid(), np.array(list(_stability_points(params))).T):
        m1, m2, v, phi1, phi2 = args
        assert_same(*_pairs_both(monkeypatch, Pairs(m1, m2, phi1, phi2, params), v))


def test_pairs_auto_loads_the_kernel_after_enough_work(compiled, monkeypatch, params):
    monkeypatch.delenv("DUSTMAP_KERNEL", raising=False)
    m1, m2, v, phi1, phi2 = make_sample(1000, seed=1)
    pairs = Pairs(m1, m2, phi1, phi2, params)
    monkeypatch.setitem(kernel._STATE, "module", None)  # as in a fresh process
    monkeypatch.setattr(kernel, "PAIRS_COLD_MIN", 2500)
    pairs.classify(v), pairs.classify(v)
    assert pairs._table.compiled is None and not kernel.loaded()
    pairs.classify(v)  # 3000 pair classifications: the kernel is loaded and used
    assert pairs._table.compiled is not None and kernel.loaded()


def test_read_only_inputs(compiled, monkeypatch, params):
    args = [np.ascontiguousarray(x) for x in make_sample(10_000, seed=6)]
    for a in args:
        a.setflags(write=False)
    check(monkeypatch, *args, params)
    m1, m2, v, phi1, phi2 = args
    assert_same(*_pairs_both(monkeypatch, Pairs(m1, m2, phi1, phi2, params), v))

"""dustmap.Pairs' numpy pass (dustmap/model/pairs_pass.py): the same as classify at every velocity that can tell.

The pass decides each pair by the XOR of its breakpoint rows whose ``v >= bp``
holds, takes the polygon pairs' count from log10 v inside a crossing's guard
band, and does small rows, the polygon pairs and the probabilities chunk by
chunk.  These tests put velocities where each of those could go wrong: at
every breakpoint and the floats beside it, at the edges of and inside the
guard bands, on chunk boundaries (tiny chunks), with the sparse rows forced,
for broadcast shapes and with ``out`` reused across calls.
"""

import numpy as np
import pytest
from test_pairs import assert_same_classification
from test_regression import golden_grid
from test_scalar_path import _stability_points

from dustmap import InputError, Pairs, classify
from dustmap.model import pairs_pass

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks.common import make_sample  # noqa: E402


@pytest.fixture(autouse=True)
def numpy_pass(monkeypatch):
    monkeypatch.setenv("DUSTMAP_KERNEL", "numpy")


def at_breakpoints(t, v, rng):
    """For each pair one of its breakpoints (v where it has none), kept inside the accepted range."""
    if not t.k:
        return v
    at = t.bp[rng.integers(0, t.k, v.size), np.arange(v.size)]
    return np.where(np.isfinite(at) & (at >= 1e-30) & (at <= 1e30), at, v)


def near_crossings(t, v, rng):
    """For each polygon pair a velocity at, beside or inside a crossing's guard band; v elsewhere."""
    w = v.copy()
    poly = t.polygon
    if poly is None or not poly.e:
        return [w]
    e = rng.integers(0, poly.e, poly.f.size)
    cols = np.arange(poly.f.size)
    lo, hi = poly.lo[e, cols], poly.hi[e, cols]
    b = np.sqrt(lo * hi)
    out = []
    for x in (lo, hi, np.nextafter(lo, 0), np.nextafter(hi, 0), b, 10 ** poly.xc[e, cols], b * (1 + 5e-10), b * (1 - 5e-10)):
        w = v.copy()
        ok = np.isfinite(x)
        w[poly.f[ok]] = x[ok]
        out.append(w)
    return out


def check_many(pairs, args, velocities, params, r_m=None):
    m1, m2, phi1, phi2 = args
    out = pairs.empty()
    for w in velocities:
        want = classify(m1, m2, w, phi1, phi2, params, r_m)
        assert_same_classification(pairs.classify(w), want)
        assert_same_classification(pairs.classify(w, out=out), want)  # the same out, call after call


def test_random_pairs_at_breakpoints_and_beside(params):
    m1, m2, v, phi1, phi2 = make_sample(100_000, seed=31)
    pairs = Pairs(m1, m2, phi1, phi2, params)
    rng = np.random.default_rng(5)
    at = at_breakpoints(pairs._table, v, rng)
    ws = [10 ** rng.uniform(-4, 4, v.size), at, np.nextafter(at, 0), np.nextafter(at, np.inf), at * (1 + 1e-9), at * (1 - 1e-9)]
    check_many(pairs, (m1, m2, phi1, phi2), ws, params)


def test_polygon_guard_bands(params):
    # light pC pairs: velocities on the edges of each crossing's band, inside it, at 10^x itself
    m1, m2, v, phi1, phi2 = make_sample(100_000, seed=37)
    pairs = Pairs(m1, m2, phi1, phi2, params)
    assert pairs._table.polygon is not None and pairs._table.polygon.f.size > 1000
    check_many(pairs, (m1, m2, phi1, phi2), near_crossings(pairs._table, v, np.random.default_rng(6)), params)


@pytest.mark.parametrize("over", [{}, {"exp18_polygon_v": (30.0, 300.0, 3000.0, 100.0), "exp18_polygon_m": (1e-9, 1e-9, 1e-5, 1e-4)}, {"exp18_p_stick": 0.0}])
def test_small_chunks_and_sparse_rows(params, monkeypatch, over):
    # many chunks (subsets cut at chunk boundaries) and every row but the first done as a sparse row
    p = params.replace(**over)
    monkeypatch.setattr(pairs_pass, "CHUNK", 1000)
    monkeypatch.setattr(pairs_pass, "SPARSE", 0.99)
    m1, m2, v, phi1, phi2 = make_sample(20_011, seed=41)
    pairs = Pairs(m1, m2, phi1, phi2, p)
    rng = np.random.default_rng(7)
    at = at_breakpoints(pairs._table, v, rng)
    ws = [v, at, np.nextafter(at, 0), np.nextafter(at, np.inf)] + near_crossings(pairs._table, v, rng)
    check_many(pairs, (m1, m2, phi1, phi2), ws, p)
    assert pairs._table.plan.chunk == 1000 and pairs._table.plan.sparse


def test_golden_grid_and_stability_at_every_breakpoint(params):
    for m1, m2, v, phi1, phi2 in (golden_grid(), np.array(list(_stability_points(params))).T):
        pairs = Pairs(m1, m2, phi1, phi2, params)
        rng = np.random.default_rng(8)
        at = at_breakpoints(pairs._table, v, rng)
        check_many(pairs, (m1, m2, phi1, phi2), [v, at, np.nextafter(at, 0), np.nextafter(at, np.inf)], params)


def test_grid_shaped_pairs_and_velocities(params):
    # a DustPy-like (Nr, Nm, Nm) grid; velocities of the full shape, of a broadcastable shape, a scalar
    nr, nm = 3, 40
    m = np.logspace(-12, 2, nm)
    phi = np.where(m < 1e-6, 0.64, 0.15) * np.linspace(0.5, 1.0, nr)[:, None]
    m1, m2 = m[None, :, None], m[None, None, :]
    phi1, phi2 = phi[:, :, None], phi[:, None, :]
    pairs = Pairs(m1, m2, phi1, phi2, params)
    assert pairs.shape == (nr, nm, nm)
    full = np.broadcast_to(m1, pairs.shape)
    rng = np.random.default_rng(9)
    for v in (10 ** rng.uniform(-4, 4, (nr, nm, nm)), 10 ** rng.uniform(-4, 4, (nm, nm)), 10 ** rng.uniform(-4, 4, (nr, 1, 1)), 42.0):
        want = classify(full, np.broadcast_to(m2, pairs.shape), np.broadcast_to(v, pairs.shape), np.broadcast_to(phi1, pairs.shape), np.broadcast_to(phi2, pairs.shape), params)
        assert_same_classification(pairs.classify(v), want)


def test_velocity_arrays_of_any_layout(params):
    m1, m2, v, phi1, phi2 = make_sample(5_000, seed=43)
    pairs = Pairs(m1, m2, phi1, phi2, params)
    want = classify(m1, m2, v, phi1, phi2, params)
    strided = np.repeat(v, 2)[::2]
    readonly = v.copy()
    readonly.setflags(write=False)
    for w in (strided, readonly, list(v)):
        assert_same_classification(pairs.classify(w), want)
    v32 = v.astype(np.float32)
    assert_same_classification(pairs.classify(v32), classify(m1, m2, v32, phi1, phi2, params))


def test_out_is_independent_of_the_velocities_passed(params):
    # the result owns its arrays: changing v afterwards, or the next call without out, leaves it alone
    m1, m2, v, phi1, phi2 = make_sample(5_000, seed=47)
    pairs = Pairs(m1, m2, phi1, phi2, params)
    w = v.copy()
    first = pairs.classify(w)
    keep = {k: getattr(first, k).copy() for k in ("label", "alt_label", "p_label", "growth", "alt_growth", "v")}
    w *= 7.0
    second = pairs.classify(w)
    for k, x in keep.items():
        np.testing.assert_array_equal(getattr(first, k), x, err_msg=k)
        assert getattr(second, k) is not getattr(first, k)
    out = pairs.empty()
    pairs.classify(v, out=out)
    assert not np.shares_memory(out.v, v)


def test_a_bad_velocity_in_a_late_chunk(params, monkeypatch):
    monkeypatch.setattr(pairs_pass, "CHUNK", 1000)
    m1, m2, v, phi1, phi2 = make_sample(5_000, seed=53)
    pairs = Pairs(m1, m2, phi1, phi2, params)
    for bad, message in ((np.nan, "v must be finite"), (-2.0, "v must be > 0"), (1e31, "outside the supported range")):
        w = v.copy()
        w[4321] = bad
        with pytest.raises(InputError, match=message):
            pairs.classify(w, out=pairs.empty())
        with pytest.raises(InputError, match="first at index 4321"):
            pairs.classify(w)


def test_the_table_layout(params):
    # each pair's outputs at interval j are p0 ^ x[0] ^ ... ^ x[j-1]; +inf breakpoints carry no change
    m1, m2, v, phi1, phi2 = make_sample(20_000, seed=59)
    t = Pairs(m1, m2, phi1, phi2, params)._table
    assert t.p0.dtype == t.x.dtype == np.uint8 and t.x.shape == (t.k, 2, t.n)
    assert np.all(t.bp[1:] >= t.bp[:-1])  # ascending, the +inf padding last
    assert not np.any(t.x[np.broadcast_to(~np.isfinite(t.bp)[:, None, :], t.x.shape)])
    assert np.all(t.pval != 1.0) and np.all(np.diff(t.pidx) > 0)


def test_chunks_without_a_row_and_the_lowest_outcome_read_or_broadcast(params, monkeypatch):
    # pairs sorted by their number of breakpoints: the first chunks fill no high row (skipped there);
    # each chunk's lowest-interval outcome broadcast from one column or read per pair gives the same
    monkeypatch.setattr(pairs_pass, "CHUNK", 1000)
    m1, m2, v, phi1, phi2 = make_sample(20_000, seed=61)
    t = Pairs(m1, m2, phi1, phi2, params)._table
    order = np.argsort(np.isfinite(t.bp).sum(axis=0), kind="stable")
    args = [x[order] for x in (m1, m2, phi1, phi2)]
    pairs = Pairs(*args, params)
    rng = np.random.default_rng(10)
    at = at_breakpoints(pairs._table, v[order], rng)
    ws = [v[order], at, np.nextafter(at, 0), np.nextafter(at, np.inf)]
    check_many(pairs, args, ws, params)
    plan = pairs._table.plan
    assert plan.chunk == 1000 and len(plan.rows[0]) < len(plan.dense) and plan.rows[-1] == plan.dense
    assert all(p is not None for p in plan.p0)
    plan.p0 = [None] * len(plan.p0)  # every chunk reads table.p0
    check_many(pairs, args, ws, params)

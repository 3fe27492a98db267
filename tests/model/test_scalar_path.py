"""The scalar path (one collision of Python floats) against the vectorized path.

Labels, types, alternatives, growth colours and probabilities must be the
same bits; so must every product (the products code is shared and uses
numpy's transcendental functions on floats, dustmap/model/xmath.py).  Drift
between the scalar path's math thresholds and dustmap/model/physics.py fails
here: each is compared with PanelInputs to 1e-14, and the whole path on the
golden grid, on every stability case and on 1e5 random collisions.  The
shortcuts of the scalar path are checked one by one: the quantities it runs
with PanelInputs' own functions (SAME_ON_FLOATS), the per-type growth table,
xmath.choose (one equation for a float, both for arrays), the precomputed
polygon edges, the per-set constants and the branch arrays (each its own).
"""

import math
import sys
from pathlib import Path

import numpy as np
import pytest
from test_regression import golden_grid
from test_stability import EPS, EXACT, MASS_THRESHOLDS, VELOCITY_THRESHOLDS

import dustmap
from dustmap import classify, outcome
from dustmap.model import physics as ph
from dustmap.model import scalar as sc
from dustmap.model import xmath as xm
from dustmap.model.panels import PanelInputs

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks.common import make_sample  # noqa: E402

CFIELDS = ("ctype", "label", "alt_label", "p_label", "growth", "alt_growth", "breakup_is_target", "first_is_projectile", "mp", "mt", "phip", "phit", "v")
PFIELDS = ("mass", "phi", "frag_mass", "frag_largest", "frag_phi", "mass_transferred", "mass_eroded", "target_mass_change")


def _same(a, b, what):
    a, b = np.asarray(a), np.asarray(b)
    assert a.dtype == b.dtype, what
    assert np.array_equal(a, b), (what, a, b)


def check_scalar_equals_vector(m1, m2, v, phi1, phi2, params, products=False, r_m=None):
    """Every collision through the scalar path equals the batch result, bit for bit."""
    batch = (outcome if products else classify)(m1, m2, v, phi1, phi2, params, r_m)
    bc = batch.classification if products else batch
    cols = [np.asarray(x, dtype=float).tolist() for x in (m1, m2, v, phi1, phi2)]
    ones = [(outcome if products else classify)(*args, params, r_m) for args in zip(*cols)]
    ocs = [o.classification for o in ones] if products else ones
    for f in CFIELDS:
        got = [getattr(o, f) for o in ocs]
        assert all(type(x) is type(got[0]) for x in got), f
        _same(np.array(got), getattr(bc, f), f)
    if products:
        for branch in ("primary", "alternative", "breakup"):
            for f in PFIELDS:
                _same(np.array([getattr(getattr(o, branch), f) for o in ones]), getattr(getattr(batch, branch), f), (branch, f))


def test_golden_grid(params):
    check_scalar_equals_vector(*golden_grid(), params, products=True)


def _stability_points(params):
    for _, mp, mt, phip, phit, vfn, _, _ in VELOCITY_THRESHOLDS:
        vt = vfn(params)
        for v in (vt * (1 - EPS), vt, vt * (1 + EPS)):
            yield mp, mt, v, phip, phit
    for _, mfn, v, ratio, phip, phit, _, _ in MASS_THRESHOLDS:
        m = mfn(params)
        for mm in (m * (1 - EPS), m, m * (1 + EPS)):
            yield mm, mm * ratio, v, phip, phit
    for _, mp, mt, phip, phit, v, _, _ in EXACT:
        yield mp, mt, v, phip, phit
    xs = np.log10(params.exp18_polygon_v)
    ys = np.log10(params.exp18_polygon_m)
    n = len(xs)
    for i in range(n):  # polygon edges and vertices, both sides
        for t in (0.0, 0.25, 0.5, 0.75):
            lm = ys[i] + t * (ys[(i + 1) % n] - ys[i])
            lv = xs[i] + t * (xs[(i + 1) % n] - xs[i])
            for f in (1 - EPS, 1.0, 1 + EPS):
                yield 10**lm, 10**lm * 1e6, 10**lv * f, 0.15, 0.64


def test_stability_cases(params):
    pts = np.array(list(_stability_points(params)))
    check_scalar_equals_vector(*pts.T, params, products=True)


def test_exactly_on_approximate_thresholds(params):
    # v exactly at numpy's v_S2 / v_cent / v_S3: the guarded comparison defers to numpy's bits
    mp, mt, phip, phit = 1e-3, 2e-3, 0.15, 0.15
    c = PanelInputs(np.array([mp]), np.array([mt]), np.array([1.0]), np.array([phip]), np.array([phit]), params)
    vs = [float(c.v_s2[0]), float(np.nextafter(c.v_s2[0], 0)), float(np.nextafter(c.v_s2[0], 1e9))]
    v3 = float(ph.v_s3_porous(np.array([1e-2]), np.array([0.15]), params)[0])
    pts = [(mp, mt, v, phip, phit) for v in vs] + [(1e-2, 1e4, w, 0.15, 0.15) for w in (v3, np.nextafter(v3, 0), np.nextafter(v3, 1e9))]
    p_small_t = params.replace(T=1e-2)  # the centrifugal limit binds
    cc = PanelInputs(np.array([mp]), np.array([mp]), np.array([1.0]), np.array([phip]), np.array([phip]), p_small_t)
    check_scalar_equals_vector(*np.array(pts).T, params, products=True)
    vc = float(cc.v_cent[0])
    check_scalar_equals_vector(*np.array([(mp, mp, w, phip, phip) for w in (vc, np.nextafter(vc, 0), np.nextafter(vc, 1e9))]).T, p_small_t)


def test_random_sample(params):
    sample = make_sample(100_000, seed=7)
    check_scalar_equals_vector(*sample, params)
    check_scalar_equals_vector(*(x[:5000] for x in sample), params, products=True)


@pytest.mark.parametrize("over", [{"r_m": 1000.0}, {"s2_phi": "mean", "b1_breakup_body": "projectile", "f3_transfer_basis": "compact_volume"}, {"epsilon": 0.2, "T": 1e-2}])
def test_other_parameters(params, over):
    p = params.replace(**over)
    sample = make_sample(3000, seed=11)
    check_scalar_equals_vector(*sample, p, products=True)
    check_scalar_equals_vector(*sample, params, r_m=100.0)


def test_math_thresholds_match_physics(params):
    # the scalar path's second form of v_S2, v_cent, v_S3 (porous) and a_mu: within 1e-14 of numpy's
    m1, m2, v, phi1, phi2 = make_sample(20000, seed=3)
    worst = 0.0
    for args in zip(*(x.tolist() for x in (np.minimum(m1, m2), np.maximum(m1, m2), v, phi1, phi2))):
        s = sc.scalar_inputs(*args, params)
        e = s.exact()
        for name in sorted(sc.APPROX | {"m_mu", "v_s1", "v_s3_compact"}):
            a, b = getattr(s, name), getattr(e, name)
            assert type(a) is float and type(b) is float
            worst = max(worst, abs(a - b) / b)
    assert worst < 1e-14  # the guard band is 1e-12: a factor 100 of margin
    assert sc.APPROX >= {"v_s2", "v_cent", "v_s3_porous"}


def test_exact_quantities_are_the_same_bits(params):
    m1, m2, v, phi1, phi2 = make_sample(5000, seed=4)
    for args in zip(*(x.tolist() for x in (np.minimum(m1, m2), np.maximum(m1, m2), v, phi1, phi2))):
        s = sc.scalar_inputs(*args, params)
        e = s.exact()
        for name in ("m_mu", "v_s1", "v_s3_compact") + tuple(sorted(sc.SAME_ON_FLOATS)):
            assert getattr(s, name) == getattr(e, name), name


def test_same_on_floats_read_no_approximate_threshold():
    # ScalarInputs runs PanelInputs' own functions for these: none may read a math (APPROX) threshold
    lazies = {k for k, x in vars(PanelInputs).items() if isinstance(x, sc.lazy)}
    assert sc.SAME_ON_FLOATS <= lazies
    for name in sc.SAME_ON_FLOATS:
        read = set(vars(PanelInputs)[name].fn.__code__.co_names)
        assert not read & sc.APPROX, name
        assert read & lazies <= sc.SAME_ON_FLOATS | {"m_mu", "v_s1"}, name


def test_polygon_quantities_on_floats(params):
    # the Exp 18 flags of ScalarInputs (PanelInputs' functions on floats) against a batch PanelInputs, on and off the polygon
    pts = np.array([p for p in _stability_points(params) if p[1] >= 1e3 * p[0]] + [(10**lm, 1.0, 10**lv, 0.15, 0.64) for lm in np.linspace(-11, -3, 41) for lv in np.linspace(0, 3.5, 41)])
    mp, mt, v, phip, phit = (pts[:, k] for k in range(5))
    batch = PanelInputs(mp, mt, v, phip, phit, params)
    for i, args in enumerate(zip(*(x.tolist() for x in (mp, mt, v, phip, phit)))):
        one = sc.scalar_inputs(*args, params)
        for name in ("exp18_inside", "exp18_below", "exp18_crossings"):
            assert getattr(one, name) == getattr(batch, name)[i], (name, args)


def test_growth_table_matches_growth_code(params):
    from dustmap.model.panels import growth_by_type, growth_code

    table = growth_by_type()
    for ctype, row in enumerate(table):
        assert row[-1] == -1 and len(row) == len(dustmap.LABELS) + 1
        for label, g in enumerate(row[:-1]):
            for v in (1.0, 500.0, 2000.0):
                c = sc.scalar_inputs(1e-3, 1.0, v, 0.15, 0.64, params)
                want = growth_code(label, ctype, c)
                assert g is None or g == want, (ctype, label, v)


def test_products_arrays_are_each_branchs_own(params):
    # one np.array per collision is copied into every branch: no two arrays share memory, none is a template
    args = (1e-7, 1e-1, 100.0, 0.15, 0.64)  # the Exp 18 island: S2 / B1 and its breakup, three full branches
    o = outcome(*args, params)
    ref = outcome(*args, params)
    arrays = [getattr(getattr(o, b), f) for b in ("primary", "alternative", "breakup") for f in ("mass", "phi")]
    for i, a in enumerate(arrays):
        assert a.shape == (3,) and a.dtype == np.float64 and a.flags.writeable and a.flags.owndata
        assert not any(np.shares_memory(a, b) for b in arrays[i + 1:])
    for a in arrays:
        a[...] = -1.0
    empty = outcome(1e-3, 2e-3, 0.01, 0.15, 0.15, params)  # S1: two empty branches
    again = outcome(*args, params)
    for b in ("primary", "alternative", "breakup"):
        for f in ("mass", "phi"):
            _same(getattr(getattr(again, b), f), getattr(getattr(ref, b), f), (b, f))
    assert np.all(empty.alternative.mass == 0.0) and np.all(empty.breakup.mass == 0.0)
    assert not np.shares_memory(empty.alternative.phi, empty.breakup.phi)


@pytest.mark.parametrize("r_m", [100, np.float64(100.0), np.float32(100.0), np.array(100.0), np.int64(100)])
def test_r_m_of_any_accepted_type(params, r_m):
    # the type code stays an int8 of the same value whatever number type r_m is
    sample = make_sample(500, seed=12)
    check_scalar_equals_vector(*sample, params, products=True, r_m=r_m)
    c = classify(1e-3, 0.5, 1.0, 0.15, 0.15, params, r_m=r_m)
    assert type(c.ctype) is np.int8 and dustmap.TYPES[c.ctype] == "pP"


def test_setup_follows_the_parameter_set(params):
    a = sc.setup_of(params)
    assert sc.setup_of(params) is a and a.p is params
    other = params.replace(a0=params.a0 * 2)
    b = sc.setup_of(other)
    assert b is not a and b.p is other
    assert sc.scalar_inputs(1e-3, 2e-3, 1.0, 0.3, 0.3, other).v_s1 == float(ph.v_s1(ph.reduced_mass(np.array(1e-3), 2e-3), other))


@pytest.mark.parametrize("fn, arg", [(xm.cbrt, None), (xm.log10, None), (xm.exp, None), (lambda x: xm.power(x, 5 / 6), None), (lambda x: xm.power(x, 4.0), None), (lambda x: xm.power(x, -1.1), None)])
def test_xmath_float_equals_array(fn, arg):
    rng = np.random.default_rng(5)
    x = 10 ** rng.uniform(-30, 30, 20000)
    if fn is xm.exp:
        x = rng.uniform(-700, 0, 20000)
    arr = fn(x)
    one = np.array([fn(t) for t in x.tolist()])
    assert type(fn(float(x[0]))) is float
    np.testing.assert_array_equal(one, arr)


@pytest.mark.parametrize("case", ["phi_comp", "b1_compaction", "erosion", "mu", "s3_volume"])
def test_choose_on_floats_equals_arrays(params, case):
    # xm.choose calls one equation for a float and both for arrays: the same bits either way
    rng = np.random.default_rng(6)
    n = 4000
    x = 10 ** rng.uniform(-6, 8, n)  # pressures around p_m, velocities, masses
    phi = rng.uniform(0.05, 1.0, n)
    fns = {
        "phi_comp": lambda a, f: ph.phi_comp(a, params),
        "b1_compaction": lambda a, f: ph.b1_compaction(a * 1e-4, f, params),
        "erosion": lambda a, f: xm.choose(f < params.phi_c, ph.erosion_mass_porous, ph.erosion_mass_compact, a * 1e-8, 100.0 * f, params),
        "mu": lambda a, f: xm.choose(f < 0.5, ph.mu_agag, ph.mu_exp, a * 1e-4, params),
        "s3_volume": lambda a, f: xm.choose(f >= params.phi_c, ph.s3_new_volume_compact, ph.s3_new_volume_porous, a, a * f, a * 1e-3, 300.0, params),
    }
    fn = fns[case]
    arr = fn(x, phi)
    one = [fn(a, f) for a, f in zip(x.tolist(), phi.tolist())]
    assert all(type(t) is float for t in one)
    np.testing.assert_array_equal(np.array(one), arr)


def test_polygon_edges_are_the_vertices_edges(params):
    # exp18_edges (computed once per set) against the edge formula written on the vertices
    from dustmap.model.polygon import exp18_edge_crossings, exp18_vertices

    for p in (params, params.replace(exp18_polygon_v=(10.0, 1000.0, 1000.0, 10.0), exp18_polygon_m=(1e-9, 1e-9, 1e-5, 1e-5))):
        xs, ys = exp18_vertices(p)
        n = len(xs)
        lm = np.log10(10 ** np.random.default_rng(9).uniform(-11, -2, 3000))
        want = [((ys[i] > lm) != (ys[(i + 1) % n] > lm), xs[i] + (lm - ys[i]) * (xs[(i + 1) % n] - xs[i]) / (ys[(i + 1) % n] - ys[i])) for i in range(n) if ys[i] != ys[(i + 1) % n]]
        got = exp18_edge_crossings(lm, p)
        assert len(got) == len(want)
        for (s1, x1), (s2, x2) in zip(got, want):
            np.testing.assert_array_equal(s1, s2)
            np.testing.assert_array_equal(x1, x2)
        for k in range(0, lm.size, 100):  # floats: the same values
            for (s1, x1), (s2, x2) in zip(exp18_edge_crossings(float(lm[k]), p), want):
                assert s1 == s2[k] and x1 == x2[k]


def test_scalar_inputs_take_the_scalar_path(params):
    for args in [(1e-3, 2e-3, 10.0, 0.15, 0.15), (np.float64(1e-3), 2e-3, np.float32(10.0), 0.15, 1), (np.array(1e-3), np.array(2e-3), np.array(10.0), np.array(0.15), np.array(0.15)), (1, 2, 10, 0.5, 0.5)]:
        c = classify(*args, params)
        assert isinstance(c.label, np.generic) and isinstance(c.mp, np.float64)
        ref = classify(*(np.atleast_1d(np.asarray(a, dtype=float)) for a in args), params)
        for f in CFIELDS:
            _same(getattr(c, f), getattr(ref, f)[0], f)


def test_documented_uses_behave_as_0d(params):
    # numpy scalars (scalar path) against the 0-d arrays a 0-d result had before
    args = (1e-7, 1e-1, 100.0, 0.15, 0.64)  # the Exp 18 island: S2 / B1 with breakup
    c = classify(*args, params)
    ref = classify(*(np.full((1,), a) for a in args), params)
    zero_d = {f: np.asarray(getattr(ref, f)).reshape(()) for f in CFIELDS}
    for f in CFIELDS:
        x, y = getattr(c, f), zero_d[f]
        assert x.shape == y.shape == () and x.ndim == 0 and x.dtype == y.dtype and np.size(x) == 1
        assert x == y and x.item() == y.item() and x.tolist() == y.tolist() and np.asarray(x)[()] == y[()]
        assert float(x) == float(y)
    assert c.type_names == "pC" and c.label_names == "S2" and len(c) == 1
    assert c.outcomes() == c.outcomes(0) == ref.outcomes(0)
    assert [o["label"] for o in c.outcomes()] == ["S2", "B1", "B1"]
    with pytest.raises(IndexError):
        c.outcomes(1)
    o = outcome(*args, params)
    oref = outcome(*(np.full((1,), a) for a in args), params)
    assert len(o) == 1
    for branch in ("primary", "alternative", "breakup"):
        b, r = getattr(o, branch), getattr(oref, branch)
        assert b.mass.shape == b.phi.shape == (3,)
        np.testing.assert_array_equal(b.total_mass, r.total_mass[0])
        assert np.asarray(b.growth).shape == () and int(b.growth) == int(r.growth[0])
        assert b.frag_index == r.frag_index and b.frag_kappa == r.frag_kappa
    assert math.isclose(float(o.primary.total_mass), args[0] + args[1], rel_tol=1e-15)


def test_bad_scalar_input_names_the_quantity(params):
    with pytest.raises(dustmap.InputError, match="v must be > 0 cm/s"):
        classify(1.0, 1.0, -1.0, 0.5, 0.5, params)
    with pytest.raises(dustmap.InputError, match="phi2 must lie in"):
        outcome(1.0, 1.0, 1.0, 0.5, 1.5, params)
    with pytest.raises(dustmap.InputError, match="m1 must be finite"):
        classify(float("nan"), 1.0, 1.0, 0.5, 0.5, params)
    with pytest.raises(dustmap.InputError, match="r_m"):
        outcome(1.0, 1.0, 1.0, 0.5, 0.5, params, r_m=0.5)


def test_default_parameters_are_loaded_once(params):
    a = classify(1e-3, 2e-3, 10.0, 0.15, 0.15)
    b = classify(1e-3, 2e-3, 10.0, 0.15, 0.15, params)
    assert a.label == b.label and a.p_label == b.p_label

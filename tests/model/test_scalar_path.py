"""The scalar path (one collision of Python floats) against the vectorized path.

Labels, types, alternatives, growth colours and probabilities must be the
same bits; so must every product (the products code is shared and uses
numpy's transcendental functions on floats, dustmap/model/xmath.py).  Drift
between the scalar path's math thresholds and dustmap/model/physics.py fails
here: each is compared with PanelInputs to 1e-14, and the whole path on the
golden grid, on every stability case and on 1e5 random collisions.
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
        for name in ("m_mu", "v_s1", "v_s3_compact", "p_stick_pP", "v_f3_cutoff"):
            assert getattr(s, name) == getattr(e, name), name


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

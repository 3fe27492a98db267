"""dustmap.Pairs: prepared pairs give exactly what classify/outcome give, for any velocities."""

import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_regression import golden_grid
from test_scalar_path import CFIELDS, PFIELDS, _stability_points

import dustmap
from dustmap import InputError, Pairs, classify, outcome

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks.common import make_sample  # noqa: E402


def assert_same_classification(a, b):
    for f in CFIELDS:
        x, y = getattr(a, f), getattr(b, f)
        assert x.dtype == y.dtype and x.shape == y.shape, f
        np.testing.assert_array_equal(x, y, err_msg=f)
    assert a.p_frag == b.p_frag


def check(m1, m2, v, phi1, phi2, params, r_m=None, products=False):
    pairs = Pairs(m1, m2, phi1, phi2, params, r_m)
    assert_same_classification(pairs.classify(v), classify(m1, m2, v, phi1, phi2, params, r_m))
    if products:
        a, b = pairs.outcome(v), outcome(m1, m2, v, phi1, phi2, params, r_m)
        for branch in ("primary", "alternative", "breakup"):
            for f in PFIELDS:
                np.testing.assert_array_equal(getattr(getattr(a, branch), f), getattr(getattr(b, branch), f), err_msg=(branch, f))
    return pairs


def test_golden_grid(params):
    check(*golden_grid(), params, products=True)


def test_stability_cases(params):
    check(*np.array(list(_stability_points(params))).T, params, products=True)


def test_one_million_random(params):
    m1, m2, v, phi1, phi2 = make_sample(1_000_000, seed=9)
    pairs = check(m1, m2, v, phi1, phi2, params)
    # new velocities for the same pairs, including the breakpoints themselves and their neighbours
    rng = np.random.default_rng(1)
    t = pairs._table
    k = rng.integers(0, max(t.k, 1), v.size)
    at = t.bp[k, np.arange(v.size)] if t.k else v
    at = np.where(np.isfinite(at) & (at >= 1e-30) & (at <= 1e30), at, v)
    for w in (10 ** rng.uniform(-4, 4, v.size), at, np.nextafter(at, 0), np.nextafter(at, np.inf)):
        assert_same_classification(pairs.classify(w), classify(m1, m2, w, phi1, phi2, params))


@pytest.mark.parametrize("over", [{"r_m": 1000.0, "epsilon": 0.2}, {"s2_phi": "mean", "b1_breakup_body": "target", "T": 1e-2}, {"exp18_p_stick": 1.0}, {"exp18_p_stick": 0.0}])
def test_other_parameters(params, over):
    p = params.replace(**over)
    m1, m2, v, phi1, phi2 = make_sample(50_000, seed=13)
    check(m1, m2, v, phi1, phi2, p, products=True)
    check(m1, m2, v, phi1, phi2, p, r_m=100.0)


def test_grid_shapes_and_broadcasting(params):
    m = np.logspace(-12, 2, 30)
    m1, m2 = m[:, None], m[None, :]
    pairs = Pairs(m1[None], m2[None], 0.15, 0.64, params)
    assert pairs.shape == (1, 30, 30) and len(pairs) == 900
    v = 10 ** np.random.default_rng(2).uniform(-4, 4, (1, 30, 30))
    assert_same_classification(pairs.classify(v), classify(m1[None], m2[None], v, 0.15, 0.64, params))
    assert_same_classification(pairs.classify(50.0), classify(m1[None], m2[None], 50.0 * np.ones((1, 30, 30)), 0.15, 0.64, params))
    with pytest.raises(InputError, match="does not broadcast"):
        pairs.classify(np.ones(31))


def test_out_is_filled_in_place(params):
    m1, m2, v, phi1, phi2 = make_sample(10_000, seed=5)
    pairs = Pairs(m1, m2, phi1, phi2, params)
    out = pairs.empty()
    got = pairs.classify(v, out=out)
    assert got is out
    assert_same_classification(out, classify(m1, m2, v, phi1, phi2, params))
    labels = out.label
    again = pairs.classify(v * 3, out=out)
    assert again.label is labels  # the same buffers
    assert_same_classification(out, classify(m1, m2, v * 3, phi1, phi2, params))
    with pytest.raises(ValueError, match="made by this Pairs"):
        pairs.classify(v, out=classify(m1, m2, v, phi1, phi2, params))
    assert not out.mp.flags.writeable  # shared velocity-independent fields are read-only


@pytest.mark.parametrize("bad, message", [(-1.0, "v must be > 0 cm/s"), (np.nan, "v must be finite"), (1e31, "lies outside the supported range"), ("fast", "v must be real numbers")])
def test_bad_velocity(params, bad, message):
    pairs = Pairs([1e-3, 1.0], [2e-3, 1e3], 0.15, 0.64, params)
    v = np.array([1.0, bad], dtype=object if isinstance(bad, str) else float)
    with pytest.raises(InputError, match=message):
        pairs.classify(bad if isinstance(bad, str) else v)


def test_bad_pairs_and_empty(params):
    with pytest.raises(InputError, match="m1 must be > 0 g"):
        Pairs(-1.0, 1.0, 0.5, 0.5, params)
    with pytest.raises(InputError, match="r_m"):
        Pairs(1.0, 1.0, 0.5, 0.5, params, r_m=0.5)
    with pytest.raises(InputError, match=r"^m1, m2, phi1, phi2 must broadcast to one shape; got m1 \(10,\), m2 \(11,\), phi1 \(\), phi2 \(\)$"):
        Pairs(np.ones(10), np.ones(11), 0.5, 0.5, params)  # named without the v it has not got (a review found "v")
    with pytest.raises(InputError, match=r"v must be finite, got nan \(first at index \(1, 3, 2\)\)"):
        v = np.ones((2, 4, 4))
        v[1, 3, 2] = np.nan
        Pairs(np.ones((2, 4, 4)), 1.0, 0.5, 0.5, params).classify(v)  # a grid's bad velocity by its (r, j, i)
    empty = Pairs(np.zeros(0) + 1.0, np.ones(0), 0.5, 0.5, params)
    assert empty.classify(np.ones(0)).label.shape == (0,)
    one = Pairs(1e-3, 2e-3, 0.15, 0.15)
    assert one.shape == () and int(one.classify(10.0).label) == int(classify(1e-3, 2e-3, 10.0, 0.15, 0.15).label)
    out = one.empty()  # with out=, a 0-d Pairs fills 0-d arrays in place
    assert one.classify(10.0, out=out) is out and out.label.shape == () and int(out.label) == int(one.classify(10.0).label)


@pytest.mark.parametrize("m1, m2, v, phi1, phi2", [(1e-3, 1.0, 200.0, 0.15, 0.64), (1.0, 1e-3, 200.0, 0.64, 0.15), (0.5, 0.5, 30.0, 0.3, 0.3),
                                                   (1e-9, 1e-9, 1e-3, 0.64, 0.64), (2e-4, 1e-4, 1.0, 0.15, 0.64), (5.0, 50.0, 5e3, 0.2, 0.2)])
def test_one_pair_returns_what_classify_returns(params, m1, m2, v, phi1, phi2):
    """A Pairs of shape (): the same fields, values and types (numpy scalars) as dustmap.classify / outcome of
    the floats, bodies in the caller's order (found by a helper's review: 0-d arrays were returned)."""
    one = Pairs(m1, m2, phi1, phi2, params)
    for got, want in ((one.classify(np.float64(v)), classify(m1, m2, v, phi1, phi2, params)),
                      (one.outcome(v).classification, outcome(m1, m2, v, phi1, phi2, params).classification)):
        for f in CFIELDS:
            a, b = getattr(got, f), getattr(want, f)
            assert type(a) is type(b) and a == b, f
    got, want = one.outcome(v), outcome(m1, m2, v, phi1, phi2, params)
    for branch in ("primary", "alternative", "breakup"):
        for f in PFIELDS:
            a, b = getattr(getattr(got, branch), f), getattr(getattr(want, branch), f)
            assert type(a) is type(b) and np.array_equal(a, b, equal_nan=True), (branch, f)
    with pytest.raises(InputError, match="v must be > 0 cm/s"):
        one.classify(-1.0)
    with pytest.raises(InputError, match="does not broadcast"):
        one.classify(np.ones(2))


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.floats(-12, 2), st.floats(0, 14), st.floats(0.01, 1), st.floats(0.01, 1)), min_size=1, max_size=30), st.lists(st.floats(-4, 4), min_size=1, max_size=3))
def test_property_any_pairs_any_velocities(rows, lvs):
    params = dustmap.load_params()
    a = np.array(rows)
    m1 = 10 ** a[:, 0]
    m2 = 10 ** np.minimum(a[:, 0] + a[:, 1], 2.0)
    pairs = Pairs(m1, m2, a[:, 2], a[:, 3], params)
    for lv in lvs:
        v = np.full(m1.shape, 10**lv)
        assert_same_classification(pairs.classify(v), classify(m1, m2, v, a[:, 2], a[:, 3], params))

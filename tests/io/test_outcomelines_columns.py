"""The column-wise outcomes lists of dustmap.io.outcomelines against json.dumps of outcome_record, byte for byte:
the whole domain, label boundaries, ties, odd numbers in the products, the parameter variants, the command line."""

import dataclasses
import json

import numpy as np
import pytest

import dustmap
from dustmap.io import jsonlines, outcomelines, textrows
from dustmap.io.meta import meta, meta_json
from dustmap.io.outcomelines import outcome_jsonl
from dustmap.io.records import outcome_record
from dustmap.model.inputs import MASS_LIMITS, MODEL_MASS_RANGE, MODEL_VELOCITY_RANGE

COMBOS = [(True, False), (False, False), (True, True), (False, True)]


def _fast(o, params, start=1, meta_text="auto", echo=True, support=False):
    meta_text = meta_json("outcome", params) if meta_text == "auto" else meta_text
    passes = outcome_jsonl(o, params, start, meta_text, echo, support)
    return b"\n".join(head + body for head, body in passes).decode("ascii").split("\n")


def _slow(o, params, start=1, m="auto", echo=True, support=False):
    m = meta("outcome", params) if m == "auto" else m
    return [json.dumps(outcome_record(o, params, i, m, None if start is None else start + i, echo, support),
                       allow_nan=False) for i in range(len(o))]


def _assert_same(o, params, **kw):
    fast, slow = _fast(o, params, **kw), _slow(o, params, **{("m" if k == "meta_text" else k): v for k, v in kw.items()})
    assert len(fast) == len(slow)
    bad = [i for i, (a, b) in enumerate(zip(fast, slow)) if a != b]
    assert not bad, (len(bad), bad[:5], fast[bad[0]] if bad else None, slow[bad[0]] if bad else None)


def _domain(n, seed):
    """``n`` collisions over the whole model domain: masses and velocity log-uniform, phi uniform in (0, 1]."""
    rng = np.random.default_rng(seed)
    (mlo, mhi), (vlo, vhi) = np.log10(MODEL_MASS_RANGE), np.log10(MODEL_VELOCITY_RANGE)
    m1, m2 = 10 ** rng.uniform(mlo, mhi, (2, n))
    v = 10 ** rng.uniform(vlo, vhi, n)
    phi1, phi2 = 1.0 - rng.random((2, n))  # (0, 1]
    return m1, m2, v, phi1, phi2


def _listed(o):
    c = o.classification
    return [e for i in range(len(c)) for e in c.outcomes(i)]


@pytest.fixture(scope="module")
def big(params):
    return dustmap.outcome(*_domain(20_000, 11), params)


@pytest.mark.parametrize("echo,support", COMBOS)
def test_the_whole_domain(big, params, echo, support):
    entries = _listed(big)
    assert {e["label"] for e in entries} == set(dustmap.LABELS)
    assert {"breakup"} <= {e["variant"] for e in entries}
    _assert_same(big, params, start=7, echo=echo, support=support)  # 20000 rows: passes of 8192, the last short


def test_short_passes_without_meta_and_rows(big, params, monkeypatch):
    monkeypatch.setattr(jsonlines, "ROWS_PER_PASS", 997)
    o = _take(big, slice(0, 5000))
    _assert_same(o, params, start=None, meta_text=None)
    _assert_same(o, params, start=None, meta_text=None, echo=False, support=True)


def _take(o, rows):
    """The collisions ``rows`` of a 1-D Outcome."""

    def part(x):
        return x[rows] if np.ndim(x) else x

    def fields(obj):
        return dataclasses.replace(obj, **{f.name: part(getattr(obj, f.name)) for f in dataclasses.fields(obj)
                                           if isinstance(getattr(obj, f.name), np.ndarray)})

    return dustmap.Outcome(fields(o.classification), *(fields(getattr(o, b)) for b in ("primary", "alternative", "breakup")))


def _boundaries(params, n=400, seed=3):
    """Pairs of collisions on both sides of a change of the outcomes along v (adjacent floats), found by bisection."""
    m1, m2, _, phi1, phi2 = _domain(n, seed)
    grid = 10 ** np.linspace(-4, 4, 60)
    key = np.stack([_key(dustmap.classify(m1, m2, np.full(n, v), phi1, phi2, params)) for v in grid], axis=1)
    row, at = np.nonzero(key[:, 1:] != key[:, :-1])
    lo, hi = grid[at], grid[at + 1]
    args = (m1[row], m2[row], phi1[row], phi2[row])
    k_lo = key[row, at]
    for _ in range(80):
        mid = np.sqrt(lo * hi)
        mid = np.where((mid > lo) & (mid < hi), mid, np.nextafter(lo, np.inf))
        same = _key(dustmap.classify(args[0], args[1], mid, args[2], args[3], params)) == k_lo
        lo, hi = np.where(same & (mid < hi), mid, lo), np.where(same & (mid < hi), hi, mid)
    m1, m2, phi1, phi2 = (np.repeat(a, 2) for a in args)
    return m1, m2, np.stack([lo, hi], axis=1).ravel(), phi1, phi2


def _key(c):
    return (c.label.astype(np.int64) * 16 + c.alt_label + 1) * 4 + c.ctype.astype(np.int64) % 4 + np.round(c.p_label * 1e6) * 1024


def _special_rows(params):
    """Collisions at the parameters' mass and velocity limits (and next to them), m1 == m2, mass ratio r_m,
    phi 1 and phi_c, the ends of the supported ranges."""
    rng = np.random.default_rng(5)
    vs = [params.v_frag, params.v_erosion_porous, params.v_erosion_compact, params.exp4_v_max, params.v_erosion_ref,
          *params.exp18_polygon_v, 1e-4, 1e4]
    ms = [params.exp4_mass_max, params.pC_s4_mass_min, params.pP_s2_mass_max, params.pP_b2_mass_min,
          *params.exp18_polygon_m, 1e-12, 1e2, MASS_LIMITS[0], 1e10]
    vs = [w for x in vs for w in (np.nextafter(x, 0), x, np.nextafter(x, np.inf))]
    ms = np.clip([w for x in ms for w in (np.nextafter(x, 0), x, np.nextafter(x, np.inf))], *MASS_LIMITS)
    mp, v = (a.ravel() for a in np.meshgrid(ms, vs))
    n = mp.size
    ratio = rng.choice([1.0, params.r_m, np.nextafter(params.r_m, 0), np.nextafter(params.r_m, np.inf), 1e3], n)
    mt = mp * ratio
    phis = np.array([1.0, params.phi_c, np.nextafter(params.phi_c, 0), 0.15, 1e-3, 0.9])
    phi1, phi2 = rng.choice(phis, (2, n))
    swap = rng.random(n) < 0.5
    return np.where(swap, mt, mp), np.where(swap, mp, mt), v, phi1, phi2


def test_label_boundaries_and_special_rows(params):
    rows = [np.concatenate(pair) for pair in zip(_boundaries(params), _special_rows(params))]
    o = dustmap.outcome(*rows, params)
    assert len(o) > 3000
    assert {e["label"] for e in _listed(o)} == set(dustmap.LABELS)
    for echo, support in COMBOS:
        _assert_same(o, params, echo=echo, support=support)


@pytest.mark.parametrize("overrides", [{"p_frag_b1": 0.0}, {"p_frag_b1": 0.5}, {"b1_breakup_body": "target"},
                                       {"exp18_p_stick": 0.5, "p_frag_b1": 0.25}])
def test_parameter_variants(overrides):
    """No B1 split, a split into equal halves (ties between the entries: slot order), the other breakup body."""
    p = dustmap.load_params(None, overrides)
    o = dustmap.outcome(*_domain(4000, 2), p)
    _assert_same(o, p, echo=False)


def _with_products(o, rng, **changes):
    """``o`` with product fields of its branches set to values, in random rows (``field=values``)."""
    branches = {}
    for b in ("primary", "alternative", "breakup"):
        prod = getattr(o, b)
        new = {}
        for f, values in changes.items():
            x = np.array(getattr(prod, f), dtype=np.float64, copy=True)
            flat = x.reshape(len(o), -1)
            rows = rng.choice(len(o), len(o) // 3, replace=False)
            flat[rows, rng.integers(0, flat.shape[1], rows.size)] = rng.choice(values, rows.size)
            new[f] = x
        branches[b] = dataclasses.replace(prod, **new)
    return dustmap.Outcome(o.classification, **branches)


ODD = [0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-310, 1e16, -1e16, 1.2345678901234567e16, 1e22,
       9007199254740993.0, 1e-5, 0.0001, 123.0, -1.5, 1.7976931348623157e308, 0.1, 1 / 3]


def test_odd_numbers_in_the_products(params):
    """Negative zero, subnormals, 1e16 and more, zero masses (bodies left out) in every field of every branch."""
    rng = np.random.default_rng(8)
    o = dustmap.outcome(*_domain(3000, 9), params)
    fields = ("mass", "phi", "frag_mass", "frag_largest", "frag_phi", "mass_transferred", "mass_eroded",
              "target_mass_change")
    odd = _with_products(o, rng, **{f: ODD for f in fields})
    _assert_same(odd, params)
    zeros = _with_products(o, rng, mass=[0.0, -0.0], frag_mass=[0.0, 1e-300])  # products of zero mass and tiny
    _assert_same(zeros, params, echo=False, support=True)


def test_number_cells_are_repr():
    rng = np.random.default_rng(1)
    x = np.concatenate([np.array(ODD), 10 ** rng.uniform(-30, 30, 500) * rng.choice([-1, 1], 500)])
    there = rng.random(x.size) < 0.7
    cols = [(x, None), (x, there), (np.zeros(50), None), (np.zeros(50), np.zeros(50, bool)), (np.abs(x), there)]
    for (values, mask), cells in zip(cols, outcomelines._number_cells(cols)):
        got = bytes(textrows.join_rows(cells + [b"\n"], values.size)).decode().split("\n")[:-1]
        want = [repr(v) if mask is None or m else "" for v, m in zip(values.tolist(), mask if mask is not None else values)]
        assert got == want


def test_equations_follow_the_regions(params):
    """Rows of pC and pP on both sides of the Exp 4 and Exp 18 limits, where S2 and S4 list other equations."""
    m = np.array([params.exp4_mass_max, np.nextafter(params.exp4_mass_max, 1), params.pC_s4_mass_min,
                  np.nextafter(params.pC_s4_mass_min, 0)])
    v = np.array([params.exp4_v_max, np.nextafter(params.exp4_v_max, np.inf), 1.0, 50.0, 150.0, 1e3])
    mp, vv = (a.ravel() for a in np.meshgrid(m, v))
    for phit in (0.2, 0.8):  # pP, pC
        o = dustmap.outcome(mp, mp * 1e3, vv, np.full(mp.size, 0.2), np.full(mp.size, phit), params)
        _assert_same(o, params)
    eqs = {tuple(json.loads(line)["outcomes"][0]["equations"]) for line in _fast(o, params)}
    assert len(eqs) >= 3


def _cli(tmp_path, arrays, name, *extra):
    from dustmap.cli import main

    src = tmp_path / "in.npz"
    np.savez(src, **dict(zip(("m1", "m2", "v", "phi1", "phi2"), arrays)))
    out = tmp_path / name
    main(["outcome", "--input", str(src), "-o", str(out), "-q", *extra], standalone_mode=False)
    return out.read_bytes()


@pytest.mark.parametrize("flags", [(), ("--no-echo",), ("--support",), ("--no-echo", "--support")])
def test_the_command_writes_json_and_json_lines(tmp_path, flags):
    p = dustmap.load_params()
    arrays = _domain(2500, 12)
    o = dustmap.outcome(*arrays, p)
    echo, support = "--no-echo" not in flags, "--support" in flags
    records = [json.dumps(outcome_record(o, p, i, meta("outcome", p), 1 + i, echo, support), allow_nan=False)
               for i in range(len(o))]
    lines = _cli(tmp_path, arrays, "out.jsonl", "--chunk-size", "700", *flags)
    assert lines == ("\n".join(records) + "\n").encode()
    array = _cli(tmp_path, arrays, "out.json", "--chunk-size", "700", *flags)
    assert array == ("[\n" + ",\n".join(records) + "\n]\n").encode()


def test_random_collisions(params):
    hypothesis = pytest.importorskip("hypothesis")
    st = hypothesis.strategies
    mass = st.floats(1e-14, 1e4)
    row = st.tuples(mass, mass, st.floats(1e-5, 1e5), st.floats(1e-3, 1.0), st.floats(1e-3, 1.0))

    @hypothesis.settings(max_examples=60, deadline=None)
    @hypothesis.given(st.lists(row, min_size=1, max_size=40), st.booleans(), st.booleans())
    def check(rows, echo, support):
        o = dustmap.outcome(*(np.array(col) for col in zip(*rows)), params)
        _assert_same(o, params, echo=echo, support=support)

    check()


def test_an_alternative_of_the_first_label_lists_the_first_products(params):
    """Where the alternative's label is the first-listed one, both entries list the primary branch's products
    (as outcome_record picks them), here with p = 0.5 (a tie: slot order)."""
    o = dustmap.outcome(*_domain(3000, 4), params)
    c = o.classification
    rows = np.arange(len(o)) % 3 == 0
    c2 = dataclasses.replace(c, alt_label=np.where(rows, c.label, c.alt_label), alt_growth=np.where(rows, c.growth, c.alt_growth),
                             p_label=np.where(rows, 0.5, c.p_label))
    o2 = dustmap.Outcome(c2, o.primary, o.alternative, o.breakup)
    assert any(e["label"] == "B1" for i in np.flatnonzero(rows)[:400] for e in c2.outcomes(int(i)))
    _assert_same(o2, params)

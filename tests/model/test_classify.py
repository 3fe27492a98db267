"""Classification: one point well inside every region of every panel, the scalar
oracle on a large random sample, symmetry, and bad input."""

import numpy as np
import pytest

import dustmap
from dustmap import InputError, classify
from dustmap.model.classify import CHUNK

from oracle import oracle_classify

P, C = 0.15, 0.64  # representative porous and compact filling factors (docs/model.md D2)
BIG = 1e6  # different-sized target: m_t = 1e6 m_p


def _labels(c, i=None):
    """{label: total probability} with the B1 breakup folded into B1."""
    out = {}
    for o in c.outcomes(i):
        out[o["label"]] = out.get(o["label"], 0.0) + o["probability"]
    return out


# (panel, m_p, m_t, phi_p, phi_t, v, expected {label: probability}, why)
REGIONS = [
    # pp: v_S1(m_mu = 5e-7) = 0.485; v_S2(1e-3 g pair) = 69.1 cm/s
    ("pp", 1e-6, 1e-6, P, P, 0.1, {"S1": 1}, "0.1 < v_S1 = 0.485"),
    ("pp", 1e-3, 1e-3, P, P, 20.0, {"S2": 1}, "v_S1 = 0.015 < 20 < v_S2 = 69"),
    ("pp", 1.0, 1.0, P, P, 50.0, {"B1": 1}, "v_S2(1 g) = 10 < 50 < 100"),
    ("pp", 1e-3, 1e-3, P, P, 500.0, {"F1": 1}, "v > 100 cm/s"),
    # cc: no S2
    ("cc", 1e-6, 1e-6, C, C, 0.1, {"S1": 1}, "v < v_S1"),
    ("cc", 1e-3, 1e-3, C, C, 20.0, {"B1": 1}, "no S2 in cc"),
    ("cc", 1e-3, 1e-3, C, C, 500.0, {"F1": 1}, "v > 100"),
    # cC
    ("cC", 1e-3, 1e3, C, C, 1e-3, {"S1": 1}, "v_S1(1e-3 g) = 0.0108"),
    ("cC", 1e-3, 1e3, C, C, 20.0, {"B1": 1}, "below 100 cm/s"),
    ("cC", 1e-3, 1e3, C, C, 500.0, {"S4": 1}, "100 < v < 2500"),
    ("cC", 1e-3, 1e3, C, C, 5000.0, {"F2": 1}, "v >= 2500"),
    # cp: compact projectile, porous target (v_S2 = 52.8 cm/s for 1e-3/2e-3 g)
    ("cp", 1e-3, 2e-3, C, P, 1e-3, {"S1": 1}, "v_S1 = 0.0133"),
    ("cp", 1e-3, 2e-3, C, P, 10.0, {"S2": 1}, "v < v_S2 = 52.8"),
    ("cp", 1.0, 2.0, C, P, 50.0, {"B1": 1}, "v_S2(1 g) ~ 8 < 50 < 100"),
    ("cp", 1e-3, 2e-3, C, P, 300.0, {"F3": 1}, "v > 100"),
    # pc: porous projectile, compact target
    ("pc", 1e-3, 2e-3, P, C, 10.0, {"S2": 1}, "v < v_S2 = 54.7"),
    ("pc", 1.0, 2.0, P, C, 50.0, {"B1": 1}, "v_S2 < 50 < 100"),
    ("pc", 1e-3, 2e-3, P, C, 300.0, {"S4": 1}, "100 < v (green below 936.5)"),
    ("pc", 1e-3, 2e-3, P, C, 2000.0, {"S4": 1}, "S4, yellow above 936.5 (D17)"),
    # pP: v_S2(1e-6) = 525, v_S3(1e-6) = 249; v_S2(1e-2) = 40.7, v_S3(1e-2) = 172.6
    ("pP", 1e-6, 1e-6 * BIG, P, P, 0.1, {"S1": 1}, "v < v_S1 = 0.34"),
    ("pP", 1e-6, 1e-6 * BIG, P, P, 100.0, {"S2": 1}, "m_p < 1e-4 g, v < v_S3 = 249 < v_S2"),
    ("pP", 1e-2, 1e-2 * BIG, P, P, 10.0, {"S2": 1 / 3, "B2": 2 / 3}, "P_stick(1e-2 g) = 1/3"),
    ("pP", 1.0, BIG, P, P, 100.0, {"B2": 1}, "m_p > 0.1 g; v < v_S3(1 g) = 372"),
    ("pP", 1e-2, 1e-2 * BIG, P, P, 100.0, {"B2": 1}, "v_S2 = 40.7 < 100 < v_S3 = 172.6"),
    ("pP", 1e-2, 1e-2 * BIG, P, P, 250.0, {"S3": 1}, "v_S3 = 172.6 < 250 < 350"),
    ("pP", 1e-2, 1e-2 * BIG, P, P, 1000.0, {"F2": 1}, "v >= 350"),
    # cP: v_S3(compact, 0.64) = 70.6
    ("cP", 1e-6, 1e-6 * BIG, C, P, 0.1, {"S1": 1}, "v < v_S1"),
    ("cP", 1e-2, 1e-2 * BIG, C, P, 30.0, {"B2": 1}, "v < v_S3 = 70.6"),
    ("cP", 1e-2, 1e-2 * BIG, C, P, 200.0, {"S3": 1}, "70.6 < v < 350"),
    ("cP", 1e-2, 1e-2 * BIG, C, P, 1000.0, {"F2": 1}, "v >= 350"),
    # pC heavy (m_p >= 1.6e-4 g): v_S2(1e-2 g) = 40.5, v_S2(1 g) = 11.3
    ("pC", 1e-6, 1e-6 * BIG, P, C, 0.1, {"S1": 1}, "v < v_S1"),
    ("pC", 1e-2, 1e-2 * BIG, P, C, 20.0, {"S2": 1}, "v < v_S2 = 40.5"),
    ("pC", 1.0, BIG, P, C, 50.0, {"B1": 1}, "v_S2 = 11.3 < 50 < 100"),
    ("pC", 1e-2, 1e-2 * BIG, P, C, 500.0, {"S4": 1}, "v > 100, m_p >= 1.6e-4"),
    # pC light: Exp 4, Exp 18 polygon
    ("pC", 1e-10, 1e-10 * BIG, P, C, 100.0, {"S2": 1}, "Exp 4: m_p <= 8e-10, v <= 200"),
    ("pC", 1e-10, 1e-10 * BIG, P, C, 500.0, {"S4": 1}, "above Exp 4's 200 cm/s"),
    ("pC", 1e-7, 1e-7 * BIG, P, C, 100.0, {"S2": 0.5, "B1": 0.5}, "inside the Exp 18 polygon"),
    ("pC", 1e-7, 1e-7 * BIG, P, C, 10.0, {"B1": 1}, "below the polygon"),
    ("pC", 1e-7, 1e-7 * BIG, P, C, 1000.0, {"S4": 1}, "above the polygon"),
    ("pC", 5e-9, 5e-9 * BIG, P, C, 250.0, {"S2": 0.5, "B1": 0.5}, "inside the 200 cm/s sliver"),
    ("pC", 1e-9, 1e-9 * BIG, P, C, 100.0, {"B1": 1}, "8e-10 < m_p, below the polygon"),
]


@pytest.mark.parametrize("panel, mp, mt, phip, phit, v, expected, why", REGIONS, ids=[f"{r[0]}-{r[7]}" for r in REGIONS])
def test_region(params, panel, mp, mt, phip, phit, v, expected, why):
    c = classify(mp, mt, v, phip, phit, params)
    assert c.type_names == panel
    got = _labels(c)
    assert got.keys() == expected.keys(), why
    for k in expected:
        assert got[k] == pytest.approx(expected[k], rel=1e-12), (k, why)


def test_every_panel_and_label_reached():
    panels = {r[0] for r in REGIONS}
    labels = {k for r in REGIONS for k in r[6]}
    assert panels == set(dustmap.TYPES)
    assert labels == set(dustmap.LABELS)


def test_growth_colours(params):
    c = classify([1e-3, 1e-3, 1e-3, 1e-3], [2e-3, 2e-3, 1e-3, 1e-3], [300.0, 2000.0, 50.0, 500.0], [P, P, P, P], [C, C, P, P], params)
    assert [dustmap.GROWTH[g] for g in c.growth] == ["green", "yellow", "green", "red"]


def test_b1_breakup_probability(params):
    out = classify(1e-7, 1e-7 * BIG, 10.0, P, C, params).outcomes()
    assert [(o["label"], o["variant"]) for o in out] == [("B1", None), ("B1", "breakup")]
    assert out[1]["probability"] == pytest.approx(1e-4)
    assert sum(o["probability"] for o in out) == pytest.approx(1.0, abs=1e-15)


def _random_sample(n, seed):
    rng = np.random.default_rng(seed)
    lm1 = rng.uniform(-12, 2, n)
    lm2 = rng.uniform(-12, 2, n)
    # bias a third of the sample to similar sizes so every type is well populated
    k = n // 3
    lm2[:k] = lm1[:k] + rng.uniform(-1.2, 1.2, k)
    v = 10 ** rng.uniform(-4, 4, n)
    phi1 = np.where(rng.random(n) < 0.5, 10 ** rng.uniform(-2, np.log10(0.4), n), rng.uniform(0.4, 1.0, n))
    phi2 = np.where(rng.random(n) < 0.5, 10 ** rng.uniform(-2, np.log10(0.4), n), rng.uniform(0.4, 1.0, n))
    return 10**lm1, 10**lm2, v, phi1, phi2


@pytest.mark.parametrize("r_m", [10.0, 1000.0])
def test_agrees_with_scalar_oracle(params, r_m):
    p = params.replace(r_m=r_m)
    pd = p.as_dict()
    m1, m2, v, phi1, phi2 = _random_sample(20000, seed=int(r_m))
    c = classify(m1, m2, v, phi1, phi2, p)
    names = c.type_names
    assert set(names) == set(dustmap.TYPES)
    for i in range(len(m1)):
        t, outs = oracle_classify(m1[i], m2[i], v[i], phi1[i], phi2[i], pd)
        assert names[i] == t, i
        got = _labels(c, i)
        want = dict(outs)
        assert got.keys() == want.keys(), (i, m1[i], m2[i], v[i], phi1[i], phi2[i], got, want)
        for k in want:
            assert abs(got[k] - want[k]) < 1e-12


def test_argument_order_does_not_matter(params):
    m1, m2, v, phi1, phi2 = _random_sample(5000, seed=3)
    m2[:200] = m1[:200]  # equal masses: D16
    a = classify(m1, m2, v, phi1, phi2, params)
    b = classify(m2, m1, v, phi2, phi1, params)
    for name in ("ctype", "label", "alt_label", "p_label", "growth", "mp", "mt", "phip", "phit"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    np.testing.assert_array_equal(a.first_is_projectile[200:], ~b.first_is_projectile[200:])


def test_scalar_and_array_and_chunks_agree(params):
    m1, m2, v, phi1, phi2 = _random_sample(CHUNK + 1234, seed=5)
    whole = classify(m1, m2, v, phi1, phi2, params)
    for i in (0, CHUNK - 1, CHUNK, CHUNK + 1233):
        one = classify(m1[i], m2[i], v[i], phi1[i], phi2[i], params)
        assert one.ctype.shape == ()
        assert one.label == whole.label[i] and one.p_label == whole.p_label[i]
    # broadcasting a 2-D grid gives the same as the flattened batch
    grid = classify(m1[:100].reshape(10, 10), m2[:100].reshape(10, 10), v[:100].reshape(10, 10), phi1[:100].reshape(10, 10), phi2[:100].reshape(10, 10), params)
    np.testing.assert_array_equal(grid.label.ravel(), whole.label[:100])


def test_r_m_override(params):
    # m_t / m_p = 50: similar-sized for r_m = 100, different-sized for r_m = 10
    assert classify(1e-3, 5e-2, 10.0, P, P, params, r_m=100).type_names == "pp"
    assert classify(1e-3, 5e-2, 10.0, P, P, params, r_m=10).type_names == "pP"
    # exactly m_t = r_m m_p is similar-sized (Fig. 10 caption: m_t <= r_m m_p)
    assert classify(1e-3, 1e-2, 10.0, P, P, params).type_names == "pp"
    with pytest.raises(InputError, match="r_m"):
        classify(1e-3, 1e-2, 10.0, P, P, params, r_m=0.5)


def test_porous_compact_edge(params):
    # phi = phi_c exactly is compact (Sect. 4: phi >= phi_c)
    assert classify(1e-3, 2e-3, 10.0, 0.4, 0.4, params).type_names == "cc"
    assert classify(1e-3, 2e-3, 10.0, np.nextafter(0.4, 0), 0.4, params).type_names == "pc"


@pytest.mark.parametrize(
    "args, message",
    [
        ((-1.0, 1.0, 1.0, 0.5, 0.5), "m1 must be > 0 g"),
        ((1.0, 0.0, 1.0, 0.5, 0.5), "m2 must be > 0 g"),
        ((1.0, 1.0, 0.0, 0.5, 0.5), "v must be > 0 cm/s"),
        ((1.0, 1.0, float("nan"), 0.5, 0.5), "v must be finite"),
        ((1.0, 1.0, 1.0, 0.0, 0.5), "phi1 must lie in (0, 1]"),
        ((1.0, 1.0, 1.0, 0.5, 1.5), "phi2 must lie in (0, 1]"),
        ((1.0, float("inf"), 1.0, 0.5, 0.5), "m2 must be finite"),
        (("heavy", 1.0, 1.0, 0.5, 0.5), "m1 must be real numbers"),
        (([1.0, 2.0], [1.0, 2.0, 3.0], 1.0, 0.5, 0.5), "same length"),
    ],
)
def test_bad_input(args, message):
    with pytest.raises(InputError) as exc:
        classify(*args)
    assert message in str(exc.value)
    assert isinstance(exc.value, ValueError)


def test_bad_input_index_is_reported():
    with pytest.raises(InputError, match=r"first at index 2"):
        classify([1.0, 1.0, -1.0], 1.0, 1.0, 0.5, 0.5)


@pytest.mark.parametrize(
    "bad,words",
    [
        (True, "must be a number, got a boolean"),
        (np.bool_(False), "must be a number, got a boolean"),
        ([True, False], "got booleans"),
        (1 + 2j, "got complex numbers"),
        (np.array(["2020-01-01"], dtype="datetime64[D]"), "got dates"),
        (np.array([1], dtype="timedelta64[s]"), "got time differences"),
        ("1.0", "got strings"),
        (None, "got dtype object"),
        (np.array([1.0, 2.0], dtype=object), "got dtype object"),
        ([1, [2]], "must be numeric"),
    ],
)
def test_non_numeric_dtypes_are_refused(bad, words):
    # issue 12: a bool, a date or a string was silently converted to a float
    with pytest.raises(InputError, match=words):
        classify(bad, 1.0, 10.0, 0.5, 0.5)
    with pytest.raises(InputError, match=words):
        dustmap.outcome(1.0, bad, 10.0, 0.5, 0.5)


def test_integer_and_float32_inputs_are_numbers():
    c = classify(np.array([1, 2]), np.int32(3), np.float32(10.0), 0.5, np.array([0.5, 0.5], dtype=np.float16))
    assert c.label_names.tolist() == classify([1.0, 2.0], 3.0, 10.0, 0.5, [0.5, 0.5]).label_names.tolist()

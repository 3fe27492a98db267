"""Stability where numerical methods break (issue: speed against accuracy).

* a relative 1e-9 on either side of every threshold and polygon edge: the
  outcome flips exactly there, the same way in the vectorized library and in
  the scalar oracle;
* the domain edges and beyond (1e-15 g, 1e6 cm/s, mass ratios of 1e20, phi of
  1e-3, exactly 1 and exactly phi_c);
* overflow in the exponential of Eq. guettler_compr_curve; float32 input;
  the F3 cut-off near 937 cm/s; the ends of the P_stick ranges.
numpy warnings are errors for the whole suite (pyproject filterwarnings).
"""

import math

import numpy as np
import pytest
from oracle import oracle_classify
from test_invariants import check_invariants

from dustmap import classify, outcome
from dustmap.model import physics as ph

P, C = 0.15, 0.64
EPS = 1e-9


def both_paths(params, m1, m2, v, phi1, phi2):
    """Label sets from the vectorized code (as a batch) and from the scalar oracle."""
    c = classify(np.atleast_1d(m1), np.atleast_1d(m2), np.atleast_1d(v), np.atleast_1d(phi1), np.atleast_1d(phi2), params)
    vec = {}
    for o in c.outcomes(0):
        vec[o["label"]] = vec.get(o["label"], 0.0) + o["probability"]
    _, ora = oracle_classify(float(m1), float(m2), float(v), float(phi1), float(phi2), params.as_dict())
    ora = dict(ora)
    assert vec.keys() == ora.keys()
    for k in vec:
        assert abs(vec[k] - ora[k]) < 1e-12
    return set(vec)


def v_s1_pair(m, params):
    return float(ph.v_s1(ph.reduced_mass(m, m), params))


def v_s2_of(mp, mt, phip, phit, params):
    a_mu = ph.reduced_radius(ph.radius(mp, phip, params), ph.radius(mt, phit, params))
    return float(ph.v_s2(ph.reduced_mass(mp, mt), a_mu, min(phip, phit), params))


VELOCITY_THRESHOLDS = [
    # (name, m_p, m_t, phi_p, phi_t, threshold velocity fn, labels below, labels above)
    ("S1 pp", 1e-6, 1e-6, P, P, lambda p: v_s1_pair(1e-6, p), {"S1"}, {"S2"}),
    ("S2 pp", 1e-3, 1e-3, P, P, lambda p: v_s2_of(1e-3, 1e-3, P, P, p), {"S2"}, {"B1"}),
    ("S2 cp", 1e-3, 2e-3, C, P, lambda p: v_s2_of(1e-3, 2e-3, C, P, p), {"S2"}, {"B1"}),
    ("frag pp", 1e-3, 1e-3, P, P, lambda p: p.v_frag, {"B1"}, {"F1"}),
    ("frag cc", 1e-3, 1e-3, C, C, lambda p: p.v_frag, {"B1"}, {"F1"}),
    ("frag cp", 1.0, 2.0, C, P, lambda p: p.v_frag, {"B1"}, {"F3"}),
    ("frag pc", 1.0, 2.0, P, C, lambda p: p.v_frag, {"B1"}, {"S4"}),
    ("S4 cC", 1e-3, 1e3, C, C, lambda p: p.v_frag, {"B1"}, {"S4"}),
    ("F2 cC", 1e-3, 1e3, C, C, lambda p: p.v_erosion_compact, {"S4"}, {"F2"}),
    ("S3 pP", 1e-2, 1e4, P, P, lambda p: float(ph.v_s3_porous(1e-2, P, p)), {"B2"}, {"S3"}),
    ("F2 pP", 1e-2, 1e4, P, P, lambda p: p.v_erosion_porous, {"S3"}, {"F2"}),
    ("S3 cP", 1e-2, 1e4, C, P, lambda p: float(ph.v_s3_compact(C, p)), {"B2"}, {"S3"}),
    ("F2 cP", 1e-2, 1e4, C, P, lambda p: p.v_erosion_porous, {"S3"}, {"F2"}),
    ("S4 pC heavy", 1e-2, 1e4, P, C, lambda p: p.v_frag, {"B1"}, {"S4"}),
    ("Exp 4 v cap", 1e-10, 1e-4, P, C, lambda p: p.exp4_v_max, {"S2"}, {"S4"}),
]


@pytest.mark.parametrize("case", VELOCITY_THRESHOLDS, ids=[c[0] for c in VELOCITY_THRESHOLDS])
def test_velocity_thresholds_flip_exactly(params, case):
    name, mp, mt, phip, phit, vfn, below, above = case
    vt = vfn(params)
    # the tests' points must be where the described flip happens (a test that cannot fail is a defect)
    assert both_paths(params, mp, mt, vt * (1 - EPS), phip, phit) == below
    assert both_paths(params, mp, mt, vt * (1 + EPS), phip, phit) == above


MASS_THRESHOLDS = [
    # (name, m threshold fn, v, ratio m_t/m_p, phi_p, phi_t, labels below, labels above)
    ("pP S2 limit", lambda p: p.pP_s2_mass_max, 10.0, 1e6, P, P, {"S2"}, {"S2", "B2"}),
    ("pP B2 limit", lambda p: p.pP_b2_mass_min, 5.0, 1e6, P, P, {"S2", "B2"}, {"B2"}),
    ("pC 1.6e-4 g", lambda p: p.pC_s4_mass_min, 50.0, 1e6, P, C, {"B1"}, {"S2"}),
    ("pC Exp 4 mass", lambda p: p.exp4_mass_max, 100.0, 1e6, P, C, {"S2"}, {"B1"}),
    ("Exp 18 E-F edge", lambda p: 1e-8, 100.0, 1e6, P, C, {"B1"}, {"S2", "B1"}),
]


@pytest.mark.parametrize("case", MASS_THRESHOLDS, ids=[c[0] for c in MASS_THRESHOLDS])
def test_mass_thresholds_flip_exactly(params, case):
    name, mfn, v, ratio, phip, phit, below, above = case
    m = mfn(params)
    lo, hi = m * (1 - EPS), m * (1 + EPS)
    assert both_paths(params, lo, lo * ratio, v, phip, phit) == below
    assert both_paths(params, hi, hi * ratio, v, phip, phit) == above


def _edges(params):
    xs = np.log10(params.exp18_polygon_v)
    ys = np.log10(params.exp18_polygon_m)
    n = len(xs)
    return [(xs[i], ys[i], xs[(i + 1) % n], ys[(i + 1) % n]) for i in range(n)]


@pytest.mark.parametrize("edge", [0, 1, 2, 3, 5])  # edge 4 (E-F, 1e-8 g) is horizontal: see MASS_THRESHOLDS
@pytest.mark.parametrize("t", [0.25, 0.5, 0.75])
def test_exp18_polygon_edges(params, edge, t):
    x1, y1, x2, y2 = _edges(params)[edge]
    if y1 == y2:
        pytest.skip("horizontal edge: tested in the mass direction (test_mass_thresholds)")
    lm = y1 + t * (y2 - y1)
    lv = x1 + t * (x2 - x1)
    m, v = 10**lm, 10**lv
    lo = both_paths(params, m, m * 1e6, v * (1 - EPS), P, C)
    hi = both_paths(params, m, m * 1e6, v * (1 + EPS), P, C)
    assert lo != hi  # the outcome flips exactly at the edge
    assert {"S2", "B1"} in (lo, hi)  # one side is the P_stick = 0.5 island


def test_rm_and_phic_edges(params):
    m = 1e-3
    assert classify(m, m * params.r_m, 10.0, P, P, params).type_names == "pp"
    assert classify(m, m * params.r_m * (1 + EPS), 10.0, P, P, params).type_names == "pP"
    assert classify(m, 2 * m, 10.0, params.phi_c, params.phi_c, params).type_names == "cc"
    assert classify(m, 2 * m, 10.0, params.phi_c * (1 - EPS), params.phi_c, params).type_names == "pc"


def test_f3_cutoff(params):
    vc = ph.f3_cutoff_velocity(params)
    assert 936 < vc < 937
    o = outcome([1e-3, 1e-3], [2e-3, 2e-3], [vc * (1 - EPS), vc * (1 + EPS)], P, C, params)
    assert o.primary.mass_transferred[0] > 0 and o.primary.mass_transferred[1] == 0
    assert o.primary.mass_transferred[0] < 1e-9 * 1e-3
    assert o.classification.growth.tolist() == [0, 1]  # green -> yellow (D17)
    # cp: the compact projectile's gain vanishes, the porous target still fragments (red)
    o2 = outcome([1e-3, 1e-3], [2e-3, 2e-3], [vc * (1 - EPS), vc * (1 + EPS)], C, P, params)
    assert o2.primary.mass_transferred[1] == 0 and o2.classification.growth.tolist() == [2, 2]


def test_p_stick_range_ends(params):
    lo, hi = params.pP_s2_mass_max, params.pP_b2_mass_min
    ps = ph.p_stick_pP(np.array([lo * (1 - EPS), lo, lo * (1 + EPS), hi * (1 - EPS), hi, hi * (1 + EPS)]), params)
    assert ps[0] == 1.0 and ps[1] == 1.0 and 1 - 1e-9 < ps[2] < 1.0
    assert 0.0 < ps[3] < 1e-9 and ps[4] == 0.0 and ps[5] == 0.0


def test_compression_curve_overflow(params):
    # Eq. guettler_compr_curve's exp((lg p - lg p_m)/Delta) overflows float64 for
    # lg p > ~ 4 + 0.58 * 709 = 415: the stable form saturates at phi_2 silently
    p = np.array([0.0, 1e-300, 1e-30, 1e4, 1e30, 1e300, np.finfo(float).max])
    out = ph.phi_comp(p, params)
    assert np.all(np.isfinite(out)) and np.all(out > 0) and np.all(out <= params.phi_2)
    assert out[-1] == params.phi_2
    assert np.all(np.diff(out) >= 0)  # monotonic
    # and through the whole B1 chain at absurd velocities
    assert np.isfinite(ph.b1_compaction(1e6, 0.5, params))
    assert np.isfinite(ph.b1_compaction(1e-30, 0.5, params))


def test_beyond_the_domain():
    m = np.array([1e-15, 1e-15, 1e-15, 1e2, 1e5, 1e-15])
    m2 = np.array([1e-15, 1e5, 1e-15 * 1e20, 1e2, 1e5, 1e5])
    v = np.array([1e6, 1e-6, 1e6, 1e6, 1e-4, 10.0])
    phi1 = np.array([1e-3, 1.0, 0.4, 1e-3, 1.0, 0.4])
    phi2 = np.array([1.0, 1e-3, 1e-3, 0.4, 0.4, 1.0])
    check_invariants(m, m2, v, phi1, phi2)


@pytest.mark.parametrize("phi", [1e-3, 0.4, 1.0])
def test_phi_edges_everywhere(phi):
    mp = np.logspace(-15, 5, 41)
    v = np.logspace(-4, 6, 41)
    M, V = np.meshgrid(mp, v)
    for ratio in (1.0, 1e3, 1e20):
        check_invariants(M.ravel(), M.ravel() * ratio, V.ravel(), np.full(M.size, phi), np.full(M.size, 0.15))


def test_float32_input(params):
    rng = np.random.default_rng(32)
    n = 20000
    m1 = (10 ** rng.uniform(-12, 2, n)).astype(np.float32)
    m2 = (10 ** rng.uniform(-12, 2, n)).astype(np.float32)
    v = (10 ** rng.uniform(-4, 4, n)).astype(np.float32)
    f1 = rng.uniform(0.01, 1, n).astype(np.float32)
    f2 = rng.uniform(0.01, 1, n).astype(np.float32)
    c32 = classify(m1, m2, v, f1, f2, params)
    c64 = classify(*(x.astype(np.float64) for x in (m1, m2, v, f1, f2)), params)
    np.testing.assert_array_equal(c32.label, c64.label)
    np.testing.assert_array_equal(c32.p_label, c64.p_label)
    assert c32.mp.dtype == np.float64  # computed in double precision


def test_no_flip_flop_along_velocity(params):
    # along a fine velocity line the label changes only at the known thresholds
    v = np.logspace(-4, 4, 20001)
    for mp, mt, phip, phit, expected in [
        (1e-3, 1e-3, P, P, 3),  # S1 | S2 | B1 | F1
        (1e-2, 1e4, P, P, 4),  # S1 | S2/B2 | B2 | S3 | F2
        (1e-7, 1e-1, P, C, 3),  # S1 | B1 | island | S4
    ]:
        c = classify(mp, mt, v, phip, phit, params)
        key = c.label.astype(int) * 100 + c.alt_label.astype(int)
        assert np.count_nonzero(np.diff(key)) == expected, (mp, mt)


def test_math_matches_numpy_on_thresholds(params):
    # the scalar (math) and vectorized (numpy) threshold formulas agree to rounding
    a = ph.radius(1e-3, P, params)
    v_np = float(ph.v_s2(5e-4, a / 2, P, params))
    v_math = (15 / 32 * 5e-4 * (a / 2) ** 2 / params.G) ** (1 / 3) * (
        2 * P ** (2 / 3) * params.E0 / (params.a0**2 * 5e-4 * params.epsilon**2)
    ) ** (5 / 6)
    assert math.isclose(v_np, v_math, rel_tol=1e-13)


def test_extreme_but_supported_inputs():
    # the supported box (MASS_LIMITS, VELOCITY_LIMITS, PHI_MIN) reaches far beyond the
    # model's domain; everything stays finite and warning-free there (filterwarnings = error)
    from dustmap.model.classify import MASS_LIMITS, PHI_MIN, VELOCITY_LIMITS

    ms = [MASS_LIMITS[0], 1e-15, 1.0, 1e15, MASS_LIMITS[1]]
    vs = [VELOCITY_LIMITS[0], 1e-4, 1.0, 1e4, VELOCITY_LIMITS[1]]
    phis = [PHI_MIN, 1e-10, 0.15, 0.4, 1.0]
    grid = [g.ravel() for g in np.meshgrid(ms, ms, vs, phis, phis)]
    check_invariants(*grid)


@pytest.mark.parametrize(
    "args, message",
    [
        ((1e31, 1.0, 1.0, 0.1, 0.1), "m1 = 1e+31 g lies outside the supported range [1e-30, 1e+30] g"),
        ((1.0, 1e-31, 1.0, 0.1, 0.1), "m2 = 1e-31 g lies outside the supported range"),
        ((1.0, 1.0, 1e308, 0.1, 0.1), "v = 1e+308 cm/s lies outside the supported range"),
        ((1.0, 1.0, 1.0, 1e-31, 0.1), "phi1 = 1e-31 is below the supported minimum 1e-30"),
        ((5e-324, 1.0, 1.0, 0.1, 0.1), "m1 = 4.94066e-324 g lies outside"),
    ],
)
def test_beyond_supported_inputs_rejected(args, message):
    from dustmap import InputError

    with pytest.raises(InputError) as exc:
        classify(*args)
    assert message in str(exc.value)


def _labels_of(c):
    out = {}
    for o in c.outcomes(0):
        out[o["label"]] = out.get(o["label"], 0.0) + o["probability"]
    return set(out)


EXACT = [
    # (name, m_p, m_t, phi_p, phi_t, v (exactly the threshold), labels, why)
    ("v_frag is not fragmenting", 1e-3, 1e-3, P, P, 100.0, {"B1"}, "Eq. canonic_frag_threshold: v > 100"),
    ("cC erosion from 2500", 1e-3, 1e3, C, C, 2500.0, {"F2"}, "Eq. 25ms: v_er >= 2500"),
    ("cP erosion from 350", 1e-2, 1e4, C, P, 350.0, {"F2"}, "v_er >= 350"),
    ("pP erosion from 350", 1e-2, 1e4, P, P, 350.0, {"F2"}, "v_er >= 350"),
    ("Exp 4 cap inclusive", 1e-10, 1e-4, P, C, 200.0, {"S2"}, "up to 200 cm/s"),
]


@pytest.mark.parametrize("case", EXACT, ids=[c[0] for c in EXACT])
def test_exactly_on_velocity_thresholds(params, case):
    _, mp, mt, phip, phit, v, labels, why = case
    assert _labels_of(classify(mp, mt, v, phip, phit, params)) == labels, why


def test_exactly_on_computed_thresholds(params):
    # S3 holds from the threshold on (v >= v_S3): the threshold value itself is S3
    v3c = float(ph.v_s3_compact(C, params))
    assert _labels_of(classify(1e-2, 1e4, v3c, C, P, params)) == {"S3"}
    v3p = float(ph.v_s3_porous(1e-2, P, params))
    assert _labels_of(classify(1e-2, 1e4, v3p, P, P, params)) == {"S3"}
    # pc growth turns neutral at the cut-off itself (v >= f3_a / f3_b, D17)
    vc = ph.f3_cutoff_velocity(params)
    assert classify(1e-3, 2e-3, vc, P, C, params).growth == 1


def _label_of(o):
    from dustmap import LABELS

    return LABELS[int(np.ravel(o.classification.label)[0])]


def test_exactly_on_mass_limits(params):
    # pC: m_p >= 1.6e-4 g is the heavy branch (S2 below v_S2 ~ 128 cm/s); just below it is B1
    m = params.pC_s4_mass_min
    assert _labels_of(classify(m, m * 1e6, 50.0, P, C, params)) == {"S2"}
    assert _labels_of(classify(m * (1 - EPS), m * 1e6, 50.0, P, C, params)) == {"B1"}
    # Exp 4: m_p <= 8e-10 g inclusive
    m4 = params.exp4_mass_max
    assert _labels_of(classify(m4, m4 * 1e6, 100.0, P, C, params)) == {"S2"}
    o = outcome(m4, m4 * 1e6, 100.0, P, C, params)  # and it compacts the projectile (Eq. porosity_S2b)
    o2 = outcome(m4 * (1 + EPS), m4 * (1 + EPS) * 1e6, 100.0, P, C, params)
    assert _label_of(o2) == "B1"
    vt, vp = m4 * 1e6 / (params.rho0 * C), m4 / (params.rho0 * P)
    np.testing.assert_allclose(o.primary.phi[0], (vt * C + vp * P) / (vt + vp * P / (1.5 * P)), rtol=1e-13)


def test_exactly_phi_c_in_products(params):
    from dustmap import LABELS

    pc_ = params.phi_c
    # a projectile at exactly phi_c is compact: it survives F2 (D20) and penetrates by Eq. S3_threshold_compact
    o = outcome(1e-3, 1.0, 400.0, pc_, P, params)
    assert LABELS[int(np.ravel(o.classification.label)[0])] == "F2" and o.primary.mass[1] == 1e-3
    v3c = float(ph.v_s3_compact(pc_, params))
    o = outcome(1e-2, 1e4, 1.01 * v3c, pc_, P, params)
    assert LABELS[int(np.ravel(o.classification.label)[0])] == "S3"
    vt, vp = 1e4 / (params.rho0 * P), 1e-2 / (params.rho0 * pc_)
    v_new = vt + 1.25 * vp - params.gamma * 1e-2 * 1.01 * v3c
    np.testing.assert_allclose(o.primary.phi[0], (vt * P + vp * pc_) / v_new, rtol=1e-13)
    # a target at exactly phi_c is compact: cC erosion uses Eq. mass_loss_erosion_compact
    o = outcome(1e-3, 1e3, 5000.0, pc_, pc_, params)
    np.testing.assert_allclose(o.primary.mass_eroded, ph.erosion_mass_compact(1e-3, 5000.0, params), rtol=1e-14)


def test_centrifugal_check_matters_when_it_binds(params):
    # Eq. centrifugal never binds for Table 2 (v_cent ~ 2.75e4 cm/s); with a tiny tensile
    # strength it does, and the vectorized code and the oracle must agree on where
    p = params.replace(T=1e-2)
    assert _labels_of(classify(1e-3, 1e-3, 10.0, P, P, params)) == {"S2"}
    assert _labels_of(classify(1e-3, 1e-3, 10.0, P, P, p)) == {"B1"}
    rng = np.random.default_rng(7)
    for _ in range(300):
        m = 10 ** rng.uniform(-12, 2)
        args = (m, m * 10 ** rng.uniform(0, 8), 10 ** rng.uniform(-4, 4), rng.uniform(0.01, 1), rng.uniform(0.01, 1))
        both_paths(p, *args)


def test_exp18_p_stick_other_value(params):
    # the island's probability is a parameter; 0.3 must be the sticking share, not the bouncing one
    p = params.replace(exp18_p_stick=0.3)
    c = classify(1e-7, 1e-1, 100.0, P, C, p)
    got = {}
    for o in c.outcomes(0):
        got[o["label"]] = got.get(o["label"], 0.0) + o["probability"]
    assert got == pytest.approx({"S2": 0.3, "B1": 0.7})
    both_paths(p, 1e-7, 1e-1, 100.0, P, C)

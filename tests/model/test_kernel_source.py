"""The compiled kernel's source and forms, without numba: generated code run as plain Python.

The same source numba compiles (dustmap/model/kernel_source.py) runs here as
Python functions, so its rule logic, the growth exceptions, the open-collision
handling and every comparison form are checked against the numpy path on every
machine, numba or not.  tests/model/test_kernel.py repeats the equivalence with
the compiled kernel.
"""

import math
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from test_regression import golden_grid
from test_pairs import assert_same_classification as assert_same
from test_scalar_path import _stability_points

import dustmap
from dustmap.model import kernel_source as ks
from dustmap.model.classify import input_arrays
from dustmap.model.conditions import GUARD, Cmp
from dustmap.model.kernel import classify_arrays
from dustmap.model.kernel_batch import constants, polygon_edges
from dustmap.model.kernel_template import FLAG_SOURCES
from dustmap.model.polygon import exp18_edge_crossings
from dustmap.model.kernel_forms import CBRT_MAX_ULP, CBRT_SOURCE, EXACT, FORMS, INTERMEDIATES
from dustmap.model.panels import PANEL_RULES, PanelInputs

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks.common import make_sample  # noqa: E402

PY = types.SimpleNamespace(**ks.python_namespace())


def check_python(m1, m2, v, phi1, phi2, params, r_m=None):
    """The generated passes, run as Python, give classify's numpy path exactly."""
    got = classify_arrays(*input_arrays(m1, m2, v, phi1, phi2), params, r_m, module=PY)
    assert_same(got, dustmap.classify(m1, m2, v, phi1, phi2, params, r_m))
    return got


@pytest.fixture(autouse=True)
def numpy_path(monkeypatch):
    monkeypatch.setenv("DUSTMAP_KERNEL", "numpy")  # the reference: classify's numpy path


def test_source_is_deterministic_and_complete():
    src = ks.kernel_source()
    assert src == ks.kernel_source()
    compile(src, "kernel", "exec")
    assert "def classify_pass(" in src and "def values_pass(" in src and "def _block(" in src
    names = ks.constant_names()
    assert len(names) == len(set(names)) and tuple(names) == PY.CONSTANT_NAMES
    # every comparison of every rule table is decided in the kernel, exactly or guarded
    for panel, rules in PANEL_RULES.items():
        for r in rules:
            for a in r.when.atoms:
                if isinstance(a, Cmp) and a.rhs.kind == "threshold":
                    assert a.rhs.name in FORMS or a.rhs.name in EXACT, (panel, a)
    assert ks.FLAG_NAMES == ("exp18_below", "exp18_inside") and ks.PROB_NAMES == ("p_stick_pP",)
    assert set(FLAG_SOURCES) == set(ks.FLAG_NAMES)  # the values pass derives every flag from the crossings
    assert ks.VALUE_TYPES == {"exp18_below": (5,), "exp18_inside": (5,), "p_stick_pP": (4,)}


@pytest.mark.parametrize("polygon", [{}, {"exp18_polygon_v": (10.0, 1000.0, 10.0, 1000.0), "exp18_polygon_m": (1e-9, 1e-5, 1e-5, 1e-9)}])
def test_polygon_edges_give_polygon_py_crossings(params, polygon):
    # the values pass's edges, in polygon.py's operations, cross every mass line where polygon.py does
    p = params.replace(**polygon)
    e = polygon_edges(p)
    lm = np.log10(10 ** np.random.default_rng(8).uniform(-11, -2, 5000))
    mine = [((y1 > lm) != (y2 > lm), x1 + (lm - y1) * dx / dy) for x1, y1, y2, dx, dy in e.T]
    theirs = exp18_edge_crossings(lm, p)
    assert len(mine) == len(theirs)
    for (s1, x1), (s2, x2) in zip(mine, theirs):
        np.testing.assert_array_equal(s1, s2)
        np.testing.assert_array_equal(x1, x2)


def test_source_follows_the_rule_tables(monkeypatch):
    # a changed rule table changes the source, hence the cached module's name (dustmap.model.kernel)
    before = ks.kernel_source()
    rules = dict(PANEL_RULES)
    rules["cc"] = rules["cc"][:1] + rules["cc"][2:]  # drop the F1 rule
    monkeypatch.setattr(ks, "PANEL_RULES", rules)
    assert ks.kernel_source() != before


def test_word_packs_four_codes():
    w = ks.word(3, 4, 1, 2)
    assert [(w >> s & 255) - 1 for s in (0, 8, 16, 24)] == [3, 4, 1, 2]
    assert (ks.word(0) >> 8 & 255) == 0 and (ks.word(0) >> 24 & 255) == 0  # no alternative: -1 + 1


def test_golden_grid(params):
    check_python(*golden_grid(), params)


def test_stability_cases(params):
    check_python(*np.array(list(_stability_points(params))).T, params)


def test_random_sample(params):
    check_python(*make_sample(20_000, seed=11), params)


@pytest.mark.parametrize(
    "over",
    [{"s2_phi": "mean", "b1_breakup_body": "target"}, {"s2_phi": "projectile", "b1_breakup_body": "projectile"}, {"s2_phi": "target", "r_m": 1000.0},
     {"exp18_p_stick": 0.0}, {"exp18_p_stick": 1.0}, {"epsilon": 0.2, "T": 1e-2}],
)  # fmt: skip
def test_other_parameters(params, over):
    p = params.replace(**over)
    m1, m2, v, phi1, phi2 = make_sample(5_000, seed=13)
    check_python(m1, m2, v, phi1, phi2, p)
    check_python(m1, m2, v, phi1, phi2, p, r_m=100.0)


def test_open_buffers_grow(params):
    # more open collisions (light pC in the polygon's box: numpy computes the flags) than the buffers hold
    n = 9 * ks.BLOCK
    rng = np.random.default_rng(3)
    mp = 10 ** rng.uniform(-8, -5, n)
    v = 10 ** rng.uniform(1.5, 2.6, n)
    check_python(mp, mp * 1e6, v, 0.15, 0.64, params)


def test_invalid_input_names_it(params):
    with pytest.raises(dustmap.InputError, match=r"v must be > 0 cm/s, got -1 \(first at index 2\)"):
        classify_arrays(*input_arrays([1.0] * 3, 2.0, [1.0, 2.0, -1.0], 0.5, 0.5), params, module=PY)
    with pytest.raises(dustmap.InputError, match="phi2 must be finite"):
        classify_arrays(*input_arrays([1.0] * 3, 2.0, 1.0, 0.5, [0.5, np.nan, 0.5]), params, module=PY)


# --------------------------------------------------------------------------
# the forms: within a relative 1e-13 of numpy's thresholds (the guard is 1e-12)
# --------------------------------------------------------------------------
def _form_ratios(name, mp, mt, v, php, pht, p):
    """(lhs / rhs)^(1/k) of each part of a form, as the kernel computes them (Python floats)."""
    K = dict(zip(PY.CONSTANT_NAMES, constants(p, None, PY.CONSTANT_NAMES)))
    env = {"math": math, "_cbrt": PY._cbrt, "vv": v, "mp": mp, "mt": mt, "php": php, "pht": pht, **{"k_" + k: x for k, x in K.items()}}
    form = FORMS[name]

    def need(n):
        src, deps = INTERMEDIATES[n]
        for d in deps:
            need(d)
        env[n] = eval(src, env)  # noqa: S307 - the kernel's own source

    for n in form.needs:
        need(n)
    return [(eval(lhs, env) / eval(rhs, env)) ** (1.0 / k) for lhs, rhs, k in form.parts]  # noqa: S307


def _domain(n, seed):
    rng = np.random.default_rng(seed)
    mp = 10 ** rng.uniform(-30, 30, n)
    mt = mp * 10 ** rng.uniform(0, 30, n)
    mt = np.minimum(mt, 1e30)
    return mp, mt, 10 ** rng.uniform(-30, 30, n), 10 ** rng.uniform(-30, 0, n), 10 ** rng.uniform(-30, 0, n)


@pytest.mark.parametrize("name", sorted(FORMS))
@pytest.mark.parametrize("set_", ["default", "extreme_low", "extreme_high"])
def test_form_matches_numpy_threshold(params, name, set_):
    over = {
        "default": {},
        "extreme_low": {"G": 1.0, "E0": 1e-4, "a0": 1e-7, "epsilon": 1e-3, "T": 1e10, "rho0": 0.1, "E_t": 1e10, "E_min": 1e-8, "gamma": 1e-6},
        "extreme_high": {"G": 1e12, "E0": 1e-12, "a0": 1e-2, "epsilon": 1.0, "T": 1e-3, "rho0": 30.0, "E_t": 1.0, "E_min": 1e4, "gamma": 10.0},
    }[set_]
    p = params.replace(**over)
    mp, mt, _, php, pht = _domain(300, seed=len(name) + len(set_))
    c = PanelInputs(mp, mt, None, php, pht, p)
    if name == "v_s3_porous":  # the form's parts are the two thresholds of the maximum
        ts = [np.sqrt(2.0 * p.E_min / mp), np.power(mp * p.E_t**3 / (2.0 * p.rho0**4 * np.power(php, 4.0)), 1.0 / 6.0)]
    else:
        ts = [np.broadcast_to(getattr(c, name), mp.shape)]
    f = 10 ** np.random.default_rng(1).uniform(-0.3, 0.3, mp.size)  # v near the threshold
    worst = 0.0
    for j, t in enumerate(ts):
        for i in range(mp.size):
            v = float(t[i] * f[i])
            ratio = _form_ratios(name, float(mp[i]), float(mt[i]), v, float(php[i]), float(pht[i]), p)[j]
            worst = max(worst, abs(ratio / (v / t[i]) - 1.0))
    assert worst < GUARD / 10, worst  # measured ~1e-15


def _vector_cbrt():
    ns = {"njit": lambda *a, **k: (lambda f: f), "f2i": lambda x: x.view(np.int64), "i2f": lambda i: np.asarray(i).view(np.float64)}
    exec(CBRT_SOURCE, ns)  # noqa: S102
    return ns


def test_cbrt_start_within_3_5_percent_for_every_mantissa():
    # the start depends on the high word only, periodically in the exponent (period 3): every class
    cb = _vector_cbrt()
    m = np.arange(1 << 20, dtype=np.int64) << 32
    worst = 0.0
    for e in (1023, 1024, 1025):
        for low in (0, (1 << 32) - 1):
            x = ((np.int64(e) << 52) | m | low).view(np.float64)
            worst = max(worst, float(np.max(np.abs(cb["_cbrt_start"](x) * np.cbrt(x) - 1.0))))
    assert worst < 0.035


def test_cbrt_accuracy():
    cb = _vector_cbrt()
    rng = np.random.default_rng(5)
    x = np.concatenate([10 ** rng.uniform(-300, 300, 200_000), np.array([1.0, 8.0, 27.0, 2.0, 0.5, 1e-300, 1e300, np.nextafter(1.0, 2.0)])])
    ulp = np.abs(cb["_cbrt"](x) - np.cbrt(x)) / np.spacing(np.cbrt(x))
    assert ulp.max() <= CBRT_MAX_ULP
    assert PY._cbrt(27.0) == pytest.approx(3.0, rel=1e-15)


def test_forcing_the_kernel_without_numba_is_an_error(monkeypatch, params):
    from dustmap.model import kernel

    monkeypatch.setitem(kernel._STATE, "module", None)
    monkeypatch.setitem(kernel._STATE, "installed", False)
    monkeypatch.setenv("DUSTMAP_KERNEL", "numba")
    with pytest.raises(ImportError, match=r"DUSTMAP_KERNEL=numba, but numba is not installed \(pip install \"dustmap\[fast\]\"\)"):
        dustmap.classify([1.0, 2.0], 3.0, 4.0, 0.5, 0.5, params)
    monkeypatch.setenv("DUSTMAP_KERNEL", "auto")
    assert dustmap.classify([1.0, 2.0], 3.0, 4.0, 0.5, 0.5, params).label.shape == (2,)  # auto: numpy

"""Red-team cases of the library entry points (issue 12), kept as tests.

Each one was a wrong-but-plausible result, a traceback instead of InputError,
or an unbounded cost before it was fixed: numbers read one way under explicit
YAML tags, numpy scalars in overrides, a huge Exp 18 polygon, masked arrays,
float128 beyond float64, ``r_m`` and ``params`` of the wrong kind, ``Pairs``
velocities that are not numbers and ``out`` arrays that cannot take the result.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import dustmap
from dustmap import InputError, Pairs, classify, load_params, outcome
from dustmap.io.yamlfile import safe_yaml_load
from dustmap.model.params import MAX_VERTICES, ParameterError


# --------------------------------------------------------------------------
# numbers one way, also under explicit tags
# --------------------------------------------------------------------------
@pytest.mark.parametrize("text", ["!!int 0x10", "!!int 0o12", "!!int 1:30", "!!float 1:45:20.0", "!!float 6_320", "!!float .inf", "!!int 1e3"])
def test_explicit_tags_do_not_bring_back_yaml_11_numbers(text):
    # "!!float 1:45:20.0" was sexagesimal 6320 and "!!float 6_320" 6320; "!!int 0x10" a ValueError traceback
    with pytest.raises(ParameterError, match=r"--set: cannot parse value for 'G'.*is not a decimal"):
        load_params(overrides={"G": text})


def test_explicit_decimal_tags_and_huge_integers():
    assert safe_yaml_load("a: !!int 010")["a"] == 10 and safe_yaml_load("a: !!float 7")["a"] == 7.0
    # 5000 digits: Python refuses int() of them (ValueError traceback before); now a float, inf, refused by name
    with pytest.raises(ParameterError, match="'G' must be finite, got inf"):
        load_params(overrides={"G": "1" * 5000})


def test_numpy_scalars_are_numbers_in_overrides():
    p = load_params(overrides={"G": np.float32(7.0), "nu_0": np.int64(800)})
    assert (p.G, p.nu_0) == (7.0, 800.0) and p.identity()["overrides"] == {"G": 7.0, "nu_0": 800.0}
    for bad in (np.bool_(True), True, 1 + 0j):
        with pytest.raises(ParameterError, match="'G' must be a number"):
            load_params(overrides={"G": bad})


def test_polygon_vertex_count_is_bounded():
    # 100k vertices in a 1 MiB file made the one-line check quadratic: a hang at load time
    v = np.geomspace(20, 700, MAX_VERTICES + 1)
    m = np.geomspace(1e-9, 1e-4, MAX_VERTICES + 1)[::-1] * (1 + 0.5 * np.sin(np.arange(MAX_VERTICES + 1)))
    with pytest.raises(ParameterError, match=f"needs 3 to {MAX_VERTICES} vertices, got {MAX_VERTICES + 1}"):
        load_params(overrides={"exp18_polygon_v": v.tolist(), "exp18_polygon_m": m.tolist()})


# --------------------------------------------------------------------------
# classify / outcome inputs
# --------------------------------------------------------------------------
def test_masked_arrays_are_refused_not_unmasked():
    m1 = np.ma.masked_array([1e-3, 1e-3], mask=[False, True])
    for fn in (classify, outcome):
        with pytest.raises(InputError, match="m1 has masked values"):
            fn(m1, 1.0, 10.0, 0.5, 0.5)
    assert classify(np.ma.masked_array([1e-3, 1e-3]), 1.0, 10.0, 0.5, 0.5).label.shape == (2,)


def test_float128_beyond_float64_is_not_finite_without_a_warning():
    big = np.array([np.longdouble("1e4000")]) if np.finfo(np.longdouble).max > 1e4000 else np.array([np.inf])
    with pytest.raises(InputError, match="m1 must be finite, got inf"):
        classify(big, 1e-3, 10.0, 0.15, 0.15)


@pytest.mark.parametrize("r_m", [True, np.bool_(True), np.array([10.0, 20.0]), "10", 10**400, 0.5, 1e300, float("nan")])
def test_r_m_of_the_wrong_kind_is_an_input_error(r_m):
    for fn in (classify, outcome):
        # 1e300: r_m * m_p overflowed (a RuntimeWarning); the range is the parameter r_m's, as for --rm
        with pytest.raises(InputError, match=r"r_m must be a finite number in \[1, 100000\]") as info:
            fn([1e-3], 1e-2, 10.0, 0.5, 0.5, r_m=r_m)
        assert len(str(info.value)) < 120  # a 400-digit r_m is quoted cut short


def test_r_m_numpy_scalars_and_0d_arrays_are_fine():
    for r_m in (np.int32(5), np.float64(5.0), np.array(5.0)):
        assert classify(1e-3, 1e-2, 10.0, 0.5, 0.5, r_m=r_m).ctype == classify(1e-3, 1e-2, 10.0, 0.5, 0.5, r_m=5.0).ctype


@pytest.mark.parametrize("params", ["guettler2010", {}, 5])
def test_params_must_be_a_params_object(params):
    for call in (lambda: classify(1e-3, 1.0, 10.0, 0.5, 0.5, params=params), lambda: outcome(1e-3, 1.0, 10.0, 0.5, 0.5, params=params),
                 lambda: Pairs(1e-3, 1.0, 0.5, 0.5, params=params)):
        with pytest.raises(TypeError, match=r"params must be a Params \(dustmap.load_params"):
            call()


# --------------------------------------------------------------------------
# Pairs
# --------------------------------------------------------------------------
@pytest.fixture
def pairs():
    return Pairs([1e-3, 1e-3], [1e-3, 1.0], 0.15, 0.64)


@pytest.mark.parametrize("v", ["10", ["10", "20"], True, np.array([10, 20], dtype=object), np.datetime64(1, "s"), None, 1 + 0j])
def test_pairs_velocities_must_be_numbers(pairs, v):
    # each was converted silently ("10" -> 10.0, True -> 1.0, a date -> 1.0) before
    with pytest.raises(InputError, match="^v must be"):
        pairs.classify(v)


def test_pairs_numeric_velocities_still_work(pairs):
    ref = classify([1e-3, 1e-3], [1e-3, 1.0], 10.0, 0.15, 0.64).label
    for v in (np.float16(10), np.int64(10), [10, 10], np.array(10.0)):
        assert (pairs.classify(v).label == ref).all()


def test_pairs_out_that_cannot_take_the_result(pairs):
    e = pairs.empty()
    ro = np.zeros(2, np.int8)
    ro.setflags(write=False)
    bad = {
        "shape": np.zeros(5, np.int8),  # was filled partly and returned, garbage in the other 3
        "dtype": np.zeros(2, np.float64),  # was a numpy casting TypeError
        "read-only": ro,  # was a numpy WRITEBACKIFCOPY ValueError
        "strided 2-D": np.zeros((2, 2), np.int8)[:, 0],
    }
    for what, arr in bad.items():
        with pytest.raises(ValueError, match=r"out.label must be a writeable C-contiguous int8 array of shape \(2,\)"):
            pairs.classify(10.0, out=dataclasses.replace(e, label=arr))
    other = Pairs([1e-3, 1e-3], [1e-3, 1.0], 0.15, 0.64)
    for out in (other.empty(), other):
        with pytest.raises(ValueError, match="made by this Pairs"):
            pairs.classify(10.0, out=out)
    assert pairs.classify(10.0, out=e) is e


def test_public_names_still_there():
    assert dustmap.InputError is InputError and dustmap.Pairs is Pairs


def test_deep_nesting_without_libyaml(monkeypatch):
    # PyYAML's pure-Python loader (no libyaml in the build) raised RecursionError: a traceback
    import yaml

    from dustmap.io import yamlfile

    monkeypatch.delattr(yaml, "CSafeLoader", raising=False)
    monkeypatch.setattr(yamlfile, "_LOADERS", {})
    with pytest.raises(ParameterError, match=r"cannot parse value for 'G'.*exceeded maximum nesting depth"):
        load_params(overrides={"G": "[" * 5000 + "]" * 5000})
    assert yamlfile.safe_yaml_load("a: [[1]]") == {"a": [[1]]}

"""Experiment support (dustmap.maps.support): distance in dex to the nearest Table 1 box of a collision's panel."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dustmap import TYPES, classify
from dustmap.maps.experiments import load_experiments
from dustmap.maps.support import support, support_boxes, support_record
from dustmap.maps.types import type_regions
from dustmap.maps import MapSettings
from dustmap.model.params import load_params

P = load_params()
EXPS = {e.id: e for e in load_experiments()}


def _clip_distance(b, x, y):
    """Independent form: the nearest point of a closed box is the clipped point."""
    return math.hypot(x - min(max(x, b.x0), b.x1), y - min(max(y, b.y0), b.y1))


def test_inside_a_box_is_zero_and_names_it():
    r = EXPS[17].rows[0]
    v, m = math.sqrt(r.v_min * r.v_max), math.sqrt(r.m_min * r.m_max)
    s = support("pC", m, v)
    assert int(s.experiment) == 17 and float(s.distance_dex) == 0.0


def test_distance_along_an_axis_and_to_a_corner():
    r = EXPS[19].rows[0]  # cp and pc: only Exp 19
    m = math.sqrt(r.m_min * r.m_max)
    s = support("cp", m, 10 * r.v_max)
    assert int(s.experiment) == 19 and float(s.distance_dex) == pytest.approx(1.0, abs=1e-12)
    s = support("pc", 100 * r.m_max, r.v_min / 1000)
    assert float(s.distance_dex) == pytest.approx(math.hypot(2.0, 3.0), abs=1e-12)


def test_exp12_offscale_row_uses_its_true_mass():
    """cC has only Exp 12 (3.5e-15 g, below the 1e-12 g floor): measured to the true row, not the drawn edge."""
    s = support("cC", 1e-12, 3000.0)
    assert int(s.experiment) == 12
    assert float(s.distance_dex) == pytest.approx(math.log10(1e-12 / 3.5e-15), abs=1e-12)


def test_exp18_is_its_polygon():
    s = support("pC", 1e-7, 150.0)  # inside the polygon (the S2/B1 island)
    assert (int(s.experiment), float(s.distance_dex)) == (18, 0.0)
    # 800 cm/s at 1e-7 g is a vertex: 0.1 dex to the right of it is 0.1 dex away (nothing else is nearer)
    s = support("pC", 1e-7, 800.0 * 10**0.1)
    assert int(s.experiment) == 18 and float(s.distance_dex) == pytest.approx(0.1, abs=1e-12)


def test_panel_without_boxes():
    s = support("cc", [1e-6, 1.0], [1.0, 100.0])
    assert s.experiment.tolist() == [0, 0] and np.all(np.isinf(s.distance_dex))
    assert support_record("cc", 1e-3, 10.0) == {"panel": "cc", "experiment": None, "distance_dex": None}


def test_ties_go_to_the_lower_experiment_number():
    """pC: a point inside both Exp 9 and Exp 10 boxes reports 9."""
    b9 = [b for b in support_boxes("pC") if b.exp_id == 9]
    b10 = [b for b in support_boxes("pC") if b.exp_id == 10]
    hit = None
    for a in b9:
        for b in b10:
            x0, x1, y0, y1 = max(a.x0, b.x0), min(a.x1, b.x1), max(a.y0, b.y0), min(a.y1, b.y1)
            if x0 <= x1 and y0 <= y1:
                hit = (0.5 * (x0 + x1), 0.5 * (y0 + y1))
    assert hit is not None
    s = support("pC", 10.0 ** hit[1], 10.0 ** hit[0])
    assert (int(s.experiment), float(s.distance_dex)) == (9, 0.0)


def test_vectorized_over_types_and_shapes():
    c = classify([1e-3, 1e-3, 1e-7], [1e-3, 1.0, 1.0], [10.0, 200.0, 150.0], [0.15, 0.15, 0.15], [0.15, 0.64, 0.64], P)
    s = support(c.ctype, c.mp, c.v)
    names = support(np.asarray(TYPES)[c.ctype], c.mp, c.v)
    assert s.experiment.tolist() == names.experiment.tolist() == [9, 17, 18]
    grid = support("pP", np.logspace(-12, 2, 5)[:, None], np.logspace(-4, 4, 7)[None, :])
    assert grid.distance_dex.shape == grid.experiment.shape == (5, 7)
    assert np.all(np.isfinite(grid.distance_dex)) and set(grid.experiment.ravel().tolist()) <= {4, 6, 12, 13, 14}


@pytest.mark.parametrize("bad", [0.0, -1.0, np.inf, np.nan])
def test_bad_inputs(bad):
    with pytest.raises(ValueError, match="finite and > 0"):
        support("pp", bad, 1.0)


@settings(max_examples=60, deadline=None)
@given(panel=st.sampled_from([t for t in TYPES if t != "cc"]), x=st.floats(-6, 6), y=st.floats(-16, 4),
       dx=st.floats(-0.5, 0.5), dy=st.floats(-0.5, 0.5))
def test_distance_is_the_minimum_over_the_boxes_and_1_lipschitz(panel, x, y, dx, dy):
    boxes = support_boxes(panel)
    s = support(panel, 10.0**y, 10.0**x)
    d, e = float(s.distance_dex), int(s.experiment)
    rects = [b for b in boxes if b.polygon is None]
    for b in rects:
        assert d <= _clip_distance(b, x, y) + 1e-12
    if all(b.polygon is None for b in boxes):
        best = min(_clip_distance(b, x, y) for b in rects)
        assert d == pytest.approx(best, abs=1e-12)
        assert e == min(b.exp_id for b in rects if _clip_distance(b, x, y) <= best + 1e-12)
    q = support(panel, 10.0 ** (y + dy), 10.0 ** (x + dx))
    assert abs(float(q.distance_dex) - d) <= math.hypot(dx, dy) + 1e-12


# --------------------------------------------------------------------------
# Fig. 10 as data
# --------------------------------------------------------------------------
def test_type_regions_follow_phi_c_and_r_m():
    tm = type_regions(P)
    assert (tm.phi_c, tm.r_m) == (P.phi_c, P.r_m)
    assert {r.name for r in tm.similar} == {"pp", "pc", "cp", "cc"}
    assert {r.name for r in tm.different} == {"pP", "pC", "cP", "cC"}
    for r in tm.similar + tm.different:
        assert (r.phi_p[0] >= P.phi_c) == (r.name[0] == "c") and (r.phi_t[0] >= P.phi_c) == (r.name[1] in "cC")
        assert r.phi_p[1] - r.phi_p[0] > 0
    tm = type_regions(P.replace(phi_c=0.6), MapSettings(r_m=100.0, ratio_different=1e3))
    assert tm.r_m == 100.0 and tm.ratio_different == 1e3
    assert sorted(r.phi_p for r in tm.similar)[0] == (0.0, 0.6)
    with pytest.raises(ValueError, match="ratio_different"):
        type_regions(P, MapSettings(r_m=1e5, ratio_different=1e5))

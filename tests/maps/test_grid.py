"""Regime maps as data (dustmap.maps): outcomes per panel, S1, consistency with classify.

The map settings and what they hold fixed are documented in docs/maps.md and
docs/model.md D2.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dustmap import classify
from dustmap.model import physics as ph
from dustmap.maps.experiments import load_experiments
from dustmap.maps import (
    PANEL_GRID,
    PANEL_ORDER,
    MapSettings,
    compute_all,
    compute_panel,
    experiment_shapes,
    panel_boundaries,
    panel_filling_factors,
    region_labels,
    validate_settings,
)
from dustmap import GROWTH, LABELS, TYPES
from dustmap.model.params import load_params

REPO = Path(__file__).resolve().parents[2]
P = load_params()
L = {name: i for i, name in enumerate(LABELS)}

#: What each Sect. 4 panel paragraph names (and nothing else).
PANEL_OUTCOMES = {
    "pp": {"S1", "S2", "B1", "F1"},
    "pP": {"S1", "S2", "B2", "S3", "F2"},
    "cc": {"S1", "B1", "F1"},
    "cC": {"S1", "B1", "S4", "F2"},
    "cp": {"S1", "S2", "B1", "F3"},
    "pc": {"S1", "S2", "B1", "S4"},
    "cP": {"S1", "B2", "S3", "F2"},
    "pC": {"S1", "S2", "B1", "S4"},
}

#: Experiments per panel (Sect. 4 paragraphs; configs/experiments.yaml).
from conftest import PANEL_EXPERIMENTS  # noqa: E402  (shared with test_experiments.py)


@pytest.fixture(scope="module")
def maps():
    """All eight panels at the default resolution."""
    return compute_all(P, MapSettings())


@pytest.fixture(scope="module")
def small():
    return compute_all(P, MapSettings(resolution=120))


# --------------------------------------------------------------------------
# layout and grid
# --------------------------------------------------------------------------
def test_layout_pairs_each_type_with_its_different_sized_counterpart():
    assert PANEL_GRID == (("pp", "pP"), ("cc", "cC"), ("cp", "cP"), ("pc", "pC"))
    for left, right in PANEL_GRID:
        assert left.islower() and right == left[0] + left[1].upper()
    assert sorted(PANEL_ORDER) == sorted(TYPES)


def test_grid(maps):
    pm = maps["pp"]
    n = MapSettings().resolution
    assert pm.shape == (n, n)
    assert pm.extent == pytest.approx((1e-4, 1e4, 1e-12, 1e2), rel=1e-12)
    for c, e in ((pm.mass, pm.mass_edges), (pm.velocity, pm.velocity_edges)):
        assert len(e) == len(c) + 1
        assert np.allclose(np.diff(np.log10(e)), np.diff(np.log10(e))[0])
        assert np.allclose(c, np.sqrt(e[:-1] * e[1:]), rtol=1e-12)
    for name in ("label", "alt", "p_label", "growth", "alt_growth", "hatched"):
        assert getattr(pm, name).shape == (n, n), name


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_held_fixed_quantities(maps, panel):
    pm = maps[panel]
    assert pm.ratio == (1e6 if panel[1].isupper() else 1.0)
    phi = {"p": 0.15, "c": 0.64}
    assert (pm.phi_p, pm.phi_t) == (phi[panel[0]], phi[panel[1].lower()])
    assert panel_filling_factors(panel, MapSettings()) == (pm.phi_p, pm.phi_t)


# --------------------------------------------------------------------------
# what each panel shows
# --------------------------------------------------------------------------
@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_panel_shows_exactly_the_outcomes_of_its_paragraph(maps, panel):
    pm = maps[panel]
    shown = {LABELS[c] for c in np.unique(pm.label)}
    assert shown == PANEL_OUTCOMES[panel]
    assert pm.outcomes() == PANEL_OUTCOMES[panel]  # alternatives add nothing new


def test_s1_region_identical_in_all_eight_panels(maps):
    masks = {name: pm.label == L["S1"] for name, pm in maps.items()}
    ref = masks["pp"]
    assert ref.any() and not ref.all()
    for name, mask in masks.items():
        assert np.array_equal(mask, ref), name
    # and it is Eq. S1_threshold with m_mu = m_p (D2)
    pm = maps["pp"]
    expected = pm.velocity[None, :] <= ph.v_s1(pm.mass, P)[:, None]
    assert np.array_equal(ref, expected)


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_growth_colours_follow_the_caption(maps, panel):
    pm = maps[panel]
    green = np.isin(pm.label, [L["S1"], L["S2"], L["S3"], L["S4"]])
    yellow = pm.label == L["B1"]
    if panel == "pc":  # S4 above the transfer cut-off is neutral (D17)
        above = (pm.label == L["S4"]) & (pm.velocity[None, :] >= ph.f3_cutoff_velocity(P))
        assert above.any() and (green & ~above).any()
        green &= ~above
        yellow |= above
    red = ~green & ~yellow
    assert np.array_equal(pm.growth == GROWTH.index("green"), green)
    assert np.array_equal(pm.growth == GROWTH.index("yellow"), yellow)
    assert np.array_equal(pm.growth == GROWTH.index("red"), red)


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_hatched_only_in_the_striped_regions(maps, panel):
    pm = maps[panel]
    assert np.array_equal(pm.hatched, pm.alt >= 0)
    assert np.array_equal(pm.alt_growth >= 0, pm.hatched)
    rows = pm.hatched.any(axis=1)
    if panel == "pP":  # S2 with P_stick, B2 otherwise, for 1e-4 <= m_p <= 0.1 g
        m = pm.mass[rows]
        assert m.min() >= 1e-4 and m.max() <= 0.1
        assert set(np.unique(pm.label[pm.hatched])) == {L["S2"]}
        assert set(np.unique(pm.alt[pm.hatched])) == {L["B2"]}
        assert np.allclose(pm.p_label[pm.hatched], ph.p_stick_pP(np.broadcast_to(pm.mass[:, None], pm.shape)[pm.hatched], P))
    elif panel == "pC":  # the Exp 18 island, P_stick = 0.5
        m = pm.mass[rows]
        assert m.min() >= min(P.exp18_polygon_m) and m.max() <= max(P.exp18_polygon_m)
        assert set(np.unique(pm.label[pm.hatched])) == {L["S2"]}
        assert set(np.unique(pm.alt[pm.hatched])) == {L["B1"]}
        assert np.all(pm.p_label[pm.hatched] == P.exp18_p_stick)
    else:
        assert not pm.hatched.any()
        assert np.all(pm.p_label == 1.0)


# --------------------------------------------------------------------------
# the map is classify() on the grid (except the documented S1 convention)
# --------------------------------------------------------------------------
@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_consistent_with_classify(maps, panel):
    pm = maps[panel]
    rng = np.random.default_rng(20100)
    n_m, n_v = pm.shape
    i = rng.integers(0, n_m, 4000)
    j = rng.integers(0, n_v, 4000)
    # extra samples straddling the S1 line, where the conventions differ
    vs1 = ph.v_s1(pm.mass, P)
    jj = np.searchsorted(pm.velocity, vs1 * 1.2)
    ok = jj < n_v
    i = np.concatenate([i, np.flatnonzero(ok)])
    j = np.concatenate([j, jj[ok]])
    mp = pm.mass[i]
    v = pm.velocity[j]
    mt = mp * pm.ratio
    if panel == "cp":
        # D16: at equal masses classify() makes the porous body the projectile
        # (type pc); the cp panel at ratio 1 is the limit m_t -> m_p from above
        assert set(classify(mp[:5], mt[:5], v[:5], pm.phi_p, pm.phi_t, P).type_names) == {"pc"}
        mt = mt * (1 + 1e-9)
    c = classify(mp, mt, v, pm.phi_p, pm.phi_t, P)
    assert set(c.type_names) == {panel}
    map_label = pm.label[i, j]
    same = c.label == map_label
    # every difference is the D2 convention: the map's S1 uses m_mu = m_p,
    # classify the true reduced mass (larger v_S1 by sqrt(1 + m_p/m_t))
    diff = ~same
    m_mu = ph.reduced_mass(mp, mt)
    band = (v > ph.v_s1(mp, P)) & (v <= ph.v_s1(m_mu, P))
    assert np.all(c.label[diff] == L["S1"])
    assert np.all(band[diff])
    assert np.array_equal(diff, band)
    if pm.ratio == 1.0:  # sqrt(2) in velocity: the band is really there
        assert diff.sum() > 100
    else:  # m_mu = m_p / (1 + 1e-6): indistinguishable at this sampling
        assert diff.sum() <= 2
    assert np.array_equal(c.alt_label[same], pm.alt[i, j][same])
    assert np.allclose(c.p_label[same], pm.p_label[i, j][same])
    assert np.array_equal(c.growth[same], pm.growth[i, j][same])


# --------------------------------------------------------------------------
# settings validation
# --------------------------------------------------------------------------
BAD_SETTINGS = [
    (dict(resolution=1), "resolution"),
    (dict(resolution=2.5), "resolution"),
    (dict(resolution=10001), "resolution"),
    (dict(ratio_similar=0.5), "ratio_similar"),
    (dict(ratio_similar=11.0), "ratio_similar"),
    (dict(ratio_different=10.0), "ratio_different"),
    (dict(ratio_different=5.0), "ratio_different"),
    (dict(r_m=1e5, ratio_different=1e5), "ratio_different"),
    (dict(r_m=1e7), "r_m"),  # beyond the parameter's range (D23), as classify refuses it
    (dict(r_m=0.5), "r_m"),
    (dict(phi_porous=0.4), "phi_porous"),
    (dict(phi_porous=0.0), "phi_porous"),
    (dict(phi_compact=0.39), "phi_compact"),
    (dict(phi_compact=1.2), "phi_compact"),
    (dict(m_range=(1.0, 1e-3)), "m_range"),
    (dict(v_range=(-1.0, 10.0)), "v_range"),
    (dict(v_range=(1.0, float("inf"))), "v_range"),
]


@pytest.mark.parametrize("changes,word", BAD_SETTINGS, ids=[w + str(i) for i, (_, w) in enumerate(BAD_SETTINGS)])
def test_bad_settings_raise(changes, word):
    s = MapSettings().replace(**changes)
    with pytest.raises(ValueError) as info:
        compute_panel("pp", P, s)
    msg = str(info.value)
    assert word in msg and "\n" not in msg


def test_settings_edges_accepted():
    validate_settings(MapSettings(ratio_similar=10.0, ratio_different=10.0001, phi_compact=0.4, resolution=2), P)
    assert validate_settings(MapSettings(r_m=1000.0), P) == 1000.0
    assert validate_settings(MapSettings(), P) == P.r_m


def test_unknown_panel():
    with pytest.raises(ValueError, match="unknown panel 'PP'"):
        compute_panel("PP", P, MapSettings(resolution=4))


def test_held_fixed_assumptions_change_the_map():
    base = compute_panel("pc", P, MapSettings(resolution=200))
    other = compute_panel("pc", P, MapSettings(resolution=200, ratio_similar=10.0, phi_porous=0.3))
    assert not np.array_equal(base.label, other.label)
    # S1 does not move: it depends on m_p and v only (D2)
    assert np.array_equal(base.label == L["S1"], other.label == L["S1"])


# --------------------------------------------------------------------------
# boundaries and labels
# --------------------------------------------------------------------------
@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_boundaries_separate_different_regions(small, panel):
    pm = small[panel]
    b = panel_boundaries(pm)
    key = pm.region_key()
    lv = np.log10(pm.velocity_edges)
    lm = np.log10(pm.mass_edges)
    for v, m0, m1 in b.vertical:
        j = int(np.argmin(abs(lv - np.log10(v))))
        i0 = int(np.argmin(abs(lm - np.log10(m0))))
        i1 = int(np.argmin(abs(lm - np.log10(m1))))
        assert 0 < j < len(lv) - 1 and i0 < i1
        assert np.all(key[i0:i1, j - 1] != key[i0:i1, j])
    # every change between neighbouring pixels is covered exactly once
    n_vert = sum(int(np.argmin(abs(lm - np.log10(m1)))) - int(np.argmin(abs(lm - np.log10(m0)))) for _, m0, m1 in b.vertical)
    n_hor = sum(int(np.argmin(abs(lv - np.log10(v1)))) - int(np.argmin(abs(lv - np.log10(v0)))) for _, v0, v1 in b.horizontal)
    assert n_vert == int((key[:, 1:] != key[:, :-1]).sum())
    assert n_hor == int((key[1:, :] != key[:-1, :]).sum())
    assert b.polylines and all(len(p) >= 2 for p in b.polylines)
    v0, v1, m0, m1 = pm.extent
    allp = np.concatenate(b.polylines)
    assert np.all((allp[:, 0] >= v0 * (1 - 1e-12)) & (allp[:, 0] <= v1 * (1 + 1e-12)))
    assert np.all((allp[:, 1] >= m0 * (1 - 1e-12)) & (allp[:, 1] <= m1 * (1 + 1e-12)))


def test_fragmentation_threshold_is_one_vertical_line(small):
    pm = small["cc"]
    b = panel_boundaries(pm)
    # the B1 | F1 line at v = 100 cm/s: one merged segment from the S1 line to the top
    k = np.argmin(abs(np.log10(b.vertical[:, 0]) - 2.0))
    v, m0, m1 = b.vertical[k]
    dv = np.log10(pm.velocity_edges[1] / pm.velocity_edges[0])
    assert abs(np.log10(v) - 2.0) <= dv
    assert m1 == pytest.approx(1e2)


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_every_outcome_gets_a_label(maps, panel):
    pm = maps[panel]
    regions = region_labels(pm, min_area=2e-3)
    assert {r.label for r in regions} | {r.alt for r in regions if r.alt} == PANEL_OUTCOMES[panel]
    for r in regions:
        i = int(np.searchsorted(pm.mass_edges, r.m) - 1)
        j = int(np.searchsorted(pm.velocity_edges, r.v) - 1)
        assert LABELS[pm.label[i, j]] == r.label
        assert r.text == (r.label if r.alt is None else f"{r.label}/{r.alt}")
        assert 0 < r.x < 1 and 0 < r.y < 1


# --------------------------------------------------------------------------
# experiment boxes
# --------------------------------------------------------------------------
@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_every_experiment_box_lands_on_its_panels(panel):
    s = MapSettings()
    shapes = experiment_shapes(panel, s)
    assert sorted({sh.exp_id for sh in shapes}) == PANEL_EXPERIMENTS[panel]
    exps = {e.id: e for e in load_experiments()}
    v_lo, v_hi = s.v_range
    m_lo, m_hi = s.m_range
    for e_id in PANEL_EXPERIMENTS[panel]:
        mine = [sh for sh in shapes if sh.exp_id == e_id]
        e = exps[e_id]
        assert len(mine) == (1 if e.polygon else len(e.rows))
        for sh in mine:
            bv0, bv1, bm0, bm1 = sh.bbox
            # the drawn outline lies on the axes ...
            assert v_lo <= bv0 <= bv1 <= v_hi and m_lo <= bm0 <= bm1 <= m_hi
            # ... and is the true range where that is on the axes
            if sh.offscale is None:
                assert (bv0, bv1) == (max(sh.v_range[0], v_lo), min(sh.v_range[1], v_hi))
                assert (bm0, bm1) == (max(sh.m_range[0], m_lo), min(sh.m_range[1], m_hi))
                assert sh.v_range[1] >= v_lo and sh.v_range[0] <= v_hi
                assert sh.m_range[1] >= m_lo and sh.m_range[0] <= m_hi
            assert sh.line == e.line


def test_all_nineteen_experiments_are_drawn_somewhere():
    ids = {sh.exp_id for p in PANEL_ORDER for sh in experiment_shapes(p)}
    assert ids == set(range(1, 20))


@pytest.mark.parametrize("panel", ["pP", "cC", "cP"])
def test_exp12_below_the_mass_floor_is_drawn_on_the_bottom_edge(panel):
    (sh,) = [sh for sh in experiment_shapes(panel) if sh.exp_id == 12]
    assert sh.m_range == (3.5e-15, 3.5e-15)  # Table 1, below 1e-12 g
    assert sh.kind == "edge" and sh.offscale == "below"
    assert sh.vertices == ((1500.0, 1e-12), (6000.0, 1e-12))


def test_exp18_is_its_polygon_and_single_masses_are_lines():
    shapes = {sh.exp_id: sh for sh in experiment_shapes("pC")}
    assert shapes[18].kind == "polygon"
    assert shapes[18].vertices == tuple(zip(P.exp18_polygon_v, P.exp18_polygon_m))
    assert shapes[15].kind == "line" and shapes[15].bbox[2] == shapes[15].bbox[3] == 0.39
    assert shapes[17].kind == "box"


def test_experiment_boxes_clip_to_a_smaller_window():
    s = MapSettings(m_range=(1e-6, 1e2), v_range=(1.0, 1e3))
    shapes = {(sh.exp_id, sh.row): sh for sh in experiment_shapes("pC", s)}
    assert shapes[(4, 0)].offscale == "below"  # 1.2e-10..4.3e-10 g
    # a row partly inside is clipped, not moved: 600..2400 cm/s -> 600..1000
    assert shapes[(15, 0)].offscale is None
    assert shapes[(15, 0)].bbox[:2] == (600.0, 1e3)


# --------------------------------------------------------------------------
# speed and imports
# --------------------------------------------------------------------------
def test_2000_by_2000_panel_computes():
    # speed is measured by benchmarks/run.py, not here; this checks the large grid works
    pm = compute_panel("pC", P, MapSettings(resolution=2000))
    assert pm.label.shape == (2000, 2000)
    assert pm.outcomes() == {"S1", "S2", "B1", "S4"}


def test_maps_module_imports_no_matplotlib():
    code = (
        "import sys, dustmap.maps as m; pm = m.compute_panel('pC', settings=m.MapSettings(resolution=50)); "
        "m.panel_boundaries(pm); m.region_labels(pm); m.experiment_shapes('pC'); "
        "assert 'matplotlib' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)})

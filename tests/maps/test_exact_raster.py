"""The exact geometry against the raster (compute_panel) and against dustmap.classify.

The raster path is the independent check of the polygons: every pixel centre
of compute_panel farther than one pixel from any boundary must lie in the
polygon of its own region; a fine grid classified by ``dustmap.classify``
must agree too, except in the one documented band where the maps' S1 uses
m_mu = m_p and classify the true reduced mass (D2, docs/maps.md Sect. 2).
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from exact_helpers import key_at, mismatch_distance
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dustmap import classify
from dustmap.maps import PANEL_ORDER, MapSettings, compute_panel
from dustmap.maps.exact import exact_panel, rasterize
from dustmap.model import physics as ph
from dustmap.model.params import load_params

P = load_params()

#: name -> (params, settings, resolution) of the raster comparisons.
CASES = {
    "default": (P, MapSettings(), 1000),
    "epsilon0.2": (P.replace(epsilon=0.2), MapSettings(), 600),
    "ratios3_1e3": (P, MapSettings(ratio_similar=3.0, ratio_different=1e3), 600),
    "phi0.3_0.9": (P, MapSettings(phi_porous=0.3, phi_compact=0.9), 600),
    "rm100_1e4": (P, MapSettings(r_m=100.0, ratio_different=1e4), 600),
    "s2phi_mean": (P.replace(s2_phi="mean"), MapSettings(), 600),
    "window": (P, MapSettings(m_range=(1e-9, 1e-1), v_range=(1e-2, 3e3)), 600),
}


@pytest.fixture(scope="module", params=list(CASES))
def case(request):
    p, s, n = CASES[request.param]
    return request.param, p, s, n, {name: exact_panel(name, p, s) for name in PANEL_ORDER}


def _check_raster(g, p, s, n):
    """Polygons vs compute_panel on an n x n grid: full cover, no overlap, mismatches only within a pixel."""
    key = compute_panel(g.panel, p, s.replace(resolution=n)).region_key()
    ras = rasterize(g, n)
    assert np.all(ras != -1), "pixels covered by two regions' polygons"
    assert np.all(ras != 0), "pixels covered by no polygon"
    d = mismatch_distance(g, ras, key)
    assert d.size == 0 or d.max() <= 1.0, f"{g.panel}: {d.size} mismatching pixels, {d.max():.3g} px from a boundary"
    return key, d.size


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_raster_pixels_lie_in_their_regions_polygon(case, panel):
    name, p, s, n, geoms = case
    g = geoms[panel]
    key, n_bad = _check_raster(g, p, s, n)
    assert n_bad == 0  # pixel centres never fall within a pixel of a boundary at these settings
    codes = {r.key.code for r in g.regions}
    seen = set(np.unique(key).tolist())
    assert seen == codes or (seen <= codes and all(r.area < 4.0 / n**2 for r in g.regions if r.key.code not in seen))


def test_raster_equals_the_rasterized_polygons_at_default():
    """At the default settings not a single pixel of a 1200-pixel raster differs, nor does locate()."""
    for panel in PANEL_ORDER:
        g = exact_panel(panel, P)
        pm = compute_panel(panel, P, MapSettings(resolution=1200))
        assert np.array_equal(rasterize(g, 1200), pm.region_key()), panel
        assert np.array_equal(g.locate(pm.velocity[None, :], pm.mass[:, None]), pm.region_key()), panel


def _classify_keys(g, n):
    """Region keys of ``dustmap.classify`` at the pixel centres, and the D2 S1 band mask."""
    pm = compute_panel(g.panel, g.params, g.settings.replace(resolution=n))
    mp = np.broadcast_to(pm.mass[:, None], pm.shape).ravel()
    v = np.broadcast_to(pm.velocity[None, :], pm.shape).ravel()
    mt = mp * g.ratio
    if g.panel == "cp" and g.ratio == 1.0:
        mt = mt * (1 + 1e-9)  # D16: at equal masses classify() makes the porous body the projectile
    c = classify(mp, mt, v, g.phi_p, g.phi_t, g.params)
    assert set(c.type_names) == {g.panel}
    from dustmap.model.outcomes import region_key

    keys = region_key(c.label, c.alt_label, c.growth).reshape(pm.shape)
    band = (v > ph.v_s1(mp, g.params)) & (v <= ph.v_s1(ph.reduced_mass(mp, mt), g.params))
    return keys, band.reshape(pm.shape)


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_classify_grid_lies_in_the_polygons_outside_the_s1_band(panel):
    """A 400 x 400 grid classified by dustmap.classify: outside the D2 S1 band every pixel centre farther
    than a pixel from a boundary lies in its own region's polygon; inside the band classify says S1."""
    g = exact_panel(panel, P)
    n = 400
    keys, band = _classify_keys(g, n)
    ras = rasterize(g, n)
    d = mismatch_distance(g, np.where(band, keys, ras), keys)
    assert d.size == 0 or d.max() <= 1.0
    s1 = g.region("S1").key.code
    assert np.all(keys[band] == s1)
    if g.ratio == 1.0:
        assert band.sum() > 100 and np.all(ras[band] != s1)  # the band is really there, and it is not S1 on the map


@settings(max_examples=int(os.environ.get("DUSTMAP_FUZZ", "12")), deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    panel=st.sampled_from(PANEL_ORDER),
    log_ratio_s=st.floats(0.0, 1.0),
    log_ratio_d=st.floats(1.01, 9.0),
    phi_p=st.floats(0.05, 0.39),
    phi_compact=st.floats(0.4, 1.0),
    epsilon=st.floats(0.02, 0.5),
    window=st.tuples(st.floats(-14, -1), st.floats(0.5, 16), st.floats(-5, 2), st.floats(0.5, 9)),
)
def test_random_settings_stay_exact(panel, log_ratio_s, log_ratio_d, phi_p, phi_compact, epsilon, window):
    """Any settings and axes: polygons vs a 300-pixel raster, and every boundary separates its regions at 1e-10 dex."""
    p = P.replace(epsilon=epsilon)
    m0, dm, v0, dv = window
    s = MapSettings(ratio_similar=10.0**log_ratio_s, ratio_different=10.0**log_ratio_d, phi_porous=phi_p,
                    phi_compact=phi_compact, m_range=(10.0**m0, 10.0 ** (m0 + dm)), v_range=(10.0**v0, 10.0 ** (v0 + dv)))
    g = exact_panel(panel, p, s)
    _check_raster(g, p, s, 300)
    _check_sides(g, 1e-10)


def _check_sides(g, eps: float) -> None:
    """Points ``eps`` dex left and right of every boundary segment (middle and near both ends) show left / right."""
    pts, nrm, left, right = [], [], [], []
    for b in g.boundaries:
        L = np.log10(b.points)
        if b.closed:
            L = np.vstack([L, L[:1]])
        for a, c in zip(L[:-1], L[1:]):
            d = c - a
            length = float(np.hypot(*d))
            u = d / length
            inset = min(1e-7, 0.25 * length)
            for q in (a + inset * u, 0.5 * (a + c), c - inset * u):
                pts.append(q), nrm.append((-u[1], u[0])), left.append(b.left.code), right.append(b.right.code)
    if not pts:  # a window inside one region: no boundary
        assert len(g.regions) == 1
        return
    pts, nrm = np.array(pts), np.array(nrm)
    assert np.array_equal(key_at(g, *(pts + eps * nrm).T), left)
    assert np.array_equal(key_at(g, *(pts - eps * nrm).T), right)


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_boundaries_separate_their_two_regions_at_1e10_dex(case, panel):
    _check_sides(case[4][panel], 1e-10)

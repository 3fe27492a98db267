"""dustmap.maps.refine_panel: the quadtree map equals the full raster where it evaluates, and costs less."""

from __future__ import annotations

import numpy as np
import pytest

from dustmap.maps import (
    MAX_REFINED_RESOLUTION,
    PANEL_ORDER,
    MapSettings,
    PanelMap,
    RefinedPanel,
    compute_panel,
    refine_panel,
)


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_refined_matches_full_raster(params, panel):
    """Every evaluated pixel equals the full raster's at that level; the expanded
    map equals the full raster at the effective resolution (no feature of the
    default panels is thinner than a 32-pixel coarse cell)."""
    rp = refine_panel(panel, params, base=32, levels=3)
    assert isinstance(rp, RefinedPanel)
    assert rp.resolution == 256
    assert len(rp.levels) == 4
    for lv in rp.levels:
        full = compute_panel(panel, params, MapSettings(resolution=lv.n))
        assert lv.n == 32 * 2**lv.level
        np.testing.assert_array_equal(lv.label, full.label[lv.rows, lv.cols])
        np.testing.assert_array_equal(lv.alt, full.alt[lv.rows, lv.cols])
        np.testing.assert_array_equal(lv.p_label, full.p_label[lv.rows, lv.cols])
        np.testing.assert_array_equal(lv.growth, full.growth[lv.rows, lv.cols])
        np.testing.assert_array_equal(lv.alt_growth, full.alt_growth[lv.rows, lv.cols])
        assert np.all(np.diff(lv.ids) > 0)  # sorted, unique
    full = compute_panel(panel, params, MapSettings(resolution=256))
    np.testing.assert_array_equal(rp.region_key(), full.region_key())
    pm = rp.to_panel_map()
    assert isinstance(pm, PanelMap)
    for name in ("label", "alt", "growth", "alt_growth", "hatched", "mass", "velocity", "mass_edges", "velocity_edges"):
        np.testing.assert_array_equal(getattr(pm, name), getattr(full, name), err_msg=name)
    # p_label is exact where the outcome is certain; inside a striped region it is
    # the nearest evaluated ancestor's (pP's P_stick varies with mass within its region)
    certain = ~full.hatched
    np.testing.assert_array_equal(pm.p_label[certain], 1.0)
    if full.hatched.any():
        lo, hi = full.p_label[full.hatched].min(), full.p_label[full.hatched].max()
        assert np.all((pm.p_label[full.hatched] >= lo) & (pm.p_label[full.hatched] <= hi))
    assert pm.outcomes() == full.outcomes()


def test_refinement_is_cheaper(params):
    rp = refine_panel("pC", params, base=64, levels=5)
    assert rp.resolution == 2048
    assert rp.n_evaluated < 0.05 * 2048**2
    assert rp.fraction_evaluated == pytest.approx(rp.n_evaluated / 2048**2)
    # the work per level grows ~2x (boundary length), not 4x (area)
    sizes = [lv.rows.size for lv in rp.levels[1:]]
    assert all(b < 2.6 * a for a, b in zip(sizes, sizes[1:]))


def test_levels_zero_is_the_coarse_raster(params):
    rp = refine_panel("pP", params, base=50, levels=0)
    full = compute_panel("pP", params, MapSettings(resolution=50))
    np.testing.assert_array_equal(rp.region_key(), full.region_key())
    assert rp.n_evaluated == 2500


def test_settings_are_used(params):
    s = MapSettings(phi_porous=0.3, ratio_different=1e3, m_range=(1e-10, 1.0), v_range=(1e-2, 1e3))
    rp = refine_panel("pP", params, s, base=16, levels=2)
    full = compute_panel("pP", params, s.replace(resolution=64))
    np.testing.assert_array_equal(rp.region_key(), full.region_key())
    assert rp.phi_p == 0.3 and rp.ratio == 1e3


def test_uniform_panel_stops_refining(params):
    # a window entirely inside S1: nothing to refine
    s = MapSettings(m_range=(1e-12, 1e-11), v_range=(1e-4, 2e-4))
    rp = refine_panel("cc", params, s, base=8, levels=4)
    assert rp.n_evaluated == 64
    assert all(lv.rows.size == 0 for lv in rp.levels[1:])
    assert np.all(rp.region_key() == rp.region_key()[0, 0])
    assert rp.region_key().shape == (128, 128)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"levels": -1}, "levels"),
        ({"levels": 1.5}, "levels"),
        ({"levels": True}, "levels"),
        ({"base": 1}, "resolution"),
        ({"base": 64, "levels": 11}, str(MAX_REFINED_RESOLUTION)),
    ],
)
def test_bad_arguments(params, kwargs, match):
    with pytest.raises(ValueError, match=match):
        refine_panel("pp", params, **kwargs)


def test_bad_settings(params):
    with pytest.raises(ValueError, match="phi_porous"):
        refine_panel("pp", params, MapSettings(phi_porous=0.5), base=8, levels=1)
    with pytest.raises(ValueError, match="unknown panel"):
        refine_panel("xx", params)

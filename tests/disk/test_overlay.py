"""Collisions on the maps: the per-panel weighted density (dustmap.maps.overlay) and its drawing (dustmap.plot.overlay)."""

from __future__ import annotations

import numpy as np
import pytest
from dustpy_snapshot import RATES, snapshot  # noqa: F401 (fixture)
from matplotlib.figure import Figure

import dustmap
from dustmap.io.collisions import open_collisions, weighted_chunks
from dustmap.maps.grid import compute_panel
from dustmap.maps.overlay import Overlay, background_note
from dustmap.maps.settings import MapSettings
from dustmap.plot import draw_single, panel_figure
from dustmap.plot.overlay import DYNAMIC_RANGE, NOTE_HEIGHT, draw_overlay, overlay_figure

AREA = (8 / 60) * (14 / 60)  # dex^2 of one bin on the default axes (1e-4 .. 1e4 cm/s, 1e-12 .. 1e2 g)


def overlay_of(source, **kw):
    ov = Overlay()
    for _, c, w in weighted_chunks(open_collisions(source, **kw)):
        ov.add(c, w)
    return ov


def test_density_of_the_snapshot(snapshot):
    ov = overlay_of(snapshot, radius_au=1.0)
    total = sum(RATES.values())
    cc = ov.panel("cc")
    assert cc.density.shape == (60, 60) and cc.collisions == 4
    assert cc.weight == pytest.approx(RATES[(0, 0)] + RATES[(0, 1)] + RATES[(1, 1)] + RATES[(2, 2)], rel=1e-12)
    # (0, 0) and (0, 1) share the bin of m_p = 1e-6 g, v = 1e-3 cm/s
    k_m = int((-6 + 12) / (14 / 60))
    k_v = int((-3 + 4) / (8 / 60))
    assert cc.density[k_m, k_v] == pytest.approx((RATES[(0, 0)] + RATES[(0, 1)]) / (total * AREA), rel=1e-12)
    assert (cc.density * AREA).sum() == pytest.approx(cc.weight / total, rel=1e-12)
    assert ov.panel("cC").weight == pytest.approx(RATES[(0, 2)] + RATES[(1, 2)], rel=1e-12)
    assert ov.panel("pp").collisions == 0 and not ov.panel("pp").density.any()
    assert sum(ov.panel(p).share for p in dustmap.TYPES) == pytest.approx(1.0, rel=1e-12)


def test_weight_off_the_axes_is_counted():
    ov = Overlay(MapSettings(v_range=(1e-2, 1e2)))
    c = dustmap.classify([1e-6, 1e-6], [1e-6, 1e-6], [1e-3, 1.0], [0.64, 0.64], [0.64, 0.64])
    ov.add(c, [3.0, 1.0])
    cc = ov.panel("cc")
    assert (cc.weight, cc.off_axes, cc.total, cc.share) == (1.0, 3.0, 4.0, 1.0)
    with pytest.raises(ValueError, match="bins must be an integer"):
        Overlay(bins=1)
    with pytest.raises(ValueError, match="unknown panel"):
        ov.panel("xx")


def test_background_note():
    one = background_note(["pC"])
    assert one.startswith("Background: the pC map at m_t = 1e+06 m_p, phi = 0.15 (porous) / 0.64 (compact) held fixed.")
    assert "their own m_t and phi" in one
    assert "1 m_p (similar-sized) / 1e+06 m_p (different-sized)" in background_note(["pp", "pP"])


def grid_overlay():
    """Collisions spread over the cc panel, weighted 10^-(distance^2 / 4) from (1 cm/s, 1e-5 g), none above 100 cm/s."""
    lv, lm = np.meshgrid(np.linspace(-3.5, 3.5, 40), np.linspace(-11.5, 1.5, 40))
    m, v = 10.0**lm.ravel(), 10.0**lv.ravel()
    ov = Overlay(bins=20)
    w = np.where(lv.ravel() > 2, 0.0, 10.0 ** (-((lm.ravel() + 5) ** 2 + lv.ravel() ** 2) / 4))
    ov.add(dustmap.classify(m, m, v, 0.64, 0.64), w)
    return ov


@pytest.mark.mpl_image_compare(tolerance=0, style="default")
def test_overlay_density():
    """Text-free golden of the density alone on log axes (no map, no colour bar)."""
    fig = Figure(figsize=(2.0, 2.0), dpi=100)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(1e-4, 1e4)
    ax.set_ylim(1e-12, 1e2)
    ax.set_axis_off()
    draw_overlay(ax, grid_overlay().panel("cc"), colorbar=False)
    return fig


def test_draw_overlay_artists():
    fig = Figure(figsize=(3, 3), dpi=72)
    ax = fig.add_axes((0.1, 0.1, 0.8, 0.8))
    d = grid_overlay().panel("cc")
    arts = draw_overlay(ax, d)
    norm = arts["mesh"].norm
    assert norm.vmax == pytest.approx(d.density.max()) and norm.vmin == pytest.approx(d.density.max() / DYNAMIC_RANGE)
    assert type(norm).__name__ == "LogNorm" and arts["colorbar"].mappable is arts["mesh"]
    assert np.ma.count_masked(arts["mesh"].get_array()) == int((d.density == 0).sum())
    assert draw_overlay(ax, grid_overlay().panel("pp")) == {"mesh": None, "colorbar": None, "cax": None}


def test_overlay_figure_keeps_the_map_and_adds_the_note():
    s = MapSettings(resolution=40)
    fig = panel_figure(dpi=50)
    arts = draw_single(fig, compute_panel("cc", dustmap.load_params(), s))
    h0 = fig.get_size_inches()[1]
    top0 = arts["axes"].get_position().y1 * h0
    out = overlay_figure(fig, arts, grid_overlay(), ["cc"], source="x.csv")
    h1 = fig.get_size_inches()[1]
    assert h1 == pytest.approx(h0 + NOTE_HEIGHT)
    assert arts["axes"].get_position().y1 * h1 == pytest.approx(top0)  # the map stays where it was, in inches
    assert out["note"].get_text().startswith("Collisions: x.csv. Background: the cc map at m_t = 1 m_p")
    assert out["cc"]["mesh"] is not None

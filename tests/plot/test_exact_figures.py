"""The exact geometry on the figures: vector-only PDF/SVG, the rendered colours, --support contours, Fig. 10."""

from __future__ import annotations

import re

import numpy as np
import pytest
from exact_helpers import boundary_segments_px, distance_to_segments
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from dustmap.maps import MapSettings, compute_panel, exact_all
from dustmap.model.params import load_params
from dustmap.plot import COMPOSITE_SIZE, GROWTH_COLOURS, draw_all, draw_panel, draw_single, panel_figure

P = load_params()


@pytest.fixture(scope="module")
def maps():
    return exact_all(P)


def _panel_axes(pm, **kw):
    fig = Figure(figsize=(4, 4), dpi=72)
    ax = fig.add_axes((0.15, 0.15, 0.8, 0.8))
    return fig, ax, draw_panel(ax, pm, **kw)


# --------------------------------------------------------------------------
# vector output, exact rendering, support contours, Fig. 10
# --------------------------------------------------------------------------
def test_pdf_and_svg_contain_no_raster_image(maps, tmp_path):
    for name, panel in (("exact", maps["pC"]), ("raster", compute_panel("pC", P, MapSettings(resolution=100)))):
        fig = panel_figure(dpi=50)
        draw_single(fig, panel, support=True)
        fig.savefig(tmp_path / f"{name}.pdf")
        fig.savefig(tmp_path / f"{name}.svg")
    images = {name: len(re.findall(rb"/Subtype\s*/Image", (tmp_path / f"{name}.pdf").read_bytes())) for name in ("exact", "raster")}
    assert images == {"exact": 0, "raster": 1}
    assert "<image" not in (tmp_path / "exact.svg").read_text() and "<image" in (tmp_path / "raster.svg").read_text()


@pytest.mark.parametrize("panel", ["pp", "pC", "pc"])
def test_exact_rendering_has_the_region_colours(maps, panel):
    """Rendered at 400 x 400 pixels, every pixel more than 2 px from a boundary has its region's growth colour."""
    g = maps[panel]
    n = 400
    fig = Figure(figsize=(4.0, 4.0), dpi=100)
    draw_panel(fig.add_axes((0.0, 0.0, 1.0, 1.0)), g, text=False, experiments=None)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    img = np.asarray(canvas.buffer_rgba())[::-1, :, :3].astype(int)  # row 0 = lowest mass
    x0, x1, y0, y1 = g.log_extent
    c = (np.arange(n) + 0.5) / n
    v, m = 10.0 ** (x0 + c * (x1 - x0)), 10.0 ** (y0 + c * (y1 - y0))
    codes = g.locate(v[None, :], m[:, None])
    jj, ii = np.meshgrid(np.arange(n) + 0.5, np.arange(n) + 0.5)
    far = distance_to_segments(jj.ravel(), ii.ravel(), boundary_segments_px(g, n)).reshape(n, n) > 2.0
    checked = 0
    for r in g.regions:
        sel = far & (codes == r.key.code)
        if r.alt is None and sel.any():
            want = np.array([int(GROWTH_COLOURS[r.growth][i : i + 2], 16) for i in (1, 3, 5)])
            assert np.abs(img[sel] - want).max() <= 1, r.text
            checked += int(sel.sum())
    assert checked > 0.5 * n * n


def test_support_contours(maps):
    from dustmap.maps.support import support
    from dustmap.plot.style import SUPPORT_LEVELS

    _, ax, arts = _panel_axes(maps["pC"], support=True)
    cs = arts["support"]
    assert list(cs.levels) == list(SUPPORT_LEVELS)
    assert {t.get_text() for t in cs.labelTexts} <= {f"{x:g} dex" for x in SUPPORT_LEVELS}
    # a vertex of the 1 dex contour (axes fractions) lies 1 dex from the nearest box
    path = cs.get_paths()[list(cs.levels).index(1.0)]
    fx, fy = path.vertices[len(path.vertices) // 2]
    d = support("pC", 10.0 ** (-12 + 14 * fy), 10.0 ** (-4 + 8 * fx)).distance_dex
    assert float(d) == pytest.approx(1.0, abs=0.02)
    _, _, arts = _panel_axes(maps["cc"], support=True)  # no box on cc: no contours
    assert arts["support"] is None
    _, _, arts = _panel_axes(maps["pP"], support=False)
    assert arts["support"] is None


def test_draw_all_takes_rasters_too():
    from dustmap.maps import compute_all

    fig = Figure(figsize=COMPOSITE_SIZE, dpi=30)
    out = draw_all(fig, compute_all(P, MapSettings(resolution=60)), support=True)
    assert len(fig.axes) == 8 and len(out["pC"]["axes"].images) == 1
    assert out["cc"]["support"] is None and out["pC"]["support"] is not None


@pytest.mark.parametrize("r_m,phi_c", [(None, None), (100.0, 0.6)])
def test_types_figure(r_m, phi_c):
    """Fig. 10: the quadrants split at phi_c carry the types collision_type gives; r_m in the titles."""
    from dustmap.plot import draw_types, types_figure

    p = P if phi_c is None else P.replace(phi_c=phi_c)
    s = MapSettings(r_m=r_m, ratio_different=1e6)
    fig = types_figure(dpi=40)
    out = draw_types(fig, p, s)
    assert fig.get_layout_engine() is None
    for key, names in (("similar", {"pp", "pc", "cp", "cc"}), ("different", {"pP", "pC", "cP", "cC"})):
        quads = out[key]["quadrants"]
        assert {q.type_name for q in quads} == names
        for q in quads:
            x, y = q.get_x() + q.get_width() / 2, q.get_y() + q.get_height() / 2
            assert (x >= p.phi_c) == (q.type_name[0] == "c") and (y >= p.phi_c) == (q.type_name[1] in "cC")
        assert [ln.get_xdata()[0] for ln in out[key]["phi_c"][:1]] == [p.phi_c]
        assert {t.type_name for t in out[key]["labels"]} == names
    assert all(f"{r_m or P.r_m:g}" in t.get_text() for t in out["titles"])
    fig = types_figure(dpi=40)
    bare = draw_types(fig, p, s, text=False)
    assert bare["titles"] == [] and bare["similar"]["labels"] == [] and bare["note"] is None

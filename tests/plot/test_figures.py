"""Drawing the regime maps (dustmap.plot): golden images and the artists.

Golden images live in tests/baseline/ and are compared by pytest-mpl (the
repository's pytest addopts pass ``--mpl --mpl-baseline-path=tests/baseline``).

* ``test_geometry_*``: a text-free rendering (no text, ticks or labels) of
  the exact geometry of every panel on a 200 x 200 pixel figure (and of the
  ``--support`` contours on pC and of Fig. 10), compared exactly (tolerance
  0).  It contains only filled paths, hatching, lines and outlines.
* ``test_composite_figure`` / ``test_single_panel_figure``: the full figures
  with text, compared exactly only under the pinned matplotlib version
  (pyproject ``[test]`` extra: matplotlib==3.11.2), skipped otherwise, since
  font rendering changes between versions.

Regenerate the baselines after an intended change of the drawing (then look
at them before committing)::

    python -m pytest tests/plot/test_figures.py --mpl-generate-path=tests/baseline
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.text import Text

from dustmap.maps import PANEL_ORDER, MapSettings, compute_all, compute_panel, exact_all, exact_panel, experiment_shapes
from dustmap.model.params import load_params
from dustmap.plot import (
    BOX_DASHES,
    COMPOSITE_SIZE,
    GROWTH_COLOURS,
    composite_figure,
    draw_all,
    draw_panel,
    draw_single,
    panel_figure,
)

REPO = Path(__file__).resolve().parents[2]
P = load_params()
PINNED_MPL = "3.11.2"
pinned_only = pytest.mark.skipif(
    matplotlib.__version__ != PINNED_MPL,
    reason=f"full-figure goldens are exact only under matplotlib {PINNED_MPL}",
)

GEOMETRY_RES = 200  # the raster test: one map pixel per image pixel, Figure 2 x 2 in at 100 dpi


def _case_safe(panel: str) -> str:
    """pC -> pC_different: file names that differ on case-insensitive file systems too."""
    return f"{panel}_{'different' if panel[1].isupper() else 'similar'}"


@pytest.fixture(scope="module")
def maps():
    """The exact geometry of the eight panels (what the figures draw)."""
    return exact_all(P)


@pytest.fixture(scope="module")
def rasters():
    return compute_all(P, MapSettings(resolution=300))


# --------------------------------------------------------------------------
# golden images
# --------------------------------------------------------------------------
@pytest.mark.parametrize("panel", PANEL_ORDER, ids=[_case_safe(p) for p in PANEL_ORDER])
@pytest.mark.mpl_image_compare(tolerance=0, style="default")
def test_geometry(panel):
    pm = exact_panel(panel, P)
    fig = Figure(figsize=(2.0, 2.0), dpi=100)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    draw_panel(ax, pm, text=False)
    return fig


@pytest.mark.mpl_image_compare(tolerance=0, style="default")
def test_geometry_support_pC():
    """The --support contours on pC, text-free (no contour labels)."""
    fig = Figure(figsize=(2.0, 2.0), dpi=100)
    draw_panel(fig.add_axes((0.0, 0.0, 1.0, 1.0)), exact_panel("pC", P), text=False, support=True)
    return fig


@pytest.mark.mpl_image_compare(tolerance=0, style="default")
def test_geometry_types():
    """Fig. 10 (--types), text-free."""
    from dustmap.plot import draw_types, types_figure

    fig = types_figure(dpi=50)
    draw_types(fig, P, text=False)
    return fig


@pinned_only
@pytest.mark.mpl_image_compare(tolerance=0, style="default")
def test_composite_figure(maps):
    fig = composite_figure(dpi=100)
    draw_all(fig, maps)
    return fig


@pinned_only
@pytest.mark.mpl_image_compare(tolerance=0, style="default")
def test_single_panel_figure(maps):
    fig = panel_figure(dpi=100)
    draw_single(fig, maps["pC"])
    return fig


# --------------------------------------------------------------------------
# artists
# --------------------------------------------------------------------------
def _panel_axes(pm, **kw):
    fig = Figure(figsize=(4, 4), dpi=72)
    ax = fig.add_axes((0.15, 0.15, 0.8, 0.8))
    return fig, ax, draw_panel(ax, pm, **kw)


def _axes_checks(ax):
    """Velocity horizontal, mass vertical, log-log, the paper's ranges and labels."""
    assert ax.get_xscale() == ax.get_yscale() == "log"
    assert ax.get_xlim() == pytest.approx((1e-4, 1e4))
    assert ax.get_ylim() == pytest.approx((1e-12, 1e2))
    assert "velocity" in ax.get_xlabel() and "cm s" in ax.get_xlabel()
    assert "mass" in ax.get_ylabel() and "[g]" in ax.get_ylabel()
    assert list(ax.get_xticks()) == [10.0**k for k in range(-4, 5, 2)]
    assert list(ax.get_yticks()) == [10.0**k for k in range(-12, 3, 2)]


def _label_and_box_checks(arts, panel, outcomes):
    texts = [t.get_text() for t in arts["labels"]]
    assert {s for t in texts for s in t.split("/")} == outcomes  # one label per region, every outcome
    ids = sorted(arts["experiments"])
    assert ids == sorted({s.exp_id for s in experiment_shapes(panel)})
    for e_id, group in arts["experiments"].items():
        assert [a for a in group if isinstance(a, Text) and a.get_text() == str(e_id)], e_id


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_draw_panel_artists(maps, panel):
    g = maps[panel]
    fig, ax, arts = _panel_axes(g)
    assert set(arts) >= {"fill", "hatch", "lines", "labels", "experiments", "support", "title", "legend"}
    _axes_checks(ax)
    # fill: one filled path per growth colour, covering exactly that colour's polygons
    assert [p.get_facecolor()[:3] for p in arts["fill"]] == [
        to_rgb(GROWTH_COLOURS[c]) for c in ("green", "yellow", "red") if c in {r.growth for r in g.regions}
    ]
    assert len(ax.images) == 0  # nothing rasterized
    _label_and_box_checks(arts, panel, g.outcomes())
    # hatching exactly where a probability applies, in the colour of the alternative
    assert len(arts["hatch"]) == len({r.key.alt_growth for r in g.regions if r.alt})
    for patch in arts["hatch"]:
        assert patch.get_hatch() and patch.get_facecolor()[3] == 0
    # the lines are the exact boundaries
    assert len(arts["lines"].get_segments()) == len(g.boundaries)
    for seg, b in zip(arts["lines"].get_segments(), g.boundaries):
        assert np.allclose(seg[: len(b.points)], b.points, rtol=1e-15)
    for t in arts["labels"]:  # each label sits inside its region
        r = t.region
        code = g.locate(r.v, r.m)
        assert code == g.region(r.text, r.growth).key.code


@pytest.mark.parametrize("panel", ["pP", "pC", "cc"])
def test_draw_panel_artists_raster(rasters, panel):
    pm = rasters[panel]
    fig, ax, arts = _panel_axes(pm)
    _axes_checks(ax)
    rgb = arts["fill"].get_array()  # one image pixel per map pixel, growth colours
    assert rgb.shape == pm.shape + (3,)
    colours = {tuple(c) for c in rgb.reshape(-1, 3).tolist()}
    assert colours <= {tuple(int(h[i : i + 2], 16) for i in (1, 3, 5)) for h in GROWTH_COLOURS.values()}
    _label_and_box_checks(arts, panel, pm.outcomes())
    assert bool(arts["hatch"]) == bool(pm.hatched.any())
    assert len(arts["lines"].get_segments()) > 0


def test_boxes_are_drawn_at_their_ranges(maps):
    _, ax, arts = _panel_axes(maps["pp"])
    shapes = {(s.exp_id, s.row): s for s in experiment_shapes("pp")}
    drawn = [a for group in arts["experiments"].values() for a in group if hasattr(a, "shape") and a.shape.kind == "box"]
    assert len(drawn) == len(shapes)
    for a in drawn:
        s = a.shape
        x0, y0 = a.get_xy()
        assert (x0, x0 + a.get_width()) == pytest.approx(s.v_range)
        assert (y0, y0 + a.get_height()) == pytest.approx(s.m_range)
        assert a.get_linestyle() == BOX_DASHES["dashed"]  # pp: all microgravity


def test_line_styles_dashed_and_dotted(maps):
    _, ax, arts = _panel_axes(maps["pC"])
    styles = {}
    for e_id, group in arts["experiments"].items():
        for a in group:
            if isinstance(a, Patch) and hasattr(a, "shape"):
                styles.setdefault(e_id, set()).add(a.get_linestyle())
    dashed, dotted = BOX_DASHES["dashed"], BOX_DASHES["dotted"]
    assert dashed != dotted
    assert styles[4] == {dashed} and styles[9] == {dashed}  # microgravity
    assert styles[10] == {dotted} and styles[17] == {dotted} and styles[18] == {dotted}  # ground-based


@pytest.mark.parametrize("panel", ["pP", "cC", "cP"])
def test_exp12_on_the_bottom_edge_with_an_arrow(maps, panel):
    _, ax, arts = _panel_axes(maps[panel])
    group = arts["experiments"][12]
    (line,) = [a for a in group if hasattr(a, "get_xdata") and hasattr(a, "shape")]
    assert list(line.get_xdata()) == [1500.0, 6000.0]
    assert list(line.get_ydata()) == [1e-12, 1e-12]  # the axes floor (nudged 1.5 pt inside)
    arrows = [a for a in group if getattr(a, "arrow_patch", None) is not None]
    assert len(arrows) == 1
    assert arrows[0].xy[1] == 1e-12  # points down at the edge
    assert any(isinstance(a, Text) and a.get_text() == "12" for a in group)


def test_text_false_draws_geometry_only(maps):
    fig, ax, arts = _panel_axes(maps["pC"], text=False)
    assert arts["labels"] == [] and arts["title"] is None and arts["legend"] is None
    assert not ax.axison
    texts = [t for t in ax.texts if t.get_text()]
    assert texts == []
    assert arts["experiments"]  # boxes, without numbers
    for group in arts["experiments"].values():
        assert not any(isinstance(a, Text) and a.get_text() for a in group)


def test_no_experiments(maps):
    _, ax, arts = _panel_axes(maps["pC"], experiments=None)
    assert arts["experiments"] == {}


def test_draw_all_layout(maps):
    fig = Figure(figsize=COMPOSITE_SIZE, dpi=50)
    out = draw_all(fig, maps)
    assert fig.get_layout_engine() is None
    assert len(fig.axes) == 8
    pos = {name: out[name]["axes"].get_position() for name in PANEL_ORDER}
    for left, right in (("pp", "pP"), ("cc", "cC"), ("cp", "cP"), ("pc", "pC")):
        assert pos[left].x0 < pos[right].x0  # similar-sized left, different-sized right
        assert pos[left].y0 == pytest.approx(pos[right].y0)
    ys = [pos[n].y0 for n in ("pp", "cc", "cp", "pc")]
    assert ys == sorted(ys, reverse=True)  # rows top to bottom in paragraph order
    assert out["legend"] is not None and len(out["headers"]) == 2
    assert "similar" in out["headers"][0].get_text() and "different" in out["headers"][1].get_text()


def test_draw_all_needs_all_panels(maps):
    with pytest.raises(ValueError, match="missing"):
        draw_all(Figure(), {k: v for k, v in maps.items() if k != "cc"})


def test_saving_formats(maps, tmp_path):
    fig = panel_figure(dpi=50)
    draw_single(fig, maps["cP"])
    for suffix, magic in ((".png", b"\x89PNG"), (".pdf", b"%PDF"), (".svg", b"<?xml")):
        path = tmp_path / f"cP{suffix}"
        fig.savefig(path)
        assert path.read_bytes()[:5].startswith(magic)


def test_plotting_does_not_import_pyplot():
    code = (
        "import sys, dustmap.plot as p, dustmap.maps as m; "
        "f = p.panel_figure(dpi=30); p.draw_single(f, m.exact_panel('pp'), support=True); "
        "import io; f.savefig(io.BytesIO(), format='png'); "
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)})


def test_geometry_rendering_is_one_pixel_per_map_pixel():
    pm = compute_panel("cc", P, MapSettings(resolution=GEOMETRY_RES))
    fig = Figure(figsize=(2.0, 2.0), dpi=100)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    draw_panel(ax, pm, text=False, experiments=None)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    img = np.asarray(canvas.buffer_rgba())[::-1, :, :3]  # row 0 = lowest mass
    assert img.shape == (GEOMETRY_RES, GEOMETRY_RES, 3)
    # far from the lines the picture is the map's colour, pixel for pixel
    expect = np.asarray(fig.axes[0].images[0].get_array())
    key = pm.region_key()
    dv = key[:, 1:] != key[:, :-1]
    dh = key[1:, :] != key[:-1, :]
    grown = np.ones(pm.shape, bool)
    grown[:, 1:] &= ~dv
    grown[:, :-1] &= ~dv
    grown[1:, :] &= ~dh
    grown[:-1, :] &= ~dh
    for _ in range(3):  # stay 3 px away from any line
        g = grown.copy()
        g[1:, :] &= grown[:-1, :]
        g[:-1, :] &= grown[1:, :]
        g[:, 1:] &= grown[:, :-1]
        g[:, :-1] &= grown[:, 1:]
        grown = g
    assert grown.sum() > 0.5 * grown.size
    assert np.array_equal(img[grown], expect[grown])

"""The exact geometry (dustmap.maps.exact): vertices on the true transitions, closed forms, structure, genericity."""

from __future__ import annotations

import dataclasses
import math
from functools import cached_property

import numpy as np
import pytest
from exact_helpers import key_at, mismatch_distance

from dustmap.maps import PANEL_ORDER, MapSettings, compute_panel
from dustmap.maps.exact import MAX_PIECES, SAMPLE_TOL, GeometryError, exact_all, exact_panel, rasterize
from dustmap.maps.exact.anchors import polylabel_search
from dustmap.maps.planar import signed_distance
from dustmap.maps.exact.curves import straight_pieces
from dustmap.maps.exact.merge import ring_area
from dustmap.model import physics as ph
from dustmap.model.conditions import Flag
from dustmap.model.panels import PANEL_RULES, PanelInputs, Rule
from dustmap.model.params import load_params

P = load_params()


@pytest.fixture(scope="module")
def geoms():
    return exact_all(P)


# --------------------------------------------------------------------------
# vertices on the transitions
# --------------------------------------------------------------------------
def _incidence(g):
    """Boundary vertex (log) -> [(angle, left code, right code)] of the segments meeting there."""
    inc: dict = {}
    for b in g.boundaries:
        L = np.log10(b.points)
        n = len(L)
        for i in range(n):
            for j in ((i - 1) % n, (i + 1) % n) if b.closed else (i - 1, i + 1):
                if 0 <= j < n and j != i:
                    d = L[j] - L[i]
                    inc.setdefault(tuple(L[i]), []).append((math.atan2(d[1], d[0]), b.left.code, b.right.code))
    return inc


@pytest.mark.parametrize("radius", [1e-10, 1e-12])
@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_every_vertex_is_on_a_transition(geoms, panel, radius):
    """Around every boundary vertex, points at 1e-10 (and 1e-12) dex on the bisectors of the sectors
    between the segments meeting there show the keys of all of them (one region per sector, however thin)."""
    g = geoms[panel]
    x0, x1, y0, y1 = g.log_extent
    for q, lst in _incidence(g).items():
        ang = {round(a, 12) for a, _, _ in lst}
        if q[1] in (y0, y1):  # the axes edges through a vertex on the frame bound sectors too
            ang |= {0.0, round(math.pi, 12)}
        if q[0] in (x0, x1):
            ang |= {round(math.pi / 2, 12), round(-math.pi / 2, 12)}
        ang = sorted(ang)
        bis = [(a + b) / 2 for a, b in zip(ang, ang[1:] + [ang[0] + 2 * math.pi])]
        pts = np.array(q) + radius * np.column_stack([np.cos(bis), np.sin(bis)])
        ok = (pts[:, 0] > x0) & (pts[:, 0] < x1) & (pts[:, 1] > y0) & (pts[:, 1] < y1)
        keys = set(key_at(g, *pts[ok].T).tolist())
        for _, lc, rc in lst:
            assert {lc, rc} <= keys, (panel, q, keys, lc, rc)


@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_vertices_within_1e9_dex_of_the_bisected_transition(geoms, panel):
    """Bisect the true transition along v through every interior boundary vertex: |x_vertex - x_true| < 1e-9 dex."""
    g = geoms[panel]
    worst = 0.0
    for b in g.boundaries:
        L = np.log10(b.points)
        for (xa, ya), (xb, yb) in zip(L[:-1], L[1:]):
            if abs(xb - xa) < 1e-6 or abs(yb - ya) < 1e-6:
                continue  # horizontal and vertical pieces are exact constants
            for t in (0.25, 0.5, 0.75):
                x, y = xa + t * (xb - xa), ya + t * (yb - ya)
                lo, hi = x - 1e-6, x + 1e-6
                klo, khi = key_at(g, lo, y), key_at(g, hi, y)
                assert klo != khi
                for _ in range(60):
                    mid = 0.5 * (lo + hi)
                    if key_at(g, mid, y) == klo:
                        lo = mid
                    else:
                        hi = mid
                worst = max(worst, abs(0.5 * (lo + hi) - x))
    assert worst < 1e-12


def test_closed_form_vertices():
    """Vertices known in closed form: S1 meets 100 cm/s; the Eq. S3_threshold_porous_2 kink; Exp 18 vertices."""
    g = exact_panel("pp", P)  # S1 x v_frag: 5 pi a0 F_roll / m = 100^2
    m_star = P.s1_energy_factor * math.pi * P.a0 * P.F_roll / P.v_frag**2
    verts = np.log10(np.concatenate([b.points for b in g.boundaries]))
    assert np.min(np.hypot(verts[:, 0] - 2.0, verts[:, 1] - math.log10(m_star))) < 1e-14
    g = exact_panel("pP", P)  # kink: (2 E_min / m)^3 = m E_t^3 / (2 rho0^4 phi^4)
    K = P.E_t**3 / (2 * P.rho0**4 * g.phi_p**4)
    y_kink = 0.25 * math.log10((2 * P.E_min) ** 3 / K)
    info = next(c for c in g.curves if c.name == "v_s3_porous")
    assert len(info.pieces) == 2
    assert info.pieces[0][1] == pytest.approx(y_kink, abs=1e-13)
    assert [pc[2] for pc in info.pieces] == pytest.approx([-0.5, 1.0 / 6.0], abs=1e-12)
    yy = np.log10(g.region("S3").polygons[0].exterior[:, 1])
    assert np.min(np.abs(yy - y_kink)) < 1e-13
    g = exact_panel("pC", P)  # the Exp 18 vertices below 1.6e-4 g are vertices of the S2/B1 island
    isl = np.log10(g.region("S2/B1").polygons[0].exterior)
    for v, m in zip(P.exp18_polygon_v, P.exp18_polygon_m):
        if m < P.pC_s4_mass_min:
            assert np.min(np.hypot(isl[:, 0] - math.log10(v), isl[:, 1] - math.log10(m))) < 1e-14


def test_threshold_exponents_from_the_library():
    """Power-law exponents d log v / d log m of the thresholds, as evaluated (not assumed)."""
    for panel, s in (("pp", MapSettings()), ("pC", MapSettings()), ("cp", MapSettings(ratio_similar=3.0))):
        g = exact_panel(panel, P, s)
        slopes = {c.name: [pc[2] for pc in c.pieces] for c in g.curves if c.kind == "threshold"}
        assert slopes["v_s1"] == pytest.approx([-0.5], abs=1e-12)
        assert slopes["v_s2"] == pytest.approx([-5.0 / 18.0], abs=1e-12)
        assert slopes["v_cent"] == pytest.approx([0.0], abs=1e-12)
        assert not g.sampled and not any(c.sampled for c in g.curves)


def test_centrifugal_limit_inside_the_axes_at_epsilon_0_2_never_bounds():
    """At epsilon = 0.2 Eq. centrifugal lies inside the axes but above 100 cm/s: no boundary lies on it."""
    p = P.replace(epsilon=0.2)
    g = exact_panel("pp", p)
    cent = next(c for c in g.curves if c.name == "v_cent")
    assert 2.0 < cent.pieces[0][3] < 4.0
    assert not any("v_cent" in b.curves for b in g.boundaries)


# --------------------------------------------------------------------------
# structure
# --------------------------------------------------------------------------
@pytest.mark.parametrize("panel", PANEL_ORDER)
def test_areas_and_orientation(geoms, panel):
    g = geoms[panel]
    assert sum(pg.area for r in g.regions for pg in r.polygons) == pytest.approx(1.0, abs=1e-12)
    for r in g.regions:
        for pg in r.polygons:
            assert pg.area > 0 and ring_area(np.log10(pg.exterior).tolist()) > 0  # counter-clockwise
            assert all(ring_area(np.log10(h).tolist()) < 0 for h in pg.holes)  # clockwise
    assert [r.area for r in g.regions] == sorted((r.area for r in g.regions), reverse=True)


def test_region_areas_of_pp():
    """pp at the defaults in closed form: S1 left of x = (log10 k - y) / 2 (Eq. S1_threshold with
    m_mu = m_p, k = 5 pi a0 F_roll), F1 right of max(that line, 100 cm/s)."""
    g = exact_panel("pp", P)
    c = math.log10(P.s1_energy_factor * math.pi * P.a0 * P.F_roll)
    # the widths are piecewise linear in y between these points: the trapezoid rule is exact
    ys = np.array(sorted({-12.0, 2.0, *[y for y in (c - 8.0, c - 4.0, c + 8.0) if -12 < y < 2]}))
    x_s1 = np.clip((c - ys) / 2, -4, 4)

    def area(width):
        return float(np.sum(0.5 * (width[1:] + width[:-1]) * np.diff(ys))) / 112

    assert g.region("S1").area == pytest.approx(area(x_s1 + 4), abs=1e-13)
    assert g.region("F1").area == pytest.approx(area(4 - np.maximum(x_s1, 2.0)), abs=1e-13)


def test_probability_rules():
    g = exact_panel("pP", P)
    r = g.region("S2/B2")
    assert r.probability.kind == "mass" and r.probability.source == "p_stick_pP"
    m = np.logspace(-3.9, -1.1, 7)
    assert g.probability(r, m) == pytest.approx(ph.p_stick_pP(m, P), abs=1e-15)
    assert np.all(np.isnan(g.probability(r, [1e-6, 1.0])))
    g = exact_panel("pC", P)
    isl = g.region("S2/B1")
    assert isl.probability.kind == "constant" and isl.probability.value == 0.5
    assert g.region("S1").probability.value == 1.0 and g.region("S1").probability.text == "certain"


def test_pc_growth_switch_is_a_boundary_of_one_label():
    g = exact_panel("pc", P)
    b = [b for b in g.boundaries if {b.left.description, b.right.description} == {"S4 (green)", "S4 (yellow)"}]
    assert len(b) == 1 and b[0].curves == ("v_f3_cutoff",)
    assert np.allclose(b[0].points[:, 0], ph.f3_cutoff_velocity(P), rtol=1e-15)
    names = g.region_names()
    assert sorted(names.values()) == ["B1", "S1", "S2", "S4 (green)", "S4 (yellow)"]


def test_boundaries_name_their_curves():
    g = exact_panel("pP", P)
    names = {n for b in g.boundaries for n in b.curves}
    assert {"v_s1", "v_s2", "v_s3_porous", "v_erosion_porous", "pP_s2_mass_max", "pP_b2_mass_min"} <= names
    assert {n for b in exact_panel("cc", P).boundaries for n in b.curves} == {"v_s1", "v_frag"}


def test_frame_pieces_cover_the_axes(geoms):
    for g in geoms.values():
        x0, x1, y0, y1 = g.log_extent
        length = dict.fromkeys(("left", "right", "bottom", "top"), 0.0)
        for f in g.frame:
            L = np.log10(f.points)
            length[f.side] += float(np.hypot(*(L[-1] - L[0])))
        assert length == pytest.approx({"left": y1 - y0, "right": y1 - y0, "bottom": x1 - x0, "top": x1 - x0})


def test_anchor_inside_its_polygon_and_deepest(geoms):
    for g in geoms.values():
        for r in g.regions:
            for pg in r.polygons:
                ax, ay = pg.anchor_xy
                rings = pg.frac_rings()
                assert pg.anchor_depth > 0
                assert signed_distance(rings, [ax], [ay])[0] == pytest.approx(pg.anchor_depth, abs=1e-12)
                assert pg.anchor_depth >= polylabel_search(rings, 1e-5, 4096)[1] - 1.5e-3
                assert key_at(g, *np.log10(np.array(pg.anchor))) == r.key.code


def test_rectangle_anchor_is_its_centre():
    """A rectangle (cC's F2: v >= 2500 cm/s above the S1 line) has its label in the middle of its band."""
    pg = exact_panel("cC", P).region("F2").polygons[0]
    x = np.log10(pg.exterior[:, 0])
    fx = (np.log10(pg.anchor[0]) - x.min()) / (x.max() - x.min())
    assert fx == pytest.approx(0.5, abs=1e-12)


# --------------------------------------------------------------------------
# genericity: unusual polygons, holes, pinches, missing thresholds, sampling
# --------------------------------------------------------------------------
def _raster_ok(g, n=600):
    key = compute_panel(g.panel, g.params, g.settings.replace(resolution=n)).region_key()
    d = mismatch_distance(g, rasterize(g, n), key)
    assert d.size == 0 or d.max() <= 1.0
    assert sum(pg.area for r in g.regions for pg in r.polygons) == pytest.approx(1.0, abs=1e-12)


def test_polygon_with_a_hole():
    """An Exp 18 'polygon' with a slit to an inner square: even-odd gives an annulus around a B1 hole."""
    xs = [1, 3, 3, 1, 1, 1.5, 1.5, 2.5, 2.5, 1.5, 1]
    ys = [-8, -8, -6, -6, -7.5, -7.5, -6.5, -6.5, -7.5, -7.5, -7.5]
    p = P.replace(exp18_polygon_v=[10.0**x for x in xs], exp18_polygon_m=[10.0**y for y in ys])
    g = exact_panel("pC", p)
    isl = g.region("S2/B1")
    assert len(isl.polygons) == 1 and len(isl.polygons[0].holes) == 1
    hole = np.log10(isl.polygons[0].holes[0])
    assert sorted(map(tuple, np.round(hole, 12).tolist())) == [(1.5, -7.5), (1.5, -6.5), (2.5, -7.5), (2.5, -6.5)]
    assert isl.area == pytest.approx((4.0 - 1.0) / 112.0, abs=1e-12)
    _raster_ok(g)


def test_self_intersecting_polygon_pinch():
    """A bow-tie polygon: crossing edges are found and the two triangles touch at one point."""
    p = P.replace(exp18_polygon_v=[10.0, 1e3, 1e3, 10.0], exp18_polygon_m=[1e-8, 1e-6, 1e-8, 1e-6])
    g = exact_panel("pC", p)
    isl = g.region("S2/B1")
    assert len(isl.polygons) == 2
    for pg in isl.polygons:
        L = np.log10(pg.exterior)
        assert len(L) == 3 and np.min(np.hypot(L[:, 0] - 2.0, L[:, 1] + 7.0)) < 1e-14
    _raster_ok(g)


def test_undrawable_and_missing_thresholds_are_detected(monkeypatch):
    """A condition the geometry cannot draw raises; so does a threshold with a boundary off its curve."""
    monkeypatch.setattr(PanelInputs, "odd_flag", property(lambda c: c.v * c.mp > 1e-6), raising=False)
    monkeypatch.setitem(PANEL_RULES, "pp", (Rule(Flag("odd_flag"), "F1"), *PANEL_RULES["pp"]))
    with pytest.raises(GeometryError, match="cannot draw the condition Flag"):
        exact_panel("pp", P)
    # a candidate the discovery missed (simulated: v_frag dropped) shows in the inset check
    import dustmap.maps.exact.panel as panel_mod

    monkeypatch.undo()
    orig = panel_mod.discover
    monkeypatch.setattr(panel_mod, "discover", lambda frame: _without(orig(frame), "v_frag"))
    with pytest.raises(GeometryError, match="not uniform"):
        exact_panel("pp", P)


def _without(disc, name):
    """A discovery that missed the constant velocity ``name``."""
    return dataclasses.replace(disc, velocities=[v for v in disc.velocities if v != name])


def test_straight_pieces_kink_and_sampling():
    """A max-of-two-lines kink is found exactly; a curved function is sampled within SAMPLE_TOL."""
    kink = -3.123456789
    ks, smp = straight_pieces(lambda y: np.maximum(-0.5 * (y - kink), (y - kink) / 6.0) + 1.0, -12.0, 2.0)
    assert not smp and len(ks) == 1 and ks[0] == pytest.approx(kink, abs=1e-13)

    def f(y):
        return np.log10(10.0 ** (-0.5 * y) + 10.0 ** (0.2 * y))

    ks, smp = straight_pieces(f, -12.0, 2.0)
    assert smp and 10 < len(ks) < MAX_PIECES
    b = np.array([-12.0] + ks + [2.0])
    assert np.max(np.abs(f(0.5 * (b[:-1] + b[1:])) - 0.5 * (f(b[:-1]) + f(b[1:])))) <= SAMPLE_TOL


def test_a_curved_threshold_is_sampled(monkeypatch):
    """A made-up curved S2 threshold: flagged sampled, vertices on the true curve, chords within SAMPLE_TOL."""

    def v_s2(self):
        return 30.0 * (self.mp / 1e-5) ** -0.3 + 5.0 * (self.mp / 1e-5) ** 0.1

    monkeypatch.setattr(PanelInputs, "v_s2", cached_property(v_s2), raising=True)
    PanelInputs.v_s2.__set_name__(PanelInputs, "v_s2")
    g = exact_panel("pp", P)
    assert g.sampled and next(c for c in g.curves if c.name == "v_s2").sampled
    (b,) = [b for b in g.boundaries if {b.left.text, b.right.text} == {"S2", "B1"}]
    L = np.log10(b.points)
    true = np.log10(v_s2(PanelInputs(10.0 ** L[:, 1], 10.0 ** L[:, 1], 1.0, 0.15, 0.15, P)))
    assert np.max(np.abs(L[:, 0] - true)) < 1e-12
    mid = 0.5 * (L[1:] + L[:-1])
    chord_err = np.abs(mid[:, 0] - np.log10(v_s2(PanelInputs(10.0 ** mid[:, 1], 1.0, 1.0, 0.15, 0.15, P))))
    assert np.max(chord_err) <= SAMPLE_TOL and len(L) > 10
    _raster_ok(g, 400)


def test_changed_constants_are_followed():
    """Moving the Table 2 / text constants moves the geometry (nothing is hard-coded)."""
    p = P.replace(v_frag=50.0, pP_s2_mass_max=1e-6, v_erosion_porous=500.0)
    for panel in ("pp", "pP"):
        _raster_ok(exact_panel(panel, p))
    g = exact_panel("pp", p)
    assert any(np.allclose(b.points[:, 0], 50.0) for b in g.boundaries if "v_frag" in b.curves)


def test_bad_settings_and_panel_raise():
    with pytest.raises(ValueError, match="unknown panel"):
        exact_panel("PP", P)
    with pytest.raises(ValueError, match="ratio_different"):
        exact_panel("pC", P, MapSettings(ratio_different=5.0))

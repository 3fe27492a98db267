"""Red-team cases of the maps (second pass): settings at the ends of what they accept, ``dustmap map``'s
output paths, signals while computing, drawing and saving; kept as tests.

Before the fixes: ``MapSettings`` accepted held-fixed values and axes whose collisions
``dustmap.classify`` refuses (phi_porous = 1e-300 or 5e-324, ratio_different = 1e307, axes to 1e-300 or
denormal masses): the exact geometry computed on inf and NaN, printed a screenful of RuntimeWarnings and
drew a map; r_m = 1e6 was drawn although the parameter's range ends at 1e5; an axis window narrower
than 1e-11 dex (SNAP) raised an IndexError; "--ratio-similar 10.000001" was refused as "got 10"
next to "r_m = 10"; ``type_regions(None)`` raised AttributeError.  ``-o x.png/`` wrote ``x.png``; a
dangling link was reported by its temporary file's name; ``--boundaries`` linked to the figure lost
one output silently; a figure or ``--boundaries`` linked to the ``--overlay`` input overwrote it; a
PNG or PDF into a FIFO was "UnsupportedOperation" / "Illegal seek"; a link to /dev/stdout on a pipe
was "No such file or directory" (for batch CSV outputs too); "wrote FILE" went into a PDF on stdout.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap import load_params
from dustmap.cli import main
from dustmap.io import atomic
from dustmap.maps import MapSettings, compute_panel
from dustmap.maps.exact import boundaries_document, exact_all, exact_panel
from dustmap.maps.settings import MIN_SPAN_DEX, PANEL_ORDER, validate_settings
from dustmap.maps.types import type_regions
from dustmap.model.classify import MASS_LIMITS, PHI_MIN, VELOCITY_LIMITS

REPO = Path(__file__).resolve().parents[2]
P = load_params()
FAST = ["--dpi", "20"]
MAGIC = {".png": b"\x89PNG", ".pdf": b"%PDF", ".svg": b"<?xml"}
TABLE = "m1,m2,v,phi1,phi2,weight\n1e-3,1e-3,10,0.15,0.15,1\n1e-3,1,200,0.15,0.64,2\n"


def run(*args, input=None):
    return CliRunner().invoke(main, ["map", *(str(a) for a in args)], input=input, catch_exceptions=False)


def one_line_error(r, *words, code=1):
    lines = r.output.strip().splitlines()
    assert r.exit_code == code and len(lines) == 1 and lines[0].startswith("Error: "), (r.exit_code, r.output)
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def cli(*args, stdout=None, timeout=60):
    """dustmap in a fresh process (real file descriptors), memory capped."""
    import resource

    def limits():
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))

    return subprocess.run([sys.executable, "-m", "dustmap", *map(str, args)], stdin=subprocess.DEVNULL,
                          stdout=stdout if stdout is not None else subprocess.PIPE, stderr=subprocess.PIPE,
                          timeout=timeout, env={**os.environ, "PYTHONPATH": str(REPO)}, preexec_fn=limits)


def check_geometry(geoms) -> None:
    """Every panel covers its axes with finite, non-empty polygons, and its document is JSON."""
    import json

    for name, g in geoms.items():
        assert sum(r.area for r in g.regions) == pytest.approx(1.0, abs=1e-9), name
        for r in g.regions:
            assert r.polygons, (name, r.text)
            for pg in r.polygons:
                assert len(pg.exterior) >= 3 and np.all(np.isfinite(pg.exterior)), (name, r.text)
                assert np.all(np.isfinite(pg.anchor)), (name, r.text)
        json.dumps(boundaries_document(g), allow_nan=False)


def exact_strict(params, settings):
    with warnings.catch_warnings(), np.errstate(over="raise", divide="raise", invalid="raise"):
        warnings.simplefilter("error")
        return exact_all(params, settings)


# --------------------------------------------------------------------------
# settings at the ends of what they accept
# --------------------------------------------------------------------------
EDGE_SETTINGS = {
    "phi_porous at classify's minimum": MapSettings(phi_porous=PHI_MIN),
    "phi_porous just below phi_c": MapSettings(phi_porous=math.nextafter(P.phi_c, 0)),
    "phi_compact at phi_c": MapSettings(phi_compact=P.phi_c),
    "phi_compact 1": MapSettings(phi_compact=1.0),
    "ratio_similar at r_m": MapSettings(ratio_similar=P.r_m),
    "ratio_different just above r_m": MapSettings(ratio_different=math.nextafter(P.r_m, 11)),
    "ratio_different at its largest": MapSettings(ratio_different=MASS_LIMITS[1] / 1e2),
    "r_m 1": MapSettings(r_m=1.0, ratio_different=math.nextafter(1.0, 2)),
    "r_m 1e5": MapSettings(r_m=1e5, ratio_similar=1e5, ratio_different=math.nextafter(1e5, 1e6)),
    "axes at classify's limits": MapSettings(m_range=(MASS_LIMITS[0], MASS_LIMITS[1] / 1e6), v_range=VELOCITY_LIMITS),
    "narrowest velocity window": MapSettings(v_range=(100.0, 100.0 * 10 ** (1.5 * MIN_SPAN_DEX))),
    "narrowest mass window on a kink": MapSettings(m_range=(10**-4.761, 10 ** (-4.761 + 1.5 * MIN_SPAN_DEX))),
}


@pytest.mark.parametrize("settings", EDGE_SETTINGS.values(), ids=EDGE_SETTINGS.keys())
def test_exact_geometry_at_the_ends_of_the_settings(settings):
    validate_settings(settings, P)
    check_geometry(exact_strict(P, settings))


BAD_SETTINGS = [
    (dict(phi_porous=1e-300), "phi_porous must be >= 1e-30"),  # was: RuntimeWarnings, a map on inf
    (dict(phi_porous=5e-324), "phi_porous must be >= 1e-30"),
    (dict(ratio_different=1e307), "ratio_different times the largest projectile mass 100 g"),  # was: overflow
    (dict(ratio_different=1e6, m_range=(1e-12, 1e25)), "ratio_different times the largest projectile mass"),
    (dict(m_range=(1e-300, 1e-3)), "m_range must lie within the inputs dustmap.classify accepts"),
    (dict(m_range=(5e-324, 1e-320)), "m_range must lie within"),  # was: divide by zero in log10
    (dict(v_range=(1e300, 1.7e308)), "v_range must lie within"),
    (dict(v_range=(1.0, math.nextafter(1.0, 2))), "v_range must span at least 1e-06 dex"),  # was: IndexError
    (dict(m_range=(1.0, 1.0 + 1e-13)), "m_range must span at least"),
    (dict(r_m=1e6, ratio_different=1e7), "r_m must be a finite number in [1, 100000]"),  # was: drawn
    (dict(r_m=1e20, ratio_similar=1e10, ratio_different=1e21), "r_m must be a finite number in [1, 100000]"),
]


@pytest.mark.parametrize("changes,words", BAD_SETTINGS, ids=[str(c) for c, _ in BAD_SETTINGS])
def test_settings_classify_would_refuse_are_refused(changes, words):
    s = MapSettings().replace(**changes)
    for f in (lambda: exact_panel("pP", P, s), lambda: compute_panel("pP", P, s.replace(resolution=8)),
              lambda: type_regions(P, s)):
        with pytest.raises(ValueError) as info:
            f()
        assert words in str(info.value) and "\n" not in str(info.value)


def test_exact_geometry_with_every_parameter_at_a_range_end():
    # the parameter sweep (tests/model/test_param_sweep.py) checked the raster maps only
    sys.path.insert(0, str(REPO / "tests" / "model"))
    try:
        from test_param_sweep import ORDERED_PAIRS, PARAM_SPECS, PARAMETERS, POLYGONS, map_settings, range_ends
    finally:
        sys.path.pop(0)
    for seed in range(3):
        rng = np.random.default_rng(100 + seed)
        ov = {s.name: range_ends(s)[rng.integers(2)] for s in PARAMETERS if s.kind == "float"}
        for small, large in ORDERED_PAIRS:
            if not ov[small] < ov[large]:
                ov[small], ov[large] = range_ends(PARAM_SPECS[small])[0], range_ends(PARAM_SPECS[large])[1]
        ov["exp18_polygon_v"], ov["exp18_polygon_m"] = list(POLYGONS.values())[seed]
        p = P.replace(**ov)
        s = map_settings(p).replace(resolution=1000)
        check_geometry(exact_strict(p, s))
        full = s.replace(m_range=(MASS_LIMITS[0], MASS_LIMITS[1] / s.ratio_different), v_range=VELOCITY_LIMITS)
        check_geometry(exact_strict(p, full))


@pytest.mark.parametrize("args,words", [
    (["--ratio-similar", "10.000001"], "got 10.000001"),  # was "got 10", next to "r_m = 10"
    (["--phi-compact", "1.0000000000000002"], "got 1.0000000000000002"),
    (["--phi-porous", "1e-31"], "--phi-porous must be >= 1e-30"),
    (["--ratio-different", "1e29"], "--ratio-different times the largest projectile mass 100 g"),
    (["--rm", "1e6", "--ratio-different", "1e7"], "--rm must be a finite number in [1, 100000]"),
])
@pytest.mark.parametrize("what", [["--panel", "pP"], ["--types"]])
def test_held_fixed_options_beyond_what_classify_accepts(tmp_path, args, words, what):
    out = tmp_path / "m.png"
    one_line_error(run(*what, *args, "-o", out, *FAST), words)
    assert not out.exists() and os.listdir(tmp_path) == []


def test_types_without_a_parameter_set():
    from matplotlib.figure import Figure

    from dustmap.plot import draw_types

    assert type_regions().r_m == P.r_m  # was: AttributeError on None
    draw_types(Figure(), settings=MapSettings(phi_porous=0.3))


# --------------------------------------------------------------------------
# output paths
# --------------------------------------------------------------------------
def test_output_with_a_trailing_slash_is_a_folder(tmp_path):
    one_line_error(run("--panel", "pp", "-o", f"{tmp_path}/x.png/", *FAST), "x.png: cannot write output (is a directory)")
    one_line_error(run("--panel", "pp", "--boundaries", f"{tmp_path}/b.json/", "-o", tmp_path / "y.png", *FAST),
                   "is a directory")
    assert os.listdir(tmp_path) == []  # was: x.png written


def test_dangling_and_looping_links(tmp_path):
    (tmp_path / "dang.png").symlink_to("nowhere/x.png")
    err = one_line_error(run("--panel", "pp", "-o", tmp_path / "dang.png", *FAST))
    assert "dang.png: cannot write output (folder" in err and ".tmp" not in err  # was: the temporary file's name
    (tmp_path / "loop.png").symlink_to("loop.png")
    one_line_error(run("--panel", "pp", "-o", tmp_path / "loop.png", *FAST), "loop.png: cannot write output")
    assert sorted(os.listdir(tmp_path)) == ["dang.png", "loop.png"]


def test_boundaries_linked_to_the_figure(tmp_path):
    (tmp_path / "b.json").symlink_to("fig.png")  # the figure does not exist yet: one path once resolved
    one_line_error(run("--panel", "pp", "-o", tmp_path / "fig.png", "--boundaries", tmp_path / "b.json", *FAST),
                   "b.json: is the figure's output")
    assert os.listdir(tmp_path) == ["b.json"]  # was: both written onto fig.png, one lost
    (tmp_path / "fig.png").write_bytes(b"old")
    os.link(tmp_path / "fig.png", tmp_path / "hard.json")
    one_line_error(run("--panel", "pp", "-o", tmp_path / "fig.png", "--boundaries", tmp_path / "hard.json", *FAST),
                   "is the figure's output")
    assert (tmp_path / "fig.png").read_bytes() == b"old"


@pytest.mark.parametrize("which", ["-o", "--boundaries"])
def test_an_output_linked_to_the_overlay_input(tmp_path, which):
    src = tmp_path / "c.csv"
    src.write_text(TABLE)
    link = tmp_path / ("link.png" if which == "-o" else "link.json")
    link.symlink_to("c.csv")
    args = ["-o", link] if which == "-o" else ["-o", tmp_path / "fig.png", "--boundaries", link]
    one_line_error(run("--panel", "pp", "--overlay", src, *args, *FAST), f"{link.name}: is the --overlay input file")
    assert src.read_text() == TABLE and sorted(os.listdir(tmp_path)) == ["c.csv", link.name]  # was: overwritten


def test_devices_are_written_in_place(tmp_path):
    for name in ("n.png", "n.json"):
        (tmp_path / name).symlink_to(os.devnull)
    r = run("--panel", "pp", "-o", tmp_path / "n.png", "--boundaries", tmp_path / "n.json", *FAST)
    assert r.exit_code == 0, r.output  # two names of /dev/null are not "one file"
    assert sorted(os.listdir(tmp_path)) == ["n.json", "n.png"]


@pytest.mark.parametrize("suffix", [".png", ".pdf", ".svg"])
def test_a_fifo_output(tmp_path, suffix):
    fifo = tmp_path / f"fifo{suffix}"
    os.mkfifo(fifo)
    got = {}

    def reader():
        with open(fifo, "rb") as fh:
            got["data"] = fh.read()

    import threading

    t = threading.Thread(target=reader, daemon=True)
    t.start()
    try:
        r = run("--panel", "pp", "-o", fifo, *FAST)
    finally:
        t.join(10)  # the command wrote and closed the FIFO: the reader has its EOF
        if t.is_alive():  # the command never opened it: release the reader, without waiting for one
            try:  # (a blocking open here waited for ever when the reader had just finished: a hung CI run)
                os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
            except OSError:  # ENXIO: no reader any more
                pass
            t.join(10)
    assert r.exit_code == 0, r.output  # was: 'UnsupportedOperation' (PNG), 'Illegal seek' (PDF)
    assert got["data"].startswith(MAGIC[suffix]) and os.listdir(tmp_path) == [fifo.name]


def test_a_link_to_stdout_on_a_pipe(tmp_path):
    link = tmp_path / "out.pdf"
    link.symlink_to("/dev/stdout")
    r = cli("map", "--panel", "pp", "-o", link, *FAST)
    assert r.returncode == 0, r.stderr  # was: '/proc/N/fd/pipe:[M]...tmp: No such file or directory'
    assert r.stdout.startswith(b"%PDF") and r.stdout.rstrip().endswith(b"%%EOF")  # no "wrote ..." inside it
    csv = tmp_path / "out.csv"
    csv.symlink_to("/dev/stdout")
    src = tmp_path / "in.csv"
    src.write_text(TABLE)
    r = cli("classify", "--input", src, "-o", csv)
    assert r.returncode == 0 and r.stdout.count(b"\n") == 4, r.stderr  # the same for batch outputs


# --------------------------------------------------------------------------
# signals while computing, drawing and saving
# --------------------------------------------------------------------------
def _signal_at(monkeypatch, owner, name, sig):
    real = getattr(owner, name)
    calls = []

    def patched(*a, **k):
        calls.append(1)
        if len(calls) == 1:
            os.kill(os.getpid(), sig)
        return real(*a, **k)

    monkeypatch.setattr(owner, name, patched)
    return calls


def _phases():
    import matplotlib.figure

    from dustmap import plot
    from dustmap.cli import map as map_cli
    from dustmap.maps import exact
    from dustmap.plot import overlay

    return [
        ("loading the overlay", map_cli, "load_overlay"),
        ("computing the geometry", exact, "exact_panel"),
        ("drawing", plot, "draw_single"),
        ("drawing the overlay", overlay, "draw_overlay"),
        ("saving", matplotlib.figure.Figure, "savefig"),
        ("writing the boundaries", map_cli, "_write_boundaries"),
        ("renaming", atomic.os, "replace"),
    ]


@pytest.mark.parametrize("phase", range(7), ids=[p[0] for p in _phases()])
@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)], ids=["SIGINT", "SIGTERM"])
def test_signal_while_mapping(tmp_path, monkeypatch, phase, sig, code):
    what, owner, name = _phases()[phase]
    src = tmp_path / "c.csv"
    src.write_text(TABLE)
    fig, doc = tmp_path / "fig.pdf", tmp_path / "b.json"
    fig.write_bytes(b"old figure")
    monkeypatch.setattr(atomic.tempfile, "tempdir", str(tmp_path))
    calls = _signal_at(monkeypatch, owner, name, sig)
    r = run("--panel", "pC", "--overlay", src, "-o", fig, "--boundaries", doc, *FAST)
    assert calls, f"{what}: never reached"
    assert r.exit_code == code and r.output.strip() in ("Interrupted", "Terminated"), (what, r.exit_code, r.output)
    if name == "replace":  # held until both renames are done (was: the document renamed, the figure not)
        assert fig.read_bytes().startswith(b"%PDF") and doc.read_text().startswith("{"), what
    else:
        assert fig.read_bytes() == b"old figure" and not doc.exists(), what
    assert sorted(os.listdir(tmp_path)) == sorted(["c.csv", "fig.pdf"] + (["b.json"] if doc.exists() else [])), what


# --------------------------------------------------------------------------
# the exact geometry's own failures
# --------------------------------------------------------------------------
#: An Exp 18 polygon with an almost horizontal edge (its masses 3.5e-5 dex apart, |dx/dy| ~ 45000),
#: from a fuzz of the parameter ranges: the crossing of that edge with v_frag missed v_frag by
#: |dx/dy| x one rounding of y, more than SNAP, was found again every round, and pC raised
#: "the breakpoints did not converge" (a traceback from dustmap map).
STEEP = {"exp18_polygon_v": (2.9695526382433632, 2.7960889288684023, 110.20786634824526),
         "exp18_polygon_m": (6.161647675485192e-10, 1.0531711478043073e-06, 6.162141904169493e-10)}


def test_an_almost_horizontal_exp18_edge():
    sys.path.insert(0, str(REPO / "tests" / "maps"))
    try:
        from test_exact_raster import _check_raster
    finally:
        sys.path.pop(0)
    p = P.replace(**STEEP)
    for s in (MapSettings(), MapSettings(m_range=(10**-9.3, 10**-9.1), v_range=(0.1, 1e3))):
        g = exact_panel("pC", p, s)
        check_geometry({"pC": g})
        assert _check_raster(g, p, s, 300)[1] == 0  # every pixel in its own region's polygon


def test_geometry_error_is_one_line(tmp_path, monkeypatch):
    from dustmap.maps.exact import breakpoints

    monkeypatch.setattr(breakpoints, "_MAX_ROUNDS", 0)  # any decomposition that does not converge
    out, doc = tmp_path / "g.png", tmp_path / "g.json"
    one_line_error(run("--panel", "pC", "-o", out, "--boundaries", doc, *FAST),
                   "the exact geometry failed: pC: the breakpoints did not converge (--raster draws the pixel map)")
    assert os.listdir(tmp_path) == []
    set_v = "exp18_polygon_v=[" + ", ".join(map(repr, STEEP["exp18_polygon_v"])) + "]"
    set_m = "exp18_polygon_m=[" + ", ".join(map(repr, STEEP["exp18_polygon_m"])) + "]"
    monkeypatch.undo()
    r = run("--panel", "pC", "--set", set_v, "--set", set_m, "-o", out, *FAST)
    assert r.exit_code == 0 and out.exists(), r.output


# --------------------------------------------------------------------------
# the overlay's colour scale
# --------------------------------------------------------------------------
def test_a_panel_with_a_tiny_share_of_the_weight(tmp_path):
    # pC holds 1e-300 of the weight: its densities ~3e-299 per dex^2 made matplotlib's colour bar take the
    # range as singular ("Invalid vmin or vmax", a traceback); it is drawn relative to its maximum
    src = tmp_path / "mix.csv"
    src.write_text("m1,m2,v,phi1,phi2,weight\n1e-3,1e-3,10,0.15,0.15,1\n1e-3,1,200,0.15,0.64,1e-300\n")
    out = tmp_path / "m.png"
    r = run("--all", "--overlay", src, "-o", out, *FAST)
    assert r.exit_code == 0 and out.read_bytes().startswith(MAGIC[".png"]), r.output


def test_draw_overlay_refuses_what_it_cannot_draw():
    from matplotlib.figure import Figure

    from dustmap.maps.overlay import PanelDensity
    from dustmap.plot.overlay import draw_overlay

    def density(values):
        return PanelDensity("pp", np.logspace(-4, 4, 3), np.logspace(-12, 2, 3), np.array(values, dtype=float), 1.0, 0.0, 1.0, 1)

    for bad in ([[1.0, np.inf], [0.0, 0.0]], [[1.0, np.nan], [0.0, 0.0]], [[1.0, -1.0], [0.0, 0.0]]):
        with pytest.raises(ValueError, match="the density must be finite and >= 0"):  # was: "Invalid vmin or vmax"
            draw_overlay(Figure().add_subplot(), density(bad))
    with pytest.raises(ValueError, match="dynamic_range must be a finite number >= 1"):  # was: ZeroDivisionError
        draw_overlay(Figure().add_subplot(), density([[1.0, 2.0], [0.0, 0.0]]), dynamic_range=0)
    art = draw_overlay(Figure().add_subplot(), density([[5e-324, 0.0], [0.0, 0.0]]))
    assert art["mesh"] is not None and "/ 4.94e-324" in art["colorbar"].ax.get_ylabel()


# --------------------------------------------------------------------------
# support() on hostile types
# --------------------------------------------------------------------------
@pytest.mark.parametrize("ctype,words", [
    (-1, "integer codes 0 .. 7"),  # was: TYPES[-1], cC's support, silently
    (9, "integer codes 0 .. 7"),  # was: IndexError
    (1.5, "integer codes 0 .. 7"),  # was: pc's, silently
    (True, "integer codes 0 .. 7"),
    ("xx", "unknown collision type 'xx' (allowed: pp pc cp cc pP pC cP cC)"),  # was: 'tuple.index(x): x not in tuple'
])
def test_support_of_types_that_are_not_types(ctype, words):
    from dustmap.maps.support import support

    with pytest.raises(ValueError) as info:
        support(ctype, 1e-3, 10.0)
    assert words in str(info.value)
    assert support(np.array([7], dtype=np.int8), 1e-3, 10.0).experiment.shape == (1,)
    assert support(np.array([], dtype=str), np.array([]), np.array([])).experiment.shape == (0,)


@pytest.mark.parametrize("params,settings,exc,words", [
    ("guettler2010", MapSettings(), TypeError, "params must be a Params"),  # was: AttributeError 'str' ... 'r_m'
    (P, {"phi_porous": 0.2}, TypeError, "settings must be a MapSettings"),  # was: AttributeError
    (P, MapSettings(ratio_similar="1_0"), ValueError, "ratio_similar must be a number, got '1_0'"),  # was: 10
    (P, MapSettings(phi_porous=True), ValueError, "phi_porous must be a number"),
])
def test_maps_of_arguments_that_are_not_settings(params, settings, exc, words):
    for f in (exact_panel, lambda name, p, s: compute_panel(name, p, s)):
        with pytest.raises(exc, match=words):
            f("pp", params, settings)

"""`dustmap map` with the exact geometry: --boundaries JSON, --support, --raster, --types; errors write nothing."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from dustmap import __version__
from dustmap.cli import main
from dustmap.maps import MapSettings, boundaries_document, exact_panel
from dustmap.model.params import load_params

FAST = ["--dpi", "40"]


def run(args, cwd: Path):
    old = os.getcwd()
    os.chdir(cwd)
    try:
        return CliRunner().invoke(main, ["map", *args], catch_exceptions=False)
    finally:
        os.chdir(old)


def _images(pdf: Path) -> int:
    return len(re.findall(rb"/Subtype\s*/Image", pdf.read_bytes()))


def test_boundaries_json_beside_the_figure(tmp_path):
    r = run(["--panel", "pC", "-o", "pC.pdf", "--boundaries", "pC.json", *FAST], tmp_path)
    assert r.exit_code == 0, r.output
    assert r.stdout.strip() == "wrote pC.pdf and pC.json"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pC.json", "pC.pdf"]  # no temporaries left
    doc = json.loads((tmp_path / "pC.json").read_text())
    assert doc["schema"] == "dustmap-boundaries/1" and doc["dustmap_version"] == __version__
    assert doc["dustmap"] == __version__  # and the identity every output carries (a review found it missing here)
    assert {k: doc["params"][k] for k in ("name", "overrides", "digest")} == load_params().identity()
    assert doc["panel"] == "pC" and doc["units"] == {"v": "cm s^-1", "m": "g"}
    assert doc == json.loads(json.dumps(boundaries_document(exact_panel("pC"))))  # the library's geometry
    names = {r["name"] for r in doc["regions"]}
    assert names == {"S1", "S2", "S4", "B1", "S2/B1"}
    assert all(set(s["between"]) <= names for s in doc["segments"])
    island = [r for r in doc["regions"] if r["name"] == "S2/B1"]
    assert len(island) == 1 and island[0]["probability"]["value"] == 0.5 and island[0]["alt_growth"] == "yellow"
    assert {r["pieces"] for r in doc["regions"] if r["name"] == "S2"} == {2}  # Exp 4's S2 and the heavy S2
    assert _images(tmp_path / "pC.pdf") == 0


def test_boundaries_follow_the_options(tmp_path):
    args = ["--panel", "pp", "-o", "pp.svg", "--boundaries", "pp.json", "--set", "epsilon=0.2", "--rm", "100",
            "--ratio-similar", "30", "--phi-porous", "0.3", *FAST]
    assert run(args, tmp_path).exit_code == 0
    doc = json.loads((tmp_path / "pp.json").read_text())
    assert doc["settings"]["ratio"] == 30.0 and doc["settings"]["r_m"] == 100.0 and doc["settings"]["phi_p"] == 0.3
    assert doc["params"]["values"]["epsilon"] == 0.2
    p = load_params(overrides={"epsilon": 0.2})
    want = boundaries_document(exact_panel("pp", p, MapSettings(r_m=100.0, ratio_similar=30.0, phi_porous=0.3)))
    assert doc["segments"] == json.loads(json.dumps(want["segments"]))
    assert "<image" not in (tmp_path / "pp.svg").read_text()


@pytest.mark.parametrize("broken", ["_draw_and_save", "_write_boundaries"])
def test_figure_and_json_both_or_neither(tmp_path, monkeypatch, broken):
    import dustmap.cli.map as cm

    (tmp_path / "keep.png").write_bytes(b"old picture")
    (tmp_path / "keep.json").write_text("old")

    def fail(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(cm, broken, fail)
    r = run(["--panel", "pp", "-o", "keep.png", "--boundaries", "keep.json", *FAST], tmp_path)
    assert r.exit_code == 1 and r.stderr.count("\n") == 1 and "No space left on device" in r.stderr
    assert (tmp_path / "keep.png").read_bytes() == b"old picture" and (tmp_path / "keep.json").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.json", "keep.png"]


def test_support_types_and_raster(tmp_path):
    assert run(["--all", "--support", "-o", "all.pdf", *FAST], tmp_path).exit_code == 0
    assert _images(tmp_path / "all.pdf") == 0
    assert run(["--panel", "pP", "--raster", "--resolution", "50", "-o", "r.pdf", *FAST], tmp_path).exit_code == 0
    assert _images(tmp_path / "r.pdf") == 1  # the previous method: an embedded raster
    r = run(["--types", "--rm", "100", "--set", "phi_c=0.5", *FAST], tmp_path)
    assert r.exit_code == 0, r.output
    assert (tmp_path / "dustmap_map_types.png").read_bytes()[:4] == b"\x89PNG"


# (arguments, words of the message, exit code: 2 usage, 1 invalid input)
BAD = [
    (["--all", "--boundaries", "b.json"], "--boundaries needs --panel NAME", 2),
    (["--types", "--boundaries", "b.json"], "--boundaries is for the regime maps, not --types", 2),
    (["--types", "--support"], "--support is for the regime maps, not --types", 2),
    (["--types", "--raster"], "--raster is for the regime maps, not --types", 2),
    (["--types", "--no-experiments"], "--no-experiments is for the regime maps, not --types", 2),
    (["--types", "--panel", "pp"], "exactly one of --panel NAME, --all or --types", 2),
    (["--types", "--all"], "exactly one of --panel NAME, --all or --types", 2),
    (["--panel", "pp", "--boundaries", "b.txt"], "b.txt: unsupported output format '.txt'; use .json", 1),
    (["--panel", "pp", "--boundaries", "nowhere/b.json"], "nowhere/b.json: cannot write output (folder", 1),
    (["--panel", "pp", "--boundaries", "sub.json"], "sub.json: cannot write output (is a directory)", 1),
    (["--panel", "pp", "-o", "x.png", "--boundaries", "x.png"], "unsupported output format '.png'; use .json", 1),
    (["--panel", "pp", "--boundaries", "b.json", "--ratio-similar", "20"], "--ratio-similar must lie in [1, r_m = 10]", 1),
    (["--types", "--phi-compact", "0.3"], "--phi-compact must lie in [phi_c", 1),
    (["--types", "-o", "t.gif"], "t.gif: unsupported output format '.gif'", 1),
]


@pytest.mark.parametrize("args,words,code", BAD, ids=[w for _, w, _ in BAD])
def test_bad_options_write_nothing(tmp_path, args, words, code):
    (tmp_path / "sub.json").mkdir()
    before = sorted(p.name for p in tmp_path.rglob("*"))
    r = run(args + FAST, tmp_path)
    assert r.exit_code == code
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: ") and words in lines[0], r.stderr
    assert "Traceback" not in r.output and r.stdout == ""
    assert sorted(p.name for p in tmp_path.rglob("*")) == before


def test_help_lists_the_new_options():
    r = CliRunner().invoke(main, ["map", "--help"])
    for opt in ("--types", "--support", "--raster", "--boundaries"):
        assert opt in r.output, opt

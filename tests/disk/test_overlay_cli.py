"""``dustmap map --overlay FILE``: a file's collisions drawn over the regime maps (dustmap.cli.overlay in cli/map.py)."""

from __future__ import annotations

import pytest
from click.testing import CliRunner
from dustpy_snapshot import snapshot  # noqa: F401 (fixture)

import dustmap
from dustmap.cli import main
from dustmap.cli.common import OneLineUsageError
from dustmap.cli.overlay import load_overlay
from dustmap.maps.settings import MapSettings


def run(*args):
    return CliRunner().invoke(main, ["map", *(str(a) for a in args)], prog_name="dustmap")


def one_line_error(r, code):
    lines = r.output.strip().splitlines()
    assert r.exit_code == code and len(lines) == 1 and lines[0].startswith("Error: "), r.output
    return lines[0]


@pytest.mark.parametrize("what", [["--panel", "cc"], ["--all"]])
def test_overlay_of_a_snapshot(snapshot, tmp_path, what):
    out = tmp_path / "map.png"
    r = run(*what, "--overlay", snapshot, "--radius", "1", "--mass-weighted", "--dpi", "20", "-o", out)
    assert r.exit_code == 0, r.output
    assert r.output.strip() == f"wrote {out}" and out.stat().st_size > 0


def test_overlay_of_a_table(tmp_path):
    src = tmp_path / "c.csv"
    src.write_text("m1,m2,v,phi1,phi2,weight\n1e-6,1e-6,1e-3,0.64,0.64,1\n1e-5,1e-3,500,0.64,0.64,3\n")
    out = tmp_path / "map.svg"
    r = run("--panel", "cC", "--overlay", src, "--overlay-bins", "20", "--dpi", "20", "-o", out)
    assert r.exit_code == 0, r.output
    assert "<image" in out.read_text()  # the density is the only raster of a vector map
    plain = tmp_path / "plain.svg"
    assert run("--panel", "cC", "--dpi", "20", "-o", plain).exit_code == 0
    assert "<image" not in plain.read_text()


def test_the_loaded_overlay_and_its_note(snapshot):
    p = dustmap.load_params()
    loaded = load_overlay(snapshot, 1.0, False, 20, p, None, MapSettings())
    assert loaded.overlay.bins == 20 and loaded.overlay.total == pytest.approx(1e8 + 1e6 + 1e4 + 1e3 + 10 + 0.01)
    assert loaded.source == f"{snapshot} at 1 AU (cell 1, t = 1000 yr) (collision rate)"
    assert load_overlay(None, None, False, None, p, None, MapSettings()) is None
    with pytest.raises(OneLineUsageError):
        load_overlay(None, 1.0, False, None, p, None, MapSettings())


@pytest.mark.parametrize("args,message", [
    (["--all", "--radius", "1"], "--radius needs --overlay FILE"),
    (["--all", "--mass-weighted"], "--mass-weighted needs --overlay FILE"),
    (["--all", "--overlay-bins", "5"], "--overlay-bins needs --overlay FILE"),
    (["--types", "--overlay", "c.csv"], "--overlay is for the regime maps, not --types"),
])
def test_options_without_overlay(tmp_path, args, message):
    out = tmp_path / "m.png"
    assert one_line_error(run(*args, "-o", out), 2) == f"Error: {message}" and not out.exists()


def test_bad_overlay_files_are_one_line_and_write_nothing(tmp_path, snapshot):
    csv = tmp_path / "c.csv"
    csv.write_text("m1,m2,v\n1,1,1\n")
    notsnap = tmp_path / "data0009.hdf5"
    notsnap.write_text("text")
    out = tmp_path / "m.png"
    for args, message in (
        (["--overlay", csv], "missing columns phi1, phi2 in the header"),
        (["--overlay", snapshot], "a DustPy snapshot needs a radius (--radius AU)"),
        (["--overlay", snapshot, "--radius", "9"], "radius 9 AU lies outside the snapshot's interior cells"),
        (["--overlay", notsnap, "--radius", "1"], "not an HDF5 file (expected a DustPy snapshot)"),
        (["--overlay", snapshot, "--radius", "1", "--overlay-bins", "1"], "--overlay-bins: bins must be an integer"),
    ):
        line = one_line_error(run("--all", *args, "-o", out), 1)
        assert message in line and not out.exists()

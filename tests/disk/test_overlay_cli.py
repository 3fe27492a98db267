"""The --overlay options of ``dustmap map`` (dustmap.cli.overlay), tested on a stand-in command until map.py wires them."""

from __future__ import annotations

import click
import pytest
from click.testing import CliRunner
from dustpy_snapshot import snapshot  # noqa: F401 (fixture)

import dustmap
from dustmap.cli.common import Command, OneLineUsageError
from dustmap.cli.overlay import draw_overlay_on, load_overlay, overlay_options
from dustmap.maps.grid import compute_all, compute_panel
from dustmap.maps.settings import PANEL_ORDER, MapSettings
from dustmap.plot import composite_figure, draw_all, draw_single, panel_figure

P = dustmap.load_params()
S = MapSettings(resolution=30)


@click.command("stand-in", cls=Command)
@overlay_options
@click.option("--panel", default=None)
def stand_in(overlay_path, radius, mass_weighted, overlay_bins, panel):
    """What map.py does with the options: load first, draw after the maps."""
    loaded = load_overlay(overlay_path, radius, mass_weighted, overlay_bins, P, None, S)
    fig = panel_figure(dpi=40) if panel else composite_figure(dpi=30)
    arts = draw_single(fig, compute_panel(panel, P, S)) if panel else draw_all(fig, compute_all(P, S))
    out = draw_overlay_on(fig, arts, loaded, [panel] if panel else PANEL_ORDER)
    click.echo("no overlay" if out is None else out["note"].get_text())


def run(*args):
    return CliRunner().invoke(stand_in, [str(a) for a in args])


def test_overlay_of_a_snapshot_on_one_panel_and_on_all(snapshot):
    r = run("--overlay", snapshot, "--radius", "1", "--panel", "cc")
    assert r.exit_code == 0, r.output
    assert r.output.startswith(f"Collisions: {snapshot} at 1 AU (cell 1, t = 1000 yr) (collision rate). "
                               "Background: the cc map at m_t = 1 m_p")
    r = run("--overlay", snapshot, "--radius", "1", "--mass-weighted")
    assert r.exit_code == 0, r.output
    assert "(mass-weighted collision rate). Background: the maps at m_t = 1 m_p (similar-sized)" in r.output
    assert run().output.strip() == "no overlay"


def test_the_loaded_overlay_holds_the_weights(snapshot):
    loaded = load_overlay(snapshot, 1.0, False, 20, P, None, S)
    assert loaded.overlay.bins == 20 and loaded.overlay.total == pytest.approx(1e8 + 1e6 + 1e4 + 1e3 + 10 + 0.01)


@pytest.mark.parametrize("args,message", [
    (["--radius", "1"], "--radius needs --overlay FILE"),
    (["--mass-weighted"], "--mass-weighted needs --overlay FILE"),
    (["--overlay-bins", "5"], "--overlay-bins needs --overlay FILE"),
])
def test_options_without_overlay(args, message):
    r = run(*args)
    assert r.exit_code == 2 and r.output.strip() == f"Error: {message}"


def test_bad_overlay_files_are_one_line(tmp_path, snapshot):
    csv = tmp_path / "c.csv"
    csv.write_text("m1,m2,v\n1,1,1\n")
    for args, message in (
        (["--overlay", csv], "missing columns phi1, phi2 in the header"),
        (["--overlay", snapshot], "a DustPy snapshot needs a radius (--radius AU)"),
        (["--overlay", snapshot, "--radius", "9"], "radius 9 AU lies outside the snapshot's interior cells"),
        (["--overlay", snapshot, "--radius", "1", "--overlay-bins", "1"], "--overlay-bins: bins must be an integer"),
    ):
        r = run(*args)
        lines = r.output.strip().splitlines()
        assert r.exit_code == 1 and len(lines) == 1 and lines[0].startswith("Error: ") and message in lines[0], r.output
    with pytest.raises(OneLineUsageError):
        load_overlay(None, 1.0, False, None, P, None, S)

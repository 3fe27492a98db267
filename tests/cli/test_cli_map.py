"""`dustmap map`: options, outputs, one-line errors and no partial files."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from dustmap.cli import main

REPO = Path(__file__).resolve().parents[2]
FAST = ["--resolution", "40", "--dpi", "40"]
MAGIC = {".png": b"\x89PNG", ".pdf": b"%PDF", ".svg": b"<?xml"}


def run(args, cwd: Path):
    runner = CliRunner()
    old = os.getcwd()
    os.chdir(cwd)
    try:
        return runner.invoke(main, ["map", *args], catch_exceptions=False)
    finally:
        os.chdir(old)


@pytest.mark.parametrize("suffix", [".png", ".pdf", ".svg"])
def test_one_panel_each_format(tmp_path, suffix):
    out = tmp_path / f"pc{suffix}"
    r = run(["--panel", "pC", "-o", str(out), *FAST], tmp_path)
    assert r.exit_code == 0, r.output
    assert out.read_bytes().startswith(MAGIC[suffix])
    assert r.stdout.strip() == f"wrote {out}"
    assert sorted(p.name for p in tmp_path.iterdir()) == [out.name]  # no temporary left


def test_all_panels_and_default_names(tmp_path):
    r = run(["--all", *FAST], tmp_path)
    assert r.exit_code == 0, r.output
    r = run(["--panel", "cP", "--no-experiments", *FAST], tmp_path)
    assert r.exit_code == 0, r.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dustmap_map_all.png", "dustmap_map_cP.png"]


def test_held_fixed_options_and_params(tmp_path):
    args = [
        "--panel", "pc", "-o", "x.png", "--rm", "100", "--ratio-similar", "50", "--ratio-different", "1e8",
        "--phi-porous", "0.2", "--phi-compact", "0.8", "--set", "epsilon=0.2", *FAST,
    ]
    r = run(args, tmp_path)
    assert r.exit_code == 0, r.output
    assert (tmp_path / "x.png").stat().st_size > 0


def test_output_file_mode_follows_umask(tmp_path):
    r = run(["--panel", "pp", "-o", "m.png", *FAST], tmp_path)
    assert r.exit_code == 0
    mask = os.umask(0)
    os.umask(mask)
    assert (tmp_path / "m.png").stat().st_mode & 0o777 == 0o666 & ~mask


# (arguments, words of the message, exit code: 2 usage, 1 invalid input)
BAD = [
    (["--panel", "xx"], "unknown panel 'xx'", 2),
    (["--panel", "PP"], "unknown panel 'PP'", 2),
    ([], "exactly one of --panel", 2),
    (["--all", "--panel", "pp"], "exactly one of --panel", 2),
    (["--panel", "pp", "--resolution", "ten"], "'ten' is not a valid integer", 2),
    (["--panel", "pp", "--bogus"], "No such option", 2),
    (["--panel", "pp", "--resolution", "1"], "--resolution must be >= 2", 1),
    (["--panel", "pp", "--resolution", "-5"], "--resolution must be >= 2", 1),
    (["--panel", "pp", "-o", "missing/dir/x.png"], "missing/dir/x.png: cannot write output (folder", 1),
    (["--panel", "pp", "-o", "x.jpg"], "x.jpg: unsupported output format '.jpg'", 1),
    (["--panel", "pp", "-o", "x"], "x: unsupported output format (no suffix)", 1),
    (["--panel", "pp", "-o", "sub.png"], "sub.png: cannot write output (is a directory)", 1),
    (["--panel", "pp", "--ratio-similar", "20"], "--ratio-similar must lie in [1, r_m = 10]", 1),
    (["--panel", "pP", "--ratio-different", "10"], "--ratio-different must exceed r_m = 10", 1),
    (["--panel", "pP", "--rm", "1e5", "--ratio-different", "1e5"], "--ratio-different must exceed r_m = 100000", 1),
    (["--panel", "pP", "--rm", "1e7"], "--rm must be a finite number in [1, 100000]", 1),
    (["--panel", "pp", "--rm", "0"], "Invalid value for '--rm': the critical mass ratio must be a finite number >= 1, got 0", 2),
    (["--panel", "pp", "--phi-porous", "0.45"], "--phi-porous must be below phi_c", 1),
    (["--panel", "pp", "--phi-compact", "0.3"], "--phi-compact must lie in [phi_c", 1),
    (["--panel", "pp", "--set", "nope=1"], "unknown parameter key 'nope'", 1),
    (["--panel", "pp", "--set", "epsilon"], "expected KEY=VALUE", 1),
    (["--panel", "pp", "--params", "none.yaml"], "parameter file not found", 1),
    (["--panel", "pp", "--resolution", "100001"], "--resolution must be <= 10000", 1),
    (["--panel", "pp", "--dpi", "0"], "--dpi must lie in [20, 1200]", 1),
    (["--panel", "pp", "--dpi", "5"], "--dpi must lie in [20, 1200]", 1),  # FreeType fails below ~10 dpi
    (["--panel", "pp", "--dpi", "5000"], "--dpi must lie in [20, 1200]", 1),
]


@pytest.mark.parametrize("args,words,code", BAD, ids=[w for _, w, _ in BAD])
def test_bad_options_one_line_error_no_file(tmp_path, args, words, code):
    (tmp_path / "sub.png").mkdir()
    before = sorted(p.name for p in tmp_path.rglob("*"))
    r = run([*args, "--resolution", "20"] if "--resolution" not in args else args, tmp_path)
    assert r.exit_code == code
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("Error: ") and words in lines[0], lines[0]
    assert "Traceback" not in r.output
    assert r.stdout == ""
    assert sorted(p.name for p in tmp_path.rglob("*")) == before  # nothing written


def test_failure_while_drawing_leaves_no_partial_file(tmp_path, monkeypatch):
    import dustmap.cli.map as cm

    out = tmp_path / "keep.png"
    out.write_bytes(b"old picture")

    def broken(*args, **kwargs):
        path = args[4]
        Path(path).write_bytes(b"half")  # as if savefig died half-way
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(cm, "_draw_and_save", broken)
    r = run(["--panel", "pp", "-o", str(out), *FAST], tmp_path)
    assert r.exit_code != 0
    assert r.stderr.strip() == f"Error: {out}: cannot write output (No space left on device)"
    assert out.read_bytes() == b"old picture"  # the old file is untouched
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.png"]


def test_interrupt_while_drawing_removes_the_temporary(tmp_path, monkeypatch):
    import dustmap.cli.map as cm

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cm, "_draw_and_save", interrupted)
    runner = CliRunner()
    old = os.getcwd()
    os.chdir(tmp_path)
    try:
        r = runner.invoke(main, ["map", "--panel", "pp", *FAST])
    finally:
        os.chdir(old)
    assert r.exit_code != 0
    assert list(tmp_path.iterdir()) == []


def test_help_lists_the_options():
    r = CliRunner().invoke(main, ["map", "--help"])
    assert r.exit_code == 0
    for opt in (
        "--panel", "--all", "--output", "--params", "--set", "--rm", "--resolution", "--ratio-similar",
        "--ratio-different", "--phi-porous", "--phi-compact", "--no-experiments", "--dpi",
    ):
        assert opt in r.output, opt
    assert "1000000.0" in r.output and "0.15" in r.output and "0.64" in r.output  # documented defaults


def test_cli_import_and_map_help_do_not_import_matplotlib():
    code = (
        "import sys; from dustmap.cli import main\n"
        "try:\n    main(['map', '--help'])\nexcept SystemExit:\n    pass\n"
        "assert 'matplotlib' not in sys.modules, 'matplotlib imported'"
    )
    subprocess.run(
        [sys.executable, "-c", code], check=True, cwd=REPO, env={**os.environ, "PYTHONPATH": str(REPO)},
        stdout=subprocess.DEVNULL,
    )


def test_raster_memory_budget(tmp_path):
    """Issue 12: `map --all --resolution 10000` took 13 GB; a --raster map beyond the 4 GiB budget is refused."""
    for args, most in ((["--all", "--raster", "--resolution", "10000"], "5117"), (["--panel", "pp", "--raster", "--resolution", "8000"], "7670")):
        r = run([*args, "-o", str(tmp_path / "x.png")], tmp_path)
        assert r.exit_code == 1 and r.output.count("\n") == 1
        assert r.output.startswith("Error: --resolution") and f"use --resolution {most} or less" in r.output
    assert list(tmp_path.iterdir()) == []
    # the exact maps have no resolution: accepted (and cheap)
    r = run(["--panel", "pp", "--resolution", "10000", "-o", str(tmp_path / "e.png"), "--dpi", "40"], tmp_path)
    assert r.exit_code == 0, r.output

"""``dustmap census``: the JSON document (dustmap-census/1), the tables, and one-line errors for bad inputs."""

from __future__ import annotations

import json

import numpy as np
import pytest
from optional import needs
from click.testing import CliRunner
from dustpy_snapshot import RATES, snapshot_arrays, write_snapshot, snapshot  # noqa: F401 (fixture)

from dustmap.cli import main


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], prog_name="dustmap")


def one_line_error(r, code=1):
    assert r.exit_code == code, r.output
    lines = r.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: ") and "Traceback" not in r.output
    return lines[0]


def test_json_document(snapshot, tmp_path):
    out = tmp_path / "census.json"
    r = run("census", snapshot, "--radius", "1", "-o", out)
    assert r.exit_code == 0, r.output
    assert r.output.strip() == f"wrote {out}"
    doc = json.loads(out.read_text())
    assert doc["schema"] == "dustmap-census/1" and doc["params"]["name"] == "guettler2010"
    assert list(doc)[:3] == ["schema", "dustmap", "params"]
    assert doc["input"] == {"file": snapshot, "kind": "snapshot", "mass_weighted": False, "cell": 1, "r_au": 1.0,
                            "r_edges_au": [0.95, 1.05], "t_yr": pytest.approx(1000.0), "pairs": 6,
                            "weight": "collision rate per unit disk area [cm^-2 s^-1], kernel x n_j x n_i"}
    total = sum(RATES.values())
    assert doc["total_weight"] == pytest.approx(total) and doc["collisions"] == 6
    assert doc["outcomes"]["B1"] == pytest.approx(RATES[(1, 1)] / total)
    assert doc["dustpy"] == pytest.approx({"stick": 0.25, "frag": 0.125, "bounce": 0.625})
    assert doc["r_m"] == pytest.approx(10 * (1 + 1e-9))
    r = run("census", snapshot, "--radius", "1", "--format", "json", "--mass-weighted")
    doc = json.loads(r.output)
    assert doc["input"]["mass_weighted"] and "[g cm^-2 s^-1]" in doc["input"]["weight"]
    assert doc["outcomes"]["S1"] == pytest.approx(101.0 / (101.0 + 0.1 + 1e-3 + 1e-4 + 1e-5))


def test_tables(snapshot):
    r = run("census", snapshot, "--radius", "1")
    assert r.exit_code == 0, r.output
    text = r.output
    assert "at 1 AU (cell 1, t = 1000 yr): 6 collisions" in text
    assert "[cm^-2 s^-1]" in text  # not eaten as markup
    assert "99 %" in text and "hit-and-stick" in text  # S1: (1e8 + 1e6) / 1.01011e8
    assert "DustPy's own channels in the snapshot: stick 25 %, frag 12.5 %, bounce 62.5 %" in text


def test_table_file_and_rm(tmp_path):
    f = tmp_path / "c.csv"
    f.write_text("m1,m2,v,phi1,phi2,weight\n1e-6,1e-5,1e-3,0.64,0.64,1\n")
    doc = json.loads(run("census", f, "--format", "json").output)
    assert doc["types"]["cC"] == 1.0  # tables: dustmap's r_m as given (1e-5 / 1e-6 > 10 in floating point)
    doc = json.loads(run("census", f, "--format", "json", "--rm", "20").output)
    assert doc["types"]["cc"] == 1.0 and doc["r_m"] == 20 and doc["params"]["overrides"] == {"r_m": 20.0}


@pytest.mark.parametrize(
    "make,args,message",
    [
        ("text", ["--radius", "1"], "not an HDF5 file (expected a DustPy snapshot)"),
        ("nokernel", ["--radius", "1"], "not a DustPy snapshot (no dust/kernel)"),
        ("good", ["--radius", "3"], "radius 3 AU lies outside the snapshot's interior cells (0.95 .. 1.05 AU)"),
        ("good", [], "a DustPy snapshot needs a radius (--radius AU)"),
        ("csv_missing", [], "missing column phi2 in the header"),
        ("csv_missing", ["--radius", "1"], "--radius is for DustPy snapshots"),
        ("npz_missing", [], "missing array v"),
        ("zero", [], "no collisions with a weight > 0"),
    ],
)
def test_bad_inputs_are_one_line_errors(tmp_path, make, args, message):
    if make in ("text", "nokernel", "good"):
        needs("h5py")
    path = {
        "text": lambda p: (p.write_text("not hdf5"), p)[1],
        "nokernel": lambda p: write_snapshot(p, drop=("dust/kernel",)),
        "good": lambda p: write_snapshot(p),
    }.get(make)
    if path is not None:
        src = path(tmp_path / "data0001.hdf5")
    elif make == "npz_missing":
        src = tmp_path / "c.npz"
        np.savez(src, m1=[1.0], m2=[1.0], phi1=[0.5], phi2=[0.5])
    else:
        src = tmp_path / "c.csv"
        src.write_text("m1,m2,v,phi1\n1,1,1,0.5\n" if make == "csv_missing" else "m1,m2,v,phi1,phi2,weight\n1,1,1,0.5,0.5,0\n")
    line = one_line_error(run("census", src, *args))
    assert message in line and str(src) in line


def test_output_must_be_json(tmp_path, snapshot):
    out = tmp_path / "c.txt"
    line = one_line_error(run("census", snapshot, "--radius", "1", "-o", out))
    assert "use a .json output name" in line and not out.exists()
    line = one_line_error(run("census", snapshot, "--radius", "1", "-o", tmp_path / "c.json", "--format", "table"), 2)
    assert "-o writes the JSON document" in line


def test_missing_h5py_is_one_line(tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "h5py", None)
    line = one_line_error(run("census", tmp_path / "data0001.hdf5", "--radius", "1"))
    assert line.endswith("reading DustPy snapshots needs h5py: pip install 'dustmap[hdf5]'")


def test_snapshot_with_a_bad_pair(tmp_path):
    a = snapshot_arrays()
    a["dust/v/rel/tot"][1, 1, 2] = -5.0
    src = write_snapshot(tmp_path / "data0002.hdf5", a)
    line = one_line_error(run("census", src, "--radius", "1"))
    assert "pair (j, i) = (1, 2): v must be > 0 cm/s, got -5" in line

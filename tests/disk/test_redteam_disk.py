"""Red-team cases of the collision inputs (second pass): hostile DustPy snapshots, weights at the ends of
the floats, the DustPy coupling on hostile arrays and at r_m = 1e5; kept as tests.

Before the fixes: a snapshot that was a FIFO blocked forever; a soft or external link in it was a
traceback (an external link opened whatever file it named); external or virtual storage read other
files; a 169 kB compressed snapshot asked for 9 GB (every dataset was read whole, of any size); a NaN
radius grid was reported "at nan AU", a decreasing one "outside (1.05 .. 0.95 AU)"; a negative Sigma
was squared away (n_j n_i > 0), a NaN or negative kernel silently dropped ("no colliding pairs"); a
complex dataset lost its imaginary part with a warning; p.stick = 5 gave a DustPy stick share of 500 %.
Weights summing beyond 1.8e308 were a JSON traceback or "nan %", a subnormal total gave NaN shares
and an infinite density.  At r_m = 1e5 (the top of its range) the coupling and the snapshot census
failed: the grid's widened r_m, 1e5 (1 + 1e-9), is beyond what classify accepts.  A NaN filling factor
was named "phi1 ... (first at index 11)" of the flattened pairs.

The snapshot cases need h5py (skipped with the reason without it); the others run everywhere.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from dustpy_snapshot import snapshot_arrays, write_snapshot
from optional import needs

import dustmap.dustpy as dd
from dustmap import load_params
from dustmap.cli import main
from dustmap.io.snapshot import MAX_BINS, SnapshotError, read_cell

REPO = Path(__file__).resolve().parents[2]


def census(*args):
    return CliRunner().invoke(main, ["census", *(str(a) for a in args)], catch_exceptions=False)


def one_line_error(r, *words):
    lines = r.output.strip().splitlines()
    assert r.exit_code == 1 and len(lines) == 1 and lines[0].startswith("Error: "), (r.exit_code, r.output)
    for w in words:
        assert w in lines[0], (w, lines[0])


def with_(**changes) -> dict:
    a = snapshot_arrays()
    a.update({k.replace("__", "/"): v for k, v in changes.items()})
    return a


# --------------------------------------------------------------------------
# hostile snapshots (h5py)
# --------------------------------------------------------------------------
def _h5(path, arrays=None, skip=()):
    h5py = needs("h5py")
    f = h5py.File(path, "w")
    for k, x in (arrays or snapshot_arrays()).items():
        if k not in skip:
            f.create_dataset(k, data=x)
    return h5py, f


def test_a_fifo_or_a_device_is_not_opened(tmp_path):
    needs("h5py")
    fifo = tmp_path / "data0001.hdf5"
    os.mkfifo(fifo)
    with pytest.raises(SnapshotError, match="not a regular file"):  # was: blocked forever
        read_cell(str(fifo), 1.0)
    (tmp_path / "zero.hdf5").symlink_to("/dev/zero")
    with pytest.raises(SnapshotError, match="not a regular file"):
        read_cell(str(tmp_path / "zero.hdf5"), 1.0)


@pytest.mark.parametrize("kind", ["soft", "dangling soft", "external", "soft group"])
def test_links_inside_a_snapshot_are_refused(tmp_path, kind):
    good = write_snapshot(tmp_path / "good.hdf5")
    path = tmp_path / "linked.hdf5"
    a = snapshot_arrays()
    if kind == "soft group":
        a = {("real/" + k if k.startswith("dust/") else k): x for k, x in a.items()}
    h5py, f = _h5(path, a, skip=("dust/kernel",))
    with f:
        if kind == "soft":
            f.create_dataset("elsewhere", data=snapshot_arrays()["dust/kernel"])
            f["dust/kernel"] = h5py.SoftLink("/elsewhere")
        elif kind == "dangling soft":
            f["dust/kernel"] = h5py.SoftLink("/nowhere")
        elif kind == "external":
            f["dust/kernel"] = h5py.ExternalLink(good, "/dust/kernel")
        else:
            f["dust"] = h5py.SoftLink("/real/dust")
    what = "an external" if kind == "external" else "a soft"
    name = "dust" if kind == "soft group" else "dust/kernel"
    with pytest.raises(SnapshotError, match=f"{name} is {what} link; a snapshot holds its data"):  # was: KeyError traceback
        read_cell(str(path), 1.0)
    one_line_error(census(path, "--radius", 1), "not a DustPy snapshot")


@pytest.mark.parametrize("kind", ["external storage", "virtual"])
def test_data_stored_outside_the_file_is_refused(tmp_path, kind):
    good = write_snapshot(tmp_path / "good.hdf5")
    path = tmp_path / "outside.hdf5"
    h5py, f = _h5(path, skip=("dust/kernel",))
    with f:
        if kind == "virtual":
            layout = h5py.VirtualLayout(shape=(3, 4, 4), dtype="f8")
            layout[:] = h5py.VirtualSource(good, "dust/kernel", shape=(3, 4, 4))
            f.create_virtual_dataset("dust/kernel", layout)
        else:
            f.create_dataset("dust/kernel", shape=(3, 4, 4), dtype="f8", external=[("/dev/zero", 0, 3 * 16 * 8)])
    with pytest.raises(SnapshotError, match="dust/kernel is stored outside the file"):
        read_cell(str(path), 1.0)


def test_a_compressed_bomb_is_refused_before_it_is_read(tmp_path):
    # 20000 bins: (3, 20000, 20000) of 1.0, 169 kB on disk, 9 GB in memory; read in a capped subprocess
    path = tmp_path / "bomb.hdf5"
    h5py, f = _h5(path, {"grid/r": snapshot_arrays()["grid/r"], "grid/m": np.logspace(-12, 2, 20000)})
    with f:
        for k in ("dust/Sigma", "dust/fill"):
            f.create_dataset(k, shape=(3, 20000), dtype="f8", chunks=(1, 20000), compression="gzip", fillvalue=0.5)
        for k in ("dust/kernel", "dust/v/rel/tot"):
            f.create_dataset(k, shape=(3, 20000, 20000), dtype="f8", chunks=(1, 1000, 1000), compression="gzip",
                             fillvalue=1.0)
    assert path.stat().st_size < 1e6

    def limits():
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))

    r = subprocess.run([sys.executable, "-m", "dustmap", "census", str(path), "--radius", "1"], capture_output=True,
                       text=True, timeout=60, env={**os.environ, "PYTHONPATH": str(REPO)}, preexec_fn=limits)
    assert r.returncode == 1 and r.stderr.strip().count("\n") == 0, r.stderr  # was: MemoryError traceback
    assert f"20000 mass bins is larger than dustmap reads (1000000 cells, {MAX_BINS} bins)" in r.stderr


def test_only_the_cell_is_read(tmp_path, monkeypatch):
    needs("h5py")
    path = write_snapshot(tmp_path / "s.hdf5")
    import h5py

    got = []
    real = h5py.Dataset.__getitem__

    def spy(self, sel):
        got.append((self.name, self.shape, sel))
        return real(self, sel)

    monkeypatch.setattr(h5py.Dataset, "__getitem__", spy)
    read_cell(path, 1.0)
    whole = {name for name, shape, sel in got if len(shape) >= 2 and sel == ()}
    assert not whole, whole  # the 2-D and 3-D datasets: only row / slice 1


BAD = {
    "grid/m not increasing": (with_(grid__m=snapshot_arrays()["grid/m"][::-1].copy()), "grid/m is not a finite, positive, increasing grid"),
    "grid/m with a zero": (with_(grid__m=np.array([0.0, 1e-5, 1e-3, 1e-1])), "grid/m is not a finite"),
    "grid/r NaN": (with_(grid__r=np.full(3, np.nan)), "grid/r is not a finite"),  # was: "at nan AU"
    "grid/ri decreasing": (with_(grid__ri=snapshot_arrays()["grid/ri"][::-1].copy()), "grid/ri is not a finite"),
    "Sigma negative": (with_(dust__Sigma=-snapshot_arrays()["dust/Sigma"]), "dust/Sigma in cell 1 (r = 1 AU) is not finite and >= 0"),
    "kernel NaN": (with_(dust__kernel=np.where(snapshot_arrays()["dust/kernel"] > 0, np.nan, 0.0)), "dust/kernel in cell 1"),
    "kernel negative": (with_(dust__kernel=-snapshot_arrays()["dust/kernel"]), "dust/kernel in cell 1"),
    "fill complex": (with_(dust__fill=snapshot_arrays()["dust/fill"] + 1j), "dust/fill is not numeric"),
    "kernel bool": (with_(dust__kernel=snapshot_arrays()["dust/kernel"] > 0), "dust/kernel is not numeric"),
    "grid/m 2-D": (with_(grid__m=snapshot_arrays()["grid/m"][None]), "grid/m has shape (1, 4), expected one dimension"),
}


@pytest.mark.parametrize("arrays,words", BAD.values(), ids=BAD.keys())
def test_corrupt_snapshots_are_one_line_errors(tmp_path, arrays, words):
    path = write_snapshot(tmp_path / "bad.hdf5", arrays)
    one_line_error(census(path, "--radius", 1), "not a DustPy snapshot", words)


def test_dustpy_channels_that_are_not_probabilities_are_not_used(tmp_path):
    a = snapshot_arrays()
    a["dust/p/stick"] = np.full_like(a["dust/p/stick"], 5.0)
    r = census(write_snapshot(tmp_path / "p.hdf5", a), "--radius", 1, "--format", "json")
    assert r.exit_code == 0 and "dustpy" not in json.loads(r.output)  # was: stick 500 %


def test_census_of_a_snapshot_at_the_largest_r_m(tmp_path):
    path = write_snapshot(tmp_path / "s.hdf5")
    r = census(path, "--radius", 1, "--set", "r_m=1e5", "--format", "json")
    assert r.exit_code == 0, r.output  # was: "r_m must be a finite number in [1, 100000], got 100000.0001"
    assert json.loads(r.output)["r_m"] == 1e5


# --------------------------------------------------------------------------
# weights at the ends of the floats (tables: no h5py)
# --------------------------------------------------------------------------
ROWS = "1e-3,1e-3,10,0.15,0.15,{w}\n1,1,1,0.1,0.1,{w}\n"


def test_weights_whose_sum_overflows(tmp_path):
    src = tmp_path / "big.csv"
    src.write_text("m1,m2,v,phi1,phi2,weight\n" + ROWS.format(w="1e308"))
    for fmt in ("table", "json"):
        one_line_error(census(src, "--format", fmt), "the weights sum to more than the largest float")
    out = tmp_path / "m.png"
    r = CliRunner().invoke(main, ["map", "--panel", "pp", "--overlay", str(src), "-o", str(out), "--dpi", "20"])
    one_line_error(r, "big.csv: the weights sum to more than the largest float")  # was: '--overlay-bins: ...'
    assert not out.exists()
    src.write_text("m1,m2,v,phi1,phi2,weight\n" + ROWS.format(w="1e300"))  # scaled down: fine
    assert json.loads(census(src, "--format", "json").output)["types"]["pp"] == pytest.approx(1.0)


def test_subnormal_weights(tmp_path):
    from dustmap.io.collisions import open_collisions, take_overlay

    src = tmp_path / "tiny.csv"
    src.write_text("m1,m2,v,phi1,phi2,weight\n" + ROWS.format(w="5e-324"))
    doc = json.loads(census(src, "--format", "json").output)  # was: NaN shares, a JSON traceback
    unit = tmp_path / "unit.csv"
    unit.write_text("m1,m2,v,phi1,phi2,weight\n" + ROWS.format(w="1"))
    ref = json.loads(census(unit, "--format", "json").output)
    assert all(doc[k] == ref[k] for k in ("types", "outcomes", "growth", "types_outcomes")), doc
    d = take_overlay(open_collisions(str(src))).panel("pp").density
    assert np.all(np.isfinite(d)) and d.max() > 0  # was: inf (total x bin area underflowed to 0)


# --------------------------------------------------------------------------
# the coupling on hostile arrays and at r_m = 1e5 (no DustPy)
# --------------------------------------------------------------------------
M = np.logspace(-6, -1, 6)


def test_coupling_at_the_largest_r_m():
    p = load_params(overrides={"r_m": 1e5})
    assert dd.Coupling(M, p).r_m == 1e5 and dd.Coupling(M).r_m == 10.0 * (1 + dd.R_M_TOLERANCE)
    ps, pf = dd.probabilities(M, np.full((2, 6), 0.3), np.full((2, 6, 6), 10.0), p)  # was: InputError
    assert ps.shape == (2, 6, 6) and np.all((ps >= 0) & (ps + pf <= 1))


@pytest.mark.parametrize("bad,words", [
    (np.nan, "filling factor nan of mass bin 2 in cell 1 must lie in (0, 1]"),
    (0.0, "filling factor 0.0 of mass bin 2 in cell 1"),
    (1.5, "filling factor 1.5 of mass bin 2 in cell 1"),
])
def test_a_bad_filling_factor_is_named_by_bin_and_cell(bad, words):
    fill = np.full((3, 6), 0.3)
    fill[1, 2] = bad
    with pytest.raises(ValueError) as info:
        dd.probabilities(M, fill, np.full((3, 6, 6), 10.0))
    assert words in str(info.value)  # was: "phi1 must be finite, got nan (first at index 11)"


@pytest.mark.parametrize("fill", [np.full((3, 6), 0.3) + 1j, np.full((3, 6), "a")], ids=["complex", "strings"])
def test_arrays_that_are_not_real_numbers(fill):
    with pytest.raises(ValueError, match="fill must be an array of real numbers"):  # was: imaginary part dropped
        dd.probabilities(M, fill, np.full((3, 6, 6), 10.0))
    with pytest.raises(ValueError, match="vrel must be an array of real numbers"):
        dd.probabilities(M, np.full((3, 6), 0.3), np.full((3, 6, 6), 10.0) + 1j)


def test_census_output_linked_to_its_input(tmp_path):
    src = tmp_path / "c.csv"
    src.write_text("m1,m2,v,phi1,phi2\n" + ROWS.format(w="").replace(",\n", "\n"))
    before = src.read_text()
    (tmp_path / "out.json").symlink_to("c.csv")
    one_line_error(census(src, "-o", tmp_path / "out.json"), "out.json: is the input file")  # was: overwritten
    assert src.read_text() == before

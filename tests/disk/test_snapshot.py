"""Reading the collisions of one cell of a DustPy snapshot (dustmap.io.snapshot), and its errors."""

from __future__ import annotations

import sys

import numpy as np
import pytest
from optional import needs
from dustpy_snapshot import M, RATES, snapshot_arrays, write_snapshot, snapshot  # noqa: F401 (fixture)

from dustmap.io.snapshot import SnapshotError, read_cell


def test_cell_collisions(snapshot):
    c = read_cell(snapshot, 1.0)
    assert c.cell == 1 and c.r_au == pytest.approx(1.0) and c.r_edges_au == pytest.approx((0.95, 1.05))
    assert c.t == pytest.approx(1000 * 365.25 * 86400) and c.rhos == (2.0, 2.0)
    pairs = list(zip(c.j.tolist(), c.i.tolist()))
    assert pairs == [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]  # j <= i with kernel > 0, row by row
    assert c.rate.tolist() == pytest.approx([RATES[p] for p in pairs], rel=1e-12)
    assert np.array_equal(c.m1, M[c.j]) and np.array_equal(c.m2, M[c.i])
    assert c.v.tolist() == [1e-3, 1e-3, 500.0, 50.0, 500.0, 1e3]
    assert np.all(c.phi1 == 0.64) and np.all(c.p_stick == 0.25) and np.all(c.p_frag == 0.125)


@pytest.mark.parametrize("radius,cell", [(0.95, 1), (1.0499, 1)])
def test_radius_selects_the_interior_cell(snapshot, radius, cell):
    assert read_cell(snapshot, radius).cell == cell


@pytest.mark.parametrize("radius", [0.9, 1.1, float("nan"), -1.0])
def test_radius_outside_the_interior_cells(snapshot, radius):
    with pytest.raises(SnapshotError, match=r"outside the snapshot's interior cells \(0\.95 \.\. 1\.05 AU\)"):
        read_cell(snapshot, radius)


def test_not_hdf5(tmp_path):
    needs("h5py")
    bad = tmp_path / "data0001.hdf5"
    bad.write_text("m1,m2,v,phi1,phi2\n")
    with pytest.raises(SnapshotError, match="not an HDF5 file"):
        read_cell(str(bad), 1.0)
    with pytest.raises(SnapshotError, match="input file not found"):
        read_cell(str(tmp_path / "none.hdf5"), 1.0)


def test_not_a_dustpy_snapshot(tmp_path):
    path = write_snapshot(tmp_path / "a.hdf5", drop=("dust/kernel", "dust/fill"))
    with pytest.raises(SnapshotError, match=r"not a DustPy snapshot \(no dust/fill, dust/kernel\)"):
        read_cell(path, 1.0)
    a = snapshot_arrays()
    a["dust/kernel"] = a["dust/kernel"][:, :3, :3]
    path = write_snapshot(tmp_path / "b.hdf5", a)
    with pytest.raises(SnapshotError, match=r"dust/kernel has shape \(3, 3, 3\), expected \(3, 4, 4\)"):
        read_cell(path, 1.0)
    a = snapshot_arrays()
    a["dust/kernel"] = np.zeros_like(a["dust/kernel"])
    path = write_snapshot(tmp_path / "c.hdf5", a)
    with pytest.raises(SnapshotError, match=r"no colliding pairs in cell 1 \(r = 1 AU\)"):
        read_cell(path, 1.0)


def test_missing_h5py_names_the_extra(snapshot, monkeypatch):
    monkeypatch.setitem(sys.modules, "h5py", None)  # import h5py now raises ImportError
    with pytest.raises(SnapshotError, match=r"needs h5py: pip install 'dustmap\[hdf5\]'"):
        read_cell(snapshot, 1.0)


def test_missing_h5py_without_h5py(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "h5py", None)
    with pytest.raises(SnapshotError, match=r"needs h5py"):
        read_cell(str(tmp_path / "x.hdf5"), 1.0)

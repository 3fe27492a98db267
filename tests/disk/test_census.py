"""The census of weighted collisions (dustmap.maps.census, dustmap.io.collisions) on hand-checked inputs."""

from __future__ import annotations

import numpy as np
import pytest
from dustpy_snapshot import RATES, snapshot  # noqa: F401 (fixture)

import dustmap
from dustmap.io.batch import BatchInputError
from dustmap.io.collisions import open_collisions, weighted_chunks
from dustmap.maps.census import Census

P_BREAKUP = 1e-4  # Table 2's P_frag of B1


def census_of(source, **kw):
    inp = open_collisions(source, **kw)
    cen = Census()
    for _, c, w in weighted_chunks(inp):
        cen.add(c, w)
    return inp, cen


def test_snapshot_census_by_collision_rate(snapshot):
    inp, cen = census_of(snapshot, radius_au=1.0)
    s = cen.shares()
    total = sum(RATES.values())
    assert cen.collisions == 6 and cen.total == pytest.approx(total, rel=1e-12)
    s1, b1, s4, f1 = (RATES[(0, 0)] + RATES[(0, 1)]), RATES[(1, 1)], RATES[(0, 2)] + RATES[(1, 2)], RATES[(2, 2)]
    want = {"S1": s1, "B1": b1, "S4": s4, "F1": f1}
    assert s["outcomes"] == pytest.approx({k: want.get(k, 0.0) / total for k in dustmap.LABELS}, rel=1e-12, abs=0)
    # (0, 1) is a factor 10 = r_m apart, up to round-off: similar-sized on a snapshot's grid (D24)
    assert s["types"]["cc"] == pytest.approx((s1 + b1 + f1) / total, rel=1e-12)
    assert s["types"]["cC"] == pytest.approx(s4 / total, rel=1e-12)
    # growth: B1 is yellow except its breakup part, red (the target breaks: equal phi, D10)
    assert s["growth"]["green"] == pytest.approx((s1 + s4) / total, rel=1e-12)
    assert s["growth"]["yellow"] == pytest.approx(b1 * (1 - P_BREAKUP) / total, rel=1e-12)
    assert s["growth"]["red"] == pytest.approx((f1 + b1 * P_BREAKUP) / total, rel=1e-12)
    assert s["types_outcomes"]["cc"] == pytest.approx({"S1": s1 / total, "B1": b1 / total, "F1": f1 / total})
    assert inp.r_m == pytest.approx(10 * (1 + 1e-9))


def test_snapshot_census_mass_weighted(snapshot):
    _, cen = census_of(snapshot, radius_au=1.0, mass_weighted=True)
    w = {(0, 0): 100.0, (0, 1): 1.0, (1, 1): 0.1, (0, 2): 1e-3, (1, 2): 1e-4, (2, 2): 1e-5}  # rate x m_p
    total = sum(w.values())
    assert cen.total == pytest.approx(total, rel=1e-12)
    assert cen.shares()["outcomes"]["S1"] == pytest.approx(101.0 / total, rel=1e-12)
    assert cen.shares()["outcomes"]["B1"] == pytest.approx(0.1 / total, rel=1e-12)


def test_dustpys_own_channels(snapshot):
    inp, cen = census_of(snapshot, radius_au=1.0)
    c = inp.cell
    cen.add_channels(c.rate, c.p_stick, c.p_frag)
    assert cen.shares()["dustpy"] == pytest.approx({"stick": 0.25, "frag": 0.125, "bounce": 0.625}, rel=1e-12)


def test_table_with_and_without_weights(tmp_path):
    rows = "1e-6,1e-6,1e-3,0.64,0.64\n1e-5,1e-5,50,0.64,0.64\n1e-3,1e-3,1e3,0.64,0.64\n"
    plain = tmp_path / "c.csv"
    plain.write_text("m1,m2,v,phi1,phi2\n" + rows)
    _, cen = census_of(str(plain))
    assert cen.total == 3 and cen.shares()["outcomes"]["B1"] == pytest.approx(1 / 3, rel=1e-12)
    weighted = tmp_path / "w.csv"
    weighted.write_text("m1,m2,v,phi1,phi2,weight\n" + "".join(r + f",{w}\n" for r, w in zip(rows.split(), (1, 2, 7))))
    _, cen = census_of(str(weighted))
    assert cen.total == 10 and cen.shares()["outcomes"]["F1"] == pytest.approx(0.7, rel=1e-12)
    _, cen = census_of(str(weighted), mass_weighted=True)
    assert cen.total == pytest.approx(1e-6 + 2e-5 + 7e-3, rel=1e-12)
    npz = tmp_path / "w.npz"
    a = np.loadtxt(weighted, delimiter=",", skiprows=1)
    np.savez(npz, m1=a[:, 0], m2=a[:, 1], v=a[:, 2], phi1=a[:, 3], phi2=a[:, 4], weight=a[:, 5])
    _, cen = census_of(str(npz))
    assert cen.total == 10 and cen.shares()["outcomes"]["F1"] == pytest.approx(0.7, rel=1e-12)


def test_bad_weights_and_radius(tmp_path, snapshot):
    bad = tmp_path / "b.csv"
    bad.write_text("m1,m2,v,phi1,phi2,weight\n1,1,1,0.5,0.5,1\n1,1,1,0.5,0.5,-2\n")
    with pytest.raises(BatchInputError, match=r"row 2 \(line 3\): weight must be finite and >= 0, got -2"):
        census_of(str(bad))
    with pytest.raises(BatchInputError, match="--radius is for DustPy snapshots"):
        open_collisions(str(bad), radius_au=1.0)
    with pytest.raises(BatchInputError, match="needs a radius"):
        open_collisions(snapshot)


def test_nothing_to_share():
    with pytest.raises(ValueError, match="no collisions with a weight > 0"):
        Census().shares()
    cen = Census()
    c = dustmap.classify([1e-3], [1e-3], [1.0], [0.3], [0.3])
    with pytest.raises(ValueError, match="2 weights for 1 collisions"):
        cen.add(c, [1.0, 2.0])


def test_probabilistic_outcomes_split_their_weight():
    # pP S2 (P = 2/3) / B2: the weight splits 2/3 : 1/3, growth green : red
    cen = Census()
    cen.add(dustmap.classify([1e-3], [1.0], [30.0], [0.15], [0.15]), [3.0])
    s = cen.shares()
    assert s["outcomes"]["S2"] == pytest.approx(2 / 3) and s["outcomes"]["B2"] == pytest.approx(1 / 3)
    assert s["growth"] == pytest.approx({"green": 2 / 3, "yellow": 0.0, "red": 1 / 3})

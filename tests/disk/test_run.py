"""A short real DustPy run with dustmap's updaters (skipped where DustPy is not installed; CI installs it).

The box of ``dustpy_box`` (one cell at 1 AU, no transport, 1e-12 .. 1e2 g) is
run for 1000 yr three times: DustPy's own model (v_frag = 1 m/s, fill = 1),
dustmap with compact aggregates (fill 0.64) and with porous ones (fill 0.15,
Table 2's epsilon = 0.05).  What the model predicts, and is asserted:

* compact: a bouncing barrier.  Hit-and-stick (S1) grows the grains until
  equal-mass pairs bounce (B1) at ~1e-6 g (a ~ 60 um); nothing grows further
  and nothing fragments -- four orders of magnitude below DustPy's default in
  mass;
* porous: a bouncing barrier too, but much later.  Porous aggregates stick
  (S1, S2 of pp and pP) up to ~0.03 g (a ~ 3 mm), where equal-mass pairs
  enter pp's B1 wedge just below the F1 threshold (1 m/s); the bulk then
  bounces -- heavier than DustPy's fragmentation-limited default, not
  lighter -- while a sweep-up tail (S2/S3 of pP) reaches the grid's end
  (docs/dustpy.md, "The worked example");
* mass is conserved to round-off (the box holds its dust; DustPy's own
  matrices are exact to its tolerance 1e-13).
"""

from __future__ import annotations

import numpy as np
import pytest

from optional import needs

needs("dustpy")

import json  # noqa: E402

from click.testing import CliRunner  # noqa: E402
from dustpy_box import box_mass, make_box  # noqa: E402

import dustmap  # noqa: E402
import dustmap.dustpy as dd  # noqa: E402
from dustmap.cli import main  # noqa: E402
from dustmap.maps.census import Census  # noqa: E402

STOPS_YR = (10.0, 100.0, 300.0, 1000.0)


def quantile_mass(m, sigma, q):
    """Mass of the bin in which the cumulative mass fraction passes ``q``."""
    cum = np.cumsum(sigma) / sigma.sum()
    return float(m[min(int(np.searchsorted(cum, q)), m.size - 1)])


def run(fill):
    from dustpy import constants as c

    sim, coupling = make_box(fill)
    m0 = box_mass(sim)
    m = np.asarray(sim.grid.m)
    out = {"sim": sim, "coupling": coupling, "m0": m0, "m50": [], "m99": []}
    for t in STOPS_YR:
        sim.t.snapshots = [t * c.year]
        sim.run()
        s = np.asarray(sim.dust.Sigma[1])
        out["m50"].append(quantile_mass(m, s, 0.5))
        out["m99"].append(quantile_mass(m, s, 0.99))
    out["mass_error"] = abs(box_mass(sim) - m0) / m0
    out["top3"] = float(np.asarray(sim.dust.Sigma[1, -3:]).sum() / np.asarray(sim.dust.Sigma[1]).sum())
    return out


@pytest.fixture(scope="module")
def runs():
    return {"default": run(None), "compact": run(0.64), "porous": run(0.15)}


def rate_share(sim, labels):
    """Share of the cell's collision rate (kernel n_j n_i) whose outcome is one of ``labels``."""
    m = np.asarray(sim.grid.m)
    n = np.asarray(sim.dust.Sigma[1]) / m
    j, i = np.triu_indices(m.size)
    rate = np.asarray(sim.dust.kernel[1])[j, i] * n[j] * n[i]
    go = rate > 0
    fill = np.asarray(sim.dust.fill[1])
    census = Census()
    census.add(dustmap.classify(m[j][go], m[i][go], np.asarray(sim.dust.v.rel.tot[1])[j, i][go], fill[j][go],
                                fill[i][go]), rate[go])
    return sum(census.shares()["outcomes"][k] for k in labels)


def test_the_updaters_are_dustmaps(runs):
    for name in ("compact", "porous"):
        sim, coupling = runs[name]["sim"], runs[name]["coupling"]
        assert dd.installed(sim) is coupling
        assert coupling.stats.calls > 100 and coupling.stats.preparations == 1
        ps, pf = dd.probabilities(sim)
        assert np.array_equal(ps, np.asarray(sim.dust.p.stick)) and np.array_equal(pf, np.asarray(sim.dust.p.frag))
        assert not ps[[0, -1]].any() and not pf[[0, -1]].any()


def test_the_rest_bounces(runs):
    """DustPy's coagulation sees kernel * p.stick and kernel * p.frag only: p = 0 changes nothing."""
    from dustpy import std

    sim = runs["compact"]["sim"]
    keep = np.array(sim.dust.p.stick), np.array(sim.dust.p.frag)
    try:
        sim.dust.p.stick[...] = 0.0
        sim.dust.p.frag[...] = 0.0
        assert not np.asarray(std.dust.S_coag(sim)).any()
    finally:
        sim.dust.p.stick[...], sim.dust.p.frag[...] = keep


def test_mass_is_conserved(runs):
    from dustpy import std

    for name in ("compact", "porous"):
        sim = runs[name]["sim"]
        assert runs[name]["mass_error"] < 1e-12  # measured ~1e-15
        S = np.asarray(std.dust.S_coag(sim))[1]
        assert abs(S.sum()) <= 1e-13 * np.abs(S).sum()  # DustPy's tolerance, with dustmap's p
    assert runs["default"]["mass_error"] < 1e-6  # DustPy's own model: ~2e-8 (its floor)


def test_compact_bouncing_barrier(runs):
    d, c = runs["default"], runs["compact"]
    assert 3e-7 < c["m50"][-1] < 3e-6 and c["m99"][-1] < 1e-5  # ~1e-6 g: a = 57 um at phi = 0.64
    assert c["m50"][-2:] == [c["m50"][-1]] * 2 and c["m99"][-2:] == [c["m99"][-1]] * 2  # stalled
    assert c["m99"][-1] < 1e-3 * d["m99"][-1]
    assert c["top3"] < 1e-12
    assert rate_share(c["sim"], ["B1"]) > 0.9  # the barrier: most collisions bounce
    assert rate_share(c["sim"], ["F1", "F2"]) < 1e-6  # and nothing fragments


def test_porous_grows_past_the_default(runs):
    d, p = runs["default"], runs["porous"]
    assert 1e-2 < p["m50"][-1] < 0.1 and p["m50"][-1] > 30 * d["m50"][-1]
    assert p["m50"][-2:] == [p["m50"][-1]] * 2  # the bulk is stalled, below the F1 threshold
    assert p["m99"][-1] < 1.0
    assert 1e-7 < p["top3"] < 1e-3  # the sweep-up tail reaches the grid's end (100 g) and piles up there
    assert rate_share(p["sim"], ["B1"]) > 0.9  # the bulk bounces (pp's B1 wedge)


@pytest.fixture(scope="module")
def snapshots(runs, tmp_path_factory):
    """The final state of each dustmap run, written by DustPy's own HDF5 writer."""
    from dustpy import hdf5writer

    out = {}
    for name in ("compact", "porous"):
        folder = tmp_path_factory.mktemp(name)
        w = hdf5writer()
        w.verbosity, w.dumping, w.datadir = 0, False, str(folder)
        path = folder / "data0001.hdf5"
        w.write(runs[name]["sim"], 1, True, filename=str(path))
        out[name] = path
    return out


@pytest.mark.parametrize("name", ["compact", "porous"])
def test_census_of_a_dustpy_snapshot(snapshots, name):
    r = CliRunner().invoke(main, ["census", str(snapshots[name]), "--radius", "1", "--mass-weighted", "--format", "json"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.output)
    assert doc["input"]["cell"] == 1 and doc["input"]["t_yr"] == pytest.approx(1000.0)
    assert doc["outcomes"]["B1"] > 0.99  # "at 1 AU more than 99 % of the mass-weighted collision rate is B1"
    assert doc["growth"]["yellow"] > 0.99
    assert doc["dustpy"]["bounce"] == pytest.approx(doc["outcomes"]["B1"], abs=1e-3)  # B1 is DustPy's bounce

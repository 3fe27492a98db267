"""dustmap.dustpy on plain arrays and on a stand-in simulation (no DustPy needed).

Mirroring, the active pairs, bad velocities, the model's mass domain, the
pairs prepared once and again when the filling factors change, the
boundary cells of a simulation, DustPy's erosion pairs and excavated mass,
configure/install.
"""

from __future__ import annotations

import pickle
import sys
import warnings
from types import SimpleNamespace

import numpy as np
import pytest

import dustmap
import dustmap.dustpy as dd
from dustmap.dustpy import Coupling, CouplingWarning, probabilities


def grid(nm=29, lo=-12.0, hi=2.0):
    return np.logspace(lo, hi, nm)


def velocities(nr, nm, seed=1):
    rng = np.random.default_rng(seed)
    v = np.exp(rng.uniform(np.log(1e-2), np.log(3e3), (nr, nm, nm)))
    return 0.5 * (v + v.transpose(0, 2, 1))


def test_mirrored_from_the_upper_triangle_and_bounded():
    m = grid()
    fill = np.array([np.full(m.size, 0.15), np.full(m.size, 0.64)])
    v = velocities(2, m.size)
    lower = np.tril_indices(m.size, -1)
    v[:, lower[0], lower[1]] = np.nan  # never read
    ps, pf = probabilities(m, fill, v)
    assert np.array_equal(ps, ps.transpose(0, 2, 1)) and np.array_equal(pf, pf.transpose(0, 2, 1))
    assert ps.min() >= 0 and pf.min() >= 0 and (ps + pf).max() <= 1 + 1e-15
    # the upper triangle equals the single-collision classification of each pair
    j, i = 3, 20
    one = probabilities(m[[j, i]], fill[:, [j, i]], v[:, [j, i]][:, :, [j, i]])
    assert ps[1, j, i] == one[0][1, 0, 1] and pf[1, j, i] == one[1][1, 0, 1]


def test_inactive_pairs_get_zero_and_are_not_read():
    m = grid()
    fill = np.full((1, m.size), 0.15)
    v = velocities(1, m.size)
    active = np.zeros(v.shape, dtype=bool)
    active[0, 2, 5] = True
    v[0, 7, 9] = np.nan  # inactive: fine
    ps, pf = probabilities(m, fill, v, active=active)
    nz = np.argwhere((ps + pf) > 0)
    assert {tuple(x) for x in nz} <= {(0, 2, 5), (0, 5, 2)}


@pytest.mark.parametrize("bad", [np.nan, -1.0, np.inf])
def test_bad_velocity_of_a_colliding_pair_is_refused(bad):
    m = grid()
    v = velocities(1, m.size)
    v[0, 3, 8] = bad
    with pytest.raises(ValueError, match=r"colliding pair \(j, i\) = \(3, 8\) in cell 0") as info:
        probabilities(m, np.full((1, m.size), 0.15), v)
    assert str(info.value).startswith(f"relative velocity {float(bad)} cm/s")  # a plain number (was "np.float64(nan)")


def test_zero_velocity_is_the_hit_and_stick_limit():
    m = grid()
    v = velocities(1, m.size)
    v[0, 3, 8] = 0.0
    ps, pf = probabilities(m, np.full((1, m.size), 0.64), v)
    assert ps[0, 3, 8] == 1.0 and pf[0, 3, 8] == 0.0


def test_masses_beyond_the_domain_warn_once_or_are_refused():
    m = grid(36, -12, 5)  # DustPy's default grid ends at 1e5 g
    fill = np.full((1, m.size), 0.15)
    v = velocities(1, m.size)
    c = Coupling(m)
    with pytest.warns(CouplingWarning, match=r"outside the model's domain 1e-12 \.\. 100 g \(up to 1e\+05 g\)"):
        c(fill, v)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c(fill, v)  # once per Coupling
        Coupling(m, domain="ignore")(fill, v)
        active = np.zeros(v.shape, dtype=bool)
        active[0, :5, :5] = True
        Coupling(m)(fill, v, active)  # the heavy bins do not collide: nothing to say
    heavy = np.flatnonzero(m > 1e2)  # bins 29 .. 35; pairs (j <= i) with i heavy: 30 + ... + 36
    assert heavy.tolist() == list(range(29, 36)) and c.stats.outside_mass == sum(range(30, 37)) == 231
    with pytest.raises(ValueError, match="domain='refuse'"):
        Coupling(m, domain="refuse")(fill, v)


def test_prepared_once_and_again_when_the_filling_factors_change():
    m = grid()
    fill = np.full((2, m.size), 0.15)
    c = Coupling(m)
    for seed in (1, 2, 3):
        v = velocities(2, m.size, seed)
        got = c(fill, v)
        want = probabilities(m, fill, v)
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
    assert c.stats.preparations == 1 and c.stats.calls == 3
    fill2 = fill.copy()
    fill2[1, 10:] = 0.64
    got = c(fill2, v)
    want = probabilities(m, fill2, v)
    assert c.stats.preparations == 2
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])


def test_prepared_pairs_equal_classify():
    m = grid()
    fill = np.full((1, m.size), 0.3)
    v = velocities(1, m.size, 7)
    a = Coupling(m, prepared=True)(fill, v)
    b = Coupling(m, prepared=False)(fill, v)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_pickles_without_its_prepared_pairs():
    m = grid()
    fill = np.full((1, m.size), 0.15)
    v = velocities(1, m.size)
    c = Coupling(m)
    want = c(fill, v)
    c2 = pickle.loads(pickle.dumps(c))
    assert c2._pairs is None and c2.stats.calls == 1
    got = c2(fill, v)
    assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])


def test_shapes_are_checked():
    m = grid()
    with pytest.raises(ValueError, match="fill must have shape"):
        probabilities(m, np.full((m.size,), 0.15), velocities(1, m.size))
    with pytest.raises(ValueError, match="vrel must have shape"):
        probabilities(m, np.full((2, m.size), 0.15), velocities(1, m.size))
    with pytest.raises(TypeError, match="needs the filling factors"):
        probabilities(m)


# ---------------------------------------------------------------------------
# a stand-in for a DustPy simulation: the attributes dustmap.dustpy reads and writes
# ---------------------------------------------------------------------------
class Field(np.ndarray):
    updater = None


def field(x):
    return np.array(x, dtype=float).view(Field)


def fake_sim(nr=4, nm=29, fill=0.15, erosion_ratio=10.0, initialized=True):
    m = grid(nm)
    j, i = np.indices((nm, nm))
    lf = np.where(m[i] > erosion_ratio * (1 + 1e-9) * m[j], j, i)
    v = velocities(nr, nm)
    v[-1] = np.nan  # DustPy's outer boundary cell may hold NaN
    kernel = np.where(j <= i, 1.0, 0.0) * np.ones((nr, 1, 1))
    kernel[[0, -1]] = 0.0
    A = np.where(lf == j, 2.0 * m[j], m[i] + m[j])  # (1 + X) m_j on erosion pairs, X = 1
    dust = SimpleNamespace(
        fill=field(np.full((nr, nm), fill)),
        rhos=field(np.full((nr, nm), 2.0)),
        v=SimpleNamespace(rel=SimpleNamespace(tot=field(v))),
        kernel=field(kernel),
        coagulation=SimpleNamespace(lf_ind=lf if initialized else None, A=A),
        p=SimpleNamespace(frag=field(np.zeros((nr, nm, nm))) if initialized else None,
                          stick=field(np.zeros((nr, nm, nm))) if initialized else None, updater=["frag", "stick"]),
        updateorder=["delta", "rhos", "fill", "a", "v", "kernel", "p", "S"],
    )
    ini = SimpleNamespace(dust=SimpleNamespace(rhoMonomer=1.67, erosionMassRatio=erosion_ratio, excavatedMass=1.0,
                                               fragmentDistribution=-11 / 6))

    def update():
        dust.p.updater(sim)

    sim = SimpleNamespace(grid=SimpleNamespace(m=field(m), Nr=nr), dust=dust, ini=ini, update=update)
    return sim


def test_simulation_boundary_cells_are_zero_and_interior_as_arrays():
    sim = fake_sim()
    ps, pf = probabilities(sim)
    assert not ps[[0, -1]].any() and not pf[[0, -1]].any()
    inner = slice(1, 3)
    want = probabilities(np.asarray(sim.grid.m), sim.dust.fill[inner], sim.dust.v.rel.tot[inner],
                         active=np.asarray(sim.dust.kernel)[inner] > 0)
    assert np.array_equal(ps[inner], want[0]) and np.array_equal(pf[inner], want[1])
    assert dd.excavated_mass(sim) == pytest.approx(1.0)
    assert dd.erosion_pairs(sim)[0, 3] and not dd.erosion_pairs(sim)[0, 2]  # 2 bins/decade: a ratio of 10 is full


def test_a_bad_velocity_names_the_simulation_cell():
    sim = fake_sim()
    sim.dust.v.rel.tot[2, 3, 8] = np.nan  # interior cell 2
    with pytest.raises(ValueError, match=r"\(j, i\) = \(3, 8\) in cell 2 must be finite"):
        probabilities(sim)


def test_configure_and_install():
    sim = fake_sim(initialized=False)
    dd.configure(sim)
    assert (sim.ini.dust.rhoMonomer, sim.ini.dust.erosionMassRatio) == (2.0, 10.0)
    assert sim.ini.dust.fragmentDistribution == pytest.approx((-1.4 - 2) / 3)
    sim = fake_sim()
    with pytest.raises(RuntimeError, match="before sim.initialize"):
        dd.configure(sim)
    coupling = dd.install(sim)
    assert isinstance(sim.dust.p.updater, dd.SimulationUpdater) and dd.installed(sim) is coupling
    assert dd.installed(fake_sim()) is None
    assert sim.dust.p.frag.updater is None and sim.dust.p.stick.updater is None
    want = probabilities(sim)
    assert np.array_equal(np.asarray(sim.dust.p.stick), want[0]) and np.array_equal(np.asarray(sim.dust.p.frag), want[1])
    assert coupling.stats.calls == 1 and coupling.excavated_mass == pytest.approx(1.0)


def test_install_checks_the_simulation():
    with pytest.raises(RuntimeError, match="not initialized"):
        dd.install(fake_sim(initialized=False))
    sim = fake_sim()
    sim.dust.updateorder = ["p", "kernel"]
    with pytest.raises(RuntimeError, match="'kernel' before 'p'"):
        dd.install(sim)
    dd.install(sim, active_only=False)
    sim = fake_sim()
    sim.dust.rhos[...] = 1.67
    with pytest.warns(CouplingWarning, match="radii differ"):
        dd.install(sim)
    sim = fake_sim(erosion_ratio=5.0)
    with pytest.warns(CouplingWarning, match=r"erosionMassRatio = 5\) differs from dustmap's .* for 27 bin pairs"):
        dd.install(sim)
    with pytest.raises(TypeError, match="reads fill"):
        probabilities(sim, sim.dust.fill)


def test_default_params_are_guettler2010():
    m = grid()
    assert Coupling(m).params.identity() == dustmap.load_params().identity()

"""dustmap.draw: one outcome branch per collision, drawn with its probability (Monte Carlo codes)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import dustmap
from dustmap.model.draw import BRANCHES, branch_probabilities

L = dustmap.LABELS
G = dustmap.GROWTH

#: pP, S2 with P_stick = 2/3, else B2 (Eq. P_stick)
PP_S2_B2 = (1e-3, 5e-2, 50.0, 0.15, 0.15)
#: cC, B1 with the P_frag = 1e-4 breakup of the target (D10)
CC_B1 = (1e-3, 0.1, 10.0, 0.7, 0.7)
#: pC, S2 0.5 or B1 0.5 (of which P_frag breaks the projectile)
PC_S2_B1 = (2e-4, 1e-6, 50.0, 0.6, 0.1)


def _one(args, u):
    return dustmap.draw(dustmap.outcome(*args), u)


def test_pp_s2_or_b2_hand_checked():
    o = dustmap.outcome(*PP_S2_B2)
    assert [e["label"] for e in o.classification.outcomes()] == ["S2", "B2"]
    p_stick = float(o.classification.p_label)
    assert p_stick == pytest.approx(2 / 3, rel=1e-15)
    d = dustmap.draw(o, 0.0)
    assert L[int(d.label)] == "S2" and d.branch == 0 and not d.breakup and G[int(d.growth)] == "green"
    assert d.probability == p_stick and d.products is o.primary
    assert L[int(dustmap.draw(o, math.nextafter(p_stick, 0)).label)] == "S2"
    d = dustmap.draw(o, p_stick)  # the boundary belongs to the next branch
    assert L[int(d.label)] == "B2" and d.branch == 2 and d.products is o.alternative
    assert d.probability == 1.0 - p_stick and G[int(d.growth)] == "red"
    assert L[int(dustmap.draw(o, math.nextafter(1.0, 0)).label)] == "B2"
    # B2: the projectile keeps its mass minus the transferred part; mass is conserved
    assert float(d.products.total_mass) == pytest.approx(1e-3 + 5e-2, rel=1e-15)


def test_b1_breakup_of_the_target():
    o = dustmap.outcome(*CC_B1)
    c = o.classification
    assert L[int(c.label)] == "B1" and int(c.alt_label) == -1 and bool(c.breakup_is_target)
    pf = c.p_frag
    assert pf == 1e-4
    d = dustmap.draw(o, 0.5)
    assert L[int(d.label)] == "B1" and not d.breakup and d.probability == 1.0 - pf and d.products is o.primary
    d = dustmap.draw(o, 1.0 - pf / 2)
    assert L[int(d.label)] == "B1" and d.breakup and d.branch == 1 and d.probability == pf
    assert G[int(d.growth)] == "red" and d.products is o.breakup  # the target breaks: it loses mass
    assert float(d.products.target_mass_change) < 0
    # the last positive branch takes the rounding gap: never the (absent) alternative
    d = dustmap.draw(o, math.nextafter(1.0, 0))
    assert d.branch == 1


def test_b1_as_the_alternative_with_its_breakup():
    o = dustmap.outcome(*PC_S2_B1)
    c = o.classification
    assert L[int(c.label)] == "S2" and L[int(c.alt_label)] == "B1" and not bool(c.breakup_is_target)
    probs = branch_probabilities(c)
    assert probs.tolist() == [0.5, 0.0, 0.5 * (1 - 1e-4), 0.5 * 1e-4]
    assert [e["probability"] for e in c.outcomes()] == [0.5, 0.5 * (1 - 1e-4), 0.5 * 1e-4]
    assert L[int(dustmap.draw(o, 0.25).label)] == "S2"
    d = dustmap.draw(o, 0.75)
    assert L[int(d.label)] == "B1" and d.branch == 2 and not d.breakup and d.products is o.alternative
    d = dustmap.draw(o, 1 - 1e-5)
    assert L[int(d.label)] == "B1" and d.branch == 3 and d.breakup and G[int(d.growth)] == "yellow"
    assert d.products is o.breakup


def _sample(n, seed=3):
    rng = np.random.default_rng(seed)
    lm1, lm2 = rng.uniform(-12, 2, n), rng.uniform(-12, 2, n)
    return 10**lm1, 10**lm2, 10 ** rng.uniform(-4, 4, n), rng.uniform(0.01, 1, n), rng.uniform(0.01, 1, n)


def test_arrays_agree_with_single_collisions_and_with_outcomes():
    s = _sample(400)
    o = dustmap.outcome(*s)
    rng = np.random.default_rng(5)
    u = rng.random(400)
    cum = np.cumsum(branch_probabilities(o.classification), axis=-1)[:, :3]
    edge = np.flatnonzero((cum < 1).any(axis=1))  # collisions with more than one branch
    assert edge.size > 20
    u[edge] = np.where(cum[edge, 0] < 1, cum[edge, 0], cum[edge, 2])  # exactly on a boundary
    u[:10] = math.nextafter(1.0, 0)
    u[10:20] = 0.0
    d = dustmap.draw(o, u)
    assert d.label.shape == (400,) and d.products.mass.shape == (400, 3)
    for i in range(400):
        one = _one([float(x[i]) for x in s], float(u[i]))
        for name in ("label", "breakup", "growth", "probability", "branch"):
            assert getattr(one, name) == getattr(d, name)[i], (i, name)
            assert np.ndim(getattr(one, name)) == 0
        for name in ("mass", "phi", "frag_mass", "frag_largest", "frag_phi", "mass_transferred", "mass_eroded",
                     "target_mass_change"):
            np.testing.assert_array_equal(getattr(one.products, name), getattr(d.products, name)[i], err_msg=f"{i} {name}")
        listed = dustmap.outcome(*[float(x[i]) for x in s]).classification.outcomes()
        drawn = (L[int(one.label)], "breakup" if one.breakup else None, float(one.probability), G[int(one.growth)])
        assert drawn in [(e["label"], e["variant"], e["probability"], e["growth"]) for e in listed], i


def test_frequencies_follow_the_probabilities():
    n = 200_000
    o = dustmap.outcome(*[np.full(n, x) for x in PC_S2_B1])
    d = dustmap.draw(o, np.random.default_rng(11))
    counts = np.bincount(d.branch, minlength=4)
    p = branch_probabilities(o.classification)[0]
    for k in range(4):
        sigma = math.sqrt(n * p[k] * (1 - p[k])) or 1.0
        assert abs(counts[k] - n * p[k]) < 5 * sigma, (BRANCHES[k], counts[k], n * p[k])
    assert counts[1] == 0 and counts[3] > 0  # a 5e-5 branch is drawn, a 0 one never


def test_generator_is_deterministic_and_shapes_are_kept():
    s = [x.reshape(4, 5) for x in _sample(20)]
    o = dustmap.outcome(*s)
    a, b = dustmap.draw(o, np.random.default_rng(1)), dustmap.draw(o, np.random.default_rng(1))
    assert a.label.shape == (4, 5) and a.products.mass.shape == (4, 5, 3) and a.products.frag_mass.shape == (4, 5)
    for name in ("label", "branch", "probability"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(dustmap.draw(o, 0.3).label, dustmap.draw(o, np.full((4, 5), 0.3)).label)


@pytest.mark.parametrize("u", [1.0, -0.1, float("nan"), float("inf"), [0.5, 2.0]])
def test_bad_uniforms_are_refused(u):
    o = dustmap.outcome(*_sample(2))
    with pytest.raises(ValueError, match=r"draw: u must be uniform numbers in \[0, 1\)"):
        dustmap.draw(o, u)
    with pytest.raises(ValueError, match=r"draw: u must be"):
        _one(PP_S2_B2, np.atleast_1d(u)[-1])


def test_u_of_the_wrong_shape_is_refused():
    o = dustmap.outcome(*_sample(3))
    with pytest.raises(ValueError, match=r"does not broadcast"):
        dustmap.draw(o, [0.1, 0.2])


@settings(max_examples=300, deadline=None)
@given(
    lm1=st.floats(-12, 2), lm2=st.floats(-12, 2), lv=st.floats(-4, 4),
    phi1=st.floats(0.01, 1.0), phi2=st.floats(0.01, 1.0), u=st.floats(0.0, 1.0, exclude_max=True),
)
def test_drawn_products_are_physical(lm1, lm2, lv, phi1, phi2, u):
    m1, m2 = 10.0**lm1, 10.0**lm2
    d = _one((m1, m2, 10.0**lv, phi1, phi2), u)
    pr = d.products
    assert 0 < d.probability <= 1
    assert float(pr.total_mass) == pytest.approx(m1 + m2, rel=1e-12)
    assert np.all((pr.phi > 0) & (pr.phi <= 1)) and 0 < float(pr.frag_phi) <= 1
    assert np.all(pr.mass >= 0) and float(pr.frag_mass) >= 0
    assert all(math.isfinite(float(x)) for x in (*pr.mass, *pr.phi, pr.frag_mass, pr.frag_largest, pr.target_mass_change))


def test_the_readme_example_runs():
    import re
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    block = next(b for b in re.findall(r"```python\n(.*?)```", readme, re.S) if "dustmap.draw" in b)
    ns = {}  # the block runs as it stands (its own imports)
    exec(block, ns)
    d = ns["d"]
    assert L[int(d.label)] in ("S2", "B2") and float(d.products.total_mass) == pytest.approx(1e-3 + 5e-2, rel=1e-15)
    p_stick = float(dustmap.classify(*PP_S2_B2).p_label)
    assert d.probability == (p_stick if L[int(d.label)] == "S2" else 1.0 - p_stick)


def test_a_classification_is_not_an_outcome():
    with pytest.raises(TypeError, match="draw: needs an Outcome"):
        dustmap.draw(dustmap.classify(*PP_S2_B2), 0.5)


def test_pairs_outcomes_draw_like_outcome():
    s = _sample(50)
    pairs = dustmap.Pairs(s[0], s[1], s[3], s[4])
    a, b = dustmap.draw(pairs.outcome(s[2]), 0.7), dustmap.draw(dustmap.outcome(*s), 0.7)
    for name in ("label", "branch", "probability", "growth"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(a.products.mass, b.products.mass)

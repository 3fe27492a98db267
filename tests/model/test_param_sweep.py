"""Every parameter at the ends of its accepted range computes the whole model (docs/model.md D23).

For every declared parameter (:data:`dustmap.model.parameters.PARAMETERS`, so a
new parameter is swept without touching this file) the sweep sets it to the
lowest and the highest value its range accepts, the others at their defaults,
and computes

* ``dustmap.outcome`` (which runs ``dustmap.classify``) over one batch that
  covers the whole supported input domain: all eight collision types, masses
  1e-30..1e30 g with mass ratios 1..1e60, v 1e-30..1e30 cm/s, phi 1e-30..1,
  points just either side of phi_c and r_m, and random points;
* ``dustmap.maps.compute_all`` at resolution 24, on the paper's axes and on
  the whole supported domain;

with numpy's overflow, division-by-zero and invalid-value conditions raised
as errors, and asserts: no NaN or inf, every type reached, probabilities in
[0, 1], mass conserved in every branch, 0 < phi <= 1, non-negative masses.
The default set (every parameter at its typical value) is one more case.

* An open range end is swept at the nearest float inside it
  (:func:`math.nextafter`); every float range must be finite.
* A choice is swept at every choice.
* A list parameter (the Exp 18 polygon) is swept at its default scaled in
  log so that it touches the lower and the upper end of its range, and at the
  valid polygons of :data:`POLYGONS`.
* An ordered pair (:data:`dustmap.model.parameters.ORDERED_PAIRS`) whose
  partner's default would violate the order moves the partner to the far end
  of its own range.

A few collisions at range ends also go through the CLI (``--set``), and a
value just outside a range is a one-line error naming the parameter and range.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap import LABELS, TYPES, classify, load_params, outcome
from dustmap.cli import main
from dustmap.maps import MapSettings, compute_all
from dustmap.model.classify import MASS_LIMITS, PHI_MIN, VELOCITY_LIMITS
from dustmap.model.parameters import ORDERED_PAIRS, PARAM_SPECS, PARAMETERS
from dustmap.model.params import ParameterError

DEFAULT = load_params()
#: Valid Exp 18 polygons other than the default, (velocities [cm/s], masses [g]).
POLYGONS = {
    "triangle": ((30.0, 300.0, 100.0), (1e-9, 1e-9, 1e-5)),
    # crossing edges: the even-odd rule still defines an island
    "bow_tie": ((10.0, 1000.0, 10.0, 1000.0), (1e-9, 1e-5, 1e-5, 1e-9)),
    # a horizontal edge and a vertex on the pC mass limit, as the default has
    "flat_top": ((50.0, 500.0, 500.0, 50.0), (1e-8, 1e-8, 1.6e-4, 1.6e-4)),
}


# --------------------------------------------------------------------------
# the sweep cases
# --------------------------------------------------------------------------
def range_ends(spec) -> tuple[float, float]:
    """Lowest and highest value the declared bounds accept (nearest float inside an open end)."""
    lo, hi, lo_inc, hi_inc = spec.bounds
    return (lo if lo_inc else math.nextafter(lo, hi)), (hi if hi_inc else math.nextafter(hi, lo))


def _with_partners(overrides: dict) -> dict:
    """Move the partner of an ordered pair to the far end of its range where the default would violate the order."""
    out = dict(overrides)
    for small, large in ORDERED_PAIRS:
        if small in overrides and not overrides[small] < getattr(DEFAULT, large):
            out[large] = range_ends(PARAM_SPECS[large])[1]
        if large in overrides and not getattr(DEFAULT, small) < overrides[large]:
            out[small] = range_ends(PARAM_SPECS[small])[0]
    return out


def _scaled_list(values, target: float, end: str, spec) -> tuple[float, ...]:
    """``values`` multiplied so that their minimum (``end="min"``) or maximum becomes ``target``."""
    lg = np.log10(np.asarray(values, dtype=float))
    k = int(np.argmin(lg)) if end == "min" else int(np.argmax(lg))
    out = 10.0 ** np.clip(lg + (math.log10(target) - lg[k]), *np.log10(range_ends(spec)))
    out[k] = target
    return tuple(float(x) for x in out)


def sweep_cases() -> list[tuple[str, dict]]:
    """(id, overrides) of every sweep case; the first is the default set."""
    cases = [("defaults", {})]
    for spec in PARAMETERS:
        if spec.kind == "choice":
            cases += [(f"{spec.name}={c}", {spec.name: c}) for c in spec.choices]
            continue
        lo, hi = range_ends(spec)
        if spec.kind == "float":
            cases += [(f"{spec.name}=min", _with_partners({spec.name: lo})), (f"{spec.name}=max", _with_partners({spec.name: hi}))]
        else:
            default = getattr(DEFAULT, spec.name)
            cases += [
                (f"{spec.name}=min", {spec.name: _scaled_list(default, lo, "min", spec)}),
                (f"{spec.name}=max", {spec.name: _scaled_list(default, hi, "max", spec)}),
            ]
    cases += [(f"exp18_polygon={k}", {"exp18_polygon_v": v, "exp18_polygon_m": m}) for k, (v, m) in POLYGONS.items()]
    return cases


CASES = sweep_cases()


# --------------------------------------------------------------------------
# the input batch and the checks
# --------------------------------------------------------------------------
def collision_batch(p, n_random: int = 20_000):
    """(m1, m2, v, phi1, phi2) over the whole supported domain, for the parameter set ``p``.

    A log grid (masses and v every 5 decades from 1e-30 to 1e30, mass ratios
    1 to 1e60 including r_m and just above it, phi from 1e-30 to 1 including
    phi_c and just below it) plus random collisions, log-uniform over the
    supported domain and over the paper's (1e-12..1e2 g, ratios to 1e8,
    1e-4..1e4 cm/s, phi uniform in 0.01..1).  Either body may come first.
    """
    mlo, mhi = MASS_LIMITS
    vlo, vhi = VELOCITY_LIMITS
    ratios = [1.0, 1.0 + 1e-9, 2.0, p.r_m, p.r_m * (1 + 1e-9), 1e3, 1e10, 1e30, 1e60]
    phis = np.unique([PHI_MIN, 1e-15, 1e-3, 0.15, math.nextafter(p.phi_c, 0.0), p.phi_c, 0.64, 1.0])
    grid = np.meshgrid(np.logspace(-30, 30, 13), ratios, np.logspace(-30, 30, 13), phis, phis, indexing="ij")
    mp, ratio, v, phi1, phi2 = (g.ravel() for g in grid)
    rng = np.random.default_rng(12)
    n = n_random
    r_mp = np.concatenate([10 ** rng.uniform(-30, 30, n), 10 ** rng.uniform(-12, 2, n)])
    r_ratio = np.concatenate([10 ** rng.uniform(0, 60, n), 10 ** rng.uniform(0, 8, n)])
    r_v = np.concatenate([10 ** rng.uniform(-30, 30, n), 10 ** rng.uniform(-4, 4, n)])
    r_phi = [np.concatenate([10 ** rng.uniform(-30, 0, n), rng.uniform(0.01, 1.0, n)]) for _ in range(2)]
    mp = np.clip(np.concatenate([mp, r_mp]), mlo, mhi)
    mt = np.minimum(mp * np.concatenate([ratio, r_ratio]), mhi)
    v = np.clip(np.concatenate([v, r_v]), vlo, vhi)
    phi1, phi2 = (np.clip(np.concatenate([a, b]), PHI_MIN, 1.0) for a, b in zip((phi1, phi2), r_phi))
    swap = rng.random(mp.size) < 0.5
    return np.where(swap, mt, mp), np.where(swap, mp, mt), v, phi1, phi2


def check_collisions(p) -> None:
    """outcome (and so classify) over :func:`collision_batch`: finite, valid and mass-conserving."""
    m1, m2, v, phi1, phi2 = collision_batch(p)
    with np.errstate(over="raise", divide="raise", invalid="raise"):
        o = outcome(m1, m2, v, phi1, phi2, p)
    c = o.classification
    # every type is reached; with r_m = 1 only equal masses are similar-sized, and then
    # the lower-phi body is the projectile (D16), so cp cannot occur
    types = set(TYPES) - ({"cp"} if p.r_m == 1.0 else set())
    assert {TYPES[k] for k in np.unique(c.ctype)} == types
    assert np.all((c.label >= 0) & (c.label < len(LABELS)))
    assert np.all(np.isfinite(c.p_label)) and np.all((c.p_label >= 0) & (c.p_label <= 1))
    total = m1 + m2
    present = {
        "primary": np.ones(total.shape, dtype=bool),
        "alternative": c.alt_label >= 0,
        "breakup": (c.label == LABELS.index("B1")) | (c.alt_label == LABELS.index("B1")),
    }
    for name, where in present.items():
        b = getattr(o, name)
        for field in ("mass", "phi", "frag_mass", "frag_largest", "frag_phi", "mass_transferred", "mass_eroded", "target_mass_change"):
            assert np.all(np.isfinite(getattr(b, field))), (name, field)
        np.testing.assert_allclose(b.total_mass[where], total[where], rtol=1e-12, atol=0, err_msg=name)
        assert np.all((b.phi > 0) & (b.phi <= 1)), name
        assert np.all((b.frag_phi > 0) & (b.frag_phi <= 1)), name
        for field in ("mass", "frag_mass", "frag_largest", "mass_transferred", "mass_eroded"):
            assert np.all(getattr(b, field) >= 0), (name, field)
        assert np.all(b.frag_largest <= b.frag_mass * (1 + 1e-15)), name


def map_settings(p, **kw) -> MapSettings:
    """Map settings valid for ``p``: held-fixed phi on the right side of phi_c, ratios of r_m (D2)."""
    return MapSettings(
        resolution=24,
        phi_porous=min(0.15, 0.5 * p.phi_c),
        phi_compact=max(0.64, p.phi_c),
        ratio_different=max(1e6, 10.0 * p.r_m),
        **kw,
    )


def check_maps(p) -> None:
    """compute_all on the paper's axes and on the whole supported domain: every pixel has a valid outcome."""
    full = map_settings(p)
    full = map_settings(p, m_range=(MASS_LIMITS[0], MASS_LIMITS[1] / full.ratio_different), v_range=VELOCITY_LIMITS)
    for s in (map_settings(p), full):
        with np.errstate(over="raise", divide="raise", invalid="raise"):
            maps = compute_all(p, s)
        assert sorted(maps) == sorted(TYPES)
        for name, pm in maps.items():
            assert pm.shape == (24, 24)
            assert np.all((pm.label >= 0) & (pm.label < len(LABELS))), name
            assert np.all((pm.alt >= -1) & (pm.alt < len(LABELS))), name
            assert np.all(np.isfinite(pm.p_label) & (pm.p_label > 0) & (pm.p_label <= 1)), name
            assert np.all((pm.growth >= 0) & (pm.growth <= 2)), name


# --------------------------------------------------------------------------
# the tests
# --------------------------------------------------------------------------
def test_every_parameter_is_swept_at_finite_range_ends():
    names = {k for _, ov in CASES for k in ov}
    assert names == set(PARAM_SPECS)
    for spec in PARAMETERS:
        if spec.kind != "choice":
            lo, hi = range_ends(spec)
            assert math.isfinite(lo) and math.isfinite(hi) and lo < hi, spec.name


def test_ordered_pairs_leave_every_range_end_reachable():
    # the smaller parameter's range ends below the larger's at both ends, so each end has a valid partner
    for small, large in ORDERED_PAIRS:
        (slo, shi), (llo, lhi) = range_ends(PARAM_SPECS[small]), range_ends(PARAM_SPECS[large])
        assert slo < llo and shi < lhi, (small, large)
        assert getattr(DEFAULT, small) < getattr(DEFAULT, large)


def _documented_ranges() -> dict[str, tuple]:
    """name -> bounds from the table of docs/model.md, "Accepted parameter ranges"."""
    text = (Path(__file__).resolve().parents[2] / "docs" / "model.md").read_text(encoding="utf-8")
    section = text.split("## 8. Accepted parameter ranges", 1)[1]
    out = {}
    for line in section.splitlines():
        row = re.match(r"\| (`\w+`(?:, `\w+`)*) \| ([\[(])(\S+), (\S+?)([\])])", line)
        if row:
            names, lb, lo, hi, rb = row.groups()
            for name in re.findall(r"`(\w+)`", names):
                out[name] = (float(lo), float(hi), lb == "[", rb == "]")
    return out


def test_documented_ranges_are_the_declared_ones():
    assert _documented_ranges() == {s.name: s.bounds for s in PARAMETERS if s.kind != "choice"}


@pytest.mark.parametrize("overrides", [ov for _, ov in CASES], ids=[i for i, _ in CASES])
def test_model_computes_at_range_ends(overrides):
    p = DEFAULT.replace(**overrides)
    for key, value in overrides.items():
        assert getattr(p, key) == value
    check_collisions(p)
    check_maps(p)


@pytest.mark.parametrize("seed", range(6))
def test_model_computes_with_every_parameter_at_a_range_end(seed):
    # interactions: every float parameter at once at a random end of its range
    # (ordered pairs sorted into order), and the polygon at one of its variants
    rng = np.random.default_rng(seed)
    ov = {s.name: range_ends(s)[rng.integers(2)] for s in PARAMETERS if s.kind == "float"}
    for small, large in ORDERED_PAIRS:
        if not ov[small] < ov[large]:
            ov[small], ov[large] = range_ends(PARAM_SPECS[small])[0], range_ends(PARAM_SPECS[large])[1]
    polygon = list(POLYGONS.values())[seed % len(POLYGONS)]
    ov["exp18_polygon_v"], ov["exp18_polygon_m"] = polygon
    p = DEFAULT.replace(**ov)
    check_collisions(p)
    check_maps(p)


def _outside(spec):
    """(end, value) pairs just outside each end of a range: the end itself if open, else the next float."""
    lo, hi, lo_inc, hi_inc = spec.bounds
    return [
        ("min", math.nextafter(lo, -math.inf) if lo_inc else lo),
        ("max", math.nextafter(hi, math.inf) if hi_inc else hi),
    ]


_RANGE_MESSAGE = re.compile(r"--set: parameter '(\w+)' must lie in ([\[(])(\S+), (\S+)([\])]), got (\S+)")


@pytest.mark.parametrize("spec", [s for s in PARAMETERS if s.kind != "choice"], ids=lambda s: s.name)
def test_value_just_outside_a_range_is_a_one_line_error(spec):
    default = getattr(DEFAULT, spec.name)
    for end, value in _outside(spec):
        bad = value if spec.kind == "float" else (value,) + tuple(default[1:])
        with pytest.raises(ParameterError) as exc:
            load_params(overrides={spec.name: bad})
        text = str(exc.value)
        match = _RANGE_MESSAGE.fullmatch(text)
        assert match, text
        name, lb, lo, hi, rb, _ = match.groups()
        assert name == spec.name
        assert (float(lo), float(hi)) == pytest.approx(spec.bounds[:2], rel=1e-5)
        assert (lb == "[", rb == "]") == spec.bounds[2:]


_LINE = {"exp18_polygon_v": [10.0, 100.0, 1000.0], "exp18_polygon_m": [1e-9, 1e-8, 1e-7]}
_FLAT = {"exp18_polygon_v": [10.0, 100.0, 1000.0], "exp18_polygon_m": [1e-8, 1e-8, 1e-8]}
_TRIANGLE = {"exp18_polygon_v": [10.0, 100.0, 1000.0], "exp18_polygon_m": [1e-9, 1e-8, 1e-6]}


@pytest.mark.parametrize(
    "bad, message, good",
    [
        ({"phi_1": 0.6}, "parameter 'phi_1' must be smaller than 'phi_2', got 0.6 >= 0.58", {"phi_1": 0.57}),
        ({"phi_2": 0.12}, "parameter 'phi_1' must be smaller than 'phi_2', got 0.12 >= 0.12", {"phi_2": 0.13}),
        (
            {"pP_s2_mass_max": 0.1},
            "parameter 'pP_s2_mass_max' must be smaller than 'pP_b2_mass_min', got 0.1 >= 0.1",
            {"pP_s2_mass_max": 0.099},
        ),
        ({"exp18_polygon_v": [1.0, 2.0, 3.0]}, "exp18_polygon_v and exp18_polygon_m must have the same length", _TRIANGLE),
        (_LINE, "has all vertices on one line", _TRIANGLE),
        (_FLAT, "has all vertices on one line", _TRIANGLE),
    ],
)
def test_cross_key_errors_are_one_line(bad, message, good):
    with pytest.raises(ParameterError) as exc:
        load_params(overrides=bad)
    assert message in str(exc.value) and "\n" not in str(exc.value)
    p = load_params(overrides=good)  # a valid neighbour is accepted
    assert {k: getattr(p, k) for k in good} == {k: tuple(v) if isinstance(v, list) else v for k, v in good.items()}


# --------------------------------------------------------------------------
# the command line at range ends
# --------------------------------------------------------------------------
def _cli(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def _numbers(tree):
    """Every number in a JSON tree."""
    if isinstance(tree, dict):
        return [x for v in tree.values() for x in _numbers(v)]
    if isinstance(tree, list):
        return [x for v in tree for x in _numbers(v)]
    return [tree] if isinstance(tree, (int, float)) and not isinstance(tree, bool) else []


CLI_COLLISIONS = [(1e-3, 1e-3, 10.0, 0.15, 0.15), (5.15e-8, 8.96e-7, 59.5, 0.3, 0.8), (2.6e-12, 3.8e-6, 3502.0, 0.64, 0.3)]
CLI_EXTREMES = [("epsilon", "min"), ("v_frag", "max"), ("nu_index", "min"), ("E_min", "max")]


@pytest.mark.parametrize("key, end", CLI_EXTREMES)
def test_cli_computes_at_range_ends(key, end, tmp_path):
    lo, hi = range_ends(PARAM_SPECS[key])
    value = lo if end == "min" else hi
    p = DEFAULT.replace(**{key: value})
    for args in CLI_COLLISIONS:
        lib = classify(*args, p).outcomes()
        for cmd in ("classify", "outcome"):
            r = _cli(cmd, *args, "--set", f"{key}={value!r}", "--format", "json")
            assert r.exit_code == 0, r.output
            d = json.loads(r.output)
            assert [(o["label"], o["probability"]) for o in d["outcomes"]] == [(o["label"], o["probability"]) for o in lib]
            assert all(math.isfinite(x) for x in _numbers(d))
    out = tmp_path / "map.png"
    r = _cli("map", "--all", "--set", f"{key}={value!r}", "--resolution", 24, "--dpi", 20, "-o", out)
    assert r.exit_code == 0, r.output
    assert out.stat().st_size > 0


def test_cli_value_just_outside_a_range_is_a_one_line_error():
    for cmd in (("classify", *CLI_COLLISIONS[0]), ("outcome", *CLI_COLLISIONS[0]), ("map", "--panel", "pp")):
        r = _cli(*cmd, "--set", "epsilon=0.000999")
        assert r.exit_code == 1
        assert r.output == "Error: --set: parameter 'epsilon' must lie in [0.001, 1], got 0.000999\n"
    r = _cli("classify", *CLI_COLLISIONS[0], "--set", "phi_2=0.1")
    assert r.exit_code == 1
    assert r.output.count("\n") == 1 and "parameter 'phi_1' must be smaller than 'phi_2', got 0.12 >= 0.1" in r.output


def test_fragment_phi_of_solid_bodies_is_one():
    # two solid bodies (phi = 1) of silicate density fragment (cc, F1): the fragments are solid, phi = 1
    # (the solid-volume mean was 1.0000000000000002 before the clip in products_f1 / products_f2)
    o = outcome(2e-3, 3e-3, 1000.0, 1.0, 1.0, DEFAULT.replace(rho0=3.0))
    assert o.classification.label_names.item() == "F1"
    assert o.primary.frag_phi <= 1.0

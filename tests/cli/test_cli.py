"""Tests of the command line: `dustmap classify`, `dustmap outcome` (CliRunner).

The CLI is a thin shell, so the reference for every number is the library
(`dustmap.classify` / `dustmap.outcome`); these tests check parsing, the JSON
contract, batch I/O and the one-line error messages.
"""

from __future__ import annotations

import json
import math
import zipfile
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from numpy.testing import assert_allclose

import dustmap
from dustmap import GROWTH, LABELS, TYPES, classify, load_params
from dustmap.io import batch as batchio
from dustmap.io.columns import CLASSIFY_COLUMNS, INPUT_COLUMNS, LEGENDS

COLUMNS = INPUT_COLUMNS + CLASSIFY_COLUMNS
from dustmap.cli import main
from dustmap.model.params import default_params_path

# One collision per (type, outcome) cell of the model, (m1, m2, v, phi1, phi2);
# together they produce every label S1-F3 and every collision type.
CASES = [
    (2.6, 507.0, 0.059, 0.64, 0.8),  # cC B1
    (3.96, 2.98e7, 3576.0, 0.8, 0.64),  # cC F2
    (1.02e-10, 5.4e-6, 0.61, 0.64, 0.8),  # cC S1
    (1.13e-9, 8.2e-5, 416.0, 0.8, 0.64),  # cC S4
    (180.7, 2.36e6, 0.136, 0.8, 0.15),  # cP B2
    (2.6e-12, 3.8e-6, 3502.0, 0.64, 0.3),  # cP F2
    (8.6e-9, 4.6e-3, 76.7, 0.8, 0.3),  # cP S3
    (0.447, 0.155, 0.163, 0.64, 0.8),  # cc B1
    (0.67, 1.57, 1346.0, 0.8, 0.8),  # cc F1
    (307.0, 1330.0, 10.9, 0.64, 0.15),  # cp B1
    (1.71e-5, 1.47e-5, 2664.0, 0.3, 0.8),  # cp F3
    (0.0744, 0.0297, 6.78, 0.15, 0.64),  # cp S2
    (169.7, 1.2e7, 6.55, 0.3, 0.64),  # pC B1
    (5.15e-8, 8.96e-7, 59.5, 0.3, 0.8),  # pC S2 / B1 (Exp 18 polygon)
    (514.0, 2.46e6, 229.0, 0.3, 0.64),  # pC S4
    (1e-3, 1.0, 200.0, 0.15, 0.64),  # pC S4
    (0.2, 481.0, 0.0177, 0.15, 0.3),  # pP B2
    (8.8e-8, 0.065, 743.6, 0.15, 0.3),  # pP F2
    (4.76e-5, 0.214, 43.5, 0.15, 0.15),  # pP S2
    (1.18e-4, 3.84, 0.52, 0.3, 0.3),  # pP S2 / B2 (P_stick)
    (4.39e-5, 3.53, 46.4, 0.3, 0.3),  # pP S3
    (0.124, 0.487, 29.6, 0.15, 0.64),  # pc B1
    (2.25e-3, 9.5e-4, 2516.0, 0.8, 0.3),  # pc S4 above the transfer cut-off (yellow)
    (2.25e-3, 9.5e-4, 300.0, 0.8, 0.3),  # pc S4 below the cut-off (green)
    (0.0167, 0.0912, 80.3, 0.15, 0.3),  # pp B1
    (2.94e-6, 1.17e-6, 128.7, 0.3, 0.15),  # pp F1
    (1.37e-6, 4.0e-6, 0.2, 0.15, 0.3),  # pp S1
    (1e-3, 1e-3, 10.0, 0.15, 0.15),  # pp S2
]


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def run(runner, *args, **kw):
    return runner.invoke(main, [str(a) for a in args], prog_name="dustmap", **kw)


def ok(result):
    assert result.exit_code == 0, result.output
    assert "Traceback" not in result.output
    return result


def json_out(result):
    return json.loads(ok(result).stdout)


def assert_one_line_error(result, *fragments):
    """Exit code != 0, a single line 'Error: ...' naming the culprit, no traceback."""
    out = result.output
    assert result.exit_code != 0, out
    assert result.exception is None or isinstance(result.exception, SystemExit), repr(result.exception)
    assert "Traceback" not in out
    assert out.startswith("Error: "), out
    assert out.rstrip("\n").count("\n") == 0, out
    for f in fragments:
        assert f in out, (f, out)


# ---------------------------------------------------------------------------
# group
# ---------------------------------------------------------------------------
def test_version(runner):
    r = ok(run(runner, "--version"))
    assert r.output.strip() == f"dustmap, version {dustmap.__version__}"


@pytest.mark.parametrize("args", [["-h"], ["--help"], ["classify", "-h"], ["classify", "--help"], ["outcome", "-h"], ["outcome", "--help"]])
def test_help(runner, args):
    r = ok(run(runner, *args))
    assert r.output.startswith("Usage: dustmap")
    if args[0] == "classify":
        for opt in ("--params", "--set", "--rm", "--format", "--input", "--output", "--jsonl", "--quiet", "--chunk-size"):
            assert opt in r.output
    if args[0] == "outcome":
        for opt in ("--params", "--set", "--rm", "--format"):
            assert opt in r.output


def test_group_lists_commands(runner):
    r = ok(run(runner, "-h"))
    for cmd in ("classify", "outcome", "map"):
        assert cmd in r.output
    assert set(main.commands) >= {"classify", "outcome", "map"}


# ---------------------------------------------------------------------------
# JSON contract
# ---------------------------------------------------------------------------
def _check_body(b):
    assert set(b) >= {"mass", "phi", "body"}
    assert isinstance(b["mass"], float) and b["mass"] > 0
    assert isinstance(b["phi"], float) and 0 < b["phi"] <= 1
    assert b["body"] in (1, 2)


def _check_record(rec, case, with_products):
    m1, m2, v, phi1, phi2 = case
    assert set(rec) >= {"type", "projectile", "target", "outcomes", "v", "first_is_projectile", "input"}
    assert rec["type"] in TYPES
    _check_body(rec["projectile"])
    _check_body(rec["target"])
    assert rec["projectile"]["mass"] <= rec["target"]["mass"]
    assert {rec["projectile"]["body"], rec["target"]["body"]} == {1, 2}
    assert rec["input"] == {"m1": m1, "m2": m2, "v": v, "phi1": phi1, "phi2": phi2}
    assert isinstance(rec["outcomes"], list) and rec["outcomes"]
    total_p = 0.0
    for o in rec["outcomes"]:
        assert o["label"] in LABELS
        assert isinstance(o["probability"], float) and 0 < o["probability"] <= 1
        assert o["growth"] in GROWTH
        assert o["variant"] in (None, "breakup")
        total_p += o["probability"]
        if not with_products:
            assert "products" not in o
            continue
        assert isinstance(o["equations"], list) and o["equations"]
        assert all(isinstance(e, str) for e in o["equations"])
        for k in ("mass_transferred", "mass_eroded", "target_mass_change"):
            assert isinstance(o[k], float)
        assert o["mass_transferred"] >= 0 and o["mass_eroded"] >= 0
        assert o["products"]
        for p in o["products"]:
            assert p["kind"] in ("aggregate", "fragments")
            assert isinstance(p["mass"], float) and p["mass"] > 0
            assert isinstance(p["phi"], float) and 0 < p["phi"] <= 1
            if p["kind"] == "fragments":
                assert set(p) >= {"mass", "largest", "index", "phi"}
                assert 0 < p["largest"] <= p["mass"]
                assert isinstance(p["index"], float)
            else:
                assert p["role"] in ("target", "projectile", "merged", "target_half", "projectile_half")
        # the products of each outcome sum to m1 + m2
        assert_allclose(sum(p["mass"] for p in o["products"]), m1 + m2, rtol=1e-12)
    assert_allclose(total_p, 1.0, rtol=1e-12)
    probs = [o["probability"] for o in rec["outcomes"]]
    assert probs == sorted(probs, reverse=True)


def test_classify_json_contract(runner):
    seen = set()
    for case in CASES:
        rec = json_out(run(runner, "classify", *case, "--format", "json"))
        _check_record(rec, case, with_products=False)
        seen |= {o["label"] for o in rec["outcomes"]}
    assert seen == set(LABELS)


def test_outcome_json_contract(runner):
    seen_types, seen_labels = set(), set()
    for case in CASES:
        rec = json_out(run(runner, "outcome", *case, "--format", "json"))
        _check_record(rec, case, with_products=True)
        seen_types.add(rec["type"])
        seen_labels |= {o["label"] for o in rec["outcomes"]}
    assert seen_labels == set(LABELS)
    assert seen_types == set(TYPES)  # all eight


@pytest.mark.parametrize("case", CASES)
def test_cli_matches_library(runner, case):
    rec = json_out(run(runner, "classify", *case, "--format", "json"))
    c = classify(*([x] for x in case))
    assert rec["type"] == str(c.type_names[0])
    lib = c.outcomes(0)
    assert [(o["label"], o["probability"], o["growth"], o["variant"]) for o in rec["outcomes"]] == [
        (o["label"], o["probability"], o["growth"], o["variant"]) for o in lib
    ]
    assert rec["first_is_projectile"] == bool(c.first_is_projectile[0])
    assert rec["projectile"]["mass"] == float(c.mp[0]) and rec["target"]["phi"] == float(c.phit[0])


@pytest.mark.parametrize("case", CASES)
def test_outcome_products_match_library(runner, case):
    rec = json_out(run(runner, "outcome", *case, "--format", "json"))
    o = dustmap.outcome(*([x] for x in case))
    first = rec["outcomes"][0]
    branch = o.breakup if first["variant"] == "breakup" else o.primary
    if first["label"] != str(o.classification.label_names[0]) and first["variant"] is None:
        branch = o.alternative
    lib_masses = sorted([m for m in branch.mass[0] if m > 0] + ([branch.frag_mass[0]] if branch.frag_mass[0] > 0 else []))
    assert sorted(p["mass"] for p in first["products"]) == [float(m) for m in lib_masses]


@pytest.mark.parametrize("cmd", ["classify", "outcome"])
@pytest.mark.parametrize("case", CASES)
def test_swapping_bodies_gives_same_collision(runner, cmd, case):
    m1, m2, v, phi1, phi2 = case
    a = json_out(run(runner, cmd, m1, m2, v, phi1, phi2, "--format", "json"))
    b = json_out(run(runner, cmd, m2, m1, v, phi2, phi1, "--format", "json"))
    assert a["type"] == b["type"]
    assert a["outcomes"] == b["outcomes"]
    for role in ("projectile", "target"):
        assert a[role]["mass"] == b[role]["mass"] and a[role]["phi"] == b[role]["phi"]
    if (m1, phi1) != (m2, phi2):
        assert a["projectile"]["body"] != b["projectile"]["body"]
        assert a["first_is_projectile"] != b["first_is_projectile"]


def test_equal_masses_order_independent(runner):
    a = json_out(run(runner, "classify", 1e-3, 1e-3, 50, 0.15, 0.64, "--format", "json"))
    b = json_out(run(runner, "classify", 1e-3, 1e-3, 50, 0.64, 0.15, "--format", "json"))
    assert a["type"] == b["type"] == "pc"
    assert a["outcomes"] == b["outcomes"]


def test_b1_breakup_variant(runner):
    rec = json_out(run(runner, "outcome", 1, 1, 50, 0.3, 0.3, "--format", "json"))
    labels = [(o["label"], o["variant"]) for o in rec["outcomes"]]
    assert labels == [("B1", None), ("B1", "breakup")]
    p_frag = load_params().p_frag_b1
    assert_allclose(rec["outcomes"][1]["probability"], p_frag, rtol=1e-12)
    brk = rec["outcomes"][1]
    assert brk["breaks"] == "target"
    roles = [p["role"] for p in brk["products"]]
    assert roles.count("target_half") == 2 and "projectile" in roles


def test_outcome_equations_by_label(runner):
    rec = json_out(run(runner, "outcome", 1e-3, 1, 200, 0.15, 0.64, "--format", "json"))
    (o,) = rec["outcomes"]
    assert o["label"] == "S4"
    assert {"canonic_frag_threshold", "mu_v_exp", "mass_dist", "porosity_S2b"} <= set(o["equations"])
    rec = json_out(run(runner, "outcome", 1, 1, 50, 0.3, 0.3, "--format", "json"))
    assert "weidling_ff_increase" in rec["outcomes"][0]["equations"]


# ---------------------------------------------------------------------------
# table output
# ---------------------------------------------------------------------------
def test_classify_table(runner):
    r = ok(run(runner, "classify", 1e-3, 1e-3, 10, 0.15, 0.15))
    assert "Collision type pp" in r.output
    assert "S2" in r.output and "green" in r.output and "projectile" in r.output
    r2 = ok(run(runner, "classify", 1e-3, 1e-3, 10, 0.15, 0.15, "--format", "table"))
    assert r2.output == r.output


def test_outcome_table(runner):
    r = ok(run(runner, "outcome", 1e-3, 1, 200, 0.15, 0.64))
    out = r.output
    for s in ("Collision type pC", "S4", "fragments", "target", "equations:", "mu_v_exp", "growth green", "mass transferred"):
        assert s in out, s
    r = ok(run(runner, "outcome", 1, 1, 50, 0.3, 0.3, "--format", "table"))
    assert "B1 (breakup)" in r.output and "target half" in r.output


# ---------------------------------------------------------------------------
# single-collision output variants
# ---------------------------------------------------------------------------
def test_classify_csv_single(runner):
    r = ok(run(runner, "classify", 1e-3, 1, 200, 0.15, 0.64, "--format", "csv"))
    lines = r.stdout.splitlines()[1:]
    assert lines[0].split(",") == list(COLUMNS)
    row = dict(zip(COLUMNS, lines[1].split(",")))
    assert row["type"] == "pC" and row["label"] == "S4" and float(row["probability"]) == 1.0
    assert len(lines) == 2


def test_classify_jsonl_single(runner):
    r = ok(run(runner, "classify", 1e-3, 1, 200, 0.15, 0.64, "--jsonl"))
    assert r.stdout.count("\n") == 1
    assert json.loads(r.stdout)["type"] == "pC"


def test_negative_looking_numbers_after_double_dash(runner):
    r = run(runner, "classify", "--", 1e-3, 1, -5, 0.15, 0.64)
    assert_one_line_error(r, "v must be > 0")


def test_numbers_in_exponent_notation(runner):
    a = json_out(run(runner, "classify", "1E-3", "1.0e+00", "2e2", ".15", "0.64", "--format", "json"))
    assert a["type"] == "pC"


# ---------------------------------------------------------------------------
# parameters: --params, --set, --rm
# ---------------------------------------------------------------------------
def _s2_b1_boundary_case():
    """A pp collision that is S2 with Table 2's epsilon = 0.05 and B1 with 0.2 (D5)."""
    return (1e-3, 1e-3, 20.0, 0.15, 0.15)


def test_set_override_changes_result(runner):
    case = _s2_b1_boundary_case()
    a = json_out(run(runner, "classify", *case, "--format", "json"))
    b = json_out(run(runner, "classify", *case, "--format", "json", "--set", "epsilon=0.2"))
    p = load_params(overrides={"epsilon": "0.2"})
    lib = classify(*([x] for x in case), params=p).outcomes(0)
    assert [o["label"] for o in b["outcomes"]] == [o["label"] for o in lib]
    assert a["outcomes"][0]["label"] == "S2"
    assert b["outcomes"][0]["label"] == "B1"


def test_set_multiple_and_outcome(runner):
    case = _s2_b1_boundary_case()
    r = json_out(run(runner, "outcome", *case, "--format", "json", "--set", "epsilon=0.2", "--set", "p_frag_b1=0"))
    assert [(o["label"], o["variant"]) for o in r["outcomes"]] == [("B1", None)]


def test_params_file(runner, tmp_path):
    case = _s2_b1_boundary_case()
    text = default_params_path().read_text(encoding="utf-8")
    same = json_out(run(runner, "classify", *case, "--format", "json", "--params", default_params_path()))
    default = json_out(run(runner, "classify", *case, "--format", "json"))
    # the same values from the file: the same record, the file named instead of the set, the same digest
    assert same["params"]["name"] == str(default_params_path()) and default["params"]["name"] == "guettler2010"
    assert same["params"]["digest"] == default["params"]["digest"]
    assert {k: v for k, v in same.items() if k != "params"} == {k: v for k, v in default.items() if k != "params"}
    changed = tmp_path / "eps.yaml"
    changed.write_text(text.replace("epsilon: {value: 0.05", "epsilon: {value: 0.2"), encoding="utf-8")
    r = json_out(run(runner, "classify", *case, "--format", "json", "--params", changed))
    assert r["outcomes"][0]["label"] == "B1"
    r = json_out(run(runner, "outcome", *case, "--format", "json", "--params", changed))
    assert r["outcomes"][0]["label"] == "B1"
    # --set applies on top of --params
    r = json_out(run(runner, "classify", *case, "--format", "json", "--params", changed, "--set", "epsilon=0.05"))
    assert r["outcomes"][0]["label"] == "S2"
    assert r["params"] == {"name": str(changed), "overrides": {"epsilon": 0.05}, "digest": default["params"]["digest"]}


@pytest.mark.parametrize("cmd", ["classify", "outcome"])
def test_rm_option(runner, cmd):
    case = (1e-3, 5e-2, 50.0, 0.15, 0.15)  # mass ratio 50
    assert json_out(run(runner, cmd, *case, "--format", "json"))["type"] == "pP"
    assert json_out(run(runner, cmd, *case, "--format", "json", "--rm", 100))["type"] == "pp"
    assert json_out(run(runner, cmd, *case, "--format", "json", "--rm", 1))["type"] == "pP"


# ---------------------------------------------------------------------------
# bad input: one line "Error: ...", exit code != 0, no traceback
# ---------------------------------------------------------------------------
GOOD = ["1e-3", "1", "200", "0.15", "0.64"]


def _with(i, value):
    args = list(GOOD)
    args[i] = value
    return args


BAD_VALUES = [
    (_with(0, "-1e-3"), "m1 must be > 0"),
    (_with(1, "0"), "m2 must be > 0"),
    (_with(0, "nan"), "m1 must be finite, got nan"),
    (_with(1, "inf"), "m2 must be finite"),
    (_with(0, "heavy"), "m1 must be a number, got 'heavy'"),
    (_with(2, "-10"), "v must be > 0"),
    (_with(2, "0"), "v must be > 0"),
    (_with(2, "NaN"), "v must be finite"),
    (_with(2, "fast"), "v must be a number"),
    (_with(3, "0"), "phi1 must lie in (0, 1]"),
    (_with(4, "1.5"), "phi2 must lie in (0, 1]"),
    (_with(3, "-0.2"), "phi1 must lie in (0, 1]"),
    (_with(4, "nan"), "phi2 must be finite"),
    (GOOD[:3], "expected 5 values"),
    (GOOD + ["1"], "expected 5 values"),
    ([], "expected 5 values"),
    (GOOD + ["--bogus"], "no such option: --bogus"),
    (GOOD + ["--rm", "0.5"], "--rm"),
    (GOOD + ["--rm", "nan"], "--rm"),
    (GOOD + ["--rm", "big"], "--rm"),
    (GOOD + ["--rm"], "--rm"),
    (GOOD + ["--format", "xml"], "--format"),
    (GOOD + ["--set", "no_such_key=1"], "unknown parameter key 'no_such_key'"),
    (GOOD + ["--set", "epsilon"], "expected KEY=VALUE"),
    (GOOD + ["--set", "epsilon=2"], "'epsilon' must lie in"),
    (GOOD + ["--set", "epsilon=abc"], "'epsilon' must be a number"),
    (GOOD + ["--set", "epsilon="], "epsilon"),
    (GOOD + ["--params", "does/not/exist.yaml"], "does/not/exist.yaml: parameter file not found"),
]


@pytest.mark.parametrize("cmd", ["classify", "outcome"])
@pytest.mark.parametrize("args,fragment", BAD_VALUES)
def test_bad_input_one_line_error(runner, cmd, args, fragment):
    assert_one_line_error(run(runner, cmd, *args), fragment)


@pytest.mark.parametrize(
    "args,code",
    [
        (GOOD[:4], 2),  # wrong number of values
        (_with(0, "heavy"), 2),  # not a number
        (GOOD + ["--bogus"], 2),
        (GOOD + ["--rm", "0.5"], 2),
        (GOOD + ["--format", "xml"], 2),
        (_with(0, "-1"), 1),  # parsed, but invalid input
        (_with(3, "2"), 1),
        (GOOD + ["--set", "no_such_key=1"], 1),
        (GOOD + ["--params", "nope.yaml"], 1),
    ],
)
def test_exit_codes(runner, args, code):
    assert run(runner, "outcome", *args).exit_code == code
    assert run(runner, "classify", *args).exit_code == code


@pytest.fixture
def bad_param_files(tmp_path):
    good = default_params_path().read_text(encoding="utf-8")
    files = {
        "malformed": ("parameters: {a0: [1, 2\n", "malformed YAML"),
        "not_mapping": ("- 1\n- 2\n", "top level must be a mapping"),
        "unknown_key": (good.replace("  a0:", "  bogus_key: 1\n  a0:"), "unknown parameter key 'bogus_key'"),
        "missing_key": ("\n".join(l for l in good.splitlines() if not l.startswith("  gamma:")), "missing parameter key 'gamma'"),
        "out_of_range": (good.replace("phi_c:   {value: 0.40", "phi_c:   {value: 1.40"), "'phi_c' must lie in"),
        "not_a_number": (good.replace("rho0:    {value: 2.0", "rho0:    {value: heavy"), "'rho0' must be a number"),
        "empty": ("", "top level must be a mapping"),
    }
    out = {}
    for name, (text, frag) in files.items():
        p = tmp_path / f"{name}.yaml"
        p.write_text(text, encoding="utf-8")
        out[name] = (p, frag)
    return out


@pytest.mark.parametrize("cmd", ["classify", "outcome"])
@pytest.mark.parametrize("name", ["malformed", "not_mapping", "unknown_key", "missing_key", "out_of_range", "not_a_number", "empty"])
def test_bad_params_file(runner, bad_param_files, cmd, name):
    path, frag = bad_param_files[name]
    assert_one_line_error(run(runner, cmd, *GOOD, "--params", path), str(path), frag)


def test_params_is_directory(runner, tmp_path):
    assert_one_line_error(run(runner, "classify", *GOOD, "--params", tmp_path), "is a directory, not a parameter file")


@pytest.mark.parametrize(
    "args,fragment",
    [
        (["--output", "x.csv"], "--output needs --input"),
        (["--chunk-size", "10"], "--chunk-size needs --input"),
        (["--chunk-size", "0"], "--chunk-size"),
        (["--jsonl", "--format", "csv"], "--jsonl conflicts with --format csv"),
    ],
)
def test_batch_only_options_need_input(runner, args, fragment):
    assert_one_line_error(run(runner, "classify", *GOOD, *args), fragment)


# ---------------------------------------------------------------------------
# batch: helpers
# ---------------------------------------------------------------------------
def random_batch(n, seed=0):
    rng = np.random.default_rng(seed)
    m1 = 10 ** rng.uniform(-12, 3, n)
    m2 = m1 * 10 ** rng.uniform(-7, 7, n)
    v = 10 ** rng.uniform(-2, 4, n)
    phis = np.array([0.1, 0.15, 0.3, 0.4, 0.64, 0.8])
    return m1, m2, v, rng.choice(phis, n), rng.choice(phis, n)


def write_csv(path, arrays, header="m1,m2,v,phi1,phi2"):
    np.savetxt(path, np.column_stack(arrays), delimiter=",", header=header, comments="", fmt="%.17g")


def expected_columns(arrays):
    """The batch columns computed from one direct classify call (independent of batchio)."""
    c = classify(*arrays)
    lab, alt, p = c.label.astype(int), c.alt_label.astype(int), c.p_label.copy()
    g, ag = c.growth.astype(int), c.alt_growth.astype(int)
    swap = (alt >= 0) & (1 - p > p)
    lab, alt = np.where(swap, alt, lab), np.where(swap, lab, alt)
    g, ag = np.where(swap, ag, g), np.where(swap, g, ag)
    p = np.where(swap, 1 - p, p)
    has_alt = (alt >= 0) & (p < 1)
    L, G = np.array(LABELS), np.array(GROWTH)
    return {
        "type": np.array(TYPES)[c.ctype],
        "label": L[lab],
        "probability": p,
        "alt_label": np.where(has_alt, L[alt], ""),
        "alt_probability": np.where(has_alt, 1 - p, 0.0),
        "growth": G[g],
        "alt_growth": np.where(has_alt, G[ag], ""),
        "first_is_projectile": c.first_is_projectile,
    }


def read_npz_output(path):
    """The arrays of an .npz output, code columns decoded through their legends (the documented one line)."""
    with np.load(path, allow_pickle=False) as d:
        got = {k: d[k] for k in d.files}
    for k in LEGENDS:
        got[k] = got[f"{k}_legend"][got[k]]
    return got


def read_csv_output(text):
    lines = text.splitlines()
    assert lines[0].startswith('# dustmap {"schema": "dustmap-classify-table/1", "dustmap": ')
    json.loads(lines[0][len("# dustmap "):])
    lines = lines[1:]
    assert lines[0].split(",") == list(COLUMNS)
    rows = [l.split(",") for l in lines[1:]]
    cols = {k: [r[i] for r in rows] for i, k in enumerate(COLUMNS)}
    out = {}
    for k, v in cols.items():
        if k in ("type", "label", "alt_label", "growth", "alt_growth"):
            out[k] = np.array(v, dtype=str)
        elif k in ("first_is_projectile", "in_model_domain"):
            out[k] = np.array([x == "true" for x in v])
        else:
            out[k] = np.array(v, dtype=float)
    return out


def assert_columns_match(got, arrays):
    exp = expected_columns(arrays)
    for k, a in zip(batchio.REQUIRED, arrays):
        np.testing.assert_array_equal(got[k], a)
    for k, v in exp.items():
        np.testing.assert_array_equal(np.asarray(got[k]), v, err_msg=k)
    b1 = exp["label"] == "B1"
    p_frag = load_params().p_frag_b1
    exp_brk = np.where(b1, exp["probability"], 0) + np.where(exp["alt_label"] == "B1", exp["alt_probability"], 0)
    assert_allclose(got["p_breakup"], exp_brk * p_frag, rtol=1e-12, atol=0)


# ---------------------------------------------------------------------------
# batch: formats and round trips
# ---------------------------------------------------------------------------
def test_batch_csv_to_stdout(runner, tmp_path):
    arrays = random_batch(500)
    src = tmp_path / "in.csv"
    write_csv(src, arrays)
    r = ok(run(runner, "classify", "--input", src))
    assert_columns_match(read_csv_output(r.stdout), arrays)
    r2 = ok(run(runner, "classify", "--input", src, "--format", "csv"))
    assert r2.stdout == r.stdout


def test_batch_columns_any_order_and_extra(runner, tmp_path):
    arrays = random_batch(50, seed=3)
    src = tmp_path / "in.csv"
    cols = np.column_stack([arrays[4], np.arange(50), arrays[2], arrays[0], arrays[3], arrays[1]])
    np.savetxt(src, cols, delimiter=",", header=" PHI2 ,id,v,M1,phi1,m2", comments="", fmt="%.17g")
    got = read_csv_output(ok(run(runner, "classify", "--input", src)).stdout)
    assert_columns_match(got, arrays)


def test_batch_json_list_and_jsonl(runner, tmp_path):
    arrays = random_batch(200, seed=1)
    src = tmp_path / "in.csv"
    write_csv(src, arrays)
    recs = json_out(run(runner, "classify", "--input", src, "--format", "json"))
    assert isinstance(recs, list) and len(recs) == 200
    c = classify(*arrays)
    for i, rec in enumerate(recs):
        assert rec["row"] == i + 1
        assert rec["type"] == str(c.type_names[i])
        assert [(o["label"], o["probability"], o["variant"]) for o in rec["outcomes"]] == [
            (o["label"], o["probability"], o["variant"]) for o in c.outcomes(i)
        ]
        assert "products" not in rec["outcomes"][0]
    _check_record(recs[0], tuple(float(a[0]) for a in arrays), with_products=False)
    r = ok(run(runner, "classify", "--input", src, "--jsonl"))
    lines = r.stdout.splitlines()
    assert len(lines) == 200
    assert [json.loads(l) for l in lines] == recs


def test_batch_output_files(runner, tmp_path):
    arrays = random_batch(300, seed=2)
    src = tmp_path / "in.csv"
    write_csv(src, arrays)
    stdout_csv = ok(run(runner, "classify", "--input", src)).stdout
    for name in ("out.csv", "out.json", "out.jsonl", "out.npz"):
        r = ok(run(runner, "classify", "--input", src, "--output", tmp_path / name))
        assert r.stdout == ""
    assert (tmp_path / "out.csv").read_text() == stdout_csv
    recs = json.loads((tmp_path / "out.json").read_text())
    assert len(recs) == 300
    jl = [json.loads(l) for l in (tmp_path / "out.jsonl").read_text().splitlines()]
    assert jl == recs
    with np.load(tmp_path / "out.npz", allow_pickle=False) as d:
        assert list(d.files) == list(COLUMNS) + [f"{k}_legend" for k in LEGENDS] + ["meta"]
        assert d["type"].dtype == np.int8 and d["first_is_projectile"].dtype == bool
        assert json.loads(d["meta"].item())["schema"] == "dustmap-classify-table/1"
    got = read_npz_output(tmp_path / "out.npz")
    assert_columns_match(got, arrays)
    assert got["m1"].dtype == np.float64 and got["type"].dtype.kind == "U"
    # -o short form, and the format option agreeing with the suffix
    ok(run(runner, "classify", "--input", src, "-o", tmp_path / "o2.json", "--format", "json"))
    assert json.loads((tmp_path / "o2.json").read_text()) == recs
    ok(run(runner, "classify", "--input", src, "-o", tmp_path / "o3.jsonl", "--jsonl"))
    assert (tmp_path / "o3.jsonl").read_text() == (tmp_path / "out.jsonl").read_text()
    # no temporary files left behind
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ["in.csv", "out.csv", "out.json", "out.jsonl", "out.npz", "o2.json", "o3.jsonl"]
    )


@pytest.mark.parametrize("compressed", [False, True])
def test_batch_npz_input(runner, tmp_path, compressed):
    arrays = random_batch(1000, seed=4)
    src = tmp_path / "in.npz"
    save = np.savez_compressed if compressed else np.savez
    save(src, **dict(zip(batchio.REQUIRED, arrays)), extra=np.arange(3))
    r = ok(run(runner, "classify", "--input", src, "--chunk-size", 300))
    assert_columns_match(read_csv_output(r.stdout), arrays)


def test_batch_npz_integer_and_float32_arrays(runner, tmp_path):
    src = tmp_path / "in.npz"
    np.savez(src, m1=np.array([1, 2]), m2=np.array([3, 4], dtype=np.int32), v=np.array([10.0, 500.0], dtype=np.float32),
             phi1=np.array([0.15, 0.64]), phi2=np.array([0.15, 0.15]))
    got = read_csv_output(ok(run(runner, "classify", "--input", src)).stdout)
    assert_columns_match(got, (np.array([1.0, 2.0]), np.array([3.0, 4.0]), np.array([10.0, 500.0]),
                               np.array([0.15, 0.64]), np.array([0.15, 0.15])))


def test_batch_stdin(runner):
    text = "m1,m2,v,phi1,phi2\n1e-3,1e-3,10,0.15,0.15\n1e-3,1,200,0.15,0.64\n"
    r = ok(run(runner, "classify", "--input", "-", input=text))
    got = read_csv_output(r.stdout)
    assert list(got["type"]) == ["pp", "pC"]


def test_batch_empty_lines_skipped_not_counted(runner, tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("m1,m2,v,phi1,phi2\n\n1e-3,1e-3,10,0.15,0.15\n\n\n1e-3,1,200,0.15,0.64\n\n", encoding="utf-8")
    got = read_csv_output(ok(run(runner, "classify", "--input", src)).stdout)
    assert list(got["type"]) == ["pp", "pC"]


def test_batch_header_only(runner, tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("m1,m2,v,phi1,phi2\n", encoding="utf-8")
    out = ok(run(runner, "classify", "--input", src)).stdout.splitlines()
    assert len(out) == 2 and out[0].startswith("# dustmap {") and out[1] == ",".join(COLUMNS)
    assert json_out(run(runner, "classify", "--input", src, "--format", "json")) == []


def test_batch_quoted_fields_and_crlf(runner, tmp_path):
    src = tmp_path / "in.csv"
    src.write_bytes(b'\xef\xbb\xbf"m1","m2","v","phi1","phi2"\r\n"1e-3", 1 ,200,0.15,0.64\r\n')
    got = read_csv_output(ok(run(runner, "classify", "--input", src)).stdout)
    assert list(got["type"]) == ["pC"] and list(got["label"]) == ["S4"]


def test_batch_options_params_set_rm(runner, tmp_path):
    arrays = random_batch(400, seed=5)
    src = tmp_path / "in.csv"
    write_csv(src, arrays)
    r = ok(run(runner, "classify", "--input", src, "--set", "epsilon=0.2", "--rm", 100, "--params", default_params_path()))
    got = read_csv_output(r.stdout)
    c = classify(*arrays, params=load_params(overrides={"epsilon": 0.2}), r_m=100)
    np.testing.assert_array_equal(got["type"], c.type_names)


def test_batch_250k_rows_in_chunks(runner, tmp_path, monkeypatch):
    n, chunk = 250_000, 65_536
    arrays = random_batch(n, seed=6)
    src = tmp_path / "big.csv"
    write_csv(src, arrays)
    calls = []
    import dustmap.model.classify as mc

    real = mc.classify

    def spy(*a, **kw):
        calls.append(np.size(a[0]))
        return real(*a, **kw)

    monkeypatch.setattr(mc, "classify", spy)
    out = tmp_path / "big.npz"
    ok(run(runner, "classify", "--input", src, "--output", out, "--chunk-size", chunk))
    assert calls == [chunk, chunk, chunk, n - 3 * chunk]
    got = read_npz_output(out)
    assert got["m1"].size == n
    assert_columns_match(got, arrays)
    # the same through .npz input and the default chunk size
    src2 = tmp_path / "big_in.npz"
    np.savez(src2, **dict(zip(batchio.REQUIRED, arrays)))
    calls.clear()
    out2 = tmp_path / "big2.npz"
    ok(run(runner, "classify", "--input", src2, "--output", out2, "--quiet"))
    assert len(calls) == math.ceil(n / batchio.DEFAULT_CHUNK)
    got2 = read_npz_output(out2)
    for k in COLUMNS:
        np.testing.assert_array_equal(got2[k], got[k], err_msg=k)


def test_progress_bar_on_terminal(runner, tmp_path, monkeypatch):
    import dustmap.cli.batch as cli

    arrays = random_batch(3000, seed=7)
    src = tmp_path / "in.npz"
    np.savez(src, **dict(zip(batchio.REQUIRED, arrays)))
    monkeypatch.setattr(cli, "stderr_isatty", lambda: True)
    r = ok(run(runner, "classify", "--input", src, "--chunk-size", 1000))
    assert_columns_match(read_csv_output(r.stdout), arrays)
    assert r.stderr != ""  # the bar was drawn on stderr
    r = ok(run(runner, "classify", "--input", src, "--chunk-size", 1000, "--quiet"))
    assert r.stderr == ""
    monkeypatch.setattr(cli, "stderr_isatty", lambda: False)
    r = ok(run(runner, "classify", "--input", src, "--chunk-size", 1000))
    assert r.stderr == ""


# ---------------------------------------------------------------------------
# batch: bad input
# ---------------------------------------------------------------------------
HEADER = "m1,m2,v,phi1,phi2\n"
GOOD_ROW = "1e-3,1,200,0.15,0.64\n"


@pytest.mark.parametrize(
    "text,fragments",
    [
        ("m1,m2,v,phi1\n1,1,1,1\n", ["missing column phi2"]),
        ("a,b,c\n1,2,3\n", ["missing columns m1, m2, v, phi1, phi2"]),
        ("", ["empty input"]),
        ("m1,m2,v,phi1,phi2,m1\n1,1,1,1,1,1\n", ["'m1' appears more than once"]),
        (HEADER + GOOD_ROW * 6 + "1e-3,1,fast,0.15,0.64\n", ["row 7 (line 8)", "column 'v'", "'fast' is not a number"]),
        (HEADER + GOOD_ROW * 2 + "\n\n" + GOOD_ROW * 4 + "-1e-3,1,200,0.15,0.64\n", ["row 7 (line 10)", "m1 must be > 0"]),
        (HEADER + GOOD_ROW + "1e-3,,200,0.15,0.64\n", ["row 2 (line 3)", "column 'm2': empty value"]),
        (HEADER + GOOD_ROW + "1e-3,1,200,0.15\n", ["row 2 (line 3)", "expected 5 fields", "got 4"]),
        (HEADER + GOOD_ROW + "1e-3,1,200,0.15,0.64,9\n", ["row 2 (line 3)", "expected 5 fields", "got 6"]),
        (HEADER + GOOD_ROW + "1e-3,1,nan,0.15,0.64\n", ["row 2 (line 3)", "column 'v': 'nan' is not a number"]),
            (HEADER + GOOD_ROW + "1e-3,1,inf,0.15,0.64\n", ["row 2 (line 3)", "column 'v': 'inf' is not a number"]),
            (HEADER + GOOD_ROW + "1e-3,1_000,1,0.15,0.64\n", ["row 2 (line 3)", "column 'm2': '1_000' is not a number"]),
            (HEADER + GOOD_ROW + "1e-3,1,1e999,0.15,0.64\n", ["row 2", "v must be finite, got inf"]),
        (HEADER + GOOD_ROW + "1e-3,1,0,0.15,0.64\n", ["row 2", "v must be > 0"]),
        (HEADER + GOOD_ROW + "0,1,1,0.15,0.64\n", ["row 2", "m1 must be > 0"]),
        (HEADER + GOOD_ROW * 3 + "1e-3,1,1,0.15,1.2\n", ["row 4", "phi2 must lie in (0, 1]"]),
        (HEADER + GOOD_ROW * 3 + "1e-3,1,1,0,0.3\n" + "1,1,-1,0.1,0.1\n", ["row 4", "phi1 must lie in (0, 1]"]),
    ],
)
def test_batch_bad_csv(runner, tmp_path, text, fragments):
    src = tmp_path / "bad.csv"
    src.write_text(text, encoding="utf-8")
    r = run(runner, "classify", "--input", src)
    assert_one_line_error(r, str(src), *fragments)
    assert r.stdout == ""  # a batch failing in its first chunk writes nothing


def test_batch_bad_row_in_later_chunk(runner, tmp_path):
    arrays = [a.copy() for a in random_batch(1000, seed=8)]
    arrays[2][876] = -3.0
    src = tmp_path / "in.csv"
    write_csv(src, arrays)
    out = tmp_path / "out.csv"
    r = run(runner, "classify", "--input", src, "--chunk-size", 100, "--output", out)
    assert_one_line_error(r, "row 877 (line 878)", "v must be > 0 cm/s, got -3")
    assert list(tmp_path.iterdir()) == [src]  # no partial output file
    npz = tmp_path / "in.npz"
    np.savez(npz, **dict(zip(batchio.REQUIRED, arrays)))
    r = run(runner, "classify", "--input", npz, "--chunk-size", 100, "-o", tmp_path / "out.npz")
    assert_one_line_error(r, "row 877 (index 876)", "v must be > 0")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.csv", "in.npz"]


def test_batch_bad_bytes(runner, tmp_path):
    src = tmp_path / "bin.csv"
    src.write_bytes(b"m1,m2,v,phi1,phi2\n\xff\xfe\x00\x01\n")
    assert_one_line_error(run(runner, "classify", "--input", src), "not UTF-8")


def _npz(path, **arrays):
    np.savez(path, **arrays)
    return path


@pytest.mark.parametrize(
    "arrays,fragment",
    [
        ({"m1": [1.0], "m2": [1.0], "v": [1.0], "phi1": [0.1]}, "missing array phi2"),
        ({"m1": [1.0, 2.0], "m2": [1.0], "v": [1.0], "phi1": [0.1], "phi2": [0.1]}, "different lengths"),
        ({"m1": ["a"], "m2": [1.0], "v": [1.0], "phi1": [0.1], "phi2": [0.1]}, "array 'm1' has dtype"),
        ({"m1": [True], "m2": [1.0], "v": [1.0], "phi1": [0.1], "phi2": [0.1]}, "array 'm1' has dtype"),
        ({"m1": [[1.0]], "m2": [1.0], "v": [1.0], "phi1": [0.1], "phi2": [0.1]}, "must be 1-D"),
        ({"m1": [1.0], "m2": [1.0], "v": [np.nan], "phi1": [0.1], "phi2": [0.1]}, "row 1 (index 0): v must be finite"),
    ],
)
def test_batch_bad_npz(runner, tmp_path, arrays, fragment):
    src = _npz(tmp_path / "bad.npz", **{k: np.asarray(v) for k, v in arrays.items()})
    assert_one_line_error(run(runner, "classify", "--input", src), "bad.npz", fragment)


def test_batch_corrupt_npz(runner, tmp_path):
    src = tmp_path / "bad.npz"
    src.write_bytes(b"this is not a zip file")
    assert_one_line_error(run(runner, "classify", "--input", src), "not a valid .npz file")
    with zipfile.ZipFile(src, "w") as zf:
        zf.writestr("m1.npy", b"garbage")
        for k in ("m2", "v", "phi1", "phi2"):
            zf.writestr(f"{k}.npy", b"garbage")
    assert_one_line_error(run(runner, "classify", "--input", src), "array 'm1' is not a valid .npy array")


@pytest.mark.parametrize(
    "args,fragment",
    [
        (["--input", "nope.csv"], "nope.csv: input file not found"),
        (["--input", "nope.npz"], "nope.npz: input file not found"),
        (["--input", "data.xlsx"], "unknown input format '.xlsx'"),
        (["--input", "{src}", "--output", "out.xlsx"], "unknown output format '.xlsx'"),
        (["--input", "{src}", "--output", "out.csv", "--format", "json"], "conflicts"),
        (["--input", "{src}", "--format", "table"], "--format table is for one collision"),
        (["--input", "{src}", *GOOD], "not both"),
        (["--input", "{src}", "--output", "no/such/dir/out.csv"], "cannot write output"),
        (["--input", "{src}", "--set", "bogus=1"], "unknown parameter key 'bogus'"),
        (["--input", "{src}", "--params", "nope.yaml"], "parameter file not found"),
        (["--input", "{src}", "--rm", "0"], "--rm"),
    ],
)
def test_batch_bad_options(runner, tmp_path, monkeypatch, args, fragment):
    monkeypatch.chdir(tmp_path)
    src = tmp_path / "in.csv"
    src.write_text(HEADER + GOOD_ROW, encoding="utf-8")
    args = [a.replace("{src}", str(src)) for a in args]
    assert_one_line_error(run(runner, "classify", *args), fragment)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["in.csv"]


def test_output_dash_is_stdout(runner, tmp_path):
    src = tmp_path / "in.csv"
    src.write_text(HEADER + GOOD_ROW, encoding="utf-8")
    r = run(runner, "classify", "--input", src, "--output", "-", "--format", "json")
    assert json_out(r)[0]["type"] == "pC"


# ---------------------------------------------------------------------------
# shell completion
# ---------------------------------------------------------------------------
def test_shell_completion_script(runner):
    r = runner.invoke(main, [], prog_name="dustmap", env={"_DUSTMAP_COMPLETE": "bash_source"})
    assert r.exit_code == 0
    assert "_dustmap_completion" in r.output


def test_shell_completion_of_set_keys(runner):
    env = {"_DUSTMAP_COMPLETE": "bash_complete", "COMP_WORDS": "dustmap classify --set eps", "COMP_CWORD": "3"}
    r = runner.invoke(main, [], prog_name="dustmap", env=env)
    assert r.exit_code == 0
    assert "epsilon=" in r.output


def test_shell_completion_of_commands(runner):
    env = {"_DUSTMAP_COMPLETE": "bash_complete", "COMP_WORDS": "dustmap cl", "COMP_CWORD": "1"}
    r = runner.invoke(main, [], prog_name="dustmap", env=env)
    assert "classify" in r.output


# ---------------------------------------------------------------------------
# report module (pure functions)
# ---------------------------------------------------------------------------
def test_report_equations_cover_every_label():
    from dustmap.model.outcomes import DESCRIPTIONS, equations

    p = load_params()
    assert set(DESCRIPTIONS) == set(LABELS)
    for t in TYPES:
        for lab in LABELS:
            eqs = equations(lab, t, 1e-3, 100.0, p)
            assert eqs and all(isinstance(e, str) for e in eqs)
    assert "porosity_S2b" in equations("S2", "pC", 1e-10, 100.0, p)  # Exp 4 region
    assert "porosity_S2a" in equations("S2", "pp", 1e-10, 100.0, p)
    assert "S3_threshold_compact" in equations("S3", "cP", 1e-3, 100.0, p)
    assert "S3_threshold_porous_2" in equations("S3", "pP", 1e-3, 100.0, p)
    assert "mass_loss_erosion_compact" in equations("F2", "cC", 1e-3, 3000.0, p)
    assert "mass_loss_erosion_porous" in equations("F2", "pP", 1e-3, 3000.0, p)
    assert "F3_mass_trans" in equations("S4", "pc", 1e-3, 300.0, p)
    with pytest.raises(ValueError):
        equations("X9", "pp", 1.0, 1.0, p)


def test_report_records_are_json_serializable():
    from dustmap.io.records import classification_records, outcome_record

    arrays = random_batch(100, seed=9)
    c = classify(*arrays)
    recs = list(classification_records(c, start_row=1))
    json.dumps(recs, allow_nan=False)
    o = dustmap.outcome(*arrays)
    params = load_params()
    for i in range(100):
        rec = outcome_record(o, params, i)
        json.dumps(rec, allow_nan=False)
        case = tuple(float(a[i]) for a in arrays)
        _check_record(rec, case, with_products=True)


def test_cli_modules_do_not_import_the_equations():
    """The CLI is a thin shell: it calls classify/outcome, never dustmap.physics."""
    pkg = Path(dustmap.__file__).parent
    files = sorted((pkg / "cli").glob("*.py")) + sorted((pkg / "io").glob("*.py"))
    assert len(files) >= 8
    for path in files:
        src = path.read_text(encoding="utf-8")
        for pattern in ("import physics", "model.physics", "from .physics", "dustmap.physics"):
            assert pattern not in src, (path.name, pattern)


def test_pc_above_cutoff_description(runner):
    # D17: above 936.5 cm/s the pc S4 moves no mass; the description must not claim the target grows
    r = ok(run(runner, "classify", 1e-3, 5e-3, 1500, 0.15, 0.64, "--format", "json"))
    (o,) = json.loads(r.output)["outcomes"]
    assert (o["label"], o["growth"]) == ("S4", "yellow")
    assert "without mass transfer" in o["description"] and "gains" not in o["description"]


def test_model_domain_flag(runner):
    inside = json.loads(ok(run(runner, "classify", 1e-3, 1, 10, 0.15, 0.64, "--format", "json")).output)
    assert inside["in_model_domain"] is True
    r = ok(run(runner, "classify", 1e-20, 1, 10, 0.15, 0.64, "--format", "json"))
    assert json.loads(r.output)["in_model_domain"] is False
    r = ok(run(runner, "outcome", 1e-3, 1, 1e5, 0.15, 0.64))
    assert "outside the model's domain" in r.output

"""dustmap check: every format round-trips to "all agree"; changes, tolerance, parameter digests and unusable files."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap.cli import main

REPO = Path(__file__).resolve().parents[2]
GOLDEN = REPO / "tests" / "golden" / "check.jsonl"
ROWS = "m1,m2,v,phi1,phi2\n" + "".join(
    f"{a},{b},{c},{d},{e}\n"
    for a, b, c, d, e in [
        (1e-6, 1e-6, 0.1, 0.15, 0.15), (1e-3, 1e-3, 10, 0.15, 0.15), (1e-2, 1e4, 250, 0.15, 0.15), (1e-3, 1, 200, 0.15, 0.64),
        (1, 1, 50, 0.3, 0.3), (1e-3, 1e4, 50, 0.15, 0.15), (1, 1, 500, 0.15, 0.15), (1e-3, 1e4, 1000, 0.15, 0.15),
        (1e-3, 2e-3, 500, 0.64, 0.15), (1e-7, 1, 100, 0.15, 0.64), (1e-3, 1e4, 30, 0.64, 0.15),
    ]
)


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


@pytest.fixture
def src(tmp_path):
    f = tmp_path / "in.csv"
    f.write_text(ROWS)
    return f


@pytest.mark.parametrize("cmd", ["classify", "outcome"])
@pytest.mark.parametrize("suffix", [".json", ".jsonl", ".csv", ".npz"])
@pytest.mark.parametrize("extra", [[], ["--support"]])
def test_every_format_checks_clean(src, tmp_path, cmd, suffix, extra):
    out = tmp_path / f"out{suffix}"
    assert run(cmd, "--input", src, "-o", out, *extra).exit_code == 0
    r = run("check", out)
    assert r.exit_code == 0, r.output
    assert r.output.strip().endswith("parameter set guettler2010)") and "11 records checked, all agree" in r.output


@pytest.mark.parametrize("cmd", ["classify", "outcome"])
def test_single_collision_json_checks_clean(tmp_path, cmd):
    one = tmp_path / "one.json"
    one.write_text(run(cmd, 1e-3, 1, 200, 0.15, 0.64, "--format", "json").output)
    r = run("check", one)
    assert r.exit_code == 0 and "1 records checked, all agree" in r.output, r.output


def test_a_changed_label_and_number_are_reported(src, tmp_path):
    out = tmp_path / "o.jsonl"
    run("outcome", "--input", src, "-o", out)
    lines = out.read_text().splitlines()
    lines[1] = lines[1].replace('"label": "S2"', '"label": "S3"', 1)
    rec = json.loads(lines[3])
    rec["outcomes"][0]["mass_transferred"] *= 1 + 1e-6
    lines[3] = json.dumps(rec)
    out.write_text("\n".join(lines) + "\n")
    r = run("check", out)
    assert r.exit_code == 1
    assert "row 2: outcomes[0].label: stored 'S3', now 'S2'" in r.output
    assert "row 4: outcomes[0].mass_transferred: stored" in r.output
    assert "11 records checked, 2 differ" in r.output
    loose = run("check", out, "--rtol", 1e-5).output  # a relative change of 1e-6 is within 1e-5
    assert "row 2:" in loose and "row 4:" not in loose and "1 differs" in loose


def test_a_changed_outcomes_list_names_its_labels(tmp_path):
    """A stored S2 record whose collision now gives B1 (0.9999) and its breakup (0.0001): the lengths and which
    labels (a review found only "outcomes.length: stored 1, now 2")."""
    out = tmp_path / "c.jsonl"
    rec = json.loads(run("classify", "1e-3", "1e-5", "10", "0.4", "0.4", "--jsonl").output)
    assert [o["label"] for o in rec["outcomes"]] == ["B1", "B1"]
    rec["outcomes"] = [{**rec["outcomes"][0], "label": "S2", "probability": 1.0}]
    out.write_text(json.dumps(rec) + "\n")
    r = run("check", out)
    assert r.exit_code == 1
    assert 'row 1: outcomes.length: stored 1, now 2; outcomes.labels: stored ["S2"], now ["B1", "B1"]' in r.output
    assert "1 records checked, 1 differs" in r.output


def test_table_formats_report_column_and_row(src, tmp_path):
    out = tmp_path / "o.npz"
    run("classify", "--input", src, "-o", out)
    with np.load(out) as d:
        arrays = {k: d[k].copy() for k in d.files}
    arrays["label"][4] = 0  # S1 instead of B1
    arrays["probability"][0] = 0.5
    np.savez(out, **arrays)
    r = run("check", out)
    assert r.exit_code == 1
    assert "row 1: probability: stored 0.5, now 1.0" in r.output and "row 5: label: stored 'S1', now 'B1'" in r.output
    csv = tmp_path / "o.csv"
    run("classify", "--input", src, "-o", csv)
    text = csv.read_text().splitlines()
    text[2] = text[2].replace(",pp,", ",cc,")
    csv.write_text("\n".join(text) + "\n")
    r = run("check", csv)
    assert r.exit_code == 1 and "row 1: type: stored 'cc', now 'pp'" in r.output


def test_parameter_digest_mismatch_is_reported(src, tmp_path):
    out = tmp_path / "o.jsonl"
    run("classify", "--input", src, "-o", out, "--set", "epsilon=0.2")
    assert run("check", out).exit_code == 0  # recomputed with the recorded set (epsilon 0.2)
    r = run("check", out, "--params", "guettler2010")  # told to use another set
    assert r.exit_code == 1 and r.output.startswith("parameter set differs: stored guettler2010 {'epsilon': 0.2}")
    params = tmp_path / "mine.yaml"
    params.write_text((REPO / "configs" / "guettler2010.yaml").read_text())
    out2 = tmp_path / "o2.csv"
    run("classify", "--input", src, "-o", out2, "--params", params)
    assert run("check", out2).exit_code == 0
    params.write_text(params.read_text().replace("value: 0.05,", "value: 0.06,"))  # the recorded file changed since
    r = run("check", out2)
    assert r.exit_code == 1 and "parameter set differs" in r.output


@pytest.mark.parametrize(
    "make,words",
    [
        (lambda d, s: (d / "x.jsonl").write_text('{"a": 1}\n'), "no dustmap meta"),
        (lambda d, s: (d / "x.jsonl").write_text('{"schema": "dustmap-classify/9", "dustmap": "9", "params": {}}\n'), "unknown schema"),
        (lambda d, s: (d / "x.csv").write_text("m1,m2\n1,2\n"), "no '# dustmap {...}' meta line"),
        (lambda d, s: (d / "x.npz").write_bytes(b"PK\x03\x04garbage"), "not a dustmap .npz output"),
        (lambda d, s: (d / "x.txt").write_text("x"), "unknown format"),
        (lambda d, s: run("classify", "--input", s, "-o", d / "x.csv", "--no-echo"), "written with --no-echo"),
        (lambda d, s: run("classify", "--input", s, "-o", d / "x.jsonl", "--no-echo"), "no 'input'"),
    ],
)
def test_unusable_files_exit_2(src, tmp_path, make, words):
    make(tmp_path, src)
    (f,) = [p for p in tmp_path.iterdir() if p.name.startswith("x.")]
    r = run("check", f)
    assert r.exit_code == 2 and r.output.startswith("Error: ") and r.output.count("\n") == 1 and words in r.output, r.output
    r = run("check", tmp_path / "missing.jsonl")
    assert r.exit_code == 2 and "no such file" in r.output


def test_project_golden_outputs_check_clean():
    """The project's own CI pins dustmap with dustmap check (docs/ci.md).

    Regenerate after a deliberate model change: python tests/golden/make_check_golden.py
    """
    r = subprocess.run([sys.executable, "-m", "dustmap", "check", str(GOLDEN)], capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "all agree" in r.stdout


def test_an_older_output_without_newer_keys_and_columns_checks_clean(src, tmp_path):
    """Within a schema version keys and columns may be added: an output that lacks them still checks."""
    out = tmp_path / "o.jsonl"
    run("classify", "--input", src, "-o", out, "--support")
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    for rec in lines:  # as an older dustmap would have written it: no in_model_domain
        del rec["in_model_domain"]
    out.write_text("".join(json.dumps(r) + "\n" for r in lines))
    r = run("check", out)
    assert r.exit_code == 0, r.output
    csv = tmp_path / "o.csv"
    run("outcome", "--input", src, "-o", csv)
    text = csv.read_text().splitlines()
    header = text[1].split(",")
    drop = header.index("in_model_domain")
    csv.write_text("\n".join(text[:1] + [",".join(f for j, f in enumerate(line.split(",")) if j != drop) for line in text[1:]]) + "\n")
    r = run("check", csv)
    assert r.exit_code == 0 and "all agree" in r.output, r.output
    npz = tmp_path / "o.npz"
    run("classify", "--input", src, "-o", npz)
    with np.load(npz) as d:
        arrays = {k: d[k] for k in d.files if k != "in_model_domain"}
    np.savez(npz, **arrays)
    r = run("check", npz)
    assert r.exit_code == 0 and "all agree" in r.output, r.output
    # a stored key that is missing now is still a difference: rename one
    rec = lines[0]
    rec["label_old"] = rec["outcomes"][0].pop("label")
    out.write_text("".join(json.dumps(r) + "\n" for r in lines))
    r = run("check", out)
    assert r.exit_code == 1 and "row 1:" in r.output

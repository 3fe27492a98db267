"""The experiment support of one collision in `dustmap classify` / `dustmap outcome` (JSON and table)."""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

from dustmap.cli import main
from dustmap.maps.support import support

CASES = [
    (["1e-3", "1", "200", "0.15", "0.64"], {"panel": "pC", "experiment": 17, "distance_dex": 0.0}),
    (["1e-7", "1", "150", "0.15", "0.64"], {"panel": "pC", "experiment": 18, "distance_dex": 0.0}),
    (["1e-3", "1e-3", "10", "0.64", "0.64"], {"panel": "cc", "experiment": None, "distance_dex": None}),
]


@pytest.mark.parametrize("command", ["classify", "outcome"])
@pytest.mark.parametrize("values,expected", CASES)
def test_json_support_key(command, values, expected):
    r = CliRunner().invoke(main, [command, *values, "--format", "json"])
    assert r.exit_code == 0, r.output
    assert json.loads(r.stdout)["support"] == expected


def test_json_support_distance_outside_the_boxes():
    r = CliRunner().invoke(main, ["classify", "1e-12", "1e-6", "3000", "0.64", "0.64", "--format", "json"])
    rec = json.loads(r.stdout)
    s = support("cC", 1e-12, 3000.0)
    assert rec["type"] == "cC" and rec["support"] == {"panel": "cC", "experiment": 12, "distance_dex": float(s.distance_dex)}
    assert rec["support"]["distance_dex"] == pytest.approx(2.4559, abs=1e-4)  # Exp 12's true row at 3.5e-15 g


@pytest.mark.parametrize("command", ["classify", "outcome"])
def test_table_support_line(command):
    out = CliRunner().invoke(main, [command, "1e-12", "1e-6", "3000", "0.64", "0.64"]).stdout
    assert "support: 2.46 dex from the nearest experiment box, experiment 12" in " ".join(out.split())
    out = CliRunner().invoke(main, [command, "1e-3", "1", "200", "0.15", "0.64"]).stdout
    assert "support: inside the box of experiment 17 (Table 1, panel pC)" in out
    out = CliRunner().invoke(main, [command, "1e-3", "1e-3", "10", "0.64", "0.64"]).stdout
    assert "support: no Table 1 experiment on panel cc" in out


def test_batch_records_have_no_support_key(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("m1,m2,v,phi1,phi2\n1e-3,1,200,0.15,0.64\n1e-7,1,150,0.15,0.64\n")
    for command in ("classify", "outcome"):
        r = CliRunner().invoke(main, [command, "--input", str(src), "--jsonl"])
        assert r.exit_code == 0, r.output
        recs = [json.loads(line) for line in r.stdout.splitlines() if line.strip()]
        assert len(recs) == 2 and all("support" not in rec for rec in recs), command

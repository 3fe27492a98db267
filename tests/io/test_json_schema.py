"""Every JSON output validates against the shipped JSON Schema of its record kind."""

import json

import numpy as np
import pytest
from click.testing import CliRunner
from jsonschema import Draft202012Validator
from referencing import Registry, Resource

from dustmap.cli import main
from dustmap.schemas import SCHEMA_FILES, schema_path

CASES = [  # one collision per outcome label and a probabilistic one of each kind
    (1e-6, 1e-6, 0.1, 0.15, 0.15), (1e-3, 1e-3, 10, 0.15, 0.15), (1e-2, 1e4, 250, 0.15, 0.15),
    (1e-3, 1, 200, 0.15, 0.64), (1, 1, 50, 0.3, 0.3), (1e-3, 1e4, 50, 0.15, 0.15), (1, 1, 500, 0.15, 0.15),
    (1e-3, 1e4, 1000, 0.15, 0.15), (1e-3, 2e-3, 500, 0.64, 0.15), (1e-7, 1, 100, 0.15, 0.64), (1e-3, 1e4, 30, 0.64, 0.15),
]


@pytest.fixture(scope="module")
def validators():
    docs = {name: json.loads(schema_path(name).read_text()) for name in SCHEMA_FILES}
    registry = Registry().with_resources(
        [(d["$id"], Resource.from_contents(d)) for d in docs.values()]
        + [(SCHEMA_FILES[n], Resource.from_contents(d)) for n, d in docs.items()]
    )
    for d in docs.values():
        Draft202012Validator.check_schema(d)
    return {name: Draft202012Validator(d, registry=registry) for name, d in docs.items()}


def run(*args):
    r = CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)
    assert r.exit_code == 0, r.output
    return r.output


def _valid(validators, rec, schema):
    assert rec["schema"] == schema
    errors = sorted(validators[schema].iter_errors(rec), key=str)
    assert not errors, errors[0]


@pytest.mark.parametrize("cmd,schema", [("classify", "dustmap-classify/1"), ("outcome", "dustmap-outcome/1")])
def test_single_collision_json(validators, cmd, schema):
    labels = set()
    for case in CASES:
        rec = json.loads(run(cmd, *case, "--format", "json"))
        _valid(validators, rec, schema)
        labels |= {o["label"] for o in rec["outcomes"]}
        assert json.loads(run(cmd, *case, "--jsonl")) == rec
    assert labels == {"S1", "S2", "S3", "S4", "B1", "B2", "F1", "F2", "F3"}


@pytest.mark.parametrize("cmd,schema", [("classify", "dustmap-classify/1"), ("outcome", "dustmap-outcome/1")])
@pytest.mark.parametrize("echo,support", [(True, False), (False, False), (True, True)])
def test_batch_json_and_jsonl(validators, tmp_path, cmd, schema, echo, support):
    src = tmp_path / "in.csv"
    src.write_text("m1,m2,v,phi1,phi2\n" + "".join(",".join(map(str, c)) + "\n" for c in CASES))
    extra = ([] if echo else ["--no-echo"]) + (["--support"] if support else [])
    recs = json.loads(run(cmd, "--input", src, "--format", "json", *extra))
    lines = [json.loads(x) for x in run(cmd, "--input", src, "--jsonl", *extra).splitlines()]
    assert recs == lines and [r["row"] for r in recs] == list(range(1, len(CASES) + 1))
    for rec in recs:
        _valid(validators, rec, schema)
        assert ("input" in rec) == echo and ("support" in rec) == support


def test_schema_rejects_a_broken_record(validators):
    rec = json.loads(run("classify", *CASES[0], "--format", "json"))
    bad = {**rec, "outcomes": [{**rec["outcomes"][0], "label": "S9"}]}
    assert list(validators["dustmap-classify/1"].iter_errors(bad))
    assert list(validators["dustmap-classify/1"].iter_errors({k: v for k, v in rec.items() if k != "params"}))
    assert np.isfinite(rec["outcomes"][0]["probability"])

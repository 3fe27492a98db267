"""Outcome records built column-wise (dustmap.io.outcomelines) equal json.dumps of the per-record dicts, byte for byte."""

import json

import numpy as np
import pytest

import dustmap
from batch_samples import sample
from dustmap.io import jsonlines, textrows
from dustmap.io.meta import meta, meta_json
from dustmap.io.outcomelines import outcome_jsonl
from dustmap.io.records import outcome_record


def _lines(o, params, start, meta_text, echo, support):
    passes = outcome_jsonl(o, params, start, meta_text, echo, support)
    return b"\n".join(head + body for head, body in passes).decode("ascii").split("\n")


@pytest.mark.parametrize("echo,support", [(True, False), (False, False), (True, True), (False, True)])
def test_outcome_lines_are_json_dumps_of_the_records(params, echo, support, monkeypatch):
    monkeypatch.setattr(jsonlines, "ROWS_PER_PASS", 1500)  # several passes and a short last one
    monkeypatch.setattr(textrows, "ROWS_PER_PASS", 1500)
    arrays = sample(6000, 4)
    arrays[0][:3], arrays[1][:3], arrays[2][:3], arrays[3][:3], arrays[4][:3] = (
        [1e-3, 2e-4, 1e-3], [0.1, 1e-6, 5e-2], [10.0, 50.0, 50.0], [0.7, 0.6, 0.15], [0.7, 0.1, 0.15])  # B1 breakup, alt B1, S2/B2
    o = dustmap.outcome(*arrays, params)
    c = o.classification
    entries = [e for i in range(len(c)) for e in c.outcomes(i)]
    assert {e["label"] for e in entries} == set(dustmap.LABELS)  # every outcome, with products of every kind
    assert {"breakup"} <= {e["variant"] for e in entries}
    fast = _lines(o, params, 11, meta_json("outcome", params), echo, support)
    m = meta("outcome", params)
    slow = [json.dumps(outcome_record(o, params, i, m, 11 + i, echo, support), allow_nan=False) for i in range(len(c))]
    assert len(fast) == len(slow)
    for i, (a, b) in enumerate(zip(fast, slow)):
        assert a == b, i


def test_without_meta_and_rows(params):
    o = dustmap.outcome(*sample(300, 5), params)
    slow = [json.dumps(outcome_record(o, params, i, None, None, True, False)) for i in range(300)]
    assert _lines(o, params, None, None, True, False) == slow


def test_the_outcome_command_writes_the_records(tmp_path, params):
    from dustmap.cli import main

    arrays = sample(3000, 6)
    src = tmp_path / "in.npz"
    np.savez(src, **dict(zip(("m1", "m2", "v", "phi1", "phi2"), arrays)))
    out = tmp_path / "out.jsonl"
    main(["outcome", "--input", str(src), "-o", str(out), "-q", "--chunk-size", "1000"], standalone_mode=False)
    lines = out.read_text().splitlines()
    o = dustmap.outcome(*arrays, dustmap.load_params())
    m = meta("outcome", dustmap.load_params())
    assert lines == [json.dumps(outcome_record(o, dustmap.load_params(), i, m, 1 + i), allow_nan=False) for i in range(3000)]

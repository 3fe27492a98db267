"""Red-team cases of ``dustmap check`` (issue 12): hand-edited, truncated, reordered stored outputs.

Before the fixes: a JSON-lines file cut in the middle of a record, a CSV row
cut short or with an extra field, a non-number stored input, an .npz code
outside its legend were tracebacks; a CSV row cut short, reordered or
renumbered records, a record claiming another parameter set or schema than
the first one, and an .npz whose legends were changed all "agreed"; "1_0" and
"nan" in a stored CSV input were read as numbers; a BOM made a file unusable.
"""

from __future__ import annotations

import json
import re
import zipfile
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap.cli import main

ROWS = "m1,m2,v,phi1,phi2\n1e-3,1e-3,10,0.15,0.15\n1,1,50,0.3,0.3\n1e-3,1,200,0.15,0.64\n5.2e-8,9e-7,60,0.3,0.8\n"


def run(*args, input=None):
    return CliRunner().invoke(main, [str(a) for a in args], input=input, catch_exceptions=False)


@pytest.fixture
def stored(tmp_path):
    """name -> path of the outputs of classify and outcome in every format (the batch read from stdin)."""
    out = {f"{cmd}.{suffix}": tmp_path / f"{cmd}.{suffix}" for cmd in ("classify", "outcome") for suffix in ("csv", "json", "jsonl", "npz")}
    for name, path in out.items():
        assert run(name.split(".")[0], "--input", "-", "-o", path, input=ROWS).exit_code == 0
    return out


def edited(path: Path, edit) -> Path:
    new = path.with_name("edited" + path.suffix)
    new.write_text(edit(path.read_text(encoding="utf-8")), encoding="utf-8")
    return new


def unusable(r, *words):
    assert r.exit_code == 2 and r.output.startswith("Error: ") and r.output.count("\n") == 1, r.output
    for w in words:
        assert w in r.output, (w, r.output)


def differs(r, *words):
    assert r.exit_code == 1 and "Traceback" not in r.output, r.output
    for w in words:
        assert w in r.output, (w, r.output)


# --------------------------------------------------------------------------
# JSON and JSON lines
# --------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["classify.jsonl", "outcome.jsonl"])
def test_jsonl_cut_in_a_record(stored, name):
    unusable(run("check", edited(stored[name], lambda t: t[:-40])), "record 4 is not JSON", "cut short")


def test_json_array_cut_short_or_with_trailing_text(stored):
    unusable(run("check", edited(stored["classify.json"], lambda t: t[: t.rindex("]")])), "no closing ']'")
    unusable(run("check", edited(stored["classify.json"], lambda t: t + '{"x": 1}\n')), "text after the closing ']'")


def test_records_reordered_renumbered_or_repeated(stored):
    lines = stored["classify.jsonl"].read_text().splitlines(True)
    differs(run("check", edited(stored["classify.jsonl"], lambda t: "".join([lines[1], lines[0]] + lines[2:]))),
            "row 1: row: stored 2, now 1", "row 2: row: stored 1, now 2")
    differs(run("check", edited(stored["classify.jsonl"], lambda t: t.replace('"row": 2,', '"row": 7,'))), "row 2: row: stored 7, now 2")
    differs(run("check", edited(stored["classify.jsonl"], lambda t: t + lines[0])), "row 5: row: stored 1, now 5", "5 records checked, 1 differ")


@pytest.mark.parametrize(
    "old,new,field",
    [
        ('"overrides": {}', '"overrides": {"epsilon": 0.2}', "params.overrides.epsilon: stored 0.2, now null"),
        ('"digest": "sha256:', '"digest": "sha256:0', "params.digest"),
        ('"schema": "dustmap-classify/1"', '"schema": "dustmap-outcome/1"', "schema: stored 'dustmap-outcome/1', now 'dustmap-classify/1'"),
    ],
)
def test_a_record_claiming_other_meta_than_the_first(stored, old, new, field):
    lines = stored["classify.jsonl"].read_text().splitlines(True)
    lines[2] = lines[2].replace(old, new, 1)
    differs(run("check", edited(stored["classify.jsonl"], lambda t: "".join(lines))), f"row 3: {field}", "1 differ")


@pytest.mark.parametrize("value,words", [('"x"', "record 1: the stored input is not five numbers"), ("NaN", "record 1: the stored input cannot be recomputed: m1 must be finite"), ("-1", "m1 must be > 0")])
def test_stored_inputs_that_are_not_collisions(stored, value, words):
    unusable(run("check", edited(stored["outcome.jsonl"], lambda t: t.replace('"m1": 0.001', f'"m1": {value}', 1))), words)


def test_bom_and_crlf_are_read_like_a_file(stored):
    for name in ("classify.jsonl", "classify.csv", "outcome.json"):
        r = run("check", edited(stored[name], lambda t: "\ufeff" + t.replace("\n", "\r\n")))
        assert r.exit_code == 0 and "all agree" in r.output, (name, r.output)


def test_over_long_line_is_refused_not_read(stored, tmp_path):
    from dustmap.io.csvin import MAX_LINE_CHARS

    big = tmp_path / "big.jsonl"
    big.write_text(stored["classify.jsonl"].read_text() + "x" * (MAX_LINE_CHARS + 10))
    unusable(run("check", big), "line 5 is longer than")


# --------------------------------------------------------------------------
# CSV
# --------------------------------------------------------------------------
@pytest.mark.parametrize(
    "edit,words",
    [
        (lambda t: t[:-30], ["row 4 has", "fields, the header 15", "cut short"]),  # was "all agree"
        (lambda t: t.replace("true,true\n", "true,true,extra\n", 1), ["row 1 has 16 fields, the header 15"]),  # was "all agree"
        (lambda t: t + "1,2\n", ["row 5 has 2 fields"]),  # was an IndexError traceback
        (lambda t: t + "x,1,1,1,1,pp,S2,1.0,,0.0,green,,0.0,true,true\n", ["row 5: column 'm1': 'x' is not a number"]),  # ValueError
        (lambda t: t.replace("\n0.001,", "\n1_0,", 1), ["row 1: column 'm1': '1_0' is not a number"]),  # was read as 10
        (lambda t: t.replace("\n0.001,", "\nnan,", 1), ["row 1: column 'm1': 'nan' is not a number"]),
        (lambda t: t.replace("\n0.001,", '\n"' + "9" * 200_000 + '",', 1), ["malformed CSV at line 3", "field larger than field limit"]),
    ],
)
def test_csv_rows_cut_short_or_edited(stored, edit, words):
    unusable(run("check", edited(stored["classify.csv"], edit)), *words)


def test_csv_output_cells_are_numbers_one_way(stored):
    lines = stored["classify.csv"].read_text().splitlines(True)
    lines[2] = lines[2].replace(",1.0,,0.0,", ",1_0,,0.0,", 1)  # probability "1_0": not the number 1.0 (nor 10)
    differs(run("check", edited(stored["classify.csv"], lambda t: "".join(lines))), "row 1: probability: stored '1_0', now '1.0'")


# --------------------------------------------------------------------------
# .npz
# --------------------------------------------------------------------------
def _resave(path: Path, **change) -> Path:
    with np.load(path) as d:
        arrays = {k: d[k] for k in d.files}
    arrays.update(change)
    new = path.with_name("edited.npz")
    np.savez(new, **{k: v for k, v in arrays.items() if v is not None})
    return new


def test_npz_codes_outside_the_legend(stored):
    # code 50 of an int8 label, 900 of an int64 type: IndexError tracebacks before
    differs(run("check", _resave(stored["classify.npz"], label=np.array([50, 3, 3, 3], np.int8))), "row 1: label: stored 'code 50', now 'S2'")
    differs(run("check", _resave(stored["classify.npz"], type=np.array([300, 600, 900, 1200]))), "row 1: type: stored 'code 300'")


def test_npz_legends_are_checked(stored):
    r = run("check", _resave(stored["classify.npz"], label_legend=np.array(["X"] * 10)))
    differs(r, 'label_legend: stored ["X", "X"')
    differs(run("check", _resave(stored["classify.npz"], growth_legend=None)), "growth_legend: missing")


def test_npz_flags_and_codes_are_exact(stored):
    differs(run("check", _resave(stored["classify.npz"], first_is_projectile=np.array([2, 1, 1, 1], np.uint8))), "row 1: first_is_projectile")
    differs(run("check", _resave(stored["classify.npz"], label=np.array([1.5, 4, 3, 1]))), "row 1: label")  # 1.5 is not code 1


def test_npz_meta_member_is_bounded(stored, tmp_path):
    big = _resave(stored["classify.npz"], meta=np.array("x" * (2 << 20)))
    unusable(run("check", big), "member 'meta' is larger than 1024 KiB")


def test_npz_meta_twice(stored):
    src = stored["classify.npz"]
    dup = src.with_name("dup.npz")
    dup.write_bytes(src.read_bytes())
    with zipfile.ZipFile(dup, "a") as z, pytest.warns(UserWarning, match="Duplicate name"):
        z.writestr("meta.npy", zipfile.ZipFile(src).read("meta.npy"))
    unusable(run("check", dup), "member 'meta' appears more than once")


# --------------------------------------------------------------------------
# the recorded parameter set
# --------------------------------------------------------------------------
REPO = Path(__file__).resolve().parents[2]


def test_recorded_parameter_file_that_moved(tmp_path, monkeypatch):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    (a / "mine.yaml").write_text((REPO / "configs" / "guettler2010.yaml").read_text().replace("value: 0.05,", "value: 0.06,"))
    (a / "in.csv").write_text(ROWS)
    monkeypatch.chdir(a)
    assert run("classify", "--input", "in.csv", "-o", "out.jsonl", "--params", "mine.yaml").exit_code == 0
    for name in ("out.jsonl", "mine.yaml"):
        (a / name).rename(b / name)
    monkeypatch.chdir(tmp_path)
    r = run("check", b / "out.jsonl")  # found beside the checked file
    assert r.exit_code == 0 and "parameter set mine.yaml" in r.output, r.output
    (b / "mine.yaml").unlink()
    unusable(run("check", b / "out.jsonl"), "the recorded parameter file 'mine.yaml' is not a file here", "pass --params")


def test_recorded_parameter_file_that_is_a_fifo_or_device(stored, tmp_path):
    import os
    import subprocess
    import sys

    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    for target in (fifo, "/dev/zero"):
        f = edited(stored["classify.jsonl"], lambda t: t.replace('"name": "guettler2010"', f'"name": "{target}"'))
        # a recorded FIFO blocked the check for ever (a file someone else wrote can name anything)
        r = subprocess.run([sys.executable, "-m", "dustmap", "check", str(f)], capture_output=True, text=True, timeout=60,
                           env={**os.environ, "PYTHONPATH": str(REPO)})
        assert r.returncode == 2 and "is not a file here" in r.stderr, r.stderr


@pytest.mark.parametrize("params", ['"x"', "[1]", "null", '{"name": 5}'])
def test_recorded_parameter_set_malformed(stored, params):
    # "params": "x" was an AttributeError traceback
    f = edited(stored["classify.jsonl"], lambda t: re.sub(r'"params": \{"name": [^{}]*\{[^{}]*\}, "digest": "[^"]*"\}', f'"params": {params}', t))
    unusable(run("check", f), "the recorded parameter set is malformed")


@pytest.mark.parametrize("name", ["outcome.jsonl", "outcome.json", "outcome.csv"])
def test_check_chunks_are_bounded_by_characters(stored, monkeypatch, name):
    # chunks were --chunk-size records whatever their length: 100000 lines of up to 1 MiB each
    from dustmap.io import checkread, csvin

    calls = []
    real = checkread._compute
    monkeypatch.setattr(checkread, "_compute", lambda *a, **k: calls.append(1) or real(*a, **k))
    monkeypatch.setattr(csvin, "CHUNK_CHARS", 100)  # less than an outcome record: one record per chunk
    r = run("check", stored[name])
    assert r.exit_code == 0 and "4 records checked, all agree" in r.output, r.output
    assert len(calls) == 4


def test_npz_members_in_another_order(stored):
    # np.savez(**dict(sorted(...))) of a dustmap output was "not the columns of classify"
    with np.load(stored["classify.npz"]) as d:
        arrays = {k: d[k] for k in sorted(d.files)}
    resaved = stored["classify.npz"].with_name("sorted.npz")
    np.savez(resaved, **arrays)
    r = run("check", resaved)
    assert r.exit_code == 0 and "4 records checked, all agree" in r.output, r.output


def test_npz_with_infinite_support_distances_checks_quietly(tmp_path):
    # a support distance is inf where a panel has no experiment: inf - inf printed a RuntimeWarning in every check
    out = tmp_path / "s.npz"
    rows = "m1,m2,v,phi1,phi2\n1,1,100,0.8,0.8\n1e-3,1,200,0.15,0.64\n"  # cc: no experiment in the panel
    assert run("outcome", "--input", "-", "--support", "-o", out, input=rows).exit_code == 0
    assert np.isinf(np.load(out)["support_distance_dex"]).any()
    r = run("check", out)  # warnings are errors in this suite
    assert r.exit_code == 0 and "2 records checked, all agree" in r.output, r.output

"""Red-team cases of parameter files and --params/--set/--rm (issue 12), kept as tests.

Before the fixes: ``!!int 0x10`` or a 5000-digit integer in a parameter file
(or in a stored output's recorded overrides, read by ``dustmap check``) were
ValueError tracebacks; ``!!float 1:45:20.0`` was sexagesimal 6320 and
``!!float 6_320`` 6320; ``--set G=1 --set G=2`` and ``--set r_m=100 --rm 20``
silently kept the last value; ``--params ''`` said "." is a directory; a
parameter file with 100k polygon vertices hung the load.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap.cli import main

REPO = Path(__file__).resolve().parents[2]
BASE = (REPO / "configs" / "guettler2010.yaml").read_text()
ONE = ["1e-3", "1", "200", "0.15", "0.64"]


def run(*args, input=None):
    return CliRunner().invoke(main, [str(a) for a in args], input=input, catch_exceptions=False)


def one_line_error(r, *words, code=1):
    assert r.exit_code == code and r.output.startswith("Error: ") and r.output.count("\n") == 1, r.output
    for w in words:
        assert w in r.output, (w, r.output)


def param_file(tmp_path, old, new) -> Path:
    assert old in BASE
    f = tmp_path / "p.yaml"
    f.write_text(BASE.replace(old, new, 1))
    return f


@pytest.mark.parametrize(
    "value,words",
    [
        ("!!int 0x18b0", "'0x18b0' is not a decimal integer"),  # a ValueError traceback
        ("!!int 0o12", "'0o12' is not a decimal integer"),
        ("!!float 1:45:20.0", "'1:45:20.0' is not a decimal number"),  # was 6320 (sexagesimal)
        ("!!float 6_320", "'6_320' is not a decimal number"),  # was 6320
        ("1" * 5000, "parameter 'G' must be finite, got inf"),  # a ValueError traceback (int digits limit)
        ("!!python/object/apply:os.system [echo]", "could not determine a constructor"),
        ("!!binary aGVsbG8=", "parameter 'G' must be a number, got b'hello'"),
        ("!!set {a, b}", "parameter 'G' must be a number"),
        ("!!timestamp 2001-12-14", "parameter 'G' must be a number, got datetime.date(2001, 12, 14)"),
    ],
)
def test_tagged_values_in_a_parameter_file(tmp_path, value, words):
    f = param_file(tmp_path, "value: 6320.0", f"value: {value}")
    one_line_error(run("classify", *ONE, "--params", f), words)


def test_merge_keys_are_not_merged(tmp_path):
    f = param_file(tmp_path, "G:       {value: 6320.0,", "G:       {<<: {value: 6320.0},")
    one_line_error(run("classify", *ONE, "--params", f), "parameter 'G' is a mapping without 'value'")


def test_huge_polygon_is_refused_quickly(tmp_path):
    n = 5000  # 12.5M vertex pairs for the one-line check: seconds before the bound, a hang at 100k
    v = ",".join(str(10 + k % 7) for k in range(n))
    m = ",".join(f"1e-{6 + k % 3}" for k in range(n))
    f = tmp_path / "p.yaml"
    f.write_text(re.sub(r"exp18_polygon_m: \{value: \[[^]]*\]", f"exp18_polygon_m: {{value: [{m}]",
                        re.sub(r"exp18_polygon_v: \{value: \[[^]]*\]", f"exp18_polygon_v: {{value: [{v}]", BASE)))
    one_line_error(run("classify", *ONE, "--params", f), f"needs 3 to 1000 vertices, got {n}")


def test_recorded_overrides_of_a_stored_output_are_read_as_parameters(tmp_path):
    out = tmp_path / "o.jsonl"
    assert run("classify", "--input", "-", "-o", out, input="m1,m2,v,phi1,phi2\n1e-3,1,200,0.15,0.64\n").exit_code == 0
    for bad, words in (('"!!int 0x10"', "'0x10' is not a decimal integer"), ("1" * 5000, "not a dustmap JSON output")):
        edited = tmp_path / "e.jsonl"
        edited.write_text(out.read_text().replace('"overrides": {}', f'"overrides": {{"G": {bad}}}'))
        one_line_error(run("check", edited), words, code=2)


def test_a_key_given_twice_on_the_command_line(tmp_path):
    one_line_error(run("classify", *ONE, "--set", "G=1", "--set", "G=2"), "--set: parameter 'G' is given twice ('1' and '2')")
    for cmd, code in ((["classify", *ONE], 1), (["params"], 1), (["check", tmp_path / "x.jsonl"], 2)):
        one_line_error(run(*cmd, "--set", "r_m=100", "--rm", "20"), "--rm 20 and --set r_m=100 give r_m twice", code=code)
    # dustmap check: a bad parameter option is "cannot be checked" (2), not "differs" (1)
    one_line_error(run("check", tmp_path / "x.jsonl", "--set", "epsilon=2"), "'epsilon' must lie in", code=2)
    r = run("classify", *ONE, "--set", "r_m=100", "--format", "json")
    assert json.loads(r.output)["params"]["overrides"] == {"r_m": 100.0}


def test_empty_parameter_set_name():
    one_line_error(run("classify", *ONE, "--params", ""), "the parameter set is an empty name")


def test_numbers_from_numpy_in_library_overrides_match_the_cli():
    from dustmap import load_params

    lib = load_params(overrides={"epsilon": np.float32(0.25)}).digest()
    cli = json.loads(run("classify", *ONE, "--set", "epsilon=0.25", "--format", "json").output)["params"]["digest"]
    assert lib == cli


@pytest.mark.parametrize("cmd,code", [(["classify", *ONE], 2), (["outcome", *ONE], 2), (["params"], 2), (["check", "x.jsonl"], 2)])
def test_rm_beyond_the_range_of_r_m(cmd, code):
    # --rm 1e6 passed the ">= 1" check and was a ParameterError traceback from Params.replace; params showed it unchecked
    one_line_error(run(*cmd, "--rm", "1e6"), "Invalid value for '--rm': parameter 'r_m' must lie in [1, 100000], got 1e+06", code=code)
    assert "r_m                    50 " in run("params", "--rm", "50").output

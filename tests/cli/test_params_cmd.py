"""`dustmap params` and named parameter sets on the command line."""

import json

from click.testing import CliRunner

from dustmap.cli import main
from dustmap.model.parameters import PARAMETERS


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def test_list_names_the_shipped_sets():
    r = run("params", "--list")
    assert r.exit_code == 0
    assert r.output.startswith("guettler2010: Table 2 of Güttler et al. (2010)")
    assert json.loads(run("params", "--list", "--format", "json").output)["guettler2010"].startswith("Table 2")


def test_show_every_parameter_with_unit_and_meaning():
    r = run("params")
    assert r.exit_code == 0
    lines = r.output.splitlines()
    assert lines[0].startswith("parameter set: ") and lines[0].endswith("guettler2010.yaml")
    assert len(lines) == 1 + len(PARAMETERS)
    assert any(line.startswith("epsilon ") and " 0.05  -- " in line for line in lines)
    assert any(line.startswith("v_frag ") and "100 cm s^-1" in line for line in lines)


def test_show_json_with_overrides():
    d = json.loads(run("params", "--set", "epsilon=0.2", "--rm", "100", "--format", "json").output)
    assert d["parameters"]["epsilon"] == 0.2 and d["parameters"]["r_m"] == 100.0
    assert d["parameters"]["exp18_polygon_v"] == [100.0, 70.0, 800.0, 200.0, 200.0, 17.0]
    assert d["source"].endswith("(+ overrides)")


def test_params_by_name_in_every_command(tmp_path):
    a = json.loads(run("classify", 1e-3, 1e-3, 20, 0.15, 0.15, "--params", "guettler2010", "--format", "json").output)
    b = json.loads(run("classify", 1e-3, 1e-3, 20, 0.15, 0.15, "--format", "json").output)
    assert a == b
    r = run("map", "--panel", "pp", "-o", tmp_path / "x.png", "--params", "guettler2010", "--resolution", 20, "--dpi", 40)
    assert r.exit_code == 0, r.output


def test_bad_set_options_one_line():
    for args in (("params", "--list", "--set", "epsilon=1"), ("params", "--params", "nope_set"), ("params", "--set", "bogus=1")):
        r = run(*args)
        assert r.exit_code != 0 and r.output.startswith("Error: ") and r.output.count("\n") == 1, (args, r.output)


def test_group_usage_errors_are_one_line():
    for args in (("foo",), ("--bogus",), ("classify", "--bogus")):
        r = run(*args)
        assert r.exit_code == 2 and r.output.startswith("Error: ") and r.output.count("\n") == 1, (args, r.output)
    r = run()
    assert "Commands:" in r.output and "check" in r.output  # no arguments: the help

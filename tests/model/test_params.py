"""Parameter sets: the default file, validation messages, overrides, packaging."""

import math
import shutil
import textwrap

import pytest
import yaml

from dustmap.model.params import PARAM_SPECS, ParameterError, default_params_path, load_params, parse_set_options


def test_default_set_holds_table2(params):
    # Table 2 of Güttler et al. (2010), value by value
    table2 = {
        "a0": 0.75e-4, "m0": 3.18e-12, "rho0": 2.0, "E0": 2.2e-8, "F_roll": 1e-4,
        "epsilon": 0.05, "G": 6320.0, "T": 1e4, "phi_c": 0.40, "gamma": 8.3e-3,
        "E_t": 3.5e4, "E_min": 3.1e-2, "phi_1": 0.12, "phi_2": 0.58, "Delta": 0.58,
        "p_m": 1.3e4, "f_c": 0.79, "nu_0": 850.0, "lambda_frag": -1.4,
    }
    for key, value in table2.items():
        assert getattr(params, key) == pytest.approx(value, rel=1e-15), key
    assert 10 <= params.r_m <= 1000


def test_default_set_holds_fixed_numbers(params):
    assert (params.v_frag, params.v_erosion_porous, params.v_erosion_compact) == (100.0, 350.0, 2500.0)
    assert (params.pP_s2_mass_max, params.pP_b2_mass_min) == (1e-4, 0.1)
    assert params.s4_transfer_fraction == 0.023
    assert params.p_frag_b1 == 1e-4
    assert params.compaction_factor == 1.5
    assert params.erosion_porous_coeff == pytest.approx(6 / 80, rel=1e-15)
    assert params.erosion_compact_coeff == pytest.approx(8 / 550, rel=1e-15)
    assert params.exp18_polygon_v == (100.0, 70.0, 800.0, 200.0, 200.0, 17.0)
    assert params.exp18_polygon_m == (1.6e-4, 5e-7, 1e-7, 8e-10, 1e-8, 1e-8)
    # lambda = 3 kappa - 4 (Sect. 2.2.1)
    assert 3 * params.kappa - 4 == pytest.approx(params.lambda_frag)


def test_every_entry_has_unit_and_source():
    doc = yaml.safe_load(default_params_path().read_text())
    assert set(doc["parameters"]) == set(PARAM_SPECS)
    for key, entry in doc["parameters"].items():
        assert set(entry) == {"value", "unit", "source"}, key
        assert entry["source"], key


def _write(tmp_path, params_text, name="p.yaml"):
    f = tmp_path / name
    f.write_text(params_text)
    return f


def _full_file_with(tmp_path, key, value):
    doc = yaml.safe_load(default_params_path().read_text())
    if value is _DELETE:
        del doc["parameters"][key]
    else:
        doc["parameters"][key] = value
    f = tmp_path / "custom.yaml"
    f.write_text(yaml.safe_dump(doc))
    return f


_DELETE = object()


def test_user_file_round_trip(tmp_path):
    f = _full_file_with(tmp_path, "epsilon", 0.2)
    p = load_params(f)
    assert p.epsilon == 0.2 and p.source == str(f)


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("epsilon", -0.1, "parameter 'epsilon' must lie in [0.001, 1], got -0.1"),
        ("G", 0.0, "parameter 'G' must lie in [1, 1e+12], got 0"),
        ("G", "soft", "parameter 'G' must be a number"),
        ("phi_c", 1.5, "parameter 'phi_c' must lie in [0.05, 0.95], got 1.5"),
        ("r_m", 0.5, "parameter 'r_m' must lie in [1, 100000], got 0.5"),
        ("s2_phi", "max", "parameter 's2_phi' must be one of"),
        ("exp18_polygon_v", [1.0, 2.0], "needs 3 to 1000 vertices"),
        ("E0", True, "parameter 'E0' must be a number"),
        ("a0", {"unit": "cm"}, "mapping without 'value'"),
        ("a0", _DELETE, "missing parameter key 'a0'"),
        ("lambda_frag", -5.0, "parameter 'lambda_frag' must lie in (-4, 0)"),
    ],
)
def test_bad_values_are_named(tmp_path, key, value, message):
    f = _full_file_with(tmp_path, key, value)
    with pytest.raises(ParameterError) as exc:
        load_params(f)
    text = str(exc.value)
    assert message in text
    assert str(f) in text
    assert "\n" not in text


def test_unknown_key_named(tmp_path):
    doc = yaml.safe_load(default_params_path().read_text())
    doc["parameters"]["epsilonn"] = 0.1
    f = tmp_path / "typo.yaml"
    f.write_text(yaml.safe_dump(doc))
    with pytest.raises(ParameterError, match=r"unknown parameter key 'epsilonn'"):
        load_params(f)


@pytest.mark.parametrize(
    "text, message",
    [
        ("parameters: [1, 2", "malformed YAML"),
        ("- just\n- a list\n", "top level must be a mapping"),
        ("parameters: 3\n", "'parameters' must be a mapping"),
        ("colour: red\nparameters: {}\n", "unknown top-level key 'colour'"),
    ],
)
def test_malformed_files(tmp_path, text, message):
    f = _write(tmp_path, textwrap.dedent(text))
    with pytest.raises(ParameterError, match=message):
        load_params(f)


def test_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="parameter file not found"):
        load_params(tmp_path / "nope.yaml")


def test_yaml_is_loaded_safely(tmp_path):
    f = _write(tmp_path, "parameters: !!python/object/apply:os.system ['echo hacked']\n")
    with pytest.raises(ParameterError, match="malformed YAML"):
        load_params(f)


def test_overrides_on_default():
    p = load_params(overrides={"epsilon": "0.2", "r_m": 100})
    assert p.epsilon == 0.2 and p.r_m == 100.0
    assert load_params().epsilon == 0.05  # the default set is untouched
    # YAML 1.1 reads 1e-4 as a string; accepted as the number it is
    assert load_params(overrides={"p_frag_b1": "1e-3"}).p_frag_b1 == 1e-3


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"epsilom": "0.2"}, "unknown parameter key 'epsilom'"),
        ({"epsilon": "abc"}, "parameter 'epsilon' must be a number"),
        ({"phi_c": "0"}, "parameter 'phi_c' must lie in [0.05, 0.95], got 0"),
        ({"T": "nan"}, "parameter 'T' must be"),
    ],
)
def test_bad_overrides(overrides, message):
    with pytest.raises(ParameterError) as exc:
        load_params(overrides=overrides)
    assert message in str(exc.value)


def test_parse_set_options():
    assert parse_set_options(["epsilon=0.2", " r_m = 100"]) == {"epsilon": "0.2", "r_m": "100"}
    with pytest.raises(ParameterError, match="expected KEY=VALUE"):
        parse_set_options(["epsilon"])
    with pytest.raises(ParameterError, match="unknown parameter key 'bogus'"):
        parse_set_options(["bogus=1"])


def test_replace_validates(params):
    assert params.replace(epsilon=0.2).epsilon == 0.2
    with pytest.raises(ParameterError):
        params.replace(epsilon=2.0)
    with pytest.raises(ParameterError, match="unknown parameter key"):
        params.replace(nonsense=1)
    assert math.isclose(params.replace(lambda_frag=-1.0).kappa, 1.0)


def test_duplicate_key_rejected(tmp_path):
    # plain PyYAML silently keeps the last of two equal keys
    f = _write(tmp_path, "parameters:\n  epsilon: 0.1\n  epsilon: 0.2\n")
    with pytest.raises(ParameterError, match=r"line 3 \(duplicate key 'epsilon'\)"):
        load_params(f)


def test_schema_checked(tmp_path):
    doc = yaml.safe_load(default_params_path().read_text())
    doc["schema"] = "other/2"
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(doc))
    with pytest.raises(ParameterError, match="schema must be 'dustmap-params/1'"):
        load_params(f)


def test_units_must_be_dustmaps(tmp_path):
    # no unit conversion is done: a different stated unit is an error, not a silent misreading
    f = _full_file_with(tmp_path, "a0", {"value": 7.5e-7, "unit": "m", "source": "x"})
    with pytest.raises(ParameterError, match=r"parameter 'a0' is given in 'm' but dustmap expects 'cm'"):
        load_params(f)
    f = _full_file_with(tmp_path, "a0", {"value": 7.5e-5, "unit": "cm"})
    assert load_params(f).a0 == 7.5e-5


# ---------------------------------------------------------------------------
# each parameter declared once; named sets; one load per process
# ---------------------------------------------------------------------------
def test_params_fields_are_the_declaration():
    import dataclasses

    from dustmap.model.parameters import PARAMETERS
    from dustmap.model.params import Params

    names = [f.name for f in dataclasses.fields(Params)]
    assert names == [s.name for s in PARAMETERS] + ["source", "name", "overrides"]
    for s in PARAMETERS:  # every parameter documented in the generated class docstring, with its unit
        assert f"{s.name} : " in Params.__doc__ and s.doc in Params.__doc__


def test_every_shipped_set_uses_the_declared_units():
    from dustmap.model.params import available_params, params_path

    assert "guettler2010" in available_params()
    for name in available_params():
        doc = yaml.safe_load(params_path(name).read_text())
        for key, entry in doc["parameters"].items():
            assert entry["unit"] == PARAM_SPECS[key].unit, (name, key)
        assert load_params(name).source == str(params_path(name))


def test_named_set_is_loaded_once_and_shared():
    p = load_params()
    assert load_params() is p
    assert load_params("guettler2010") is p
    q = load_params("guettler2010", {"epsilon": "0.2"})
    assert q.epsilon == 0.2 and p.epsilon == 0.05  # overrides never touch the shared set
    assert q == p.replace(epsilon=0.2)


def test_unknown_set_name_and_path_forms(tmp_path, monkeypatch):
    with pytest.raises(ParameterError, match="parameter file not found"):
        load_params("no_such_set")  # not shipped: taken as a (missing) file
    from dustmap.model.params import params_path

    with pytest.raises(ParameterError, match=r"unknown parameter set 'nope' \(shipped: guettler2010"):
        params_path("nope")
    # a file named like a shipped set is reached with a path
    monkeypatch.chdir(tmp_path)
    (tmp_path / "guettler2010").write_text(default_params_path().read_text().replace("value: 0.05,", "value: 0.2,"))
    assert load_params("guettler2010").epsilon == 0.05
    assert load_params("./guettler2010").epsilon == 0.2


def test_params_pickle_round_trip(params):
    import pickle

    q = pickle.loads(pickle.dumps(params))
    assert q == params and type(q) is type(params)


def test_params_is_immutable(params):
    import dataclasses

    with pytest.raises(dataclasses.FrozenInstanceError):
        params.epsilon = 0.2


def test_identity_names_the_set_its_overrides_and_a_digest_of_the_values(tmp_path):
    p = load_params()
    assert p.identity()["name"] == "guettler2010" and p.identity()["overrides"] == {}
    assert p.digest().startswith("sha256:") and len(p.digest()) == 7 + 64
    q = load_params(overrides={"epsilon": "0.2"}).replace(r_m=100)
    assert q.identity()["overrides"] == {"epsilon": 0.2, "r_m": 100.0}
    assert q.digest() != p.digest()
    # the digest is of the values only: the same values by another route give the same digest
    assert load_params(overrides={"epsilon": 0.05}).digest() == p.digest()
    f = tmp_path / "copy.yaml"
    f.write_text("# a comment\n" + default_params_path().read_text())
    c = load_params(f)
    assert c.identity()["name"] == str(f) and c.digest() == p.digest()
    # a one-ulp change moves it
    assert p.replace(epsilon=math.nextafter(0.05, 1)).digest() != p.digest()


def test_an_unreadable_file_in_the_configs_folder_is_no_shipped_set(tmp_path, monkeypatch):
    """available_params() skips it (was: a traceback from the API, and "cannot write output" from
    ``dustmap params --list``)."""
    from click.testing import CliRunner

    from dustmap.cli import main
    from dustmap.model import params as pm

    shutil.copy(default_params_path(), tmp_path / "other.yaml")
    (tmp_path / "folder.yaml").mkdir()
    (tmp_path / "latin1.yaml").write_bytes(b"schema: dustmap-params/1\nname: caf\xe9\n")
    monkeypatch.setattr(pm, "configs_dir", lambda: tmp_path)
    pm.available_params.cache_clear()
    try:
        assert pm.available_params() == ("other",)
        listed = CliRunner().invoke(main, ["params", "--list"])
        assert listed.exit_code == 0 and listed.output.startswith("other: "), listed.output
    finally:
        pm.available_params.cache_clear()

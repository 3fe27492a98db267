"""The one YAML and number reader (dustmap.io.yamlfile): numbers one way, bounded input, short messages."""

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from dustmap.io.yamlfile import _MAY_ALIAS, MAX_YAML_BYTES, parse_number, read_yaml_file, safe_yaml_load, short
from dustmap.model.params import ParameterError, load_params


@pytest.mark.parametrize(
    "text,value",
    [
        ("010", 10), ("7", 7), ("-3", -3), ("1e-4", 1e-4), ("-2.5", -2.5), (".5", 0.5), ("3.", 3.0), ("1E3", 1000.0),
        ("+4", 4),
        # YAML 1.1 forms stay text (octal, sexagesimal, underscores, hex, inf/nan, yes/no, dates)
        ("0o10", "0o10"), ("1:30", "1:30"), ("1_000", "1_000"), ("0x1F", "0x1F"), (".inf", ".inf"), (".nan", ".nan"),
        ("yes", "yes"), ("off", "off"), ("2001-12-14", "2001-12-14"),
        ("true", True), ("false", False), ("null", None), ("~", None),
    ],
)
def test_numbers_are_read_one_way(text, value):
    got = safe_yaml_load(f"a: {text}")["a"]
    assert got == value and type(got) is type(value)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        assert parse_number(text) == float(value)
    elif isinstance(value, str):
        assert parse_number(text) is None


def test_yaml_11_numbers_are_errors_not_other_numbers():
    for text in ("1:30", "0o10", "1_000", "0x10"):
        with pytest.raises(ParameterError, match=rf"parameter 'epsilon' must be a number, got '{text}'"):
            load_params(overrides={"epsilon": text})
    assert load_params(overrides={"v_frag": "010"}).v_frag == 10.0  # decimal, not octal 8


def test_anchors_and_aliases_are_refused(tmp_path):
    bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n" for p, c in zip("abcdefgh", "bcdefghi")
    )
    with pytest.raises(yaml.YAMLError, match="anchors are not allowed"):
        safe_yaml_load(bomb)
    f = tmp_path / "bomb.yaml"
    f.write_text("schema: dustmap-params/1\nparameters:\n  " + bomb.replace("\n", "\n  "))
    with pytest.raises(ParameterError, match=r"malformed YAML at line \d+ \(YAML anchors are not allowed\)"):
        load_params(f)
    with pytest.raises(yaml.YAMLError, match="aliases are not allowed"):
        safe_yaml_load("a: *undefined")


def test_size_limit_and_devices(tmp_path):
    big = tmp_path / "big.yaml"
    big.write_bytes(b"# " + b"x" * MAX_YAML_BYTES + b"\n")
    with pytest.raises(ParameterError, match="larger than 1024 KiB, not a parameter file"):
        load_params(big)
    with pytest.raises(ParameterError, match="/dev/zero: larger than 1024 KiB"):
        load_params("/dev/zero")  # would read forever
    with pytest.raises(ParameterError, match="is a directory"):
        read_yaml_file(tmp_path, "parameter file", ParameterError)


def test_bom_and_bad_encoding(tmp_path):
    f = tmp_path / "bom.yaml"
    f.write_bytes(b"\xef\xbb\xbfa: 1\n")
    assert read_yaml_file(f, "x", ParameterError) == {"a": 1}
    f.write_bytes(b"a: \xff\xfe\n")
    with pytest.raises(ParameterError, match=r"cannot read x \(UnicodeDecodeError\)"):
        read_yaml_file(f, "x", ParameterError)


def test_messages_quote_values_short():
    assert short("x" * 1000) == "'" + "x" * 56 + "..."
    assert len(short(list(range(1000)))) == 60
    with pytest.raises(ParameterError) as exc:
        load_params(overrides={"epsilon": "[" + ", ".join(["1"] * 5000) + "]"})
    assert len(str(exc.value)) < 200


def test_huge_integers_are_not_finite_numbers():
    with pytest.raises(ParameterError, match="parameter 'v_frag' must be finite"):
        load_params(overrides={"v_frag": "1" + "0" * 400})


_YAML_CHARS = "&*ab1 :-[]{},\"'#\n\t!?|>.\\\ufeff"


@settings(max_examples=3000, deadline=None)
@given(st.text(alphabet=_YAML_CHARS, max_size=24))
def test_the_alias_precheck_misses_no_anchor_or_alias(text):
    """_MAY_ALIAS (which lets a text skip the exact event scan) matches every text in which the parser
    sees an anchor or an alias: random texts of YAML's indicator characters."""
    base = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    try:
        events = list(yaml.parse(text, Loader=base))
    except yaml.YAMLError:
        return  # not YAML: the loader refuses it anyway
    if any(isinstance(e, yaml.AliasEvent) or getattr(e, "anchor", None) for e in events):
        assert _MAY_ALIAS.search(text), text


@pytest.mark.parametrize("text", [
    "a: &x 1", "a: *x", "[*a, &b c]", '{"a":*x}', "- &a b", "? &k a\n: *k", "a:\t*b", "\ufeff&a x", "--- &a\nb: 1",
    "a: !!str &x y", "a:\n  - *x", "{a: 1, b: &c 2}", "'q': &x 1", "[*a]", "[1,*b]", "[1,&b c]", "{*a: 1}", "{&a b: 1}",
    "[?&a x]", "{?*a}", "{a: 1, ?&b c: 2}",
])
def test_the_alias_precheck_sees_anchors_where_yaml_allows_them(text):
    assert _MAY_ALIAS.search(text)


_BEFORE = [chr(i) for i in range(0x20, 0x7F)] + list("\t\r\x85\u2028\u2029\ufeff\xa0")


@pytest.mark.parametrize("context", ["[%s]", "{%s}", "{%s x: 1}", "a: %s", "%s"])
def test_the_alias_precheck_misses_no_character_before_an_anchor(context):
    """Every character directly before an anchor or alias, in flow and block context: where either
    parser sees one, the precheck matches (a flow key's ``?`` once slipped through: ``[?&a x]``)."""
    missed = []
    for c, mark in ((c, m) for c in _BEFORE for m in "&*"):
        text = context % (c + mark + "a x")
        if _MAY_ALIAS.search(text):
            continue
        for loader in {getattr(yaml, "CSafeLoader", yaml.SafeLoader), yaml.SafeLoader}:
            try:
                events = list(yaml.parse(text, Loader=loader))
            except yaml.YAMLError:
                continue
            if any(isinstance(e, yaml.AliasEvent) or getattr(e, "anchor", None) for e in events):
                missed.append(text)
    assert not missed


def test_an_anchor_after_a_flow_key_indicator_is_refused():
    """The C loader would expand it silently (``b`` would read ``[{y: null}]``)."""
    with pytest.raises(yaml.YAMLError, match="anchors are not allowed"):
        safe_yaml_load("a: [?&x y]\nb: [?*x]")


@pytest.mark.parametrize("name", ["experiments", "guettler2010"])
def test_the_packaged_files_need_no_event_scan(name):
    """Their '&' (A&A, "Blum & Wurm") cannot start an anchor: the precheck lets them skip the scan."""
    from dustmap.model.params import configs_dir

    assert not _MAY_ALIAS.search((configs_dir() / f"{name}.yaml").read_text(encoding="utf-8"))

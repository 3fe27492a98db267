"""Tests of configs/experiments.yaml (Table 1 of Güttler et al. 2010) and its loader."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml

from dustmap.maps.experiments import (
    LINE_STYLES,
    OUTCOMES,
    PANELS,
    Experiment,
    ExperimentRow,
    ExperimentsError,
    default_experiments_path,
    experiments_for_panel,
    load_experiments,
)
from dustmap.model.params import load_params


@pytest.fixture(scope="module")
def experiments() -> list[Experiment]:
    return load_experiments()


@pytest.fixture(scope="module")
def by_id(experiments) -> dict[int, Experiment]:
    return {e.id: e for e in experiments}


@pytest.fixture(scope="module")
def raw_doc() -> dict:
    return yaml.safe_load(default_experiments_path().read_text(encoding="utf-8"))


# --------------------------------------------------------------------------
# the transcription
# --------------------------------------------------------------------------
def test_default_path_is_the_config_file():
    p = default_experiments_path()
    assert p.is_file()
    assert p.name == "experiments.yaml"
    assert p.parent.name == "configs"


def test_nineteen_experiments_in_order(experiments):
    assert [e.id for e in experiments] == list(range(1, 20))
    assert all(isinstance(e, Experiment) for e in experiments)
    assert all(isinstance(r, ExperimentRow) for e in experiments for r in e.rows)


def test_row_counts_follow_table_1(by_id):
    multi = {3: 2, 5: 2, 6: 3, 9: 2}
    for i in range(1, 20):
        assert len(by_id[i].rows) == multi.get(i, 1), i
    assert sum(len(e.rows) for e in by_id.values()) == 24


# (id, row index, m_min, m_max, v_min, v_max, outcomes), straight from Table 1
TABLE_SAMPLES = [
    (1, 0, 7.2e-12, 7.2e-9, 0.1, 1.0, ("S1",)),
    (3, 1, 1.0e-12, 1.0e-10, 0.04, 0.46, ("S1",)),
    (4, 0, 1.2e-10, 4.3e-10, 7.0, 1000.0, ("S2",)),
    (5, 1, 1.0e-5, 1.0e-4, 15.0, 390.0, ("B1", "F1")),
    (6, 1, 1.0e-4, 3.0e-3, 50.0, 200.0, ("B2", "S2", "S3")),
    (6, 2, 2.5e-5, 3.0e-3, 200.0, 300.0, ("S3",)),
    (9, 1, 1.0e-3, 1.0e-2, 5.0, 20.0, ("B1",)),
    (12, 0, 3.5e-15, 3.5e-15, 1500.0, 6000.0, ("F2",)),
    (15, 0, 0.39, 0.39, 600.0, 2400.0, ("S4",)),
    (16, 0, 4.0e-7, 5.0e-5, 700.0, 850.0, ("S4",)),
    (18, 0, 1.0e-9, 1.0e-4, 10.0, 1000.0, ("B1", "S2", "S4")),
    (19, 0, 1.5e-3, 3.2e-3, 200.0, 700.0, ("S4", "F3")),
]


@pytest.mark.parametrize("exp_id,row,m_min,m_max,v_min,v_max,outcomes", TABLE_SAMPLES)
def test_transcribed_numbers(by_id, exp_id, row, m_min, m_max, v_min, v_max, outcomes):
    r = by_id[exp_id].rows[row]
    assert (r.m_min, r.m_max, r.v_min, r.v_max) == pytest.approx((m_min, m_max, v_min, v_max), rel=1e-12)
    assert r.outcomes == outcomes


def test_microgravity_column(by_id):
    ground = {8, 10, 12, 13, 15, 16, 17, 18}
    for i, e in by_id.items():
        assert e.microgravity is (i not in ground), i


def test_line_style_follows_microgravity(experiments):
    for e in experiments:
        assert e.line in LINE_STYLES
        assert e.line == ("dashed" if e.microgravity else "dotted"), e.id
    # Sect. 2.2.2 calls the Exp 18 range "the dotted box"
    assert {e.id: e for e in experiments}[18].line == "dotted"


def test_references(by_id):
    assert by_id[1].reference == r"\citet{BlumEtal:1998, BlumEtal:2002}, \citet{WurmBlum:1998}"
    assert by_id[3].reference == r"\citet{BlumEtal:2000}, \citet{KrauseBlum:2004}"
    assert by_id[9].reference == r"\heisselmann"
    assert by_id[12].reference == r"\schraepler"
    assert by_id[18].reference == r"Sect. \ref{sec:new_exp_2}"
    assert all(e.reference.strip() for e in by_id.values())


def test_single_mass_experiments_have_notes(by_id):
    for i in (12, 15):
        r = by_id[i].rows[0]
        assert r.m_min == r.m_max
        assert by_id[i].note
    assert by_id[12].rows[0].m_max < 1.0e-12  # below the maps' lower mass limit


def test_every_number_is_a_float_in_the_yaml(raw_doc):
    for e in raw_doc["experiments"]:
        for r in e["rows"]:
            for k in ("m_min", "m_max", "v_min", "v_max"):
                assert type(r[k]) is float, (e["id"], k, r[k])
        if "polygon" in e:
            for k in ("v", "m"):
                assert all(type(x) is float for x in e["polygon"][k]), (e["id"], k)


def test_loaded_values_are_floats_and_positive(experiments):
    for e in experiments:
        for r in e.rows:
            for x in (r.m_min, r.m_max, r.v_min, r.v_max):
                assert type(x) is float and x > 0 and math.isfinite(x)
            assert r.m_min <= r.m_max and r.v_min <= r.v_max
            assert set(r.outcomes) <= set(OUTCOMES)


# --------------------------------------------------------------------------
# panels
# --------------------------------------------------------------------------
from conftest import PANEL_EXPERIMENTS as PANEL_ASSIGNMENT  # noqa: E402


@pytest.mark.parametrize("panel", PANELS)
def test_experiments_for_panel(experiments, panel):
    assert [e.id for e in experiments_for_panel(panel, experiments)] == PANEL_ASSIGNMENT[panel]


def test_experiments_for_panel_default_table():
    assert [e.id for e in experiments_for_panel("pC")] == PANEL_ASSIGNMENT["pC"]


def test_panels_section_documents_each_panel(raw_doc):
    assert set(raw_doc["panels"]) == set(PANELS)
    for panel, entry in raw_doc["panels"].items():
        assert entry["experiments"] == PANEL_ASSIGNMENT[panel]
        assert entry["source"].startswith("Sect. 4")


def test_unknown_panel_rejected(experiments):
    with pytest.raises(ExperimentsError, match="unknown panel 'PP'"):
        experiments_for_panel("PP", experiments)


# --------------------------------------------------------------------------
# Exp 18 polygon
# --------------------------------------------------------------------------
def test_exp18_polygon_matches_parameter_set(by_id):
    params = load_params()
    poly = by_id[18].polygon
    assert poly is not None
    assert tuple(v for v, _ in poly) == params.exp18_polygon_v
    assert tuple(m for _, m in poly) == params.exp18_polygon_m
    assert poly == (
        (100.0, 1.6e-4),
        (70.0, 5.0e-7),
        (800.0, 1.0e-7),
        (200.0, 8.0e-10),
        (200.0, 1.0e-8),
        (17.0, 1.0e-8),
    )
    assert all(e.polygon is None for e in by_id.values() if e.id != 18)


def test_ranges(by_id):
    assert by_id[6].m_range == (1.0e-6, 3.0e-3)
    assert by_id[6].v_range == (10.0, 300.0)


# --------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------
def _minimal() -> dict:
    return {
        "experiments": [
            {
                "id": 1,
                "panels": ["pp"],
                "rows": [{"m_min": 1.0e-3, "m_max": 1.0e-2, "v_min": 1.0, "v_max": 10.0, "outcomes": ["S1"]}],
                "microgravity": True,
                "reference": "somebody",
                "line": "dashed",
            }
        ]
    }


def _write(tmp_path: Path, doc) -> Path:
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return p


def test_minimal_file_loads(tmp_path):
    (e,) = load_experiments(_write(tmp_path, _minimal()))
    assert e.note is None and e.polygon is None
    assert e.rows[0].outcomes == ("S1",)


def test_float_like_strings_accepted(tmp_path):
    doc = _minimal()
    doc["experiments"][0]["rows"][0]["m_min"] = "1e-4"
    (e,) = load_experiments(_write(tmp_path, doc))
    assert e.rows[0].m_min == 1.0e-4


def _exp(doc):
    return doc["experiments"][0]


def _row(doc):
    return doc["experiments"][0]["rows"][0]


BAD_CASES = [
    # (id, mutation, words that must appear in the message)
    ("unknown_exp_key", lambda d: _exp(d).update(colour="red"), ["experiment 1", "unknown key", "colour"]),
    ("missing_exp_key", lambda d: _exp(d).pop("reference"), ["experiment 1", "missing key", "reference"]),
    ("missing_line", lambda d: _exp(d).pop("line"), ["experiment 1", "missing key", "line"]),
    ("unknown_row_key", lambda d: _row(d).update(phi=0.15), ["experiment 1, row 1", "unknown key", "phi"]),
    ("missing_row_key", lambda d: _row(d).pop("v_max"), ["experiment 1, row 1", "missing key", "v_max"]),
    ("m_min_gt_m_max", lambda d: _row(d).update(m_min=1.0), ["experiment 1, row 1", "m_min", "m_max"]),
    ("v_min_gt_v_max", lambda d: _row(d).update(v_min=100.0), ["experiment 1, row 1", "v_min", "v_max"]),
    ("zero_number", lambda d: _row(d).update(v_min=0.0), ["experiment 1, row 1", "v_min", "> 0"]),
    ("negative_number", lambda d: _row(d).update(m_max=-1.0), ["experiment 1, row 1", "m_max", "> 0"]),
    ("text_number", lambda d: _row(d).update(m_min="lots"), ["experiment 1, row 1", "m_min", "number"]),
    ("bool_number", lambda d: _row(d).update(m_min=True), ["experiment 1, row 1", "m_min", "number"]),
    ("bad_outcome", lambda d: _row(d).update(outcomes=["S1", "S5"]), ["experiment 1, row 1", "outcomes", "S5"]),
    ("empty_outcomes", lambda d: _row(d).update(outcomes=[]), ["experiment 1, row 1", "outcomes"]),
    ("bad_panel", lambda d: _exp(d).update(panels=["pp", "PC"]), ["experiment 1", "panels", "PC"]),
    ("bad_line", lambda d: _exp(d).update(line="solid"), ["experiment 1", "line", "solid"]),
    ("bad_microgravity", lambda d: _exp(d).update(microgravity="yes"), ["experiment 1", "microgravity"]),
    ("bad_id", lambda d: _exp(d).update(id="one"), ["id"]),
    ("duplicate_id", lambda d: d["experiments"].append(copy.deepcopy(_exp(d))), ["experiment 1", "id", "twice"]),
    ("empty_rows", lambda d: _exp(d).update(rows=[]), ["experiment 1", "rows"]),
    ("unknown_top_key", lambda d: d.update(extras=1), ["unknown key", "extras"]),
    ("missing_top_key", lambda d: d.pop("experiments"), ["missing key", "experiments"]),
    (
        "polygon_unknown_key",
        lambda d: _exp(d).update(polygon={"v": [1.0, 2.0, 3.0], "m": [1.0, 2.0, 3.0], "phi": [1.0]}),
        ["experiment 1", "polygon", "unknown key", "phi"],
    ),
    (
        "polygon_length",
        lambda d: _exp(d).update(polygon={"v": [1.0, 2.0, 3.0], "m": [1.0, 2.0]}),
        ["experiment 1", "polygon", "length"],
    ),
    (
        "polygon_negative",
        lambda d: _exp(d).update(polygon={"v": [1.0, -2.0, 3.0], "m": [1.0, 2.0, 3.0]}),
        ["experiment 1", "polygon v", "> 0"],
    ),
    (
        "panels_section_disagrees",
        lambda d: d.update(panels={p: {"experiments": [], "source": "x"} for p in PANELS}),
        ["panels: pp", "experiments", "disagrees"],
    ),
    (
        "panels_section_unknown_panel",
        lambda d: d.update(panels={"pq": {"experiments": [1], "source": "x"}}),
        ["panels", "unknown panel", "pq"],
    ),
]


@pytest.mark.parametrize("name,mutate,words", BAD_CASES, ids=[c[0] for c in BAD_CASES])
def test_validation_errors(tmp_path, name, mutate, words):
    doc = _minimal()
    mutate(doc)
    path = _write(tmp_path, doc)
    with pytest.raises(ExperimentsError) as info:
        load_experiments(path)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(str(path)), msg
    for w in words:
        assert w in msg, (w, msg)


def test_errors_are_value_errors():
    assert issubclass(ExperimentsError, ValueError)


def test_missing_file(tmp_path):
    with pytest.raises(ExperimentsError, match="not found"):
        load_experiments(tmp_path / "nope.yaml")


def test_malformed_yaml(tmp_path):
    p = tmp_path / "broken.yaml"
    p.write_text("experiments: [\n  {id: 1,\n", encoding="utf-8")
    with pytest.raises(ExperimentsError, match="malformed YAML"):
        load_experiments(p)


def test_top_level_not_mapping(tmp_path):
    p = tmp_path / "list.yaml"
    p.write_text("- 1\n- 2\n", encoding="utf-8")
    with pytest.raises(ExperimentsError, match="top level"):
        load_experiments(p)


def test_unsafe_yaml_tags_rejected(tmp_path):
    p = tmp_path / "unsafe.yaml"
    p.write_text("experiments: !!python/object/apply:os.system ['true']\n", encoding="utf-8")
    with pytest.raises(ExperimentsError, match="malformed YAML"):
        load_experiments(p)


def test_module_imports_no_matplotlib():
    import ast

    import dustmap.maps.experiments as mod

    tree = ast.parse(Path(mod.__file__).read_text(encoding="utf-8"))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module.split(".")[0])
    assert "matplotlib" not in names
    assert set(mod.__all__) <= set(dir(mod))

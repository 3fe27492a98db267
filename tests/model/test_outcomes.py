"""The outcome registry (dustmap.model.outcomes): one record per label, everything sized from it."""

import numpy as np
import pytest

from dustmap import GROWTH, LABELS, OUTCOMES
from dustmap.model import outcomes as oc
from dustmap.model.panels import PANEL_RULES, PanelInputs, Rule


def test_registry_order_and_colours():
    assert LABELS == ("S1", "S2", "S3", "S4", "B1", "B2", "F1", "F2", "F3")
    # Sect. 4 / Fig. 11 caption: S green, B1 yellow, B2 and F red
    assert [o.growth for o in OUTCOMES] == ["green"] * 4 + ["yellow"] + ["red"] * 4
    assert all(o.growth in GROWTH for o in OUTCOMES)
    assert oc.label_growth_table().tolist() == [-1, 0, 0, 0, 0, 1, 2, 2, 2, 2]


def test_region_key_is_unique():
    # every (label, alt, growth) combination maps to its own key
    n = len(OUTCOMES)
    lab, alt, g = np.meshgrid(np.arange(-1, n), np.arange(-1, n), np.arange(-1, len(GROWTH)), indexing="ij")
    keys = oc.region_key(lab, alt, g)
    assert np.unique(keys).size == keys.size
    # the base is sized from the registry (a fixed 10 collides once there are ten labels:
    # alternative = the tenth label with growth green would equal no alternative, growth yellow)
    assert oc._KEY_BASE == n + 1


def test_every_label_has_products_and_equations(params):
    for o in OUTCOMES:
        assert callable(o.products) and o.products.__doc__
        eq = oc.equations(o.label, "pC", 1e-3, 200.0, params)
        assert eq and all(isinstance(e, str) for e in eq)
    with pytest.raises(ValueError, match="unknown outcome label"):
        oc.equations("X1", "pp", 1.0, 1.0, params)


def test_rule_tables_are_rule_records_naming_registered_labels(params):
    # the tables are data (dustmap.model.conditions); every condition evaluates on PanelInputs
    from dustmap.model.conditions import ALWAYS

    c = PanelInputs(np.array([1e-3]), np.array([1.0]), np.array([10.0]), 0.15, 0.64, params)
    for panel, rules in PANEL_RULES.items():
        assert all(isinstance(r, Rule) for r in rules), panel
        assert all(r.label in LABELS and (r.alt is None or r.alt in LABELS) for r in rules), panel
        assert rules[-1].when is ALWAYS, panel  # every table ends with a catch-all
        for r in rules:
            np.asarray(r.when.array(c), dtype=bool)

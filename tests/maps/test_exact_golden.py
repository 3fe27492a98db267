"""Golden numbers of the exact geometry: every polygon vertex and boundary point of the eight default panels.

Geometry regressions are caught without pixels.  The golden file is
``tests/golden/exact_geometry.json`` (JSON + numpy.testing.assert_allclose,
relative tolerance 1e-12; the structure -- regions, pieces, ring lengths,
boundary pairs and curves -- must match exactly).  Regenerate it after a
deliberate change of the model or of the geometry with

    DUSTMAP_REGEN=1 python -m pytest tests/maps/test_exact_golden.py

and review the diff before committing.  A missing golden file fails the test.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest

from dustmap.maps import PANEL_ORDER
from dustmap.maps.exact import boundaries_document, exact_all
from dustmap.model.params import load_params

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "exact_geometry.json"
RTOL = 1e-12


def _geometry_numbers() -> dict:
    """Per panel: regions (name, rings) and segments (between, curves, points), from the JSON document."""
    out = {}
    for name, g in exact_all(load_params()).items():
        doc = boundaries_document(g, version="golden")
        out[name] = {
            "regions": [{"name": r["name"], "polygon": r["polygon"], "holes": r["holes"]} for r in doc["regions"]],
            "segments": [{k: s[k] for k in ("between", "curves", "closed", "points")} for s in doc["segments"]],
        }
    return out


def test_golden_exact_geometry():
    data = _geometry_numbers()
    if os.environ.get("DUSTMAP_REGEN"):
        GOLDEN.parent.mkdir(exist_ok=True)
        GOLDEN.write_text(json.dumps(data, indent=1) + "\n")
        pytest.skip(f"regenerated {GOLDEN}")
    golden = json.loads(GOLDEN.read_text())
    assert list(golden) == list(PANEL_ORDER) == list(data)
    for panel in PANEL_ORDER:
        got, want = data[panel], golden[panel]
        assert [r["name"] for r in got["regions"]] == [r["name"] for r in want["regions"]], panel
        for r, w in zip(got["regions"], want["regions"]):
            assert len(r["holes"]) == len(w["holes"]), (panel, r["name"])
            for a, b in zip([r["polygon"], *r["holes"]], [w["polygon"], *w["holes"]]):
                np.testing.assert_allclose(a, b, rtol=RTOL, atol=0, err_msg=f"{panel} {r['name']}")
        assert [(s["between"], s["curves"], s["closed"]) for s in got["segments"]] == [
            (s["between"], s["curves"], s["closed"]) for s in want["segments"]
        ], panel
        for s, w in zip(got["segments"], want["segments"]):
            np.testing.assert_allclose(s["points"], w["points"], rtol=RTOL, atol=0, err_msg=f"{panel} {s['between']}")

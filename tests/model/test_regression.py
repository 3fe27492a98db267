"""Regression golden over a fixed grid of collisions covering all eight types.

The golden file is ``tests/golden/grid.json`` (JSON + numpy.testing.assert_allclose;
pytest-regressions' num_regression would need pandas).  Regenerate it after a
deliberate model change, documented in docs/model.md, with

    DUSTMAP_REGEN=1 python -m pytest tests/model/test_regression.py

and review the diff before committing.  A missing golden file fails the test.
"""

import json
import os
from pathlib import Path

import numpy as np
import pytest

from dustmap import TYPES, outcome


def golden_grid():
    mp = np.logspace(-12, 2, 15)
    ratios = np.array([1.0, 3.0, 1e3, 1e8])
    v = np.logspace(-4, 4, 17)
    phis = [(0.15, 0.15), (0.15, 0.64), (0.64, 0.15), (0.64, 0.64)]
    MP, R, V, K = np.meshgrid(mp, ratios, v, np.arange(4), indexing="ij")
    phip = np.array([phis[k][0] for k in K.ravel()])
    phit = np.array([phis[k][1] for k in K.ravel()])
    return MP.ravel(), (MP * R).ravel(), V.ravel(), phip, phit


def test_grid_covers_all_types():
    o = outcome(*golden_grid())
    assert set(np.asarray(TYPES)[o.classification.ctype]) == set(TYPES)


GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "grid.json"
INT_KEYS = ("type", "label", "alt_label")


def test_golden_grid():
    m1, m2, v, phi1, phi2 = golden_grid()
    o = outcome(m1, m2, v, phi1, phi2)
    c, b = o.classification, o.primary
    data = {
        "m1": m1, "m2": m2, "v": v, "phi1": phi1, "phi2": phi2,
        "type": c.ctype.astype(np.int64), "label": c.label.astype(np.int64),
        "alt_label": c.alt_label.astype(np.int64), "p_label": c.p_label,
        "mass0": b.mass[:, 0], "mass1": b.mass[:, 1], "phi0": b.phi[:, 0], "phi1_after": b.phi[:, 1],
        "frag_mass": b.frag_mass, "frag_largest": b.frag_largest, "frag_phi": b.frag_phi,
        "transferred": b.mass_transferred, "eroded": b.mass_eroded,
        "alt_mass0": o.alternative.mass[:, 0], "alt_mass1": o.alternative.mass[:, 1],
        "alt_phi1": o.alternative.phi[:, 1],
        "dm_target": b.target_mass_change,
        "brk_mass0": o.breakup.mass[:, 0], "brk_mass1": o.breakup.mass[:, 1], "brk_mass2": o.breakup.mass[:, 2],
        "brk_phi0": o.breakup.phi[:, 0], "brk_phi1": o.breakup.phi[:, 1], "brk_phi2": o.breakup.phi[:, 2],
        "brk_dm_target": o.breakup.target_mass_change,
    }
    if os.environ.get("DUSTMAP_REGEN"):
        GOLDEN.parent.mkdir(exist_ok=True)
        GOLDEN.write_text(json.dumps({k: np.asarray(x).tolist() for k, x in data.items()}, indent=0))
        pytest.skip(f"regenerated {GOLDEN}")
    golden = json.loads(GOLDEN.read_text())
    assert set(golden) == set(data)
    for k in INT_KEYS:
        np.testing.assert_array_equal(data[k], golden[k], err_msg=k)
    for k, x in data.items():
        np.testing.assert_allclose(x, golden[k], rtol=1e-10, atol=0, err_msg=k)

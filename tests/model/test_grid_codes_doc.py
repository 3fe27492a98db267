"""The DustPy-shaped example of docs/grid-codes.md runs as written and does what it says."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

import dustmap

DOC = Path(__file__).resolve().parents[2] / "docs" / "grid-codes.md"


def _example() -> str:
    text = DOC.read_text(encoding="utf-8")
    section = text.split("## A DustPy-shaped example", 1)[1]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_dustpy_shaped_example_runs_and_matches_classify():
    rng = np.random.default_rng(7)
    velocities = []

    def relative_velocities(step):
        v = 10 ** rng.uniform(-4, 4, size=(100, 120, 120))
        velocities.append(v)
        return v

    ns = {"relative_velocities": relative_velocities, "n_steps": 2}
    exec(compile(_example(), str(DOC), "exec"), ns)
    pairs, out, c = ns["pairs"], ns["out"], ns["c"]
    assert pairs.shape == (100, 120, 120) and c is out and len(velocities) == 2
    # the comment's claim: porous below 1e-6 g, compact above
    phi, m = ns["phi"], ns["m"]
    assert np.all(phi[:, m < 1e-6] < dustmap.load_params().phi_c) and np.all(phi[:, m >= 1e-6] >= dustmap.load_params().phi_c)
    # the last step's result is exactly what dustmap.classify gives for those velocities
    ref = dustmap.classify(ns["m1"], ns["m2"], velocities[-1], ns["phi1"], ns["phi2"])
    for name in ("label", "alt_label", "p_label", "growth", "ctype", "mp", "v"):
        np.testing.assert_array_equal(getattr(out, name), getattr(ref, name), err_msg=name)
    assert 0 < ns["sticking"].mean() < 1  # the kernel weight is a real mix of sticking and not

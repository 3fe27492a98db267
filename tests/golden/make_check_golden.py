"""Regenerate tests/golden/check.jsonl: `dustmap outcome --jsonl` on every 10th collision of the golden grid.

Run from the repository root after a deliberate model change (and review the diff)::

    python tests/golden/make_check_golden.py

tests/io/test_check.py then runs ``dustmap check tests/golden/check.jsonl``,
exactly what docs/ci.md recommends to projects that pin dustmap.
"""

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "model"))

from test_regression import golden_grid  # noqa: E402


def main() -> int:
    m1, m2, v, phi1, phi2 = (x[::10] for x in golden_grid())
    with tempfile.TemporaryDirectory() as d:
        src = Path(d) / "grid.npz"
        np.savez(src, m1=m1, m2=m2, v=v, phi1=phi1, phi2=phi2)
        out = HERE / "check.jsonl"
        subprocess.run([sys.executable, "-m", "dustmap", "outcome", "--input", str(src), "-o", str(out), "-q"], check=True)
    print(f"wrote {out} ({m1.size} records)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""The command-line examples of README.md and docs/cli.md are real output of this version.

Regenerate them after a deliberate change of the output: ``python docs/regen_examples.py``.
"""

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def test_examples_are_up_to_date():
    r = subprocess.run([sys.executable, str(REPO / "docs" / "regen_examples.py"), "--check"], capture_output=True, text=True, cwd=REPO)
    assert r.returncode == 0, r.stdout + r.stderr

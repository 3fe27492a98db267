"""Start-up: `import dustmap` and the CLI's single-collision commands load neither Pairs nor numba."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

PROBE = r"""
import json, sys
from dustmap.cli import main
try:
    main(sys.argv[1:], prog_name="dustmap")
except SystemExit:
    pass
print("\nPROBE " + json.dumps(sorted(m for m in sys.modules if m.split(".")[0] == "numba" or m == "dustmap.model.pairs")))
"""


@pytest.mark.parametrize("args", [["classify", "1e-3", "1", "200", "0.15", "0.64", "--format", "json"], ["outcome", "1e-3", "1", "200", "0.15", "0.64"]])
def test_cli_does_not_import_pairs_or_numba(args):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    proc = subprocess.run([sys.executable, "-c", PROBE, *args], env=env, capture_output=True, text=True, timeout=120)
    assert "Traceback" not in proc.stderr, proc.stderr
    loaded = json.loads(proc.stdout.rstrip().splitlines()[-1][len("PROBE ") :])
    assert loaded == []


def test_pairs_is_loaded_on_first_use():
    code = "import sys, dustmap; a = 'dustmap.model.pairs' in sys.modules; dustmap.Pairs; print(a, 'dustmap.model.pairs' in sys.modules)"
    env = dict(os.environ)
    env["PYTHONPATH"] = str(REPO)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120).stdout.split()
    assert out == ["False", "True"]
    import dustmap

    assert "Pairs" in dustmap.__all__
    with pytest.raises(AttributeError):
        dustmap.NoSuchThing  # noqa: B018

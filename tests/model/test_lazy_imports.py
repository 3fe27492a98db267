"""Start-up: `import dustmap`, the CLI's single-collision commands and batches below the kernel's threshold load neither Pairs nor numba."""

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
    env.pop("DUSTMAP_KERNEL", None)  # the default (auto): numba stays unloaded
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    proc = subprocess.run([sys.executable, "-c", PROBE, *args], env=env, capture_output=True, text=True, timeout=120)
    assert "Traceback" not in proc.stderr, proc.stderr
    loaded = json.loads(proc.stdout.rstrip().splitlines()[-1][len("PROBE ") :])
    assert loaded == []


@pytest.mark.parametrize("name,module", [("Pairs", "pairs"), ("draw", "draw"), ("Draw", "draw"), ("outcome", "outcome"),
                                         ("Outcome", "outcome"), ("fragment_mass_in_bins", "fragments"), ("fragment_mass_below", "fragments")])
def test_lazy_names_are_loaded_on_first_use(name, module):
    mod = f"dustmap.model.{module}"
    code = f"import sys, dustmap; a = {mod!r} in sys.modules; f = dustmap.{name}; print(a, {mod!r} in sys.modules, f is sys.modules[{mod!r}].{name})"
    env = dict(os.environ)
    env["PYTHONPATH"] = str(REPO)
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120)
    assert proc.stdout.split() == ["False", "True", "True"], proc.stderr
    import dustmap

    assert name in dustmap.__all__ and name in dir(dustmap)
    exec(f"from dustmap import {name} as got", ns := {})
    assert ns["got"] is getattr(dustmap, name)


def test_unknown_names_raise_attribute_error():
    import dustmap

    with pytest.raises(AttributeError, match="no attribute 'NoSuchThing'"):
        dustmap.NoSuchThing  # noqa: B018
    assert not hasattr(dustmap, "model_draw")


BATCH = r"""
import json, os, sys
import numpy as np
import dustmap
from dustmap.model import kernel
kernel.COLD_MIN = int(sys.argv[1])  # the auto threshold, small for the test
before = "numba" in sys.modules
dustmap.classify(np.full(2000, 1e-3), 1.0, np.logspace(-2, 3, 2000), 0.15, 0.64)
print("PROBE " + json.dumps([before, "numba" in sys.modules]))
"""


def _batch_probe(cold_min: int, mode: str | None, tmp_path) -> list:
    env = dict(os.environ, PYTHONPATH=str(REPO), DUSTMAP_CACHE_DIR=str(tmp_path))
    env.pop("DUSTMAP_KERNEL", None)
    if mode:
        env["DUSTMAP_KERNEL"] = mode
    proc = subprocess.run([sys.executable, "-c", BATCH, str(cold_min)], env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.rstrip().splitlines()[-1][len("PROBE ") :])


def test_small_batches_do_not_import_numba(tmp_path):
    # import dustmap, then a batch below the kernel's threshold (auto): numba stays unloaded
    assert _batch_probe(10**6, None, tmp_path) == [False, False]
    assert _batch_probe(1000, "numpy", tmp_path) == [False, False]  # forbidden: never, whatever the size


def test_large_batches_load_the_kernel(tmp_path):
    pytest.importorskip("numba", reason="the compiled kernel needs numba")
    assert _batch_probe(1000, None, tmp_path) == [False, True]

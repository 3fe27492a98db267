"""`dustmap classify`, `dustmap outcome` and `dustmap census` never import matplotlib (start-up time).

Each command runs in a fresh interpreter; afterwards the test inspects
``sys.modules``.  The JSON/CSV paths must not import rich's console either
(rich is only loaded to draw a table or a progress bar).
"""

from __future__ import annotations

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
except SystemExit as exc:
    code = exc.code
else:
    code = 0
heavy = sorted(m for m in sys.modules if m.split(".")[0] == "matplotlib")
print("\nPROBE " + json.dumps({"code": code, "matplotlib": heavy, "rich_console": "rich.console" in sys.modules,
                               "h5py": "h5py" in sys.modules, "dustpy": "dustpy" in sys.modules}))
"""


def probe(*args, tmp_path=None):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    env.pop("MPLBACKEND", None)
    proc = subprocess.run(
        [sys.executable, "-c", PROBE, *map(str, args)],
        env=env,
        cwd=tmp_path or REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert "Traceback" not in proc.stderr, proc.stderr
    last = proc.stdout.rstrip().splitlines()[-1]
    assert last.startswith("PROBE "), proc.stdout
    return json.loads(last[len("PROBE ") :])


SINGLE = ["1e-3", "1", "200", "0.15", "0.64"]


@pytest.mark.parametrize(
    "args,rich_allowed",
    [
        (["classify", *SINGLE], True),
        (["classify", *SINGLE, "--format", "json"], False),
        (["classify", *SINGLE, "--jsonl"], False),
        (["classify", *SINGLE, "--format", "csv"], False),
        (["outcome", *SINGLE], True),
        (["outcome", *SINGLE, "--format", "json"], False),
        (["classify", "-h"], False),
        (["outcome", "--help"], False),
        (["--version"], False),
    ],
)
def test_commands_do_not_import_matplotlib(args, rich_allowed):
    res = probe(*args)
    assert res["code"] == 0
    assert res["matplotlib"] == []
    if not rich_allowed:
        assert not res["rich_console"]


def test_batch_does_not_import_matplotlib(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("m1,m2,v,phi1,phi2\n1e-3,1,200,0.15,0.64\n1,1,50,0.3,0.3\n", encoding="utf-8")
    for out in ("out.csv", "out.json", "out.npz"):
        res = probe("classify", "--input", src, "--output", tmp_path / out, tmp_path=tmp_path)
        assert res["code"] == 0
        assert res["matplotlib"] == []
        assert not res["rich_console"]


def test_errors_do_not_import_matplotlib():
    res = probe("outcome", "1", "1", "-1", "0.1", "0.1")
    assert res["code"] == 1
    assert res["matplotlib"] == []


MODULE_PROBE = r"""
import json, runpy, sys
sys.argv = ["dustmap", *sys.argv[1:]]
try:
    runpy.run_module("dustmap", run_name="__main__", alter_sys=True)
except SystemExit as exc:
    code = exc.code
else:
    code = 0
heavy = sorted(m for m in sys.modules if m.split(".")[0] == "matplotlib")
print("\nPROBE " + json.dumps({"code": code, "matplotlib": heavy, "rich_console": "rich.console" in sys.modules}))
"""


@pytest.mark.parametrize("cmd", ["classify", "outcome"])
def test_python_m_dustmap_does_not_import_matplotlib(cmd):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    proc = subprocess.run(
        [sys.executable, "-c", MODULE_PROBE, cmd, *SINGLE], env=env, capture_output=True, text=True, timeout=120
    )
    assert "Traceback" not in proc.stderr, proc.stderr
    res = json.loads(proc.stdout.rstrip().splitlines()[-1][len("PROBE ") :])
    assert res["code"] in (0, None)
    assert res["matplotlib"] == []


@pytest.mark.parametrize("fmt", ["json", "table"])
def test_census_of_a_table_imports_neither_matplotlib_nor_h5py(tmp_path, fmt):
    """h5py only when a snapshot is read, DustPy never (docs/dustpy.md)."""
    src = tmp_path / "in.csv"
    src.write_text("m1,m2,v,phi1,phi2,weight\n1e-3,1,200,0.15,0.64,2\n1,1,50,0.3,0.3,1\n", encoding="utf-8")
    res = probe("census", src, "--format", fmt, tmp_path=tmp_path)
    assert res["code"] == 0
    assert res["matplotlib"] == [] and not res["h5py"] and not res["dustpy"]
    assert res["rich_console"] == (fmt == "table")


@pytest.mark.parametrize("args", [["--help"], ["census", "--help"], ["classify", *SINGLE]])
def test_start_up_imports_neither_h5py_nor_dustpy(args):
    res = probe(*args)
    assert res["code"] == 0 and not res["h5py"] and not res["dustpy"]


def test_import_dustmap_and_its_dustpy_module_import_neither():
    code = "import sys, dustmap, dustmap.dustpy, dustmap.io.snapshot; print(sorted(m for m in ('h5py', 'dustpy', 'matplotlib') if m in sys.modules))"
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    proc = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=120, check=True)
    assert proc.stdout.strip() == "[]"

"""The package works from a built wheel: the YAML parameter sets ship inside it."""

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    out = tmp_path_factory.mktemp("wheel")
    pytest.importorskip("hatchling")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(ROOT)],
        check=True,
        capture_output=True,
    )
    (whl,) = out.glob("dustmap-*.whl")
    return whl


def test_wheel_contains_configs(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    assert "dustmap/configs/guettler2010.yaml" in names
    assert "dustmap/configs/experiments.yaml" in names
    assert not any(n.startswith("tests/") for n in names)


def test_wheel_loads_its_own_parameters(wheel, tmp_path):
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    code = (
        "import dustmap, dustmap.model.params as p, sys;"
        "path = p.default_params_path();"
        f"assert str(path).startswith({str(site)!r}), path;"
        "print(dustmap.load_params().epsilon, dustmap.classify(1e-6, 1e-6, 0.1, 0.15, 0.15).label_names)"
    )
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env={"PYTHONPATH": str(site), "PATH": ""}, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["0.05", "S1"]


def test_source_tree_default_path():
    from dustmap.model.params import default_params_path

    assert default_params_path().is_file()

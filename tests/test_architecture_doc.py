"""docs/architecture.md is the map of the package: every module is on it, and every module it names exists."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOC = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")


def _modules() -> list[str]:
    """Module paths relative to dustmap/ (``model/classify.py``), package ``__init__`` files left out."""
    pkg = ROOT / "dustmap"
    return sorted(p.relative_to(pkg).as_posix() for p in pkg.rglob("*.py") if p.name != "__init__.py")


def _mentioned() -> set[str]:
    """Module paths the map names: in full (``model/pairs.py``), or as a bare name in backticks
    (``pairs_pass.py``, ``curves``) on a line that names a module or folder of the same folder."""
    found = set()
    for line in DOC.splitlines():
        tokens = re.findall(r"`([^`]+)`", line)
        folders = {t.rsplit("/", 1)[0] for t in tokens if "/" in t and (t.endswith(".py") or t.endswith("/"))}
        for t in tokens:
            if "/" in t:
                found.add(t.removeprefix("dustmap/"))
            else:
                found.update(f"{f}/{t.removesuffix('.py')}.py" for f in folders)
    return found


def test_every_module_is_on_the_map():
    named = _mentioned()
    missing = [m for m in _modules() if m not in named]
    assert not missing, f"docs/architecture.md does not mention: {missing}"


def test_every_module_on_the_map_exists():
    named = set(re.findall(r"`((?:model|maps|plot|io|cli|dustpy|schemas)/[A-Za-z_0-9]+\.py)`", DOC))
    assert len(named) > 40  # the module table was found
    gone = sorted(m for m in named if not (ROOT / "dustmap" / m).is_file())
    assert not gone, f"docs/architecture.md names modules that do not exist: {gone}"

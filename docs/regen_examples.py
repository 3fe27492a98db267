"""Re-run the ``$ command`` examples of README.md and docs/cli.md and paste their real output.

Run from the repository root after a change of the command-line output::

    python docs/regen_examples.py            # rewrite the files
    python docs/regen_examples.py --check    # exit 1 if an example is out of date (tests/test_docs_examples.py)

Every ```console block is a sequence of ``$ command`` lines, each followed by
its output; the commands run with bash in a temporary folder that holds the
example input files below (the same rows as the documents show), with a
terminal width of 80 and no colour.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DOCS = [REPO / "README.md", REPO / "docs" / "cli.md"]
FILES = {
    "b.csv": "m1,m2,v,phi1,phi2\n1e-3,1e-3,10,0.15,0.15\n1e-7,1,100,0.15,0.64\n1e-2,1e4,250,0.15,0.15\n",
    "collisions.csv": (
        "m1,m2,v,phi1,phi2\n1e-3,1e-3,10,0.15,0.15\n1,1,50,0.3,0.3\n1e-3,1,200,0.15,0.64\n"
        "5.2e-8,9e-7,60,0.3,0.8\n0.65,1.6,1350,0.8,0.8\n8.8e-8,0.065,740,0.15,0.3\n"
    ),
    "badcol.csv": "m1,m2,speed,phi1,phi2\n1e-3,1,200,0.15,0.64\n",
    "bad7.csv": "m1,m2,v,phi1,phi2\n" + "1e-3,1,200,0.15,0.64\n" * 6 + "1e-3,1,nan,0.15,0.64\n",
    "bad.csv": "m1,m2,v,phi1,phi2\n1e-3,1,200,0.15,0.64\n1e-3,1,200,0.15,0.64\n\n1e-3,1,200,0.15\n",
}
_BLOCK = re.compile(r"```console\n(.*?)```", re.S)


def _run(cmd: str, cwd: Path) -> str:
    env = {**os.environ, "COLUMNS": "80", "NO_COLOR": "1", "TERM": "dumb", "PYTHONPATH": str(REPO)}
    bindir = Path(sys.executable).parent
    env["PATH"] = f"{bindir}{os.pathsep}{env.get('PATH', '')}"
    r = subprocess.run(["bash", "-c", cmd], cwd=cwd, env=env, capture_output=True, text=True)
    return "\n".join(line.rstrip() for line in (r.stdout + r.stderr).rstrip("\n").splitlines())


def _render(block: str, cwd: Path) -> str:
    out, commands = [], []
    for line in block.splitlines():
        if line.startswith("$ "):
            commands.append([line])
        elif commands:
            commands[-1].append(line)
    for i, (cmd, *old) in enumerate(commands):
        out.append(cmd)
        text = _run(cmd[2:], cwd)
        if text:
            out.append(text)
        if old and old[-1] == "" and i + 1 < len(commands):
            out.append("")  # keep the blank line that separated this example from the next
    return "\n".join(out) + "\n"


_RUNNABLE = ("dustmap ", "cat ", "python -c ")


def _block(m, cwd: Path) -> str:
    body = m.group(1)
    commands = [line[2:] for line in body.splitlines() if line.startswith("$ ")]
    if not commands or not all(c.startswith(_RUNNABLE) for c in commands):
        return m.group(0)  # e.g. the benchmark runs: measured, not regenerated
    return "```console\n" + _render(body, cwd) + "```"


def regenerate(path: Path) -> str:
    text = path.read_text(encoding="utf-8")
    with tempfile.TemporaryDirectory(prefix="dustmap-examples-") as d:
        for name, content in FILES.items():
            (Path(d) / name).write_text(content)
        return _BLOCK.sub(lambda m: _block(m, Path(d)), text)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only report out-of-date files (exit 1)")
    args = ap.parse_args(argv)
    stale = []
    for path in DOCS:
        new = regenerate(path)
        if new != path.read_text(encoding="utf-8"):
            stale.append(path)
            if not args.check:
                path.write_text(new, encoding="utf-8")
    for path in stale:
        print(("out of date: " if args.check else "rewrote ") + str(path.relative_to(REPO)))
    return 1 if (stale and args.check) else 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Red-team cases of interrupts (issue 12): a signal at every phase of a run leaves nothing behind.

Real signals are sent to the running process (in-process with os.kill for the
phases that are too short to hit from outside: creating the temporary file,
the .npz central directory, the spool replay, the rename; a subprocess for
SIGHUP and a run blocked reading stdin).  Before the fixes SIGHUP (a closed
terminal or ssh session) killed the process and left the temporary file, and
a second Ctrl-C during the cleanup could leave it too.

What cannot be cleaned up: SIGKILL (and a crash of the machine) ends the
process at once; a hidden ``.NAME.xxxxxxxx.tmp`` (or ``.dustmap-spool-*``
folder) then stays beside the output, the output itself is untouched
(``test_sigkill_leaves_only_a_hidden_temporary_file``).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap.cli import common as cli_common
from dustmap.cli import main
from dustmap.io import atomic, checkread, csvin, npzstream, writers

REPO = Path(__file__).resolve().parents[2]
ROWS = "".join(f"1e-3,{1 + k % 7},200,0.15,0.64\n" for k in range(300))
GOOD = "m1,m2,v,phi1,phi2\n" + ROWS


def run(*args, input=None):
    return CliRunner().invoke(main, [str(a) for a in args], input=input, catch_exceptions=False)


def _hidden(d: Path):
    return sorted(n for n in os.listdir(d) if n.startswith("."))


def _signal_self(owner, name, sig=signal.SIGINT, when=1, after=False):
    """Patch ``owner.name`` to send ``sig`` to this process at its ``when``-th call (before it runs,
    or ``after`` it has done its work, e.g. created the temporary file), then carry on."""
    real = getattr(owner, name)
    calls = []

    def patched(*a, **k):
        calls.append(1)
        if len(calls) == when and not after:
            os.kill(os.getpid(), sig)
        result = real(*a, **k)
        if len(calls) == when and after:
            os.kill(os.getpid(), sig)
        return result

    return real, patched, calls


PHASES = [
    # (what, owner, attribute, output suffix, input)
    ("loading the parameter set", cli_common, "load_params", ".npz", "file"),
    ("counting the rows", csvin.CsvReader, "capacity", ".npz", "file"),
    ("creating the temporary file", atomic.tempfile, "mkstemp", ".csv", "file"),
    ("reading a CSV chunk", csvin.CsvReader, "_column", ".jsonl", "file"),
    ("writing a CSV chunk", writers.CsvWriter, "write", ".csv", "file"),
    ("the spool of stdin", writers._Spool, "append", ".npz", "stdin"),
    ("replaying the spool", writers._Spool, "replay", ".npz", "stdin"),
    ("the .npz headers", npzstream.NpzStream, "close", ".npz", "file"),
    ("the .npz central directory", npzstream.NpzStream, "_finish", ".npz", "file"),
    ("renaming onto the output", atomic.os, "replace", ".npz", "file"),
]


@pytest.mark.parametrize("what,owner,name,suffix,source", PHASES, ids=[p[0] for p in PHASES])
@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_at_every_phase(tmp_path, monkeypatch, what, owner, name, suffix, source, sig, code):
    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    out = tmp_path / f"out{suffix}"
    out.write_bytes(b"the old output")
    monkeypatch.setattr(atomic.tempfile, "tempdir", str(tmp_path))  # TMPDIR: nothing may go there either
    real, patched, calls = _signal_self(owner, name, sig, when=2 if name in ("_column", "write", "append") else 1,
                                        after=name in ("mkstemp", "replace", "_finish"))
    monkeypatch.setattr(owner, name, patched)
    args = ["outcome", "--input", "-" if source == "stdin" else src, "-o", out, "--chunk-size", 100, "-q"]
    r = run(*args, input=GOOD if source == "stdin" else None)
    assert calls, f"{what}: never reached"
    assert r.exit_code == code and r.output.strip() in ("Interrupted", "Terminated"), (what, r.exit_code, r.output)
    assert out.read_bytes() == b"the old output" or (name == "replace" and out.read_bytes()[:2] == b"PK")
    assert sorted(os.listdir(tmp_path)) == ["in.csv", out.name], what


def test_a_second_ctrl_c_during_the_cleanup_is_held_until_it_is_done(tmp_path):
    out = tmp_path / "out.csv"
    with pytest.raises(KeyboardInterrupt):
        with atomic.AtomicOutput(out) as a:
            a.file.write("partial")
            real_close = a.file.close

            def close_and_interrupt():  # the second Ctrl-C arrives in the middle of discard()
                os.kill(os.getpid(), signal.SIGINT)
                real_close()

            a.file.close = close_and_interrupt
            raise KeyboardInterrupt  # the first one
    assert os.listdir(tmp_path) == []


def test_signal_during_check(tmp_path, monkeypatch):
    pinned = tmp_path / "pinned.jsonl"
    assert run("outcome", "--input", "-", "-o", pinned, input=GOOD).exit_code == 0
    real, patched, calls = _signal_self(checkread, "_compute")
    monkeypatch.setattr(checkread, "_compute", patched)
    r = run("check", pinned)
    assert r.exit_code == 130 and r.output == "Interrupted\n"
    assert sorted(os.listdir(tmp_path)) == ["pinned.jsonl"]


# --------------------------------------------------------------------------
# real signals from outside: a run blocked reading stdin
# --------------------------------------------------------------------------
def _start_blocked(tmp_path, suffix, preexec=None):
    """dustmap outcome reading stdin, blocked after its first chunks; the temporary output exists."""
    work, tmpdir = tmp_path / "work", tmp_path / "tmp"
    work.mkdir()
    tmpdir.mkdir()
    out = work / f"out{suffix}"
    out.write_bytes(b"old")
    env = {**os.environ, "TMPDIR": str(tmpdir), "PYTHONPATH": str(REPO)}
    proc = subprocess.Popen([sys.executable, "-m", "dustmap", "outcome", "--input", "-", "-o", str(out), "-q", "--chunk-size", "50"],
                            cwd=work, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=preexec)
    proc.stdin.write(GOOD.encode())
    proc.stdin.flush()
    deadline = time.time() + 30
    while time.time() < deadline and not _hidden(work):
        time.sleep(0.02)
    time.sleep(0.3)  # it has read what there is and waits for more
    assert proc.poll() is None and _hidden(work), proc.communicate()
    return proc, work, tmpdir, out


@pytest.mark.parametrize("sig,code", [(signal.SIGHUP, 129), (signal.SIGINT, 130), (signal.SIGTERM, 143)])
@pytest.mark.parametrize("suffix", [".csv", ".npz"])
def test_signal_while_blocked_on_stdin(tmp_path, sig, code, suffix):
    proc, work, tmpdir, out = _start_blocked(tmp_path, suffix)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == code and b"Traceback" not in err, err
    assert out.read_bytes() == b"old" and os.listdir(work) == ["out" + suffix] and os.listdir(tmpdir) == []


def test_nohup_keeps_running(tmp_path):
    proc, work, _, out = _start_blocked(tmp_path, ".csv", preexec=lambda: signal.signal(signal.SIGHUP, signal.SIG_IGN))
    proc.send_signal(signal.SIGHUP)  # ignored, as nohup asks
    time.sleep(0.2)
    proc.stdin.write(ROWS.encode())
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err
    assert out.read_text().count("\n") == 2 + 600 and os.listdir(work) == ["out.csv"]


def test_sigkill_leaves_only_a_hidden_temporary_file(tmp_path):
    """Documented, not fixable: SIGKILL cannot be caught, so the hidden temporary file stays."""
    proc, work, tmpdir, out = _start_blocked(tmp_path, ".csv")
    proc.kill()
    proc.communicate(timeout=30)
    assert out.read_bytes() == b"old"
    left = _hidden(work)
    assert len(left) == 1 and left[0].startswith(".out.csv.") and left[0].endswith(".tmp") and os.listdir(tmpdir) == []

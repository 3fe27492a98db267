"""Nothing lost, nothing left behind: outputs complete or absent under errors, full disks and signals.

Red-team cases of issue 12 kept as tests: -o naming the input, links and
devices as outputs, file modes, a full disk, SIGINT/SIGTERM mid-batch (exit
130/143, no partial output, no temporary file or spool folder anywhere),
stdin encodings, over-long lines, memory bounded by characters per chunk.
"""

from __future__ import annotations

import errno
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap.cli import main
from dustmap.io import csvin

GOOD = "m1,m2,v,phi1,phi2\n1e-3,1e-3,10,0.15,0.15\n1e-3,1,200,0.15,0.64\n"
REPO = Path(__file__).resolve().parents[2]


def run(*args, input=None):
    return CliRunner().invoke(main, [str(a) for a in args], input=input, catch_exceptions=False)


def one_line_error(r, *words):
    assert r.exit_code != 0 and r.output.startswith("Error: ") and r.output.count("\n") == 1, r.output
    for w in words:
        assert w in r.output, (w, r.output)


def listing(d: Path):
    return sorted(p.name for p in d.iterdir())


def test_output_naming_the_input_is_refused(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    os.link(src, tmp_path / "hard.csv")
    (tmp_path / "sym.csv").symlink_to(src)
    for out in (src, tmp_path / "hard.csv", tmp_path / "sym.csv", tmp_path / "." / "in.csv"):
        one_line_error(run("classify", "--input", src, "-o", out), "is the input file")
    assert src.read_text() == GOOD


def test_existing_output_keeps_its_mode_and_links(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    out = tmp_path / "out.csv"
    out.write_text("old")
    os.chmod(out, 0o600)
    assert run("classify", "--input", src, "-o", out).exit_code == 0
    assert stat.S_IMODE(out.stat().st_mode) == 0o600 and out.read_text().startswith("# dustmap ")
    real = tmp_path / "real.csv"
    real.write_text("old")
    (tmp_path / "link.csv").symlink_to(real)
    assert run("classify", "--input", src, "-o", tmp_path / "link.csv").exit_code == 0
    assert (tmp_path / "link.csv").is_symlink() and real.read_text().startswith("# dustmap ")
    os.chmod(real, 0o400)
    if os.geteuid() != 0:  # root may write anything
        one_line_error(run("classify", "--input", src, "-o", real), "Permission denied")


def test_devices_are_written_in_place(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    (tmp_path / "null.csv").symlink_to("/dev/null")
    assert run("classify", "--input", src, "-o", tmp_path / "null.csv").exit_code == 0
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    for name in ("full.csv", "full.npz", "full.jsonl"):
        (tmp_path / name).symlink_to("/dev/full")
        one_line_error(run("classify", "--input", src, "-o", tmp_path / name), "cannot write output", "No space left")
    assert listing(tmp_path) == ["full.csv", "full.jsonl", "full.npz", "in.csv", "null.csv"]


@pytest.mark.parametrize("suffix,cls,method", [(".npz", "NpzStream", "append"), (".csv", "CsvWriter", "write"), (".jsonl", "JsonWriter", "write")])
def test_full_disk_mid_batch_leaves_the_old_output(tmp_path, monkeypatch, suffix, cls, method):
    from dustmap.io import npzstream, writers

    src = tmp_path / "in.csv"
    src.write_text("m1,m2,v,phi1,phi2\n" + "1e-3,1,200,0.15,0.64\n" * 5000)
    out = tmp_path / f"out{suffix}"
    out.write_bytes(b"the old, good output")
    owner = npzstream if cls == "NpzStream" else writers
    real = getattr(getattr(owner, cls), method)
    calls = []

    def full(self, *a):  # the disk fills up at the second chunk
        calls.append(1)
        if len(calls) > 1:
            raise OSError(errno.ENOSPC, "No space left on device")
        return real(self, *a)

    monkeypatch.setattr(getattr(owner, cls), method, full)
    r = run("classify", "--input", src, "-o", out, "--chunk-size", 1000)
    one_line_error(r, "cannot write output", "No space left on device")
    assert len(calls) == 2
    assert out.read_bytes() == b"the old, good output"
    assert listing(tmp_path) == ["in.csv", out.name]


def _big_npz(path: Path, n: int):
    rng = np.random.default_rng(0)
    np.savez(path, m1=10 ** rng.uniform(-12, 2, n), m2=10 ** rng.uniform(-12, 2, n), v=10 ** rng.uniform(-4, 4, n),
             phi1=rng.uniform(0.05, 1, n), phi2=rng.uniform(0.05, 1, n))


@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
@pytest.mark.parametrize("stdin", [False, True])
def test_signal_mid_batch(tmp_path, sig, code, stdin):
    """A signal while the output is being written: exit 130/143, the old output intact, nothing left anywhere."""
    work, tmpdir = tmp_path / "work", tmp_path / "tmp"
    work.mkdir()
    tmpdir.mkdir()
    if stdin:
        src = work / "in.csv"
        rng = np.random.default_rng(1)
        rows = np.column_stack([10 ** rng.uniform(-6, 0, 300_000), 10 ** rng.uniform(-6, 0, 300_000), 10 ** rng.uniform(0, 3, 300_000)])
        src.write_text("m1,m2,v,phi1,phi2\n" + "".join(f"{a!r},{b!r},{c!r},0.15,0.64\n" for a, b, c in rows.tolist()))
    else:
        src = work / "in.npz"
        _big_npz(src, 2_000_000)
    out = work / "out.npz"
    out.write_bytes(b"old")
    env = {**os.environ, "TMPDIR": str(tmpdir), "PYTHONPATH": str(REPO)}
    args = [sys.executable, "-m", "dustmap", "outcome", "--input", "-" if stdin else str(src), "-o", str(out), "-q", "--chunk-size", "20000"]
    feed = open(src, "rb") if stdin else subprocess.DEVNULL
    proc = subprocess.Popen(args, cwd=work, env=env, stdin=feed, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if stdin:
        feed.close()  # the child has its own copy
    deadline = time.time() + 60
    while time.time() < deadline and not any(n.startswith(".out.npz") or n.startswith(".dustmap-spool") for n in os.listdir(work)):
        time.sleep(0.02)
    time.sleep(0.3)  # well inside the batch
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert b"Traceback" not in err
    assert out.read_bytes() == b"old"
    assert listing(work) == sorted(["out.npz", src.name]) and listing(tmpdir) == []


def test_stdin_like_a_file():
    r = run("classify", "--input", "-", input=b"\xef\xbb\xbf" + GOOD.encode())
    assert r.exit_code == 0 and r.output.count("\n") == 4
    one_line_error(run("classify", "--input", "-", input=b"m1,m2,v,phi1,phi2\n\xff\xfe,1,1,1,1\n"), "<stdin>", "not UTF-8")


def test_bounded_lines_and_chunks(tmp_path, monkeypatch):
    f = tmp_path / "long.csv"
    f.write_text("m1,m2,v,phi1,phi2\n" + "1" * (csvin.MAX_LINE_CHARS + 10) + "\n")
    one_line_error(run("classify", "--input", f), "line 2 is longer than")
    # many ignored columns: a chunk ends by characters, and keeps only the five input fields
    wide = tmp_path / "wide.csv"
    extra = ",".join(f"x{i}" for i in range(200))
    wide.write_text("m1,m2,v,phi1,phi2," + extra + "\n" + "".join(f"1e-3,1,200,0.15,0.64,{extra}\n" for _ in range(500)))
    monkeypatch.setattr(csvin, "CHUNK_CHARS", 20_000)
    chunks = list(csvin.CsvReader(str(wide), chunk_rows=10_000))
    assert len(chunks) > 10 and sum(len(c) for c in chunks) == 500
    assert max(len(c) for c in chunks) * (len(extra) + 20) < 3 * 20_000
    big_field = tmp_path / "field.csv"
    big_field.write_text("m1,m2,v,phi1,phi2\n" + '"' + "1" * 200_000 + '",1,1,1,1\n')
    one_line_error(run("classify", "--input", big_field), "malformed CSV", "field larger than field limit")

"""Red-team cases of batch input and output (issue 12), kept as tests.

Before the fixes: a legal output name near 255 bytes was refused (its
temporary name was too long); a FIFO CSV input with an .npz output hung (its
rows were counted by reading it once); an .npz symlinked to /dev/zero was read
to its end by zipfile (the kernel's OOM killer ended it at 21 GB); an .npz
header promising 1e12 rows made a 16 TB sparse temporary file; a negative
shape gave an empty, "successful" result; duplicate members were read
silently; a closed stdout lost the result with exit status 0 or a traceback; a
full stdout (/dev/full) was a traceback; file names and header cells with
newlines or escape sequences broke the one-line error; positional values and
--rm took Python's float syntax (1_000, full-width digits).
"""

from __future__ import annotations

import os
import resource
import struct
import subprocess
import sys
import threading
import zipfile
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap.cli import main

GOOD = "m1,m2,v,phi1,phi2\n1e-3,1e-3,10,0.15,0.15\n1e-3,1,200,0.15,0.64\n"
COLS = dict(m1=[1e-3, 1e-3], m2=[1e-3, 1.0], v=[10.0, 200.0], phi1=[0.15, 0.15], phi2=[0.15, 0.64])
REPO = Path(__file__).resolve().parents[2]


def run(*args, input=None):
    return CliRunner().invoke(main, [str(a) for a in args], input=input, catch_exceptions=False)


def one_line_error(r, *words, code=None):
    assert r.exit_code != 0 and r.output.startswith("Error: ") and r.output.count("\n") == 1, r.output
    assert code is None or r.exit_code == code, r.exit_code
    for w in words:
        assert w in r.output, (w, r.output)


def cli(*args, stdin=None, stdout=None, limit_memory=False, timeout=60):
    """dustmap in a fresh process (real file descriptors, real signals)."""

    def limits():
        if limit_memory:  # a regression must fail the test, not the machine
            resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))

    return subprocess.run(
        [sys.executable, "-m", "dustmap", *map(str, args)], stdin=stdin if stdin is not None else subprocess.DEVNULL,
        stdout=stdout if stdout is not None else subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout,
        env={**os.environ, "PYTHONPATH": str(REPO)}, preexec_fn=limits,
    )


def _npy(header: str, data: bytes = b"") -> bytes:
    body = header.ljust(117) + "\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(body)) + body.encode() + data


# --------------------------------------------------------------------------
# output paths
# --------------------------------------------------------------------------
def test_output_name_near_the_file_system_limit(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    out = tmp_path / ("a" * 250 + ".csv")  # 254 bytes: legal; ".NAME.xxxxxxxx.tmp" would be 268
    r = run("classify", "--input", src, "-o", out)
    assert r.exit_code == 0, r.output
    assert out.read_text().startswith("# dustmap ") and sorted(os.listdir(tmp_path)) == sorted(["in.csv", out.name])
    wide = tmp_path / ("é" * 125 + ".npz")  # 254 bytes in UTF-8: the temporary name is cut by bytes
    assert run("classify", "--input", src, "-o", wide).exit_code == 0 and np.load(wide)["m1"].size == 2


def test_names_with_newlines_and_escapes_stay_one_line(tmp_path):
    src = tmp_path / "g\nood.csv"
    src.write_text(GOOD)
    one_line_error(run("classify", "--input", src, "-o", src), "g ood.csv: is the input file")
    esc = tmp_path / "esc.csv"
    esc.write_text("m1,m2,v\x1b[31m,phi1\x00,phi2\n")  # a terminal escape and a NUL in a header cell
    r = run("classify", "--input", esc)
    one_line_error(r, "missing columns v, phi1", "v\\x1b[31m", "phi1\\x00")
    assert "\x1b" not in r.output and "\x00" not in r.output
    one_line_error(run("classify", "--input", tmp_path / "no\nsuch.csv"), "no such.csv: input file not found")


def test_fifo_csv_input_with_npz_output_does_not_hang(tmp_path):
    fifo = tmp_path / "in.csv"
    os.mkfifo(fifo)

    def feed():
        with open(fifo, "w") as fh:
            fh.write(GOOD)

    writer = threading.Thread(target=feed, daemon=True)
    writer.start()
    out = tmp_path / "out.npz"
    # the rows of a file are counted before it is read; a FIFO can be read once only, so it is spooled
    r = cli("classify", "--input", fifo, "-o", out, timeout=30)
    writer.join(5)
    assert r.returncode == 0, r.stderr
    assert np.load(out)["m1"].tolist() == COLS["m1"]
    assert sorted(os.listdir(tmp_path)) == ["in.csv", "out.npz"]


# --------------------------------------------------------------------------
# .npz inputs
# --------------------------------------------------------------------------
def test_npz_that_is_not_a_regular_file_is_refused_before_reading(tmp_path):
    (tmp_path / "zero.npz").symlink_to("/dev/zero")
    r = cli("classify", "--input", tmp_path / "zero.npz", limit_memory=True, timeout=30)
    assert r.returncode == 1 and r.stderr.decode().startswith("Error: ") and b"not a regular file" in r.stderr, r.stderr
    os.mkfifo(tmp_path / "fifo.npz")
    one_line_error(run("classify", "--input", tmp_path / "fifo.npz"), "not a regular file")


def _zip(path: Path, members: dict[str, bytes], compression=zipfile.ZIP_STORED):
    with zipfile.ZipFile(path, "w", compression=compression) as z:
        for name, data in members.items():
            z.writestr(name, data)


def _member(values, shape: str | None = None) -> bytes:
    data = np.asarray(values, dtype="<f8").tobytes()
    return _npy(f"{{'descr': '<f8', 'fortran_order': False, 'shape': {shape or f'({len(values)},)'}, }}", data)


@pytest.mark.parametrize(
    "shape,message",
    [
        ("(1000000000000,)", "array 'm1' is truncated: its header says 1000000000000 rows, it holds 2"),
        ("(5,)", "array 'm1' is truncated: its header says 5 rows, it holds 2"),
        ("(-5,)", "array 'm1' has an invalid shape (-5,)"),
    ],
)
def test_npz_header_that_promises_other_rows(tmp_path, shape, message):
    # 1e12 rows: the output reserved 8 TB per column (a sparse file, then EINVAL); -5: an empty "result"
    src = tmp_path / "liar.npz"
    _zip(src, {f"{k}.npy": _member(v, shape if k == "m1" else None) for k, v in COLS.items()})
    one_line_error(run("classify", "--input", src, "-o", tmp_path / "out.npz"), message)
    assert sorted(os.listdir(tmp_path)) == ["liar.npz"]


def test_npz_with_a_member_twice_is_refused(tmp_path):
    src = tmp_path / "dup.npz"
    with zipfile.ZipFile(src, "w") as z:
        for k, v in COLS.items():
            z.writestr(f"{k}.npy", _member(v))
        with pytest.warns(UserWarning, match="Duplicate name"):
            z.writestr("m1.npy", _member([5.0, 5.0]))
    one_line_error(run("classify", "--input", src), "array 'm1' appears more than once")


def test_npz_compression_and_encryption_are_named(tmp_path):
    src = tmp_path / "m.npz"
    _zip(src, {f"{k}.npy": _member(v) for k, v in COLS.items()}, zipfile.ZIP_DEFLATED)
    raw = bytearray(src.read_bytes())
    for sig, at in ((b"PK\x03\x04", 8), (b"PK\x01\x02", 10)):  # compression method 99 everywhere
        i = raw.find(sig)
        while i >= 0:
            raw[i + at:i + at + 2] = struct.pack("<H", 99)
            i = raw.find(sig, i + 4)
    (tmp_path / "m99.npz").write_bytes(bytes(raw))
    one_line_error(run("classify", "--input", tmp_path / "m99.npz"), "compression method this Python cannot read")
    _zip(tmp_path / "plain.npz", {f"{k}.npy": _member(v) for k, v in COLS.items()})
    raw = bytearray((tmp_path / "plain.npz").read_bytes())
    raw[raw.find(b"PK\x03\x04") + 6] |= 1  # the "encrypted" flag of the first member
    raw[raw.find(b"PK\x01\x02") + 8] |= 1
    (tmp_path / "enc.npz").write_bytes(bytes(raw))
    one_line_error(run("classify", "--input", tmp_path / "enc.npz"), "is encrypted")


# --------------------------------------------------------------------------
# stdout closed, full, or a closed pipe
# --------------------------------------------------------------------------
@pytest.mark.parametrize(
    "args",
    [("classify", "1e-3", "1", "200", "0.15", "0.64"), ("outcome", "1e-3", "1", "200", "0.15", "0.64", "--format", "json"),
     ("classify", "--input", "-"), ("params",)],
)
def test_closed_stdout_is_an_error(args):
    # the result went nowhere with exit status 0 (one collision, params) or was an AttributeError traceback (batch)
    r = subprocess.run([sys.executable, "-m", "dustmap", *args], input=GOOD.encode(), stderr=subprocess.PIPE,
                       preexec_fn=lambda: os.close(1), env={**os.environ, "PYTHONPATH": str(REPO)}, timeout=60)
    assert r.returncode == 1 and r.stderr.decode() == "Error: stdout: cannot write output (it is closed)\n", r.stderr


@pytest.mark.parametrize(
    "args,code",
    [(("classify", "1e-3", "1", "200", "0.15", "0.64"), 1), (("classify", "1e-3", "1", "200", "0.15", "0.64", "--format", "json"), 1),
     (("outcome", "--input", "-"), 1), (("params", "--format", "json"), 1), (("params", "--list"), 1), (("check", "{pinned}"), 2)],
)
def test_full_stdout_is_one_line_not_a_traceback(tmp_path, args, code):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    pinned = tmp_path / "pinned.jsonl"
    assert run("classify", "--input", "-", "-o", pinned, input=GOOD).exit_code == 0
    with open("/dev/full", "w") as full:
        r = subprocess.run([sys.executable, "-m", "dustmap", *(a.format(pinned=pinned) for a in args)], input=GOOD.encode(),
                           stdout=full, stderr=subprocess.PIPE, env={**os.environ, "PYTHONPATH": str(REPO)}, timeout=60)
    err = r.stderr.decode()
    assert r.returncode == code and err.startswith("Error: stdout: cannot write") and err.count("\n") == 1, err
    assert "No space left on device" in err


# --------------------------------------------------------------------------
# numbers one way on the command line
# --------------------------------------------------------------------------
@pytest.mark.parametrize("text", ["1_000", "\uff11", "0x10", "1e", "--1"])
def test_positional_values_are_decimal_numbers(text):
    r = run("classify", "1e-3", "1", text, "0.15", "0.64")
    one_line_error(r, "v must be a number" if text != "--1" else "no such option", code=2)


def test_positional_nan_and_inf_are_named_not_finite():
    one_line_error(run("classify", "1e-3", "1", "nan", "0.15", "0.64"), "v must be finite, got nan")
    one_line_error(run("classify", "--", "-inf", "1", "10", "0.15", "0.64"), "m1 must be finite, got -inf")


def test_number_options_are_decimal_numbers(tmp_path):
    one_line_error(run("classify", "1e-3", "1", "200", "0.15", "0.64", "--rm", "1_0"), "'--rm': '1_0' is not a number", code=2)
    one_line_error(run("classify", "1e-3", "1", "200", "0.15", "0.64", "--rm", "\uff11\uff10"), "is not a number", code=2)
    one_line_error(run("classify", "1e-3", "1", "200", "0.15", "0.64", "--rm", "nan"), "critical mass ratio must be a finite number", code=2)
    assert '"r_m": 20.0' in run("classify", "1e-3", "1", "200", "0.15", "0.64", "--rm", "2e1", "--format", "json").output
    pinned = tmp_path / "p.jsonl"
    assert run("classify", "--input", "-", "-o", pinned, input=GOOD).exit_code == 0
    one_line_error(run("check", pinned, "--rtol", "1_0"), "'--rtol': '1_0' is not a number", code=2)


def test_csv_cell_with_an_invisible_blank_is_shown():
    # "'1e-3' is not a number" named a cell that looked fine: it starts with a no-break space
    r = run("classify", "--input", "-", input="m1,m2,v,phi1,phi2\n\u00a01e-3,1e-3,10,0.15,0.15\n")
    one_line_error(r, "column 'm1': '\\xa01e-3' is not a number")


# --------------------------------------------------------------------------
# the output is the input, on another file system, written twice at once
# --------------------------------------------------------------------------
def test_output_naming_the_file_on_stdin_is_refused(tmp_path):
    # `--input - -o data.csv < data.csv` replaced the input with the result
    data = tmp_path / "data.csv"
    data.write_text(GOOD)
    with open(data, "rb") as fh:
        r = cli("classify", "--input", "-", "-o", data, stdin=fh)
    assert r.returncode == 1 and r.stderr.decode() == f"Error: {data}: is the file on stdin; write the result to another file\n"
    assert data.read_text() == GOOD and os.listdir(tmp_path) == ["data.csv"]
    with open(data, "rb") as fh:  # another output is fine
        assert cli("classify", "--input", "-", "-o", tmp_path / "out.csv", stdin=fh).returncode == 0


def test_output_on_another_file_system(tmp_path):
    shm = Path("/dev/shm")
    if not shm.is_dir() or not os.access(shm, os.W_OK):
        pytest.skip("no writable /dev/shm")
    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    out = shm / f"dustmap-redteam-{os.getpid()}.npz"
    try:
        assert run("classify", "--input", src, "-o", out).exit_code == 0 and np.load(out)["m1"].size == 2
        assert not [n for n in os.listdir(shm) if n.startswith(f".{out.name}")]
    finally:
        out.unlink(missing_ok=True)


def test_two_runs_writing_one_output_leave_one_complete_file(tmp_path):
    src = tmp_path / "in.csv"
    src.write_text("m1,m2,v,phi1,phi2\n" + "1e-3,1,200,0.15,0.64\n" * 30_000)
    out = tmp_path / "same.csv"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    procs = [subprocess.Popen([sys.executable, "-m", "dustmap", "classify", "--input", str(src), "-o", str(out), "-q",
                               "--chunk-size", "1000", *extra], env=env, stderr=subprocess.PIPE)
             for extra in ([], ["--set", "epsilon=0.2"], [], ["--set", "epsilon=0.2"])]
    for p in procs:
        assert p.wait(timeout=120) == 0, p.stderr.read()
        p.stderr.close()
    assert sorted(os.listdir(tmp_path)) == ["in.csv", "same.csv"]
    r = run("check", out)  # one run's output, whole: never an interleaving
    assert r.exit_code == 0 and "30000 records checked, all agree" in r.output, r.output


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0, reason="only root may give a file away")
def test_replacing_an_output_keeps_its_owner(tmp_path):
    # as root (a container, sudo), the replaced file became root's
    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    out = tmp_path / "out.csv"
    out.write_text("old")
    os.chown(out, 1234, 5678)
    os.chmod(out, 0o640)
    assert run("classify", "--input", src, "-o", out).exit_code == 0
    st = out.stat()
    assert (st.st_uid, st.st_gid, st.st_mode & 0o7777) == (1234, 5678, 0o640) and out.read_text().startswith("# dustmap")


def test_input_that_grows_while_it_is_read(tmp_path, monkeypatch):
    # a CSV still being written: its lines were counted for the .npz, then more came (a ValueError traceback)
    from dustmap.io import csvin

    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    monkeypatch.setattr(csvin.CsvReader, "capacity", lambda self: 1)  # as if the second row came after the count
    one_line_error(run("classify", "--input", src, "-o", tmp_path / "out.npz"), "more rows than the 1 counted before the run")
    assert os.listdir(tmp_path) == ["in.csv"]


def test_output_with_a_trailing_slash_names_a_folder(tmp_path):
    # "-o out.csv/" wrote the file out.csv
    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    one_line_error(run("classify", "--input", src, "-o", f"{tmp_path}/out.csv/"), "cannot write output (Is a directory)")
    assert os.listdir(tmp_path) == ["in.csv"]


def test_closed_stdin_is_not_a_file_named_stdin(tmp_path):
    # "<stdin>: input file not found" (and a file named "<stdin>" in the folder was read instead)
    (tmp_path / "<stdin>").write_text(GOOD)
    r = subprocess.run([sys.executable, "-m", "dustmap", "classify", "--input", "-"], cwd=tmp_path, capture_output=True,
                       preexec_fn=lambda: os.close(0), env={**os.environ, "PYTHONPATH": str(REPO)}, timeout=60)
    assert r.returncode == 1 and r.stderr.decode() == "Error: <stdin>: cannot read input (stdin is closed)\n" and r.stdout == b""


def test_error_messages_quote_cells_as_they_are():
    # a CSV written with numpy 2 reprs: the message said "'0.5' is not a number" (np.float64(...) was rewritten away)
    r = run("classify", "--input", "-", input="m1,m2,v,phi1,phi2\nnp.float64(0.5),1e-3,10,0.15,0.15\n")
    one_line_error(r, "column 'm1': 'np.float64(0.5)' is not a number")


def test_spool_replay_holds_a_bounded_block(tmp_path):
    # stdin -> .npz replayed the spool 1 Mi rows of every column at once: 480 MB peak for an outcome batch
    from dustmap.io.writers import _Spool

    layout = [(f"c{k}", np.dtype("f8")) for k in range(50)]
    spool = _Spool(layout, str(tmp_path))
    for _ in range(3):
        spool.append({name: np.zeros(50_000) for name, _ in layout})

    class Stream:
        most = 0

        def append(self, arrays):
            Stream.most = max(Stream.most, len(next(iter(arrays.values()))))

    spool.replay(Stream())
    spool.cleanup()
    assert 0 < Stream.most <= 1 << 16 and os.listdir(tmp_path) == []


def test_npz_output_on_a_device_or_a_pipe(tmp_path):
    # -> /dev/null: "cannot write output (Invalid argument)" (truncate of a device); a FIFO: "(UnsupportedOperation)"
    src = tmp_path / "in.csv"
    src.write_text(GOOD)
    (tmp_path / "null.npz").symlink_to("/dev/null")
    assert run("classify", "--input", src, "-o", tmp_path / "null.npz").exit_code == 0
    fifo = tmp_path / "pipe.npz"
    os.mkfifo(fifo)
    def read_all():
        with open(fifo, "rb") as fh:
            fh.read()

    drain = threading.Thread(target=read_all, daemon=True)
    drain.start()
    one_line_error(run("classify", "--input", src, "-o", fifo), "an .npz is written by seeking: a file, not a pipe")
    drain.join(5)
    assert sorted(os.listdir(tmp_path)) == ["in.csv", "null.npz", "pipe.npz"]

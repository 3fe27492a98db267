"""The .npz batch reader: stored members read in place and checked by CRC-32, compressed ones through zipfile;
the checksums it hands on make the echoed output columns' CRC-32 without a second pass."""

import io
import os
import struct
import zipfile
import zlib

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap.cli import main
from dustmap.io import crc32
from dustmap.io.npzin import NpzReader
from dustmap.io.npzstream import NpzStream

NAMES = ("m1", "m2", "v", "phi1", "phi2")


def sample(n, seed=3):
    rng = np.random.default_rng(seed)
    m = 10 ** rng.uniform(-12, 2, (2, n))
    return {"m1": m[0], "m2": m[1], "v": 10 ** rng.uniform(-4, 4, n),
            "phi1": rng.uniform(0.05, 1, n), "phi2": rng.uniform(0.05, 1, n)}


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], prog_name="dustmap", catch_exceptions=False)


def one_line_error(r, *words):
    assert r.exit_code != 0 and r.output.startswith("Error: ") and r.output.count("\n") == 1, r.output
    for w in words:
        assert w in r.output, (w, r.output)


def test_crc32_combine_and_zero_runs_equal_zlib():
    rng = np.random.default_rng(1)
    for _ in range(200):
        a, b = rng.bytes(int(rng.integers(0, 3000))), rng.bytes(int(rng.integers(0, 3000)))
        assert crc32.combine(zlib.crc32(a), zlib.crc32(b), len(b)) == zlib.crc32(a + b)
        k = int(rng.integers(0, 5000))
        assert crc32.zeros(zlib.crc32(a), k) == zlib.crc32(bytes(k), zlib.crc32(a))
    assert crc32.zeros(7, 3 << 20) == zlib.crc32(bytes(3 << 20), 7)  # beyond the lengths of the test loop
    with pytest.raises(ValueError):
        crc32.combine(0, 0, -1)


@pytest.mark.parametrize("chunk", [1, 7, 1000])
def test_stored_and_compressed_inputs_read_alike(tmp_path, chunk):
    cols = sample(1001)
    np.savez(tmp_path / "s.npz", **cols)
    np.savez_compressed(tmp_path / "c.npz", **cols)
    got = {}
    for name in ("s", "c"):
        chunks = list(NpzReader(str(tmp_path / f"{name}.npz"), chunk))
        got[name] = {k: np.concatenate([getattr(c, k) for c in chunks]) for k in NAMES}
        assert [c.start for c in chunks] == list(range(1, 1002, chunk))
        if name == "s":  # read in place: each chunk carries its arrays' checksums, and they are read-only
            c = chunks[-1]
            assert all(c.crcs[k] == zlib.crc32(getattr(c, k).tobytes()) for k in NAMES)
            assert not c.m1.flags.writeable
        else:
            assert all(not c.crcs for c in chunks)
    for k in NAMES:
        assert np.array_equal(got["s"][k], cols[k]) and np.array_equal(got["c"][k], cols[k])


def test_an_archive_of_stored_and_compressed_members(tmp_path):
    cols = sample(2000)
    path = tmp_path / "mixed.npz"
    with zipfile.ZipFile(path, "w") as zf:
        for i, (k, v) in enumerate(cols.items()):
            buf = io.BytesIO()
            np.lib.format.write_array(buf, v)
            zf.writestr(f"{k}.npy", buf.getvalue(), compress_type=zipfile.ZIP_DEFLATED if i % 2 else zipfile.ZIP_STORED)
    chunks = list(NpzReader(str(path), 300))
    assert set(chunks[0].crcs) == {"m1", "v", "phi2"}  # the stored ones
    for k in NAMES:
        assert np.array_equal(np.concatenate([getattr(c, k) for c in chunks]), cols[k])


def test_npz_output_is_the_same_file_from_stored_and_compressed_input(tmp_path):
    cols = sample(3000)
    np.savez(tmp_path / "s.npz", **cols)
    np.savez_compressed(tmp_path / "c.npz", **cols)
    for kind in ("classify", "outcome"):
        for name in ("s", "c"):
            r = run(kind, "--input", tmp_path / f"{name}.npz", "-o", tmp_path / f"{kind}-{name}.npz", "--chunk-size", 700)
            assert r.exit_code == 0, r.output
        out = tmp_path / f"{kind}-s.npz"
        assert out.read_bytes() == (tmp_path / f"{kind}-c.npz").read_bytes()
        assert zipfile.ZipFile(out).testzip() is None  # every CRC-32 checks, the echoed columns' included
        with np.load(out, allow_pickle=False) as d:
            assert all(np.array_equal(d[k], cols[k]) for k in NAMES)


def test_other_dtypes_are_converted_and_summed_again(tmp_path):
    cols = sample(500)
    np.savez(tmp_path / "in.npz", m1=cols["m1"].astype(">f8"), m2=cols["m2"].astype(np.float32),
             v=cols["v"], phi1=cols["phi1"], phi2=cols["phi2"])
    assert run("classify", "--input", tmp_path / "in.npz", "-o", tmp_path / "out.npz").exit_code == 0
    assert zipfile.ZipFile(tmp_path / "out.npz").testzip() is None
    with np.load(tmp_path / "out.npz") as d:
        assert d["m1"].dtype == np.float64 and np.array_equal(d["m1"], cols["m1"])
        assert np.array_equal(d["m2"], cols["m2"].astype(np.float32).astype(np.float64))


def _member_data_offset(path, name):
    with zipfile.ZipFile(path) as zf:
        info = zf.getinfo(name + ".npy")
    raw = path.read_bytes()
    n, e = struct.unpack("<HH", raw[info.header_offset + 26:info.header_offset + 30])
    return info.header_offset + 30 + n + e + 128, info  # numpy's v1.0 headers are 128 bytes here


def test_a_flipped_byte_of_a_stored_member_is_a_one_line_error(tmp_path):
    src = tmp_path / "in.npz"
    np.savez(src, **sample(3000))
    raw = bytearray(src.read_bytes())
    at, _ = _member_data_offset(src, "v")
    raw[at + 8 * 2345 + 3] ^= 0x10  # a plausible number still: only the checksum can tell
    src.write_bytes(bytes(raw))  # (beyond the 4 KiB zipfile reads ahead with the header, and checks if it is all)
    one_line_error(run("classify", "--input", src, "-o", tmp_path / "out.npz", "--chunk-size", 1000),
                   "in.npz: corrupt .npz file (array 'v' fails its CRC-32 check)")
    assert sorted(os.listdir(tmp_path)) == ["in.npz"]


def test_a_corrupted_member_offset_is_a_one_line_error(tmp_path):
    src = tmp_path / "in.npz"
    np.savez(src, **sample(50))
    raw = bytearray(src.read_bytes())
    with zipfile.ZipFile(src) as zf:
        m1, m2 = zf.getinfo("m1.npy"), zf.getinfo("m2.npy")
    cd = raw.find(b"PK\x01\x02")
    while raw[cd + 46:cd + 52] != b"m2.npy":  # the central directory entry of m2
        cd = raw.find(b"PK\x01\x02", cd + 4)
    assert struct.unpack("<I", raw[cd + 42:cd + 46])[0] == m2.header_offset  # not in a ZIP64 extra field
    for offset, words in ((m1.header_offset, "corrupt .npz file"), (m2.header_offset + 200, "corrupt .npz file")):
        bad = bytearray(raw)
        bad[cd + 42:cd + 46] = struct.pack("<I", offset)  # m2's local header: m1's, or the middle of m2's data
        (tmp_path / "bad.npz").write_bytes(bytes(bad))
        one_line_error(run("classify", "--input", tmp_path / "bad.npz", "-o", tmp_path / "out.npz"), "bad.npz", words)
    assert sorted(os.listdir(tmp_path)) == ["bad.npz", "in.npz"]


def test_a_member_with_a_tail_is_read_and_its_tail_checked(tmp_path):
    # a dustmap output of a CSV input: members reserve more rows than they hold (zero padding after the array)
    cols = sample(1000)
    path = tmp_path / "padded.npz"
    with open(path, "wb") as fh:
        s = NpzStream(fh, [(k, "f8") for k in NAMES], 2000)
        s.append(cols)
        s.close({})
    assert zipfile.ZipFile(path).testzip() is None
    chunks = list(NpzReader(str(path), 300))
    assert np.array_equal(np.concatenate([c.v for c in chunks]), cols["v"]) and chunks[-1].crcs
    raw = bytearray(path.read_bytes())
    at, _ = _member_data_offset(path, "phi2")
    raw[at + 8 * 1500] = 1  # in the padding: numpy.load never reads it, the checksum does
    path.write_bytes(bytes(raw))
    with pytest.raises(ValueError, match="array 'phi2' fails its CRC-32 check"):
        list(NpzReader(str(path), 300))


def test_empty_arrays_are_checked_too(tmp_path):
    src = tmp_path / "e.npz"
    np.savez(src, **{k: np.zeros(0) for k in NAMES})
    assert run("classify", "--input", src, "-o", tmp_path / "out.npz").exit_code == 0
    with open(src, "wb") as fh:  # no rows, 2000 reserved: a tail beyond what zipfile reads with the header
        NpzStream(fh, [(k, "f8") for k in NAMES], 2000).close({})
    assert run("classify", "--input", src, "-o", tmp_path / "out.npz").exit_code == 0
    raw = bytearray(src.read_bytes())
    at, _ = _member_data_offset(src, "m1")
    raw[at + 8 * 1500] = 1
    src.write_bytes(bytes(raw))
    one_line_error(run("classify", "--input", src, "-o", tmp_path / "out2.npz"), "array 'm1' fails its CRC-32 check")
    assert not (tmp_path / "out2.npz").exists()


def test_stream_with_known_checksums_writes_the_same_bytes(tmp_path):
    cols = sample(999)
    for name, known in (("a", False), ("b", True)):
        with open(tmp_path / f"{name}.npz", "wb") as fh:
            s = NpzStream(fh, [(k, "f8") for k in NAMES], 999)
            for lo in range(0, 999, 250):
                part = {k: v[lo:lo + 250].copy() for k, v in cols.items()}
                s.append(part, {k: zlib.crc32(v) for k, v in part.items()} if known else None)
            s.close({})
    assert (tmp_path / "a.npz").read_bytes() == (tmp_path / "b.npz").read_bytes()
    assert zipfile.ZipFile(tmp_path / "b.npz").testzip() is None


def test_zero_chunks_are_holes_in_a_new_file_and_written_into_an_old_one(tmp_path):
    rng = np.random.default_rng(8)
    x, z, code = rng.random(300_000), np.zeros(300_000), np.zeros(300_000, dtype=np.int8)
    z[250_000] = -0.0  # a negative zero is not zero bytes: that chunk is written
    old = tmp_path / "old.npz"
    old.write_bytes(b"\xff" * 8_000_000)  # a file written in place keeps what was there: no holes
    for path, mode in ((tmp_path / "new.npz", "wb"), (old, "r+b")):
        with open(path, mode) as fh:
            s = NpzStream(fh, [("x", "f8"), ("z", "f8"), ("code", "i1")], x.size)
            for lo in range(0, x.size, 65536):
                s.append({"x": x[lo:lo + 65536], "z": z[lo:lo + 65536], "code": code[lo:lo + 65536]})
            s.close({})
        assert zipfile.ZipFile(path).testzip() is None
        with np.load(path) as d:
            assert np.array_equal(d["x"], x) and np.array_equal(d["z"], z) and np.signbit(d["z"][250_000])
            assert not d["code"].any()
    if hasattr(os.stat(old), "st_blocks"):  # the holes take no space where the file system has them
        assert os.stat(tmp_path / "new.npz").st_blocks * 512 < os.path.getsize(tmp_path / "new.npz") - 1_000_000


def test_zero_test_by_checksum_first():
    from dustmap.io.npzstream import _all_zero

    z = np.zeros(70_000)
    inner = z.copy()
    inner[35_000] = 1e-300  # first and last bytes zero: the checksum (or the pass) must find it
    neg = z.copy()
    neg[1] = -0.0
    for buf, want in ((z, True), (inner, False), (neg, False), (z[:0], False)):
        seed = 12345
        assert _all_zero(buf) is want
        assert _all_zero(buf, seed, crc32.update(buf, seed)) is want

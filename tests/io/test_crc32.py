"""crc32.update: zlib's CRC-32 values whichever implementation computes them (libdeflate where the system has it)."""

import zlib

import numpy as np
import pytest
from click.testing import CliRunner

from dustmap.cli import main
from dustmap.io import crc32


@pytest.fixture
def fresh(monkeypatch):
    """crc32 looks for its implementation again at the next call (and forgets it after the test)."""
    monkeypatch.setattr(crc32, "_fast", crc32._UNSET)
    return monkeypatch


@pytest.mark.parametrize("forced", [None, "zlib"])
def test_update_equals_zlib_for_every_kind_of_buffer(fresh, forced):
    if forced:
        fresh.setenv("DUSTMAP_CRC32", forced)
    rng = np.random.default_rng(5)
    data = rng.integers(0, 256, 3 << 16, dtype=np.uint8)
    lengths = [0, 1, 7, crc32._FAST_MIN - 1, crc32._FAST_MIN, crc32._FAST_MIN + 1, 65535, 1 << 17]
    for n in lengths + [int(k) for k in rng.integers(0, 3 << 16, 20)]:
        for off in (0, 1, 5):  # unaligned starts
            a = data[off:off + n]
            seed = int(rng.integers(0, 1 << 32))
            want = zlib.crc32(a, seed)
            ro = a.copy()
            ro.flags.writeable = False
            assert crc32.update(a, seed) == want
            assert crc32.update(ro, seed) == want
            assert crc32.update(a.tobytes(), seed) == want
            assert crc32.update(bytearray(a.tobytes()), seed) == want
            assert crc32.update(memoryview(a.tobytes()), seed) == want
            assert crc32.update(a.view(np.int8)) == zlib.crc32(a)
    f = rng.random(10_000)
    assert crc32.update(f) == zlib.crc32(f) and crc32.update(f[:9999].view(np.uint8)[3:]) == zlib.crc32(f[:9999].view(np.uint8)[3:])
    assert crc32.implementation() == ("zlib" if forced else crc32.implementation())


def test_a_non_contiguous_array_is_refused_as_zlib_refuses_it(fresh):
    a = np.arange(20_000, dtype=np.float64)[::2]
    with pytest.raises(ValueError, match="contiguous") as want:
        zlib.crc32(a)
    with pytest.raises(ValueError, match="contiguous") as got:
        crc32.update(a)
    assert str(got.value) == str(want.value)


def test_without_the_library_or_with_a_wrong_one_zlib_is_used(fresh):
    import ctypes

    def missing(name):
        raise OSError(f"{name}: cannot open shared object file")

    fresh.setattr(ctypes, "CDLL", missing)
    assert crc32.implementation() == "zlib"
    assert crc32.update(b"123456789") == 0xCBF43926

    class Wrong:  # a library of that name whose function does not give zlib's checksums
        @staticmethod
        def libdeflate_crc32(crc, address, size):
            return 0

    fresh.setattr(crc32, "_fast", crc32._UNSET)
    fresh.setattr(ctypes, "CDLL", lambda name: Wrong())
    assert crc32.implementation() == "zlib"
    big = bytes(range(256)) * 100
    assert crc32.update(big, 3) == zlib.crc32(big, 3)


def test_the_npz_output_is_the_same_bytes_with_either_implementation(tmp_path, fresh):
    rng = np.random.default_rng(2)
    n = 70_000  # two chunks at the default chunk size
    np.savez(tmp_path / "in.npz", m1=10 ** rng.uniform(-12, 2, n), m2=10 ** rng.uniform(-12, 2, n),
             v=10 ** rng.uniform(-4, 4, n), phi1=rng.uniform(0.05, 1, n), phi2=rng.uniform(0.05, 1, n))
    outputs = []
    for forced in ("", "zlib"):
        fresh.setattr(crc32, "_fast", crc32._UNSET)
        fresh.setenv("DUSTMAP_CRC32", forced)
        out = tmp_path / f"out-{forced or 'default'}.npz"
        r = CliRunner().invoke(main, ["outcome", "--input", str(tmp_path / "in.npz"), "-o", str(out), "-q"], catch_exceptions=False)
        assert r.exit_code == 0, r.output
        outputs.append(out.read_bytes())
    assert outputs[0] == outputs[1]
    assert CliRunner().invoke(main, ["check", str(tmp_path / "out-zlib.npz")]).exit_code == 0

"""CRC-32 arithmetic without the data, and the .npz stream taking the checksums a caller knows."""

import zipfile
import zlib

import numpy as np
import pytest

from dustmap.io import crc32
from dustmap.io.npzstream import NpzStream

NAMES = ("m1", "m2", "v", "phi1", "phi2")


def sample(n, seed=3):
    rng = np.random.default_rng(seed)
    m = 10 ** rng.uniform(-12, 2, (2, n))
    return {"m1": m[0], "m2": m[1], "v": 10 ** rng.uniform(-4, 4, n),
            "phi1": rng.uniform(0.05, 1, n), "phi2": rng.uniform(0.05, 1, n)}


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

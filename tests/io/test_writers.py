"""Batch writers: the column-wise paths equal the record-by-record definitions, the .npz stream is a valid archive."""

import json
import os
import shutil
import subprocess
import zipfile
import zlib

import numpy as np
import pytest
from numpy.testing import assert_allclose

import dustmap
from dustmap.io.batch import Chunk
from dustmap.io.columns import LEGENDS, OUTCOME_COLUMNS, PRODUCT_FIELDS
from dustmap.io.jsonlines import classification_lines
from dustmap.io.meta import meta, meta_json
from dustmap.io.npzstream import NpzStream, _replace_header_crc
from dustmap.io.records import classification_records
from dustmap.io.textfmt import float_texts
from dustmap.io.writers import BatchSpec


def sample(n, seed):
    rng = np.random.default_rng(seed)
    mp = 10 ** rng.uniform(-12, 2, n)
    ratio = 10 ** rng.choice([0.0, 0.5, 3.0, 7.0], n)
    phi = rng.choice([0.15, 0.3, 0.64, 0.9], (2, n))
    v = 10 ** rng.uniform(-4, 4, n)
    swap = rng.random(n) < 0.5
    m1, m2 = np.where(swap, mp * ratio, mp), np.where(swap, mp, mp * ratio)
    return m1, m2, v, phi[0], phi[1]


@pytest.mark.parametrize("echo,support", [(True, False), (False, False), (True, True), (False, True)])
def test_json_lines_are_json_dumps_of_the_records_byte_for_byte(params, echo, support):
    arrays = sample(20_000, 1)
    c = dustmap.classify(*arrays, params)
    assert {o["label"] for i in range(0, 20_000, 97) for o in c.outcomes(i)} >= {"S1", "S2", "B1", "F1", "F2"}
    fast = classification_lines(c, 7, meta_json("classify", params), echo, support)
    slow = [json.dumps(r, allow_nan=False) for r in classification_records(c, 7, meta("classify", params), echo, support)]
    assert fast == slow
    if support:
        recs = [json.loads(x) for x in fast]
        assert {r["support"]["experiment"] is None for r in recs} == {True, False}  # cc has no box: null
    assert classification_lines(c)[:50] == [json.dumps(r) for r in classification_records(c)][:50]


def test_float_texts_round_trip_and_categorical_path():
    rng = np.random.default_rng(2)
    for a in (10 ** rng.uniform(-300, 300, 5000), rng.choice([0.0, 1.0, 0.5, 1e-4], 5000), np.array([5e-324, 1e308, 0.1])):
        t = float_texts(a)
        assert t == list(map(repr, a.tolist()))
        assert np.array_equal(np.array(t, dtype=float), a)


def test_outcome_columns_follow_the_reported_order(params):
    arrays = sample(5000, 3)
    o = dustmap.outcome(*arrays, params)
    cols = {c.name: c for c in BatchSpec("outcome", params).columns(Chunk(1, *arrays), o)}
    assert list(cols) == list(BatchSpec("outcome", params).names)
    c = o.classification
    swap = (c.alt_label >= 0) & (1 - c.p_label > c.p_label)
    assert swap.any() and (~swap).any()
    first = np.where(swap[:, None], o.alternative.mass, o.primary.mass)
    assert_allclose(np.stack([cols[f"label_mass_{s}"].values for s in ("target", "projectile", "half")], -1), first, rtol=0)
    # the products of the reported label conserve mass: m1 + m2 = aggregates + fragments
    for b in ("label", "breakup"):
        total = sum(cols[f"{b}_{f}"].values for f in ("mass_target", "mass_projectile", "mass_half", "frag_mass"))
        present = total > 0
        assert_allclose(total[present], (arrays[0] + arrays[1])[present], rtol=1e-12)
    assert cols["label"].legend == LEGENDS["label"] and len(OUTCOME_COLUMNS) == 10 + 3 * len(PRODUCT_FIELDS)


def test_crc_of_a_member_whose_header_changes():
    rng = np.random.default_rng(4)
    for _ in range(30):
        old, new, data = rng.bytes(128), rng.bytes(128), rng.bytes(int(rng.integers(0, 5000)))
        assert _replace_header_crc(zlib.crc32(old + data), old, new, len(data)) == zlib.crc32(new + data)


@pytest.mark.parametrize("capacity_extra", [0, 17])
def test_npz_stream_is_a_valid_archive(tmp_path, capacity_extra):
    rng = np.random.default_rng(5)
    parts = [rng.random(int(k)) for k in (1000, 1, 333, 0, 2048)]
    n = sum(p.size for p in parts)
    path = tmp_path / "s.npz"
    with open(path, "wb") as fh:
        s = NpzStream(fh, [("x", "f8"), ("code", "i1"), ("flag", "?")], n + capacity_extra)
        for p in parts:
            s.append({"x": p, "code": (p * 9).astype(np.int8), "flag": p > 0.5})
        s.close({"code_legend": np.array(["a", "b", ""]), "meta": np.array('{"k": 1}')})
    x = np.concatenate(parts)
    with np.load(path, allow_pickle=False) as d:
        assert d.files == ["x", "code", "flag", "code_legend", "meta"]
        assert np.array_equal(d["x"], x) and np.array_equal(d["code"], (x * 9).astype(np.int8))
        assert np.array_equal(d["flag"], x > 0.5) and d["meta"].item() == '{"k": 1}'
    assert zipfile.ZipFile(path).testzip() is None  # every CRC checks
    if shutil.which("unzip"):
        assert subprocess.run(["unzip", "-tq", str(path)], capture_output=True).returncode == 0
    with pytest.raises(ValueError, match="capacity"):
        with open(tmp_path / "t.npz", "wb") as fh:
            NpzStream(fh, [("x", "f8")], 2).append({"x": np.zeros(3)})


def test_npz_stream_empty(tmp_path):
    with open(tmp_path / "e.npz", "wb") as fh:
        NpzStream(fh, [("x", "f8")], 0).close({})
    with np.load(tmp_path / "e.npz") as d:
        assert d["x"].shape == (0,)
    assert os.path.getsize(tmp_path / "e.npz") < 1000

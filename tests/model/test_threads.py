"""Threads: a code may call dustmap from several threads at once (a Monte Carlo code's workers, a
grid code's radial cells).  Every entry point gives, under concurrency, exactly what it gives alone.

The library keeps no per-call state outside the call (work buffers are allocated per call; the text
formatters' reused buffers are per thread), so each thread's results must equal the serial ones bit
for bit, including the first use of every lazy table (started in all threads at once here).
"""

from concurrent.futures import ThreadPoolExecutor
import threading

import numpy as np

import dustmap
from batch_samples import sample

THREADS = 6


def _fields(c):
    return {k: np.asarray(getattr(c, k)) for k in ("ctype", "label", "alt_label", "p_label", "growth", "alt_growth", "mp", "mt")}


def _same(a: dict, b: dict) -> None:
    for k in a:
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


def _together(jobs):
    """Run ``jobs`` (callables) on THREADS threads that start at the same moment; their results in order."""
    first = min(THREADS, len(jobs))
    barrier = threading.Barrier(first)

    def run(i):
        if i < first:  # the first wave starts together; the rest follow as threads free up
            barrier.wait(timeout=60)
        return jobs[i]()

    with ThreadPoolExecutor(THREADS) as pool:
        return list(pool.map(run, range(len(jobs))))


def test_classify_and_outcome_in_threads(params):
    inputs = [sample(3000, seed) for seed in range(12)]
    serial_c = [_fields(dustmap.classify(*x, params)) for x in inputs]
    serial_o = [np.asarray(dustmap.outcome(*x, params).primary.mass) for x in inputs]
    got_c = _together([lambda x=x: _fields(dustmap.classify(*x, params)) for x in inputs])
    got_o = _together([lambda x=x: np.asarray(dustmap.outcome(*x, params).primary.mass) for x in inputs])
    for a, b in zip(serial_c, got_c):
        _same(a, b)
    for a, b in zip(serial_o, got_o):
        np.testing.assert_array_equal(a, b)


def test_single_collisions_in_threads(params):
    m1, m2, v, f1, f2 = sample(600, 3)
    rows = list(zip(m1.tolist(), m2.tolist(), v.tolist(), f1.tolist(), f2.tolist()))
    serial = [(dustmap.classify(*r, params).label.item(), dustmap.outcome(*r).primary.mass.tolist()) for r in rows]

    def part(k):
        return [(dustmap.classify(*r, params).label.item(), dustmap.outcome(*r).primary.mass.tolist()) for r in rows[k::THREADS]]

    got = _together([lambda k=k: part(k) for k in range(THREADS)])
    for k in range(THREADS):
        assert got[k] == serial[k::THREADS]


def test_one_pairs_object_shared_by_threads(params):
    """One Pairs object, each thread its own velocities (and its own ``out``): the grid-code pattern."""
    m1, m2, _, f1, f2 = sample(20000, 8)
    pairs = dustmap.Pairs(m1, m2, f1, f2, params)
    rng = np.random.default_rng(1)
    vs = [10 ** rng.uniform(-4, 4, m1.size) for _ in range(12)]
    serial = [_fields(dustmap.classify(m1, m2, v, f1, f2, params)) for v in vs]

    def step(v):
        out = pairs.empty()
        first = _fields(pairs.classify(v))
        again = _fields(pairs.classify(v, out=out))
        return first, again

    for (first, again), ref in zip(_together([lambda v=v: step(v) for v in vs]), serial):
        _same(first, ref)
        _same(again, ref)


def test_batch_text_in_threads(params):
    """The CSV and JSON-lines writers (classify and outcome) reuse buffers per thread: concurrent calls give the serial text."""
    from dustmap.io.jsonlines import classification_lines
    from dustmap.io.textrows import csv_text
    from dustmap.io.columns import classify_columns
    from dustmap.io.batch import Chunk

    from dustmap.io.outcomelines import outcome_jsonl

    inputs = [sample(2500, 20 + seed) for seed in range(8)]
    results = [dustmap.classify(*x, params) for x in inputs]
    outcomes = [dustmap.outcome(*x, params) for x in inputs]

    def text(k):
        chunk = Chunk(1, *inputs[k])
        csv = b"".join(bytes(p) for p in csv_text(classify_columns(chunk, results[k], True)))
        lines = b"\n".join(head + bytes(body) for head, body in outcome_jsonl(outcomes[k], params, 1))
        return csv, classification_lines(results[k], 1), lines

    serial = [text(k) for k in range(len(inputs))]
    assert _together([lambda k=k: text(k) for k in range(len(inputs))]) == serial


def test_the_kernel_is_loaded_once_when_threads_ask_at_once(monkeypatch):
    """Threads that ask for the compiled kernel together get one module, loaded (or compiled) once."""
    import time

    from dustmap.model import kernel

    calls = []

    def slow_load():
        calls.append(threading.get_ident())
        time.sleep(0.2)  # as long as a cache load: the other threads arrive meanwhile
        return object()

    monkeypatch.setattr(kernel, "_load", slow_load)
    monkeypatch.setitem(kernel._STATE, "module", None)
    got = _together([kernel.load for _ in range(THREADS)])
    assert len(calls) == 1
    assert all(m is got[0] for m in got)

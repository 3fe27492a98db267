"""Long runs: a Monte Carlo code calls dustmap millions of times, a parameter study with thousands of
parameter sets.  Nothing may accumulate: the per-parameter-set caches (scalar set-up, polygon, kernel
constants) are bounded, and a run of single collisions leaves no memory behind."""

import gc
import tracemalloc
import weakref

import numpy as np

import dustmap


def test_parameter_sets_are_not_kept_alive_by_the_caches():
    refs = []
    for k in range(300):  # a parameter study: a new set per step, each used once on every path
        p = dustmap.load_params(overrides={"v_frag": 50.0 + k})
        dustmap.classify(1e-3, 2e-3, 30.0, 0.3, 0.4, p)  # scalar path
        dustmap.classify(np.array([1e-3, 1.0]), 2e-3, 30.0, 0.3, 0.64, p)  # arrays
        dustmap.outcome(1e-3, 1.0, 200.0, 0.15, 0.64, p)
        refs.append(weakref.ref(p))
        del p
    gc.collect()
    alive = sum(r() is not None for r in refs)
    assert alive <= 70, alive  # the caches keep at most 64 sets each (the same ones)


def test_single_collisions_leave_no_memory_behind(params):
    rng = np.random.default_rng(5)
    rows = list(zip(10 ** rng.uniform(-12, 2, 4000), 10 ** rng.uniform(-12, 2, 4000), 10 ** rng.uniform(-4, 4, 4000),
                    rng.uniform(0.01, 1, 4000), rng.uniform(0.01, 1, 4000)))

    def run():
        for r in rows:
            c = dustmap.classify(*r, params)
            o = dustmap.outcome(*r, params)
            dustmap.draw(o, 0.5)
            del c, o

    run()  # warm-up: every lazy table and cache filled
    gc.collect()
    tracemalloc.start()
    before = tracemalloc.take_snapshot()
    run()
    gc.collect()
    after = tracemalloc.take_snapshot()
    tracemalloc.stop()
    grown = sum(s.size_diff for s in after.compare_to(before, "filename"))
    assert grown < 64 * 1024, grown  # 4000 collisions a run: a leak of even 16 bytes each would show

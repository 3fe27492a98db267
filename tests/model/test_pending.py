"""An Outcome of one collision makes its branches' Products on first access (dustmap/model/pending.py).

Whatever the order and way of reading them (attributes, repr, dataclasses,
pickle, copy, threads), the branches must be the same values, types and dtypes
as those of an outcome read in the natural order, and as the batch path's;
the objects stay frozen, and once every branch is made (or the outcome is
copied or pickled) nothing pending remains.
"""

import copy
import dataclasses
import itertools
import pickle
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

from dustmap import Outcome, Products, outcome
from dustmap.model.pending import PENDING, pending_fields

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks.common import make_sample  # noqa: E402

BRANCHES = ("primary", "alternative", "breakup")
PFIELDS = [f.name for f in dataclasses.fields(Products)]
CASES = [
    (1e-3, 2e-3, 0.01, 0.15, 0.15),  # S1: two empty branches
    (1e-7, 1e-1, 100.0, 0.15, 0.64),  # the Exp 18 island: S2 / B1 and its breakup, three full branches
    (2e-3, 1e-3, 300.0, 0.64, 0.15),  # body 1 is the target
]


def _cases():
    return CASES + list(zip(*(x.tolist() for x in make_sample(300, seed=21))))


def _desc(x):
    """What a user sees of a field: type, dtype, shape, repr, bits."""
    return type(x), getattr(x, "dtype", None), np.shape(x), repr(x), np.asarray(x).tobytes()


def _described(o):
    return {(b, f): _desc(getattr(getattr(o, b), f)) for b in BRANCHES for f in PFIELDS}


def test_any_access_order_gives_the_same_branches(params):
    for args in _cases():
        ref = outcome(*args, params)
        want = _described(ref)
        batch = outcome(*(np.full((1,), a) for a in args), params)
        for b in BRANCHES:
            for f in PFIELDS:
                x, y = getattr(getattr(ref, b), f), getattr(getattr(batch, b), f)
                y = y if f in ("frag_index", "frag_kappa") else y[0]
                assert np.asarray(x).dtype == np.asarray(y).dtype and np.array_equal(x, y), (args, b, f)
        for order in itertools.permutations(BRANCHES):
            o = outcome(*args, params)
            assert PENDING in vars(o)
            for k, b in enumerate(order):
                got = getattr(o, b)
                assert type(got) is Products and getattr(o, b) is got  # made once, then an ordinary field
                assert (PENDING in vars(o)) == (k < 2)
            assert _described(o) == want, (args, order)
            assert repr(o) == repr(ref)
            assert set(vars(o)) == {"classification", *BRANCHES}


def test_other_ways_of_reading(params):
    for args in CASES:
        ref = outcome(*args, params)
        want, text = _described(ref), repr(ref)
        assert repr(outcome(*args, params)) == text
        assert repr(dataclasses.astuple(outcome(*args, params))) == repr(dataclasses.astuple(ref))
        d = dataclasses.asdict(outcome(*args, params))
        assert repr(d) == repr(dataclasses.asdict(ref))
        o = outcome(*args, params)
        assert len(o) == 1 and o.classification.label == ref.classification.label and PENDING in vars(o)
        for made in (pickle.loads(pickle.dumps(outcome(*args, params))), copy.copy(outcome(*args, params)), copy.deepcopy(outcome(*args, params))):
            assert type(made) is Outcome and PENDING not in vars(made)
            assert _described(made) == want and repr(made) == text
        o = outcome(*args, params)
        o.alternative  # one made, two pending: a copy has all three
        c = copy.copy(o)
        assert PENDING not in vars(c) and PENDING not in vars(o) and c.alternative is o.alternative
        r = dataclasses.replace(outcome(*args, params))
        assert PENDING not in vars(r) and _described(r) == want


def test_frozen_before_and_after(params):
    o = outcome(*CASES[1], params)
    for b in BRANCHES:
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(o, b, None)
        with pytest.raises(dataclasses.FrozenInstanceError):
            delattr(o, b)
    o.primary
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.primary = None
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.primary.mass = np.zeros(3)
    assert dataclasses.fields(Outcome)[1].default is dataclasses.MISSING  # the descriptor is no default


def test_branches_made_once_across_threads(params):
    for _ in range(20):
        o = outcome(*CASES[1], params)
        start = threading.Barrier(4)
        seen = []

        def read():
            start.wait()
            seen.append(tuple(getattr(o, b) for b in BRANCHES))

        threads = [threading.Thread(target=read) for _ in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        assert all(all(x is y for x, y in zip(s, seen[0])) for s in seen)
        assert PENDING not in vars(o)


def test_batch_outcomes_hold_nothing_pending(params):
    o = outcome(*(np.full((3,), a) for a in CASES[1]), params)
    assert set(vars(o)) == {"classification", *BRANCHES}
    assert all(PENDING not in vars(getattr(o, b)) for b in BRANCHES)


def test_pending_fields_checks_the_names():
    @dataclasses.dataclass(frozen=True)
    class Two:
        a: int
        b: int

    with pytest.raises(ValueError, match="no field 'c'"):
        pending_fields(Two, "a", "c")
    pending_fields(Two, "a", "b")
    t = object.__new__(Two)
    t.__dict__[PENDING] = (lambda arg, name: arg[name], {"a": 1, "b": 2})
    assert t.b == 2 and vars(t) == {PENDING: vars(t)[PENDING], "b": 2}
    assert t.a == 1 and vars(t) == {"a": 1, "b": 2}
    assert Two(3, 4).a == 3 and vars(Two(3, 4)) == {"a": 3, "b": 4} and Two(3, 4).__getstate__() == {"a": 3, "b": 4}
    with pytest.raises(AttributeError, match="no attribute 'a'"):
        object.__new__(Two).a

"""Red-team review of w3 (io): integer cells at the int64 edge."""

import numpy as np

from dustmap.io.floatfmt import int_cells
from dustmap.io.textrows import join_rows


def _texts(a):
    return bytes(join_rows(int_cells(a) + [b"\n"], a.size)).split(b"\n")[:-1]


def test_int_cells_of_int64_min_is_str():
    # np.abs(INT64_MIN) is INT64_MIN (negative): it slipped past the ">= 1e16 goes to str" test and came out "-0"
    a = np.array([np.iinfo(np.int64).min, 5, -3], dtype=np.int64)
    assert _texts(a) == [str(int(v)).encode() for v in a.tolist()]

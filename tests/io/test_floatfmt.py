"""The vectorized float text (dustmap.io.floatfmt): byte for byte ``repr`` of every float64, joined rows as written."""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from dustmap.io import floatdigits
from dustmap.io.floatdigits import shortest
from dustmap.io.floatfmt import exact_available, float_cells, int_cells
from dustmap.io.textrows import code_cell, join_rows


def texts(x) -> list[str]:
    """The texts of float_cells, one per element (joined as a CSV column is)."""
    x = np.asarray(x, dtype=np.float64)
    return join_rows(float_cells(x) + [b"\n"], x.size).decode("ascii").split("\n")[:-1]


def assert_repr(x):
    x = np.asarray(x, dtype=np.float64)
    got, want = texts(x), list(map(repr, x.tolist()))
    bad = [(g, w) for g, w in zip(got, want) if g != w]
    assert len(got) == len(want) and not bad, bad[:10]


def test_the_exact_path_is_used_here():
    # the fast path checks itself once against repr; on this platform it must pass
    assert exact_available()


SPECIAL = [
    0.0, -0.0, np.inf, -np.inf, np.nan, 5e-324, -5e-324, 2.2250738585072014e-308, 2.225073858507201e-308,
    1.7976931348623157e308, -1.7976931348623157e308, 1e16, 1e15, 9999999999999998.0, 1e16 - 2, 1.5e16, 123.0,
    0.0001, 0.00012, 1e-05, 9.999999999999999e-05, 0.1, 0.2, 0.3, 1 / 3, 2 / 3, 1.0, 2.0, 0.5, 100.0, 1e22, 1e23,
    8.41e21, 5e-310, 2.0**-1022, 2.0**-1074, 2.0**60, 2.0**-30, 9007199254740993.0, 4.35, 0.15, 1e300, 1.5e300,
    123456789012345680.0, 0.30000000000000004, 1.0000000000000002, 0.9999999999999999,
]


def test_special_values():
    assert_repr(SPECIAL + [-v for v in SPECIAL])


def test_powers_of_ten_and_their_neighbours():
    p = 10.0 ** np.arange(-323, 309)
    assert_repr(np.concatenate([p, np.nextafter(p, 0), np.nextafter(p, np.inf), -p]))


def test_powers_of_two_and_their_neighbours():
    p = np.ldexp(1.0, np.arange(-1074, 1024))
    assert_repr(np.concatenate([p, np.nextafter(p, 0), np.nextafter(p, np.inf)]))


def test_random_floats_of_every_exponent():
    rng = np.random.default_rng(20100101)
    n = 1_000_000
    wide = rng.standard_normal(n) * 10.0 ** rng.integers(-307, 308, n)
    bits = rng.integers(0, 2**64, n, dtype=np.uint64).view(np.float64)  # every bit pattern, subnormals and NaN too
    assert_repr(wide)
    assert_repr(bits)


def test_short_decimals_and_integers():
    rng = np.random.default_rng(2)
    n = 200_000
    decimals = [round(v, int(k)) for v, k in zip((rng.random(n) * 10.0 ** rng.integers(-6, 8, n)).tolist(), rng.integers(0, 8, n))]
    ints = rng.integers(-(2**62), 2**62, n).astype(np.float64)
    assert_repr(decimals)
    assert_repr(ints)
    assert_repr(np.arange(-1000, 1000) * 0.001)


def test_benchmark_sample_columns():
    from benchmarks.common import make_sample

    for col in make_sample(200_000):
        assert_repr(col)


@settings(max_examples=400, deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True), min_size=1, max_size=64))
def test_any_floats_are_written_as_repr(values):
    assert_repr(values)


@settings(max_examples=200, deadline=None)
@given(st.integers(min_value=-(2**53), max_value=2**53), st.integers(min_value=-340, max_value=300))
def test_integers_times_powers_of_ten(m, k):
    # short decimals (m * 10**k, rounded once): the 15-digit path; their neighbours need 16-17 digits
    exact = Fraction(m) * Fraction(10) ** k
    assume(abs(exact) < 1.7e308)
    v = float(exact)
    assert_repr([v, np.nextafter(v, np.inf), np.nextafter(v, -np.inf)])


def test_digits_are_proven_where_claimed():
    # where shortest() says ok its digits are repr's (the rest is left to repr); almost all are ok
    rng = np.random.default_rng(5)
    a = np.abs(rng.standard_normal(100_000)) * 10.0 ** rng.integers(-300, 300, 100_000)
    G, e, ok = shortest(a)
    assert ok.mean() > 0.99
    for g, ee, v in zip(G[ok].tolist(), e[ok].tolist(), a[ok].tolist()):
        digits = str(g).rstrip("0")
        assert float(f"{digits[0]}.{digits[1:] or '0'}e{ee}") == v
        assert repr(v).split("e")[0].replace(".", "").strip("0") == digits


def test_the_power_of_ten_table_is_correct_to_106_bits():
    # every entry of the table, against exact rational arithmetic: mh = hi + lo the correctly rounded
    # m = 10**s / 2**t in [1, 2), ml the correctly rounded rest (the integer arithmetic of _pow10_parts)
    for s in range(16 - floatdigits.E_HI, 16 - floatdigits.E_LO + 1):
        t, hi, lo, ml = floatdigits._pow10_parts(s)
        m = Fraction(10) ** s / Fraction(2) ** t
        assert 1 <= m < 2 and 1 <= hi + lo < 2
        assert hi + lo == float(m) and Fraction(hi) + Fraction(lo) == Fraction(hi + lo)  # the split is exact
        assert ml == float(m - Fraction(hi + lo))
        assert abs(m - (Fraction(hi) + Fraction(lo) + Fraction(ml))) <= Fraction(2) ** -105


def test_integers():
    a = np.array([0, 1, 9, 10, 99, 100, -1, -10, 12345, 10**15, 10**16 - 1, 10**16, -(10**17), 2**63 - 1, -(2**63)])
    got = join_rows(int_cells(a) + [b"\n"], a.size).decode().split("\n")[:-1]
    assert got == list(map(str, a.tolist()))
    r = np.arange(1, 100_001)
    assert join_rows(int_cells(r) + [b","], r.size) == ",".join(map(str, r.tolist())).encode() + b","


def test_join_rows_of_cells_and_constants():
    x = np.array([1.5, -0.0, 1e-07, 123.0])
    codes = code_cell(np.array([0, 1, -1, 2]), ("pC", "S4", "yellow", ""))
    out = join_rows([b"<", codes, b",", *float_cells(x), b",", b"", b"longer constant text;\n"], 4)
    assert out.decode().splitlines() == [
        f"<{n},{v!r},longer constant text;" for n, v in zip(("pC", "S4", "", "yellow"), x.tolist())
    ]


def test_separator_after_each_text():
    # a CSV comma baked into the cells (exponent cell, few-values cell, or a constant after the digits)
    rng = np.random.default_rng(3)
    for x in (rng.standard_normal(5000) * 10.0 ** rng.integers(-320, 308, 5000), rng.random(5000),
              rng.choice([0.0, 1.0, np.nan, -0.0], 5000), np.array([np.inf, 5e-324, 1.0, 1e300] * 100)):
        got = bytes(join_rows(float_cells(x, sep=b",") + float_cells(x, sep=b";\n"), x.size))
        assert got == "".join(f"{v!r},{v!r};\n" for v in x.tolist()).encode()


@pytest.mark.parametrize("n", [0, 1, 7])
def test_small_and_empty(n):
    x = np.linspace(-1, 1, n)
    assert texts(x) == list(map(repr, x.tolist()))

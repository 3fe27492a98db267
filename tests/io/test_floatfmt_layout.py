"""The text templates of dustmap.io.floatfmt (one per decimal exponent and number of significant digits, with the
separator baked in): every template against ``repr``, every separator length, the fallback rows in the same cell."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dustmap.io import floatdigits, floatfmt
from dustmap.io.floatfmt import float_cells
from dustmap.io.textrows import join_rows

SEPS = [b"", b",", b"\n", b";\n", b", \"", b"12345678"]


def joined(x, sep: bytes) -> bytes:
    return bytes(join_rows(float_cells(np.asarray(x, dtype=np.float64), sep=sep) + [b"|"], np.size(x)))


def want(x, sep: bytes) -> bytes:
    return b"".join(repr(v).encode() + sep + b"|" for v in np.asarray(x, dtype=np.float64).tolist())


def every_key() -> np.ndarray:
    """A float of every decimal exponent -307..308 with every number of significant digits 1..17 (both signs)."""
    digits = [int("123456789123456789"[:nd]) for nd in range(1, 18)]
    out = []
    for e in range(-307, 309):
        for nd, d in enumerate(digits, 1):
            v = float(f"{d}e{e - nd + 1}")
            if np.isfinite(v):
                out.append(v)
    x = np.array(out)
    return np.concatenate([x, -x])


@pytest.mark.parametrize("sep", SEPS)
def test_every_template_with_every_separator(sep):
    x = every_key()
    assert x.size == 2 * 616 * 17
    assert joined(x, sep) == want(x, sep)


@pytest.mark.parametrize("sep", SEPS)
def test_the_switch_between_fixed_and_scientific(sep):
    p = np.array([1e-5, 1e-4, 1e15, 1e16, 9.999999999999999e-05, 0.00010000000000000002, 9999999999999998.0,
                  1.0000000000000002e16, 0.00012345678901234567, 1234567890123456.8, 0.0, -0.0, 1.0, 10.0])
    x = np.concatenate([p, -p, np.nextafter(p, 0), np.nextafter(p, np.inf)])
    assert joined(x, sep) == want(x, sep)


@pytest.mark.parametrize("sep", SEPS)
def test_fallback_rows_and_the_longest_texts(sep):
    # repr's own rows (subnormals, inf, nan) in the same text cell, as long as 24 characters and the separator
    x = np.array([-2.2250738585072014e-308, -5e-324, -2.225073858507201e-308, np.inf, -np.inf, np.nan, -1.2345678901234567e-100,
                  1.2345678901234567e-100, -0.00012345678901234567, 5e-310, -1.7976931348623157e308, 0.1])
    for part in (x, x[::-1], x[1:2], x[-1:], np.repeat(x, 100)):
        assert joined(part, sep) == want(part, sep)


def test_text_cell_has_at_least_two_words():
    # the JSON-lines writer tells the sign cell (one word) from the text cell by its words
    for x in ([1.0, 2.0], [-1.0, 5.0], [5e-324], [0.0]):
        cells = float_cells(np.array(x * 40), few=False)
        assert len(cells[-1][0]) >= 2
        assert len(cells) == (2 if np.signbit(x).any() else 1)


def test_layout_table_digits_stay_in_the_first_three_words():
    before, after, const, shift, length = floatfmt._layout(b",")
    assert not before[3].any() and not after[3].any()
    assert set(shift.tolist()) == {8, 16, 24, 32, 40}
    assert length.max() == 24  # 1.2345678901234567e-100,


@settings(max_examples=300, deadline=None)
@given(st.lists(st.integers(min_value=0, max_value=2**64 - 1), min_size=1, max_size=50), st.sampled_from(SEPS))
def test_any_bit_pattern_with_any_separator(bits, sep):
    x = np.array(bits, dtype=np.uint64).view(np.float64)
    assert joined(x, sep) == want(x, sep)


def test_ties_at_the_17th_digit():
    # x = odd * 2**(e - 17) in [10**e, 10**(e+1)): x * 10**(16 - e) ends in exactly .5, a tie between two
    # 17-digit strings (left to repr); and the floats around them
    rng = np.random.default_rng(17)
    out = []
    for e in range(-5, 16):
        lo, hi = 10.0**e / 2.0 ** (e - 17), min(10.0 ** (e + 1) / 2.0 ** (e - 17), 2.0**53)
        odd = 2 * rng.integers(int(lo) // 2 + 1, int(hi) // 2 - 1, 2000) + 1
        out.append(np.ldexp(odd.astype(np.float64), e - 17))
    x = np.concatenate(out)
    assert (~floatdigits.shortest(x)[2]).mean() > 0.1  # ties of 17 digits that 16 cannot replace: left to repr
    x = np.concatenate([x, np.nextafter(x, 0), np.nextafter(x, np.inf), -x])
    for sep in (b"", b","):
        assert joined(x, sep) == want(x, sep)


@pytest.mark.parametrize("digits", [15, 16, 17])
def test_values_of_15_16_17_digits_at_every_exponent(digits):
    rng = np.random.default_rng(digits)
    m = rng.integers(10 ** (digits - 1), 10**digits, 20_000)
    k = rng.integers(-320, 292, m.size)
    x = np.array([float(f"{a}e{b}") for a, b in zip(m.tolist(), k.tolist())])
    x = x[np.isfinite(x)]
    assert joined(x, b",") == want(x, b",")

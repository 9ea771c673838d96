"""Exact reading of decimal inputs (slump.eigen.inputs): every digit given is kept."""

import sys
from fractions import Fraction

import pytest
from slump.eigen.errors import InputError
from slump.eigen.inputs import MAX_LENGTH, parse_decimal, read_real


@pytest.mark.parametrize("count", [4299, 4300, 4301, 12_345, MAX_LENGTH - 10])
def test_long_decimals_are_read_exactly(count):
    """Longer than Python's 4300-digit int-from-str limit: the value is exact (the
    expected value is the Fraction of the same string, built with the limit lifted)."""
    text = "1." + "".join(str(i * 7 % 10) for i in range(count - 2))
    x = parse_decimal(text)
    limit = sys.get_int_max_str_digits()
    sys.set_int_max_str_digits(0)
    try:
        expected = Fraction(text)
    finally:
        sys.set_int_max_str_digits(limit)
    assert Fraction(x.numerator, x.denominator) * Fraction(10) ** x.exponent == expected
    assert x.digits == len(text) - 1
    assert x.magnitude == 0


def test_digits_set_the_reading_precision():
    """1 + 1e-26 keeps its 27 digits: S_f* - 1 keeps dps = 20 correct digits (the
    binary rounding at 47 digits costs at most 10^-47 absolute, 10^-21 relative)."""
    x = read_real("1.00000000000000000000000001")
    assert x.digits == 27 and x.reading_dps(20) == 47
    value = x.at(20)
    excess = value - 1
    assert abs(excess / value.context.mpf("1e-26") - 1) < 1e-20


def test_exact_inputs_keep_the_digits_s_minus_1_cancels():
    """A Fraction 1 + 10^-40 (no digit count) is read with the 41 digits that S_f* − 1
    cancels on top of dps, so S_f* − 1 keeps dps = 20 digits (reference: the exact 1e-40,
    tolerance 1e-20 relative); an mpf 1 + 2^-300 is read exactly, bit for bit, at any dps;
    cancelled_digits is never below the true count (here 40 and 90)."""
    x = read_real(Fraction(10**40 + 1, 10**40))
    assert x.digits is None and x.cancelled_digits() >= 40
    value = x.at(20)
    assert abs((value - 1) / value.context.mpf("1e-40") - 1) < 1e-20
    import mpmath

    ctx = mpmath.MPContext()
    ctx.prec = 400
    y = read_real(1 + ctx.mpf(2) ** -300)
    assert y.cancelled_digits() >= 90
    assert y.at(5) - 1 == y.at(5).context.mpf(2) ** -300


def test_too_long_is_refused_before_parsing():
    with pytest.raises(InputError, match="characters"):
        parse_decimal("1" * (MAX_LENGTH + 1))

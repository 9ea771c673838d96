"""The enclosure rule: what a printed value and its printed error promise.

A printed value v with printed error e (or radius r) means that the truth lies in
[v − e, v + e].  The computed value x carries an error bound ε; printing x to d
significant digits moves it by the rounding ρ = |x − v|, so the printed error is
ε + ρ, rounded *up* to :data:`ERROR_DIGITS` significant digits.  Everything here is
exact rational arithmetic on the binary value (an mpmath number or a float), so the
rule holds to the last digit (Arb prints its balls the same way).

>>> enclose(2 / 3, 1e-17, 5)
{'value': '0.66667', 'error': '3.4e-6'}
>>> enclose(complex(1.5, -0.25), 0.0, 3)
{'re': '1.50', 'im': '-0.250', 'error': '0'}
"""

import math
import numbers
from fractions import Fraction

#: significant digits of every printed error or radius.
ERROR_DIGITS = 2
#: plain notation is used for decimal exponents in [PLAIN_MIN, digits).
PLAIN_MIN = -5
#: digits printed when the error is zero or the value is exact.
EXACT_DIGITS = 17
#: most digits :func:`meaningful_digits` asks for.
MAX_MEANINGFUL = 60


def to_fraction(x):
    """The exact rational value of a float, int or mpmath mpf."""
    if isinstance(x, (int, Fraction)):
        return Fraction(x)
    if isinstance(x, float):
        if not math.isfinite(x):
            raise ValueError(f"cannot print a non-finite number {x!r} with an error")
        return Fraction(x)
    raw = getattr(x, "_mpf_", None)
    if raw is None:  # NumPy scalars and the like
        return to_fraction(float(x))
    sign, man, exp, _ = raw  # (``man_exp`` drops the sign)
    if not man and exp:
        raise ValueError(f"cannot print a non-finite number {x!r} with an error")
    man, exp = (-1) ** sign * int(man), int(exp)
    return Fraction(man << exp) if exp >= 0 else Fraction(man, 1 << -exp)


def _decimal_exponent(x):
    """floor(log10 x) for a positive Fraction x, exactly."""
    guess = math.floor((x.numerator.bit_length() - x.denominator.bit_length()) * 0.30103)
    while Fraction(10) ** guess > x:
        guess -= 1
    while Fraction(10) ** (guess + 1) <= x:
        guess += 1
    return guess


def _round(x, digits, up=False):
    """(q, k) with q·10^k the value of |x| rounded to ``digits`` significant digits
    (half-even, or upwards with ``up``); q has exactly ``digits`` digits unless x = 0."""
    x = abs(x)
    if x == 0:
        return 0, 0
    k = _decimal_exponent(x) - digits + 1
    scaled = x / Fraction(10) ** k
    q = -((-scaled.numerator) // scaled.denominator) if up else round(scaled)
    if q == 10**digits:
        q, k = q // 10, k + 1
    return q, k


def _text(sign, q, k, digits):
    """Decimal string of sign·q·10^k with ``digits`` significant digits kept."""
    if q == 0:
        return "0." + "0" * max(digits - 1, 1) if digits > 1 else "0"
    mantissa = str(q).rjust(digits, "0")
    exponent = k + digits - 1
    lead = "-" if sign < 0 else ""
    if PLAIN_MIN <= exponent < digits:
        if k >= 0:
            return lead + mantissa + "0" * k + ".0"
        point = len(mantissa) + k
        if point > 0:
            return lead + mantissa[:point] + "." + mantissa[point:]
        return lead + "0." + "0" * (-point) + mantissa
    tail = ("." + mantissa[1:]) if digits > 1 else ""
    return f"{lead}{mantissa[0]}{tail}e{exponent:+d}"


def format_error(bound):
    """An error bound rounded up to :data:`ERROR_DIGITS` significant digits."""
    bound = to_fraction(bound)
    if bound == 0:
        return "0"
    q, k = _round(bound, ERROR_DIGITS, up=True)
    mantissa = str(q)
    return f"{mantissa[0]}.{mantissa[1:]}e{k + ERROR_DIGITS - 1:+d}"


def _rounded(x, digits):
    """(printed text, exact rounding |x − printed|) of the real ``x``."""
    exact = to_fraction(x)
    q, k = _round(exact, digits)
    sign = -1 if exact < 0 else 1
    printed = sign * q * Fraction(10) ** k
    return _text(sign, q, k, digits), abs(exact - printed)


def enclose(value, error, digits):
    """Strings for ``value`` to ``digits`` significant digits and an error that covers
    ``error`` plus the rounding, rounded up: ``{"value", "error"}`` for a real value,
    ``{"re", "im", "error"}`` for a complex one."""
    if isinstance(value, numbers.Complex) and not isinstance(value, numbers.Real):
        return enclose_complex(value.real, value.imag, error, digits)
    error = _bound(error)
    text, rounding = _rounded(value, digits)
    return {"value": text, "error": format_error(error + rounding)}


def enclose_complex(re, im, error, digits):
    """:func:`enclose` of the complex number re + i·im given by its real parts (taken
    exactly: a real value prints as a complex one with ``im = 0`` without any arithmetic
    that could round it to some context's precision)."""
    error = _bound(error)
    re_text, re_round = _rounded(re, digits)
    im_text, im_round = _rounded(im, digits)
    return {"re": re_text, "im": im_text, "error": format_error(error + re_round + im_round)}


def _bound(error):
    error = to_fraction(error)
    if error < 0:
        raise ValueError(f"an error bound must be ≥ 0, got {error}")
    return error


def meaningful_digits(value, error):
    """Digits worth printing for ``value`` with ``error``: one past the first uncertain
    digit (at most :data:`MAX_MEANINGFUL`; :data:`EXACT_DIGITS` for a zero error)."""
    size = abs(value)
    if error == 0 or size == 0:
        return EXACT_DIGITS
    ratio = to_fraction(size) / to_fraction(error)
    if ratio <= 1:
        return 1
    return max(1, min(MAX_MEANINGFUL, _decimal_exponent(ratio) + 2))

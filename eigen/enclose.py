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

How many digits: :func:`printed_digits` — those asked for, never more than one past the
first uncertain digit (:func:`meaningful_digits`; no other limit: a 1000-digit S_c prints
its 1000 digits).  :func:`record` gives the strings of one value (∞ as ``"inf"``, zero as
``"0"``) and :func:`text` the one line ``v ± e`` that the Python reprs and the commands'
text output both print:

>>> text(record(2 / 3, 1e-17, 5))
'0.66667 ± 3.4e-6'
>>> text(record(complex(1.5, -0.25), 1e-3, 3))
'(1.50-0.250j) ± 1.1e-3'
"""

import math
import numbers
from fractions import Fraction

import mpmath

from .errors import CheckFailed

#: significant digits of every printed error or radius.
ERROR_DIGITS = 2
#: plain notation is used for decimal exponents in [PLAIN_MIN, digits).
PLAIN_MIN = -5
#: digits printed when the error is zero and no number of digits was asked for.
EXACT_DIGITS = 17
#: most digits ever printed (the longest number :func:`slump.eigen.inputs.parse_decimal`
#: reads back); only an error far below any working precision comes near it.
MAX_DIGITS = 100_000
#: binary exponents beyond which a number is printed in a private mpmath context with a
#: bounded rounding instead of exactly (an exact rational of 2^(10^15) cannot be formed:
#: such values occur, e.g. S_d* ~ e^{-10^15} just above critical damping).
EXTREME_BITS = 10_000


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
    """Decimal string of sign·q·10^k with ``digits`` significant digits kept ("0" for 0)."""
    if q == 0:
        return "0"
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
    texts, bound = _printed((value,), error, digits)
    return {"value": texts[0], "error": bound}


def enclose_complex(re, im, error, digits):
    """:func:`enclose` of the complex number re + i·im given by its real parts (taken
    exactly: a real value prints as a complex one with ``im = 0`` without any arithmetic
    that could round it to some context's precision)."""
    (re_text, im_text), bound = _printed((re, im), error, digits)
    return {"re": re_text, "im": im_text, "error": bound}


def _printed(parts, error, digits):
    """(texts of the real ``parts``, printed error covering ``error`` and every rounding)."""
    if any(_extreme(x) for x in (*parts, error)):
        return _printed_mp(parts, error, digits)
    error = _bound(error)
    texts = []
    for x in parts:
        text, rounding = _rounded(x, digits)
        texts.append(text)
        error += rounding
    return texts, format_error(error)


def _bound(error):
    error = to_fraction(error)
    if error < 0:
        raise ValueError(f"an error bound must be ≥ 0, got {error}")
    return error


def _extreme(x):
    """Whether the mpf ``x`` has a binary exponent beyond :data:`EXTREME_BITS`."""
    raw = getattr(x, "_mpf_", None)
    return raw is not None and bool(raw[1]) and abs(raw[2] + raw[3]) > EXTREME_BITS


def _printed_mp(parts, error, digits):
    """:func:`_printed` for extreme exponents: the digits from a private mpmath context of
    4·digits + 128 bits; every rounding there is bounded by 2^-(prec-4) relative and added."""
    ctx = mpmath.MPContext()
    ctx.prec = 4 * digits + 128
    slack = ctx.mpf(2) ** (4 - ctx.prec)
    if isinstance(error, Fraction):
        error = ctx.mpf(error.numerator) / error.denominator
    total = ctx.mpf(error) * (1 + slack)
    if total < 0:
        raise ValueError(f"an error bound must be ≥ 0, got {error}")
    texts = []
    for x in parts:
        x = ctx.mpf(x)
        if x == 0:
            texts.append(_text(1, 0, 0, digits))
            continue
        k = int(ctx.floor(ctx.log10(abs(x)))) - digits + 1
        q = int(ctx.nint(abs(x) / ctx.mpf(10) ** k))
        if q >= 10**digits:
            k += 1
            q = int(ctx.nint(abs(x) / ctx.mpf(10) ** k))
        elif q < 10 ** (digits - 1):
            k -= 1
            q = int(ctx.nint(abs(x) / ctx.mpf(10) ** k))
        sign = -1 if x < 0 else 1
        texts.append(_text(sign, q, k, digits))
        total += (abs(x - sign * q * ctx.mpf(10) ** k) + abs(x) * slack) * (1 + slack)
    return texts, _error_text_mp(ctx, total * (1 + slack))


def _error_text_mp(ctx, bound):
    """format_error for an mpf bound of any exponent (rounded up)."""
    if bound == 0:
        return "0"
    k = int(ctx.floor(ctx.log10(bound))) - ERROR_DIGITS + 1
    q = int(ctx.ceil(bound / ctx.mpf(10) ** k))
    if q >= 10**ERROR_DIGITS:
        k += 1
        q = -(-q // 10)
    if q < 10 ** (ERROR_DIGITS - 1):
        k -= 1
        q = int(ctx.ceil(bound / ctx.mpf(10) ** k))
    mantissa = str(q)
    return f"{mantissa[0]}.{mantissa[1:]}e{k + ERROR_DIGITS - 1:+d}"


def meaningful_digits(value, error):
    """Digits worth printing for ``value`` with ``error``: one past the first uncertain
    digit (:data:`EXACT_DIGITS` for a zero error; 1 for a zero value, which prints "0")."""
    size = abs(value)
    if size == 0:
        return 1
    if error == 0:
        return EXACT_DIGITS
    if _extreme(size) or _extreme(error):
        ctx = mpmath.MPContext()
        ratio = ctx.mpf(size) / ctx.mpf(error)
        if ratio <= 1:
            return 1
        return max(1, min(MAX_DIGITS, int(ctx.floor(ctx.log10(ratio))) + 2))
    ratio = to_fraction(size) / to_fraction(error)
    if ratio <= 1:
        return 1
    return max(1, min(MAX_DIGITS, _decimal_exponent(ratio) + 2))


def printed_digits(value, error, asked=None):
    """Significant digits printed for ``value`` ± ``error`` when ``asked`` digits were asked
    for (None: as many as are meaningful): the digits asked, never more than one past the
    first uncertain digit; an exact value (zero error) prints the digits asked."""
    if asked is None:
        return meaningful_digits(value, error)
    if abs(value) == 0:
        return 1
    return max(1, asked if error == 0 else min(asked, meaningful_digits(value, error)))


# --- one value as strings, and as the one line every output prints ----------------------
def parts(value):
    """(real, imaginary or None) of a real or complex number of any numeric type (an mpc
    of any context has ``real`` and ``imag`` but is no ``numbers.Complex``)."""
    if isinstance(value, numbers.Real):
        return value, None
    if isinstance(value, numbers.Complex) or hasattr(value, "_mpc_"):
        return value.real, value.imag
    if hasattr(value, "dtype") and getattr(value.dtype, "kind", "") == "c":  # NumPy complex
        return value.real, value.imag
    return value, None


_MPF_SPECIAL = {-123: "nan", -456: "inf", -789: "-inf"}  # mpmath's (0, 0, exp, bc) codes


def kind(x):
    """"finite", "inf", "-inf" or "nan" of a real number of any type (an mpf beyond the
    float range is finite)."""
    raw = getattr(x, "_mpf_", None)
    if raw is not None:
        _, man, exp, _ = raw
        return "finite" if man or not exp else _MPF_SPECIAL[exp]
    try:
        f = float(x)
    except OverflowError:  # an int or Fraction beyond the float range
        return "finite"
    if math.isnan(f):
        return "nan"
    return "finite" if math.isfinite(f) else ("inf" if f > 0 else "-inf")


def record(value, error, digits=None, *, complex_=False):
    """The strings of ``value`` ± ``error`` by the enclosure rule, printed to
    :func:`printed_digits` (``digits`` asked for, or None): ``{"value", "error"}``, or
    ``{"re", "im", "error"}`` for a complex value (``complex_`` prints a real one so).
    An infinite real value with a zero error is ``{"value": "inf", "error": "0"}``; NaN,
    or an infinite error, raises CheckFailed (it is never printed)."""
    re, im = parts(value)
    kinds = {kind(re)} | ({kind(im)} if im is not None else set())
    if kind(error) != "finite":
        raise CheckFailed(f"the error of {value!r} is not finite: {error!r}")
    if kinds == {"finite"}:
        d = printed_digits(value, error, digits)
        if complex_ or im is not None:
            return enclose_complex(re, 0 if im is None else im, error, d)
        return enclose(value, error, d)
    if im is None and not complex_ and kinds <= {"inf", "-inf"} and error == 0:
        return {"value": kinds.pop(), "error": "0"}
    raise CheckFailed(f"a computed value is not finite: {value!r} ± {error!r}")


def text(rec):
    """The one line of a :func:`record`: ``v ± e``; complex ``(re+imj) ± e`` (Python's
    spelling, so that it pastes into ``complex(...)``), a zero imaginary part left out;
    ``inf`` for an infinite value."""
    if "re" in rec:
        if rec["im"] == "0":
            return f"{rec['re']} ± {rec['error']}"
        sign = "" if rec["im"].startswith("-") else "+"
        return f"({rec['re']}{sign}{rec['im']}j) ± {rec['error']}"
    if rec["value"] in ("inf", "-inf"):
        return rec["value"]
    return f"{rec['value']} ± {rec['error']}"

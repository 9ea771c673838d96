"""Real inputs read exactly, as the user gave them.

A number reaches the library as a string, an int, a :class:`fractions.Fraction`, a
:class:`decimal.Decimal`, an mpmath ``mpf`` or a Python float.  :func:`read_real`
turns any of them into an :class:`ExactReal`, which keeps the exact value and the
number of significant digits given, and hands out mpmath numbers that carry *all*
of them on top of the working precision: ``1.00000000000000000000000001`` read for
20 digits carries 47, so S_f* − 1 = 1e-26 keeps 20.

What a value means:

* a string is a plain ASCII decimal or scientific number (``3``, ``-2.5``, ``.5``,
  ``1e-26``, ``2.2E+3``), of any length up to :data:`MAX_LENGTH` characters, with a
  decimal exponent of at most :data:`MAX_EXPONENT` in magnitude; no blanks, signs
  of other scripts, underscores, fractions such as ``3/1``, ``inf`` or ``nan``;
* int, Fraction, Decimal and mpf are exact (an mpf is its binary value);
* a float stands for its shortest repr, the decimal the user typed: ``2.2`` is
  2.2, not 2.20000000000000017763568394002504646778106689453125;
* NumPy numbers act as Python's: a floating scalar (float16, float32, float64,
  longdouble) stands for its shortest repr in its own type (``np.float32(2.2)`` is 2.2),
  an integer scalar is exact, and a 0-d array is its element; NumPy bools and complex
  numbers are refused, as Python's are.

Counts (:func:`read_count`) are anything ``operator.index`` accepts (int, NumPy integers;
not bools, not floats); flags (:func:`read_flag`) are bools (Python's or NumPy's).
"""

import math
import operator
import re
from dataclasses import dataclass
from decimal import Decimal
from fractions import Fraction

import mpmath

from .errors import InputError

#: longest number string accepted (a 5000-digit S_c printed by ``slump critical`` fits).
MAX_LENGTH = 100_000
#: largest decimal exponent accepted in a number string.
MAX_EXPONENT = 100_000
_NUMBER = re.compile(r"([+-]?)(\d*)(?:\.(\d*))?(?:[eE]([+-]?\d+))?", re.ASCII)


@dataclass(frozen=True)
class ExactReal:
    """An exact real input: ``numerator / denominator · 10**exponent``.

    ``digits`` is the number of significant decimal digits given (None for a value
    that is exact at every precision, such as an int, a Fraction or an mpf);
    ``text`` is the input as given (floats by their shortest repr).
    """

    numerator: int
    denominator: int
    exponent: int
    digits: int | None
    text: str

    def __repr__(self):
        return f"ExactReal({self.text!r})"

    def __str__(self):
        return self.text

    @property
    def sign(self):
        """-1, 0 or 1."""
        return (self.numerator > 0) - (self.numerator < 0)

    @property
    def magnitude(self):
        """floor(log10 |x|) within one (an integer; 0 for x = 0)."""
        if self.numerator == 0:
            return 0
        return (self.exponent + _decimal_length(abs(self.numerator))
                - _decimal_length(self.denominator))

    @property
    def fraction(self):
        """The exact value as a :class:`fractions.Fraction`."""
        return Fraction(self.numerator, self.denominator) * Fraction(10) ** self.exponent

    def cancelled_digits(self, other=1):
        """Decimal digits that the difference x − ``other`` cancels (0 when it cancels
        none): x = 1 + 1e-26 minus 1 loses 26.  At most one too many, never too few."""
        difference = self.fraction - other
        if difference == 0:
            return 0
        scale = max(_magnitude(self.fraction), _magnitude(Fraction(other)), 0)
        return max(0, scale - _magnitude(difference) + 1)

    def reading_dps(self, dps):
        """Digits at which the value is read for a computation at ``dps`` digits: ``dps``
        plus all the digits given.  A difference such as S_f* − 1 or S_f* − S_c loses at
        most that many digits to cancellation (a decimal with k significant digits differs
        from 1 by a multiple of its last digit), so it keeps ``dps`` of them.  A value
        given exactly (an int, a Fraction, an mpf: no digit count) is read with ``dps``
        plus the digits S_f* − 1 cancels, so that S_f* − 1 keeps ``dps`` as well."""
        return dps + (self.cancelled_digits() if self.digits is None else self.digits)

    def at(self, dps):
        """The value as an mpf carrying :meth:`reading_dps` digits (correctly rounded), or
        exactly when it is a binary fraction (an int or an mpf) that needs more bits.

        The number is made in a private context, so its precision is its own: arithmetic
        with it in any other context keeps the digits it carries until the result is
        rounded there (S_f* − 1 in a 20-digit context is exact to 20 digits).
        """
        ctx = mpmath.MPContext()
        ctx.dps = self.reading_dps(dps)
        if self.exponent == 0 and self.denominator & (self.denominator - 1) == 0:
            ctx.prec = max(ctx.prec, abs(self.numerator).bit_length())
            return ctx.mpf(self.numerator) / self.denominator  # exact: a power of 2
        value = ctx.mpf(self.numerator) / self.denominator
        if self.exponent:
            value = value * ctx.mpf(10) ** self.exponent
        return value

    def __float__(self):
        return float(self.fraction)

    def compare(self, other):
        """-1, 0 or 1 as this value is below, equal to or above the int ``other``."""
        lhs = Fraction(self.numerator, self.denominator)
        rhs = Fraction(other) / Fraction(10) ** self.exponent
        return (lhs > rhs) - (lhs < rhs)


def _magnitude(x):
    """floor(log10 |x|) within one, for a nonzero Fraction ``x``."""
    return _decimal_length(abs(x.numerator)) - _decimal_length(x.denominator)


def _decimal_length(n):
    """Number of decimal digits of the positive int ``n`` (no int-to-str conversion, so
    no limit on the length)."""
    guess = int(n.bit_length() * 0.30102999566398120) + 1
    return guess if n >= 10 ** (guess - 1) else guess - 1


def _digits_to_int(digits):
    """The int of a string of ASCII digits of any length (split in halves below
    Python's int-from-str limit, which is 4300 digits by default)."""
    if len(digits) <= 4000:
        return int(digits)
    half = len(digits) // 2
    high, low = _digits_to_int(digits[:half]), _digits_to_int(digits[half:])
    return high * 10 ** (len(digits) - half) + low


def parse_decimal(text, name="value"):
    """An :class:`ExactReal` from a decimal string, or InputError naming ``name``."""
    if not isinstance(text, str):
        raise InputError(f"{name} must be a decimal string, got {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise InputError(f"{name} has {len(text)} characters; at most {MAX_LENGTH} are accepted")
    match = _NUMBER.fullmatch(text)
    if match is None or not (match.group(2) or match.group(3)):
        shown = text if len(text) <= 40 else text[:37] + "..."
        raise InputError(f"{name} must be a plain decimal number such as 2.2 or 1e-26 "
                         f"(ASCII digits, optional sign, point and exponent), got {shown!r}")
    sign, whole, frac, exp = match.groups()
    frac = frac or ""
    exponent = int(exp) if exp else 0
    if abs(exponent) > MAX_EXPONENT:
        raise InputError(f"{name} has the decimal exponent {exponent}; at most "
                         f"{MAX_EXPONENT} in magnitude is accepted")
    digits = (whole + frac).lstrip("0")
    coefficient = _digits_to_int(digits) if digits else 0
    numerator = -coefficient if sign == "-" else coefficient
    return ExactReal(numerator, 1, exponent - len(frac), max(len(digits), 1), text)


def read_real(x, name="value"):
    """Any accepted input (module docstring) as an :class:`ExactReal`, or InputError.

    NaN, infinities, complex numbers and bools are refused.
    """
    if isinstance(x, ExactReal):
        return x
    if hasattr(x, "dtype") and hasattr(x, "shape"):  # NumPy scalars and 0-d arrays
        return _read_numpy(x, name)
    if isinstance(x, bool) or x is None:
        raise InputError(f"{name} must be a real number, got {x!r}")
    if isinstance(x, str):
        return parse_decimal(x, name)
    if isinstance(x, int):
        return ExactReal(x, 1, 0, None, _int_text(x))
    if isinstance(x, float):
        if not math.isfinite(x):
            raise InputError(f"{name} must be finite, got {x!r}")
        return parse_decimal(repr(x), name)
    if isinstance(x, Fraction):
        return ExactReal(x.numerator, x.denominator, 0, None, str(x))
    if isinstance(x, Decimal):
        if not x.is_finite():
            raise InputError(f"{name} must be finite, got {x!r}")
        return parse_decimal(str(x), name)
    if is_complex(x):
        raise InputError(f"{name} must be real, got the complex number {x!r}")
    if hasattr(x, "_mpf_"):  # an mpf of any context
        if not x.context.isfinite(x):
            raise InputError(f"{name} must be finite, got {x!r}")
        sign, man, exp, _ = x._mpf_  # (``man_exp`` drops the sign)
        if not man:
            return ExactReal(0, 1, 0, None, "0")
        man, exp = (-1) ** sign * int(man), int(exp)
        num, den = (man << exp, 1) if exp >= 0 else (man, 1 << -exp)
        return ExactReal(num, den, 0, None, x.context.nstr(x, 20))
    raise InputError(f"{name} must be a real number, got {type(x).__name__} {x!r}")


def _read_numpy(x, name):
    """A NumPy scalar or 0-d array as an ExactReal (module docstring)."""
    if x.shape != ():
        raise InputError(f"{name} must be one number, got an array of shape {x.shape}")
    item = x[()]  # the scalar of a 0-d array (a scalar gives itself)
    kind = x.dtype.kind
    if kind in "iu":
        return read_real(int(item), name)
    if kind == "f":
        if not math.isfinite(float(item)):
            raise InputError(f"{name} must be finite, got {item!r}")
        return parse_decimal(str(item), name)  # NumPy's shortest repr of its own type
    if kind == "b":
        raise InputError(f"{name} must be a real number, got the bool {item!r}")
    if kind == "c":
        raise InputError(f"{name} must be real, got the complex number {item!r}")
    if kind == "O":
        return read_real(item, name)
    raise InputError(f"{name} must be a real number, got {x.dtype} {item!r}")


def is_complex(x):
    """True for a Python complex or an mpc of any context (each context has its own mpc
    class, so ``isinstance(x, mpmath.mpc)`` only recognises the global one's)."""
    return isinstance(x, complex) or hasattr(x, "_mpc_")


def read_count(n, name, lo, hi):
    """``n`` as an int in [lo, hi] (anything ``operator.index`` takes: int, NumPy integers;
    bools and floats are refused), or InputError naming ``name``."""
    if isinstance(n, bool) or getattr(getattr(n, "dtype", None), "kind", "") == "b":
        raise InputError(f"{name} must be an integer, got {n!r}")
    try:
        value = operator.index(n)
    except TypeError:
        raise InputError(f"{name} must be an integer, got {type(n).__name__} {n!r}") from None
    if not lo <= value <= hi:
        raise InputError(f"{name} must be an integer from {lo} to {hi}, got {value}")
    return value


def read_flag(x, name):
    """``x`` as a bool (Python's or NumPy's), or InputError: ``certify="yes"`` is refused,
    not taken as true."""
    if isinstance(x, bool) or getattr(getattr(x, "dtype", None), "kind", "") == "b":
        return bool(x)
    raise InputError(f"{name} must be True or False, got {x!r}")


def _int_text(n):
    try:
        return str(n)
    except ValueError:  # longer than Python's int-to-str limit
        return f"<int of {_decimal_length(abs(n))} digits>"

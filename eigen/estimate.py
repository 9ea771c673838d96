"""A computed number with its estimated absolute error, and arithmetic on such numbers.

:class:`Estimate` is the one value-with-error type of the project: roots, series
sums, integrator results and dimensional quantities (with a ``unit``) are all
Estimates.  Arithmetic propagates the errors as ball arithmetic does (midpoint
rules for the value, worst-case sums for the radius), so a derived quantity needs
no hand-written error formula:

>>> a, b = Estimate(2.0, 0.01), Estimate(4.0, 0.02)
>>> print(a * b)
8.00 ± 8.1e-2
>>> print(a / b)
0.500 ± 5.1e-3

An Estimate acts as the number it holds where a number is expected: ``float()``,
``complex()``, ``round()``, comparisons of values (``a < b``, ``a < 3``), ``abs``, ``-``,
``numpy.asarray`` (a float or complex array) and ``format()``: a plain format spec formats
the value, a spec with ``u`` (as the ``uncertainties`` package spells it) prints the value
and an error that covers the rounding of the printed value:

>>> f"{a:.3f}", f"{a:.3uf}", float(a) < 2.5
('2.000', '2.000 ± 1.1e-2', True)

Units are checked (:mod:`slump.eigen.units`): a sum, a difference or a comparison of two
different units raises :class:`~slump.eigen.errors.UnitError`; products and quotients
combine them.

``error`` is an estimate, not a proof (see :mod:`slump.eigen.certify` for balls that are
proofs; a certified result's errors are the balls' radii); it bounds the error of
``value``, and ``str()`` prints both by the enclosure rule of :mod:`slump.eigen.enclose`,
to the ``digits`` asked for (the result objects set them from the accuracy, so a Python
repr prints the digits the command line prints).
"""

import re
from dataclasses import dataclass, field, replace
from fractions import Fraction

from . import units
from .enclose import format_error, kind, parts, record, text, to_fraction
from .errors import CheckFailed

#: relative accuracy assumed for a float64 closed form (gamma, 2F1, powers: a few ulps).
FLOAT64_CLOSED_FORM = 1e-14
#: ulps assumed lost by one closed-form evaluation in an mpmath context.
CLOSED_FORM_ULPS = 8
#: a format spec (Python's mini-language, and ``u`` before the type for value ± error).
_SPEC = re.compile(r"(?:(?P<fill>.)?(?P<align>[<>=^]))?(?P<core>[-+ ]?z?#?)(?P<zero>0)?"
                   r"(?P<width>\d+)?(?P<grouping>[_,])?(?P<precision>\.\d+)?(?P<type>[eEfFgG%]?)")


@dataclass(frozen=True)
class Estimate:
    """``value`` (a real or complex number of any numeric context), an upper estimate
    ``error`` of its absolute error, its ``unit`` (ASCII, :mod:`slump.eigen.units`; empty
    for a dimensionless number) and the significant ``digits`` asked for when it prints
    (None: as many as are meaningful)."""

    value: object
    error: object = 0
    unit: str = ""
    digits: int | None = field(default=None, compare=False)

    # --- arithmetic (operands: Estimates or exact numbers) ---------------------------
    def _with(self, value, error, unit, other):
        digits = [d for d in (self.digits, other.digits) if d is not None]
        return Estimate(value, error, unit, min(digits) if digits else None)

    def __add__(self, other):
        o = _lift(other)
        return self._with(self.value + o.value, self.error + o.error,
                          units.check_same(self.unit, o.unit), o)

    __radd__ = __add__

    def __sub__(self, other):
        o = _lift(other)
        return self._with(self.value - o.value, self.error + o.error,
                          units.check_same(self.unit, o.unit), o)

    def __rsub__(self, other):
        return _lift(other) - self

    def __neg__(self):
        return replace(self, value=-self.value)

    def __pos__(self):
        return self

    def __abs__(self):
        return replace(self, value=abs(self.value))

    def __mul__(self, other):
        o = _lift(other)
        error = abs(self.value) * o.error + abs(o.value) * self.error + self.error * o.error
        return self._with(self.value * o.value, error, units.multiply(self.unit, o.unit), o)

    __rmul__ = __mul__

    def __truediv__(self, other):
        o = _lift(other)
        size = abs(o.value)
        if not size > o.error:
            raise CheckFailed(f"division by {o!r}, which may be zero within its error")
        error = (abs(self.value) * o.error + size * self.error) / (size * (size - o.error))
        return self._with(self.value / o.value, error, units.divide(self.unit, o.unit), o)

    def __rtruediv__(self, other):
        return _lift(other) / self

    def __pow__(self, p):
        """``self ** p`` for an exact real exponent ``p``; the error is the largest change
        of x^p over [value - error, value + error] (value > error for non-integer p)."""
        x, e = self.value, self.error
        unit = units.power(self.unit, p)
        if e == 0:
            return replace(self, value=x**p, unit=unit)
        lo, hi = x - e, x + e
        if int(p) != p and not lo > 0:
            raise CheckFailed(f"{self!r} ** {p}: the interval reaches x ≤ 0")
        y = x**p
        return replace(self, value=y, error=max(abs(hi**p - y), abs(lo**p - y)), unit=unit)

    # --- comparisons of values (the errors are not compared: use ``contains``) ---------
    def _other_value(self, other):
        o = _lift(other)
        units.check_same(self.unit, o.unit)
        return o.value

    def __lt__(self, other):
        return self.value < self._other_value(other)

    def __le__(self, other):
        return self.value <= self._other_value(other)

    def __gt__(self, other):
        return self.value > self._other_value(other)

    def __ge__(self, other):
        return self.value >= self._other_value(other)

    # --- as a number ----------------------------------------------------------------
    def __float__(self):
        return float(self.value)

    def __complex__(self):
        return complex(self.value)

    def __round__(self, ndigits=None):
        return round(float(self.value), ndigits)

    def __array__(self, dtype=None, copy=None):
        """The value as a 0-d NumPy array (float, or complex for a complex value)."""
        import numpy as np

        number = float(self.value) if parts(self.value)[1] is None else complex(self.value)
        return np.asarray(number, dtype=dtype)

    # --- helpers -------------------------------------------------------------------
    def map(self, f, df):
        """f(value) with the first-order error |f'(value)|·error (f smooth on the scale
        of the error, as it is wherever the error is small)."""
        return replace(self, value=f(self.value), error=abs(df(self.value)) * self.error)

    def with_error(self, extra):
        """The same value with ``extra`` added to its error."""
        return replace(self, error=self.error + extra)

    def in_unit(self, unit):
        """This dimensionless number labelled with ``unit`` (a scale applied by hand); a
        number that has a unit keeps it (UnitError for another)."""
        if self.unit and units.parse(self.unit) != units.parse(unit):
            raise units.UnitError(f"{self} is in {self.unit}, not {unit}: nothing is "
                                  "converted silently")
        return replace(self, unit=unit)

    def asked(self, digits):
        """The same number printing ``digits`` significant digits (at most)."""
        return replace(self, digits=digits)

    @property
    def relative(self):
        """error / |value| (inf for a zero value with a nonzero error)."""
        if self.value == 0:
            return 0 if self.error == 0 else float("inf")
        return self.error / abs(self.value)

    def contains(self, x):
        """Whether |x - value| ≤ error."""
        return abs(x - self.value) <= self.error

    def printed(self, digits=None):
        """The enclosure-rule strings of :func:`slump.eigen.enclose.record` (to ``digits``,
        or the digits asked for)."""
        return record(self.value, self.error, digits or self.digits)

    def __str__(self):
        try:
            shown = text(self.printed())
        except CheckFailed:  # NaN or an infinite error: shown, never printed as a result
            shown = f"{self.value} ± {self.error}"
        return f"{shown} {self.unit}" if self.unit else shown

    def __repr__(self):
        return f"Estimate({self})"

    def __format__(self, spec):
        if not spec:
            return str(self)
        head = 2 if len(spec) > 1 and spec[1] in "<>=^" else 0  # a fill character may be "u"
        with_error = "u" in spec[head:]
        m = _SPEC.fullmatch(spec[:head] + spec[head:].replace("u", "", 1))
        if m is None:
            raise ValueError(f"invalid format spec {spec!r} for an Estimate")
        core = m["core"] + (m["grouping"] or "") + (m["precision"] or "") + m["type"]
        if with_error and kind(parts(self.value)[0]) == "finite":
            shown = _with_error(self.value, self.error, core)
        else:
            shown = _value_text(self.value, core)[0]
        if with_error and self.unit:
            shown += f" {self.unit}"
        pad = (m["fill"] or "") + (m["align"] or "") + (m["width"] or "")
        return format(shown, pad) if pad else shown


def _lift(x):
    return x if isinstance(x, Estimate) else Estimate(x, 0)


def _decimal(x, spec):
    """(text of the real ``x`` by ``spec``, its exact rounding): the value's decimal
    expansion to more digits than the spec keeps, formatted by Decimal; the rounding is
    measured exactly on the text printed."""
    from decimal import Decimal

    if kind(x) != "finite":
        return format(float(x), spec), Fraction(0)
    exact = to_fraction(x)
    precision = re.search(r"\.(\d+)", spec)
    digits = 40 + (int(precision[1]) if precision else 0)
    if exact:
        digits += abs(abs(exact.numerator).bit_length() - exact.denominator.bit_length()) // 3
    shown = format(_exact_decimal(exact, digits), spec)
    shown = re.sub(r"([eE][+-])(\d)$", r"\g<1>0\2", shown)  # e+00 as Python's floats print
    plain = shown.replace(",", "").replace("_", "")
    value = Fraction(Decimal(plain.rstrip("%"))) / (100 if plain.endswith("%") else 1)
    return shown, abs(exact - value)


def _exact_decimal(exact, digits):
    """A Decimal of the Fraction ``exact`` correct to ``digits`` significant digits (made in
    a private decimal context, never the thread's)."""
    from decimal import Context, Decimal

    ctx = Context(prec=digits, Emax=10**9, Emin=-(10**9))
    return ctx.divide(Decimal(exact.numerator), Decimal(exact.denominator))


def _value_text(value, spec):
    """(text of a real or complex value by ``spec``, the exact rounding of the text)."""
    re_part, im_part = parts(value)
    re_text, rounding = _decimal(re_part, spec)
    if im_part is None:
        return re_text, rounding
    sign_spec = "+" + spec.lstrip("-+ ")
    im_text, im_rounding = _decimal(im_part, sign_spec)
    return f"({re_text}{im_text}j)", rounding + im_rounding


def _with_error(value, error, spec):
    """``v ± e``: v by ``spec``, e covering ``error`` and the rounding of v, rounded up."""
    shown, rounding = _value_text(value, spec)
    return f"{shown} ± {format_error(to_fraction(error) + rounding)}"


def rounding(ctx):
    """Relative error assumed for one closed-form evaluation in ``ctx`` (a few roundings)."""
    if getattr(ctx, "name", None) == "float64":
        return FLOAT64_CLOSED_FORM
    return CLOSED_FORM_ULPS * ctx.eps


def closed_form(value, ctx):
    """A closed-form value evaluated in ``ctx``: its error is a few roundings."""
    return Estimate(value, (abs(value) if value != 0 else 1) * rounding(ctx))

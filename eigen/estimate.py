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

``error`` is an estimate, not a proof (see :mod:`slump.eigen.certify` for balls
that are proofs); it bounds the error of ``value`` and ``str()`` prints both by
the enclosure rule of :mod:`slump.eigen.enclose`.
"""

from dataclasses import dataclass, field

from .enclose import enclose, meaningful_digits
from .errors import CheckFailed

#: relative accuracy assumed for a float64 closed form (gamma, 2F1, powers: a few ulps).
FLOAT64_CLOSED_FORM = 1e-14
#: ulps assumed lost by one closed-form evaluation in an mpmath context.
CLOSED_FORM_ULPS = 8


@dataclass(frozen=True)
class Estimate:
    """``value`` (a real or complex number of any numeric context) and an upper
    estimate ``error`` of its absolute error; ``unit`` names a physical unit
    (empty for dimensionless numbers)."""

    value: object
    error: object = 0
    unit: str = field(default="", compare=False)

    # --- arithmetic (operands: Estimates or exact numbers) ---------------------------
    def __add__(self, other):
        o = _lift(other)
        return Estimate(self.value + o.value, self.error + o.error)

    __radd__ = __add__

    def __sub__(self, other):
        o = _lift(other)
        return Estimate(self.value - o.value, self.error + o.error)

    def __rsub__(self, other):
        return _lift(other) - self

    def __neg__(self):
        return Estimate(-self.value, self.error, self.unit)

    def __abs__(self):
        return Estimate(abs(self.value), self.error, self.unit)

    def __mul__(self, other):
        o = _lift(other)
        error = abs(self.value) * o.error + abs(o.value) * self.error + self.error * o.error
        return Estimate(self.value * o.value, error)

    __rmul__ = __mul__

    def __truediv__(self, other):
        o = _lift(other)
        size = abs(o.value)
        if not size > o.error:
            raise CheckFailed(f"division by {o!r}, which may be zero within its error")
        error = (abs(self.value) * o.error + size * self.error) / (size * (size - o.error))
        return Estimate(self.value / o.value, error)

    def __rtruediv__(self, other):
        return _lift(other) / self

    def __pow__(self, p):
        """``self ** p`` for an exact real exponent ``p``; the error is the largest change
        of x^p over [value - error, value + error] (value > error for non-integer p)."""
        x, e = self.value, self.error
        if e == 0:
            return Estimate(x**p, 0)
        lo, hi = x - e, x + e
        if int(p) != p and not lo > 0:
            raise CheckFailed(f"{self!r} ** {p}: the interval reaches x ≤ 0")
        y = x**p
        return Estimate(y, max(abs(hi**p - y), abs(lo**p - y)))

    # --- helpers -------------------------------------------------------------------
    def map(self, f, df):
        """f(value) with the first-order error |f'(value)|·error (f smooth on the scale
        of the error, as it is wherever the error is small)."""
        return Estimate(f(self.value), abs(df(self.value)) * self.error)

    def with_error(self, extra):
        """The same value with ``extra`` added to its error."""
        return Estimate(self.value, self.error + extra, self.unit)

    def in_unit(self, unit):
        """The same number labelled with ``unit``."""
        return Estimate(self.value, self.error, unit)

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
        """The enclosure-rule strings of :func:`slump.eigen.enclose.enclose`."""
        return enclose(self.value, self.error,
                       digits or meaningful_digits(self.value, self.error))

    def __str__(self):
        p = self.printed()
        if "value" in p:
            text = f"{p['value']} ± {p['error']}"
        else:
            text = f"({p['re']} {'' if p['im'].startswith('-') else '+'}{p['im']}j) ± {p['error']}"
        return f"{text} {self.unit}" if self.unit else text

    def __repr__(self):
        return f"Estimate({self})"


def _lift(x):
    return x if isinstance(x, Estimate) else Estimate(x, 0)


def rounding(ctx):
    """Relative error assumed for one closed-form evaluation in ``ctx`` (a few roundings)."""
    if getattr(ctx, "name", None) == "float64":
        return FLOAT64_CLOSED_FORM
    return CLOSED_FORM_ULPS * ctx.eps


def closed_form(value, ctx):
    """A closed-form value evaluated in ``ctx``: its error is a few roundings."""
    return Estimate(value, (abs(value) if value != 0 else 1) * rounding(ctx))

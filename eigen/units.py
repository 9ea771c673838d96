"""Physical units: their spelling, their algebra, and the exact factors the scenes read.

A unit is an ASCII string such as ``"mm"``, ``"mm/s"``, ``"mm^2/s"``, ``"1/s"``; ``""`` is
dimensionless.  :func:`parse` turns it into powers of base symbols and :func:`spell` back
into one canonical spelling, so that :class:`~slump.eigen.estimate.Estimate` arithmetic can
carry units: a sum or difference needs the same unit on both sides (:class:`UnitError`
otherwise: ``mm + s`` and ``mm + m`` both raise: nothing is converted silently), a product
or quotient multiplies or divides the units, a power raises them.

>>> multiply("mm", "1/s")
'mm/s'
>>> divide("mm^2/s", "mm")
'mm/s'
>>> check_same("mm", "s")
Traceback (most recent call last):
    ...
slump.eigen.errors.UnitError: cannot add or compare mm and s (no unit is converted silently)

:data:`KINDS` is the one table of the units a scene file may use (paper §5): for each
kind of quantity its internal unit and the exact factor of every accepted unit to it.
Why not pint: slump needs only these checks and about fifteen units whose factors must
be exact (scene inputs are read exactly, at 80 digits, where pint converts in floats),
and pint's registry would cost a large part of the package's start-up time; a result in
these units converts to a ``pint.Quantity`` by its unit string where a user wants one.
"""

from fractions import Fraction

from .errors import UnitError

DIMENSIONLESS = ""

#: kind -> (internal unit, {unit: exact factor to the internal unit}); "pi" means 180/π.
KINDS = {
    "length": ("mm", {"mm": 1, "cm": 10, "m": 1000}),
    "angle": ("deg", {"deg": 1, "rad": "pi"}),
    "rate": ("deg/s", {"deg/s": 1, "rad/s": "pi", "rpm": 6}),
    "acceleration": ("mm/s^2", {"mm/s^2": 1, "m/s^2": 1000}),
    "time": ("s", {"s": 1, "ms": Fraction(1, 1000)}),
    "discharge": ("mm^2/s", {"mm^2/s": 1, "cm^2/s": 100, "m^2/s": 10**6}),
}


def _symbols(text, sign, powers):
    for factor in text.split("*"):
        symbol, _, power = factor.partition("^")
        if not symbol or not (symbol.isascii() and symbol.isalpha()):
            raise UnitError(f"cannot read the unit factor {factor!r}")
        if power and not power.lstrip("-").isdigit():
            raise UnitError(f"cannot read the power in {factor!r} (an integer)")
        exponent = Fraction(int(power)) if power else Fraction(1)
        powers[symbol] = powers.get(symbol, 0) + sign * exponent


def parse(unit):
    """{symbol: power} of a unit string (``"mm^2/s"`` -> {"mm": 2, "s": -1})."""
    if unit in (DIMENSIONLESS, "1"):
        return {}
    if not isinstance(unit, str) or not unit.isascii() or " " in unit:
        raise UnitError(f"a unit is an ASCII string without blanks such as 'mm/s', got "
                        f"{unit!r}")
    numerator, _, denominator = unit.partition("/")
    powers = {}
    if numerator not in ("1", ""):
        _symbols(numerator, 1, powers)
    if denominator:
        _symbols(denominator.strip("()"), -1, powers)
    return {k: v for k, v in powers.items() if v != 0}


def _power(symbol, p):
    return symbol if p == 1 else f"{symbol}^{p}"


def spell(powers):
    """The canonical unit string of {symbol: power} (positive powers first, then ``/``)."""
    up = [_power(k, p) for k, p in sorted(powers.items()) if p > 0]
    down = [_power(k, -p) for k, p in sorted(powers.items()) if p < 0]
    if not down:
        return "*".join(up)
    below = down[0] if len(down) == 1 else "(" + "*".join(down) + ")"
    return ("*".join(up) or "1") + "/" + below


def canonical(unit):
    """The one spelling of ``unit`` (``"1/s"``, ``"s^-1"``... -> ``"1/s"``)."""
    return spell(parse(unit))


def check_same(a, b):
    """The common unit of two operands of a sum, a difference or a comparison, or
    :class:`UnitError` when they differ."""
    if a == b:  # the common case (both dimensionless, or spelled alike): nothing to parse
        return a
    if parse(a) != parse(b):
        raise UnitError(f"cannot add or compare {a or 'a dimensionless number'} and "
                        f"{b or 'a dimensionless number'} (no unit is converted silently)")
    return a or b


def multiply(a, b):
    """The unit of a product."""
    if not a or not b:
        return canonical(a or b) if (a or b) else DIMENSIONLESS
    powers = parse(a)
    for k, p in parse(b).items():
        powers[k] = powers.get(k, 0) + p
    return spell({k: p for k, p in powers.items() if p != 0})


def divide(a, b):
    """The unit of a quotient."""
    if not b:
        return canonical(a) if a else DIMENSIONLESS
    return multiply(a, spell({k: -p for k, p in parse(b).items()}))


def power(unit, p):
    """The unit of ``x**p`` for an exact exponent ``p`` (integer powers of every symbol)."""
    if not unit:
        return DIMENSIONLESS
    powers = {k: v * Fraction(p) for k, v in parse(unit).items()}
    if any(v.denominator != 1 for v in powers.values()):
        raise UnitError(f"({unit})**{p} has a fractional power of a unit")
    return spell(powers)

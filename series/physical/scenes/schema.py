"""The scene file: sections, keys, units and limits, and typed access with errors that
name the file and the key.

Numbers are plain ASCII decimals (:func:`slump.eigen.inputs.parse_decimal`), read
exactly; a dimensional value is a string ``"number unit"`` (``"500 mm"``,
``"23.7 deg"``).  Limits (:data:`LIMITS`) keep every input physical and every output
finite: lengths in (0, 1e9] mm, angles in (0, 90) deg, gravity in (0, 1e9] mm/s^2,
rotation rates in (0, 1e6] deg/s, counts bounded.
"""

from dataclasses import dataclass
from fractions import Fraction

import mpmath
from slump.eigen.errors import InputError
from slump.eigen.inputs import parse_decimal
from slump.eigen.units import KINDS

#: digits at which scene numbers are held (above the largest [solver] dps, 50).
INPUT_DPS = 80

#: kind -> (internal unit, {unit: factor to the internal unit}); a factor "pi" is 180/π
#: (the one table of units, :data:`slump.eigen.units.KINDS`).
UNITS = KINDS

#: kind -> (lowest, highest, lowest included, highest included) in the internal unit.
LIMITS = {
    "length": (0, 10**9, False, True),
    "angle": (0, 90, False, False),
    "rate": (0, 10**6, False, True),
    "acceleration": (0, 10**9, False, True),
    "time": (0, 10**6, False, True),
    "discharge": (0, 10**18, False, True),
}

SECTIONS = {
    "scene": {"name", "description"},
    "drum": {"L", "R", "l", "W", "rotation_rate"},
    "grains": {"D", "chi", "g"},
    "angles": {"theta_c", "theta_e", "Theta_e", "S_f"},
    "failure": {"theta_f", "distribution", "mean", "std", "seed"},
    "outputs": {"want"},
    "theta_history": {"samples"},
    "sawtooth": {"avalanches", "sample_interval", "noise", "seed", "curve_samples"},
    "solver": {"dps"},
    "paper": None,  # printed values: "number unit" strings, compared by papers.table3 / 4
    "variants": None,  # named replacements of whole sections, chosen by load(variant=)
}
REQUIRED = ("scene", "drum", "grains", "angles", "failure", "outputs")


def fail(path, section, key, message):
    """Raise InputError naming the file, the section and the key."""
    where = f"[{section}] {key}" if key else f"[{section}]"
    raise InputError(f"{path}: {where}: {message}")


def _shown(value):
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


@dataclass(frozen=True)
class Reader:
    """Typed access to one parsed TOML file, with errors naming file and key."""

    path: str
    data: dict

    def __post_init__(self):
        ctx = mpmath.MPContext()
        ctx.dps = INPUT_DPS
        object.__setattr__(self, "ctx", ctx)

    def section(self, name):
        return self.data.get(name, {})

    def has(self, section, key):
        return key in self.section(section)

    def raw(self, section, key):
        if not self.has(section, key):
            fail(self.path, section, key, "missing key")
        return self.section(section)[key]

    def _factor(self, factor):
        if factor == "pi":
            return 180 / self.ctx.pi
        factor = Fraction(factor)
        return self.ctx.mpf(factor.numerator) / factor.denominator

    def quantity(self, section, key, kind, lo=None):
        """A ``"number unit"`` string in the internal unit of ``kind`` (an mpf), within the
        limits of ``kind`` (``lo`` replaces the lower limit, included)."""
        internal, factors = UNITS[kind]
        value = self.raw(section, key)
        parts = value.split(" ") if isinstance(value, str) else []
        if len(parts) != 2 or not parts[0] or not parts[1]:
            fail(self.path, section, key,
                 f"expected a string 'number unit' (one blank) in {kind} units "
                 f"({', '.join(factors)}), got {_shown(value)}")
        if parts[1] not in factors:
            fail(self.path, section, key, f"unit {parts[1]!r} is not a {kind} unit "
                 f"(use {', '.join(factors)})")
        number = self._number(section, key, parts[0]) * self._factor(factors[parts[1]])
        return self._within(section, key, number, kind, internal, lo)

    def _within(self, section, key, x, kind, unit, lo=None):
        low, high, low_in, high_in = LIMITS[kind]
        if lo is not None:
            low, low_in = lo, True
        ok = (x >= low if low_in else x > low) and (x <= high if high_in else x < high)
        if not ok:
            interval = (f"must be positive and at most {high:g} {unit}" if low == 0 and not
                        low_in and high_in else f"must lie in {'[' if low_in else '('}{low:g}, "
                        f"{high:g}{']' if high_in else ')'} {unit}")
            fail(self.path, section, key, f"{interval}, got {self.ctx.nstr(x, 8)} {unit}")
        return x

    def number(self, section, key, default=None, lo=None, hi=None):
        """A dimensionless number (TOML int/float or a decimal string without unit), in the
        open interval (lo, hi) when given."""
        if default is not None and not self.has(section, key):
            return self.ctx.mpf(default)
        value = self.raw(section, key)
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            fail(self.path, section, key, f"expected a dimensionless number, got "
                 f"{_shown(value)}")
        if isinstance(value, float) and value != value:
            fail(self.path, section, key, "expected a finite number, got nan")
        x = self._number(section, key, value if isinstance(value, str) else repr(value))
        if (lo is not None and not x > lo) or (hi is not None and not x < hi):
            fail(self.path, section, key, f"must lie in ({lo:g}, {hi:g}), got "
                 f"{self.ctx.nstr(x, 8)}")
        return x

    def integer(self, section, key, default, lo, hi):
        value = self.section(section).get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
            fail(self.path, section, key, f"expected an integer from {lo} to {hi}, got "
                 f"{_shown(value)}")
        return value

    def printed(self, section, key):
        """A ``"number unit"`` string in any known unit, or a bare number (unit ""), as
        ``(value, internal unit)``."""
        value = self.raw(section, key)
        parts = str(value).split(" ")
        if len(parts) == 1:
            return self._number(section, key, parts[0]), ""
        for internal, factors in UNITS.values():
            if len(parts) == 2 and parts[1] in factors:
                return self._number(section, key, parts[0]) * self._factor(
                    factors[parts[1]]), internal
        fail(self.path, section, key, f"unknown unit in {_shown(value)}")

    def _number(self, section, key, text):
        try:
            exact = parse_decimal(text, "the number")
        except InputError as exc:
            fail(self.path, section, key, str(exc))
        if abs(exact.magnitude) > 30:
            fail(self.path, section, key, f"{_shown(text)} is out of range (magnitudes up "
                 "to 1e30 are accepted)")
        return self.ctx.mpf(exact.at(INPUT_DPS))


def check_layout(reader):
    """Sections and keys known, required sections present, every section a table."""
    for name, value in reader.data.items():
        if name not in SECTIONS:
            fail(reader.path, name, None, f"unknown section (known: {', '.join(SECTIONS)})")
        if not isinstance(value, dict):
            fail(reader.path, name, None, "must be a table")
        allowed = SECTIONS[name]
        for key in value if allowed is not None else ():
            if key not in allowed:
                fail(reader.path, name, key, f"unknown key (known: {', '.join(sorted(allowed))})")
    for name in REQUIRED:
        if name not in reader.data:
            fail(reader.path, name, None, "missing section")

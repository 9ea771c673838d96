"""A computed number with its estimated absolute error."""

from dataclasses import dataclass

import mpmath


@dataclass(frozen=True)
class Estimate:
    """``value`` (an mpmath number, or ``mpmath.inf``) and its absolute error bound estimate."""

    value: object
    error: object

    def digits(self, dps):
        """``value`` as a decimal string with ``dps`` significant digits."""
        if self.value == mpmath.inf:
            return "inf"
        return mpmath.nstr(self.value, dps)

    def error_string(self):
        return mpmath.nstr(self.error, 3)


def exact(value, dps):
    """A closed-form value evaluated at ``dps`` digits: its error is one rounding."""
    return Estimate(value, abs(value) * mpmath.mpf(10) ** (-dps) if value != 0
                    else mpmath.mpf(10) ** (-dps))

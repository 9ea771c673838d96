"""A computed number with its estimated absolute error."""

from dataclasses import dataclass

import mpmath


@dataclass(frozen=True)
class Estimate:
    """``value`` (an mpmath number, or ``mpmath.inf``) and its absolute error bound estimate."""

    value: object
    error: object


#: relative accuracy assumed for a float64 closed form (gamma, 2F1, powers: a few ulps).
FLOAT64_CLOSED_FORM = 1e-14


def rounding(ctx, dps):
    """Relative error of one closed-form evaluation in ``ctx`` at ``dps`` digits."""
    if ctx is mpmath.mp:
        return mpmath.mpf(10) ** (-dps)
    return FLOAT64_CLOSED_FORM


def exact(value, ctx, dps):
    """A closed-form value evaluated in ``ctx`` at ``dps`` digits: its error is one rounding."""
    return Estimate(value, (abs(value) if value != 0 else 1) * rounding(ctx, dps))

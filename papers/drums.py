"""The drums of the paper's Tables 3 and 4 (papers.printed rows) in physical units.

Thin glue over :mod:`series.physical.dimensional`: a printed row (L, D, θ_c in mm and deg) with χ
and g becomes a :class:`~series.physical.dimensional.Drum`, and with θ_f and S_f* its scales
H, T, U, Q (2.29)-(2.31) and S_e ((2.37) inverted).
"""

from fractions import Fraction

from slump.eigen.accuracy import Accuracy
from slump.series.physical import dimensional as dim

#: the scenes' gravity (mm/s²), 9.81 m/s².
GRAVITY = "9810"


def context(dps):
    """A private mpmath context at ``dps`` + guard digits."""
    return Accuracy.of(dps=dps).context()


def real(ctx, x):
    """A decimal string, int or Fraction as an mpf of ``ctx``."""
    x = Fraction(x)
    return ctx.mpf(x.numerator) / x.denominator


def drum(ctx, row, chi, g=GRAVITY):
    """The Drum of a printed row (lengths in mm, θ_c in deg), χ and g (mm/s²)."""
    return dim.Drum(real(ctx, row["L"]), real(ctx, row["D"]), real(ctx, chi), real(ctx, g),
                    real(ctx, row["theta_c"]))


def slope_scale(row, theta_f, sf, dps=15):
    """S_e = (tan θ_f − tan θ_c)/S_f* ((2.37) inverted) for a row failing at ``theta_f``."""
    ctx = context(dps)
    return dim.slope_scale(real(ctx, theta_f), real(ctx, row["theta_c"]), real(ctx, sf),
                           dps).value


def scales(row, chi, Se, g=GRAVITY, dps=15):
    """The :class:`series.physical.dimensional.Scales` of a row with slope scale ``Se``."""
    return dim.scales(drum(context(dps), row, chi, g), Se, dps)

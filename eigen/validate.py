"""Checks of user-facing arguments, shared by the API and the CLI."""

from fractions import Fraction

from .errors import InputError
from .inputs import read_count, read_real

#: largest number of modes / roots a call may ask for (cost grows like N·dps²).
N_MAX = 400
#: largest S_f* accepted (the float64 seeding of the root finder fails near 1e5).
SF_MAX = 10_000
#: smallest S_f* − 1 where roots are found: the root finder lays the roots out in IEEE
#: doubles, and their sizes, λ_1 ∝ (S_f* − 1)^{5/4} and λ_n ∝ (S_f* − 1)^{-3/4}, leave the
#: double range near S_f* − 1 = 1e-390 (1e-300 and 1e-400 tested, n ≤ 400 and n = 3).
SF_EXCESS_MIN = "1e-300"


def check_count(n, name="n"):
    """Return ``n`` as an int in [1, N_MAX] (an int or a NumPy integer) or raise
    InputError."""
    return read_count(n, name, 1, N_MAX)


def check_slope(value, name="sf", above_one=False):
    """The exact S_f* ``value`` (an ExactReal) if it is at most :data:`SF_MAX` (and above 1
    with ``above_one``: no bypass stage otherwise), or InputError naming ``name``; decided
    on the exact value before any work."""
    if value.compare(SF_MAX) > 0:
        raise InputError(f"{name} = {value} is above {SF_MAX:.0e}, the limit of the method "
                         "(the float64 seeding of the root finder fails near 1e5)")
    if above_one and value.compare(1) <= 0:
        raise InputError(f"{name} must exceed 1, got {value} (S_f* <= 1 is the regime "
                         "'none': no avalanche, no bypass stage)")
    return value


def check_sf(sf, name="S_f*"):
    """S_f* read exactly (an :class:`~slump.eigen.inputs.ExactReal`, every digit given,
    :func:`~slump.eigen.inputs.read_real`), or InputError: not a real number, not above
    1 (no avalanche, so no bypass stage and no roots), or S_f* − 1 below
    :data:`SF_EXCESS_MIN`.  Decided on the exact value, so 1 + 1e-300 is accepted at any
    precision."""
    exact = read_real(sf, name)
    if exact.compare(1) <= 0:
        raise InputError(f"{name} must exceed 1, got {exact} (S_f* <= 1 has no avalanche and "
                         "no bypass stage)")
    check_excess(exact)
    return exact


def check_excess(exact):
    """InputError when 1 < S_f* < 1 + :data:`SF_EXCESS_MIN` (``exact`` an ExactReal)."""
    if 0 < exact.fraction - 1 < Fraction(SF_EXCESS_MIN):
        raise InputError(f"S_f* - 1 must be at least {SF_EXCESS_MIN}, got less: the roots of "
                         "(3.25) are laid out in IEEE doubles, which they leave near "
                         "S_f* - 1 = 1e-390 (lambda_n ~ (S_f* - 1)^(-3/4))")

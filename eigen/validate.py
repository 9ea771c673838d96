"""Checks of user-facing arguments, shared by the API and the CLI."""

import math

from .accuracy import is_complex, private_context
from .errors import InputError
from .inputs import read_count

#: largest number of modes / roots a call may ask for (cost grows like N·dps²).
N_MAX = 400
#: largest S_f* accepted (the float64 seeding of the root finder fails near 1e5).
SF_MAX = 10_000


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


def check_sf(sf, dps, ctx=None):
    """Return S_f* as a number of ``ctx`` read at ``dps + 20`` digits (strings keep
    their digits up to that precision; mpmath numbers and floats are taken exactly), or
    raise InputError.  ``ctx=None``: a new private context at ``dps + 20`` digits."""
    if isinstance(sf, bool):
        raise InputError(f"S_f* must be a real number, got {sf!r}")
    if is_complex(sf):
        raise InputError(f"S_f* must be real, got complex {sf!r}")
    if isinstance(sf, float) and not math.isfinite(sf):
        raise InputError(f"S_f* must be finite, got {sf!r}")
    ctx = private_context(dps + 20) if ctx is None else ctx
    try:
        with ctx.workdps(dps + 20):
            value = ctx.convert(sf)
    except (TypeError, ValueError) as exc:
        raise InputError(f"S_f* must be a real number, got {sf!r}") from exc
    if is_complex(value):
        raise InputError(f"S_f* must be real, got complex {sf!r}")
    if not ctx.isfinite(value):
        raise InputError(f"S_f* must be finite, got {sf!r}")
    return value

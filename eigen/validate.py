"""Checks of user-facing arguments, shared by the API and the CLI."""

import math

from .accuracy import is_complex, private_context
from .errors import InputError

#: largest number of modes / roots a call may ask for (cost grows like N·dps²).
N_MAX = 400


def check_count(n, name="n"):
    """Return ``n`` as an int in [1, N_MAX] or raise InputError."""
    if isinstance(n, bool) or not isinstance(n, int):
        raise InputError(f"{name} must be an integer, got {n!r}")
    if not 1 <= n <= N_MAX:
        raise InputError(f"{name} must be between 1 and {N_MAX}, got {n}")
    return n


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

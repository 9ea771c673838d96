"""Checks of user-facing arguments, shared by the API and the CLI."""

from .errors import InputError
from .inputs import read_real

#: largest number of modes / roots a call may ask for (cost grows like N·dps²).
N_MAX = 400


def check_count(n, name="n"):
    """Return ``n`` as an int in [1, N_MAX] or raise InputError."""
    if isinstance(n, bool) or not isinstance(n, int):
        raise InputError(f"{name} must be an integer, got {n!r}")
    if not 1 <= n <= N_MAX:
        raise InputError(f"{name} must be between 1 and {N_MAX}, got {n}")
    return n


def check_sf(sf, name="S_f*"):
    """S_f* read exactly (an :class:`~slump.eigen.inputs.ExactReal`, every digit given,
    :func:`~slump.eigen.inputs.read_real`), or InputError: not a real number, or not above
    1 (no avalanche, so no bypass stage and no roots).  Decided on the exact value, so
    1 + 1e-300 is accepted at any precision."""
    exact = read_real(sf, name)
    if exact.compare(1) <= 0:
        raise InputError(f"{name} must exceed 1, got {exact} (S_f* <= 1 has no avalanche and "
                         "no bypass stage)")
    return exact

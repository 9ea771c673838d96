"""Shared fixtures: every test starts and must end at mpmath's default precision.

A library function that changes ``mpmath.mp.dps`` globally (instead of inside
``workdps``/``extraprec``) would silently change every later result, so the
autouse fixture below fails a test if the precision is not 15 digits (53 bits)
when the test starts (a module-scoped fixture set up just before it leaked) or
when it returns (the test or a function it called leaked), and resets the
precision to 15 digits either way.
"""

import mpmath
import pytest

DEFAULT_DPS = 15
DEFAULT_PREC = 53


def _leak():
    state = (mpmath.mp.dps, mpmath.mp.prec)
    mpmath.mp.dps = DEFAULT_DPS
    return None if state == (DEFAULT_DPS, DEFAULT_PREC) else state


def _fail(when, state):
    pytest.fail(f"global mpmath precision leaked {when}: dps={state[0]}, prec={state[1]} "
                f"(expected {DEFAULT_DPS}/{DEFAULT_PREC}); use mpmath.workdps", pytrace=False)


@pytest.fixture(autouse=True)
def _mpmath_precision_guard():
    """Reset mpmath.mp to 15 digits around the test; fail it if precision leaked."""
    before = _leak()
    if before is not None:
        _fail("before the test (from a fixture or an earlier test)", before)
    yield
    after = _leak()
    if after is not None:
        _fail("during the test", after)

"""The accuracy object (slump.eigen.accuracy): digits, backend and target decided once."""

import pytest
from slump.eigen.accuracy import DEFAULT_DPS, GUARD, RTOL_DIGITS, Accuracy
from slump.eigen.errors import InputError


def test_digits_and_backend():
    """dps → mpmath; rtol ≥ 1e-12 → float64; rtol below → ceil(-log10 rtol) + RTOL_DIGITS."""
    assert Accuracy.of() == Accuracy(dps=DEFAULT_DPS)
    assert Accuracy.of(rtol=1e-9).backend == "float64"
    small = Accuracy.of(rtol=1e-30)
    assert small.backend == "mpmath" and small.dps == 30 + RTOL_DIGITS
    assert Accuracy.of(dps=40).working_dps == 40 + GUARD


@pytest.mark.parametrize("dps", [20, 307, 400, 5000])
def test_target_is_nonzero_at_any_precision(dps):
    """10^-dps, also beyond the float range (a float would underflow to 0.0 past 307)."""
    target = Accuracy.of(dps=dps).target
    assert target > 0
    assert abs(target * target.context.mpf(10) ** dps - 1) < 1e-15


def test_private_contexts():
    """Each context is new and at the working precision: raising one leaves the others."""
    acc = Accuracy.of(dps=30)
    a, b = acc.context(), acc.context()
    assert a is not b and a.dps == b.dps == 30 + GUARD
    a.dps = 100
    assert b.dps == 30 + GUARD


def test_bad_requests():
    with pytest.raises(InputError, match="either dps or rtol"):
        Accuracy.of(dps=20, rtol=1e-9)
    with pytest.raises(InputError, match="dps must be an integer from 5 to 5000, got 2"):
        Accuracy.of(dps=2)
    with pytest.raises(InputError, match="rtol"):
        Accuracy.of(rtol=float("nan"))

"""Honest float64 bounds at every slope: an avalanche asked for rtol = 1e-9 (the float64
backend up to S_f* = 25, the mpmath one above, where the float64 estimates of φ and ψ
fall short) against the mpmath backend at 20 digits (errors below 1e-19, so the
difference is the rtol run's true error); every true/claimed ratio is at most 1."""

import pytest
import slump
from slump.series.model.avalanche import FLOAT64_SF_MAX, QUANTITIES

GRID = ["1.000001", "1.01", "1.3", "2.2", "5.3", "25"]
BRITTLE = ["33", "60", "120", "1000", "10000"]


def _check(sf):
    got = slump.avalanche(sf, rtol=1e-9)
    want = slump.avalanche(sf, dps=20)
    assert got.regime == want.regime
    expected = "float64" if 1.0001 < float(sf) <= FLOAT64_SF_MAX else "mpmath"
    assert got.backend == expected, (sf, got.backend)
    for q in QUANTITIES:
        x, y = getattr(got, q), getattr(want, q)
        assert (x is None) == (y is None), (sf, q)
        if x is None or x.error == 0 and x.value == y.value:  # absent, or inf / 0 at rest
            continue
        assert abs(x.value - y.value) <= x.error, (sf, q, x, y)
        assert x.error <= 1e-9 * abs(y.value) or x.error < 1e-12, (sf, q, x)


@pytest.mark.parametrize("sf", GRID)
def test_rtol_avalanche_is_honest(sf):
    _check(sf)


@pytest.mark.slow
@pytest.mark.parametrize("sf", BRITTLE)
def test_rtol_avalanche_is_honest_on_brittle_slopes(sf):
    """About 20-60 s each: many modes at 12 and 20 digits."""
    _check(sf)

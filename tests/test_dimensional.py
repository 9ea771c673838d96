"""Scales of paper §2.3 and the unit conversions of series.physical.dimensional.

Sources of expected values: the SymPy derivation (symbolic.scaling check_* functions,
which vanish identically), the printed forms (2.29)-(2.31) evaluated independently here
in plain floats (tolerance 1e-12 relative), and round trips scale × dimensionless →
dimensional → dimensionless (tolerance 1e-20 relative at dps 15 + 10 guard digits).
"""

import math

import mpmath
import pytest
from slump.eigen.errors import InputError
from slump.eigen.estimate import Estimate
from slump.series.physical import dimensional as dim
from slump.symbolic import scaling

DRUM = dim.Drum(L=mpmath.mpf(500), D=mpmath.mpf(1), chi=mpmath.mpf(1), g=mpmath.mpf(9810),
                theta_c=mpmath.mpf("23.7"))


@pytest.mark.parametrize("check", [scaling.check_scales, scaling.check_rate,
                                   scaling.check_neutral_angle, scaling.check_rate_group,
                                   scaling.check_brittleness])
def test_symbolic_checks_vanish(check):
    """Each derivation check of symbolic.scaling is identically zero (exact)."""
    assert all(e == 0 for e in check())


def test_scales_equal_printed_forms_in_floats():
    """H, T, U (2.29)-(2.31) in mm, s, mm/s equal the printed formulas evaluated with
    math (an independent float evaluation); tolerance 1e-12 relative."""
    Se = 0.0132
    sc = dim.scales(DRUM, Se)
    c = math.cos(math.radians(23.7))
    gp = 9810 * c
    H = math.sqrt(1 * 1 * 500 * c)
    T = (500 * c) ** 0.75 / (math.sqrt(gp) * 1 ** 0.25)
    U = math.sqrt(gp) * (500 * c) ** 0.75 / 1 ** 0.25 * Se
    for got, want, unit in ((sc.H, H, "mm"), (sc.T, T, "s"), (sc.U, U, "mm/s"),
                            (sc.Q, U * H, "mm^2/s")):
        assert got.unit == unit
        assert abs(float(got.value) - want) <= 1e-12 * want


def test_rate_scale_is_discharge_over_L_squared():
    """(2.19): dθ/dt = -8 q / L², so the angular-rate scale (deg/s) equals Q/L² converted
    to degrees; tolerance 1e-20 relative."""
    sc = dim.scales(DRUM, mpmath.mpf("0.0132"))
    with mpmath.workdps(30):
        want = sc.Q.value / DRUM.L**2 * 180 / mpmath.pi
        assert abs(sc.dtheta.value - want) <= mpmath.mpf(10) ** -20 * want


@pytest.mark.parametrize("method,scale", [("time", "T"), ("depth", "H"), ("velocity", "U"),
                                          ("discharge", "Q")])
def test_round_trip(method, scale):
    """scale × dimensionless = dimensional, and dividing back recovers the dimensionless
    value and its error (tolerance 1e-20 relative)."""
    sc = dim.scales(DRUM, mpmath.mpf("0.0132"))
    star = Estimate(mpmath.mpf("0.7686395246332071"), mpmath.mpf("1e-14"))
    q = getattr(sc, method)(star)
    assert q.unit == getattr(sc, scale).unit
    back = dim.dimensionless(q, getattr(sc, scale))
    assert abs(back.value - star.value) <= mpmath.mpf(10) ** -20 * star.value
    assert abs(back.error - star.error) <= mpmath.mpf(10) ** -6 * star.error


def test_angle_round_trip_with_brittleness():
    """(2.37) both ways: S_e from (θ_f, θ_c, S_f), then θ(S* = S_f) = θ_f and
    θ(S* = 1) = θ_e with S_f(θ_f, θ_c, θ_e) = S_f; tolerance 1e-12 deg / relative (S_f is
    read at the default 15 digits)."""
    sf = 1 / mpmath.mpf("0.45")
    Se = dim.slope_scale("25.1", "23.7", sf).value
    sc = dim.scales(DRUM, Se)
    assert abs(sc.angle(Estimate(sf, 0)).value - mpmath.mpf("25.1")) < 1e-12
    te = sc.angle(Estimate(mpmath.mpf(1), 0)).value
    assert abs(dim.erosion_angle("23.7", Se).value - te) < 1e-12
    assert abs(dim.brittleness("25.1", "23.7", te).value - sf) < 1e-12 * sf


def test_slope_length_and_its_domain():
    """§2.2: L = 2√(R² - l²) (exact case R = 5, l = 3 gives 8); l ≥ R is an InputError."""
    assert dim.slope_length(5, 3).value == 8
    assert dim.slope_length(5, 0).value == 10
    with pytest.raises(InputError, match="l < R"):
        dim.slope_length(5, 5)


def test_quantity_json_carries_unit():
    """A dimensional quantity (an Estimate with a unit) serialises with its unit, printed by
    the enclosure rule; infinity stays 'inf'; a dimensionless one has no unit."""
    from slump.series.quantities import records

    q = Estimate(mpmath.mpf("1.5"), mpmath.mpf("1e-10"), "s")
    # the binary mpf of 1e-10 lies just above 1e-10, so the error rounds up to 1.1e-10
    assert records.estimate(q, 17) == {"value": "1.50000000000", "error": "1.1e-10", "unit": "s"}
    assert records.estimate(Estimate(mpmath.inf, 0, "s"), 17)["value"] == "inf"
    assert "unit" not in records.estimate(Estimate(mpmath.mpf(2), 0), 17)

"""Certified enclosures (Arb/Krawczyk) of the roots of K (3.25) and of (λ_c, S_c).

Expected values: roots from :func:`eigen.roots.find_roots` at a higher precision
(60 digits) must lie in the discs certified at 30 digits; the critical point from
:func:`eigen.critical.find_critical` at 80 digits must lie in the certified box.
Certified root sets (:func:`eigen.certify.certify_modes`, at S_f* values not in the
paper): the mpmath roots and coefficients at twice the digits must lie in the printed
balls (enclosure rule, exact rational comparison); wrong starting points must fail.
"""

from fractions import Fraction

import mpmath
import pytest
import slump
from flint import acb, arb
from slump.eigen.arb import mid_mpf, to_acb, to_arb, upper_mpf, workprec
from slump.eigen.certify import (
    ARB,
    as_estimate,
    certified_roots,
    certify_critical,
    certify_modes,
    certify_root,
    certify_roots,
)
from slump.eigen.continuation import track
from slump.eigen.critical import find_critical
from slump.eigen.enclose import to_fraction
from slump.eigen.errors import CheckFailed
from slump.eigen.inputs import read_real
from slump.eigen.roots import find_roots
from slump.symbolic import generated as gen


def test_arb_context_matches_mpmath():
    """The generated E evaluated on balls encloses the mpmath value (S_f* = 2, λ = 3+i)."""
    ball = gen.E_sf_00(ARB, acb(3, 1), arb(2))
    with mpmath.workdps(30):
        ref = gen.E(mpmath.mp, mpmath.mpc(3, 1), gen.he(mpmath.mp, mpmath.mpf(2)))
    assert abs(complex(ball.mid()) - complex(ref)) < 1e-12
    assert ball.rad() < 1e-10


@pytest.mark.parametrize("sf", ["1.3", "2.5"])
def test_discs_contain_higher_precision_roots_and_are_disjoint(sf):
    """Real pair (1.3) and complex pair (2.5): the 60-digit roots lie in the discs
    certified at 30 digits, the discs are tight (radius < 10^-28 |λ|) and disjoint."""
    coarse, fine = find_roots(sf, 4, 30), find_roots(sf, 4, 60)
    radii = certify_roots(coarse)
    with mpmath.workdps(70):
        for root, rho, ref in zip(coarse.roots, radii, fine.values(), strict=True):
            assert abs(root.value - ref) <= rho
            assert rho < mpmath.mpf("1e-28") * abs(ref)
        for i in range(len(radii) - 1):
            gap = abs(coarse.roots[i].value - coarse.roots[i + 1].value)
            assert gap > radii[i] + radii[i + 1]


def test_wrong_root_is_not_certified():
    """A root shifted by 10^-8 (far beyond its error estimate) fails the test."""
    rs = find_roots("1.4", 2, 30)
    root = rs.roots[0]
    with mpmath.workdps(40), pytest.raises(CheckFailed, match="Krawczyk"):
        certify_root(root.value + mpmath.mpf("1e-8"), root.error, rs.sf, rs.dps)


def test_continuation_points_certify_near_critical_damping():
    """Roots from continuation 10^-6 on either side of S_c certify (pair separation
    ~ 8·10^-3 is far above the box width)."""
    cp = find_critical(30)
    with mpmath.workdps(50):
        grid = [cp.sf_crit - mpmath.mpf("1e-6"), cp.sf_crit + mpmath.mpf("1e-6")]
    for point in track(grid, 2, 30).points:
        assert all(r < mpmath.mpf("1e-28") for r in certify_roots(point))


def test_critical_box_contains_high_precision_double_root():
    """The box certified at 30 digits contains the 80-digit (λ_c, S_c)."""
    box = certify_critical(find_critical(30))
    ref = find_critical(80)
    with mpmath.workdps(90):
        assert abs(box.lambda_crit - ref.lambda_crit) <= box.radius_lambda
        assert abs(box.sf_crit - ref.sf_crit) <= box.radius_sf
    assert box.radius < mpmath.mpf("1e-29")


# --- exact conversions and certified root sets -------------------------------------------



def _inside(estimate, reference, digits):
    """Whether the enclosure-rule print of ``estimate`` at ``digits`` holds ``reference``
    (exact rational arithmetic on the printed strings)."""
    p = estimate.printed(digits)
    error = Fraction(p["error"])
    if "value" in p:
        return abs(to_fraction(reference) - Fraction(p["value"])) <= error
    return (abs(to_fraction(reference.real) - Fraction(p["re"])) <= error
            and abs(to_fraction(reference.imag) - Fraction(p["im"])) <= error)


def test_conversions_keep_the_sign_and_are_exact():
    """to_arb of -2 is -2 (mpf.man_exp drops the sign), a negative imaginary part stays
    negative, and midpoints and upper bounds come back as exact mpf."""
    ctx = mpmath.MPContext()
    ctx.dps = 50
    x = -ctx.mpf(2) / 3
    with workprec(300):
        assert to_arb(ctx.mpf(-2)) == -2
        assert to_acb(ctx.mpc(1, -2)).imag == -2
        assert mid_mpf(to_arb(x), ctx) == x
        low = mpmath.MPContext()  # an exact result must not be rounded to 5 digits
        low.dps = 5
        assert mid_mpf(to_arb(x), low) == x
        assert upper_mpf(arb(3, 0.5), low) >= mpmath.mpf("3.5")


@pytest.mark.parametrize("sf, n, reason", [("1.3", 5, "B_n < 0"), ("2.6", 6, "non-real"),
                                           ("25", 6, "non-real")])
def test_certified_root_sets_hold_double_precision_values(sf, n, reason):
    """Certified at 20 digits (S_f* = 1.3 overdamped, 2.6 and 25 underdamped, not in the
    paper): the printed balls of λ_k, C_k, C'_k hold the mpmath values at 40 digits, the
    count of the circle is proven and equals the number of roots, the exterior roots are
    proven real, and every certified real root beyond sqrt(8h) has B_k > 0 and C_k < 0
    (the sign lemma of series.proof.sums)."""
    roots = certified_roots(sf, n, dps=20)
    k = len(roots.modes)
    assert k >= n and roots.complete and roots.count.proven and roots.count.count == k
    assert roots.exterior_real and reason in roots.reason
    reference = slump.roots(sf, k, dps=40)
    ctx = mpmath.MPContext()
    ctx.dps = 60
    for mode, ref in zip(roots.modes, reference.modes, strict=True):
        for ball, value in ((mode.lam, ref.lam.value), (mode.C, ref.C.value),
                            (mode.Cprime, ref.Cprime.value)):
            est = as_estimate(ball, ctx)
            assert _inside(est, value, 20), (mode.n, ball, value)
            assert est.error < mpmath.mpf(10) ** -20 * abs(value)
        if mode.real and mode.lam.real ** 2 > 8 * roots.h:
            assert mode.norm.real > 0 and mode.C.real < 0


@pytest.fixture(scope="module")
def start26():
    return slump.roots("2.6", 8, dps=15)


def _radius(start, k):
    ctx = mpmath.MPContext()
    ctx.dps = 30
    return (ctx.mpf(start.modes[k - 1].lam.value) + start.modes[k].lam.value) / 2


def test_a_missing_root_is_detected(start26):
    """Dropping λ_4 from the starting points: the proven count (7) differs from the six
    certified roots."""
    values = [m.lam.value for m in start26.modes[:7]]
    del values[3]
    with pytest.raises(CheckFailed, match="holds 7 roots"):
        certify_modes(read_real("2.6"), values, _radius(start26, 7), 20)


def test_a_repeated_root_is_detected(start26):
    """λ_4 given twice: both discs are the same root's, so they overlap."""
    values = [m.lam.value for m in start26.modes[:7]]
    values[4] = values[3]
    with pytest.raises(CheckFailed, match="overlap"):
        certify_modes(read_real("2.6"), values, _radius(start26, 7), 20)


def test_a_disc_outside_the_circle_is_detected(start26):
    """A circle between λ_6 and λ_7 but seven roots: λ_7's disc leaves it."""
    values = [m.lam.value for m in start26.modes[:7]]
    with pytest.raises(CheckFailed, match="reaches the circle"):
        certify_modes(read_real("2.6"), values, _radius(start26, 6), 20)

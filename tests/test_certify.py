"""Certified enclosures (Arb/Krawczyk) of the roots of K (3.25) and of (λ_c, S_c).

Expected values: roots from :func:`eigen.roots.find_roots` at a higher precision
(60 digits) must lie in the discs certified at 30 digits; the critical point from
:func:`eigen.critical.find_critical` at 80 digits must lie in the certified box.
"""

import mpmath
import pytest
from flint import acb, arb
from slump.eigen.certify import ARB, certify_critical, certify_root, certify_roots
from slump.eigen.continuation import track
from slump.eigen.critical import find_critical
from slump.eigen.errors import CheckFailed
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

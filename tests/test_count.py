"""The proven root count (winding number of E in Arb, eigen.count).

Expected values: the number of mpmath roots of (3.25) (slump.roots at 20 digits, which
are themselves checked against an argument-principle count in test_roots.py) inside
each circle; circles through no root at S_f* values outside the paper.  A circle through
a root must fail.
"""

import mpmath
import pytest
import slump
from slump.eigen.arb import ARB, exact_ball
from slump.eigen.count import count_zeros
from slump.eigen.errors import CheckFailed
from slump.eigen.inputs import read_real
from slump.symbolic import generated as gen


def _h(sf):
    value = read_real(sf)
    return lambda: gen.he(ARB, exact_ball(value))


@pytest.fixture(scope="module")
def ctx():
    c = mpmath.MPContext()
    c.dps = 30
    return c


@pytest.mark.parametrize("sf", ["1.3", "2.6", "25"])
def test_count_equals_the_number_of_mpmath_roots_inside(sf, ctx):
    """On circles halfway between consecutive real roots, the proven count equals the
    number of mpmath roots inside (exact integers)."""
    result = slump.roots(sf, 14, dps=20)
    values = [m.lam.value for m in result.modes]
    for k in (4, 9, 13):
        if any(abs(v) > values[k].real for v in values[:k]):  # circle must separate
            continue
        radius = ctx.mpf((values[k - 1].real + values[k].real) / 2)
        count = count_zeros(_h(sf), radius, ctx)
        assert count.proven
        assert count.count == sum(1 for v in values if abs(v) < radius) == k


def test_count_between_the_pair_and_lambda_3(ctx):
    """|λ| = 5 at S_f* = 2.6 holds exactly the pair (|λ_1| = 2.66, λ_3 = 11.65)."""
    assert count_zeros(_h("2.6"), ctx.mpf(5), ctx).count == 2


def test_circle_through_a_root_fails(ctx):
    """A circle through λ_3 (to 30 digits) has a zero of E (almost) on it: no count."""
    lam3 = slump.roots("2.6", 3, dps=30).modes[2].lam.value
    with pytest.raises(CheckFailed, match="on or very near the circle"):
        count_zeros(_h("2.6"), ctx.mpf(lam3), ctx)


def test_count_is_the_same_at_another_precision(ctx):
    """The count does not depend on the working precision of the caller's flint context
    (the count sets its own precision)."""
    from slump.eigen.arb import workprec

    with workprec(64):
        low = count_zeros(_h("5.3"), ctx.mpf(300), ctx)
    with workprec(1000):
        high = count_zeros(_h("5.3"), ctx.mpf(300), ctx)
    assert low.count == high.count and low.bits == high.bits


def test_proven_count_holds_the_first_n_roots():
    """The count of certified_roots at S_f* = 5.3 (not in the paper): a proven circle
    holding at least the first 5 roots and exactly as many mpmath roots as it counts."""
    from slump.eigen.certify import certified_roots

    count = certified_roots("5.3", 5, dps=20).count
    values = [m.lam.value for m in slump.roots("5.3", count.count + 3, dps=20).modes]
    assert count.proven and count.count >= 5
    assert sum(1 for v in values if abs(v) < count.radius) == count.count
    assert all(abs(v) < count.radius for v in values[:5])

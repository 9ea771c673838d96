"""λ_1, λ_2 resolved one by one near critical damping (eigen.roots, module step 4).

At S_f* = S_c ± 10^-k the pair is 2a·10^{-k/2} apart (a ≈ 3.96).  find_roots takes it
from the contour moments of E'/E about the pair at 2(dps + 10) digits; it is resolved
when |λ_1 - λ_2| > 10^-dps |λ_1| (k ≤ 2·dps + 1) and raises CheckFailed otherwise.

References, stated per test:

* the Puiseux pair of :func:`eigen.critical.find_critical` at 100 digits (an independent
  Newton solve of E = E_λ = 0 plus the local expansion in ε^{1/2}, terms a, b, c):
  truncation O(ε²), measured 5.2ε² for k ≥ 2 (at most 6ε²), so tolerance 10ε² plus the
  dps-40 error bound 1e-40·|λ|;
* a second run of find_roots at dps 60;
* the gap 2a·10^{-k/2} against 10^-dps·λ_c for the boundary of the resolvable range.
"""

import functools
from decimal import Decimal, getcontext

import mpmath
import pytest
from slump.eigen import find_roots
from slump.eigen.critical import find_critical, puiseux_pair
from slump.eigen.errors import CheckFailed
from slump.eigen.pair import build_pair

getcontext().prec = 80

#: S_f,crit* to 50 digits (eigen.critical.find_critical(50)); its own error (< 1e-50)
#: is far below every offset used here, and the references use the same S_f* strings.
SC = "1.4976005746149367145070329363497298679185933249754"
KS = (2, 6, 12, 20, 30)
GRID = [(k, s) for k in KS for s in (1, -1)]
IDS = [f"Sc{'+' if s > 0 else '-'}1e-{k}" for k, s in GRID]


def offset(k, sign):
    """S_c + sign·10^-k as an exact decimal string."""
    return str(Decimal(SC) + sign * Decimal(10) ** -k)


@functools.cache
def roots(sf, dps, n=3):
    return find_roots(sf, n, dps=dps)


@functools.cache
def critical():
    return find_critical(100)


def puiseux(sf):
    with mpmath.workdps(120):
        return puiseux_pair(critical(), mpmath.mpf(sf))


@pytest.mark.parametrize(("k", "sign"), GRID, ids=IDS)
def test_pair_against_puiseux(k, sign):
    """λ_1, λ_2 at dps 40 against the Puiseux pair of find_critical(100) (three terms,
    truncation O(ε²) ≈ 5.2ε²): tolerance 10ε² + 1e-40·|λ|.  At k = 30 the truncation
    (5e-60) is below the root errors, so there the reported error itself must bound the
    distance (the estimate is honest)."""
    rs, ref = roots(offset(k, sign), 40), puiseux(offset(k, sign))
    eps = mpmath.mpf(10) ** -k
    with mpmath.workdps(120):
        for r, p in zip(rs.roots[:2], ref):
            assert abs(r.value - p) <= 10 * eps**2 + mpmath.mpf("1e-40") * abs(p), r.n
            if k == 30:
                assert abs(r.value - p) <= r.error, r.n


@pytest.mark.parametrize(("k", "sign"), GRID, ids=IDS)
def test_pair_across_precision(k, sign):
    """λ_1, λ_2, λ_3 at dps 40 against dps 60: within the sum of the reported errors, and
    every dps-40 error estimate at most 1e-40·|λ| (the documented guarantee)."""
    lo, hi = roots(offset(k, sign), 40), roots(offset(k, sign), 60)
    with mpmath.workdps(80):
        for x, y in zip(lo.roots, hi.roots, strict=True):
            assert abs(x.value - y.value) <= x.error + y.error, x.n
            assert x.error <= mpmath.mpf("1e-40") * abs(x.value), x.n


@pytest.mark.parametrize(("k", "sign"), GRID, ids=IDS)
def test_pair_symmetry(k, sign):
    """Above S_c a conjugate pair, Im λ_1 > 0 and λ_2 = conj(λ_1) exactly; below, two real
    roots λ_1 < λ_2 < λ_3 (reference: the regime by the side of S_c, paper §3.2)."""
    l1, l2, l3 = (r.value for r in roots(offset(k, sign), 40).roots)
    with mpmath.workdps(80):
        if sign > 0:
            assert mpmath.im(l1) > 0 and l2 == mpmath.conj(l1)
        else:
            assert mpmath.im(l1) == 0 and mpmath.im(l2) == 0
            assert l1 < l2 < mpmath.re(l3)


def test_fewer_roots_same_pair():
    """n = 1 and n = 2 return the first one or two roots of the n = 3 run unchanged
    (reference: that run, S_c - 1e-12 at dps 40)."""
    full = roots(offset(12, -1), 40)
    for n in (1, 2):
        rs = roots(offset(12, -1), 40, n)
        assert [r.value for r in rs.roots] == [r.value for r in full.roots[:n]]


def test_exactly_critical_raises():
    """At S_f* = S_c from find_critical(100) (100 digits, so |λ_1 - λ_2| ≲ 2a·1e-50) the
    pair agrees to every requested precision used here (dps 5, 15, 40): find_roots raises
    CheckFailed naming the double root and the alternatives rather than return it twice;
    exclude_pair=True (the suggested confluent route) succeeds and starts at λ_3."""
    sc = critical().sf_crit
    for dps in (5, 15, 40):
        with pytest.raises(CheckFailed, match=f"agree to {dps} digits.*double root"
                                              ".*exclude_pair=True"):
            find_roots(sc, 3, dps=dps)
    rs = find_roots(sc, 3, dps=40, exclude_pair=True)
    assert rs.pair is not None and [r.n for r in rs.roots] == [3]


@pytest.mark.parametrize("sign", [1, -1])
def test_too_close_for_the_precision(sign):
    """The resolvable range ends where the gap 2a·10^{-k/2} drops below 10^-dps·λ_c, i.e.
    between k = 2·dps + 1 and 2·dps + 2: at dps 10, S_c ± 1e-21 (gap 2.5e-10 > 2.0e-10)
    is resolved and matches the Puiseux pair to 1e-10·|λ| (truncation 5e-42), while
    S_c ± 1e-22 (gap 7.9e-11) raises CheckFailed saying the roots agree to 10 digits;
    with dps 15 the same S_f* is resolved (more digits separate it)."""
    near, closer = offset(21, sign), offset(22, sign)
    rs = roots(near, 10)
    with mpmath.workdps(120):
        for r, p in zip(rs.roots[:2], puiseux(near)):
            assert abs(r.value - p) <= mpmath.mpf("1e-10") * abs(p)
    with pytest.raises(CheckFailed, match="agree to 10 digits.*raise dps"):
        find_roots(closer, 3, dps=10)
    rs = roots(closer, 15)
    with mpmath.workdps(120):
        for r, p in zip(rs.roots[:2], puiseux(closer)):
            assert abs(r.value - p) <= mpmath.mpf("1e-15") * abs(p)


def test_confluent_delta2_keeps_its_digits():
    """At S_f* = S_c rounded to 30 digits (1e-31 above it) δ² ≈ -4.2e-30 loses 29 digits
    to cancellation in the moments, and t_d* ≈ π/β ≈ 1.5e15 has 16 digits before the
    point.  build_pair raises its digits until both are paid for: δ² at dps 10 agrees
    with δ² at dps 30 (reference) within its own error bound, and that bound is below
    10^-(10 + 16) |δ²|, so β τ_d is good to the working digits.  (The first raise alone
    used to stop at 13 correct digits, which put t_d* 60 off.)"""
    sf = "1.49760057461493671450703293635"
    pairs = {}
    for dps in (10, 30):
        region = find_roots(sf, 3, dps=dps, exclude_pair=True).pair
        pairs[dps] = build_pair(region, sf, dps)
    low, ref = pairs[10], pairs[30]
    with mpmath.workdps(100):
        assert mpmath.mpf("-4.3e-30") < ref.delta2 < mpmath.mpf("-4.2e-30")
        assert abs(low.delta2 - ref.delta2) <= low.delta2_error + ref.delta2_error
        assert low.delta2_error <= mpmath.mpf("1e-26") * abs(low.delta2)
        assert low.digits >= 10 + 29 + 16

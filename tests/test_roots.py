"""Roots λ_n of the bypass root condition (3.25): precision, Table 1, completeness.

Sources: a second run at dps 60 (the "torture" check of STYLE.md), Table 1 of the paper
(values compared after rounding to the printed digits), an independent argument-principle
count written here, and the residual of the entire form E(λ).

Discrepancy with the paper (recorded, not a failure): for S_f* = 1.4 the paper prints
λ_3 = 33.16, but the root of (3.25) is λ_3 = 33.17112797…; ours is asserted.  Table 1
also prints Im λ_1 = 3.2546 for S_f* = 4.6 where the root is 3.25466583…, which rounds
to 3.2547 (the paper's digit looks truncated rather than rounded); ours is asserted and
the printed value is kept alongside.
"""

import math

import mpmath
import pytest
from slump.eigen import find_roots
from slump.eigen.errors import InputError
from slump.symbolic import generated as gen

SFS = ("1.4", "2.2", "3.0", "3.8", "4.6")
N = 6

#: Table 1, λ columns: (S_f*, n, "re"/"im", printed, ours-if-the-print-is-wrong).
TABLE1_LAMBDA = [
    ("1.4", 1, "re", "0.9497", None), ("1.4", 2, "re", "3.714", None),
    ("1.4", 3, "re", "33.16", "33.1711"),
    ("2.2", 1, "re", "1.0531", None), ("2.2", 1, "im", "2.2412", None),
    ("2.2", 3, "re", "14.50", None),
    ("3.0", 1, "re", "0.7565", None), ("3.0", 1, "im", "2.7199", None),
    ("3.0", 3, "re", "9.82", None),
    ("3.8", 1, "re", "0.6284", None), ("3.8", 1, "im", "3.0203", None),
    ("3.8", 3, "re", "7.57", None),
    ("4.6", 1, "re", "0.5597", None), ("4.6", 1, "im", "3.2546", "3.2547"),
    ("4.6", 3, "re", "6.21", None),
]


def rounded_as(value, printed):
    """``value`` rounded to as many decimals as the string ``printed`` shows."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return f"{float(value):.{decimals}f}"


@pytest.fixture(scope="module")
def roots30():
    """First N = 6 roots at dps 30 for each S_f* of Table 1."""
    return {sf: find_roots(sf, N, dps=30) for sf in SFS}


@pytest.fixture(scope="module")
def roots60():
    """The same roots at dps 60 (the reference for the precision checks)."""
    return {sf: find_roots(sf, N, dps=60) for sf in SFS}


def test_rounding_helper():
    """rounded_as on manufactured data (exact strings)."""
    assert rounded_as(mpmath.mpf("33.17112797"), "33.16") == "33.17"
    assert rounded_as(mpmath.mpf("-9.96e-6"), "-0.0000") == "-0.0000"
    assert rounded_as(mpmath.mpf("0.94973814"), "0.9497") == "0.9497"


@pytest.mark.parametrize("sf", SFS)
def test_two_precisions_agree(roots30, roots60, sf):
    """λ_n at dps 30 equals λ_n at dps 60 (reference: the dps-60 run); tolerance 1e-29
    relative, n = 1..6."""
    for a, b in zip(roots30[sf].roots, roots60[sf].roots, strict=True):
        assert abs(a.value - b.value) <= mpmath.mpf(10) ** -29 * abs(b.value), (sf, a.n)


def test_error_estimates_are_honest(roots30, roots60):
    """The reported error bounds the true error: |λ(dps30) − λ(dps60)| ≤ error(dps30)
    for every S_f* of Table 1 and n = 1..6 (reference: the dps-60 run; tolerance: the
    reported error itself, no slack).

    History: an earlier find_roots evaluated E with h = he(S_f*) rounded at dps + 10
    digits and estimated |E/E'| with that rounded h, so the propagated (∂λ/∂h)·δh was
    missing and the true error exceeded the estimate by up to 6.8× (S_f* = 2.2, n = 4).
    This test caught it; the current code computes h at higher precision and reports
    2|E/E'| (observed ratio true/estimate = 0.5 for all 30 roots)."""
    bad = []
    for sf in SFS:
        for a, b in zip(roots30[sf].roots, roots60[sf].roots, strict=True):
            with mpmath.workdps(70):
                diff = abs(a.value - b.value)
            if diff > a.error:
                bad.append((sf, a.n, mpmath.nstr(diff / a.error, 3)))
    assert not bad, bad


@pytest.mark.parametrize("sf", SFS)
def test_errors_within_requested_precision(roots30, roots60, sf):
    """Both the true error |λ(dps30) − λ(dps60)| and the reported error are below the
    requested 1e-30·|λ| (reference: dps-60 run; the "narrow ball" check of STYLE.md),
    and the reported error is within a factor 10 of the true one when the latter is
    above the 1e-41 rounding floor."""
    for a, b in zip(roots30[sf].roots, roots60[sf].roots, strict=True):
        with mpmath.workdps(70):
            diff = abs(a.value - b.value)
        assert diff <= mpmath.mpf(10) ** -30 * abs(b.value)
        assert a.error <= mpmath.mpf(10) ** -30 * abs(a.value)
        assert diff <= 10 * a.error, (sf, a.n, diff, a.error)


def test_precision_torture_dps15_to_100():
    """λ_1..λ_4 for S_f* = 3.0 at dps 15, 20, 40, 100 all agree with the dps-100 run to
    10^-(dps-1) relative (reference: dps-100 run)."""
    ref = find_roots("3.0", 4, dps=100).roots
    for dps in (15, 20, 40):
        for a, b in zip(find_roots("3.0", 4, dps=dps).roots, ref, strict=True):
            with mpmath.workdps(110):
                assert abs(a.value - b.value) <= mpmath.mpf(10) ** -(dps - 1) * abs(b.value)


@pytest.mark.parametrize("sf, n, part, printed, ours", TABLE1_LAMBDA,
                         ids=[f"{e[0]}-l{e[1]}{e[2]}" for e in TABLE1_LAMBDA])
def test_table1_lambda(roots30, sf, n, part, printed, ours):
    """Table 1 roots as printed in the paper, compared after rounding to the printed digits
    (tolerance: the printed last digit, exact string match).  Where the print is wrong
    (``ours`` given, see module docstring) our rounded value is asserted instead, and it
    must differ from the print (so a change that 'fixes' the mismatch is noticed)."""
    lam = roots30[sf].roots[n - 1].value
    value = mpmath.re(lam) if part == "re" else mpmath.im(lam)
    if ours is None:
        assert rounded_as(value, printed) == printed
    else:
        assert rounded_as(value, ours) == ours
        assert rounded_as(value, printed) != printed


def test_table1_lambda3_sf14_true_value(roots30):
    """S_f* = 1.4: λ_3 = 33.171127… (paper prints 33.16, a discrepancy of 0.011); the
    reference digits 33.17112797 come from the dps-60 run; tolerance 1e-8."""
    assert abs(roots30["1.4"].roots[2].value - mpmath.mpf("33.17112797")) < 1e-8


@pytest.mark.parametrize("sf", SFS)
def test_conjugate_pairs_adjacent_and_ordered(roots30, sf):
    """Roots are ordered by real part; a complex root α + iβ (β > 0) is immediately followed
    by α − iβ (README, "The `slump` command"); S_f* = 1.4 < S_f,crit ≈ 1.4976 has real λ_1 < λ_2 and
    the others a complex λ_{1,2} (paper §3.2); all n ≥ 3 are real.  Exact comparisons,
    conjugates to 1e-35 relative."""
    roots = [r.value for r in roots30[sf].roots]
    res = [mpmath.re(z) for z in roots]
    assert res == sorted(res)
    i = 0
    while i < len(roots):
        z = roots[i]
        if mpmath.im(z) != 0:
            assert mpmath.im(z) > 0
            with mpmath.workdps(50):
                assert abs(roots[i + 1] - mpmath.conj(z)) <= mpmath.mpf(10) ** -35 * abs(z)
            i += 2
        else:
            i += 1
    complex_first = mpmath.im(roots[0]) != 0
    assert complex_first == (sf != "1.4")
    assert all(mpmath.im(z) == 0 for z in roots[2:])
    assert all(r > 0 for r in res)


@pytest.mark.parametrize("sf", SFS)
def test_roots_distinct(roots30, sf):
    """No root is found twice: pairwise distances exceed 1e-3 (paper: all roots distinct)."""
    roots = [r.value for r in roots30[sf].roots]
    for i, a in enumerate(roots):
        for b in roots[i + 1:]:
            assert abs(a - b) > 1e-3


@pytest.mark.parametrize("sf", SFS)
def test_residual_tiny(roots30, sf):
    """|E(λ_n)| / (|λF_{2/3}| + |(16/5)h^{5/2}F_{8/3}|) < 1e-30 at each root, recomputed
    here at dps 50 (closed form: the root condition); the reported residual agrees."""
    rs = roots30[sf]
    with mpmath.workdps(50):
        for r in rs.roots:
            scale = abs(gen.E_inertia(mpmath.mp, r.value, rs.h)) + abs(
                gen.E_slope(mpmath.mp, r.value, rs.h))
            assert abs(gen.E(mpmath.mp, r.value, rs.h)) / scale < mpmath.mpf(10) ** -30
            assert r.residual < mpmath.mpf(10) ** -30


def _independent_count(h, centre, radius, m=2048):
    """(1/2πi)∮ E'/E dλ on the circle by the trapezoidal rule at dps 20, coded here."""
    total = mpmath.mpc(0)
    with mpmath.workdps(20):
        for j in range(m):
            z = centre + radius * mpmath.expjpi(mpmath.mpf(2 * j) / m)
            total += gen.dE(mpmath.mp, z, h) / gen.E(mpmath.mp, z, h) * (z - centre)
        return total / m


@pytest.mark.parametrize("sf", ["1.4", "3.0"])
def test_count_equals_roots_inside(roots30, sf):
    """The argument-principle count of the RootSet equals (a) an independent trapezoidal
    count coded here (must be within 1e-6 of the integer) and (b) the number of roots of a
    longer root list inside the same circle; the Rouché ratio is < 1 (completeness).
    Source: the argument principle; tolerance: exact integers."""
    rs = roots30[sf]
    count = _independent_count(rs.h, rs.centre, rs.radius)
    assert abs(mpmath.im(count)) < 1e-6
    assert abs(mpmath.re(count) - rs.count) < 1e-6
    longer = find_roots(sf, rs.count + 4, dps=20)
    inside = [r for r in longer.roots if abs(r.value - rs.centre) < rs.radius]
    assert len(inside) == rs.count
    assert rs.rouche_ratio < 1
    assert rs.count >= N


@pytest.mark.parametrize("sf", ["2.2", "4.6"])
def test_large_roots_near_bessel_zeros(roots30, sf):
    """For n > 3 the κ_n = (4/3)λ_n^{1/2}h^{3/4} approach the zeros j_{-1/3,k} of J_{-1/3}
    (paper §3.2, Capart 2023): |κ_n − nearest zero| < 0.2 for n = 5, 6 (source: paper
    statement; tolerance chosen from the O(1/κ³) convergence of the ratio of the two terms)."""
    rs = roots30[sf]
    h34 = rs.h ** mpmath.mpf(0.75)
    zeros = [mpmath.findroot(lambda k: mpmath.besselj(-mpmath.mpf(1) / 3, k),
                             (k0 - 0.5, k0 + 0.5), solver="anderson")
             for k0 in [math.pi * (m - 1 / 12 - 0.25) for m in range(1, 12)]]
    for r in rs.roots[4:]:
        kappa = 4 * mpmath.sqrt(mpmath.re(r.value)) * h34 / 3
        assert min(abs(kappa - z) for z in zeros) < 0.2, (sf, r.n, kappa)


@pytest.mark.parametrize("kwargs", [
    {"sf": float("nan"), "n": 3, "dps": 30},
    {"sf": float("inf"), "n": 3, "dps": 30},
    {"sf": "nan", "n": 3, "dps": 30},
    {"sf": 3 + 1j, "n": 3, "dps": 30},
    {"sf": mpmath.mpc(3, 1), "n": 3, "dps": 30},
    {"sf": "abc", "n": 3, "dps": 30},
    {"sf": "3.0", "n": 3, "dps": 3},
    {"sf": "3.0", "n": 0, "dps": 30},
    {"sf": "3.0", "n": 2.5, "dps": 30},
    {"sf": "3.0", "n": 3, "dps": 20.0},
], ids=["nan", "inf", "nan-str", "complex", "mpc", "abc", "dps3", "n0", "n-float", "dps-float"])
def test_bad_input_raises_input_error(kwargs):
    """Out-of-range arguments raise eigen.errors.InputError (README, "Bad input and exit
    codes"), quickly
    and before any root search."""
    with pytest.raises(InputError):
        find_roots(kwargs["sf"], kwargs["n"], dps=kwargs["dps"])

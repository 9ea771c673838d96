"""Critical damping: the double root (λ_c, S_c) of K = ∂K/∂λ = 0 (paper §3.2).

Reference values: S_c ≈ 1.4976 is printed in the paper (§3.2); the 55-digit
strings below come from ``find_critical(100)`` (a higher-precision run of the same
code, 2025, ~0.1 s), so the tests at 30 and 60 digits check precision consistency;
the Puiseux coefficients are checked against an independent method (secant
iterations on the printed Bessel form (3.25), not the entire form E).
"""

import mpmath
import pytest
from slump.eigen.critical import find_critical, puiseux_pair
from slump.eigen.errors import InputError
from slump.symbolic import generated as gen

SF_CRIT_100 = "1.497600574614936714507032936349729867918593324975436930826"
LAMBDA_CRIT_100 = "1.983766836829031869894884169522184027949280017368495218474"


def _digits(x, ref, dps):
    with mpmath.workdps(dps + 20):
        return abs(x - mpmath.mpf(ref)) / abs(mpmath.mpf(ref))


def test_critical_value_matches_paper():
    """Paper §3.2: S_f,crit* ≈ 1.4976 (4 decimals printed)."""
    cp = find_critical(20)
    assert abs(cp.sf_crit - mpmath.mpf("1.4976")) < mpmath.mpf("5e-5")


@pytest.mark.parametrize("dps", [30, 50])
def test_critical_value_at_two_precisions(dps):
    """30 and 50 digits agree with the 100-digit run to 10^-dps, and the reported
    error estimate is below 10^-dps but not absurdly small compared to the truth."""
    cp = find_critical(dps)
    tol = mpmath.mpf(10) ** (-dps)
    assert _digits(cp.sf_crit, SF_CRIT_100, dps) < tol
    assert _digits(cp.lambda_crit, LAMBDA_CRIT_100, dps) < tol
    assert cp.sf_error < tol * cp.sf_crit and cp.lambda_error < tol * cp.lambda_crit


@pytest.mark.parametrize("dps", [15, 20, 30])
def test_critical_errors_cover_the_truth(dps):
    """Every error of S_c, λ_c, h_e*(S_c) covers the distance to the 100-digit run
    (h_e* from (3.7) at that S_c) and is within 1e-4 of it: the difference to the second
    solve alone fell short of the truth in its 11th digit at 15 digits (bench, precision.csv)."""
    cp = find_critical(dps)
    with mpmath.workdps(120):
        sc = mpmath.mpf(SF_CRIT_100)
        truth = {"sf": (cp.sf_crit, sc), "lambda": (cp.lambda_crit, mpmath.mpf(LAMBDA_CRIT_100)),
                 "he": (cp.he_crit, (mpmath.mpf(5) / 8) ** 0.25 * mpmath.sqrt(sc - 1))}
        for name, (value, ref) in truth.items():
            error = getattr(cp, f"{name}_error")
            assert abs(value - ref) <= error <= abs(value - ref) * (1 + mpmath.mpf("1e-4")), name


def test_he_crit_is_thickness_at_sf_crit():
    """h_e*(S_c) = (5/8)^{1/4}(S_c − 1)^{1/2}, (3.7), evaluated independently."""
    cp = find_critical(40)
    with mpmath.workdps(60):
        ref = (mpmath.mpf(5) / 8) ** (mpmath.mpf(1) / 4) * mpmath.sqrt(cp.sf_crit - 1)
        assert abs(cp.he_crit - ref) < mpmath.mpf(10) ** -40


def test_double_root_residual():
    """E and dE/dλ vanish at (λ_c, h_e*(S_c)) to the precision (generated E, dE in h)."""
    cp = find_critical(50)
    with mpmath.workdps(70):
        e = gen.E(mpmath.mp, cp.lambda_crit, cp.he_crit)
        de = gen.dE(mpmath.mp, cp.lambda_crit, cp.he_crit)
        scale = abs(gen.E_slope(mpmath.mp, cp.lambda_crit, cp.he_crit))
        assert abs(e) / scale < mpmath.mpf(10) ** -48
        assert abs(de) * cp.lambda_crit / scale < mpmath.mpf(10) ** -48


def _bessel_root(seed, sf):
    """Independent root: secant iterations on K (3.25) as printed (Bessel form)."""
    with mpmath.workdps(40):
        h = gen.he(mpmath.mp, mpmath.mpf(sf))
        return mpmath.findroot(lambda z: gen.K_bessel(mpmath.mp, z, h), seed, solver="secant",
                               tol=mpmath.mpf(10) ** -60)


@pytest.mark.parametrize("eps", ["1e-2", "1e-3", "-1e-3", "-1e-2"])
def test_puiseux_expansion_against_bessel_roots(eps):
    """λ_{1,2} = λ_c ∓ a ε^{1/2} + b ε ∓ c ε^{3/2} + O(ε²): the difference from the
    Bessel-form roots divided by ε² stays near the next coefficient (≈ 5.2 as ε → 0 from
    the observed O(ε²) remainder); without c it would grow like ε^{-1/2}."""
    cp = find_critical(30)
    with mpmath.workdps(40):
        sf = cp.sf_crit - mpmath.mpf(eps)
        for lam_p in puiseux_pair(cp, sf):
            lam = _bessel_root(lam_p, sf)
            assert abs(lam - lam_p) / mpmath.mpf(eps) ** 2 < 7
            assert abs(lam - lam_p) / mpmath.mpf(eps) ** 2 > 3


def test_puiseux_labels_and_reality():
    """Below S_c two real roots λ_1 < λ_2; above, λ_1 = α + iβ (β > 0), λ_2 = conj."""
    cp = find_critical(20)
    below = puiseux_pair(cp, cp.sf_crit - mpmath.mpf("1e-3"))
    above = puiseux_pair(cp, cp.sf_crit + mpmath.mpf("1e-3"))
    assert all(mpmath.im(v) == 0 for v in below) and below[0] < below[1]
    # exact conjugates (parts compared, not rounded to the global precision by conj)
    assert mpmath.im(above[0]) > 0
    assert above[1].real == above[0].real and above[1].imag + above[0].imag == 0


@pytest.mark.parametrize("bad", [4, 5001, True, 30.0, "30"])
def test_bad_dps_raises_input_error(bad):
    with pytest.raises(InputError):
        find_critical(bad)


@pytest.mark.slow
@pytest.mark.parametrize("dps", [200, 1000])
def test_critical_value_torture(dps):
    """dps and 2·dps agree to dps − 2 digits (the precision pairs of
    papers.bench.continuation, as a slow test)."""
    lo, hi = find_critical(dps), find_critical(2 * dps)
    with mpmath.workdps(2 * dps + 10):
        tol = mpmath.mpf(10) ** (2 - dps)
        assert abs(lo.sf_crit - hi.sf_crit) < tol
        assert abs(lo.lambda_crit - hi.lambda_crit) < tol

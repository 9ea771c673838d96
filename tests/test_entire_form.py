"""The branch-free root function E(λ) equals the paper's K(λ) (3.25) off the branch cut.

Sources: the Bessel forms (3.24), (3.25), (3.28) as printed in the paper (generated from
``symbolic.bypass``), evaluated by mpmath's ``besselj`` — an evaluator independent of
the 0F1 series that the entire form uses.  Tolerances are stated per test.
"""

import random

import mpmath
import pytest
from slump.eigen import find_roots
from slump.symbolic import generated as gen

CTX = mpmath.mp
SFS = ("1.4", "2.2", "3.0", "3.8", "4.6")


def _random_lambda(rng):
    """Random complex λ with |arg λ| < 0.95π (off the negative real axis), |λ| up to 60."""
    r = mpmath.mpf(rng.uniform(0.05, 60))
    theta = mpmath.mpf(rng.uniform(-0.95, 0.95)) * mpmath.pi
    return mpmath.mpc(r * mpmath.cos(theta), r * mpmath.sin(theta))


@pytest.fixture(scope="module")
def rootsets():
    """The first 6 roots for each S_f* of Table 1 at dps 30 (about 0.5 s each)."""
    return {sf: find_roots(sf, 6, dps=30) for sf in SFS}


def test_entire_form_equals_bessel_form():
    """λ^{1/6}·K(λ) = c(h)·λ·E(λ) at 40 random complex λ off the negative real axis and
    random h ∈ [0.3, 1.6] (closed form: symbolic.bypass; K from (3.25) with besselj);
    tolerance 1e-40 relative to |λ^{1/6}K|, computed at dps 50."""
    rng = random.Random(31)
    with mpmath.workdps(50):
        for _ in range(40):
            lam = _random_lambda(rng)
            h = mpmath.mpf(rng.uniform(0.3, 1.6))
            lhs = lam ** (mpmath.mpf(1) / 6) * gen.K_bessel(CTX, lam, h)
            rhs = gen.K_factor(CTX, h) * lam * gen.E(CTX, lam, h)
            assert abs(lhs - rhs) <= mpmath.mpf(10) ** -40 * abs(lhs), (lam, h, lhs, rhs)


def test_entire_form_detects_wrong_factor():
    """The identity above is sharp: with c(h) replaced by c(h)·(1 + 1e-30) it fails
    (manufactured perturbation; tolerance as above)."""
    with mpmath.workdps(50):
        lam, h = mpmath.mpc(3, 2), mpmath.mpf("0.7")
        lhs = lam ** (mpmath.mpf(1) / 6) * gen.K_bessel(CTX, lam, h)
        rhs = gen.K_factor(CTX, h) * (1 + mpmath.mpf(10) ** -30) * lam * gen.E(CTX, lam, h)
        assert abs(lhs - rhs) > mpmath.mpf(10) ** -40 * abs(lhs)


def test_E_at_zero():
    """E(0) = −(16/5) h^{5/2}, nonzero, so the spurious zero λ = 0 of λ^{1/6}K is divided
    out exactly (closed form, symbolic.bypass docstring); tolerance 1e-45 relative, dps 50."""
    with mpmath.workdps(50):
        for h in (mpmath.mpf("0.3"), mpmath.mpf("0.77"), mpmath.mpf("1.5")):
            want = -mpmath.mpf(16) / 5 * h ** (mpmath.mpf(5) / 2)
            assert abs(gen.E(CTX, mpmath.mpf(0), h) - want) <= mpmath.mpf(10) ** -45 * abs(want)


def test_E_negative_on_negative_axis():
    """E(λ) < 0 for λ ≤ 0 (every 0F1 term is positive there; roots.py relies on it), at
    λ = 0, −0.5, …, −200 for h ∈ {0.4, 1.2} (closed-form argument; sign exact)."""
    for h in (mpmath.mpf("0.4"), mpmath.mpf("1.2")):
        for lam in (0, -0.5, -3, -20, -200):
            assert gen.E(CTX, mpmath.mpf(lam), h) < 0


def test_dE_equals_numerical_derivative():
    """dE/dλ from the generated code equals mpmath.diff of E (independent method: numerical
    differentiation at high precision) at random complex λ; tolerance 1e-30 relative, dps 40."""
    rng = random.Random(7)
    with mpmath.workdps(40):
        for _ in range(8):
            lam, h = _random_lambda(rng), mpmath.mpf(rng.uniform(0.3, 1.6))
            num = mpmath.diff(lambda z, h=h: gen.E(CTX, z, h), lam)
            got = gen.dE(CTX, lam, h)
            assert abs(num - got) <= mpmath.mpf(10) ** -30 * abs(got), (lam, h)


def test_f_mode_equals_bessel_form():
    """The entire-form eigenfunction equals (3.24) as printed (besselj) at random η ∈ (0, 1),
    complex λ off the cut, h ∈ [0.3, 1.6]; tolerance 1e-40 relative to max(|f|, 1e-10), dps 50."""
    rng = random.Random(11)
    with mpmath.workdps(50):
        for _ in range(30):
            lam, h = _random_lambda(rng), mpmath.mpf(rng.uniform(0.3, 1.6))
            eta = mpmath.mpf(rng.uniform(0.01, 0.99))
            a = gen.f_mode(CTX, eta, lam, h)
            b = gen.f_mode_bessel(CTX, eta, lam, h)
            assert abs(a - b) <= mpmath.mpf(10) ** -40 * max(abs(b), mpmath.mpf(10) ** -10)


def test_f_mode_boundary_values():
    """f(1) = 0 (3.20b) and f'(η) → 0 as η → 0 like η^{1/2} (3.20a), from the generated
    code at λ = 2 + 3i, h = 0.8 (closed form; tolerances 1e-45 and |f'(1e-8)| < 1e-3)."""
    lam, h = mpmath.mpc(2, 3), mpmath.mpf("0.8")
    with mpmath.workdps(50):
        assert abs(gen.f_mode(CTX, mpmath.mpf(1), lam, h)) < mpmath.mpf(10) ** -45
        assert abs(gen.df_mode(CTX, mpmath.mpf(10) ** -8, lam, h)) < mpmath.mpf(10) ** -3


@pytest.mark.parametrize("sf", SFS)
def test_cprime_ratio_forms_agree_at_roots(rootsets, sf):
    """At computed roots λ_n (n ≤ 6) the polynomial form h^{1/2} + λ²/(8h^{1/2}) of
    C'_n/C_n equals (3.28) as printed (besselj) and −f'(1;λ)/h (entire form).
    Source: (3.28) and the root condition; tolerance 1e-25 relative (roots are accurate
    to ≈1e-40, the forms differ by O(|λ − λ_n|) off a root), dps 40."""
    rs = rootsets[sf]
    with mpmath.workdps(40):
        for r in rs.roots:
            poly = gen.Cprime_ratio(CTX, r.value, rs.h)
            bess = gen.Cprime_ratio_bessel(CTX, r.value, rs.h)
            general = gen.Cprime_ratio_general(CTX, r.value, rs.h)
            tol = mpmath.mpf(10) ** -25 * abs(poly)
            assert abs(poly - bess) <= tol, (sf, r.n, poly, bess)
            assert abs(poly - general) <= tol, (sf, r.n, poly, general)


def test_cprime_ratio_poly_differs_off_root():
    """Off a root the polynomial form is *not* (3.28): at λ = 1 + i, h = 0.8 they differ
    by more than 1e-3 relative (shows the previous test can fail)."""
    lam, h = mpmath.mpc(1, 1), mpmath.mpf("0.8")
    poly = gen.Cprime_ratio(CTX, lam, h)
    assert abs(poly - gen.Cprime_ratio_bessel(CTX, lam, h)) > 1e-3 * abs(poly)


def test_slope_ratio_in_bessel_form():
    """E_slope/E_inertia = 8h J_{5/3}(κ)/(λ² J_{-1/3}(κ)) (symbolic.bypass) at 40 random
    complex λ of every argument (the ratio has no branch cut) and h ∈ [1e-3, 1.6]: the
    Bessel form (besselj) against the 0F1 form, tolerance 1e-35 relative at dps 45."""
    rng = random.Random(53)
    with mpmath.workdps(45):
        for _ in range(40):
            lam = mpmath.mpf(rng.uniform(0.05, 80)) * mpmath.expjpi(rng.uniform(-1, 1))
            h = mpmath.mpf(rng.uniform(1e-3, 1.6))
            ratio = gen.E_slope(CTX, lam, h) / gen.E_inertia(CTX, lam, h)
            assert abs(gen.slope_ratio_bessel(CTX, lam, h) - ratio) <= 1e-35 * abs(ratio)


@pytest.mark.parametrize("k", [250, 400])
def test_float64_slope_ratio_beyond_overflow(k):
    """The root finder's Rouché ratio in float64 (eigen.roots._Layout.ratio, from SciPy's
    exponentially scaled jve) on the midpoint circle k = 250 and 400 at S_f* = 2.2, where
    the 0F1 of E's terms overflow doubles (|aλ| ≈ 1.5e5, 4e5): at 64 points of the circle
    each value agrees with the mpmath 0F1 form at 30 digits to 1e-11 relative."""
    import numpy as np
    import scipy.special as sc
    from slump.eigen.float64 import FLOAT64
    from slump.eigen.roots import _Layout

    h = float(gen.he(CTX, mpmath.mpf("2.2")))
    layout = _Layout(h)
    radius = layout.midpoint(k)
    lam = layout.circle(radius, 64)
    kappa = gen.bessel_kappa(FLOAT64, lam, h)
    fast = gen.slope_ratio_of_values(FLOAT64, kappa, h, sc.jve(5 / 3, kappa),
                                     sc.jve(-1 / 3, kappa))
    with np.errstate(all="ignore"):  # doubles overflow here
        assert not np.all(np.isfinite(gen.E_slope(FLOAT64, lam, h)))
    with mpmath.workdps(30):
        for z, r in zip(lam, fast):
            z, hm = mpmath.mpc(z), mpmath.mpf(h)
            ratio = gen.E_slope(CTX, z, hm) / gen.E_inertia(CTX, z, hm)
            assert abs(complex(ratio) - r) <= 1e-11 * abs(ratio)
    assert layout.ratio(radius) < 0.5

"""Projection of the initial state (3.21) on the bypass modes: C_n, biorthogonality,
Table 1, convergence of the series, and the shape factors (3.35).

Sources: an independent quadrature (mpmath.quad) of the bilinear form
B((S,u),(T,v)) = −ST/(8h) + ∫_0^1 uv dη (derived in symbolic.bypass), the closed forms
ΣC_n = S(t_e) = 1 and Σ C_n f_n = u_0 (3.21), the Bagnold shape factors φ = 5/4, ψ = 5/2,
and Table 1 of the paper (after rounding to the printed digits).

Discrepancies with Table 1 (recorded; our values are asserted, the printed ones kept):

* S_f* = 1.4: C_1 = 1.0689428… (rounds to 1.0689; paper 1.0690).  C_1 + C_2 + C_3 =
  0.99999995 ours, 1.0001 printed.
* S_f* = 2.2: C_1 = 0.5003955 − 0.4359543i for λ_1 = α + iβ: Im rounds to −0.4360
  (paper 0.4359), and the paper's "±" pairs the + sign with λ_1 = α + iβ while the
  projection (checked by quadrature below) gives C_1 = conj(C_2) with Im C_1 < 0.
* S_f* = 3.0: C_3 = −0.0054811 (paper −0.0056).
* S_f* = 3.8: Re C_1 = 0.5095163 (rounds to 0.5095; paper 0.5096); C_3 = −0.0185290
  (paper −0.0187).
* S_f* = 4.6: C_3 = −0.0427870 (paper −0.0431).
"""

import mpmath
import pytest
from slump.eigen import find_roots
from slump.eigen.projection import project
from slump.series.model.bypass.shape import shape_factors, shape_rates
from slump.series.model.bypass.sums import Series
from slump.symbolic import generated as gen

CTX = mpmath.mp
SFS = ("1.4", "2.2", "3.0", "3.8", "4.6")

#: Table 1, C columns: (S_f*, n, part, printed, ours-if-the-print-is-wrong).
#: n = 1 is the mode of λ_1 = α + iβ (β > 0); Im C_1 is printed without its sign.
TABLE1_C = [
    ("1.4", 1, "re", "1.0690", "1.0689"), ("1.4", 2, "re", "-0.0689", None),
    ("1.4", 3, "re", "-0.0000", None),
    ("2.2", 1, "re", "0.5004", None), ("2.2", 1, "-im", "0.4359", "0.4360"),
    ("2.2", 3, "re", "-0.0008", None),
    ("3.0", 1, "re", "0.5028", None), ("3.0", 1, "-im", "0.9137", None),
    ("3.0", 3, "re", "-0.0056", "-0.0055"),
    ("3.8", 1, "re", "0.5096", "0.5095"), ("3.8", 1, "-im", "1.3494", None),
    ("3.8", 3, "re", "-0.0187", "-0.0185"),
    ("4.6", 1, "re", "0.5221", None), ("4.6", 1, "-im", "1.7721", None),
    ("4.6", 3, "re", "-0.0431", "-0.0428"),
]

#: C_3 to 5 significant digits from the dps-30 projection (the values of this module's
#: docstring and of docs/reproduction.md §3).
TRUE_C3 = {"3.0": "-0.0054811", "3.8": "-0.018529", "4.6": "-0.042787"}


def rounded_as(value, printed):
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return f"{float(value):.{decimals}f}"


@pytest.fixture(scope="module")
def modes30():
    """First 6 projected modes at dps 30 for each S_f* of Table 1."""
    return {sf: project(find_roots(sf, 6, dps=30)) for sf in SFS}


@pytest.fixture(scope="module")
def modes32():
    """First 32 projected modes at dps 20 for S_f* = 3.0 (convergence studies)."""
    return project(find_roots("3.0", 32, dps=20))


def _truncate(modes, n):
    return type(modes)(**{k: (v[:n] if isinstance(v, tuple) else v)
                          for k, v in modes.__dict__.items()})


def _f(modes, n):
    lam, h = modes.lam[n], modes.h
    return lambda eta: gen.f_mode(CTX, eta, lam, h)


def _bilinear(h, S, u, T, v):
    """B((S,u),(T,v)) = −ST/(8h) + ∫_0^1 u v dη by tanh-sinh quadrature."""
    return -S * T / (8 * h) + mpmath.quad(lambda eta: u(eta) * v(eta), [0, 1])


@pytest.mark.parametrize("sf", SFS)
def test_closed_form_C_equals_quadrature(modes30, sf):
    """C_n = B((1,u_0), φ_n)/B(φ_n, φ_n) with both integrals by mpmath.quad (independent
    of the Green's-identity closed forms), n = 1..5; and B(φ_n, φ_n) = Modes.norm.
    Tolerance 1e-25 relative at dps 30 (quadrature converges to ≈1e-30)."""
    m = modes30[sf]
    with mpmath.workdps(30):
        h = m.h
        u0 = lambda eta: gen.u0(CTX, eta, h)  # noqa: E731
        for n in range(5):
            fn = _f(m, n)
            num = _bilinear(h, 1, u0, 1, fn)
            den = _bilinear(h, 1, fn, 1, fn)
            assert abs(num / den - m.C[n]) <= mpmath.mpf(10) ** -25 * abs(m.C[n]), (sf, n)
            assert abs(den - m.norm[n]) <= mpmath.mpf(10) ** -25 * abs(den), (sf, n)
            want_num = gen.projection_numerator(CTX, m.lam[n], h)
            assert abs(num - want_num) <= mpmath.mpf(10) ** -25 * abs(want_num)


@pytest.mark.parametrize("sf", ["1.4", "3.0", "4.6"])
def test_biorthogonality_by_quadrature(modes30, sf):
    """B(φ_m, φ_n) = 0 for m ≠ n ≤ 5 by quadrature (derived in symbolic.bypass:
    L is symmetric for B); tolerance 1e-25 relative to √|B_m B_n| at dps 30.  The
    usual Hermitian form is *not* diagonal: for the conjugate pair it equals
    B(φ_1, φ_1) ≠ 0 (shown for contrast in the underdamped cases, > 1e-3·|B_1|)."""
    m = modes30[sf]
    with mpmath.workdps(30):
        h = m.h
        for a in range(5):
            for b in range(a + 1, 5):
                B = _bilinear(h, 1, _f(m, a), 1, _f(m, b))
                scale = mpmath.sqrt(abs(m.norm[a] * m.norm[b]))
                assert abs(B) <= mpmath.mpf(10) ** -25 * scale, (sf, a, b, B)
        if sf != "1.4":
            # Hermitian form of φ_1 and φ_2 = conj(φ_1) equals B(φ_1, φ_1) ≠ 0
            fa, fb = _f(m, 0), _f(m, 1)
            herm = -1 / (8 * h) + mpmath.quad(lambda e: fa(e) * mpmath.conj(fb(e)), [0, 1])
            assert abs(herm) > mpmath.mpf(10) ** -3 * abs(m.norm[0])


@pytest.mark.parametrize("sf, n, part, printed, ours", TABLE1_C,
                         ids=[f"{e[0]}-C{e[1]}{e[2]}" for e in TABLE1_C])
def test_table1_C(modes30, sf, n, part, printed, ours):
    """Table 1 coefficients after rounding to the printed digits (exact string match).
    Where the print is wrong (``ours`` given; see module docstring) our rounded value is
    asserted and must differ from the print."""
    c = modes30[sf].C[n - 1]
    value = {"re": mpmath.re(c), "im": mpmath.im(c), "-im": -mpmath.im(c)}[part]
    if ours is None:
        assert rounded_as(value, printed) == printed
    else:
        assert rounded_as(value, ours) == ours
        assert rounded_as(value, printed) != printed


@pytest.mark.parametrize("sf", sorted(TRUE_C3))
def test_true_C3(modes30, sf):
    """C_3 for S_f* = 3.0, 3.8, 4.6 equals our dps-30 reference digits (paper prints
    −0.0056, −0.0187, −0.0431); tolerance 1e-7 absolute (5 significant digits)."""
    c3 = modes30[sf].C[2]
    assert mpmath.im(c3) == 0
    assert abs(mpmath.re(c3) - mpmath.mpf(TRUE_C3[sf])) < 1e-7


@pytest.mark.parametrize("sf", ["2.2", "3.0", "3.8", "4.6"])
def test_conjugate_coefficients(modes30, sf):
    """For λ_{1,2} = α ± iβ the coefficients are conjugate, C_2 = conj(C_1), with Im C_1 < 0
    for λ_1 = α + iβ (source: S* real, so the expansion of a real state has conjugate
    weights; tolerance 1e-28 relative at dps 30); C_n real for real λ_n."""
    m = modes30[sf]
    with mpmath.workdps(40):
        assert abs(m.C[1] - mpmath.conj(m.C[0])) <= mpmath.mpf(10) ** -28 * abs(m.C[0])
    assert mpmath.im(m.C[0]) < 0 < mpmath.im(m.lam[0])
    assert all(mpmath.im(c) == 0 for c in m.C[2:])


def test_sum_C_converges_algebraically(modes32):
    """Σ_{n≤N} C_n → 1 = S*(t_e*) (3.21a).  The observed order: least-squares slope of
    log|1 − Σ_{n≤N} C_n| against log N for N = 8..32 lies in [−8.5, −6.5] (theory:
    C_n ~ λ_n^{-4} ~ n^{-8}, tail ~ N^{-7}); and |1 − Σ_{n≤32} C_n| < 1e-11.
    Observed for S_f* = 3.0: 3.9e-8 (N=8), 2.0e-10 (16), 1.3e-12 (32), slope ≈ −7.4."""
    xs, ys = [], []
    with mpmath.workdps(20):
        for N in range(8, 33):
            defect = abs(1 - sum(modes32.C[:N]))
            xs.append(mpmath.log(N))
            ys.append(mpmath.log(defect))
        xbar, ybar = sum(xs) / len(xs), sum(ys) / len(ys)
        slope = sum((x - xbar) * (y - ybar) for x, y in zip(xs, ys, strict=True)) / sum(
            (x - xbar) ** 2 for x in xs)
        assert -8.5 <= slope <= -6.5, slope
        assert abs(1 - sum(modes32.C)) < 1e-11


def test_sum_C_f_converges_to_u0(modes32):
    """Σ_{n≤N} C_n f_n(η) → u_0(η) = (2/3)h^{3/2}(1 − η^{3/2}) (3.21b) in max norm on a
    201-point grid.  Observed order: log2 of successive error ratios for N = 8, 16, 32 is
    in [3.5, 5.5] (observed ≈ 4.4, 4.2: the error sits in the boundary layer at η → 1),
    and the error at N = 32 is < 1e-7 (observed 5.7e-8)."""
    h = modes32.h
    grid = [mpmath.mpf(i) / 200 for i in range(201)]
    errors = []
    with mpmath.workdps(20):
        for N in (8, 16, 32):
            s = Series(_truncate(modes32, N))
            errors.append(max(abs(s.profile(e, 0) - gen.u0(CTX, e, h)) for e in grid))
        orders = [mpmath.log(errors[i] / errors[i + 1], 2) for i in range(2)]
    assert all(3.5 <= p <= 5.5 for p in orders), (errors, orders)
    assert errors[-1] < 1e-7


def test_shape_factors_of_bagnold_profile(modes32):
    """At τ = 0 the series is the Bagnold profile u_0, whose shape factors are φ = 5/4 and
    ψ = 5/2 in closed form; series.model.bypass.shape on 8, 16, 32 modes converges to them with
    errors
    decreasing by ≥ 8× per doubling and below 1e-8 (φ) and 1e-10 (ψ) at N = 32
    (observed 3.0e-9 and 3.2e-12)."""
    errs = []
    with mpmath.workdps(20):
        for N in (8, 16, 32):
            m = _truncate(modes32, N)
            sh = shape_factors(Series(m), 0)
            errs.append((abs(sh.phi - mpmath.mpf(5) / 4), abs(sh.psi - mpmath.mpf(5) / 2)))
    for (p0, s0), (p1, s1) in zip(errs, errs[1:], strict=False):
        assert p1 * 8 < p0 and s1 * 8 < s0
    assert errs[-1][0] < 1e-8 and errs[-1][1] < 1e-10


@pytest.mark.parametrize("tau", ["0.3", "0.52"])
def test_shape_factors_equal_quadrature(modes30, tau):
    """φ, ψ from series.model.bypass.shape (closed-form Gram entries) equal quadrature of (3.35) on
    the
    profile u = Re Σ c_n f_n, c_n = C_n e^{-λ_n τ} (6 modes, S_f* = 3.0):
    φ = ∫u² dη/ū², ψ = ∫η^{1/2}u_η² dη/ū², ū = ∫u dη.  Independent method: mpmath.quad
    of the profile and of Σ c_n f_n'; tolerance 1e-22 relative at dps 30."""
    m = modes30["3.0"]
    with mpmath.workdps(30):
        h, t = m.h, mpmath.mpf(tau)
        amps = Series(m).amplitudes(t)

        def u(eta):
            return mpmath.re(sum(c * gen.f_mode(CTX, eta, lam, h)
                                 for c, lam in zip(amps, m.lam, strict=True)))

        def du(eta):
            return mpmath.re(sum(c * gen.df_mode(CTX, eta, lam, h)
                                 for c, lam in zip(amps, m.lam, strict=True)))

        ub = mpmath.quad(u, [0, 1])
        phi = mpmath.quad(lambda e: u(e) ** 2, [0, 1]) / ub**2
        psi = mpmath.quad(lambda e: mpmath.sqrt(e) * du(e) ** 2, [0, 1]) / ub**2
        sh = shape_factors(Series(m), t)
        assert abs(sh.phi - phi) <= mpmath.mpf(10) ** -22 * phi, (sh.phi, phi)
        assert abs(sh.psi - psi) <= mpmath.mpf(10) ** -22 * psi, (sh.psi, psi)
        # the mean velocity is the discharge series over h (3.26)
        assert abs(ub * h - Series(m).value("q", t)) <= mpmath.mpf(10) ** -22 * abs(ub * h)


def test_shape_rates_equal_the_derivative(modes30):
    """dφ/dτ, dψ/dτ of series.shape_rates (the chain rule of symbolic.bypass on the sums
    differentiated term by term) equal mpmath.diff of series.shape_factors (an independent
    numerical derivative, extrapolated at raised precision) on the same 6-mode series of
    S_f* = 3.0 at τ = 0.3; tolerance 1e-25 relative at dps 30 (observed 3e-30)."""
    series = Series(modes30["3.0"])
    with mpmath.workdps(30):
        t = mpmath.mpf("0.3")
        rates = shape_rates(series, t)
        for k in ("phi", "psi"):
            numerical = mpmath.diff(lambda x, k=k: getattr(shape_factors(series, x), k), t)
            got = getattr(rates, k)
            assert abs(got - numerical) <= mpmath.mpf(10) ** -25 * abs(numerical), (k, got)

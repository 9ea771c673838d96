"""Accuracy as the input (``rtol``; docs/method.md, "Accuracy"): achieved error at or below
the requested rtol.

Independent reference: an :class:`series.model.avalanche.Avalanche` at 40 digits (mpmath
path, extrapolation integrator; its own estimates are below 1e-37), and for the roots
:func:`eigen.find_roots` at 40 digits.  The closed-form projection is checked against
mpmath.quad of the bilinear form B((S,u),(T,v)) = −ST/(8h) + ∫uv dη
(:func:`papers.bench.baseline.quadrature_C`).  Runtime: about 15 s (the reference
avalanche takes 7 s); the ``slow`` test repeats the grid for the other Table 2 rows.
"""

import mpmath
import pytest
from slump.eigen import find_roots
from slump.eigen.accuracy import FLOAT64_RTOL
from slump.eigen.projection import project
from slump.papers.bench.baseline import quadrature_C
from slump.papers.bench.common import context
from slump.series.model.avalanche import Avalanche, solve

SF = "3.0"
REF_DPS = 40
QUANTITIES = ("td", "Sd", "qd", "phi", "psi", "ta", "Sa")
RTOLS = (1e-4, 1e-8, 1e-11, 1e-14, 1e-20)
TABLE2_SF = ("2.2", "3.0", "3.8", "4.6")


def _reference(sf):
    av = Avalanche(sf, dps=REF_DPS)
    return {k: getattr(av, k) for k in QUANTITIES}


@pytest.fixture(scope="module")
def reference():
    return _reference(SF)


def _relative(value, ref):
    with mpmath.workdps(REF_DPS + 10):
        return abs(mpmath.mpmathify(value) - ref.value) / abs(ref.value)


def _check_grid(sf, ref, rtol):
    av = solve(sf, rtol)
    assert av.backend == ("float64" if rtol >= FLOAT64_RTOL else "mpmath"), (rtol, av.backend)
    achieved = {k: _relative(getattr(av, k).value, ref[k]) for k in QUANTITIES}
    worst = max(achieved, key=achieved.get)
    assert achieved[worst] <= rtol, (sf, rtol, worst, mpmath.nstr(achieved[worst], 3))
    estimates = av.errors()
    assert all(estimates[k] <= rtol for k in QUANTITIES), (rtol, estimates)


@pytest.mark.parametrize("rtol", RTOLS)
def test_solve_meets_rtol(reference, rtol):
    """solve(3.0, rtol): every Table 2 quantity within rtol of the 40-digit run, the path
    float64 for rtol ≥ 1e-12 and mpmath below, and the reported estimates ≤ rtol."""
    _check_grid(SF, reference, rtol)


def test_float64_path_at_its_limit(reference):
    """rtol = FLOAT64_RTOL (1e-12) is documented as a float64 target."""
    av = solve(SF, FLOAT64_RTOL)
    assert av.backend == "float64"


@pytest.fixture(scope="module")
def fast_avalanche():
    av = Avalanche(SF, rtol=1e-11)
    av.errors()
    return av


@pytest.mark.parametrize("quantity", QUANTITIES)
def test_float64_avalanche_within_its_estimates(reference, fast_avalanche, quantity):
    """Fast path and mpmath path agree to the fast path's error estimate, per quantity."""
    assert fast_avalanche.backend == "float64"
    est = getattr(fast_avalanche, quantity)
    with mpmath.workdps(REF_DPS):
        diff = abs(mpmath.mpmathify(est.value) - reference[quantity].value)
    assert diff <= est.error, (quantity, mpmath.nstr(diff, 3), est.error)


@pytest.fixture(scope="module")
def rootsets():
    return find_roots(SF, 8, path="float64"), find_roots(SF, 8, dps=REF_DPS)


def test_float64_roots_within_their_estimates(rootsets):
    fast, ref = rootsets
    for a, b in zip(fast.roots, ref.roots, strict=True):
        with mpmath.workdps(REF_DPS):
            diff = abs(mpmath.mpmathify(a.value) - b.value)
        assert diff <= a.error, (a.n, mpmath.nstr(diff, 3), a.error)
        assert a.error <= 1e-9 * abs(a.value)


def test_float64_coefficients_within_their_estimates(rootsets):
    fast, ref = (project(rs) for rs in rootsets)
    for n, (C, Ce, Cr) in enumerate(zip(fast.C, fast.C_error, ref.C, strict=True), 1):
        with mpmath.workdps(REF_DPS):
            diff = abs(mpmath.mpmathify(C) - Cr)
        assert diff <= Ce, (n, mpmath.nstr(diff, 3), Ce)
    for n, (P, Pe, Pr) in enumerate(zip(fast.Cprime, fast.Cprime_error, ref.Cprime,
                                        strict=True), 1):
        with mpmath.workdps(REF_DPS):
            diff = abs(mpmath.mpmathify(P) - Pr)
        assert diff <= Pe, (n, mpmath.nstr(diff, 3), Pe)


@pytest.mark.parametrize("n", [1, 3, 5])
def test_closed_form_projection_equals_quadrature(n):
    """C_n (closed form at a root) = B((1,u_0), φ_n)/B(φ_n, φ_n) by mpmath.quad, 30 digits;
    tolerance 1e-25 relative (tanh-sinh converges to about 1e-30 here)."""
    modes = project(find_roots(SF, 5, dps=30))
    ctx = context(30)
    quad = quadrature_C(ctx, ctx.mpmathify(modes.lam[n - 1]), ctx.mpmathify(modes.h))
    assert abs(quad - modes.C[n - 1]) <= ctx.mpf(10) ** -25 * abs(quad), (n, quad)


@pytest.mark.slow
@pytest.mark.parametrize("sf", [s for s in TABLE2_SF if s != SF])
def test_solve_meets_rtol_other_rows(sf):
    """The rtol grid for the other Table 2 rows above critical damping (about 40 s)."""
    ref = _reference(sf)
    for rtol in RTOLS:
        _check_grid(sf, ref, rtol)


def test_relative_errors_of_values_below_the_doubles():
    """Just above S_c (S_c + 1e-6, S_c to 60 digits) S_a* ≈ -7.4e-685 lies far below the
    doubles' range: av.errors() still gives its relative error, error/|value| formed in
    mpmath (it was 0.0, so solve() could accept S_a* on a relative error it never saw)."""
    from slump.papers.bench.honesty import near_critical

    av = Avalanche(near_critical(), dps=15)
    sa = av.Sa
    assert abs(sa.value) < mpmath.mpf("1e-600")
    expected = sa.error / abs(sa.value)
    assert expected > 0
    assert abs(av.errors()["Sa"] / expected - 1) <= 1e-12, (av.errors()["Sa"], expected)

"""The spectral solver of the full problem (series.direct.spectral_*): its parts against closed
forms, its bypass stage against the eigen-series, its convergence, its error bars.

Where the expected values come from:
- collocation and quadrature: polynomials in ζ, whose images are known in closed form;
- Radau IIA: the order conditions Σ b_i c_i^{k-1} = 1/k (k ≤ 2s - 1), and Hairer's RADAU5
  constants (the real eigenvalue 3.6378342527444957 of A^{-1} for s = 3);
- bypass: the eigen-series of §3.2 (slump.avalanche at 20 or 30 digits; its errors below
  1e-28) is an independent exact solution of the same problem;
- arrest: the BDF2 solver from rest (independent method), and higher resolutions of itself.
"""

import math

import numpy as np
import pytest
from slump.eigen.accuracy import private_context
from slump.eigen.errors import CheckFailed, InputError
from slump.series.direct.arith import Doubles, Multi
from slump.series.direct.chebyshev import collocation
from slump.series.direct.radau import radau_tableau
from slump.series.direct.spectral_ladder import ladder_of, solve_ladder, spectral_milestones
from slump.series.direct.spectral_model import DETRAINMENT, LayerModel
from slump.series.direct.spectral_run import SpectralControls, SpectralResolution, solve_spectral
from slump.series.model.avalanche import Avalanche

COARSE = SpectralResolution(32, 1e-11)


# --- collocation ------------------------------------------------------------------------
def test_collocation_is_exact_on_polynomials():
    """w = (1 - ζ) ζ² (w(1) = 0): ∂_η(η^{1/2}∂_η w) = (9/4) ζ w'' + (3/2) w' and
    ζ w' - w at the nodes, ∂_ζ w(1) = -1 and ∫_0^1 w dη = ∫ (ζ² - ζ³) dη = 1/4 - 2/11
    (η = ζ^{2/3}: ∫ ζ^k dη = 1/(1 + 3k/2)), all to rounding."""
    c = collocation(12, 30)
    z = np.array([float(v) for v in c.zeta[:-1]])
    w = (1 - z) * z**2
    lap = np.array(c.lap, float) @ w
    exact_lap = 2.25 * z * (2 - 6 * z) + 1.5 * (2 * z - 3 * z**2)
    # the second-derivative rows near the base carry ~n^4 ε of rounding (n = 12: 2e-12)
    assert np.max(np.abs(lap - exact_lap)) < 2e-12
    adv = np.array(c.adv, float) @ w
    assert np.max(np.abs(adv - (z * (2 * z - 3 * z**2) - w))) < 1e-14
    assert abs(np.array(c.base, float) @ w + 1) < 1e-13
    integral = float(sum(wj * v for wj, v in zip(c.weights, w, strict=True)))
    assert abs(integral - (1 / 4 - 1 / (1 + 4.5))) < 1e-15


def test_bad_node_count_is_input_error():
    with pytest.raises(InputError):
        collocation(2, 30)


# --- Radau IIA ---------------------------------------------------------------------------
@pytest.mark.parametrize("stages", [3, 5, 7])
def test_radau_order_conditions(stages):
    """b = last row of A (stiffly accurate): Σ b_i c_i^{k-1} = 1/k for k ≤ 2s - 1, and the
    embedded weights give order s: γ δ_{k1} + Σ b̂_i c_i^{k-1} = 1/k for k ≤ s."""
    tab = radau_tableau(stages, 40)
    ctx = private_context(40)
    ainv = ctx.matrix([list(r) for r in tab.ainv])
    A = ainv**-1
    c = [sum(A[i, j] for j in range(stages)) for i in range(stages)]
    assert abs(c[-1] - 1) < 1e-35
    b = [A[stages - 1, j] for j in range(stages)]
    for k in range(1, 2 * stages):
        assert abs(sum(bi * ci ** (k - 1) for bi, ci in zip(b, c, strict=True)) - ctx.mpf(1) / k) \
            < 1e-30
    # b̂ - b = e A, so b̂ = b + e A
    e = [ctx.mpf(v) for v in tab.e_exact]
    bhat = [b[j] + sum(e[i] * A[i, j] for i in range(stages)) for j in range(stages)]
    for k in range(1, stages + 1):
        lhs = (tab.gamma if k == 1 else 0) + sum(bi * ci ** (k - 1) for bi, ci in zip(bhat, c,
                                                                                   strict=True))
        assert abs(lhs - ctx.mpf(1) / k) < 1e-12


def test_radau5_constants():
    """s = 3 is Hairer's RADAU5: real eigenvalue of A^{-1} 3.6378342527444957."""
    tab = radau_tableau(3, 40)
    real = [lam for lam, _ in tab.blocks if isinstance(lam, float)]
    assert abs(real[0] - 3.6378342527444957) < 1e-14


# --- the arithmetics agree ---------------------------------------------------------------
def test_mpfr_residual_matches_mpmath():
    """F(x) of the collocated problem in MPFR (30 digits) against the same formula evaluated
    in mpmath at 40 digits, at the Bagnold state with a nonzero basal speed."""
    c = collocation(10, 45)
    ctx = private_context(40)
    arith = Multi(30)
    with arith.active():
        model = LayerModel(c, arith.number(ctx.mpf(3)), arith)
        x = model.bagnold_state(ctx.mpf("1.25"), ctx.mpf("0.68"))
        x[model.P] = arith.number(ctx.mpf("-0.3"))
        F = [arith.export(v) for v in model.rhs(x, DETRAINMENT)]
    n, hs = 10, ctx.mpf(2) ** ctx.mpf(0.75)
    w = [ctx.mpf(2) / 3 * (1 - z) for z in c.zeta[:n]]
    H = ctx.mpf("1.25") ** 1.5
    for i in range(n):
        lap = ctx.fsum(c.lap[i][j] * w[j] for j in range(n))
        adv = ctx.fsum(c.adv[i][j] * w[j] for j in range(n))
        assert abs(F[i] - (1 + lap - ctx.mpf("0.3") * adv) / hs) < 1e-27
    integral = ctx.fsum(c.weights[j] * w[j] for j in range(n))
    assert abs(F[n] - (-8 * H ** (ctx.mpf(8) / 3) * integral / hs)) < 1e-27
    assert abs(F[n + 2] - H / hs) < 1e-28


# --- the bypass stage against the eigen-series ---------------------------------------------
@pytest.fixture(scope="module")
def sf3():
    av = Avalanche(3, dps=20)
    te, td = float(av.te.value), float(av.td.value)
    times = [te + f * (td - te) for f in FRACTIONS]
    return av, times, solve_spectral(3, COARSE, times)


FRACTIONS = (1e-3, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.999)


def test_bypass_matches_eigen_series(sf3):
    """S*, q* during bypass within 1e-13 of the eigen-series (target; measured ≤ 1.2e-14),
    γ_b within 1e-12 from a tenth of the stage on (right after t_e* the boundary layer of the
    switch is thinner than 32 nodes resolve: 4e-11 at 5e-4 after t_e*)."""
    av, times, run = sf3
    assert len(run.samples) == len(times)
    for s, f in zip(run.samples, FRACTIONS, strict=True):
        exact = av.state_at(s.t)
        assert s.stage == "bypass"
        assert abs(s.values.S - float(exact.S.value)) <= 1e-13, s.t
        assert abs(s.values.q - float(exact.q.value)) <= 1e-13, s.t
        assert f < 0.1 or abs(s.values.gamma_b - float(exact.gamma_b.value)) <= 1e-12, s.t
        assert abs(s.values.h - float(av.he.value)) <= 1e-15


def test_switch_matches_eigen_series(sf3):
    """t_d* (first zero of γ), S_d*, q_d* within 1e-13 of the eigen-series' ones."""
    av, _, run = sf3
    for name in ("td", "Sd", "qd"):
        assert abs(getattr(run, name) - float(getattr(av, name).value)) <= 1e-13, name


def test_multiple_precision_bypass_matches_eigen_series():
    """At 25 digits (MPFR), 24 nodes, tol 1e-12: t_d*, S_d* within 1e-18 of the 30-digit
    series (measured 9e-20 at this tolerance)."""
    av = Avalanche(3, dps=30)
    run = solve_spectral(3, SpectralResolution(24, 1e-12), controls=SpectralControls(dps=25))
    assert abs(run.td - av.td.value) < 1e-18
    assert abs(run.Sd - av.Sd.value) < 1e-18


# --- convergence ---------------------------------------------------------------------------
def test_spectral_convergence_in_nodes():
    """t_a* at n = 8, 12, 16 against n = 40 (tol 1e-12): the differences fall at least 100x
    per 4 nodes (measured 1.7e-9, 5.6e-14, 6e-17 at 30 digits) until the doubles' rounding."""
    ta = {n: solve_spectral(3, SpectralResolution(n, 1e-12)).arrest.t for n in (8, 12, 16, 40)}
    d = [abs(ta[n] - ta[40]) for n in (8, 12, 16)]
    assert d[0] > 1e-11 and d[1] < d[0] / 100 and d[2] < max(d[1] / 100, 1e-14)


def test_convergence_in_time_tolerance():
    """t_a* at tol = 1e-5, 1e-7 against 1e-12 (n = 24): the error falls like tol^p with
    1.2 ≤ p ≤ 2.5 (measured p ≈ 1.5; the estimate is of order s, the method of 2s - 1)."""
    ta = {tol: solve_spectral(3, SpectralResolution(24, tol)).arrest.t
          for tol in (1e-5, 1e-7, 1e-12)}
    e5, e7 = abs(ta[1e-5] - ta[1e-12]), abs(ta[1e-7] - ta[1e-12])
    p = math.log10(e5 / e7) / 2
    assert 1.2 <= p <= 2.5, (e5, e7)


# --- error bars and targets ----------------------------------------------------------------
@pytest.mark.parametrize("sf", ["3.0", pytest.param("2.2", marks=pytest.mark.slow),
                                pytest.param("4.6", marks=pytest.mark.slow),
                                pytest.param("10", marks=pytest.mark.slow)])
def test_double_precision_targets(sf):
    """Relative bars of t_a*, S_a* ≤ 1e-13 (target); a second run at 8 more nodes and a
    tenth of the tolerance lies within 2x the bars."""
    lad = ladder_of()
    m = spectral_milestones(solve_ladder(sf, lad))
    finer = solve_spectral(sf, SpectralResolution(lad.finest.nodes + 8, lad.finest.tol / 10))
    for name, value in (("ta", finer.arrest.t), ("Sa", finer.arrest.S)):
        est = getattr(m, name)
        assert est.error <= 1e-13 * abs(est.value), (name, est)
        assert abs(value - est.value) <= 2 * est.error, (name, est, value)


def test_arrest_within_bdf2_bars():
    """The spectral t_a*, S_a* at S_f* = 3 lie within the BDF2 ladder's Richardson bars
    (docs/direct.md: t_a* = 1.393358 ± ~1e-6 from four levels n = 20..160)."""
    from slump.series.direct.solver import Resolution
    from slump.series.direct.summary import ladder, milestones, solve_levels

    bdf2 = milestones(solve_levels(3.0, ladder(Resolution(20, 0.04), 3)))
    run = solve_spectral(3, COARSE)
    assert abs(run.arrest.t - bdf2.ta.value) <= bdf2.ta.error
    assert abs(run.arrest.S - bdf2.Sa.value) <= bdf2.Sa.error


def test_arrest_does_not_depend_on_where_the_run_stops():
    """Allowed to stop from H/H_s = 1e-4 on, or only below 1e-13, the run goes on until the
    extrapolated arrest has converged: t_a*, S_a* agree within their tail estimates plus 4
    ulps."""
    runs = [solve_spectral(3, COARSE, controls=SpectralControls(stop_ratio=r))
            for r in (1e-4, 1e-13)]
    assert runs[1].arrest.stop <= 1e-13
    for name, err in (("t", "t_error"), ("S", "S_error")):
        a, b = (getattr(r.arrest, name) for r in runs)
        assert abs(a - b) <= sum(getattr(r.arrest, err) for r in runs) + 4 * Doubles.eps * abs(a)
    assert all(r.arrest.t_error <= 4 * Doubles.eps * r.arrest.t for r in runs)


def test_overdamped_runs_to_t_max_without_switch():
    run = solve_spectral("1.4", SpectralResolution(16, 1e-8),
                         controls=SpectralControls(t_max=5.0))
    assert run.td is None and run.arrest is None and "t_max" in run.message


def test_bad_resolution_is_input_error():
    for res in (SpectralResolution(2, 1e-8), SpectralResolution(16, 1.0),
                SpectralResolution(16, 1e-8, 4)):
        with pytest.raises(InputError):
            solve_spectral(3, res)


def test_no_avalanche_is_input_error():
    with pytest.raises(InputError):
        solve_spectral("0.9", COARSE)


def test_step_budget_raises_check_failed():
    with pytest.raises(CheckFailed):
        solve_spectral(3, COARSE, controls=SpectralControls(max_steps=5))


@pytest.mark.slow
def test_multiple_precision_targets():
    """--dps 25 at S_f* = 2.2, 3.0, 4.6, 10: relative bars of t_a*, S_a* ≤ 1e-18 (target;
    measured ~1e-21), within 2x their bars of a run at 8 more nodes and tol/10."""
    for sf in ("2.2", "3.0", "4.6", "10"):
        lad = ladder_of(dps=25)
        controls = SpectralControls(dps=25)
        m = spectral_milestones(solve_ladder(sf, lad, controls=controls))
        finer = solve_spectral(sf, SpectralResolution(lad.finest.nodes + 8, lad.finest.tol / 10),
                               controls=controls)
        for name, value in (("ta", finer.arrest.t), ("Sa", finer.arrest.S)):
            est = getattr(m, name)
            assert est.error <= 1e-18 * abs(est.value), (sf, name, est)
            assert abs(value - est.value) <= 2 * est.error, (sf, name, est, value)


def test_mpfr_precision_is_private_to_the_run_and_its_thread():
    """Runs at 20 and 30 digits in two threads equal the serial runs exactly, and gmpy2's
    context of the calling thread is as it was (MPFR precision is set per thread, for the
    run only)."""
    import threading

    import gmpy2

    before = gmpy2.get_context().precision
    res = SpectralResolution(12, 1e-6)

    def run(dps):
        return solve_spectral(3, res, controls=SpectralControls(dps=dps)).arrest.t

    serial = {dps: run(dps) for dps in (20, 30)}
    found = {}
    threads = [threading.Thread(target=lambda d=d: found.__setitem__(d, run(d))) for d in serial]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert found == serial
    assert gmpy2.get_context().precision == before

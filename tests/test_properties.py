"""Property tests (hypothesis, fixed seed profile) of the avalanche solution.

Every property is drawn over S_f* in [1.05, 1.49] ∪ [1.51, 8] (away from the slow
extremes: critical damping, weak and brittle slopes have their own grid in
test_hard_cases.py) with ``derandomize=True`` so CI sees the same examples every run.
Solutions are cached per (S_f*, dps), so properties drawing the same S_f* share work.
Each test states its reference and tolerance.
"""

import functools

import mpmath
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from slump.eigen import find_roots
from slump.eigen.projection import project
from slump.series.model.avalanche import Avalanche
from slump.symbolic import generated as gen

#: fixed seed, no example database, no shrinking (a failing S_f* is reported as drawn:
#: shrinking re-solves avalanches for minutes).
PROFILE = dict(derandomize=True, deadline=None, database=None,
               phases=[Phase.explicit, Phase.generate],
               suppress_health_check=[HealthCheck.too_slow])


def slopes():
    """S_f* as a 6-digit decimal string in [1.05, 1.49] ∪ [1.51, 8]."""
    low = st.integers(105_000, 149_000).map(lambda i: f"{i / 100_000:.5f}")
    high = st.integers(151_000, 800_000).map(lambda i: f"{i / 100_000:.5f}")
    return st.one_of(low, high)


def underdamped():
    return st.integers(151_000, 800_000).map(lambda i: f"{i / 100_000:.5f}")


@functools.lru_cache(maxsize=64)
def avalanche(sf, dps=15):
    return Avalanche(sf, dps=dps)


@settings(max_examples=4, **PROFILE)
@given(sf=slopes(), t=st.sampled_from(["0.3", "1", "1.5", "2.5"]))
def test_continuity_in_sf(sf, t):
    """S*, q*, h*(t) at S_f* and S_f* + 1e-9 (dps 15): reference the value at S_f*;
    tolerance 1e-6·max(1, |v|) (the derivatives in S_f* are O(10) away from S_c, so the
    change is ≲ 1e-8; a jump at a stage switch or a branch change would exceed it)."""
    with mpmath.workdps(30):
        sf2 = mpmath.nstr(mpmath.mpf(sf) + mpmath.mpf("1e-9"), 20)
    a, b = avalanche(sf).state_at(t), avalanche(sf2).state_at(t)
    for f in ("S", "q", "h"):
        x, y = getattr(a, f).value, getattr(b, f).value
        assert abs(x - y) <= 1e-6 * max(1, abs(x)), (f, a.stage, b.stage)


@settings(max_examples=3, **PROFILE)
@given(sf=slopes())
def test_coefficients_sum_to_one(sf):
    """Σ_{n≤24} C_n = S*(τ = 0) = S_e* = 1 (the initial state (3.21)): |Σ C_n - 1| within
    the series' own error (tail bound from the |C_n| ~ λ_n^-4 decay plus coefficient
    errors), and that error below 1e-5 (so the bound is not vacuous)."""
    av = avalanche(sf)
    with mpmath.workdps(25):
        s = av.bypass.evaluators.series_of(24)
        est = s.estimate("S", mpmath.mpf(0))
        assert abs(est.value - 1) <= est.error
        assert est.error <= 1e-5


def bypass_energy(series, tau):
    """½h∫_0^1 u² dη + S²/16 with ∫u² by quadrature of the series' profile."""
    h = series.modes.h
    S = series.value("S", tau)
    ku = mpmath.quad(lambda eta: series.profile(eta, tau) ** 2, [0, 1])
    return h * ku / 2 + S**2 / 16


@settings(max_examples=4, **PROFILE)
@given(sf=slopes())
def test_energy_decreases_bypass(sf):
    """Bypass energy E(τ) = ½h∫u²dη + S*²/16 (profile quadrature, dps 15) at τ = 0.2, 0.5,
    0.9 × min(1, τ_d): strictly decreasing, E(τ_{i+1}) < E(τ_i)(1 - 1e-6) (reference:
    dissipation only); the quadrature also matches the Gram identity ∫u² = S²/(8h) +
    Σ c_n²B_n (Series.diagonal) to 1e-9 relative.  Series with tails < 1e-12 at τ_1."""
    av = avalanche(sf)
    span = 1 if av.td is None else min(1, av.td.value - av.te.value)
    with mpmath.workdps(20):
        taus = [span * mpmath.mpf(x) for x in ("0.2", "0.5", "0.9")]
        s = av.bypass.evaluators.series(taus[0], mpmath.mpf("1e-12"))
        energies = [bypass_energy(s, tau) for tau in taus]
        for e0, e1 in zip(energies, energies[1:]):
            assert e1 < e0 * (1 - mpmath.mpf("1e-6"))
        h, tau = s.modes.h, taus[1]
        S = s.value("S", tau)
        gram = h * (S**2 / (8 * h) + s.diagonal(tau, 0)) / 2 + S**2 / 16
        assert abs(gram - energies[1]) <= 1e-9 * energies[1]


@settings(max_examples=3, **PROFILE)
@given(sf=underdamped())
def test_energy_decreases_detrainment(sf):
    """Detrainment energy S*²/16 + ½hφū² (symbolic.generated.detr_energy) along
    state_at at 6 times in (t_d*, t_a*): non-increasing to 1e-10 relative (the
    trajectory's error), and far below its t_d* value near arrest."""
    av = avalanche(sf)
    td, ta, phi = av.td.value, av.ta.value, av.phi.value
    with mpmath.workdps(20):
        times = [td + (ta - td) * mpmath.mpf(f) for f in ("0.01", "0.2", "0.4", "0.6",
                                                          "0.8", "0.99")]
    energies = []
    for t in times:
        state = av.state_at(t)
        assert state.stage == "detrainment"
        h, q = state.h.value, state.q.value
        energies.append(gen.detr_energy(mpmath.mp, state.S.value, h, q / h, phi))
    for e0, e1 in zip(energies, energies[1:]):
        assert e1 <= e0 * (1 + mpmath.mpf("1e-10"))
    assert energies[-1] < energies[0]


@settings(max_examples=6, **PROFILE)
@given(sf=slopes())
def test_timeline_order_and_arrest_slope(sf):
    """Underdamped: t_e* < t_d* < t_a* < ∞ and S_a* ≤ 0 (the arrest overshoots the
    static slope); overdamped: no t_d*, t_a* = ∞, S_a* = 0.  Regime by S_f* vs S_c."""
    av = avalanche(sf)
    if float(sf) > 1.4976005746:
        assert av.regime == "underdamped"
        assert 0 < av.te.value < av.td.value < av.ta.value < mpmath.inf
        assert av.Sa.value <= 0 and av.Sd.value < 0
    else:
        assert av.regime == "overdamped"
        assert av.td is None and av.ta.value == mpmath.inf and av.Sa.value == 0


@settings(max_examples=6, **PROFILE)
@given(sf=slopes())
def test_conjugate_symmetry(sf):
    """find_roots(sf, 12, dps 15): the roots are closed under conjugation (each complex
    root followed by its exact conjugate), and C_n, C'_n of conjugate roots are conjugate
    within the sum of their reported errors."""
    rs = find_roots(sf, 12, dps=15)
    m = project(rs)
    with mpmath.workdps(40):
        i = 0
        while i < m.N:
            lam = m.lam[i]
            if mpmath.im(lam) == 0:
                i += 1
                continue
            assert mpmath.im(lam) > 0 and i + 1 < m.N and m.lam[i + 1] == mpmath.conj(lam)
            for v, e in (("C", "C_error"), ("Cprime", "Cprime_error")):
                a, b = getattr(m, v)[i], getattr(m, v)[i + 1]
                err = getattr(m, e)[i] + getattr(m, e)[i + 1]
                assert abs(a - mpmath.conj(b)) <= err, v
            i += 2


@settings(max_examples=2, **PROFILE)
@given(sf=st.integers(151_000, 300_000).map(lambda i: f"{i / 100_000:.5f}"))
def test_agreement_across_precisions(sf):
    """S_f* in [1.51, 3] (dps 25 arrest costs ~6 s at S_f* = 8): t_d*, t_a*, S_a*, φ at
    dps 15 against dps 25: within the sum of the reported
    errors, and the dps-15 errors below 1e-11 relative."""
    lo, hi = avalanche(sf, 15), avalanche(sf, 25)
    for q in ("td", "ta", "Sa", "phi"):
        x, y = getattr(lo, q), getattr(hi, q)
        assert abs(x.value - y.value) <= x.error + y.error, q
        assert x.error <= 1e-11 * abs(x.value), q

"""The Laplace-domain bypass stage (series.model.bypass.transform) against independent references.

References: closed-form inverse transforms (Talbot rule itself), the modal series
(3.22)-(3.27) where it converges (an independent method: residues instead of a
contour), the Gram sums of the modal shape factors, the initial state (3.21) with
S*' = -8q*, and the boundary-layer asymptotics of τ_d at large S_f* (derived in the
README's numerical-stability section).
"""

import functools

import mpmath
import pytest
from slump.eigen.errors import CheckFailed
from slump.series.model.avalanche import Avalanche
from slump.series.model.bypass import modal as modal_module
from slump.series.model.bypass import onset as onset_module
from slump.series.model.bypass.transform import Transform, talbot_nodes
from slump.symbolic import generated as gen


def talbot(F, tau, M):
    """The bare fixed Talbot sum of F at τ with M nodes."""
    nodes, weights = talbot_nodes(tau, M, M + 10)
    with mpmath.workdps(M + 10):
        return mpmath.re(mpmath.fsum(c * F(s) for s, c in zip(nodes, weights)))


@pytest.mark.parametrize("M", [20, 40])
def test_talbot_rule_reaches_its_design_accuracy(M):
    """1/(p+1) ↔ e^{-τ} and p^{-3/2} ↔ 2(τ/π)^{1/2} (a branch point at p = 0, like the
    boundary layer of γ*): about 0.6M digits (Abate & Valkó 2004); tolerance 10^{-0.5M}."""
    tau = mpmath.mpf("0.7")
    tol = mpmath.mpf(10) ** (-M // 2)
    with mpmath.workdps(M + 10):
        assert abs(talbot(lambda p: 1 / (p + 1), tau, M) - mpmath.exp(-tau)) < tol
        assert abs(talbot(lambda p: p ** mpmath.mpf(-1.5), tau, M)
                   - 2 * mpmath.sqrt(tau / mpmath.pi)) < tol


@functools.cache
def avalanche(sf, dps=25):
    return Avalanche(sf, dps=dps)


def modal(sf, tau, wp=40):
    """The modal series at τ converged to 1e-35 (tails included in its error)."""
    av = avalanche(sf)
    with mpmath.workdps(wp):
        return av.bypass.evaluators.series(mpmath.mpf(tau), mpmath.mpf(10) ** -35)


SC31 = "1.4976005746149367145070329363497"  # S_c to 31 digits
CASES = [(3, "0.3"), (3, "1.0"), (1.4, "0.8"), (10, "0.05"), (SC31, "1.5")]


@pytest.mark.parametrize("sf,tau", CASES)
@pytest.mark.parametrize("kind", ["S", "q", "gamma"])
def test_transform_matches_modal_series(sf, tau, kind):
    """Talbot inversion (25 digits) vs the modal series (residues, 1e-35); overdamped,
    underdamped and S_f* = S_c to 31 digits (double pole: the series is in confluent
    form there).  Tolerance 1e-22 relative to max(|y|, |y(0)|)."""
    s = modal(sf, tau)
    with mpmath.workdps(40):
        tr = Transform(s.h, 25)
        t = mpmath.mpf(tau)
        scale = max(abs(s.value(kind, t)), abs(getattr(gen, f"initial_{kind}")(mpmath.mp, s.h)))
        for derivative in (0, 1):
            got = tr.estimate(kind, t, derivative)
            ref = s.estimate(kind, t, derivative)
            assert abs(got.value - ref.value) <= 1e-22 * scale
            assert got.error <= 1e-22 * scale  # and its own estimate says so


@pytest.mark.parametrize("sf,tau", [(3, "0.5"), (100, "0.04")])
def test_quadratic_sums_are_linear_at_twice_the_time(sf, tau):
    """D1(τ) = W(2τ) and D2(τ) = -W'(2τ) (B-self-adjointness of e^{Lτ}) vs the Gram sums
    Σ C_n² B_n λ_n^p e^{-2λ_n τ} of the modal series; tolerance 1e-22 relative."""
    s = modal(sf, tau)
    with mpmath.workdps(40):
        t = mpmath.mpf(tau)
        S, ub, D1, D2 = Transform(s.h, 25).sums(t)
        for got, power in ((D1, 0), (D2, 1)):
            ref = s.diagonal(t, power)
            assert abs(got.value - ref) <= 1e-22 * abs(ref)
        assert abs(S.value - s.value("S", t)) <= 1e-22
        assert abs(ub.value - s.value("q", t) / s.h) <= 1e-22 * abs(ub.value)


def test_profile_matches_modal_series():
    """u*(η, τ) at S_f* = 3 vs (3.23) with converged modes, η = 0, 0.5, 0.9; 1e-22."""
    s = modal(3, "0.4")
    with mpmath.workdps(40):
        tr = Transform(s.h, 25)
        for eta in ("0", "0.5", "0.9"):
            e, t = mpmath.mpf(eta), mpmath.mpf("0.4")
            assert abs(tr.profile(e, t) - s.profile(e, t)) <= 1e-22


def test_short_time_limit_is_the_initial_state():
    """At τ = 1e-7 (S_f* = 1e4, where the series would need ~10^5 modes): S* = 1 - 8q_e*τ
    + O(τ^{5/2}) since S*' = -8q* and q*'(0) = 0, and γ* = h_e*^{1/2} + O(τ^{3/2});
    tolerances 1e-12 and 1e-6 · h_e*^{1/2} bound the remainders."""
    with mpmath.workdps(30):
        h = gen.he(mpmath.mp, mpmath.mpf(10) ** 4)
        tr, tau = Transform(h, 20), mpmath.mpf("1e-7")
        qe = gen.initial_q(mpmath.mp, h)
        assert abs(tr.value("S", tau) - (1 - 8 * qe * tau)) < 1e-12
        assert abs(tr.value("gamma", tau) - mpmath.sqrt(h)) < 1e-6 * mpmath.sqrt(h)


def test_slope_bound_holds_and_scales_like_sqrt_T():
    """The Bromwich bound B(T) ≥ max |γ*'| on [0, T] (checked at Talbot samples of γ*'),
    and B(T) ∝ T^{1/2} (γ*' ~ τ^{1/2}): observed exponent 0.5 ± 0.1 over T = 1e-5 ... 1e-4."""
    with mpmath.workdps(30):
        h = gen.he(mpmath.mp, mpmath.mpf(10) ** 4)
        tr = Transform(h, 15)
        T1, T2 = mpmath.mpf("1e-5"), mpmath.mpf("1e-4")
        b1, b2 = tr.slope_bound(T1), tr.slope_bound(T2)
        assert abs(mpmath.log(b2 / b1) / mpmath.log(T2 / T1) - 0.5) < 0.1
        for frac in ("0.1", "0.5", "1"):
            assert abs(tr.value("gamma", T2 * mpmath.mpf(frac), derivative=1)) <= b2


def test_bad_arguments_are_refused():
    """τ ≤ 0 raises CheckFailed (no transform at τ = 0); derivative 2 is not offered."""
    tr = Transform(mpmath.mpf(2), 15)
    with pytest.raises(CheckFailed, match="τ > 0"):
        tr.estimate("S", mpmath.mpf(0))
    with pytest.raises(ValueError, match="derivative"):
        tr.estimate("S", mpmath.mpf(1), derivative=2)


def test_onset_by_transform_equals_onset_by_series(monkeypatch):
    """S_f* = 10 with the modal series limited to 8 modes, so the scan, refinement and
    sampling at t_d* go through the Laplace inversion: t_d*, S_d*, q_d*, φ, ψ agree with
    the default (series, 32 modes) run within the sum of both error estimates."""
    names = ("td", "Sd", "qd", "phi", "psi")
    reference = Avalanche(10, dps=20)
    expected = {name: getattr(reference, name) for name in names}  # evaluated before the patch
    assert reference.onset.modes_used is not None
    monkeypatch.setattr(modal_module, "MODES_MAX_MPMATH", 8)
    forced = Avalanche(10, dps=20)
    assert forced.onset.modes_used is None and "laplace-inversion" in forced.ran
    for name in names:
        a, b = getattr(forced, name), expected[name]
        assert abs(a.value - b.value) <= a.error + b.error, name
        assert a.error <= 1e-18 * abs(a.value), name


def test_initial_segment_is_certified_and_short():
    """τ_1 from the Bromwich bound at S_f* = 1e4: γ*(0) - B(τ_1)τ_1 ≥ γ*(0)/2 (the
    certificate itself) and τ_1 lies before the zero τ_d ≈ 2.97e-3."""
    with mpmath.workdps(20):
        h = gen.he(mpmath.mp, mpmath.mpf(10) ** 4)
        tr = Transform(h, 20)
        tau1 = onset_module.initial_segment(tr, mpmath.mpf("1e-3"))
        assert tr.slope_bound(tau1) * tau1 < mpmath.sqrt(h) / 2
        assert 1e-4 < tau1 <= 1e-3

"""Named grid of the hard cases of docs/stability.md, each against an independent reference.

(a) through critical damping S_f* = S_c, S_c ± 10^-k; (b) weak avalanches
S_f* = 1 + 10^-k; (c) brittle slopes S_f* = 10, 100, 10^4; (d) high modes n = 200;
(e) arrest accuracy; (f) bad input.  Every test states its reference and its
tolerance in its docstring.  The expensive solutions are cached per module
(:func:`avalanche`), so each (S_f*, dps) is solved once.

References used:

* a second run of the same quantity at higher precision (dps + 20);
* the critical point and its Puiseux expansion (:func:`eigen.critical.find_critical`,
  an independent Newton solve of E = E_λ = 0);
* the Jordan-chain limit at S_c: the pair's contour moments m_0, m_1 at S_f* = S_c,
  which give the constant of t_d* - t_e* ~ π/(a√ε) + K, K = m_0/m_1 of γ*, and the
  limit shape (φ, ψ) and t_a* - t_d* (the profile (m_0 - m_1 T) at T = K, where the
  pair part of γ* vanishes, integrated to arrest; the detrainment equations are
  homogeneous of degree 1 in (S*, ū*), so the amplitude e^{-cτ_d} drops out);
* the modal (non-confluent) pair sum at S_c ± η, computed at 40 digits;
* closed forms at 60 digits, the small-h expansion of λ_1 and McMahon's expansion of
  the zeros of J_{-1/3}.
"""

import functools
import subprocess
import sys
from decimal import Decimal, getcontext

import mpmath
import pytest
from slump.eigen import find_roots
from slump.eigen.accuracy import Accuracy
from slump.eigen.critical import find_critical, puiseux_pair
from slump.eigen.errors import InputError
from slump.eigen.estimate import Estimate as Ball
from slump.eigen.float64 import FLOAT64
from slump.eigen.projection import project
from slump.eigen.validate import N_MAX
from slump.series.model.avalanche import Avalanche
from slump.series.model.bypass.shape import shape_factors
from slump.series.model.bypass.sums import Series, pair_numerator
from slump.series.model.detrainment.arrest import DetrainmentStart, integrate

getcontext().prec = 80

#: S_f,crit* to 50 digits (eigen.critical.find_critical(50)).
SC = "1.4976005746149367145070329363497298679185933249754"
#: limits as S_f* ↓ S_c, measured at S_c + 1e-30, dps 40 (docs/stability.md, "Through
#: critical damping"); checked below
#: against the Jordan-chain reference computed in this module.
TA_MINUS_TD_LIMIT = "0.0810052727848795334"
PHI_LIMIT = "1.580475009284652788"
PSI_LIMIT = "3.756162949057656317"


def offset(k, sign):
    """S_c + sign·10^-k as an exact decimal string (no binary rounding)."""
    if sign == 0:
        return SC
    return str(Decimal(SC) + sign * Decimal(10) ** -k)


@functools.cache
def avalanche(sf, dps):
    return Avalanche(sf, dps=dps)


@functools.cache
def critical(dps=40):
    return find_critical(dps)


def rel(a, b):
    with mpmath.workdps(60):
        return abs(a - b) / abs(b)


# ---------------------------------------------------------------------------------
# (a) through critical damping
# ---------------------------------------------------------------------------------
NEAR = [(k, s) for k in (4, 8, 12) for s in (1, -1)] + [(0, 0)]
NEAR_IDS = [f"Sc{'+' if s > 0 else '-'}1e-{k}" if s else "Sc" for k, s in NEAR]


@pytest.mark.parametrize(("k", "sign"), NEAR, ids=NEAR_IDS)
def test_critical_regime_and_pair_vs_puiseux(k, sign):
    """Regime by the side of S_c (S_f* ≤ S_c overdamped), the confluent branch ran, and
    the pair's midpoint c and δ² = ((λ_1 - λ_2)/2)² against the Puiseux expansion of
    find_critical(40) (terms a, b, c): truncation O(ε²) in c and O(ε³) in δ², so
    tolerance 100 ε² (c), 100 a² ε³ (δ²) plus 1e-26 absolute (the pair is built at 30
    digits)."""
    av = avalanche(offset(k, sign), 20)
    assert av.confluent and "confluent-pair" in av.ran
    assert av.regime == ("underdamped" if sign > 0 else "overdamped")
    pair = av.bypass.evaluators.series_of(8).pair
    cp = critical()
    with mpmath.workdps(50):
        eps = mpmath.mpf(offset(k, sign)) - cp.sf_crit
        l1, l2 = puiseux_pair(cp, mpmath.mpf(offset(k, sign)))
        centre, delta2 = mpmath.re((l1 + l2) / 2), mpmath.re(((l1 - l2) / 2) ** 2)
        a = cp.puiseux[0]
        assert abs(pair.centre - centre) <= 100 * eps**2 + mpmath.mpf("1e-26")
        assert abs(pair.delta2 - delta2) <= 100 * a**2 * abs(eps) ** 3 + mpmath.mpf("1e-26")
        if sign:
            assert mpmath.sign(pair.delta2) == -sign  # δ² < 0 ⇔ complex pair


BYPASS_TAUS = ("0.5", "2", "5")


@pytest.mark.parametrize(("k", "sign"), NEAR, ids=NEAR_IDS)
def test_critical_no_digits_lost(k, sign):
    """S*, q*, γ* at τ = t* - t_e* = 0.5, 2, 5: the dps-20 run against the same run at
    dps 40.  Tolerance: relative 1e-18 (no digit of the 20 lost to the C_1,2 ~ ε^{-1/2}
    cancellation) and within the sum of the two reported errors plus the working-precision
    floor 1e-29·|v| (the dps-20 run works at 30 digits; its bypass-state errors do not
    count the rounding of t_e*, measured up to 8× short at the 1e-30 level)."""
    lo, hi = avalanche(offset(k, sign), 20), avalanche(offset(k, sign), 40)
    assert lo.confluent and hi.confluent
    for tau in BYPASS_TAUS:
        with mpmath.workdps(60):
            t = hi.te.value + mpmath.mpf(tau)
        a, b = lo.state_at(t), hi.state_at(t)
        assert a.stage == b.stage == "bypass"
        for f in ("S", "q", "gamma_b"):
            x, y = getattr(a, f), getattr(b, f)
            assert rel(x.value, y.value) <= 1e-18, (f, tau)
            assert abs(x.value - y.value) <= x.error + y.error + 1e-29 * abs(y.value), (f, tau)


@pytest.mark.parametrize("t", ["2", "5"])
def test_critical_continuity_in_sf(t):
    """S*, q*, γ*(t) at S_c - 1e-12, S_c, S_c + 1e-12 (dps 20).  Reference: the value at
    S_c; tolerance relative 1e-10 for the first difference (the derivative in S_f* is
    O(1)) and 1e-17 for the second difference (the confluent form is analytic in S_f*
    through S_c, so the three points lie on a line to O(ε²) = 1e-24)."""
    runs = [avalanche(offset(12, s), 20) for s in (-1, 0, 1)]
    assert all(av.confluent for av in runs)
    assert [av.regime for av in runs] == ["overdamped", "overdamped", "underdamped"]
    states = [av.state_at(t) for av in runs]
    assert {s.stage for s in states} == {"bypass"}
    for f in ("S", "q", "gamma_b"):
        lo, mid, hi = (getattr(s, f).value for s in states)
        with mpmath.workdps(40):
            assert rel(lo, mid) <= 1e-10 and rel(hi, mid) <= 1e-10, f
            assert abs(lo + hi - 2 * mid) <= 1e-17 * abs(mid), f


def _modal_pair(sf, taus, dps=40):
    """Σ_{n=1,2} C_n e^{-λ_n τ} from separately resolved roots (no confluent form)."""
    rs = find_roots(sf, 3, dps=dps)
    m = project(rs)
    with mpmath.workdps(dps + 10):
        return m.C[:2], [mpmath.re(sum(C * mpmath.exp(-lam * mpmath.mpf(tau))
                                       for lam, C in zip(m.lam[:2], m.C[:2])))
                         for tau in taus]


def test_jordan_form_at_critical():
    """At S_f* = S_c the pair part of S* is the Jordan-chain form (A + Bτ)e^{-λ_c τ}
    with A = m_0, B = -m_1 (contour moments).  References: λ_c from find_critical(40)
    (|c - λ_c| ≤ 1e-26, |δ²| ≤ 1e-26); the modal pair sums P_± at S_c ± η, η = 1e-10
    (roots and C_n at 40 digits, C_1,2 ~ 1e4 cancelling): |P_± - P_J| ≤ 200η |P_J| (first
    order in η; measured 77η at τ = 5) and |(P_+ + P_-)/2 - P_J| ≤ 5000η² |P_J| (second
    order; measured 1.3e3 η² at τ = 5, same coefficient at η = 1e-8)."""
    av = avalanche(SC, 30)
    pair = av.bypass.evaluators.series_of(8).pair
    cp = critical()
    taus = ("0.5", "2", "5")
    with mpmath.workdps(50):
        assert abs(pair.centre - cp.lambda_crit) <= mpmath.mpf("1e-26")
        assert abs(pair.delta2) <= mpmath.mpf("1e-26")
        m0, m1 = pair.moments(pair_numerator(pair, "S", 0))
        A, B = mpmath.re(m0), -mpmath.re(m1)
        jordan = [(A + B * mpmath.mpf(tau)) * mpmath.exp(-pair.centre * mpmath.mpf(tau))
                  for tau in taus]
    C_plus, plus = _modal_pair(offset(10, 1), taus)
    _, minus = _modal_pair(offset(10, -1), taus)
    assert abs(C_plus[0]) > 1e4  # the cancellation the confluent form avoids
    with mpmath.workdps(50):
        for pj, pp, pm in zip(jordan, plus, minus):
            assert abs(pp - pj) <= 2e-8 * abs(pj) and abs(pm - pj) <= 2e-8 * abs(pj)
            assert abs((pp + pm) / 2 - pj) <= 5e-17 * abs(pj)


def test_modal_pair_just_below_critical():
    """find_roots resolves the two real roots at S_c - 1e-12 (dps 40; λ_2 - λ_1 ≈ 2a·1e-6
    = 7.9e-6, from the contour moments of the close pair); reference: the Puiseux pair of
    find_critical(40), truncation O(ε²) ≈ 5ε² = 5e-24 (terms a, b, c), tolerance 1e-20;
    both real, λ_1 < λ_2, each error estimate below 1e-40·|λ|."""
    sf = offset(12, -1)
    rs = find_roots(sf, 3, dps=40)
    l1, l2 = rs.roots[0], rs.roots[1]
    assert l1.is_real and l2.is_real and l1.value < l2.value
    with mpmath.workdps(50):
        p1, p2 = puiseux_pair(critical(), mpmath.mpf(sf))
        assert abs(l1.value - p1) <= 1e-20 and abs(l2.value - p2) <= 1e-20
        assert all(r.error <= mpmath.mpf("1e-40") * abs(r.value) for r in (l1, l2))


@functools.cache
def jordan_limit(dps=25):
    """Reference limits as S_f* ↓ S_c from the Jordan-chain form at S_c (see module
    docstring): K = m_0/m_1 of γ*, the pair-only profile at T = K, its φ, ψ, and
    (t_a* - t_d*, S_a*/S_d*) from integrating that start to arrest."""
    av = avalanche(SC, dps)
    wp = dps + 10
    with mpmath.workdps(wp):
        s = av.bypass.evaluators.series_of(8, wp)
        m0, m1 = s.pair.moments(pair_numerator(s.pair, "gamma", 0))
        K = mpmath.re(m0 / m1)
        only_pair = Series(s.modes.first(0), pair=s.pair)
        shape = shape_factors(only_pair, K)
        h = av.he.value
        # just above S_c the pair at τ_d ≈ π/β + K is -e^{-cτ}(m_0 - m_1 K): flip the sign
        Sd, ubd = -only_pair.value("S", K), -only_pair.value("q", K) / h
        start = DetrainmentStart(*(Ball(x, 0) for x in (0, Sd, h, ubd, shape.phi, shape.psi)))
        arrest = integrate(start, Accuracy.of(dps=dps), None)
        ta, Sa = arrest.ta, arrest.Sa
        return dict(K=K, gamma_at_K=only_pair.value("gamma", K), phi=shape.phi,
                    psi=shape.psi, duration=ta.value, Sa_over_Sd=Sa.value / Sd)


def test_jordan_limit_reproduces_measured_constants():
    """The Jordan-chain limits (dps 25) against the values measured at S_c + 1e-30,
    dps 40 (docs/stability.md): t_a* - t_d*, φ, ψ to 1e-18 relative; γ*_pair(K) = 0 to
    1e-30 (K is its zero by construction)."""
    lim = jordan_limit()
    assert abs(lim["gamma_at_K"]) <= 1e-30
    assert lim["K"] < 0  # no zero of the Jordan form for τ > 0: overdamped at S_c
    for key, ref in (("duration", TA_MINUS_TD_LIMIT), ("phi", PHI_LIMIT), ("psi", PSI_LIMIT)):
        with mpmath.workdps(40):
            assert rel(lim[key], mpmath.mpf(ref)) <= 1e-18, key


ABOVE = (4, 8, 12)


@pytest.mark.parametrize("k", ABOVE)
def test_onset_asymptotics(k):
    """t_d* - t_e* = π/(a√ε) + K + O(√ε) as ε = S_f* - S_c ↓ 0, with a the Puiseux
    coefficient (find_critical(40)) and K = m_0/m_1 of γ* at S_c (Jordan reference).
    Tolerances: |(t_d - t_e)a√ε/π - 1| ≤ √ε; the remainder D = t_d - t_e - π/(a√ε) - K
    satisfies 0.5√ε ≤ |D| ≤ 1.2√ε (measured D/√ε = 0.797)."""
    av = avalanche(offset(k, 1), 20)
    assert av.confluent and av.regime == "underdamped"
    a, K = critical().puiseux[0], jordan_limit()["K"]
    with mpmath.workdps(50):
        eps = mpmath.mpf(offset(k, 1)) - critical().sf_crit
        d = av.td.value - av.te.value
        assert abs(d * a * mpmath.sqrt(eps) / mpmath.pi - 1) <= mpmath.sqrt(eps)
        D = d - mpmath.pi / (a * mpmath.sqrt(eps)) - K
        assert 0.5 * mpmath.sqrt(eps) <= abs(D) <= 1.2 * mpmath.sqrt(eps)
        assert av.td.error <= 1e-17 * av.td.value


def test_onset_next_order_converges():
    """The next-order coefficient D/√ε of t_d* - t_e* (see test_onset_asymptotics)
    converges: its values at ε = 1e-8 and 1e-12 agree to 1e-3 relative (the change is
    O(√ε)), i.e. |t_d - t_e - π/(a√ε) - K| shrinks like √ε."""
    a, K = critical().puiseux[0], jordan_limit()["K"]
    coeff = []
    for k in (8, 12):
        av = avalanche(offset(k, 1), 20)
        with mpmath.workdps(50):
            eps = mpmath.mpf(offset(k, 1)) - critical().sf_crit
            D = av.td.value - av.te.value - mpmath.pi / (a * mpmath.sqrt(eps)) - K
            coeff.append(D / mpmath.sqrt(eps))
    assert rel(coeff[0], coeff[1]) <= 1e-3


@pytest.mark.parametrize("k", ABOVE)
def test_arrest_limit_near_critical(k):
    """t_a* - t_d*, φ, ψ and S_a*/S_d* just above S_c against the Jordan-chain limit:
    the differences are O(ε) (measured 0.12ε for t_a - t_d), tolerance 0.5ε + 1e-15;
    S_a* < 0 even when it is 10^-684270 (k = 12)."""
    av = avalanche(offset(k, 1), 20)
    lim = jordan_limit()
    eps = mpmath.mpf(10) ** -k
    with mpmath.workdps(40):
        tol = 0.5 * eps + mpmath.mpf("1e-15")
        assert abs((av.ta.value - av.td.value) - lim["duration"]) <= tol
        assert abs(av.phi.value - lim["phi"]) <= tol
        assert abs(av.psi.value - lim["psi"]) <= 5 * tol
        assert abs(av.Sa.value / av.Sd.value - lim["Sa_over_Sd"]) <= 5 * tol
        assert av.Sa.value < 0 and av.Sd.value < 0


MEASURED_TD = {20: "7942405578.79907", 30: "7.9424055784077e14"}


@pytest.mark.slow
@pytest.mark.parametrize("k", [20, 30])
def test_critical_extreme_offsets(k):
    """S_c ± 10^-k, k = 20, 30 at dps 40 (≈ 11 s, 35 s).  Regime by side; t_d* against
    the measured values (relative 1e-13: they are given to 14-15 digits) and the
    asymptotics (|D| ≤ 1.2√ε); t_a* - t_d* against the Jordan limit to 1e-15; S*(t = 2)
    continuous across S_c: first difference relative 10ε, second 1e-30 relative."""
    above, below = avalanche(offset(k, 1), 40), avalanche(offset(k, -1), 40)
    middle = avalanche(SC, 40)
    assert above.regime == "underdamped" and below.regime == "overdamped"
    assert above.confluent and below.confluent
    a, K = critical().puiseux[0], jordan_limit()["K"]
    with mpmath.workdps(80):
        # π/(a√ε) ≈ 8e14 at k = 30 amplifies the error of ε: S_c to 70 digits keeps the
        # comparison at the 1e-16 level (the 40-digit S_c would shift D by up to ~1e5)
        eps = mpmath.mpf(offset(k, 1)) - critical(70).sf_crit
        assert rel(above.td.value, mpmath.mpf(MEASURED_TD[k])) <= 1e-13
        D = above.td.value - above.te.value - mpmath.pi / (a * mpmath.sqrt(eps)) - K
        assert abs(D) <= 1.2 * mpmath.sqrt(eps)
        assert abs(above.ta.value - above.td.value - lim_duration()) <= 1e-15
        S = [av.state_at(2).S.value for av in (below, middle, above)]
        assert rel(S[0], S[1]) <= 10 * eps and rel(S[2], S[1]) <= 10 * eps
        assert abs(S[0] + S[2] - 2 * S[1]) <= 1e-30 * abs(S[1])


def lim_duration():
    return jordan_limit()["duration"]


# ---------------------------------------------------------------------------------
# (b) weak avalanches S_f* = 1 + 10^-k
# ---------------------------------------------------------------------------------
WEAK = (2, 4, 8, 12)


def weak_sf(k):
    return "1." + "0" * (k - 1) + "1"


def closed_forms_60(k):
    """h_e*, q_e*, t_e* (3.7), (3.9), (3.16) written out here and evaluated at 60 digits."""
    with mpmath.workdps(60):
        x = mpmath.mpf(10) ** -k  # S_f* - 1, exact
        he = mpmath.root(10, 4) / 2 * mpmath.sqrt(x)
        qe = mpmath.root(2, 8) * mpmath.root(5, 8) ** 5 / 10 * x ** mpmath.mpf(1.25)
        te = (mpmath.root(2, 8) ** 7 * mpmath.root(5, 8) ** 3 * mpmath.sqrt(mpmath.pi)
              * mpmath.gamma(mpmath.mpf(3) / 8)
              / (16 * mpmath.root(x, 4) * mpmath.gamma(mpmath.mpf(7) / 8)))
        return he, qe, te


@pytest.mark.parametrize("k", WEAK)
def test_weak_closed_forms(k):
    """h_e*, q_e*, t_e* at dps 20 against the closed forms re-derived here at 60 digits;
    tolerance relative 1e-18 (docs/stability.md, "Weak avalanches"); regime overdamped, no
    t_d*, t_a* = ∞, S_a* = 0, nothing NaN."""
    av = avalanche(weak_sf(k), 20)
    assert av.regime == "overdamped"
    he, qe, te = closed_forms_60(k)
    for est, ref in ((av.he, he), (av.qe, qe), (av.te, te)):
        assert mpmath.isfinite(est.value) and rel(est.value, ref) <= 1e-18
    assert av.td is None and av.ta.value == mpmath.inf and av.Sa.value == 0


@pytest.mark.parametrize("k", WEAK)
def test_weak_scaled_states_across_precision(k):
    """(S* - 1)/(S_f* - 1), q*/q_e*, h*/h_e* at t_e*/2 (entrainment) and 2t_e* (bypass):
    dps 20 against dps 40, relative 1e-15 (the scaled quantities keep their relative
    accuracy although S_f* - 1 = 10^-k); all finite."""
    lo, hi = avalanche(weak_sf(k), 20), avalanche(weak_sf(k), 40)
    with mpmath.workdps(60):
        te = hi.te.value
        times = (te / 2, 2 * te)
    for t, stage in zip(times, ("entrainment", "bypass")):
        a, b = lo.state_at(t), hi.state_at(t)
        assert a.stage == b.stage == stage
        with mpmath.workdps(60):
            for st in (a, b):
                assert all(mpmath.isfinite(getattr(st, f).value)
                           for f in ("S", "q", "h", "gamma_b", "u_s"))
            scaled = [((st.S.value - 1) / (av.sf - 1), st.q.value / av.qe.value,
                       st.h.value / av.he.value) for av, st in ((lo, a), (hi, b))]
            for x, y in zip(*scaled):
                assert abs(x - y) <= 1e-15 * abs(y), (t, stage)


@pytest.mark.parametrize("k", WEAK)
def test_weak_first_root_small_h(k):
    """λ_1 against its small-h expansion (derived from E = 0 with 0F1(b; -x) = 1 - x/b):
    λ_1 = (16/5) h^{5/2} (1 + (8/5) h^4 + O(h^8)); tolerance 10 h^8 + 1e-18 relative."""
    av = avalanche(weak_sf(k), 20)
    lam = av.bypass.evaluators.modes(2).lam[0]
    with mpmath.workdps(60):
        h = av.he.value
        approx = mpmath.mpf(16) / 5 * h ** mpmath.mpf(2.5) * (1 + mpmath.mpf(8) / 5 * h**4)
        assert mpmath.im(lam) == 0
        assert rel(lam, approx) <= 10 * h**8 + mpmath.mpf("1e-18")


def test_weak_goes_to_mpmath_path():
    """S_f* = 1 + 1e-12 with rtol = 1e-10: S_f* - 1 does not survive float64 rounding to
    rtol/10 (eps/1e-12 = 2.2e-4), so the mpmath path is chosen; S_f* = 2 keeps float64."""
    assert Avalanche("1.000000000001", rtol=1e-10).backend == "mpmath"
    assert Avalanche("2", rtol=1e-10).backend == "float64"


# ---------------------------------------------------------------------------------
# (c) brittle slopes
# ---------------------------------------------------------------------------------
@pytest.mark.parametrize("sf", ["10", "100"])
def test_brittle_roots_and_coefficients(sf):
    """λ_n, C_n, C'_n (n ≤ 10) at dps 20 against dps 40: within the sum of reported errors
    and relative 1e-18 (of max(|value|, 1e-3·|C_1|) for the coefficients)."""
    lo, hi = project(find_roots(sf, 10, dps=20)), project(find_roots(sf, 10, dps=40))
    with mpmath.workdps(50):
        for name, err in (("lam", "lam_error"), ("C", "C_error"), ("Cprime", "Cprime_error")):
            ref_scale = 1e-3 * abs(getattr(hi, name)[0])
            for x, y, ex, ey in zip(getattr(lo, name), getattr(hi, name), getattr(lo, err),
                                    getattr(hi, err)):
                assert abs(x - y) <= ex + ey, name
                assert abs(x - y) <= 1e-18 * max(abs(y), ref_scale), name


@pytest.mark.parametrize("sf", ["10", pytest.param("100", marks=pytest.mark.slow)])
def test_brittle_timeline_across_precision(sf):
    """t_d*, t_a*, S_a*, φ at dps 15 against dps 25: within the sum of the reported
    errors, and the dps-15 relative errors below 1e-11 (S_f* = 100 takes ≈ 60 s: slow)."""
    lo, hi = avalanche(sf, 15), avalanche(sf, 25)
    assert lo.regime == hi.regime == "underdamped"
    for q in ("td", "ta", "Sa", "phi"):
        x, y = getattr(lo, q), getattr(hi, q)
        assert abs(x.value - y.value) <= x.error + y.error, q
        assert x.error <= 1e-11 * abs(x.value), q
    assert lo.te.value < lo.td.value < lo.ta.value and lo.Sa.value < 0


def test_brittle_1e4_roots_default():
    """S_f* = 10^4, n = 20 at dps 20 against dps 30: within reported errors and relative
    1e-18; strictly increasing real parts; the Rouché count closes (count ≥ 1 + 3)."""
    lo, hi = find_roots("1e4", 20, dps=20), find_roots("1e4", 20, dps=30)
    assert lo.count == hi.count and lo.count >= 4
    for x, y in zip(lo.roots, hi.roots):
        assert abs(x.value - y.value) <= x.error + y.error
        assert rel(x.value, y.value) <= 1e-18
    re = [mpmath.re(r.value) for r in lo.roots]
    assert all(b >= a for a, b in zip(re, re[1:]))
    cl, ch = project(lo), project(hi)
    for x, y, ex, ey in zip(cl.C, ch.C, cl.C_error, ch.C_error):
        assert abs(x - y) <= ex + ey


@pytest.mark.slow
def test_brittle_1e4_roots_300():
    """S_f* = 10^4, n = 300 at dps 20 (≈ 20 s): real roots beyond the core strictly
    increasing, consecutive κ spaced by π within 0.2 (none skipped or repeated), λ_300
    against dps 30 within the errors."""
    lo = find_roots("1e4", 300, dps=20)
    hi = find_roots("1e4", 300, dps=30)
    assert len(lo.roots) == 300
    _check_high_modes(lo, start=lo.count + 1)
    assert abs(lo.roots[-1].value - hi.roots[-1].value) <= lo.roots[-1].error + hi.roots[-1].error


# ---------------------------------------------------------------------------------
# (d) high modes
# ---------------------------------------------------------------------------------
def mcmahon(k):
    """k-th positive zero of J_{-1/3} by McMahon's expansion (three terms, error O(β^-5))."""
    nu = mpmath.mpf(-1) / 3  # at the caller's working precision
    mu = 4 * nu**2
    beta = (k + nu / 2 - mpmath.mpf(1) / 4) * mpmath.pi
    return (beta - (mu - 1) / (8 * beta)
            - 4 * (mu - 1) * (7 * mu - 31) / (3 * (8 * beta) ** 3))


def kappa(lam, h):
    return 4 * mpmath.sqrt(lam) * h ** (mpmath.mpf(3) / 4) / 3


def _check_high_modes(rs, start):
    """Roots n ≥ start real, strictly increasing, κ_n - κ_{n-1} within 0.2 of π."""
    with mpmath.workdps(30):
        ks = [kappa(mpmath.re(r.value), rs.h) for r in rs.roots[start - 1:]]
        assert all(mpmath.im(r.value) == 0 for r in rs.roots[start - 1:])
        assert all(b > a for a, b in zip(ks, ks[1:]))
        assert all(abs(b - a - mpmath.pi) < 0.2 for a, b in zip(ks, ks[1:]))


@pytest.fixture(scope="module")
def modes200():
    return find_roots("3", 200, dps=20)


def test_high_modes_none_missed(modes200):
    """S_f* = 3, n = 200, dps 20.  Reference: zeros j_k of J_{-1/3} (McMahon, 3 terms,
    error < 1e-4 for k ≥ 1): κ_n within 0.05 of j_{n-1} for n ≥ 3 (a skipped or repeated
    root would shift by π), spacing within 0.2 of π and → π (|Δκ_200 - π| < 1e-4);
    λ_1, λ_2 a conjugate pair."""
    rs = modes200
    assert len(rs.roots) == 200 and [r.n for r in rs.roots] == list(range(1, 201))
    l1, l2 = rs.roots[0].value, rs.roots[1].value
    with mpmath.workdps(40):
        assert mpmath.im(l1) > 0 and l2 == mpmath.conj(l1)
    _check_high_modes(rs, start=3)
    with mpmath.workdps(30):
        for r in rs.roots[2:]:
            assert abs(kappa(r.value, rs.h) - mcmahon(r.n - 1)) < 0.05, r.n
        k199, k200 = (kappa(r.value, rs.h) for r in rs.roots[-2:])
        assert abs(k200 - k199 - mpmath.pi) < 1e-4


def test_high_modes_bessel_correction(modes200):
    """κ_n - j_{n-1} against the first-order correction from the Bessel form of K:
    J_{-1/3}(κ) = 8h^{1/4}J_{2/3}(κ)/(√λ(8h + λ²)) and J'_{-1/3}(j) = -J_{2/3}(j) give
    δ_n = -8h^{1/4}/(√λ_n(8h + λ_n²)); j_{n-1} by Newton on J_{-1/3} at 30 digits from the
    McMahon start.  Tolerance: relative 1e-2 in δ_n for n = 50, 100, 150, 200."""
    rs = modes200
    with mpmath.workdps(30):
        h = rs.h
        for n in (50, 100, 150, 200):
            lam = mpmath.re(rs.roots[n - 1].value)
            j = mpmath.findroot(lambda x: mpmath.besselj(mpmath.mpf(-1) / 3, x),
                                mcmahon(n - 1))
            delta = -8 * h ** mpmath.mpf(0.25) / (mpmath.sqrt(lam) * (8 * h + lam**2))
            assert abs(kappa(lam, h) - j - delta) <= 1e-2 * abs(delta), n


def test_high_modes_across_precision(modes200):
    """λ_200 at dps 20 against dps 40 (≈ 4 s): within the sum of reported errors, relative 1e-19."""
    hi = find_roots("3", 200, dps=40)
    x, y = modes200.roots[-1], hi.roots[-1]
    assert abs(x.value - y.value) <= x.error + y.error
    assert rel(x.value, y.value) <= 1e-19


# ---------------------------------------------------------------------------------
# (e) arrest
# ---------------------------------------------------------------------------------
ARREST = ("2.2", "3.0", "4.6")


def start_of(av):
    """The DetrainmentStart the Avalanche builds (same expressions as series.model.avalanche)."""
    ball = lambda e: Ball(e.value, e.error)  # noqa: E731
    with mpmath.workdps(av.dps + 10):
        return DetrainmentStart(td=ball(av.td), Sd=ball(av.Sd), he=ball(av.he),
                                ubd=ball(av.qd) / ball(av.he), phi=ball(av.phi),
                                psi=ball(av.psi))


@pytest.mark.parametrize("sf", ARREST)
def test_arrest_twelve_digits(sf):
    """From the same 30-digit start: t_a*, S_a* on the float64 backend (the Taylor
    recurrences in float64, asked for rtol 1e-14) against the mpmath backend at dps 30:
    relative 1e-12 and within the float run's reported error; the float runs asked for
    rtol 1e-8 and 1e-14 agree to 1e-8 relative and within their errors."""
    av = avalanche(sf, 30)
    start = start_of(av)
    ref_run = integrate(start, Accuracy.of(dps=30), None)
    runs = {rtol: integrate(start, Accuracy.of(rtol=rtol, backend="float64"), FLOAT64)
            for rtol in (1e-14, 1e-8)}
    assert all(r.backend == "float64" for r in runs.values())
    ta_ref, Sa_ref = ref_run.ta, ref_run.Sa
    ta14, Sa14, ta8, Sa8 = runs[1e-14].ta, runs[1e-14].Sa, runs[1e-8].ta, runs[1e-8].Sa
    for fine, coarse, ref in ((ta14, ta8, ta_ref), (Sa14, Sa8, Sa_ref)):
        assert rel(fine.value, ref.value) <= 1e-12
        assert abs(fine.value - ref.value) <= fine.error + ref.error
        assert rel(coarse.value, fine.value) <= 1e-8
        assert abs(coarse.value - fine.value) <= coarse.error + fine.error
    assert ref.error <= 1e-25 * abs(ref.value)


# ---------------------------------------------------------------------------------
# (f) bad input
# ---------------------------------------------------------------------------------
BAD_SF = [float("nan"), float("inf"), float("-inf"), complex(1.5, 0.1), "nan", "inf",
          "1.5+0.1j", mpmath.mpc(2, 1), "abc", True]


@pytest.mark.parametrize("sf", BAD_SF, ids=repr)
def test_bad_sf_raises_input_error(sf):
    """Non-finite, complex or non-numeric S_f* raise InputError from Avalanche and
    find_roots (reference: eigen.validate's documented ranges)."""
    with pytest.raises(InputError):
        Avalanche(sf)
    with pytest.raises(InputError):
        find_roots(sf, 3, dps=15)


@pytest.mark.parametrize("dps", [4, 10**6, 2.5, "20"])
def test_bad_dps_raises_input_error(dps):
    """dps outside [5, 5000] or not an int raises InputError (Avalanche and find_roots)."""
    with pytest.raises(InputError):
        Avalanche("2", dps=dps)
    with pytest.raises(InputError):
        find_roots("2", 3, dps=dps)


@pytest.mark.parametrize("n", [0, -1, N_MAX + 1])
def test_bad_mode_count_raises_input_error(n):
    """n = 0, negative or > eigen.validate.N_MAX raises InputError."""
    with pytest.raises(InputError):
        find_roots("2", n, dps=15)


@pytest.mark.parametrize("sf", ["1", "0.999", "0", "-3", -1e300])
def test_no_avalanche_is_not_an_error(sf):
    """S_f* ≤ 1 (negative included) is the defined "no avalanche" result: regime "none",
    every quantity None, the state at any time is rest with S* = S_f* (the decimal given, a
    float by its shortest repr), to the working precision of 30 digits (1e-29 relative)."""
    av = Avalanche(sf)
    assert av.regime == "none"
    assert all(v is None for v in av.errors().values())
    assert av.te is None and av.td is None and av.ta is None
    st = av.state_at(1)
    with mpmath.workdps(40):
        given = mpmath.mpf(str(sf))
        assert st.stage == "rest" and abs(st.S.value - given) <= 1e-29 * abs(given)


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "slump", *args], capture_output=True,
                          text=True, timeout=120)


CLI_BAD = [
    ["solve", "--sf", "nan"],
    ["solve", "--sf", "inf"],
    ["solve", "--sf", "-inf"],
    ["solve", "--sf", "1.5+0.1j"],
    ["solve", "--sf", "2", "--dps", "4"],
    ["solve", "--sf", "2", "--dps", "1000000"],
    ["roots", "--sf", "2", "--n", "0"],
    ["roots", "--sf", "2", "--n", str(N_MAX + 1)],
]


@pytest.mark.parametrize("argv", CLI_BAD, ids=" ".join)
def test_cli_bad_input_exit_status(argv):
    """The CLI turns each bad input into exit status 2, nothing on stdout and exactly one
    line on stderr starting with "slump: error:"."""
    out = run_cli(*argv)
    assert out.returncode == 2, out.stderr
    assert out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("slump: error:"), out.stderr


def test_cli_no_avalanche_exit_zero():
    """S_f* = -3 through the CLI: exit status 0, regime none (not an error)."""
    out = run_cli("solve", "--sf", "-3", "--json")
    assert out.returncode == 0, out.stderr
    assert '"regime": "none"' in out.stdout

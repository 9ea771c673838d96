"""Tests at t(1-ε), t, t(1+ε) around every stage switch and every algorithm switch.

Stage switches: t_e* (entrainment → bypass), t_d* (bypass → detrainment), t_a*
(detrainment → rest).  Algorithm switches: the confluent-pair window |S_f* - S_c| =
PAIR_WINDOW, the float64/mpmath rtol switch at FLOAT64_RTOL, the integrator's switch from
the generated Taylor recurrences to Newton's iteration on power series at NEWTON_DPS
digits, the Rouché core / annulus boundary of find_roots.  Each test first asserts that it
exercises the branch it claims (``ran``, ``path``, ``confluent``, ``RootSet.count``/
``radius``, the expansion used); each states reference and tolerance.
"""

import functools
from decimal import Decimal, localcontext

import mpmath
import pytest
from slump.eigen import find_roots
from slump.eigen.accuracy import FLOAT64_RTOL, Accuracy
from slump.eigen.errors import CheckFailed
from slump.eigen.estimate import Estimate as Ball
from slump.eigen.projection import project
from slump.series.model.avalanche import Avalanche, solve
from slump.series.model.bypass.sums import Series
from slump.series.model.detrainment.arrest import NEWTON_DPS, DetrainmentStart, integrate
from slump.series.model.regime import PAIR_WINDOW
from slump.symbolic import generated as gen

#: digits of the decimal sums S_c + offset (exact: S_c has 50 digits, the offsets few).
SUM_DIGITS = 80
SC = "1.4976005746149367145070329363497298679185933249754"
FIELDS = ("S", "q", "h", "gamma_b", "u_s")


@functools.cache
def avalanche(sf, dps=20, rtol=None):
    if rtol is not None:
        return Avalanche(sf, rtol=rtol)
    return Avalanche(sf, dps=dps)


# ---------------------------------------------------------------------------------
# stage switches
# ---------------------------------------------------------------------------------
#: (switch, labels at t(1-ε), t(1+ε), ε, Lipschitz-type tolerance factor).  Just after t_e*
#: the bypass series cannot be summed (see test_state_just_after_te), so ε = 1e-2 there
#: and the tolerance is 10·ε·t·max(1, |v|) (|dv/dt| ≤ 10 for these slopes; |dS/dt| = 5.7
#: at t_e* for S_f* = 3); at t_d*, t_a* ε = 1e-12 and the tolerance is 1e-6·max(1, |v|)
#: (one-sided derivatives finite except h ~ (t_a - t)^{2/3}, q ~ (t_a - t)^{5/3}, ≲ 1e-7).
SWITCHES = [
    ("te", ("entrainment", "bypass"), "1e-2"),
    ("td", ("bypass", "detrainment"), "1e-12"),
    ("ta", ("detrainment", "rest"), "1e-12"),
]


def tolerance(switch, eps, t, v):
    if switch == "te":
        return 10 * eps * t * max(1, abs(v))
    return mpmath.mpf("1e-6") * max(1, abs(v))


def on_switch(t, switch):
    """t rounded to 53 bits onto the side of the switch the definitions assign t itself
    (≤ t_e, ≤ t_d, ≥ t_a): Avalanche.stage_at rounds t to the global 15-digit context
    (see test_stage_label_at_switch_time), so an exactly representable t is used."""
    with mpmath.workdps(15):
        m = mpmath.mpf(t)
        ulp = mpmath.ldexp(1, mpmath.mag(m) - 53)
    with mpmath.workdps(40):
        if switch == "ta" and m < t:
            m += ulp
        elif switch != "ta" and m > t:
            m -= ulp
        assert abs(m - t) <= 4e-16 * t
    return m


def around(t, eps, switch="te"):
    """t(1-ε), t (on its side of the switch), t(1+ε) at 40 digits."""
    with mpmath.workdps(40):
        t, eps = mpmath.mpf(t), mpmath.mpf(eps)
        return t * (1 - eps), on_switch(t, switch), t * (1 + eps)


@pytest.mark.parametrize("sf", ["3", "1.8"])
@pytest.mark.parametrize(("switch", "stages", "eps"), SWITCHES, ids=[s[0] for s in SWITCHES])
def test_stage_switch_continuity(sf, switch, stages, eps):
    """S*, q*, h*, γ*, u_surface at t(1-ε), t, t(1+ε) around t_e*, t_d*, t_a* (dps 20):
    stage labels on either side as the definitions (t ≤ t_e entrainment, t ≤ t_d bypass,
    t < t_a detrainment); each field within the tolerance of SWITCHES of its value at t."""
    av = avalanche(sf)
    assert av.regime == "underdamped"
    t_switch = getattr(av, switch).value
    states = [av.state_at(t) for t in around(t_switch, eps, switch)]
    assert (states[0].stage, states[2].stage) == stages
    if switch == "ta":
        assert "detrainment" in av.ran
    for f in FIELDS:
        mid = getattr(states[1], f).value
        for s in (states[0], states[2]):
            v = getattr(s, f).value
            assert mpmath.isfinite(v)
            assert abs(v - mid) <= tolerance(switch, mpmath.mpf(eps), t_switch, mid), (f, s.stage)


LABEL_AT_SWITCH = [
    ("3", "te", "entrainment"), ("3", "td", "bypass"), ("3", "ta", "rest"),
    # caught a bug: stage_at rounded t to the global 15-digit context before comparing
    ("1.8", "td", "bypass"),
    ("1.8", "ta", "rest"),
]


@pytest.mark.parametrize(("sf", "switch", "label"), LABEL_AT_SWITCH)
def test_stage_label_at_switch_time(sf, switch, label):
    """The stage at exactly t = t_e*, t_d*, t_a* (the 30-digit values, dps 20) is the one
    the definitions give: t ≤ t_e entrainment, t ≤ t_d bypass, t ≥ t_a rest."""
    av = avalanche(sf)
    assert av.state_at(getattr(av, switch).value).stage == label


def test_state_just_after_te():
    """Just after t_e* (τ = 6.8e-13) the bypass state should be the entrainment end state
    to 1e-6 (S* = 1, h* = h_e*); reference: the closed-form state at t_e*."""
    av = Avalanche("3", rtol=1e-10)
    lo, _, hi = around(av.te.value, "1e-12")
    a, b = av.state_at(lo), av.state_at(hi)
    assert b.stage == "bypass"
    for f in FIELDS:
        assert abs(getattr(a, f).value - getattr(b, f).value) <= 1e-6


def test_stage_switch_at_te_overdamped():
    """Overdamped S_f* = 1.3: entrainment → bypass at t_e* continuous (ε = 1e-2, tolerance
    as SWITCHES) and no later switch (t_d* None, bypass at 100 t_e*)."""
    av = avalanche("1.3")
    assert av.regime == "overdamped"
    states = [av.state_at(t) for t in around(av.te.value, "1e-2")]
    assert [s.stage for s in states] == ["entrainment", "entrainment", "bypass"]
    for f in FIELDS:
        mid = getattr(states[1], f).value
        tol = tolerance("te", mpmath.mpf("1e-2"), av.te.value, mid)
        assert all(abs(getattr(s, f).value - mid) <= tol for s in states), f
    assert av.td is None and av.state_at(100 * av.te.value).stage == "bypass"


# ---------------------------------------------------------------------------------
# confluent-pair window
# ---------------------------------------------------------------------------------
def sc_plus(offset):
    """S_c + ``offset`` (a decimal string or Decimal) as an exact decimal string."""
    with localcontext(prec=SUM_DIGITS):
        return str(Decimal(SC) + Decimal(offset))


def window_sf(sign, factor):
    """S_c + sign·PAIR_WINDOW·factor as an exact decimal string."""
    with localcontext(prec=SUM_DIGITS):
        return sc_plus(sign * Decimal(str(PAIR_WINDOW)) * Decimal(factor))


WINDOW_T = ("2", "5")


@pytest.mark.parametrize("sign", [1, -1], ids=["above", "below"])
def test_confluent_window_switch(sign):
    """S_c ± 1e-3·(1 - 1e-6) (confluent) and S_c ± 1e-3·(1 + k·1e-6), k = 1, 3, 5, 7
    (modal).  Reference: the four modal points extrapolated with a cubic to the confluent
    one, 4y - 6z + 4w - v (the linear one misses by 8e-18 at t = 5, the quadratic by
    2e-25: the derivatives in S_f* grow like (a²τ²)^k near S_c); tolerance: the
    correspondingly weighted sum of the reported errors plus 1e-22·|v|.  S*, q*, γ* at
    t* = 2, 5."""
    inside = avalanche(window_sf(sign, "0.999999"))
    outs = [avalanche(window_sf(sign, f))
            for f in ("1.000001", "1.000003", "1.000005", "1.000007")]
    assert inside.confluent and "confluent-pair" in inside.ran
    for av in outs:
        assert not av.confluent and "confluent-pair" not in av.ran
        assert "critical-point" in av.ran  # the window was actually tested
    regime = "underdamped" if sign > 0 else "overdamped"
    assert {inside.regime} | {av.regime for av in outs} == {regime}
    for t in WINDOW_T:
        states = [av.state_at(t) for av in (inside, *outs)]
        for f in ("S", "q", "gamma_b"):
            x, y, z, w, v = (getattr(s, f) for s in states)
            with mpmath.workdps(40):
                extrapolated = 4 * y.value - 6 * z.value + 4 * w.value - v.value
                tol = (x.error + 4 * y.error + 6 * z.error + 4 * w.error + v.error
                       + mpmath.mpf("1e-22") * abs(x.value))
                assert abs(x.value - extrapolated) <= tol, (t, f)


def test_confluent_window_boundary_is_inclusive():
    """|S_f* - S_c| = PAIR_WINDOW exactly (to 50 digits) is summed in confluent form
    (the documented ≤)."""
    av = avalanche(window_sf(1, "1"))
    assert av.confluent and "confluent-pair" in av.ran


@pytest.mark.parametrize("offset", ["5e-4", "-5e-4", "9e-4"])
def test_confluent_vs_modal_inside_window(offset):
    """Inside the window the confluent pair and the modal pair (roots resolved separately,
    find_roots at dps 30, C_1,2 ~ 50 cancelling) give the same S*, q*, γ* at τ = 0.5, 2
    with the same number of modes (12): within the sum of the reported errors plus
    1e-27·|v| (the 30-digit rounding floor)."""
    sf = sc_plus(offset)
    av = avalanche(sf)
    assert av.confluent
    conf = av.bypass.evaluators.series_of(12)
    assert conf.pair is not None and conf.modes.N == 10
    modal = Series(project(find_roots(sf, 12, dps=30)))
    assert modal.pair is None and modal.modes.N == 12
    with mpmath.workdps(30):
        for tau in (mpmath.mpf("0.5"), mpmath.mpf(2)):
            for f in ("S", "q", "gamma"):
                x, y = conf.estimate(f, tau), modal.estimate(f, tau)
                assert abs(x.value - y.value) <= x.error + y.error + 1e-27 * abs(y.value), f


def test_float64_path_refuses_confluent_window():
    """rtol = 1e-10 at S_c + 5e-4: the float64 path has no confluent form, so asking for
    the pair raises CheckFailed naming the fix (reference: Avalanche.confluent)."""
    av = Avalanche(sc_plus("5e-4"), rtol=1e-10)
    assert av.backend == "float64"
    with pytest.raises(CheckFailed, match="mpmath"):
        av.td  # noqa: B018


def test_solve_escalates_inside_confluent_window():
    """solve(S_c + 5e-4, rtol=1e-10) should escalate to mpmath (its docstring: retries on
    the mpmath path when the float64 one misses) and return t_d* to rtol; reference: the
    dps-20 Avalanche, tolerance 1e-10 relative."""
    sf = sc_plus("5e-4")
    av = solve(sf, 1e-10)
    ref = avalanche(sf)
    assert av.backend == "mpmath"
    assert abs(av.td.value - ref.td.value) <= 1e-10 * ref.td.value


# ---------------------------------------------------------------------------------
# float64 / mpmath path switch
# ---------------------------------------------------------------------------------
RTOLS = [FLOAT64_RTOL * (1 + 1e-6), FLOAT64_RTOL, FLOAT64_RTOL * (1 - 1e-6)]


@pytest.mark.parametrize("sf", ["2.2", "4.6"])
def test_float64_mpmath_switch(sf):
    """rtol = 1e-12·(1 ± 1e-6) and 1e-12: the first two run on float64, the last on mpmath
    at 16 digits.  t_e*, t_d*, t_a*, S_a*, φ agree across the switch within the sum of
    reported errors, and the float64 runs meet 1e-11 relative against the mpmath run."""
    runs = [avalanche(sf, rtol=r) for r in RTOLS]
    assert [av.backend for av in runs] == ["float64", "float64", "mpmath"]
    assert runs[2].dps == 16
    ref = runs[2]
    for av in runs[:2]:
        for q in ("te", "td", "ta", "Sa", "phi"):
            x, y = getattr(av, q), getattr(ref, q)
            assert abs(x.value - y.value) <= x.error + y.error, q
            assert abs(x.value - y.value) <= 1e-11 * abs(y.value), q


# ---------------------------------------------------------------------------------
# integrator switch dps 15 / 16
# ---------------------------------------------------------------------------------
@functools.cache
def start_of(sf):
    av = avalanche(sf, 25)
    with mpmath.workdps(35):
        return DetrainmentStart(td=Ball(av.td.value, av.td.error),
                                Sd=Ball(av.Sd.value, av.Sd.error),
                                he=Ball(av.he.value, av.he.error),
                                ubd=Ball(av.qd.value, av.qd.error) / Ball(av.he.value,
                                                                          av.he.error),
                                phi=Ball(av.phi.value, av.phi.error),
                                psi=Ball(av.psi.value, av.psi.error))


@pytest.mark.parametrize("sf", ["2.2", "3"])
def test_integrator_switch_newton(sf):
    """integrate at NEWTON_DPS - 1 digits expands by the generated recurrences, at
    NEWTON_DPS and NEWTON_DPS + 1 by Newton's iteration on power series; from the same
    25-digit start (errors about 1e-25) t_a*, S_a* agree within the sum of the reported
    errors and to 1e-12 relative (the runs agree to their numerical errors, about
    10^-(dps+5): also checked, to 1e-50 relative); the float64 backend (rtol 1e-12) against
    16 digits the same way; the Avalanche at dps 15 and 16 agree within their errors."""
    start = start_of(sf)
    runs = [integrate(start, Accuracy.of(dps=d), None)
            for d in (NEWTON_DPS - 1, NEWTON_DPS, NEWTON_DPS + 1)]
    assert [r.expansion for r in runs] == ["recurrences", "newton", "newton"]
    float_run = integrate(start, Accuracy.of(rtol=1e-12), None)
    run16 = integrate(start, Accuracy.of(dps=16), None)
    assert float_run.backend == "float64" and run16.backend == "mpmath"
    for a, b in ((runs[0], runs[1]), (runs[1], runs[2]), (float_run, run16)):
        for x, y in ((a.ta, b.ta), (a.Sa, b.Sa)):
            assert abs(x.value - y.value) <= x.error + y.error
            assert abs(x.value - y.value) <= 1e-12 * abs(y.value)
    for x, y in zip((runs[0].ta, runs[0].Sa), (runs[1].ta, runs[1].Sa)):
        assert abs(x.value - y.value) <= mpmath.mpf("1e-50") * abs(y.value)
    a15, a16 = avalanche(sf, 15), avalanche(sf, 16)
    for q in ("ta", "Sa"):
        x, y = getattr(a15, q), getattr(a16, q)
        assert abs(x.value - y.value) <= x.error + y.error, q


# ---------------------------------------------------------------------------------
# Rouché core / annulus boundary
# ---------------------------------------------------------------------------------
def mcmahon(k):
    """k-th positive zero of J_{-1/3} by McMahon's expansion (three terms)."""
    nu = mpmath.mpf(-1) / 3  # at the caller's working precision
    mu = 4 * nu**2
    beta = (k + nu / 2 - mpmath.mpf(1) / 4) * mpmath.pi
    return beta - (mu - 1) / (8 * beta) - 4 * (mu - 1) * (7 * mu - 31) / (3 * (8 * beta) ** 3)


@pytest.mark.parametrize("sf", ["1.2", "3", "10"])
def test_rouche_core_annulus_boundary(sf):
    """find_roots(sf, 20, dps 20): the last core root (n = count, Rouché/argument-principle
    count) lies inside the core circle and the first annulus root (n = count + 1) outside.
    References: (i) mpmath.findroot on E at 30 digits from the Bessel-zero start
    κ = j_{n-1} (McMahon) converges to each of them (relative 1e-18, and within the
    reported error ×10 + 1e-25); (ii) E changes sign exactly twice on a 400-point grid
    between λ_{count-1} and λ_{count+2} (midpoints), so each is present exactly once."""
    rs = find_roots(sf, 20, dps=20)
    c = rs.count
    assert c < 20, "the annulus branch must be exercised"
    inner, outer = rs.roots[c - 1], rs.roots[c]
    with mpmath.workdps(30):
        h = mpmath.mpf(rs.h)
        assert mpmath.im(inner.value) == 0 and mpmath.im(outer.value) == 0
        assert abs(inner.value) < rs.radius < abs(outer.value)
        for r in (inner, outer):
            seed = (3 * mcmahon(r.n - 1) / 4) ** 2 / h ** mpmath.mpf(1.5)
            z = mpmath.findroot(lambda x: gen.E(mpmath.mp, x, h), seed)
            assert abs(z - r.value) <= 10 * r.error + mpmath.mpf("1e-25") * abs(z), r.n
            assert abs(z - r.value) <= mpmath.mpf("1e-18") * abs(z), r.n
        lo = (rs.roots[c - 2].value + inner.value) / 2
        hi = (outer.value + rs.roots[c + 1].value) / 2
        grid = [lo + (hi - lo) * mpmath.mpf(i) / 400 for i in range(401)]
        signs = [mpmath.sign(gen.E(mpmath.mp, x, h)) for x in grid]
        assert sum(1 for a, b in zip(signs, signs[1:]) if a != b) == 2
